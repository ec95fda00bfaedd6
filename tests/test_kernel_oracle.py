"""The compiled kernel against the plain-Python interpreter (npgdsl.interp), to 1e-12 relative.

On the reference circuits (the project's .circuit files through the front end,
and the hand-made fictive NPG) and on random circuits from hypothesis: random
kinds from a small grammar of expressions, random synapses and weights.
"""
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402
from npgdsl.interp import interpret  # noqa: E402
from npgdsl.model import (ODE, Affine, Binary, Call, Clamp, InputDecl, KindDef, Num, ParamDecl, Ref,  # noqa: E402
                          Reset, SignalDecl, StateDecl, Unary)
from npgdsl.run import simulate  # noqa: E402
from npgdsl.lang.symbols import evaluate_symbols  # noqa: E402

DT = 0.5e-3
RTOL = 1e-12


def _scripted(layout, n, seed=0):
    """Smooth pseudo-random signals with their exact rates (rows 0..n)."""
    rng = np.random.default_rng(seed)
    t = np.arange(n + 1) * DT
    tab = np.zeros((n + 1, 2 * layout.n_signals))
    for k in range(layout.n_signals):
        f, ph, a, c = rng.uniform(1, 4), rng.uniform(0, 6), rng.uniform(0.1, 0.5), rng.uniform(0.5, 1.0)
        tab[:, 2 * k] = c + a * np.sin(2 * np.pi * f * t + ph)
        tab[:, 2 * k + 1] = a * 2 * np.pi * f * np.cos(2 * np.pi * f * t + ph)
        if layout.signals[k].endswith(".force"):
            tab[:, 2 * k:2 * k + 2] *= 20.0
    return tab


def _compare(model, n, key=None, sigtab=None, overrides=None):
    comp = km.compiled(model, key)
    lay = comp.layout
    values = evaluate_symbols(model, overrides)
    _, P, X, I, D = comp.arrays(overrides, DT)
    tab = np.zeros((1, 2 * lay.n_signals)) if sigtab is None else sigtab
    comp.kernel.init_outputs(X, P, I, D, np.ascontiguousarray(tab[0]))
    rec = np.empty((n + 1, lay.n_neurons))
    rec[0] = X[:lay.n_neurons]
    assert comp.kernel.run(n, X, P, I, D, tab, 1, rec[1:]) == n
    ref = interpret(model, values, DT, n, tab)
    assert set(ref) == set(lay.neurons)
    worst = 0.0
    for j, p in enumerate(lay.neurons):
        np.testing.assert_allclose(rec[:, j], ref[p], rtol=RTOL, atol=1e-300, equal_nan=True,
                                   err_msg=f"neuron {p} of {model.name}")
        worst = max(worst, float(np.max(np.abs(rec[:, j] - ref[p]), initial=0.0)))
    moving = sum(1 for p in ref if np.ptp(ref[p]) > 0)
    return worst, moving


def test_handmade_fictive_npg_matches_interpreter():
    worst, moving = _compare(km.fictive_model(), 1500, key="handmade-fictive")
    assert moving >= 10  # the NPG oscillates: the comparison covers its dynamics


@pytest.mark.skipif(not km.have_frontend(), reason="front end not available")
@pytest.mark.parametrize("path,steps", [("examples/fictive.circuit", 1500), ("circuits/hindlegs.circuit", 600),
                                        ("circuits/cat.circuit", 300)])
def test_reference_circuits_match_interpreter(path, steps):
    model = km.checked(path)
    comp = km.compiled(model, key=path)
    worst, moving = _compare(model, steps, key=path, sigtab=_scripted(comp.layout, steps) if comp.layout.n_signals else None)
    assert moving >= 10


@pytest.mark.skipif(not km.have_frontend(), reason="front end not available")
def test_reference_circuit_with_overrides_matches_interpreter():
    model = km.checked("examples/fictive.circuit")
    ov = {"h_to_t1": 2.2, "npg.extensor.T1.tau": 0.14}
    _compare(model, 1000, key="examples/fictive.circuit", overrides=ov)


# --------------------------------------------------------------------------
# Random circuits
# --------------------------------------------------------------------------

PARAMS = ("p0", "p1", "p2")
STATES = ("x0", "x1", "x2")


def _leaves(roles):
    opts = [st.floats(-2, 2, allow_nan=False).map(lambda v: Num(value=round(v, 3)))]
    names = [(n, r) for n, r in roles]
    if names:
        opts.append(st.sampled_from(names).map(lambda nr: Ref(name=nr[0], role=nr[1])))
    return st.one_of(*opts)


def _expr(roles, depth=3):
    """Bounded-ish expressions: + - *, tanh, min/max, clip, select, safe division, abs, exp(tanh)."""
    leaf = _leaves(roles)

    def extend(sub):
        cmp = st.tuples(st.sampled_from(["<", "<=", ">", ">="]), sub, sub).map(lambda t: Binary(op=t[0], left=t[1], right=t[2]))
        cond = st.one_of(cmp, st.tuples(st.sampled_from(["and", "or"]), cmp, cmp).map(
            lambda t: Binary(op=t[0], left=t[1], right=t[2])), cmp.map(lambda c: Unary(op="not", arg=c)))
        return st.one_of(
            st.tuples(st.sampled_from(["+", "-", "*"]), sub, sub).map(lambda t: Binary(op=t[0], left=t[1], right=t[2])),
            sub.map(lambda a: Call(fn="tanh", args=(a,))),
            sub.map(lambda a: Unary(op="neg", arg=a)),
            sub.map(lambda a: Call(fn="abs", args=(a,))),
            sub.map(lambda a: Call(fn="exp", args=(Call(fn="tanh", args=(a,)),))),
            st.tuples(st.sampled_from(["min", "max"]), sub, sub).map(lambda t: Call(fn=t[0], args=(t[1], t[2]))),
            sub.map(lambda a: Call(fn="clip", args=(a, Num(value=-1.0), Num(value=1.0)))),
            st.tuples(cond, sub, sub).map(lambda t: Call(fn="select", args=t)),
            st.tuples(sub, sub).map(lambda t: Binary(op="/", left=t[0], right=Binary(
                op="+", left=Num(value=1.0), right=Binary(op="*", left=t[1], right=t[1])))),
        )

    return st.recursive(leaf, extend, max_leaves=6)


@st.composite
def random_kind(draw, name):
    n_params = draw(st.integers(0, 3))
    n_states = draw(st.integers(0, 3))
    has_signal = draw(st.booleans())
    modes = draw(st.sampled_from([("all",), ("excitatory", "inhibitory"), ("all", "inhibitory"), ()]))
    params = PARAMS[:n_params]
    states = STATES[:n_states]
    inputs = tuple(f"c{k}" for k in range(len(modes)))
    roles = [(p, "param") for p in params] + [(c, "input") for c in inputs] + [(x, "state") for x in states]
    if has_signal:
        roles += [("s", "signal"), ("s", "signal_rate")]
    e = _expr(roles)
    pe = _expr([(p, "param") for p in params])
    odes = []
    for x in states:
        form = draw(st.sampled_from(["param_b", "dyn_b", "zero_b", "euler", "none"]))
        if form == "none":
            continue
        a = Call(fn="tanh", args=(draw(e.filter(lambda z: True)),))
        a = _without(a, x)
        if form == "param_b":
            b = Unary(op="neg", arg=Binary(op="+", left=Num(value=5.0), right=Binary(op="*", left=draw(pe), right=draw(pe))))
        elif form == "dyn_b":
            b = Unary(op="neg", arg=Binary(op="+", left=Num(value=2.0), right=Call(fn="abs", args=(_without(draw(e), x),))))
        else:
            b = Num(value=0.0)
        rhs = Binary(op="+", left=a, right=Binary(op="*", left=b, right=Ref(name=x, role="state")))
        if form == "euler":
            rhs = Binary(op="-", left=Call(fn="tanh", args=(draw(e),)), right=Binary(op="*", left=Num(value=3.0), right=Ref(name=x, role="state")))
            odes.append(ODE(state=x, rhs=rhs, affine=None, span=km.span(3, "random")))
        else:
            from npgdsl.lower import expr_refs
            odes.append(ODE(state=x, rhs=rhs, affine=Affine(a=a, b=b, b_is_parametric=all(r == "param" for _, r in expr_refs(b))),
                            span=km.span(3, "random")))
    clamps = tuple(Clamp(state=x, op=draw(st.sampled_from(["<=", ">="])), bound=draw(st.one_of(
        st.floats(-1, 1).map(lambda v: Num(value=round(v, 2))), pe)), span=km.span(4, "random"))
        for x in states if draw(st.booleans()))
    resets = tuple(Reset(cond=Binary(op=draw(st.sampled_from([">", "<="])), left=Ref(name=x, role="state"),
                                     right=Num(value=draw(st.floats(-0.5, 0.5).map(lambda v: round(v, 2))))),
                         assigns=tuple((y, draw(e)) for y in draw(st.lists(st.sampled_from(states), min_size=1, max_size=2))),
                         span=km.span(5, "random"))
                   for x in states if draw(st.booleans()))
    return KindDef(name=name, params=tuple(ParamDecl(name=p, dim=km.ONE) for p in params),
                   inputs=tuple(InputDecl(name=c, mode=m) for c, m in zip(inputs, modes)),
                   signals=(SignalDecl(name="s"),) if has_signal else (),
                   states=tuple(StateDecl(name=x, dim=km.ONE, init=Num(value=0.0)) for x in states),
                   odes=tuple(odes), clamps=clamps, resets=resets, output=draw(e), span=km.span(1, "random"))


def _without(e, x):
    """Replace references to state x by 0 (a and the dynamic b of an affine form are free of x)."""
    if isinstance(e, Ref):
        return Num(value=0.0) if (e.role == "state" and e.name == x) else e
    if isinstance(e, Unary):
        return Unary(op=e.op, arg=_without(e.arg, x))
    if isinstance(e, Binary):
        return Binary(op=e.op, left=_without(e.left, x), right=_without(e.right, x))
    if isinstance(e, Call):
        return Call(fn=e.fn, args=tuple(_without(a, x) for a in e.args))
    return e


@st.composite
def random_circuit(draw):
    kinds = {f"K{k}": draw(random_kind(f"K{k}")) for k in range(draw(st.integers(1, 3)))}
    b = km.Builder("Random", kinds)
    n = draw(st.integers(2, 8))
    paths = []
    for j in range(n):
        kname = draw(st.sampled_from(sorted(kinds)))
        kd = kinds[kname]
        params = {p.name: draw(st.floats(0.1, 2.0).map(lambda v: round(v, 3))) for p in kd.params}
        inits = {s.name: draw(st.floats(-1, 1).map(lambda v: round(v, 3))) for s in kd.states}
        sig = {"s": f"R.m{draw(st.integers(0, 2))}.length"} if kd.signals else None
        paths.append(b.neuron(f"n{j}.{kname}", kname, params, inits, sig))
    for _ in range(draw(st.integers(0, 16))):
        pre, post = draw(st.sampled_from(paths)), draw(st.sampled_from(paths))
        kd = kinds[post.split(".")[1]]
        if not kd.inputs:
            continue
        inp = draw(st.sampled_from(kd.inputs))
        mag = draw(st.floats(0.05, 2.0).map(lambda v: round(v, 3)))
        if inp.mode == "inhibitory":
            w = -mag
        elif inp.mode == "excitatory":
            w = mag
        else:
            w = draw(st.sampled_from([mag, -mag]))
        b.synapse(pre, post, w, None if set(i.mode for i in kd.inputs) == {"excitatory", "inhibitory"} else inp.name)
    return b.build()


_counter = [0]


@settings(max_examples=7, deadline=None, database=None, derandomize=True,
          phases=[Phase.explicit, Phase.generate],  # no shrinking: each example is a JIT
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])
@given(random_circuit())
def test_random_circuits_match_interpreter(model):
    _counter[0] += 1
    comp = km.compiled(model, key=f"random-{_counter[0]}")
    tab = _scripted(comp.layout, 80, seed=_counter[0]) if comp.layout.n_signals else None
    _compare(model, 80, key=f"random-{_counter[0]}", sigtab=tab)


def test_simulate_trace_matches_interpreter_at_every_step():
    """simulate() end to end (init, signals table, recording) on the hand-made fictive NPG."""
    model = km.fictive_model()
    km.compiled(model, "handmade-fictive")
    tr = simulate(km.compiled(model, "handmade-fictive"), 0.2, DT, record_every=4)
    ref = interpret(model, evaluate_symbols(model), DT, 400)
    assert len(tr.time) == 101 and tr.time[-1] == pytest.approx(0.2)
    for p in ref:
        np.testing.assert_allclose(tr[p], ref[p][::4], rtol=RTOL, atol=1e-300)
