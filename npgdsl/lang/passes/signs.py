"""Pass signs: each wire becomes a synapse, its channels chosen by the sign of its
weight's final default (after the set files)."""
from __future__ import annotations

from ... import model as M
from ...diagnostics import Diagnostic
from .elaborate import Netlist
from .resolve import Program
from .values import value_or_nan


def _channels(kind: M.KindDef, post: str, channel: str | None, w: float, span: M.Span,
              err) -> tuple[str | None, str | None] | None:
    """The (positive, negative) input channels of ``post`` that a weight ``w`` feeds: its sign
    chooses (model.weight_sign: a zero weight, ``-0`` too, takes the negative channels of a
    target that takes no positive weights)."""
    modes = {i.name: i.mode for i in kind.inputs}
    if channel is not None:
        m = modes[channel]
        pos = channel if m in ("all", "excitatory") else None
        neg = channel if m in ("all", "inhibitory") else None
        negative = M.weight_sign(w, pos is not None) == "neg"
    else:
        if not modes:
            err("E060", f"{post} ({kind.name}) has no inputs; it cannot be the target of a synapse", span)
            return None
        pc = [n for n, m in modes.items() if m in ("all", "excitatory")]
        nc = [n for n, m in modes.items() if m in ("all", "inhibitory")]
        pos = pc[0] if len(pc) == 1 else None
        neg = nc[0] if len(nc) == 1 else None
        negative = M.weight_sign(w, bool(pc)) == "neg"
        need = nc if negative else pc
        if len(need) > 1:
            err("E061", f"{post} ({kind.name}) has several inputs that take this synapse: "
                     f"{', '.join(need)}", span, f"name one: `-> {post.rsplit('.', 1)[-1]}.{need[0]}`")
            return None
    sel = neg if negative else pos
    if sel is None:
        sign = "negative" if negative else "positive"
        acc = [n for n, m in modes.items() if m in (("all", "inhibitory") if negative else ("all", "excitatory"))]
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
