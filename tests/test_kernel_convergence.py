"""Convergence and determinism of the integration scheme (docs/internals.md, step semantics).

Exponential Euler is exact for a leaky integrator with a constant input; in a
network the inputs are held for one step (synchronous update), so the scheme
is first order overall. Stated bounds, for the fictive NPG over 2 s:

* halving dt from 0.5 ms to 0.25 ms changes the outputs by less than 0.01 in
  mean absolute value (over all neurons and times), and the period by < 0.2 %;
* each further halving halves that change (first order: ratio 1.6 .. 2.5).
"""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402
from npgdsl.run import simulate  # noqa: E402

T = 2.0


@pytest.fixture(scope="module")
def fictive():
    if km.have_frontend():
        model = km.checked("examples/fictive.circuit")
        return km.compiled(model, key="examples/fictive.circuit")
    return km.compiled(km.fictive_model(), key="handmade-fictive")


def _traces(comp, dts):
    return {dt: simulate(comp, T, dt, record_every=int(round(0.5e-3 / dt))) for dt in dts}


def _period(tr):
    h = tr["npg.extensor.H"]
    up = tr.time[1:][(h[1:] > 0.5) & (h[:-1] <= 0.5)]
    assert len(up) >= 3, "the fictive NPG must oscillate"
    return float(np.diff(up).mean())


def _mean_change(a, b):
    assert np.array_equal(a.time, b.time)
    return float(np.mean([np.mean(np.abs(a[p] - b[p])) for p in a.paths]))


def test_halving_dt_changes_the_fictive_trace_by_less_than_the_bound(fictive):
    tr = _traces(fictive, (0.5e-3, 0.25e-3))
    change = _mean_change(tr[0.5e-3], tr[0.25e-3])
    assert change < 0.01
    p1, p2 = _period(tr[0.5e-3]), _period(tr[0.25e-3])
    assert abs(p1 - p2) / p2 < 0.002
    assert 0.1 < p2 < 2.0


def test_the_scheme_converges_at_first_order(fictive):
    tr = _traces(fictive, (0.5e-3, 0.25e-3, 0.125e-3))
    d1 = _mean_change(tr[0.5e-3], tr[0.25e-3])
    d2 = _mean_change(tr[0.25e-3], tr[0.125e-3])
    assert d2 < d1
    assert 1.6 < d1 / d2 < 2.5


def test_two_runs_are_bit_identical(fictive):
    a = simulate(fictive, 1.0, 0.5e-3, overrides={"h_to_t1": 1.7} if km.have_frontend() else None)
    b = simulate(fictive, 1.0, 0.5e-3, overrides={"h_to_t1": 1.7} if km.have_frontend() else None)
    for p in a.paths:
        assert a[p].tobytes() == b[p].tobytes(), p
    c = simulate(fictive, 1.0, 0.5e-3)
    assert any(a[p].tobytes() != c[p].tobytes() for p in a.paths) == km.have_frontend()


def test_the_period_moves_with_t1_tau(fictive):
    """T1's time constant sets the extensor phase: a longer tau, a longer period."""
    if not km.have_frontend():
        pytest.skip("needs the front end's symbol names")
    base = _period(simulate(fictive, T, 0.5e-3))
    slow = _period(simulate(fictive, T, 0.5e-3, overrides=["npg.extensor.T1.tau=150ms"]))
    assert slow > base * 1.05
