"""The walking verdict in npgdsl (npgdsl.analysis.walks, formerly tools/gaitlib.py) and its
metrics in sweeps and `npgc tune` (the replacement of tools/tune_gait.py)."""
from __future__ import annotations

from pathlib import Path

import pytest

from npgdsl.analysis.walks import WALK_METRICS, judge, walk_metrics

ROOT = Path(__file__).resolve().parents[1]


def test_example_tune_file_uses_the_walks_metrics():
    from npgdsl.sweep.spec import load_tune

    plan = load_tune(ROOT / "examples" / "sweeps" / "hindlegs_walks_tune.yaml")
    assert len(plan.battery) == 14
    assert set(WALK_METRICS) <= set(plan.info.metrics)


def test_tune_runs_on_the_walks_objective(tmp_path):
    """A tiny `npgc tune` (one generation of two candidates, a 6 s nominal run each) scored by
    walk_score: the objective is the expression of the runs' walks metrics."""
    from npgdsl.sweep.tune import run_tune

    f = tmp_path / "t.yaml"
    f.write_text("tune: walks-mini\ntarget: hindlegs\nduration: 6 s\nsettle: 2 s\n"
                 "parameters:\n  support_damping: {low: 1.6 N*s/m, high: 2.0 N*s/m}\n"
                 "objective:\n  expr: walk_score + 0.01 * walk_error\n  aggregate: sum\n  failed: 1\n"
                 "population: 2\ngenerations: 1\nseed: 1\n")
    res = run_tune(f, workers=1, out=tmp_path / "out")
    vals = sorted(h["objective"] for h in res.history)
    assert len(vals) == 2
    import json

    rows = [json.loads(x) for x in (tmp_path / "out" / "rows.jsonl").read_text().splitlines() if x.strip()]
    rows = [r for r in rows if "metrics" in r]
    want = sorted(r["metrics"]["walk_score"] + 0.01 * r["metrics"]["walk_error"] for r in rows)
    assert vals == pytest.approx(want, abs=1e-12)
    assert any(r["metrics"]["walks"] for r in rows)
    assert vals[0] < -0.9  # the best walks, a small distance from the cat bands


def test_walk_metrics_of_a_short_run():
    from npgdsl.body.bind import body_checker
    from npgdsl.body.scenario import load_scenario
    from npgdsl.body.sim import run_circuit
    from npgdsl.frontend import check_files

    sc = load_scenario("hindlegs")
    m = check_files([str(ROOT / "circuits" / "hindlegs.circuit")], body_checker=body_checker(sc.body)).models[0]
    res, _ = run_circuit(m, sc, duration=6.0)
    j = judge(res.trace, res.status, sc.body, sc.legs, 2.0)
    w = walk_metrics(res.trace, res.status, sc.body, sc.legs, 2.0)
    assert set(w) == set(WALK_METRICS)
    assert w["walks"] is j["walks"] is True
    assert w["walk_score"] == -1.0 and w["walk_partial"] == 1.0
    assert w["joint_clearance"] == j["joint_clearance"] > 0
    assert 0 <= w["walk_error"] < 5
    # a run too short to judge, and legs that are not one girdle's pair
    short = judge(res.trace, res.status, sc.body, sc.legs, 4.5)
    assert short["walks"] is False and short["fails"] == ["short"]
    assert all(v is None for v in walk_metrics(res.trace, res.status, sc.body, ("LH", "LF"), 2.0).values())
