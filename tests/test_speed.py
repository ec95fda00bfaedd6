"""Issue 11: the PFCM (circuits/std/pfcm.circuit) against its equations, and the speed of the
half bodies monotonic in the drive (docs/speed.md)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from npgdsl.frontend import check_files
from npgdsl.run import simulate

ROOT = Path(__file__).resolve().parents[1]

PFCM_CIRCUIT = """
import "std/pfcm.circuit"
circuit Drives {
    up   = PFCM(drive = 2.5, k = 5.0, k_high = 0.8, tau = 0.2 s)   # above drive0: P -> 1 + 0.8 * 1.5 = 2.2 (k unused)
    down = PFCM(drive = 0.2, k = 2.0, k_high = 7.0, tau = 0.1 s)   # below: 1 + 2 * (-0.8) < 0, P clamps at 0 (k_high unused)
    mid  = PFCM(drive = 0.6, k = 0.5, k_high = 9.0, k_support = -1.0, k_touchdown = 0.25, tau = 0.3 s)
    ref  = PFCM(drive = 1.0, k = 3.0, k_high = 3.0)                # the reference drive: P, S, T exactly 1, R 0
}
"""


def test_pfcm_follows_its_equations(tmp_path):
    f = tmp_path / "drives.circuit"
    f.write_text(PFCM_CIRCUIT)
    r = check_files([str(f)])
    assert r.ok, r.diagnostics
    dt = 0.5e-3
    tr = simulate(r.models[0], 1.0, dt=dt)
    t = np.asarray(tr["time"])
    # tau dy/dt = k min(0, D - D0) + k_high max(0, D - D0) - y, y(0) = 0, D constant from the first
    # step: y = A (1 - exp(-t/tau)); a gain is max(0, 1 + y), the excess R is y with A = max(0, D - D0)
    cases = (("up", 2.5, {"P": 0.8, "S": 0.0, "T": 0.0}, 0.2),
             ("down", 0.2, {"P": 2.0, "S": 0.0, "T": 0.0}, 0.1),
             ("mid", 0.6, {"P": 0.5, "S": -1.0, "T": 0.25}, 0.3),
             ("ref", 1.0, {"P": 3.0, "S": 0.0, "T": 0.0}, 0.5))
    for name, drive, slopes, tau in cases:
        lag = 1.0 - np.exp(-t / tau)
        for gain, k in slopes.items():
            want = np.maximum(0.0, 1.0 + k * (drive - 1.0) * lag)
            np.testing.assert_allclose(np.asarray(tr[f"{name}.{gain}"]), want, rtol=0, atol=1e-9,
                                       err_msg=f"{name}.{gain}")
        np.testing.assert_allclose(np.asarray(tr[f"{name}.R"]), max(0.0, drive - 1.0) * lag, rtol=0, atol=1e-9,
                                   err_msg=f"{name}.R")
        np.testing.assert_array_equal(np.asarray(tr[f"{name}.D"]), drive)
    for gain in "PST":  # bit-exact at the reference drive
        assert np.all(np.asarray(tr[f"ref.{gain}"]) == 1.0)
    assert np.all(np.asarray(tr["ref.R"]) == 0.0) and np.all(np.asarray(tr["down.R"]) == 0.0)
    assert np.asarray(tr["up.P"])[-1] == pytest.approx(2.2 - 1.2 * np.exp(-5), abs=1e-9)  # steady state 1 + k_high (D - D0)
    assert np.asarray(tr["down.P"])[-1] == 0.0  # rectified
    assert np.asarray(tr["mid.S"])[-1] == pytest.approx(1.4 - 0.4 * np.exp(-1 / 0.3), abs=1e-9)  # a negative slope raises S below D0


def _speed(circuit, scenario, sets, overrides):
    from npgdsl.analysis import analyze
    from npgdsl.body.bind import body_checker
    from npgdsl.body.sim import run_circuit

    res = check_files([str(ROOT / circuit)], body_checker=body_checker(str(ROOT / "circuits/bodies/cat.yaml")))
    assert res.ok
    r, _ = run_circuit(res.models[0], scenario, sets=sets, overrides=overrides, duration=6.0, neurons=())
    assert r.status == "ok", r.message
    s = analyze(r.trace, settle=3.0)
    assert not s.fell
    return s.speed_mean


@pytest.mark.parametrize("circuit,scenario,param,drives,fixed", [
    # 6.0: past hind_drive_top, where the top terms act (docs/speed.md "The top of the range")
    ("circuits/hindlegs.circuit", "hindlegs", "hind_drive", (0.2, 1.0, 3.0, 6.0), ()),
    # the push at each drive by the paper's rule (docs/speed.md: 1.8 N*s/m x the speed it reaches)
    ("circuits/forelegs.circuit", "forelegs", "fore_drive", (0.3, 1.0, 2.0), ()),
])
def test_speed_rises_with_the_drive(circuit, scenario, param, drives, fixed):
    pushes = {0.3: "0.78N", 1.0: "1.13N", 2.0: "1.42N"} if scenario == "forelegs" else {}
    v = []
    for d in drives:
        sets = [*fixed] + ([f"push={pushes[d]}"] if pushes else [])
        v.append(_speed(circuit, scenario, sets, {param: d}))
    assert all(a + 0.03 < b for a, b in zip(v, v[1:])), f"{scenario}: speeds {v} at drives {drives}"


def test_the_fore_top_is_reached_by_a_ramp():
    """The forelegs past fore_drive_top (docs/speed.md): started at drive 2.5 and ramped to 3.5
    over 3-8 s, at the rule's push, they walk faster than at 2.5 (the top terms searched from ramp
    starts, speed_forelegs_top_ramp_tune.yaml); started at 3.5 they sit down (a start transient)."""
    from npgdsl.analysis import analyze
    from npgdsl.body.bind import body_checker
    from npgdsl.body.sim import run_circuit
    from npgdsl.events import parse_event_text

    res = check_files([str(ROOT / "circuits/forelegs.circuit")],
                      body_checker=body_checker(str(ROOT / "circuits/bodies/cat.yaml")))
    assert res.ok
    m = res.models[0]
    ramp = parse_event_text("ramp param=fore_drive from=3s to=8s value=3.5")
    r, comp = run_circuit(m, "forelegs", sets=["push=1.599N"], overrides={"fore_drive": 2.5}, duration=13.0,
                          neurons=(), events=(ramp,))
    top = analyze(r.trace, settle=10.0)
    base = analyze(run_circuit(m, "forelegs", sets=["push=1.557N"], overrides={"fore_drive": 2.5}, compiled=comp,
                               duration=6.0, neurons=())[0].trace, settle=3.0)
    direct = analyze(run_circuit(m, "forelegs", sets=["push=1.599N"], overrides={"fore_drive": 3.5}, compiled=comp,
                                 duration=3.0, neurons=())[0].trace, settle=0.5)
    assert not top.fell and not base.fell and direct.fell
    assert top.speed_mean > base.speed_mean + 0.02 and top.speed_mean > 0.88, (top.speed_mean, base.speed_mean)
    assert abs(top.phase_left_right - 0.5) < 0.1


def test_a_synergy_drive_that_is_not_a_neuron_is_a_diagnostic(tmp_path):
    """`synergy ... drive PATH`: PATH is resolved like any neuron reference, with its place."""
    src = (ROOT / "circuits/hindlegs.circuit").read_text()
    assert "end drive pfcm.P {" in src
    bad = tmp_path / "hind.circuit"
    bad.write_text(src.replace("end drive pfcm.P {", "end drive pfcm.Q {", 1))
    r = check_files([str(bad)])
    assert not r.ok
    d = r.diagnostics[0]
    assert d.code == "E012" and "no member 'Q'" in d.message
    line = src.splitlines().index(next(x for x in src.splitlines() if "end drive pfcm.P {" in x)) + 1
    assert d.span.line == line


TOP_CIRCUIT = """
import "std/pfcm.circuit"
import "std/neurons.circuit"
circuit Top {
    hi  = PFCM(drive = 4.5, drive_top = 3.0, tau = 0.2 s)   # X -> 1.5 (1 - exp(-t/0.2 s))
    lo  = PFCM(drive = 2.5, drive_top = 3.0)                # below drive_top: X exactly 0
    on  = Tonic(1)
    off = Tonic(0)
    # the hold: leg A in its flexor phase (unsupported) -> B's lift-off unit inhibited by w X
    tA  = Interneuron(0.1, 1, 10 ms)
    swing = DriveHold(extensor = off, flexor = on, touch = off, excess = hi.X, target = tA, w = 2.0)
    # leg A in its extensor phase, not yet landed: still unsupported
    tB  = Interneuron(0.1, 1, 10 ms)
    early = DriveHold(extensor = on, flexor = off, touch = off, excess = hi.X, target = tB, w = 2.0)
    # leg A landed in its extensor phase: supported, no hold
    tC  = Interneuron(0.1, 1, 10 ms)
    landed = DriveHold(extensor = on, flexor = off, touch = on, excess = hi.X, target = tC, w = 2.0)
    # below drive_top: no hold although A swings
    tD  = Interneuron(0.1, 1, 10 ms)
    below = DriveHold(extensor = off, flexor = on, touch = off, excess = lo.X, target = tD, w = 2.0)
    # a landing in a swing that has lasted 100 ms ends the swing: NF_F inhibited, T2_F excited, by w X
    nf  = Interneuron(0.1, 1, 10 ms)         # stands for NF_F (a Sensory needs a body signal)
    t2  = Interneuron(0.1, 1, 10 ms)
    land = DriveLanding(flexor = on, touch = on, excess = hi.X, nf = nf, t2 = t2, delay = 100 ms, w = 3.0)
    nf0 = Interneuron(0.1, 1, 10 ms)
    t20 = Interneuron(0.1, 1, 10 ms)
    land0 = DriveLanding(flexor = on, touch = on, excess = lo.X, nf = nf0, t2 = t20, delay = 100 ms, w = 3.0)
}
"""


def test_the_top_terms_follow_their_equations(tmp_path):
    """The PFCM's X (the drive's excess over drive_top), the hold (std/pfcm.circuit DriveHold) and the
    landing rule (DriveLanding): each against its equation, and exactly 0 below drive_top. A unit reads
    its inputs' outputs of the step before (hence the one-step shifts)."""
    f = tmp_path / "top.circuit"
    f.write_text(TOP_CIRCUIT)
    r = check_files([str(f)])
    assert r.ok, r.diagnostics
    dt = 0.5e-3
    tr = simulate(r.models[0], 0.5, dt=dt, record=["*", "*.xm", "*.xp"])
    t = np.asarray(tr["time"])
    x = 1.5 * (1.0 - np.exp(-t / 0.2))                       # tau dX/dt = max(0, D - D_top) - X
    np.testing.assert_allclose(np.asarray(tr["hi.X"]), x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.asarray(tr["hi.R"]), 3.5 * (1.0 - np.exp(-t / 0.2)), rtol=0, atol=1e-9)
    assert np.all(np.asarray(tr["lo.X"]) == 0.0) and np.asarray(tr["lo.R"])[-1] > 0.9  # R acts from drive0 (1)
    X = np.asarray(tr["hi.X"])
    # unsupported = flexor or (extensor and not loaded); loaded latches the touch in the extensor phase
    np.testing.assert_array_equal(np.asarray(tr["swing.unsupported"])[1:], 1.0)
    np.testing.assert_array_equal(np.asarray(tr["early.unsupported"])[1:], 1.0)
    np.testing.assert_array_equal(np.asarray(tr["landed.unsupported"])[2:], 0.0)
    # hold = unsupported x X
    for name in ("swing", "early", "landed", "below"):
        u = np.asarray(tr[f"{name}.unsupported"])
        ex = X if name != "below" else np.asarray(tr["lo.X"])
        np.testing.assert_allclose(np.asarray(tr[f"{name}.hold"])[1:], u[:-1] * ex[:-1], rtol=0, atol=1e-12)
    assert np.all(np.asarray(tr["below.hold"]) == 0.0)
    # the target's inhibitory state: tau dxm/dt = w hold - xm, clamped at 1 (w 2, hold -> 1.4: saturates)
    assert np.asarray(tr["tA.xm"])[-1] == 1.0 and np.asarray(tr["tB.xm"])[-1] == 1.0
    assert np.all(np.asarray(tr["tC.xm"])[200:] < 1e-6)    # the landed case: the first step's hold decays
    assert np.all(np.asarray(tr["tD.xm"]) == 0.0) and np.all(np.asarray(tr["tD.xp"]) == 0.0)
    # landing: clock = 1 once the flexor phase has lasted 100 ms; landed = touch x clock; end = landed x X
    clock = np.asarray(tr["land.clock"])
    assert np.all(clock[t < 0.1 - dt] == 0.0) and np.all(clock[t > 0.1 + 2 * dt] == 1.0)
    landed = np.asarray(tr["land.landed"])
    np.testing.assert_array_equal(landed[1:], clock[:-1])
    np.testing.assert_allclose(np.asarray(tr["land.end"])[1:], landed[:-1] * X[:-1], rtol=0, atol=1e-12)
    assert np.all(np.asarray(tr["land0.end"]) == 0.0)
    assert np.all(np.asarray(tr["t20.xp"]) == 0.0) and np.all(np.asarray(tr["nf0.xm"]) == 0.0)
    # w = 3: T2_F excited (xp -> 3 end) and NF_F inhibited (xm -> 3 end, clamped at 1)
    assert np.asarray(tr["t2.xp"])[-1] > 3.0 and np.asarray(tr["nf.xm"])[-1] == 1.0
