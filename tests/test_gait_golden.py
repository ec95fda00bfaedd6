"""Golden tests of the walking experiments: the half bodies (issue 4), a drive step (issue 11)
and the whole cat (issue 10).

Regenerate the stored traces with ``.venv/bin/python tests/golden/regenerate_walk.py`` (only after
a change meant to alter the walking dynamics; say why in the commit).

How the comparison stays robust to floating-point differences between CPUs (measured, see
docs/walking.md, "Golden tests"):

* the runs are short (4 s, about four steps per leg) and their start is continuous in its inputs
  (the stance foot starts above the ground where a contact at exactly 0 would flip with the last
  bit of the state);
* the hind gait is a contracting limit cycle: a perturbation decays in amplitude and survives as a
  small time shift, which ``shift_steps`` absorbs (each sample may match the stored trace within
  4 stored samples, 8 ms, on either side); its whole trace is compared with tolerances far above
  round-off (0.3 deg on angles, 0.4-1 mm on positions, 0.008 on activations);
* the fore gait is not contracting (a 1e-9 rad change of a start angle grows to ~0.1 rad after
  its second touchdown), so its trace is compared only over the first 0.3 s, where round-off stays
  at its own size, with tight tolerances (1e-4 of the hind ones); over the whole run only its gait
  metrics, within 10 %, above their measured spread under such perturbations;
* the whole cat is not contracting either: its trace is compared over its first second with the
  fore gait's tight tolerances, its gait metrics over seconds 1.5-4 within 3 %;
* ``test_tolerances_absorb_round_off`` perturbs a start angle by 1e-9 rad (a stand-in for another
  CPU's round-off) and must still match; ``test_tolerances_catch_a_real_change`` changes every
  maximal force by 2 % and must not match, so the tolerances cannot hide a real change.
"""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from npgdsl.golden import compare

HERE = Path(__file__).resolve().parent / "golden"
ROOT = HERE.parents[1]


def _regen():
    spec = importlib.util.spec_from_file_location("golden_regenerate_walk", HERE / "regenerate_walk.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


REGEN = _regen()
NAMES = sorted(REGEN.CASES)

# (key suffix or exact key, atol); rtol 0 — every group is compared over the whole run
GROUPS = (
    (".angle", 0.05),  # rad (3 deg)
    ("trunk.x", 0.01),  # m
    ("trunk.z", 0.004),
    ("trunk.pitch", 0.02),  # rad
    ("hip.z", 0.006),
    ("shoulder.z", 0.006),
    (".activation", 0.08),
    (".contact", 0.5),  # a contact switch may move by shift_steps, nothing more
    (".npg.extensor.H", 0.08),
    (".npg.flexor.H", 0.08),
)
SHIFT = 4  # stored samples (2 ms each): 8 ms
METRICS = ("speed_mean", "cycle_period", "duty_factor", "phase_left_right")


def golden(name):
    return dict(np.load(HERE / f"{name}.npz"))


def check(actual, expected, name):
    """The first failing group's report, or None (window and tolerance scale per case)."""
    cmp = REGEN.COMPARE[name]
    for suffix, atol in GROUPS:
        keys = [k for k in expected if (k.endswith(suffix) or k == suffix) and not k.startswith("metric.")]
        if not keys:
            continue
        tol = atol if suffix == ".contact" else atol * cmp["scale"]
        rep = compare(actual, expected, rtol=0.0, atol=tol, keys=keys, shift_steps=SHIFT, window=cmp["window"])
        if not rep.ok:
            return rep
    return None


_RUNS: dict = {}


def run(name, sets=None):
    key = (name, tuple(sets or ()))
    if key not in _RUNS:
        if sets:
            _RUNS[key] = _run_with(name, sets)
        else:
            _RUNS[key] = REGEN.run(name)
    return _RUNS[key]


def _run_with(name, sets):
    """REGEN.run with scenario parameters changed (SI floats)."""
    import dataclasses

    sc = REGEN.scenario(name)
    return REGEN.run(name, dataclasses.replace(sc, params={**sc.params, **dict(sets)}))


@pytest.mark.parametrize("name", NAMES)
def test_walk_matches_its_golden_trace(name):
    rep = check(run(name), golden(name), name)
    assert rep is None, f"{name}: {rep}\n(if the change is intended: .venv/bin/python tests/golden/regenerate_walk.py {name})"


@pytest.mark.parametrize("name", NAMES)
def test_walk_metrics_match_golden(name):
    exp = golden(name)
    got = REGEN.metrics(name, run(name))
    for k in METRICS:
        tol = REGEN.COMPARE[name]["metric_rtol"]
        want = float(exp[f"metric.{k}"])
        assert got[k] is not None and abs(got[k] - want) <= tol * abs(want), \
            f"{name}: {k} = {got[k]} against golden {want} (tolerance {tol:.0%})"


@pytest.mark.parametrize("name", NAMES)
def test_golden_run_is_a_walk(name):
    """The stored run itself walks: alternating steps near 0.6 m/s (so the golden cannot be a
    trace of a fall)."""
    m = {k[7:]: float(v) for k, v in golden(name).items() if k.startswith("metric.")}
    lo, hi = REGEN.COMPARE[name].get("speed", (0.5, 0.7))  # a drive-step case walks faster
    assert lo <= m["speed_mean"] <= hi
    assert 0.4 <= m["phase_left_right"] <= 0.6
    assert 0.6 <= m["cycle_period"] <= 1.2


@pytest.mark.parametrize("name", NAMES)
def test_tolerances_absorb_round_off(name):
    import math

    leg, joint = ("LH", "hip") if name.startswith("hind") else ("LF", "shoulder")
    from npgdsl.body.scenario import load_scenario

    a0 = load_scenario(REGEN.CASES[name][1]).params[f"{leg}.{joint}"]
    tiny = run(name, sets=((f"{leg}.{joint}", a0 + 1e-9),))
    assert check(tiny, golden(name), name) is None
    assert math.isfinite(tiny["trunk.x"][-1])


@pytest.mark.parametrize("name", NAMES)
def test_tolerances_catch_a_real_change(name):
    changed = run(name, sets=(("fmax_scale", 1.02),))
    rep = check(changed, golden(name), name)
    assert rep is not None and rep.first is not None, f"{name}: a 2 % change of every Fmax went unnoticed"
