"""Issue 10: the whole cat (scenario `cat`, circuits/cat_walk.circuit): it does not fall in its
first seconds, and the per-leg state neurons other legs read do what they say."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from npgdsl.body.bind import body_checker
from npgdsl.body.scenario import load_scenario
from npgdsl.body.sim import run_circuit
from npgdsl.frontend import check_files

ROOT = Path(__file__).resolve().parents[1]
LEGS = ("LH", "RH", "LF", "RF")
T = 2.5  # s: issue 10's short-run check (2-3 s)


def _run_cat(duration: float = T, **sets):
    """The `cat` scenario as committed, with circuit values `sets` over its own; records the four
    legs' controllers, their LegStates and their RollLegs. (out, compiled, scenario, overrides)."""
    sc = load_scenario("cat")
    res = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs))
    assert res.ok, [d.headline() for d in res.diagnostics]
    (m,) = res.models
    ov = {**sc.circuit_overrides(m), **sets}
    keep = tuple(f"{p}{l}." for l in LEGS for p in ("s", "")) + ("lat.",)
    out, comp = run_circuit(m, sc, duration=duration, overrides=ov, neurons=keep)
    assert out.status == "ok", out.message
    return out, comp, sc, ov


@pytest.fixture(scope="module")
def cat_run():
    return _run_cat()[:3]


def test_the_cat_does_not_fall_in_its_first_seconds(cat_run):
    out, _, _ = cat_run
    tr = out.trace
    assert out.meta["scenario"] == "cat"
    # no fall: both girdles' joint lines above 15 cm, roll and pitch within 25 deg
    assert tr["hip.z"].min() > 0.15 and tr["shoulder.z"].min() > 0.15
    assert np.abs(tr["trunk.roll"]).max() < math.radians(25)
    assert np.abs(tr["trunk.pitch"]).max() < math.radians(25)
    # it walks forward, every leg steps
    t = tr["time"]
    late = t > 1.0
    speed = (tr["trunk.x"][late][-1] - tr["trunk.x"][late][0]) / (t[late][-1] - t[late][0])
    assert 0.3 < speed < 0.9
    for leg in LEGS:
        h = tr[f"{leg}.npg.flexor.H"]
        onsets = np.flatnonzero((h[1:] >= 0.5) & (h[:-1] < 0.5))
        assert len(onsets) >= 2, leg


def test_leg_state_neurons(cat_run):
    out, comp, sc = cat_run
    tr = out.trace
    vals = comp.arrays(sc.circuit_overrides(comp.model))[0]
    delay = vals["coord_swing_delay"]
    dt = tr["time"][1] - tr["time"][0]
    for leg in LEGS:
        e = tr[f"{leg}.npg.extensor.H"] >= 0.5
        f = tr[f"{leg}.npg.flexor.H"] >= 0.5
        loaded = tr[f"s{leg}.loaded"]
        uns = tr[f"s{leg}.unsupported"]
        # the latch: only in the extensor phase (one step of the synchronous update allowed)
        assert np.all(loaded[1:][~e[:-1] & ~e[1:]] == 0.0), leg
        assert loaded.max() == 1.0, leg
        # unsupported = flexor phase, or extensor phase before the latch (one step late)
        want = (f[:-1] | (e[:-1] & (loaded[:-1] < 0.5))).astype(float)
        assert np.mean(uns[1:] == want) > 0.99, leg
        # swing_long: on once the flexor phase has lasted the delay
        sl = tr[f"s{leg}.swing_long"]
        on = np.flatnonzero((f[1:]) & (~f[:-1])) + 1
        for k in on:
            if k + int(delay / dt) + 5 < len(sl) and f[k:k + int(delay / dt) + 5].all():
                assert sl[k + int(0.8 * delay / dt)] == 0.0, leg
                assert sl[k + int(delay / dt) + 4] == 1.0, leg


def test_the_free_scenario_still_runs():
    sc = load_scenario("free")
    res = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs))
    assert res.ok
    out, _ = run_circuit(res.models[0], sc, duration=0.2, neurons=())
    assert out.status == "ok" and "trunk.roll" in out.trace


def _lagged_product(out, prod) -> bool:
    """A VariableGain's output is its inputs' product one simulation step (dt 0.5 ms) earlier,
    i.e. half a recorded step (1 ms): compare with the midpoint of two recorded samples, away
    from the phase switches (98 % of the samples)."""
    mid = 0.5 * (prod[1:] + prod[:-1])
    return float(np.mean(np.abs(out[1:] - mid) < 0.02)) > 0.98


@pytest.fixture(scope="module")
def cat_run_unload():
    """The cat with coord_unload_force 4 N: with the tuned 6.1 N a fore paw need not carry 1.5 x
    that in the first seconds, and the latch under test would never be set."""
    return _run_cat(coord_unload_force=4.0)


def test_unloading_trigger_neurons(cat_run_unload):
    """RollLeg's `unloaded` (the lift-off-on-unloading rule's input, `coord_lift`): the paw has
    carried more than 1.5 x coord_unload_force in this extensor phase (`bore`) and now carries
    less than coord_unload_force (`light`); 0 in the flexor phase."""
    out, comp, sc, ov = cat_run_unload
    tr = out.trace
    vals = comp.arrays(ov)[0]
    f0 = vals["coord_unload_force"]
    assert f0 == 4.0
    for leg in LEGS:
        e = tr[f"{leg}.npg.extensor.H"] >= 0.5
        bore, light, unl = tr[f"lat.{leg}.bore"], tr[f"lat.{leg}.light"], tr[f"lat.{leg}.unloaded"]
        assert _lagged_product(unl, bore * light), leg
        # bore only in the extensor phase (one step of the synchronous update allowed), and it is set
        assert np.all(bore[1:][~e[:-1] & ~e[1:]] == 0.0), leg
        assert bore.max() == 1.0, leg
        # light: near 0 well above the load threshold (its 5 ms sensor lag aside: touchdown transients)
        heavy = tr[f"{leg}.grf"] > 1.5 * f0
        assert heavy.sum() > 100 and np.mean(light[heavy] < 0.2) > 0.95, leg
        assert light.max() > 0.5, leg


def test_catch_neurons():
    """RollLeg's `catch` (coord_catch_*): the trunk falling toward the leg's side (roll beyond
    coord_catch_roll) x the flexor phase; 0 for the other side's legs."""
    sc = load_scenario("cat")
    res = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs))
    (m,) = res.models
    ov = {**sc.circuit_overrides(m), "coord_catch_kp": 40.0, "coord_catch_roll": 0.01}
    out, _ = run_circuit(m, sc, duration=1.5, overrides=ov, neurons=("lat.", "LH.npg.", "RH.npg.", "LF.npg.", "RF.npg."))
    tr = out.trace
    roll = tr["trunk.roll"]
    seen = 0
    for leg, side in (("LH", 1), ("RH", -1), ("LF", 1), ("RF", -1)):
        f = tr[f"{leg}.npg.flexor.H"]
        fin, c = tr[f"lat.{leg}.fall_in"], tr[f"lat.{leg}.catch"]
        assert _lagged_product(c, fin * f), leg
        # falling away from this side (roll of the other sign beyond 2 deg, sensor lag aside): no catch
        away = side * roll > math.radians(2)
        assert np.all(fin[away] < 0.05), leg
        seen += int((c > 0.5).any())
    assert seen >= 1  # the rule acted on some swing leg in this run


def test_placement_hold_gates_the_placement_by_the_unsupported_time():
    """roll_place_hold (docs/quadruped.md #45): at 1 the placement pathways (roll-driven sw_*,
    velocity-driven pl_*) are gated by the leg's `unsupported` (the flexor phase and the extensor
    phase until the paw is loaded), at 0 by the flexor phase alone; so at 1 they act in the
    extensor phase before touchdown, and at 0 they do not."""
    for hold in (1.0, 0.0):
        tr = _run_cat(1.5, roll_place_hold=hold)[0].trace
        acted_before_touchdown = 0
        for leg in LEGS:
            f = tr[f"{leg}.npg.flexor.H"]
            uns = tr[f"s{leg}.unsupported"]
            gate = f * (1.0 - hold) + uns * hold
            for sig, gated in (("up", "sw_up"), ("down", "sw_dn"), ("to_l", "pl_l"), ("to_r", "pl_r")):
                s, g = tr[f"lat.{leg}.{sig}"], tr[f"lat.{leg}.{gated}"]
                assert _lagged_product(g, s * gate), (hold, leg, gated)
            # the extensor phase before touchdown: flexor off, unsupported on (away from the switches)
            pre = (f[1:] < 0.5) & (f[:-1] < 0.5) & (uns[1:] == 1.0) & (uns[:-1] == 1.0)
            sw = tr[f"lat.{leg}.sw_up"][1:] + tr[f"lat.{leg}.sw_dn"][1:]
            acted_before_touchdown += int(np.sum(sw[pre] > 1e-3))
            if hold == 0.0:
                assert np.all(sw[pre] == 0.0), leg
        if hold == 1.0:
            assert acted_before_touchdown > 20


def test_release_frees_the_foreleg_of_its_load_vetoes():
    """coord_release (docs/quadruped.md #57): once a hind leg has been in its flexor phase for
    coord_release_delay (LegState.swing_release), relL/relR = that clock x coord_release inhibit the
    ipsilateral foreleg's load sensors, the paper's NF_E and the unloading rule's paw `hold`: at a
    weight >= 1 both are silent from 5 ms (their time constant) after the clock fires until it ends."""
    w, delay = 1.5, 0.12
    sc = load_scenario("cat")
    res = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs))
    (m,) = res.models
    ov = {**sc.circuit_overrides(m), "coord_release": w, "coord_release_delay": delay}
    out, _ = run_circuit(m, sc, duration=1.2, overrides=ov,
                         neurons=("rel", "sLH.", "sRH.", "LH.npg.", "RH.npg.", "LF.npg.", "RF.npg.", "lat.LF.", "lat.RF."))
    assert out.status == "ok", out.message
    tr = out.trace
    t = tr["time"]
    fired = 0
    for hind, fore, rel in (("LH", "LF", "relL"), ("RH", "RF", "relR")):
        clock, f = tr[f"s{hind}.swing_release"], tr[f"{hind}.npg.flexor.H"] >= 0.5
        # the clock: on only in the flexor phase, after it has lasted the delay
        # (the walk start carries the clocks' time: a flexor phase under way at t = 0 may have fired
        # already; take the first onset inside the run)
        onsets = np.flatnonzero(f[1:] & ~f[:-1]) + 1
        assert len(onsets) > 0, hind
        on = np.flatnonzero(clock > 0.5)
        on = on[on > onsets[0]]
        assert len(on) > 0, hind
        first = on[0]
        start = onsets[onsets <= first][-1]
        assert t[first] - t[start] >= delay - 2e-3, hind
        assert _lagged_product(tr[rel], clock * w), rel
        # 10 ms into the clock's on-time (two sensor time constants), both load sensors are silent
        settled = np.zeros_like(clock, dtype=bool)
        run = (clock > 0.5)
        for k in np.flatnonzero(run):
            if k >= 10 and run[k - 10:k + 1].all():
                settled[k] = True
        assert settled.sum() > 20, hind
        assert np.all(tr[f"{fore}.npg.extensor.NF"][settled] == 0.0), fore
        assert np.all(tr[f"lat.{fore}.hold"][settled] == 0.0), fore
        fired += 1
    assert fired == 2


def test_settle_rule_holds_a_hind_leg_down_until_the_other_has_settled():
    """coord_settle_hind (docs/quadruped.md #67, #68): LegState.settled turns on coord_settle_delay
    after the touchdown latch `loaded` (and off with it); while the other hind leg is loaded but not
    yet settled, a hind leg's lift-off unit (extensor T2) is inhibited by the weight, so at a strong
    weight no hind leg lifts off (its extensor phase ends) inside such a window; at 0 it does."""
    delay = 0.1

    def liftoffs_in_unsettled_windows(w):
        out, _, _, _ = _run_cat(1.6, coord_settle_hind=w, coord_settle_delay=delay)
        tr = out.trace
        t = tr["time"]
        n, checked = 0, 0
        for leg, other in (("LH", "RH"), ("RH", "LH")):
            loaded, settled = tr[f"s{other}.loaded"] > 0.5, tr[f"s{other}.settled"] > 0.5
            assert not np.any(settled & ~loaded), other
            # the clock: on exactly `delay` after each onset of the latch that lasts that long
            ons = np.flatnonzero(loaded[1:] & ~loaded[:-1]) + 1
            for k in ons:
                after = np.flatnonzero(settled[k:])
                if len(after) and loaded[k:k + after[0] + 1].all():
                    assert abs(t[k + after[0]] - t[k] - delay) < 2.5e-3, (other, t[k])
                    checked += 1
            ext = tr[f"{leg}.npg.extensor.H"] >= 0.5
            ends = np.flatnonzero(ext[:-1] & ~ext[1:]) + 1  # lift-off commands (E -> F)
            # inside a window (10 ms in: the T2 unit's time constant), not at its edge
            unsettled = loaded & ~settled
            inner = np.array([unsettled[max(0, k - 20):k + 1].all() for k in range(len(t))])
            n += int(inner[ends].sum())
        assert checked >= 1
        return n

    assert liftoffs_in_unsettled_windows(0.0) >= 1  # the trot lifts a hind leg 20-23 ms after the other is loaded
    assert liftoffs_in_unsettled_windows(3.0) == 0


def test_speed_placement_reads_the_forward_speed():
    """coord_speed_place (std/coordination.circuit SpeedPlace, docs/quadruped.md #58): `fast` is
    the trunk's forward velocity above coord_speed_ref, low-passed with coord_speed_tau and
    saturating at 1 (eq. 3 with K_p = coord_speed_gain); `place` = fast x the leg's unsupported."""
    ref, gain, tau = 0.5, 10.0, 0.2
    sc = load_scenario("cat")
    res = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs))
    (m,) = res.models
    ov = {**sc.circuit_overrides(m), "coord_speed_place": 0.3, "coord_speed_ref": ref,
          "coord_speed_gain": gain, "coord_speed_tau": tau}
    out, _ = run_circuit(m, sc, duration=2.0, overrides=ov, neurons=("place.", "sLH.", "sRH.", "sLF.", "sRF."))
    assert out.status == "ok", out.message
    tr = out.trace
    t = tr["time"]
    v = np.cos(tr["trunk.yaw"]) * tr["trunk.vx"] + np.sin(tr["trunk.yaw"]) * np.gradient(tr["trunk.y"], t)
    # the sensor's state, integrated offline from the trace's forward velocity (exponential Euler)
    xp = np.zeros_like(t)
    for k in range(1, len(t)):
        e = math.exp(-(t[k] - t[k - 1]) / tau)
        xp[k] = xp[k - 1] * e + gain * (v[k - 1] - ref) * (1 - e)
    want = np.clip(xp, 0.0, 1.0)
    for leg in LEGS:
        fast, place, uns = tr[f"place.{leg}.fast"], tr[f"place.{leg}.place"], tr[f"s{leg}.unsupported"]
        assert np.all((fast >= 0) & (fast <= 1)), leg
        assert np.median(np.abs(fast - want)[t > 0.5]) < 0.02, leg
        assert fast.max() > 0.3 and fast.min() < 0.05, leg  # it moved through its range in this run
        assert _lagged_product(place, fast * uns), leg
