"""The whole cat's tune files (examples/sweeps/cat_tune.yaml, cat_lateral_tune.yaml): their
objective terms on synthetic footfalls, through the metrics a body run reports (the scores
tools/cat_search.py computed before `npgc tune` replaced it)."""
from pathlib import Path

import numpy as np
import pytest

from npgdsl.analysis import analyze
from npgdsl.sweep.spec import load_tune
from npgdsl.sweep.summary import body_metrics

ROOT = Path(__file__).resolve().parents[1]
SWEEPS = ROOT / "examples" / "sweeps"
WALK = {"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}


class _Ev:  # an added event, as body_metrics sees one (only its time matters)
    t0 = 5.0


def _metrics(offsets=WALK, duty=0.6, period=0.8, t_end=10.0, dt=0.001, settle=2.0, events=()):
    t = np.arange(0.0, t_end, dt)
    tr = {"time": t, "trunk.x": 0.6 * t}
    for leg, off in offsets.items():
        ph = ((t / period) - off) % 1.0
        tr[f"{leg}.contact"] = (ph < duty).astype(float)
    for k in ("trunk.z", "hip.z", "shoulder.z"):
        tr[k] = np.full_like(t, 0.22)
    for k in ("trunk.roll", "trunk.pitch", "trunk.yaw"):
        tr[k] = np.zeros_like(t)
    return body_metrics(analyze(tr, settle=settle), tr, settle, False, events=events)


def _term(plan, word):
    """The objective term whose expression mentions ``word``: (expression, weight)."""
    (e, w), = [(t.expr, t.weight) for t in plan.terms if word in t.expr.text]
    return e, w


def test_the_lateral_gait_term_scores_a_walk_zero_and_a_trot_a_sixth_of_a_cycle():
    plan = load_tune(SWEEPS / "cat_lateral_tune.yaml")
    e, w = _term(plan, "phases.LF")
    assert w == 20
    assert e(_metrics()) < 0.01
    # a trot: LF and RF a quarter of a cycle off, RH right: (0.25 + 0 + 0.25) / 3; a pace the same
    assert e(_metrics({"LH": 0.0, "LF": 0.5, "RH": 0.5, "RF": 0.0})) == pytest.approx(1 / 6, abs=0.01)
    assert e(_metrics({"LH": 0.0, "LF": 0.0, "RH": 0.5, "RF": 0.5})) == pytest.approx(1 / 6, abs=0.01)
    # too short a walk has no phases: half a cycle off
    assert e(_metrics(t_end=1.5, settle=1.0)) == 0.5


def test_the_duty_term_charges_each_leg_below_the_floor_on_runs_without_a_push():
    plan = load_tune(SWEEPS / "cat_tune.yaml")
    e, w = _term(plan, "duty_factor")
    assert w == 50
    m = _metrics(duty=0.55)
    assert all(abs(m[f"legs.{leg}.duty_factor"] - 0.55) < 0.01 for leg in WALK)
    assert w * e(m) == pytest.approx(4 * 50 * 0.06, abs=0.5)  # four legs 0.06 short: 12 points
    assert e(_metrics(duty=0.65)) == 0
    assert e(_metrics(duty=0.55, events=(_Ev(),))) == 0  # a push run is not charged


def test_the_push_term_counts_strides_to_recover():
    plan = load_tune(SWEEPS / "cat_tune.yaml")
    e, _ = _term(plan, "recovery_strides")
    m = _metrics(events=(_Ev(),))
    assert m["events"] == 1 and m["recovered"] and m["recovery_strides"] == 0  # a steady walk is back at once
    assert e(m) == 0
    assert e({**m, "recovery_strides": 3}) == 1.5
    assert e({**m, "recovered": False, "recovery_strides": None}) == 5
    assert e({**m, "fell": True}) == 0  # a fall is charged by the fall terms
    assert e(_metrics()) == 0  # no push, no term


def test_the_basin_sweep_starts_as_the_acceptance_does():
    """examples/sweeps/cat_basin.yaml: start speeds 0, +1, -1, ... +-5 um/s off the scenario's
    (tools/acceptance.py cat's basin sequence), at dt and dt/2; the first is the scenario's own
    start, bit for bit."""
    import sys

    from npgdsl.sweep.spec import load_sweep

    sys.path.insert(0, str(ROOT / "tools"))
    from acceptance_cat import basin_offsets

    plan = load_sweep(SWEEPS / "cat_basin.yaml")
    v0 = plan.info.params["start_speed"].default
    for dt in (0.5e-3, 0.25e-3):
        runs = [r.params for r in plan.runs if r.params["dt"] == dt]
        assert [round((r["start_speed"] - v0) * 1e6, 6) for r in runs] == list(basin_offsets(11))
        assert runs[0]["start_speed"] == v0
    battery = load_sweep(SWEEPS / "cat_battery.yaml")
    assert [r.params for r in battery.runs] == [{}, {"dt": 0.25e-3}, {"start_speed": 0.55}, {"start_speed": 0.65}]
