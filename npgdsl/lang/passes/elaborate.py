"""Pass elaborate: Program -> Netlist of one circuit: templates instanced, names resolved
to dotted paths, synergies expanded, symbols made. Synapses leave it as wires (their
channels are chosen by the signs pass).

The pass is a sequence of steps, one module each, every one a function of explicit inputs
(the Program, the instance tree, the :class:`~.scope.Scope` that evaluates names and values
in an instance) to an explicit output; what they all add to -- the symbol table, the
dimension obligations, the signals, the diagnostics -- is the :class:`~.tables.Tables`,
passed to each:

    instances   the instance tree and its neuron sites; slots filled    (instances.py)
    modscope    each instance's module parameters, local params, muscles
                and feet; the legs                                      (modscope.py)
    neurons     each neuron's parameter and initial-value symbols       (neurons.py)
    wiring      synapses as wires, phase/gate roles, moss               (wiring.py)
    synergies   synergies expanded, `init` statements, actuators        (synergies.py, neurons.py)
    slots       every slot filled (E033)                                (instances.py)
    record      the circuit's `record` statements                       (record.py)

Each step walks the whole tree before the next begins, statements in source order, so
a symbol's place in the table (and a diagnostic's among those at one place) is that of
its statement.
"""
from __future__ import annotations

from ... import model as M
from ...diagnostics import Diagnostic
from .instances import MAX_MODULE_DEPTH, TooBig, check_slots, instances, max_neurons
from .modscope import module_scope
from .netlist import Netlist, Obligation, Wire
from .neurons import init_statement, neuron_symbols
from .record import record
from .resolve import Program
from .scope import Num, RefV, Scope, SigV
from .synergies import actuators, synergy
from .tables import Tables
from .wiring import Wiring, wire_statements
from ... import syntax as S


def elaborate(prog: Program, circuit: str) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    tables = Tables()
    try:
        net = _elaborate(prog, circuit, tables)
    except TooBig:
        net = Netlist(circuit, prog.modules[circuit].span, (), (), (), (), (), (), ())
    return net, tuple(tables.diags)


def _elaborate(prog: Program, circuit: str, tables: Tables) -> Netlist:
    decl = prog.modules[circuit]
    tree = instances(prog, circuit, tables)
    env = Scope(prog, tree, tables)
    legs: list[M.Leg] = []
    for inst in tree.walk():
        leg = module_scope(env, inst)
        if leg is not None:
            legs.append(leg)
    ns = neuron_symbols(env)
    wiring = Wiring()
    for inst in tree.walk():
        wire_statements(env, wiring, inst)
    acts: list[M.Actuator] = []
    for inst in tree.walk():
        for st in inst.module.body:
            if isinstance(st, S.MSynergy):
                synergy(env, ns, wiring, inst, st)
            elif isinstance(st, S.MInit):
                init_statement(env, ns, inst, st)
        if inst.moss is not None:
            acts.extend(actuators(env, inst))
    check_slots(tree, tables)
    neurons = ns.neurons(tree.sites)
    rec = record(prog, decl, neurons, tables)
    symbols = tables.symbols
    return Netlist(circuit, decl.span, neurons, tuple(wiring.wires), tuple(symbols[k] for k in symbols),
                   tuple(tables.signals.values()), tuple(legs), tuple(acts), tuple(tables.obligations),
                   record=rec.patterns, record_dt=rec.dt, record_inputs=rec.inputs)


__all__ = ["elaborate", "Netlist", "Wire", "Obligation", "Num", "RefV", "SigV", "MAX_MODULE_DEPTH", "max_neurons"]
