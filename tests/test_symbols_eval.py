"""Symbols: defaults over other symbols, overrides, and the --set parser (E090, E093, E094)."""
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402
from npgdsl.errors import UserError  # noqa: E402
from npgdsl.lower import fill_params, lower  # noqa: E402
from npgdsl.model import Binary as SBinary, Call as SCall, Num as SNum, Symbol, Unary as SUnary  # noqa: E402
from npgdsl.model import Ref


def SRef(name):
    return Ref(name=name, role="symbol")
from npgdsl.lang.symbols import Overrides, evaluate_symbols, parse_override  # noqa: E402


def _model(extra=()):
    b = km.Builder("Syms")
    b.param("base", 2.0)
    b.param("tau_base", 0.01, km.T)
    b.neuron("ti", "Tonic", {"level": "base"})
    b.neuron("a", "Interneuron", {"theta": 0.1, "gain": 1.0, "tau": "tau_base"})
    b.synapse("ti", "a", "base")
    m = b.build()
    sp = km.span(1, "model")
    syms = list(m.symbols) + [Symbol(name=n, dim=d, default=e, origin="param", span=sp) for n, d, e in extra]
    return m.model_copy(update={"symbols": tuple(syms)})


def test_defaults_follow_their_dependencies_in_any_order():
    # 'late' is declared before the symbols it depends on
    extra = [("late", km.ONE, SBinary(op="*", left=SRef(name="mid"), right=SNum(value=3.0))),
             ("mid", km.ONE, SBinary(op="+", left=SRef(name="base"), right=SUnary(op="neg", arg=SNum(value=0.5)))),
             ("fn", km.ONE, SCall(fn="max", args=(SRef(name="mid"), SNum(value=10.0)))),
             ("pw", km.ONE, SBinary(op="^", left=SRef(name="base"), right=SNum(value=3.0)))]
    m = _model(extra)
    m = m.model_copy(update={"symbols": (m.symbols[-4],) + m.symbols[:-4] + m.symbols[-3:]})
    v = evaluate_symbols(m)
    assert v["mid"] == 1.5 and v["late"] == 4.5 and v["fn"] == 10.0 and v["pw"] == 8.0
    assert v["ti.level"] == 2.0 and v["ti->a"] == 2.0 and v["a.tau"] == 0.01
    assert list(v) == [s.name for s in m.symbols]


def test_an_override_reaches_everything_that_depends_on_it():
    m = _model([("mid", km.ONE, SBinary(op="+", left=SRef(name="base"), right=SNum(value=1.0)))])
    v = evaluate_symbols(m, {"base": 5.0})
    assert v["base"] == 5.0 and v["ti.level"] == 5.0 and v["ti->a"] == 5.0 and v["mid"] == 6.0
    v = evaluate_symbols(m, {"ti.level": 7.0})  # an overridden symbol's own default is not used
    assert v["ti.level"] == 7.0 and v["base"] == 2.0


def test_evaluating_symbols_leaves_no_reference_cycles():
    """Parameter events evaluate a circuit's symbols inside the body loop, where the garbage
    collector is off: an evaluation must leave nothing that only the collector frees (recursive
    closures did: 1.5 MB per evaluation of the whole cat, 4 GB over a 12 s ramp)."""
    import gc

    extra = [("mid", km.ONE, SBinary(op="+", left=SRef(name="base"), right=SNum(value=1.0))),
             ("fn", km.ONE, SCall(fn="select", args=(SRef(name="mid"), SRef(name="base"), SNum(value=0.0))))]
    m = _model(extra)
    evaluate_symbols(m, {"base": 3.0})  # warm
    gc.collect()
    was = gc.isenabled()
    gc.disable()
    try:
        gc.set_debug(gc.DEBUG_SAVEALL)
        for _ in range(3):
            v = evaluate_symbols(m, {"base": 3.0})
        assert v["fn"] == 3.0
        assert gc.collect() == 0 and not gc.garbage, [type(o).__name__ for o in gc.garbage[:5]]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
        if was:
            gc.enable()


def test_a_cycle_is_an_error_naming_it():
    m = _model([("p", km.ONE, SRef(name="q")), ("q", km.ONE, SBinary(op="+", left=SRef(name="p"), right=SNum(value=1.0)))])
    with pytest.raises(UserError) as e:
        evaluate_symbols(m)
    assert e.value.code == "E093" and "p -> q -> p" in e.value.message
    assert evaluate_symbols(m, {"p": 1.0})["q"] == 2.0  # overriding one end breaks the cycle


def test_unknown_reference_and_division_by_zero():
    with pytest.raises(UserError, match="unknown symbol 'nope'"):
        evaluate_symbols(_model([("p", km.ONE, SRef(name="nope"))]))
    with pytest.raises(UserError, match="division by zero"):
        evaluate_symbols(_model([("p", km.ONE, SBinary(op="/", left=SNum(value=1.0), right=SNum(value=0.0)))]))


def test_set_parses_units_to_si():
    m = _model()
    assert parse_override(m, "tau_base=120ms") == ("tau_base", pytest.approx(0.12))
    assert parse_override(m, "tau_base = 0.2 s") == ("tau_base", 0.2)
    assert parse_override(m, "tau_base=0") == ("tau_base", 0.0)  # a bare 0 is fine for any dimension
    assert parse_override(m, "base=-2.5") == ("base", -2.5)
    assert parse_override(m, "base=50percent") == ("base", 0.5)
    ov = Overrides.parse(m, ["base=1", "base=3", "a.tau=5ms"])
    assert dict(ov) == {"base": 3.0, "a.tau": pytest.approx(0.005)}  # the last --set wins
    assert evaluate_symbols(m, ov)["ti->a"] == 3.0


@pytest.mark.parametrize("text,needle", [
    ("bsae=1", "did you mean 'base'"),
    ("tau_base=5", "a time (s)"),  # a bare non-zero number for a time
    ("tau_base=5N", "a force (N) given"),
    ("base=2ms", "a time (s) given"),
    ("tau_base=fast", "not a number"),
    ("tau_base=5 parsecs", "unknown unit"),
    ("base", "expected NAME=VALUE"),
    ("=3", "the name is empty"),
])
def test_bad_set_is_e090_with_a_helpful_message(text, needle):
    with pytest.raises(UserError) as e:
        Overrides.parse(_model(), [text])
    assert e.value.code == "E090"
    assert needle in e.value.message + " " + (e.value.hint or "")


def test_set_unknown_name_in_a_mapping_is_e090():
    with pytest.raises(UserError) as e:
        evaluate_symbols(_model(), {"ti.levle": 1.0})
    assert e.value.code == "E090" and "ti.level" in e.value.hint


@pytest.mark.skipif(not km.have_frontend(), reason="front end not available")
def test_set_on_the_real_circuit_checks_dimensions():
    m = km.checked("circuits/hindlegs.circuit")
    assert parse_override(m, "LH.npg.extensor.T1.tau=150ms")[1] == pytest.approx(0.15)
    assert parse_override(m, "fb_tau=7ms")[1] == pytest.approx(0.007)
    with pytest.raises(UserError, match="a time"):
        parse_override(m, "fb_tau=7")
    v = evaluate_symbols(m, Overrides.parse(m, ["LH.npg.extensor.t1_tau=80ms"]))
    assert v["LH.npg.extensor.T1.tau"] == pytest.approx(0.08)  # module parameter -> neuron parameter
    assert v["RH.npg.extensor.T1.tau"] == pytest.approx(0.1)


def test_a_weight_of_a_sign_the_target_does_not_accept_is_e094():
    b = km.Builder("Signs")
    b.neuron("ti", "Tonic", {"level": 1.0})
    b.neuron("w", "SynergyWindow", {"t_start": 0.0, "t_end": 1.0, "start_on_event": 0.0, "end_on_event": 0.0})
    b.synapse("ti", "w", -2.0, "gate")  # gate is inhibitory: only negative weights
    m = b.build()
    lay = lower(m)
    fill_params(lay, evaluate_symbols(m))
    with pytest.raises(UserError) as e:
        fill_params(lay, evaluate_symbols(m, {"ti->w": 0.5}))
    assert e.value.code == "E094" and "ti -> w" in e.value.message and "negative" in e.value.message


def test_reevaluating_what_changed_gives_the_whole_evaluation():
    """reevaluate_symbols: from one evaluation, new values of some overrides (and an override
    dropped) give the same floats as evaluating every symbol again, for the whole cat's circuit."""
    import random

    from npgdsl.body.bind import body_checker
    from npgdsl.body.scenario import load_scenario
    from npgdsl.frontend import check_files
    from npgdsl.lang.symbols import SymbolGraph, evaluate_symbols, reevaluate_symbols, sexpr_refs

    sc = load_scenario("cat")
    m = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs)).models[0]
    g = SymbolGraph(m)
    assert len(g.rank) == len(m.symbols)
    for s in m.symbols:  # every symbol after what it refers to
        assert all(g.rank[r] < g.rank[s.name] for r in sexpr_refs(s.default) if r in g.rank), s.name
    rng = random.Random(5)
    names = ["coord_unload_force", "hind_drive", "roll_kp", "coord_land_delay", "LH.npg.extensor.T1.tau", "fb_tau"]
    base_ov = {"roll_kp": 11.0, "fb_tau": 0.006}
    values = evaluate_symbols(m, base_ov)
    ov = dict(base_ov)
    for _ in range(12):
        changed = rng.sample(names, 2)
        for n in changed:
            if n in ov and rng.random() < 0.3:
                del ov[n]  # dropped: back to its default
            else:
                ov[n] = values[n] * rng.uniform(0.8, 1.2)
        values = reevaluate_symbols(m, values, ov, changed, g)
        assert values == evaluate_symbols(m, ov)
        assert list(values) == [s.name for s in m.symbols]


def test_updating_the_arrays_in_place_gives_the_whole_fill():
    """lower.update_params: the P slots and synapse input slots of the symbols a change reaches,
    refilled in place, equal a whole fill_params, including a weight that changes sign (its
    input slot, here from 0 to positive) and one whose target refuses the new sign (E094, as a
    whole fill says)."""
    from npgdsl.body.bind import body_checker
    from npgdsl.body.scenario import load_scenario
    from npgdsl.frontend import check_files
    from npgdsl.lang.symbols import SymbolGraph, reevaluate_symbols
    import numpy as np

    from npgdsl.lower import update_params

    sc = load_scenario("cat")
    m = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs)).models[0]
    layout, g = lower(m), SymbolGraph(m)
    v0 = evaluate_symbols(m, {})
    P, _, I = fill_params(layout, v0)
    ov = {"coord_unload_force": 7.0, "coord_settle_hind": 0.5, "roll_kp": 3.0}
    v1 = reevaluate_symbols(m, v0, ov, list(ov), g)
    P1, _, I1 = fill_params(layout, v1)
    assert not np.array_equal(I, I1)  # the settle rule's synapses changed their input slot at 0
    update_params(layout, P, I, v1, list(ov) + g.reached(list(ov)))
    assert np.array_equal(P, P1) and np.array_equal(I, I1)
    v2 = reevaluate_symbols(m, v1, {**ov, "fore_aep_top": -0.1}, ["fore_aep_top"], g)  # X -> NF: inhibitory only
    with pytest.raises(UserError) as e:
        update_params(layout, P, I, v2, ["fore_aep_top"] + g.reached(["fore_aep_top"]))
    assert e.value.code == "E094" and "NF" in e.value.message
