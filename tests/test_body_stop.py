"""The scenario parameter stop_height: a body run ends once a girdle's joint line is below it (a
fallen body; sweeps and tuning need not simulate the rest), and says so; a run that stays up is
the run without it, bit for bit."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from npgdsl.analysis import analyze
from npgdsl.body.bind import body_checker
from npgdsl.body.scenario import load_scenario
from npgdsl.body.sim import STOP_CHECK, run_circuit
from npgdsl.frontend import check_files
from npgdsl.run import compile_model

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def hind():
    sc = load_scenario("hindlegs")
    m = check_files([str(ROOT / "circuits" / "hindlegs.circuit")], body_checker=body_checker(sc.body, sc.legs)).models[0]
    return m, compile_model(m)


def _run(hind, sets, duration=4.0):
    m, comp = hind
    sc = load_scenario("hindlegs", sets)
    res, _ = run_circuit(m, sc, compiled=comp, duration=duration, overrides=sc.circuit_overrides(m))
    return res


def test_a_run_stops_where_a_girdle_goes_below_stop_height(hind):
    # the support 3.7 cm lower: the hind legs sit down (the hips reach 0.129 m at 1.24 s)
    low = _run(hind, ["support_height=0.2m", "stop_height=0.16m"])
    assert low.status == "ok"
    st = low.meta["stopped"]
    assert st["girdle"] == "hip" and st["z"] < 0.16 and st["stop_height"] == 0.16
    t = low.trace["time"]
    assert t[-1] < 4.0 - 1.0 and abs(t[-1] - st["t"]) < 1e-9
    # it stopped at the first check after the hips passed 0.16 m (the run without the stop)
    full = _run(hind, ["support_height=0.2m"])
    below = full.trace["time"][np.argmax(full.trace["hip.z"] < 0.16)]
    assert below <= t[-1] <= below + STOP_CHECK + 1e-9
    n = len(t)
    for k in ("hip.z", "trunk.x", "LH.contact", "LH.grf"):  # the same run up to the stop
        assert np.array_equal(low.trace[k], full.trace[k][:n]), k
    # the analysis calls it a fall, in the window or (as here) before it
    s = analyze(low.trace, settle=2.0, meta=low.meta)
    assert s.fell and s.fall_time == pytest.approx(st["t"]) and "stop_height" in s.fall_reason
    s = analyze(low.trace, settle=0.5, meta=low.meta)
    assert s.fell and s.fall_time <= st["t"]


def test_a_run_that_stays_up_is_the_run_without_it(hind):
    a = _run(hind, ["stop_height=0.12m"], duration=2.5)
    b = _run(hind, [], duration=2.5)
    assert "stopped" not in a.meta and a.steps == b.steps
    for k in b.trace:
        assert np.array_equal(a.trace[k], b.trace[k], equal_nan=True), k


def test_a_tune_run_reports_its_planned_duration_and_the_stop(tmp_path):
    from npgdsl.sweep.spec import load_tune
    from npgdsl.sweep.target import runtime_for

    p = tmp_path / "t.yaml"
    p.write_text("""\
tune: stop
target: hindlegs
duration: 4 s
settle: 0.5 s
set: {stop_height: 0.16 m}
parameters:
  support_height: {low: 0.19 m, high: 0.25 m, start: 0.2 m}
objective:
  expr: "(duration - fall_time) if fell else 0"
generations: 1
""")
    plan = load_tune(p)
    rt = runtime_for(plan.info.spec(plan.settle))
    (_, _, _, job), = plan.battery_jobs(plan.decode(plan.x0))
    r = rt.run(job)
    m = r["metrics"]
    assert r["status"] == "ok" and m["stopped"] and m["fell"]
    assert m["duration"] == 4.0 and m["sim_time"] < 2.0
    assert plan.value([(r["status"], m)])[0] == pytest.approx(4.0 - m["fall_time"])


def test_the_python_loop_stops_where_the_native_loop_does(hind, monkeypatch):
    import npgdsl.body.sim as S

    nat = _run(hind, ["support_height=0.2m", "stop_height=0.16m"])
    monkeypatch.setattr(S, "NATIVE_LOOP", False)
    py = _run(hind, ["support_height=0.2m", "stop_height=0.16m"])
    assert py.meta["loop"] == "python" and nat.meta["loop"] == "native"
    assert py.meta["stopped"] == nat.meta["stopped"] and py.steps == nat.steps
    assert np.array_equal(py.trace["hip.z"], nat.trace["hip.z"])


def test_stop_tilt_ends_a_run_on_its_side():
    """stop_tilt: the run ends once the trunk's |roll| or |pitch| passes it (the whole cat with a
    settle rule at 1 rolls over in its first stride, docs/quadruped.md #67)."""
    sc = load_scenario("cat", ["stop_tilt=20deg"])
    m = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs)).models[0]
    comp = compile_model(m)
    ov = {**sc.circuit_overrides(m), "coord_settle_hind": 1.0}
    res, _ = run_circuit(m, sc, compiled=comp, duration=3.0, overrides=ov)
    st = res.meta["stopped"]
    assert st["angle"] in ("roll", "pitch") and abs(st["value"]) > np.radians(20)
    full, _ = run_circuit(m, load_scenario("cat"), compiled=comp, duration=3.0, overrides=ov)
    k = f"trunk.{st['angle']}"
    past = full.trace["time"][np.argmax(np.abs(full.trace[k]) > np.radians(20))]
    assert past <= res.trace["time"][-1] <= past + STOP_CHECK + 1e-9
    s = analyze(res.trace, settle=0.2, meta=res.meta)
    assert s.fell and s.fall_time <= st["t"] + 1e-9
