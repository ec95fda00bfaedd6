"""The steps of the elaborate pass (npgdsl/lang/passes/{instances,modscope,neurons,wiring,
synergies,record}.py), each called on its own with explicit inputs; and the pass as their
composition on the reference circuits."""
from __future__ import annotations

from pathlib import Path

import pytest

from npgdsl.lang.passes.elaborate import elaborate
from npgdsl.lang.passes.instances import TooBig, check_slots, instances
from npgdsl.lang.passes.modscope import module_scopes
from npgdsl.lang.passes.neurons import neuron_symbols
from npgdsl.lang.passes.parse import parse_pass
from npgdsl.lang.passes.record import record
from npgdsl.lang.passes.resolve import resolve
from npgdsl.lang.passes.scope import Num, RefV, Scope
from npgdsl.lang.passes.synergies import expand
from npgdsl.lang.passes.tables import Tables
from npgdsl.lang.passes.wiring import wire

ROOT = Path(__file__).resolve().parents[1]

SRC = '''import "std/neurons.circuit"
module Leg(tau: time, other: neuron) {
    muscles IP, TA
    feet foot
    slot PF
    a = Interneuron(0.1, 1, tau)
    fam[x, y] = MotorNeuron()
    a -> fam.x 0.5
    other -> a 2
}
circuit C {
    d = Tonic(1)
    l = Leg(20 ms, d)
    l.PF = Tonic(0)
    init l.a.xp = 0.25
    record "l.*"
}
'''


def program(tmp_path, text=SRC):
    p = tmp_path / "c.circuit"
    p.write_text(text)
    parsed, d = parse_pass([str(p)])
    assert not d
    prog, d = resolve(parsed)
    assert not d
    return prog


def test_instances_tree_and_sites_in_source_order(tmp_path):
    prog = program(tmp_path)
    tables = Tables()
    tree = instances(prog, "C", tables)
    assert not tables.diags
    assert list(tree.sites) == ["d", "l.a", "l.fam.x", "l.fam.y", "l.PF"]
    assert tree.sites["l.a"].kind == "Interneuron" and tree.sites["l.a"].scope is tree.at("l")
    assert tree.sites["l.PF"].scope is tree.root  # a filled slot's arguments: the filling scope
    assert tree.at("l").children["PF"][0] == "filled"
    assert [i.path for i in tree.walk()] == ["", "l"]
    check_slots(tree, tables)
    assert not tables.diags


def test_an_unfilled_slot_is_reported_by_check_slots(tmp_path):
    prog = program(tmp_path, SRC.replace("    l.PF = Tonic(0)\n", ""))
    tables = Tables()
    tree = instances(prog, "C", tables)
    assert not tables.diags
    check_slots(tree, tables)
    assert [d.code for d in tables.diags] == ["E033"]


def test_the_neuron_limit_stops_the_tree(tmp_path, monkeypatch):
    monkeypatch.setenv("NPGDSL_MAX_NEURONS", "3")
    prog = program(tmp_path)
    tables = Tables()
    with pytest.raises(TooBig):
        instances(prog, "C", tables)
    assert [d.code for d in tables.diags] == ["E054"]
    net, diags = elaborate(prog, "C")
    assert [d.code for d in diags] == ["E054"] and net.neurons == ()


def test_each_step_from_its_inputs(tmp_path):
    prog = program(tmp_path)
    tables = Tables()
    tree = instances(prog, "C", tables)
    env = Scope(prog, tree, tables)
    legs = module_scopes(env)
    assert [(g.path, g.muscles, g.feet) for g in legs] == [("l", ("IP", "TA"), ("foot",))]
    leg = tree.at("l")
    assert isinstance(leg.values["tau"], Num) and leg.values["tau"].sexpr.name == "l.tau"
    assert isinstance(leg.values["other"], RefV) and leg.values["other"].path == "d"
    assert tables.symbols["l.tau"].origin == "module_param"

    ns = neuron_symbols(env)
    assert ns.params["l.a"] == {"theta": "l.a.theta", "gain": "l.a.gain", "tau": "l.a.tau"}
    assert tables.symbols["l.a.tau"].default.name == "l.tau"  # the module's parameter, by reference
    assert ns.inits["l.a"] == {"xp": "l.a.xp.init", "xm": "l.a.xm.init"}

    wiring = wire(env)
    assert [(w.pre, w.post, w.weight) for w in wiring.wires] == [("l.a", "l.fam.x", "l.a->l.fam.x"),
                                                                   ("d", "l.a", "d->l.a")]
    assert tables.symbols["d->l.a"].default.value == 2.0

    before = tables.symbols["l.a.xp.init"].default
    assert expand(env, ns, wiring) == ()  # no moss: no synergies, no actuators
    assert tables.symbols["l.a.xp.init"].default.value == 0.25 != getattr(before, "value", None)
    assert list(tables.symbols).index("l.a.xp.init") < list(tables.symbols).index("l.a->l.fam.x")  # first place kept

    rec = record(prog, prog.modules["C"], ns.neurons(tree.sites), tables)
    assert rec.patterns == ("l.*",) and rec.dt is None and not rec.inputs
    assert not tables.diags


@pytest.mark.parametrize("rel,circuit", [("circuits/hindlegs.circuit", "HindLegs"), ("circuits/cat.circuit", "Cat")])
def test_elaborate_is_the_composition_of_its_steps(rel, circuit):
    parsed, d = parse_pass([str(ROOT / rel)])
    prog, _ = resolve(parsed)
    net, diags = elaborate(prog, circuit)
    assert not diags
    tables = Tables()
    tree = instances(prog, circuit, tables)
    env = Scope(prog, tree, tables)
    legs = module_scopes(env)
    ns = neuron_symbols(env)
    wiring = wire(env)
    acts = expand(env, ns, wiring)
    assert legs == net.legs and acts == net.actuators and len(acts) > 0
    assert tuple(wiring.wires) == net.wires
    assert ns.neurons(tree.sites) == net.neurons
    assert tuple(tables.symbols.values()) == net.symbols
    assert tuple(tables.obligations) == net.obligations
    # synergy parts were added to the tree's sites after the tree's own neurons
    order = list(tree.sites)
    assert any(".window" in p for p in order)
    assert max(i for i, p in enumerate(order) if ".fb" not in p and ".window" not in p and ".IM_" not in p) < \
        min(i for i, p in enumerate(order) if ".window" in p)
