"""Elaborate, step 5: synergies and actuators. A module with ``moss PARTS drive D motors F gate G``
expands each of its ``synergy`` statements into neurons of the parts' kinds -- a window driven
by the phase and gate neurons of a phase module, one feedforward part per driven muscle, per
feedback row a sensory neuron, a gain and a variable gain -- and their synapses; each member
of its motor family is the actuator of the muscle of that name.

The ``init`` statements run in the same walk, in source order (neurons.py holds them).

Input: the :class:`Scope` (the instance tree with its ``roles`` and ``moss`` filled by the
wiring step), the :class:`~.neurons.NeuronSymbols` and :class:`~.wiring.Wiring` so far.
Output: the actuators; the neurons and synapses it makes are added to the tree's sites,
``ns`` and ``wiring``.
"""
from __future__ import annotations

import math

from ... import model as M
from ... import syntax as S
from ...diagnostics import did_you_mean
from ..dims import ONE, ZERO_DIM
from .instances import Inst
from .neurons import NeuronSymbols, init_statement, neuron_args, synth_neuron
from .resolve import SYNERGY_ROLES
from .scope import Num, RefV, Scope
from .wiring import Wiring, add_synapse


def expand(env: Scope, ns: NeuronSymbols, wiring: Wiring) -> tuple[M.Actuator, ...]:
    """Every instance's ``synergy`` and ``init`` statements, in source order (an ``init`` sets
    a neuron of the tree; it runs here, after every neuron's own symbols), then its actuators."""
    acts: list[M.Actuator] = []
    for inst in env.tree.walk():
        for st in inst.module.body:
            if isinstance(st, S.MSynergy):
                synergy(env, ns, wiring, inst, st)
            elif isinstance(st, S.MInit):
                init_statement(env, ns, inst, st)
        if inst.moss is not None:
            acts.extend(actuators(env, inst))
    return tuple(acts)


def _parts(env: Scope, inst: Inst) -> dict[str, M.KindDef] | None:
    """The kinds of the module's ``moss PARTS`` by role, or None after a diagnostic."""
    tables = env.tables
    moss = inst.moss
    decl = env.prog.parts.get(moss.parts)
    if decl is None:
        tables.err("E011", f"unknown parts '{moss.parts}'", moss.parts_span, did_you_mean(moss.parts, env.prog.parts))
        return None
    roles = {r: env.prog.kinds.get(k) for r, k, _ in decl.roles}
    if any(roles.get(r) is None for r in SYNERGY_ROLES):
        return None
    need = {
        "window": ({"t_start", "t_end", "start_on_event", "end_on_event"}, {"phase", "gate", "start_event", "end_event"}),
        "feedforward": (set(), {"drive", "window"}),
        "gain": (set(), {"signal", "gain"}),
    }
    ok = True
    for role, (ps, ins) in need.items():
        k = roles[role]
        missing = (ps - {p.name for p in k.params}) | (ins - {i.name for i in k.inputs})
        if missing:
            tables.err("E077", f"kind {k.name} cannot be the synergy {role}: it lacks "
                       f"{', '.join(sorted(missing))}", moss.parts_span,
                       "see docs/language.md, 'Synergies', for what each part must declare")
            ok = False
    return roles if ok else None

def synergy(env: Scope, ns: NeuronSymbols, wiring: Wiring, inst: Inst, st: S.MSynergy) -> None:
    """``synergy NAME of PHASE { ... }``: its window, feedforward and feedback neurons and their
    synapses (into the instance tree, ``ns`` and ``wiring``)."""
    tables = env.tables
    if inst.moss is None:
        tables.err("E075", f"synergy {st.name}: {inst.module.name} has no moss declaration", st.span,
                   "add `moss PARTS drive TONIC motors FAMILY gate WEIGHT` to the module")
        return
    if st.name in inst.children or st.name in inst.values:
        tables.err("E020", f"'{st.name}' is defined twice in {inst.module.name}", st.span)
        return
    inst.children[st.name] = ("synergy", st.span)
    roles = _parts(env, inst)
    modv = env.value(inst, st.module)
    if roles is None or modv is None:
        return
    if not isinstance(modv, RefV) or modv.what != "module":
        tables.err("E074", f"synergy {st.name}: '{st.module.text}' is not a module instance", st.module.span)
        return
    phase_inst = env.tree.at(modv.path)
    ph, gt = phase_inst.roles.get("phase"), phase_inst.roles.get("gate")
    if ph is None or gt is None:
        miss = " and ".join(n for n, v in (("phase", ph), ("gate", gt)) if v is None)
        tables.err("E074", f"synergy {st.name}: module {phase_inst.module.name} declares no {miss}", st.module.span,
                   f"add `phase H` and `gate IP` (the neurons that mark the phase) to module {phase_inst.module.name}")
        return
    moss = inst.moss
    drive = env.neuron_ref(inst, st.drive if st.drive is not None else moss.drive, "pre")
    motors = inst.children.get(moss.motors)
    if drive is None:
        return
    if motors is None or motors[0] != "family":
        tables.err("E010", f"motors '{moss.motors}' is not a family of motor neurons in {inst.module.name}",
                   moss.motors_span, did_you_mean(moss.motors, [n for n, e in inst.children.items()
                                                                if e[0] == "family"]))
        return
    gate = env.value(inst, moss.gate, numeric=True)
    if not isinstance(gate, Num):
        return
    base = inst.sub(st.name)
    one = lambda sp: Num(M.Num(value=1.0), ONE, sp)  # noqa: E731
    # -- the window
    wk = roles["window"]
    win = f"{base}.window"
    start_off = env.value(inst, st.start.offset, numeric=True) if st.start.offset is not None else None
    end_off = env.value(inst, st.end.offset, numeric=True) if st.end.offset is not None else None
    tvals = {
        "t_start": start_off or Num(M.Num(value=0.0), ZERO_DIM, st.start.span),
        "t_end": end_off or Num(M.Num(value=math.inf), ZERO_DIM, st.end.span),
        "start_on_event": Num(M.Num(value=1.0 if st.start.event else 0.0), ONE, st.start.span),
        "end_on_event": Num(M.Num(value=1.0 if st.end.event else 0.0), ONE, st.end.span),
    }
    env.tree.add_neuron(tables, win, wk.name, st.span, None, inst)
    synth_neuron(env, ns, win, wk, tvals, st.span)
    add_synapse(env, wiring, ph.path, win, "phase", one(st.span), st.span)
    add_synapse(env, wiring, gt.path, win, "gate", gate, st.span)
    for ev, chan in ((st.start.event, "start_event"), (st.end.event, "end_event")):
        if ev is None:
            continue
        r = env.neuron_ref(inst, ev, "pre")
        if r is not None:
            add_synapse(env, wiring, r[0], win, chan, one(ev.span), ev.span)
    members = motors[2]
    muscles = [n for n, _ in (inst.muscles or ())]

    def motor(m: str, span: M.Span) -> str | None:
        if m not in members:
            code = "E076" if m in muscles else "E017"
            tables.err(code, f"'{m}' has no motor neuron in family {moss.motors}" if m in muscles else
                       f"unknown muscle '{m}'", span, did_you_mean(m, members))
            return None
        return f"{inst.sub(moss.motors)}.{m}"

    fk, gk, sk = roles["feedforward"], roles["gain"], roles["sensory"]
    for item in st.feedforward:
        mn = motor(item.muscle, item.span)
        if mn is None:
            continue
        im = f"{base}.IM_{item.muscle}"
        if im in env.tree.sites:
            tables.err("E020", f"muscle {item.muscle} is driven twice in synergy {st.name}", item.span)
            continue
        env.tree.add_neuron(tables, im, fk.name, item.span, None, inst)
        synth_neuron(env, ns, im, fk, {}, item.span)
        w = env.value(inst, item.weight, numeric=True)
        if isinstance(w, Num):
            add_synapse(env, wiring, drive[0], im, "drive", w, item.span)
        add_synapse(env, wiring, win, im, "window", one(item.span), item.span)
        add_synapse(env, wiring, im, mn, None, one(item.span), item.span)
    k = 0
    for block in st.feedback:
        for row in block.rows:
            k += 1
            mn = motor(row.muscle, row.muscle_span)
            if mn is None:
                continue
            fb = f"{base}.fb{k}"
            call = S.ECall(row.span, sk.name, row.span,
                           tuple(S.EArg(c.span, None, c) for c in row.cells) + tuple(block.kwargs))
            env.tree.add_neuron(tables, f"{fb}.SN", sk.name, row.span, call, inst)
            neuron_args(env, ns, f"{fb}.SN")
            env.tree.add_neuron(tables, f"{fb}.gain", fk.name, row.span, None, inst)
            synth_neuron(env, ns, f"{fb}.gain", fk, {}, row.span)
            env.tree.add_neuron(tables, f"{fb}.VG", gk.name, row.span, None, inst)
            synth_neuron(env, ns, f"{fb}.VG", gk, {}, row.span)
            w = env.value(inst, row.weight, numeric=True)
            if isinstance(w, Num):
                add_synapse(env, wiring, drive[0], f"{fb}.gain", "drive", w, row.weight.span)
            add_synapse(env, wiring, win, f"{fb}.gain", "window", one(row.span), row.span)
            add_synapse(env, wiring, f"{fb}.SN", f"{fb}.VG", "signal", one(row.span), row.span)
            add_synapse(env, wiring, f"{fb}.gain", f"{fb}.VG", "gain", one(row.span), row.span)
            add_synapse(env, wiring, f"{fb}.VG", mn, None, one(row.span), row.span)


def actuators(env: Scope, inst: Inst) -> list[M.Actuator]:
    """The actuators of a module with a ``moss`` declaration: each motor neuron of its family
    drives the muscle of its name."""
    tables = env.tables
    out: list[M.Actuator] = []
    moss = inst.moss
    fam = inst.children.get(moss.motors)
    if fam is None or fam[0] != "family":
        return out
    muscles = [n for n, _ in (inst.muscles or ())]
    for m in fam[2]:
        if m not in muscles:
            tables.err("E017", f"motor neuron {moss.motors}.{m}: '{m}' is not a muscle of {inst.module.name}",
                       fam[4], did_you_mean(m, muscles))
            continue
        out.append(M.Actuator(leg=inst.path, muscle=m, neuron=f"{inst.sub(moss.motors)}.{m}",
                              span=fam[4]))
    return out
