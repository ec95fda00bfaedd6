"""Pass elaborate: Program -> Netlist of one circuit: templates instanced, names resolved
to dotted paths, synergies expanded, symbols made. Synapses leave it as wires (their
channels are chosen by the signs pass).

The pass is a sequence of steps, one module each, every one a function of explicit inputs
(the Program, the instance tree, the :class:`~.scope.Scope` that evaluates names and values
in an instance) to an explicit output; what they all add to -- the symbol table, the
dimension obligations, the signals, the diagnostics -- is the :class:`~.tables.Tables`,
passed to each:

    step        function            in -> out
    instances   instances()         Program, circuit -> Instances: the tree, neuron sites, slots filled
    modscope    module_scopes()     Scope -> legs; each instance's module parameters, local params,
                                    muscles and feet bound
    neurons     neuron_symbols()    Scope -> NeuronSymbols: each neuron's parameter and init symbols
    wiring      wire()              Scope -> Wiring: synapses as wires; phase/gate roles, moss
    synergies   expand()            Scope, NeuronSymbols, Wiring -> actuators; synergies expanded
                                    (their neurons and synapses added), `init` statements
    slots       check_slots()       Instances -> E033 for a slot never filled
    record      record()            circuit, neurons -> Record: the `record` statements

Each step walks the whole tree before the next begins, statements in source order, so
a symbol's place in the table (and a diagnostic's among those at one place) is that of
its statement.
"""
from __future__ import annotations

from ...diagnostics import Diagnostic
from .instances import MAX_MODULE_DEPTH, TooBig, check_slots, instances, max_neurons
from .modscope import module_scopes
from .netlist import Netlist, Obligation, Wire
from .neurons import neuron_symbols
from .record import record
from .resolve import Program
from .scope import Num, RefV, Scope, SigV
from .synergies import expand
from .tables import Tables
from .wiring import wire


def elaborate(prog: Program, circuit: str) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    tables = Tables()
    try:
        net = _elaborate(prog, circuit, tables)
    except TooBig:  # a size limit (E053, E054): nothing more is elaborated
        net = Netlist(circuit, prog.modules[circuit].span, (), (), (), (), (), (), ())
    return net, tuple(tables.diags)


def _elaborate(prog: Program, circuit: str, tables: Tables) -> Netlist:
    decl = prog.modules[circuit]
    tree = instances(prog, circuit, tables)
    env = Scope(prog, tree, tables)
    legs = module_scopes(env)
    ns = neuron_symbols(env)
    wiring = wire(env)
    acts = expand(env, ns, wiring)
    check_slots(tree, tables)
    neurons = ns.neurons(tree.sites)
    rec = record(prog, decl, neurons, tables)
    return Netlist(circuit, decl.span, neurons, tuple(wiring.wires), tuple(tables.symbols.values()),
                   tuple(tables.signals.values()), legs, acts, tuple(tables.obligations),
                   record=rec.patterns, record_dt=rec.dt, record_inputs=rec.inputs)


__all__ = ["elaborate", "Netlist", "Wire", "Obligation", "Num", "RefV", "SigV", "MAX_MODULE_DEPTH", "max_neurons"]
