"""Pass signs: each wire becomes a synapse, its channels chosen by the sign of its
weight's final default (after the set files)."""
from __future__ import annotations

import math

from ... import model as M
from ...diagnostics import Diagnostic
from .elaborate import Netlist
from .resolve import Program
from .values import value_or_nan


def _channels(kind: M.KindDef, post: str, channel: str | None, w: float, span: M.Span,
              err) -> tuple[str | None, str | None] | None:
    modes = {i.name: i.mode for i in kind.inputs}
    if channel is not None:
        m = modes[channel]
        pos = channel if m in ("all", "excitatory") else None
        neg = channel if m in ("all", "inhibitory") else None
    else:
        if not modes:
            err("E060", f"{post} ({kind.name}) has no inputs; it cannot be the target of a synapse", span)
            return None
        pc = [n for n, m in modes.items() if m in ("all", "excitatory")]
        nc = [n for n, m in modes.items() if m in ("all", "inhibitory")]
        pos = pc[0] if len(pc) == 1 else None
        neg = nc[0] if len(nc) == 1 else None
        need = pc if w >= 0 or math.isnan(w) else nc
        if len(need) > 1:
            err("E061", f"{post} ({kind.name}) has several inputs that take this synapse: "
                     f"{', '.join(need)}", span, f"name one: `-> {post.rsplit('.', 1)[-1]}.{need[0]}`")
            return None
    sel = pos if (w >= 0 or math.isnan(w)) else neg
    if sel is None:
        sign = "positive" if w >= 0 else "negative"
        acc = [n for n, m in modes.items() if m in (("all", "excitatory") if w >= 0 else ("all", "inhibitory"))]
        if w == 0:  # -0 included: a zero weight takes the positive channels, which this target lacks
            err("E060", f"a zero weight cannot feed {post} ({kind.name})" +
                     (f" input '{channel}' ({modes[channel]})" if channel else "") +
                     ": a weight's sign chooses its channel, and zero counts as positive", span,
                     f"inputs that take positive weights: {', '.join(acc)}" if acc else
                     f"{kind.name} takes only negative weights: give the weight a sign, or scale the "
                     "signal by a VariableGain whose gain is a Tonic(level) that may be 0")
            return None
        err("E060", f"a {sign} weight ({w:g}) cannot feed {post} ({kind.name})" +
                 (f" input '{channel}' ({modes[channel]})" if channel else ""), span,
                 f"inputs that take {sign} weights: {', '.join(acc)}" if acc else
                 f"{kind.name} takes no {sign} weights")
        return None
    return pos, neg



def signs(prog: Program, net: Netlist) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    """Each wire becomes a synapse: the channels of its target that take a weight of each
    sign, checked against the sign of the weight's default (after the `set` files)."""
    import dataclasses

    diags: list[Diagnostic] = []

    def err(code, msg, span, hint=None, notes=()):
        diags.append(Diagnostic(code, msg, span, hint, tuple(notes)))

    synapses = []
    for w in net.wires:
        value = value_or_nan(net, w.weight)  # the values pass: NaN where it was reported
        ch = _channels(prog.kinds[w.post_kind], w.post, w.channel, value, w.span, err)
        if ch is not None:
            synapses.append(M.Synapse(pre=w.pre, post=w.post, channel_pos=ch[0], channel_neg=ch[1],
                                      weight=w.weight, span=w.span))
    return dataclasses.replace(net, synapses=tuple(synapses)), tuple(diags)
