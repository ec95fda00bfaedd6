"""Each standard neuron kind, compiled, against its equations (seed-tables.md, section 3.2).

One test-bed circuit holds a small sub-circuit per check, so that one kernel is
compiled for all of them. States are read from X through the layout.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402

DT = 0.5e-3
N = 400
A0, A_RATE = 0.5, 2.0  # signal A: a ramp
CONST = 0.7  # signal K: a constant


def _testbed():
    b = km.Builder("KindBed", km.std_kinds())
    b.neuron("one", "Tonic", {"level": 1.0})
    b.neuron("half", "Tonic", {"level": 1.5})
    b.neuron("zero", "Tonic", {"level": 0.0})
    # step response
    b.neuron("step.IN", "Interneuron", {"theta": 0.1, "gain": 1.0, "tau": 0.010})
    b.synapse("one", "step.IN", 1.0)
    # inhibitory saturation and reset: exc drive 2, inh drive 1.5*|-2| = 3
    b.neuron("sat.IN", "Interneuron", {"theta": 0.1, "gain": 2.0, "tau": 0.020})
    b.synapse("one", "sat.IN", 2.0)
    b.synapse("half", "sat.IN", -2.0)
    # output function away from saturation
    b.neuron("out.IN", "Interneuron", {"theta": 0.3, "gain": 3.0, "tau": 0.010})
    b.synapse("one", "out.IN", 1.2)
    b.synapse("one", "out.IN", -0.5)
    # sensory neurons
    b.neuron("sn.p", "Sensory", {"s_off": 0.2, "K_p": 1.5, "K_v": 0.0, "tau": 0.005}, signals={"s": "T.K.length"})
    b.neuron("sn.v", "Sensory", {"s_off": 0.0, "K_p": 0.0, "K_v": 0.3, "tau": 0.010}, signals={"s": "T.A.length"})
    b.neuron("sn.pv", "Sensory", {"s_off": 0.1, "K_p": 1.5, "K_v": 0.05, "tau": 0.008}, signals={"s": "T.A.length"})
    b.synapse("one", "sn.pv", -0.3)
    # relays of two oscillating signals, a variable gain and a motor neuron
    b.neuron("rB", "Relay", signals={"s": "T.B.length"})
    b.neuron("rC", "Relay", signals={"s": "T.C.length"})
    b.neuron("vg", "VariableGain")
    b.synapse("rB", "vg", 0.5, "signal")
    b.synapse("rC", "vg", 2.0, "gain")
    b.neuron("mn", "MotorNeuron")
    b.synapse("rC", "mn", 1.0)
    b.synapse("rB", "mn", -0.4)
    # a synergy window driven by a phase pulse (signal W), open and gated
    b.neuron("rW", "Relay", signals={"s": "T.W.length"})
    for name, gate in (("win", "zero"), ("shut", "one")):
        b.neuron(name, "SynergyWindow", {"t_start": 0.020, "t_end": 0.060, "start_on_event": 0.0, "end_on_event": 0.0})
        b.synapse("rW", name, 1.0, "phase")
        b.synapse("zero", name, 1.0, "start_event")
        b.synapse("zero", name, 1.0, "end_event")
        b.synapse(gate, name, -2.0, "gate")
    return b.build()


def _sigtab(layout):
    t = np.arange(N + 1) * DT
    tab = np.zeros((N + 1, 2 * layout.n_signals))

    def put(name, v, r):
        k = layout.signal_index(name)
        tab[:, 2 * k], tab[:, 2 * k + 1] = v, r

    put("T.A.length", A0 + A_RATE * t, A_RATE)
    put("T.K.length", CONST, 0.0)
    put("T.B.length", np.sin(40 * t), 40 * np.cos(40 * t))
    put("T.C.length", np.cos(30 * t) - 0.2, -30 * np.sin(30 * t))
    put("T.W.length", ((t >= 0.05) & (t < 0.15)).astype(float), 0.0)
    return t, tab


@pytest.fixture(scope="module")
def bed():
    model = _testbed()
    comp = km.compiled(model)
    t, tab = _sigtab(comp.layout)
    X, values = km.states_run(comp, N, DT, tab)
    return comp, t, tab, X


def _u(bed, path):
    comp, t, tab, X = bed
    return X[:, comp.layout.output_index(path)]


def _x(bed, path, state):
    comp, t, tab, X = bed
    return X[:, km.state_col(comp, path, state)]


def test_interneuron_step_response_is_the_closed_form(bed):
    t = bed[1]
    xp = _x(bed, "step.IN", "xp")
    np.testing.assert_allclose(xp, 1 - np.exp(-t / 0.010), rtol=1e-12, atol=1e-14)
    assert np.all(_x(bed, "step.IN", "xm") == 0.0)


def test_interneuron_inhibitory_saturation_and_reset(bed):
    t = bed[1]
    xm = _x(bed, "sat.IN", "xm")
    xp = _x(bed, "sat.IN", "xp")
    free = 3.0 * (1 - np.exp(-t / 0.020))
    assert xm.max() == 1.0 and np.all(xm <= 1.0)  # the clamp
    sat = np.argmax(free >= 1.0)
    assert 0 < sat < N
    np.testing.assert_allclose(xm[:sat], free[:sat], rtol=1e-12)
    assert np.all(xm[sat:] == 1.0)
    np.testing.assert_allclose(xp[:sat], 2.0 * (1 - np.exp(-t[:sat] / 0.020)), rtol=1e-12)
    assert np.all(xp[sat:] == 0.0)  # the reset at full inhibition
    u = _u(bed, "sat.IN")
    np.testing.assert_allclose(u, np.maximum(0.0, 1.0 - np.exp((0.1 - xp) * 2.0) - xm), rtol=1e-13, atol=1e-15)
    assert np.all(u[sat:] == 0.0)


def test_interneuron_output_function(bed):
    xp, xm = _x(bed, "out.IN", "xp"), _x(bed, "out.IN", "xm")
    expected = np.maximum(0.0, 1.0 - np.exp((0.3 - xp) * 3.0) - xm)
    np.testing.assert_allclose(_u(bed, "out.IN"), expected, rtol=1e-13, atol=1e-15)
    assert np.ptp(expected) > 0.4 and (expected == 0).sum() > 3  # both branches of max(0, .)
    np.testing.assert_allclose(xm, 0.5 * (1 - np.exp(-bed[1] / 0.010)), rtol=1e-12)


def test_sensory_position_and_rate_terms(bed):
    t = bed[1]
    np.testing.assert_allclose(_x(bed, "sn.p", "xp"), 1.5 * (CONST - 0.2) * (1 - np.exp(-t / 0.005)), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(_x(bed, "sn.v", "xp"), 0.3 * A_RATE * (1 - np.exp(-t / 0.010)), rtol=1e-12, atol=1e-15)
    u = _u(bed, "sn.p")
    np.testing.assert_allclose(u, np.maximum(0, np.minimum(_x(bed, "sn.p", "xp"), 1) - _x(bed, "sn.p", "xm")))


def test_sensory_signal_and_rate_follow_eq3(bed):
    """Exponential Euler of eq (3) with the ramp A and its rate, recomputed in numpy."""
    t = bed[1]
    tau, s_off, K_p, K_v = 0.008, 0.1, 1.5, 0.05
    E = np.exp(-DT / tau)
    F = (E - 1) / (-1 / tau)
    xp = np.zeros(N + 1)
    for k in range(N):
        xp[k + 1] = xp[k] * E + ((K_p * (A0 + A_RATE * t[k] - s_off) + K_v * A_RATE) / tau) * F
    np.testing.assert_allclose(_x(bed, "sn.pv", "xp"), xp, rtol=1e-12)
    xm = _x(bed, "sn.pv", "xm")
    np.testing.assert_allclose(xm, 0.3 * (1 - np.exp(-t / tau)), rtol=1e-12)
    expected = np.maximum(0, np.minimum(xp, 1) - xm)
    np.testing.assert_allclose(_u(bed, "sn.pv"), expected, rtol=1e-12, atol=1e-15)
    assert expected.max() == pytest.approx(1 - xm[np.argmax(expected)])  # saturates at 1 - xm


def test_relay_variable_gain_product_and_motor_neuron_rectification(bed):
    comp, t, tab, X = bed
    B, C = np.sin(40 * t), np.cos(30 * t) - 0.2
    rB, rC = _u(bed, "rB"), _u(bed, "rC")
    # a relay's output after step k is the signal at t_k (u(0) = s(0))
    np.testing.assert_array_equal(rB[1:], B[:-1])
    assert rB[0] == B[0]
    vg, mn = _u(bed, "vg"), _u(bed, "mn")
    assert vg[0] == 0.0 and mn[0] == 0.0  # channels are 0 at t = 0
    np.testing.assert_allclose(vg[1:], (rB[:-1] * 0.5) * (rC[:-1] * 2.0), rtol=1e-14, atol=1e-16)
    net = rC[:-1] * 1.0 + rB[:-1] * -0.4
    assert (net < 0).sum() > 20 and (net > 0).sum() > 20
    np.testing.assert_allclose(mn[1:], np.maximum(0.0, net), rtol=1e-14, atol=1e-16)


def test_tonic_is_constant(bed):
    assert np.all(_u(bed, "one") == 1.0) and np.all(_u(bed, "half") == 1.5)


def test_synergy_window_opens_after_t_start_and_closes_at_t_end(bed):
    t = bed[1]
    win = _u(bed, "win")
    opened = t[win > 0.5]
    assert len(opened) > 0
    # the phase pulse starts at 50 ms (seen by the window two steps later: relay, then synapse)
    assert opened[0] == pytest.approx(0.050 + 0.020, abs=3 * DT)
    assert opened[-1] - opened[0] == pytest.approx(0.040, abs=2 * DT)
    assert np.all(np.diff(np.flatnonzero(win > 0.5)) == 1)  # one interval: done stops a re-opening
    assert np.all(_u(bed, "shut") == 0.0)  # IP's gate silences it
