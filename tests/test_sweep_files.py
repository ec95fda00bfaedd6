"""Sweep and tune files: bad files get located, clear errors; expressions are safe; plans are right."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from npgdsl.errors import UserError
from npgdsl.sweep.expr import ExprError, Missing, parse_expr
from npgdsl.sweep.spec import load_sweep, load_tune, run_id
from npgdsl.sweep.summary import fictive_summary

ROOT = Path(__file__).resolve().parents[1]

SWEEP = """\
sweep: t
target: fictive
duration: 2 s
parameters:
  npg.extensor.T1.tau: {range: {start: 100 ms, stop: 200 ms, num: 3}}
  h_to_t1: [1.5, 1.7]
metrics: [period, duty]
"""

TUNE = """\
tune: t
target: fictive
duration: 2 s
parameters:
  npg.extensor.T1.tau: {low: 50 ms, high: 400 ms}
objective:
  expr: "abs(period - 0.6)"
generations: 2
"""


def _write(tmp_path, text, name="f.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _err(fn, path) -> UserError:
    with pytest.raises(UserError) as ei:
        fn(path)
    return ei.value


def _located(e: UserError, path: Path, line: int) -> None:
    assert re.search(rf"{re.escape(str(path))}:{line}:\d+:", str(e)), str(e)


def test_good_sweep_plan(tmp_path):
    plan = load_sweep(_write(tmp_path, SWEEP))
    assert len(plan.runs) == 6
    taus = sorted({r.params["npg.extensor.T1.tau"] for r in plan.runs})
    assert taus == pytest.approx([0.1, 0.15, 0.2])
    assert len({r.run_id for r in plan.runs}) == 6
    # the id is a stable hash of the parameters
    r = plan.runs[0]
    assert r.run_id == run_id(r.values, plan.duration)
    assert load_sweep(_write(tmp_path, SWEEP, "g.yaml")).runs[0].run_id == r.run_id


def test_random_parameters_are_seeded(tmp_path):
    text = SWEEP.replace("  h_to_t1: [1.5, 1.7]\n", "  h_to_t1: {random: {low: 1.4, high: 2.0}}\n") + "samples: 4\nseed: 7\n"
    a = load_sweep(_write(tmp_path, text, "a.yaml"))
    b = load_sweep(_write(tmp_path, text, "b.yaml"))
    c = load_sweep(_write(tmp_path, text.replace("seed: 7", "seed: 8"), "c.yaml"))
    assert len(a.runs) == 12
    assert [r.run_id for r in a.runs] == [r.run_id for r in b.runs]
    assert [r.run_id for r in a.runs] != [r.run_id for r in c.runs]
    assert all(1.4 <= r.params["h_to_t1"] <= 2.0 for r in a.runs)


@pytest.mark.parametrize("bad, line, code, words", [
    (SWEEP.replace("h_to_t1: [1.5", "h_to_tl: [1.5"), 6, "S012", ["unknown parameter 'h_to_tl'", "did you mean 'h_to_t1'"]),
    (SWEEP.replace("metrics: [period, duty]", "metrics: [period, dutty]"), 7, "S013", ["unknown metric 'dutty'", "did you mean 'duty'"]),
    (SWEEP.replace("parameters:", "paramters:"), 4, "S010", ["unknown key 'paramters'", "did you mean 'parameters'"]),
    (SWEEP.replace("start: 100 ms", "start: 100"), 5, "S011", ["bare number", "time"]),
    (SWEEP.replace("h_to_t1: [1.5, 1.7]", "h_to_t1: {random: {low: 2.0, high: 1.5}}") + "samples: 3\n", 6, "S014",
     ["low", "below high"]),
    (SWEEP.replace("num: 3", "num: 0"), 5, "S011", ["num"]),
    (SWEEP.replace("target: fictive", "target: fictiv"), 2, "S020", ["no such target", "fictive"]),
    (SWEEP.replace("h_to_t1: [1.5, 1.7]", "h_to_t1: {grid: [1.5], range: {start: 1, stop: 2, num: 2}}"), 6, "S011",
     ["exactly one of"]),
    (SWEEP.replace("parameters:", "design: one-at-a-time\nparameters:").replace(
        "h_to_t1: [1.5, 1.7]", "h_to_t1: {random: {low: 1.4, high: 2.0}}") + "samples: 3\n", 7, "S011",
     ["'h_to_t1' is drawn at random", "one-at-a-time", "give it a grid or a range"]),
    (SWEEP.replace("parameters:", "design: one-at-a-tme\nparameters:"), 4, "S011", ["one-at-a-time"]),
    (SWEEP.replace("h_to_t1: [1.5, 1.7]", "h_to_t1: {scale: []}"), 6, "S011", ["an empty scale"]),
    (SWEEP.replace("h_to_t1: [1.5, 1.7]", "h_to_t1: {add: [1 s]}"), 6, "S011", ["h_to_t1"]),
    (SWEEP.replace("h_to_t1: [1.5, 1.7]", "h_to_t1: {scale: [2]}") + "set: {h_to_t1: 0}\n", 6, "S014",
     ["is 0 in the target", "`add`"]),
])
def test_bad_sweep_files(tmp_path, bad, line, code, words):
    p = _write(tmp_path, bad)
    e = _err(load_sweep, p)
    assert e.code == code, str(e)
    _located(e, p, line)
    for w in words:
        assert w in str(e), str(e)


@pytest.mark.parametrize("bad, line, code, words", [
    (TUNE.replace("{low: 50 ms, high: 400 ms}", "{low: 400 ms, high: 50 ms}"), 5, "S014", ["below high"]),
    (TUNE.replace("{low: 50 ms, high: 400 ms}", "{low: 50 ms, high: 400 ms, start: 1 s}"), 5, "S014", ["outside"]),
    (TUNE.replace("{low: 50 ms, high: 400 ms}", "{low: -1 ms, high: 400 ms, log: true}"), 5, "S014", ["positive"]),
    (TUNE.replace("npg.extensor.T1.tau:", "npg.extensor.T1.tauu:"), 5, "S012", ["did you mean 'npg.extensor.T1.tau'"]),
    (TUNE.replace("abs(period - 0.6)", "abs(perod - 0.6)"), 7, "S011", ["unknown metric 'perod'", "period"]),
    (TUNE.replace("abs(period - 0.6)", "__import__('os').system('true')"), 7, "S011", ["unknown function"]),
    (TUNE.replace("abs(period - 0.6)", "period.__class__"), 7, "S011", ["unknown metric"]),
    (TUNE.replace("abs(period - 0.6)", "period + 'x'"), 7, "S011", ["only numbers"]),
    (TUNE + "battery:\n  - {name: a, set: {support_height: 1 cm}}\n", 10, "S012", ["unknown parameter 'support_height'"]),
    (TUNE.replace("generations: 2", "generations: 0"), 8, "S011", ["greater than or equal to 1"]),
])
def test_bad_tune_files(tmp_path, bad, line, code, words):
    p = _write(tmp_path, bad)
    e = _err(load_tune, p)
    assert e.code == code, str(e)
    _located(e, p, line)
    for w in words:
        assert w in str(e), str(e)


def test_body_target_parameter_table(tmp_path):
    text = """\
sweep: b
target: hindlegs
duration: 1 s
settle: 0.5 s
parameters:
  support_hieght: [0.23 m]
"""
    p = _write(tmp_path, text)
    e = _err(load_sweep, p)
    assert e.code == "S012" and "did you mean 'support_height'" in str(e)
    plan = load_sweep(_write(tmp_path, text.replace("hieght", "height") + "metrics: [speed_mean, legs.LH.duty_factor]\n",
                             "ok.yaml"))
    assert plan.info.kind == "body" and plan.runs[0].params == {"support_height": pytest.approx(0.23)}
    p3 = _write(tmp_path, text.replace("hieght", "height") + "metrics: [legs.LF.duty_factor]\n", "lf.yaml")
    assert _err(load_sweep, p3).code == "S013"  # the hind-leg scenario has no LF
    p4 = _write(tmp_path, text.replace("support_hieght: [0.23 m]", "support_height: [0.23 s]"), "unit.yaml")
    assert "length" in str(_err(load_sweep, p4))


def test_cli_reports_bad_file(tmp_path):
    p = _write(tmp_path, SWEEP.replace("h_to_t1: [1.5", "h_to_tl: [1.5"))
    r = subprocess.run([sys.executable, "-m", "npgdsl.cli", "sweep", str(p), "--out", str(tmp_path / "o")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stderr
    assert "error[S012]" in r.stderr and f"{p}:6:" in r.stderr and "Traceback" not in r.stderr


def test_expressions():
    e = parse_expr("abs(speed_mean - 0.6) + 2 * fell + max(0, legs.LH.cycle_period_cv - 0.05) ** 2")
    assert e.names == ("speed_mean", "fell", "legs.LH.cycle_period_cv")
    v = e({"speed_mean": 0.5, "fell": True, "legs.LH.cycle_period_cv": 0.15})
    assert v == pytest.approx(0.1 + 2 + 0.01)
    assert parse_expr("1 if a < b <= c else 2")({"a": 1, "b": 2, "c": 2}) == 1
    assert parse_expr("not ok or x")({"ok": True, "x": 0}) == 0
    assert parse_expr("clip(x, 0, 1)")({"x": 3}) == 1
    with pytest.raises(Missing):
        e({"speed_mean": None, "fell": False, "legs.LH.cycle_period_cv": 0.1})
    with pytest.raises(Missing):
        parse_expr("1 / x")({"x": 0.0})
    # default(x, d): d where x has no value (a missing metric, a division by zero), x elsewhere
    d = parse_expr("default(phases.LF.mean, 0.5) + default(1 / x, 7)")
    assert d.names == ("phases.LF.mean", "x")
    assert d({"phases.LF.mean": None, "x": 0.0}) == 0.5 + 7
    assert d({"phases.LF.mean": 0.25, "x": 4.0}) == 0.25 + 0.25
    assert parse_expr("default(y, z)")({"y": None, "z": 3}) == 3
    with pytest.raises(Missing):  # a fallback that has no value is missing too
        parse_expr("default(y, z)")({"y": None, "z": None})
    for bad in ("x(1)", "[1, 2]", "lambda: 1", "x[0]", "f'{x}'", "open('f')", "a.b()", "x if", "exp(1, 2)",
                "default(x)", "default(x, 1, 2)", "default(x, d=1)"):
        with pytest.raises(ExprError):
            parse_expr(bad)


def test_fictive_summary_of_a_known_wave():
    dt = 1e-3
    t = np.arange(0, 4.0 + dt / 2, dt)
    # period 0.4 s, H > 0.5 for the first 0.25 s of each cycle (after a phase offset)
    ph = ((t - 0.05) % 0.4) / 0.4
    h = np.where(ph < 0.625, 0.9, 0.1)
    s = fictive_summary(h, dt, settle=1.0)
    assert s.period == pytest.approx(0.4, abs=1e-9)
    assert s.duty == pytest.approx(0.625, abs=1e-2)
    assert s.cycles == 6 and s.oscillating  # onsets 1.25, 1.65, ..., 3.65 s and s.finite
    assert fictive_summary(np.full(100, 0.2), dt, 0.01).period is None
    assert not fictive_summary(np.array([0.0, np.nan, 1.0]), dt, 0.0).finite


def test_free_scenario_names_its_circuit():
    """A sweep over `free` runs the four-leg controller its scenario file names (circuit:)."""
    from npgdsl.sweep.target import resolve_target

    info = resolve_target("free", None, Path("."))
    assert Path(info.circuit_path).name == "cat.circuit"
    paths = {n.path for n in info.model.neurons}
    assert all(f"{leg}.npg.extensor.H" in paths for leg in ("LH", "RH", "LF", "RF"))


def test_one_at_a_time_plan(tmp_path):
    """design: one-at-a-time: the target's own values first, then each axis's values alone."""
    plan = load_sweep(_write(tmp_path, SWEEP.replace("parameters:", "design: one-at-a-time\nparameters:")))
    assert plan.design == "one-at-a-time"
    assert [r.params for r in plan.runs] == [
        {}, {"npg.extensor.T1.tau": pytest.approx(0.1)}, {"npg.extensor.T1.tau": pytest.approx(0.15)},
        {"npg.extensor.T1.tau": pytest.approx(0.2)}, {"h_to_t1": 1.5}, {"h_to_t1": 1.7}]
    assert len({r.run_id for r in plan.runs}) == 6
    assert plan.manifest()["design"] == "one-at-a-time"
    # the default design is the grid, with the same fingerprint as a file that does not name it
    g = load_sweep(_write(tmp_path, SWEEP.replace("parameters:", "design: grid\nparameters:"), "g.yaml"))
    assert len(g.runs) == 6 and g.fingerprint == load_sweep(_write(tmp_path, SWEEP, "h.yaml")).fingerprint
    assert g.fingerprint != plan.fingerprint


@pytest.mark.parametrize("path", sorted((ROOT / "examples" / "sweeps").glob("*.yaml")), ids=lambda p: p.name)
def test_every_example_sweep_and_tune_file_loads(path):
    """The shipped examples stay valid as the circuits, scenarios and metrics change."""
    head = path.read_text()
    if re.search(r"^tune:", head, re.M):
        plan = load_tune(path)
        assert plan.names and len(plan.low) == len(plan.names)
    else:
        plan = load_sweep(path)
        assert plan.runs
        if path.name == "cat_sensitivity.yaml":  # one at a time: the cat's own values, then 12 x 2
            assert plan.design == "one-at-a-time" and len(plan.runs) == 25 and plan.runs[0].params == {}


def test_one_at_a_time_effects_table():
    """npgc sweep's closing table for design: one-at-a-time: each value against the first row."""
    from npgdsl.sweep.summary import one_at_a_time_effects

    nan = float("nan")
    rows = [{"a": nan, "b": nan, "speed": 0.6, "fell": False, "status": "ok"},
            {"a": 2.0, "b": nan, "speed": 0.65, "fell": False, "status": "ok"},
            {"a": nan, "b": 0.1, "speed": 0.6, "fell": True, "status": "ok"},
            {"a": nan, "b": 0.3, "speed": nan, "fell": None, "status": "diverged"}]
    t = one_at_a_time_effects(rows, ["a", "b"], ["speed", "fell"])
    assert t[0] == ("(its own values)", ["0.6", "no"])
    assert t[1] == ("a=2", ["0.65 (+0.05)", "no"])
    assert t[2] == ("b=0.1", ["0.6", "yes"])  # no change: no bracket
    assert t[3] == ("b=0.3", ["diverged", ""])


def test_add_and_scale_are_taken_around_the_targets_own_value(tmp_path):
    """`scale: [f, ...]` and `add: [d, ...]`: the target's own value times f, plus d (the sweep's
    `set` wins over the target's value)."""
    text = SWEEP.replace("{range: {start: 100 ms, stop: 200 ms, num: 3}}", "{scale: [0.5, 2]}").replace(
        "h_to_t1: [1.5, 1.7]", "h_to_t1: {add: [-0.1, 0.1]}")
    plan = load_sweep(_write(tmp_path, text))
    tau0 = plan.info.params["npg.extensor.T1.tau"].default
    h0 = plan.info.params["h_to_t1"].default
    assert tau0 and h0
    assert sorted({r.params["npg.extensor.T1.tau"] for r in plan.runs}) == pytest.approx([0.5 * tau0, 2 * tau0])
    assert sorted({r.params["h_to_t1"] for r in plan.runs}) == pytest.approx([h0 - 0.1, h0 + 0.1])
    # with a unit
    plan = load_sweep(_write(tmp_path, text.replace("{scale: [0.5, 2]}", "{add: [10 ms]}"), "ms.yaml"))
    assert [r.params["npg.extensor.T1.tau"] for r in plan.runs] == pytest.approx([tau0 + 0.01] * 2)
    # `set` is the base
    plan = load_sweep(_write(tmp_path, text + "set: {h_to_t1: 2.0}\n", "set.yaml"))
    assert sorted({r.params["h_to_t1"] for r in plan.runs}) == pytest.approx([1.9, 2.1])
