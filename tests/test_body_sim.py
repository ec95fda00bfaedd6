"""The DART body in the coupling loop: muscle signs, passive drop, tonic standing,
determinism, divergence, and the choice of dt (issue 3)."""
from __future__ import annotations

import numpy as np
import pytest

from pathlib import Path

from npgdsl.body.sim import run_open_loop, write_trace

# the body as issue 3 left it (tests/fixtures/body/cat_issue3.yaml): these physics tests do not
# follow the values issue 4 tunes in circuits/bodies/cat.yaml
FIX = Path(__file__).resolve().parent / "fixtures" / "body"
HIND, FORE = str(FIX / "hindlegs.yaml"), str(FIX / "forelegs.yaml")

SUSPENDED = ["support_height=0.6m", "solve_feet=0", "start_speed=0m/s", "LH.hip.speed=0rad/s"]

# anatomical role of each muscle at each joint it spans (biomech.md §1a, §4; seed-tables.md)
ROLES = {
    "IP": {"hip": "flexion"}, "AB": {"hip": "extension"}, "PB": {"hip": "extension", "knee": "flexion"},
    "VL": {"knee": "extension"}, "Gas": {"knee": "flexion", "ankle": "extension"},
    "Sol": {"ankle": "extension"}, "TA": {"ankle": "flexion"},
    "BC": {"shoulder": "protraction"}, "LD": {"shoulder": "retraction"}, "B": {"elbow": "flexion"},
    "T": {"elbow": "extension"}, "WE": {"wrist": "extension"},
}
OPPOSITE = {"flexion": "extension", "extension": "flexion", "protraction": "retraction", "retraction": "protraction"}


@pytest.mark.parametrize("scenario,leg", [(HIND, "LH"), (FORE, "LF")])
def test_every_muscle_moves_its_joints_the_anatomical_way(scenario, leg):
    sets = SUSPENDED if scenario == HIND else ["support_height=0.6m", "solve_feet=0", "start_speed=0m/s"]
    sets = sets + ["support_damping=1000N*s/m"]
    T = 0.03
    base = run_open_loop(scenario, {}, sets=sets, duration=T).trace
    from npgdsl.body.scenario import load_scenario

    body = load_scenario(scenario).body
    positive = {j.short: j.positive for j in body.legs[leg].joints}
    muscles = [m.short for m in body.legs[leg].muscles]
    assert set(muscles) <= set(ROLES)
    for mu in muscles:
        tr = run_open_loop(scenario, {f"{leg}.{mu}": 1.0}, sets=sets, duration=T).trace
        for joint, role in ROLES[mu].items():
            key = f"{leg}.{joint}.angle"
            d = (tr[key][-1] - tr[key][0]) - (base[key][-1] - base[key][0])
            want = 1.0 if positive[joint] == role else -1.0
            assert positive[joint] in (role, OPPOSITE[role])
            assert np.sign(d) == want and abs(d) > 1e-3, f"{mu} should produce {role} at the {joint} (moved {d:+.4f} rad)"


def test_passive_drop_settles():
    r = run_open_loop(HIND, {}, sets=["start_speed=0m/s", "LH.hip.speed=0rad/s", "RH.foot_height=3cm"], duration=1.5)
    assert r.status == "ok", r.message
    tr = r.trace
    late = tr["time"] > 1.2
    for k in tr:
        assert np.all(np.isfinite(tr[k])), k
    speeds = [np.abs(tr[k][late]).max() for k in tr if k.endswith(".speed") and k.count(".") == 2]
    assert max(speeds) < 0.5  # at rest
    assert tr["hip.z"][late].min() > 0.03  # on its feet/limits, not through the floor


STAND = {"*.AB": 0.08, "*.VL": 0.3, "*.Sol": 0.1, "*.Gas": 0.0, "*.IP": 0.05, "*.TA": 0.1, "*.PB": 0.02}
STAND_SETS = ["start_speed=0m/s", "LH.hip.speed=0rad/s", "RH.foot_height=0cm", "RH.hip=-30deg", "LH.hip=-30deg",
              "LH.ankle=-60deg", "RH.ankle=-60deg", "start_pitch=-4deg", "support_damping=5N*s/m"]


def test_tonic_activations_hold_a_standing_posture():
    r = run_open_loop(HIND, STAND, sets=STAND_SETS, duration=2.0)
    assert r.status == "ok", r.message
    tr = r.trace
    late = tr["time"] > 0.5
    h = tr["hip.z"][late]
    assert 0.18 < h.min() and h.max() < 0.215, (h.min(), h.max())
    assert h.max() - h.min() < 0.01
    assert tr["LH.contact"][late].mean() > 0.95 and tr["RH.contact"][late].mean() > 0.95
    assert tr["LH.grf"][late].mean() > 3.0 and tr["RH.grf"][late].mean() > 3.0
    # without tone the same start sits down
    r0 = run_open_loop(HIND, {}, sets=STAND_SETS, duration=2.0)
    assert r0.trace["hip.z"][-1] < h.min() - 0.03


def test_two_runs_are_bit_identical(tmp_path):
    a = run_open_loop(HIND, {"*.Sol": 0.3, "LH.IP": 0.4}, duration=0.4)
    b = run_open_loop(HIND, {"*.Sol": 0.3, "LH.IP": 0.4}, duration=0.4)
    assert a.trace.keys() == b.trace.keys()
    for k in a.trace:
        assert np.array_equal(a.trace[k], b.trace[k], equal_nan=True), k
    p = write_trace(tmp_path / "t.npz", a)
    with np.load(p, allow_pickle=False) as z:
        assert np.array_equal(z["LH.Sol.force"], a.trace["LH.Sol.force"])


def test_diverging_run_stops_with_message_and_partial_trace():
    r = run_open_loop(HIND, {"RH.IP": 1.0}, sets=["max_joint_speed=10rad/s"], duration=1.0)
    assert r.status == "diverged"
    assert "diverged at t = " in r.message and "speed" in r.message and "max_joint_speed" in r.message
    t = r.trace["time"]
    assert 0 < len(t) and t[-1] < 1.0 and t[-1] <= r.t_end
    assert np.all(np.isfinite(r.trace["LH.hip.angle"]))
    # a NaN excitation poisons the state: the run stops at the first non-finite value
    r2 = run_open_loop(HIND, {"LH.Sol": float("nan")}, duration=0.2)
    assert r2.status == "diverged" and "not finite" in r2.message
    assert r2.t_end < 0.01


def test_dt_convergence_justifies_half_a_millisecond():
    """Tonic standing with the stance leg loaded, 0.6 s: the chosen dt (0.5 ms) agrees with
    0.25 ms to within 1 mm of hip height and 1 deg of every joint; 1 ms is farther off."""
    runs = {}
    for dt in ("1ms", "0.5ms", "0.25ms"):
        r = run_open_loop(HIND, STAND, sets=STAND_SETS + [f"dt={dt}", "record_dt=1ms"], duration=0.6)
        assert r.status == "ok", (dt, r.message)
        runs[dt] = r.trace

    def err(a, b):
        n = min(len(runs[a]["time"]), len(runs[b]["time"]))
        e_h = np.abs(runs[a]["hip.z"][:n] - runs[b]["hip.z"][:n]).max()
        e_q = max(np.abs(runs[a][k][:n] - runs[b][k][:n]).max() for k in runs[a] if k.endswith(".angle") and k.count(".") == 2)
        return e_h, e_q

    h05, q05 = err("0.5ms", "0.25ms")
    h1, q1 = err("1ms", "0.25ms")
    assert h05 < 1e-3 and q05 < np.radians(1.0), (h05, np.degrees(q05))
    assert h05 <= h1 + 1e-9


def test_dart_never_puts_the_body_to_sleep():
    """DART's deactivation is off in every scenario's world (a muscle-driven body is never to
    be frozen); on a quiet tonic stand longer than DART's 0.5 s sleep delay it changes nothing."""
    import npgdsl.body.sim as S
    from npgdsl.body.scenario import load_scenario
    from npgdsl.body.world import build_world

    for name in ("hindlegs", "forelegs", "free"):
        assert build_world(load_scenario(name)).world.getDeactivationOptions().mEnabled is False
    stand = {"*.VL": 0.3, "*.Sol": 0.15, "*.AB": 0.08}
    off = run_open_loop(HIND, stand, sets=["start_speed=0m/s"], duration=0.8)
    orig = S.build_world

    def sleepy(sc):
        bw = orig(sc)
        o = bw.world.getDeactivationOptions()
        o.mEnabled = True
        bw.world.setDeactivationOptions(o)
        return bw

    S.build_world = sleepy
    try:
        on = run_open_loop(HIND, stand, sets=["start_speed=0m/s"], duration=0.8)
    finally:
        S.build_world = orig
    for k in off.trace:
        assert np.array_equal(off.trace[k], on.trace[k], equal_nan=True), k
