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
    up   = PFCM(drive = 2.5, k = 0.8, tau = 0.2 s)    # P -> 1 + 0.8 * 1.5 = 2.2
    down = PFCM(drive = 0.2, k = 2.0, tau = 0.1 s)    # 1 + 2 * (-0.8) < 0: P clamps at 0
    ref  = PFCM(drive = 1.0)                          # the reference drive: P exactly 1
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
    # tau dy/dt = k (D - D0) - y, y(0) = 0, D constant from the first step: y = A (1 - exp(-t/tau))
    for name, drive, k, tau in (("up", 2.5, 0.8, 0.2), ("down", 0.2, 2.0, 0.1), ("ref", 1.0, 1.0, 0.5)):
        a = k * (drive - 1.0)
        want = np.maximum(0.0, 1.0 + a * (1.0 - np.exp(-t / tau)))
        got = np.asarray(tr[f"{name}.P"])
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9, err_msg=name)
        np.testing.assert_array_equal(np.asarray(tr[f"{name}.D"]), drive)
    assert np.all(np.asarray(tr["ref.P"]) == 1.0)  # bit-exact at the reference drive
    assert np.asarray(tr["up.P"])[-1] == pytest.approx(2.2 - 1.2 * np.exp(-5), abs=1e-9)  # 1 + k (D - D0) at 5 tau; steady state 1 + k (D - D0)
    assert np.asarray(tr["down.P"])[-1] == 0.0  # rectified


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
    ("circuits/hindlegs.circuit", "hindlegs", "hind_drive", (0.2, 1.0, 2.0), ()),
    # the push at each drive by the paper's rule (docs/speed.md: 1.8 N*s/m x the speed it reaches)
    ("circuits/forelegs.circuit", "forelegs", "fore_drive", (0.3, 1.0, 2.0), ()),
])
def test_speed_rises_with_the_drive(circuit, scenario, param, drives, fixed):
    pushes = {0.3: "0.78N", 1.0: "1.13N", 2.0: "1.42N"} if scenario == "forelegs" else {}
    v = []
    for d in drives:
        sets = [*fixed] + ([f"push={pushes[d]}"] if pushes else [])
        v.append(_speed(circuit, scenario, sets, {param: d}))
    assert v[0] + 0.03 < v[1] < v[2] - 0.03, f"{scenario}: speeds {v} at drives {drives}"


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
