"""Objective terms that score some battery runs (`runs:`) and read a candidate's other runs
(`runs.NAME.metric`): docs/sweeps.md, "Objective"."""
from __future__ import annotations

import csv
import re

import pytest

from npgdsl.errors import UserError
from npgdsl.sweep.spec import load_tune

TUNE = """\
tune: terms
target: fictive
duration: 3 s
settle: 1 s
parameters:
  npg.extensor.T1.tau: {low: 50 ms, high: 400 ms}
objective:
  terms:
    - {expr: "abs(period - 0.6)", weight: 1}
    - {expr: "abs(period / runs.nominal.period - 1)", weight: 10, runs: [slow, dt_half]}
  failed: 50
battery:
  - {name: nominal}
  - {name: dt_half, dt: 0.25 ms}
  - name: slow
    events: [{event: step, param: npg.extensor.T1.tau, t: 0.5 s, value: 300 ms}]
population: 2
generations: 1
seed: 4
"""


def _write(tmp_path, text, name="t.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_a_term_scores_its_runs_and_reads_the_others(tmp_path):
    plan = load_tune(_write(tmp_path, TUNE))
    first, second = plan.terms
    assert first.runs is None and second.runs == {"slow", "dt_half"}
    nominal, dt_half, slow = {"period": 0.5}, {"period": 0.52}, {"period": 0.8}
    agg, vals = plan.value([("ok", nominal), ("ok", dt_half), ("ok", slow)])
    assert vals[0] == pytest.approx(0.1)                       # the first term only
    assert vals[1] == pytest.approx(0.08 + 10 * 0.04)          # both: 0.52 against the nominal 0.5
    assert vals[2] == pytest.approx(0.2 + 10 * 0.6)
    assert agg == pytest.approx(sum(vals) / 3)


def test_a_reference_to_a_failed_run_fails_the_run_that_reads_it(tmp_path):
    plan = load_tune(_write(tmp_path, TUNE))
    _, vals = plan.value([("failed", None), ("ok", {"period": 0.52}), ("ok", {"period": 0.6})])
    assert vals == [50, 50, 50]
    # unless a default catches it
    plan = load_tune(_write(tmp_path, TUNE.replace("runs.nominal.period - 1", "default(runs.nominal.period, period) - 1")))
    _, vals = plan.value([("failed", None), ("ok", {"period": 0.52}), ("ok", {"period": 0.6})])
    assert vals == [50, pytest.approx(0.08), pytest.approx(0.0)]


@pytest.mark.parametrize("old, new, col, words", [
    ("runs.nominal.period - 1", "runs.nomnal.period - 1", 27, ["no battery run 'nomnal'", "did you mean 'nominal'"]),
    ("runs.nominal.period - 1", "runs.nominal.perod - 1", 40, ["unknown metric 'perod'", "did you mean 'period'"]),
    ("runs.nominal.period - 1", "runs.nominal - 1", 27, ["names the run 'nominal' but no metric"]),
    ("runs: [slow, dt_half]", "runs: [slow, dt_hafl]", None, ["'objective.terms.1.runs.1'", "no battery run 'dt_hafl'",
                                                              "did you mean 'dt_half'"]),
    ("runs: [slow, dt_half]", "runs: []", None, ["'objective.terms.1.runs'", "an empty list"]),
])
def test_bad_references_are_located(tmp_path, old, new, col, words):
    assert old in TUNE
    with pytest.raises(UserError) as ei:
        load_tune(_write(tmp_path, TUNE.replace(old, new)))
    e = ei.value
    assert e.code == "S011"
    text = str(e) + " " + (e.hint or "")
    assert re.search(r"t\.yaml:10:\d+", str(e)), str(e)
    if col is not None:
        assert f"t.yaml:10:{col}:" in str(e), str(e)
    for w in words:
        assert w in text, text


def test_a_term_with_runs_is_another_objective(tmp_path):
    """A results folder of a file without `runs:` does not resume a file with them (S031)."""
    a = load_tune(_write(tmp_path, TUNE, "a.yaml")).fingerprint
    b = load_tune(_write(tmp_path, TUNE.replace(", runs: [slow, dt_half]", ""), "b.yaml")).fingerprint
    c = load_tune(_write(tmp_path, TUNE.replace("runs: [slow, dt_half]", "runs: [slow]"), "c.yaml")).fingerprint
    assert len({a, b, c}) == 3


def test_a_tune_scores_its_runs_against_each_other(tmp_path):
    """A real tune: each candidate's per-run values in history.csv are the terms recomputed from
    the stored metrics, the relative term read from the candidate's own nominal run."""
    from npgdsl.sweep.tune import run_tune

    out = tmp_path / "out"
    res = run_tune(_write(tmp_path, TUNE), workers=1, out=out)
    assert res.evaluations == 6
    import json

    rows = [json.loads(line) for line in (out / "rows.jsonl").read_text().splitlines() if line.strip()]
    by = {}
    for r in rows:
        if "battery" in r:
            by[(round(r["params"]["npg.extensor.T1.tau"], 12), r["battery"])] = r["metrics"]["period"]
    hist = list(csv.DictReader(open(out / "history.csv")))
    assert len(hist) == 2
    for h in hist:
        tau = round(float(h["npg.extensor.T1.tau"]), 12)
        nom, half, slow = by[(tau, "nominal")], by[(tau, "dt_half")], by[(tau, "slow")]
        assert float(h["run.nominal"]) == pytest.approx(abs(nom - 0.6))
        assert float(h["run.dt_half"]) == pytest.approx(abs(half - 0.6) + 10 * abs(half / nom - 1))
        assert float(h["run.slow"]) == pytest.approx(abs(slow - 0.6) + 10 * abs(slow / nom - 1))
        assert slow > nom + 0.05  # the step acted, so the relative term is not 0
