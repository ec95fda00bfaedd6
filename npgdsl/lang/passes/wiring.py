"""Elaborate, step 4: the wiring statements of each instance. A synapse ``pre -> post w`` becomes
a :class:`Wire` and its weight the symbol ``pre->post[.channel]`` (E022 for a second synapse
between the same two neurons); ``phase H`` / ``gate IP`` name a module's phase neurons and
``moss ...`` its motor system (read by the synergy step).

Input: the :class:`Scope` (the instance tree, its scopes bound). Output: :class:`Wiring` (the
wires, in source order); it fills each instance's ``roles`` and ``moss``; weights go to the
Tables.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ... import model as M
from ... import syntax as S
from ..dims import ONE
from .instances import Inst
from .netlist import Obligation, Wire
from .scope import Num, RefV, Scope


@dataclass
class Wiring:
    """The synapses made so far (the synergy step adds its own)."""

    wires: list[Wire] = field(default_factory=list)
    keys: dict[tuple[str, str, str | None], M.Span] = field(default_factory=dict)  # (pre, post, channel) -> where


def add_synapse(env: Scope, wiring: Wiring, pre: str, post: str, channel: str | None, weight: Num,
                span: M.Span) -> None:
    """A synapse ``pre -> post`` (into ``channel``, if named) of weight ``weight``."""
    tables = env.tables
    key = (pre, post, channel)
    if key in wiring.keys:
        tables.err("E022", f"a second synapse {pre} -> {post}", span,
                   "add the weights into one synapse", notes=(("the first is here", wiring.keys[key]),))
        return
    wiring.keys[key] = span
    tables.obligations.append(Obligation(ONE, weight.dim, weight.span, "a synaptic weight"))
    name = f"{pre}->{post}" + (f".{channel}" if channel else "")
    tables.add_symbol(name, ONE, weight.sexpr, "weight", span)
    wiring.wires.append(Wire(pre, post, env.tree.sites[post].kind, channel, name, span))


def wire(env: Scope) -> Wiring:
    """The synapses, roles and moss declarations of every instance (all roles are known
    before any synergy reads them)."""
    wiring = Wiring()
    for inst in env.tree.walk():
        wire_statements(env, wiring, inst)
    return wiring


def wire_statements(env: Scope, wiring: Wiring, inst: Inst) -> None:
    """The synapses, roles and moss declaration of one instance, in source order."""
    for st in inst.module.body:
        if isinstance(st, S.MSynapse):
            _synapse(env, wiring, inst, st)
        elif isinstance(st, S.MRole):
            v = env.value(inst, st.target)
            if isinstance(v, RefV) and v.what == "neuron":
                inst.roles[st.what] = v
            elif v is not None:
                env.tables.err("E013", f"{st.what} must name a neuron; '{st.target.text}' is a {v.what}"
                               if isinstance(v, RefV) else f"{st.what} must name a neuron", st.target.span)
        elif isinstance(st, S.MMoss):
            if inst.moss is not None:
                env.tables.err("E020", "a second moss declaration", st.span)
            inst.moss = st


def _synapse(env: Scope, wiring: Wiring, inst: Inst, st: S.MSynapse) -> None:
    pre = env.neuron_ref(inst, st.pre, "pre")
    post = env.neuron_ref(inst, st.post, "post")
    w = env.value(inst, st.weight, numeric=True)
    if pre is None or post is None or not isinstance(w, Num):
        return
    sites = env.tree.sites
    if pre[0] not in sites or post[0] not in sites:
        return  # an unfilled slot: reported by the slot check
    add_synapse(env, wiring, pre[0], post[0], post[1], w, st.span)
