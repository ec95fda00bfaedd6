"""Golden traces of the fictive and scripted runs (regenerate: tests/golden/regenerate.py)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from npgdsl.golden import compare

HERE = Path(__file__).resolve().parent / "golden"


def _regen():
    spec = importlib.util.spec_from_file_location("golden_regenerate", HERE / "regenerate.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


REGEN = _regen()


@pytest.mark.parametrize("name", sorted(REGEN.CASES))
def test_run_matches_its_golden_trace(name):
    expected = dict(np.load(HERE / f"{name}.npz"))
    actual = REGEN.run(name)
    # Tolerances: absolute 1e-7 on outputs in [0, 1] (bit-exact on one machine; a
    # few ulps of exp on another CPU stay far below it); a threshold crossing
    # may move by up to 2 recorded samples (2 ms).
    rep = compare(actual, expected, rtol=1e-6, atol=1e-7, shift_steps=2)
    assert rep.ok, f"{name}: {rep}\n(if the change is intended: .venv/bin/python tests/golden/regenerate.py {name})"


def test_compare_reports_the_first_divergence():
    t = np.arange(0, 1, 0.001)
    exp = {"time": t, "a": np.sin(t), "b": np.cos(t)}
    act = {"time": t, "a": np.sin(t).copy(), "b": np.cos(t).copy()}
    act["b"][700:] += 1e-3
    act["a"][800:] += 1e-3
    rep = compare(act, exp, atol=1e-6)
    assert not rep.ok and rep.first.key == "b" and rep.first.time == pytest.approx(0.7)
    assert "b at t = 0.7 s" in str(rep) and rep.n_bad_keys == 2


def test_compare_absorbs_a_small_shift_but_not_a_large_one():
    t = np.arange(0, 1, 0.001)
    step = (t >= 0.5).astype(float)
    exp = {"time": t, "u": step}
    late = lambda k: (t >= 0.5 + k * 0.001 - 1e-12).astype(float)  # noqa: E731
    assert compare({"time": t, "u": late(2)}, exp, atol=1e-9, shift_steps=2).ok
    assert not compare({"time": t, "u": late(5)}, exp, atol=1e-9, shift_steps=2).ok
    assert not compare({"time": t}, exp).ok  # a missing signal fails
