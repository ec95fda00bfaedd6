"""Lowering: a CheckedModel to flat arrays (the :class:`Layout`).

The layout fixes where every number of the model lives in the kernel's four
arrays; the generated code has these offsets as literals, the numbers
themselves come from :func:`fill_params` so that ``--set`` never recompiles.

``X`` (float64, the run's mutable state)::

    [0, N)                 u, the output of neuron n (neuron index n)
    [state blocks]         per kind, per state: one contiguous block of its instances
    [channel blocks]       per kind, per input channel: one block (the sums of the step)

``P`` (float64, parameters; slot k holds the value of symbol ``p_symbols[k]``)::

    [param blocks]         per kind, per param: one block of its instances
    [weights]              one per synapse, in model order

``I`` (int64)::

    [0, S)                 synapse k: index in X of the presynaptic output
    [S, 2S)                synapse k: index in X of the channel it feeds (picked by
                           the sign of its weight, in fill_params)
    [signal blocks]        per kind, per signal slot: the model signal index of each instance

Synapses are in model order, except that those whose negative weights go to an
inhibitory channel come first (a stable partition, ``n_abs`` of them): such a
synapse always adds ``u*|w|`` (its non-negative weights go to a channel where
``w == |w|``), the others always ``u*w``. The kernel needs no per-synapse sign
then. (Summation order within a channel stays the model's unless one channel
receives synapses of both groups.)

``D`` (float64, derived by ``prepare(P, dt, D)`` once per run)::

    D[0] = dt
    per kind, per ODE whose affine b is parametric: a block of E = exp(b*dt)
    and then a block of F = (E - 1)/b (F = dt when b == 0)
    [dw_base, dw_base + S)  the synapses' effective weights: |w| for the first
                            n_abs synapses, w for the others

Neurons are grouped by kind (one contiguous block of neuron indices per kind,
kinds in order of first appearance, instances in model order).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .errors import UserError
from .lang.expr import refs
from .model import CheckedModel, Expr, KindDef, weight_sign

__all__ = ["Layout", "KindBlock", "SynapseSlots", "lower", "fill_params", "update_params", "expr_refs", "value_params"]


def expr_refs(e: Expr):
    """(name, role) of every Ref in an expression tree."""
    for r in refs(e):
        yield r.name, r.role


@dataclass(frozen=True)
class KindBlock:
    """The neurons of one kind: indices ``first .. first+count-1``."""

    kind: KindDef
    first: int
    count: int
    paths: tuple[str, ...]
    param_base: dict[str, int]  # kind param -> P offset of its block
    state_base: dict[str, int]  # kind state -> X offset of its block
    input_base: dict[str, int]  # kind input -> X offset of its block
    signal_base: dict[str, int]  # kind signal slot -> I offset of its block
    derived_base: dict[str, tuple[int, int]]  # state with parametric affine ODE -> (D offset of E, of F)

    @property
    def name(self) -> str:
        return self.kind.name


@dataclass(frozen=True)
class SynapseSlots:
    pre: str
    post: str
    weight: str  # symbol
    pre_index: int  # X index of u[pre]
    pos_slot: int  # X index of the channel for w >= 0, -1 if not accepted
    neg_slot: int  # X index of the channel for w < 0, -1 if not accepted
    pos_inhibitory: bool
    neg_inhibitory: bool
    channel_pos: str | None
    channel_neg: str | None
    where: str  # "path:line" of the synapse


@dataclass(frozen=True)
class Layout:
    model_name: str
    blocks: tuple[KindBlock, ...]
    neurons: tuple[str, ...]  # dotted path by neuron index
    neuron_kinds: tuple[str, ...]
    signals: tuple[str, ...]  # model signal names by signal index
    synapses: tuple[SynapseSlots, ...]
    n_x: int
    n_p: int
    n_i: int
    n_d: int
    p_symbols: tuple[str, ...]  # symbol name of each P slot
    x0_symbols: tuple[tuple[int, str], ...]  # (X index, symbol) of each initial state
    signal_slots: tuple[tuple[int, int], ...]  # (I index, signal index) of each bound signal slot
    w_base: int  # P offset of the synapse weights
    i_pre: int
    i_slot: int
    n_abs: int  # synapses [0, n_abs) add u*|w|, the rest u*w
    dw_base: int  # D offset of the effective weights
    channel_base: int  # X offset of the first channel
    channel_count: int
    sources: tuple[tuple[str, str], ...] = field(default=())  # (path, sha256)
    integrator: str = "exp_euler"  # CheckedModel.integrator

    @property
    def n_neurons(self) -> int:
        return len(self.neurons)

    @property
    def n_signals(self) -> int:
        return len(self.signals)

    @property
    def n_synapses(self) -> int:
        return len(self.synapses)

    @cached_property
    def p_slots(self) -> dict[str, tuple[int, ...]]:
        """The P slots that hold each symbol's value (``p_symbols`` inverted)."""
        out: dict[str, list[int]] = {}
        for k, name in enumerate(self.p_symbols):
            out.setdefault(name, []).append(k)
        return {n: tuple(v) for n, v in out.items()}

    @cached_property
    def _neuron_index(self) -> dict[str, int]:
        return {p: k for k, p in enumerate(self.neurons)}

    @cached_property
    def _signal_index(self) -> dict[str, int]:
        return {s: k for k, s in enumerate(self.signals)}

    def output_index(self, path: str) -> int:
        """Index into X of neuron ``path``'s output u (= its neuron index)."""
        try:
            return self._neuron_index[path]
        except KeyError:
            raise KeyError(f"no neuron {path!r} in circuit {self.model_name}") from None

    def record_index(self, patterns) -> dict[str, int]:
        """What ``--record`` selects: trace key -> index into X, for every neuron output
        (``path``) and state (``path.state``) that one of the globs matches (a pattern
        without a wildcard also selects a whole module's subtree: ``LH.npg``). Unknown patterns
        raise KeyError naming the first."""
        import fnmatch

        keys: dict[str, int] = {}
        for b in self.blocks:
            for i, p in enumerate(b.paths):
                keys[p] = b.first + i
        for b in self.blocks:
            for i, p in enumerate(b.paths):
                for st, off in b.state_base.items():
                    keys[f"{p}.{st}"] = off + i
        out: dict[str, int] = {}
        for pat in patterns:
            wild = any(c in pat for c in "*?[")
            hits = [k for k in keys if fnmatch.fnmatchcase(k, pat) or
                    (not wild and k in self._neuron_index and (k == pat or k.startswith(pat + ".")))]
            if not hits:
                raise KeyError(pat)
            for k in hits:
                out[k] = keys[k]
        return out

    def signal_index(self, name: str) -> int:
        """Index k of signal ``name``: its value is ``sig[2k]``, its rate ``sig[2k+1]``."""
        try:
            return self._signal_index[name]
        except KeyError:
            raise KeyError(f"no signal {name!r} in circuit {self.model_name}") from None

    @property
    def trace_keys(self) -> tuple[str, ...]:
        """The keys of a trace: one per neuron output, in neuron-index order."""
        return self.neurons


def _neg_inhibitory(model: CheckedModel, post_kind: dict[str, str], s) -> bool:
    """Does a negative weight of this synapse go to an inhibitory channel?"""
    if s.channel_neg is None or s.post not in post_kind:
        return False
    kd = model.kinds[post_kind[s.post]]
    return any(i.name == s.channel_neg and i.mode == "inhibitory" for i in kd.inputs)


def value_params(kd: KindDef):
    """The kind's parameters that are numbers (a signal slot may also be listed as a param)."""
    slots = {sg.name for sg in kd.signals}
    return tuple(p for p in kd.params if p.name not in slots)


def _where(span) -> str:
    return f"{span.path}:{span.line}"


def lower(model: CheckedModel) -> Layout:
    """Lay a checked model out in flat arrays. Pure: same model, same layout."""
    # kinds in order of first use
    order: list[str] = []
    members: dict[str, list] = {}
    for n in model.neurons:
        if n.kind not in model.kinds:
            raise ValueError(f"neuron {n.path}: unknown kind {n.kind!r}")
        if n.kind not in members:
            order.append(n.kind)
            members[n.kind] = []
        members[n.kind].append(n)

    neurons: list[str] = []
    kinds_of: list[str] = []
    for k in order:
        for n in members[k]:
            neurons.append(n.path)
            kinds_of.append(k)
    N = len(neurons)
    index = {p: i for i, p in enumerate(neurons)}
    if len(index) != N:
        raise ValueError("duplicate neuron paths")
    signal_names = tuple(s.name for s in model.signals)
    sig_index = {s: i for i, s in enumerate(signal_names)}

    # X: outputs, then states, then channels; P: params then weights; D: dt then derived
    x_off = N
    p_off = 0
    i_sig_off = 2 * len(model.synapses)
    d_off = 1
    p_symbols: list[str] = []
    x0: list[tuple[int, str]] = []
    state_bases: list[dict[str, int]] = []
    param_bases: list[dict[str, int]] = []
    signal_bases: list[dict[str, int]] = []
    derived_bases: list[dict[str, tuple[int, int]]] = []
    for k in order:
        kd = model.kinds[k]
        ns = members[k]
        cnt = len(ns)
        pb: dict[str, int] = {}
        for prm in value_params(kd):
            pb[prm.name] = p_off
            for n in ns:
                if prm.name not in n.params:
                    raise ValueError(f"neuron {n.path}: no symbol for parameter {prm.name!r} of kind {k}")
                p_symbols.append(n.params[prm.name])
            p_off += cnt
        sb: dict[str, int] = {}
        for st in kd.states:
            sb[st.name] = x_off
            for j, n in enumerate(ns):
                if st.name not in n.inits:
                    raise ValueError(f"neuron {n.path}: no symbol for the initial value of state {st.name!r}")
                x0.append((x_off + j, n.inits[st.name]))
            x_off += cnt
        gb: dict[str, int] = {}
        for sg in kd.signals:
            gb[sg.name] = i_sig_off
            i_sig_off += cnt
        db: dict[str, tuple[int, int]] = {}
        params = {p.name for p in value_params(kd)}
        for ode in kd.odes:
            if ode.affine is not None and ode.affine.b_is_parametric:
                bad = [(nm, r) for nm, r in expr_refs(ode.affine.b) if r != "param" or nm not in params]
                if bad:
                    raise ValueError(f"kind {k}: d({ode.state})/dt has b_is_parametric but b refers to {bad}")
                db[ode.state] = (d_off, d_off + cnt)
                d_off += 2 * cnt
        param_bases.append(pb)
        state_bases.append(sb)
        signal_bases.append(gb)
        derived_bases.append(db)

    channel_base = x_off
    input_bases: list[dict[str, int]] = []
    for k in order:
        kd = model.kinds[k]
        ib: dict[str, int] = {}
        for inp in kd.inputs:
            ib[inp.name] = x_off
            x_off += len(members[k])
        input_bases.append(ib)
    channel_count = x_off - channel_base

    blocks: list[KindBlock] = []
    first = 0
    for bi, k in enumerate(order):
        cnt = len(members[k])
        blocks.append(KindBlock(
            kind=model.kinds[k], first=first, count=cnt, paths=tuple(n.path for n in members[k]),
            param_base=param_bases[bi], state_base=state_bases[bi], input_base=input_bases[bi],
            signal_base=signal_bases[bi], derived_base=derived_bases[bi]))
        first += cnt
    local = {}
    for b in blocks:
        for j, p in enumerate(b.paths):
            local[p] = (b, j)

    w_base = p_off
    syn: list[SynapseSlots] = []
    post_kind = {n.path: n.kind for n in model.neurons}
    absg = [_neg_inhibitory(model, post_kind, s) for s in model.synapses]
    ordered = ([s for s, a in zip(model.synapses, absg) if a] + [s for s, a in zip(model.synapses, absg) if not a])
    n_abs = sum(absg)
    for s in ordered:
        if s.pre not in index:
            raise ValueError(f"synapse {s.pre} -> {s.post}: unknown presynaptic neuron")
        if s.post not in index:
            raise ValueError(f"synapse {s.pre} -> {s.post}: unknown postsynaptic neuron")
        b, j = local[s.post]
        modes = {i.name: i.mode for i in b.kind.inputs}

        def slot(ch):
            if ch is None:
                return -1, False
            if ch not in b.input_base:
                raise ValueError(f"synapse {s.pre} -> {s.post}: kind {b.name} has no input {ch!r}")
            return b.input_base[ch] + j, modes[ch] == "inhibitory"

        ps, pinh = slot(s.channel_pos)
        ng, ninh = slot(s.channel_neg)
        syn.append(SynapseSlots(pre=s.pre, post=s.post, weight=s.weight, pre_index=index[s.pre],
                                pos_slot=ps, neg_slot=ng, pos_inhibitory=pinh, neg_inhibitory=ninh,
                                channel_pos=s.channel_pos, channel_neg=s.channel_neg, where=_where(s.span)))
        p_symbols.append(s.weight)
    n_p = len(p_symbols)
    dw_base = d_off
    d_off += len(syn)

    # signal bindings are structural: the I entries are fixed here
    signal_slots: list[tuple[int, int]] = []
    for b in blocks:
        for j, n in enumerate(members[b.name]):
            bound = {sb.slot: sb.signal for sb in n.signals}
            for sg in b.kind.signals:
                if sg.name not in bound:
                    raise ValueError(f"neuron {n.path}: signal slot {sg.name!r} is not bound")
                if bound[sg.name] not in sig_index:
                    raise ValueError(f"neuron {n.path}: unknown signal {bound[sg.name]!r}")
                signal_slots.append((b.signal_base[sg.name] + j, sig_index[bound[sg.name]]))
    return Layout(
        model_name=model.name, blocks=tuple(blocks), neurons=tuple(neurons), neuron_kinds=tuple(kinds_of),
        signals=signal_names, synapses=tuple(syn), n_x=x_off, n_p=n_p, n_i=i_sig_off, n_d=d_off,
        p_symbols=tuple(p_symbols), x0_symbols=tuple(x0), signal_slots=tuple(signal_slots), w_base=w_base,
        i_pre=0, i_slot=len(syn), n_abs=n_abs, dw_base=dw_base, channel_base=channel_base, channel_count=channel_count,
        sources=tuple((sf.path, sf.sha256) for sf in model.sources), integrator=model.integrator)


def fill_params(layout: Layout, symbol_values) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The arrays (P, X0, I) of one run, from evaluated symbols (SI floats).

    X0 holds the initial states (outputs and channels 0; the kernel's
    ``init_outputs`` computes u(0)). A weight whose sign its target does not
    accept raises :class:`UserError` E094.
    """
    try:
        P = np.array([symbol_values[s] for s in layout.p_symbols], dtype=np.float64)
        X0 = np.zeros(layout.n_x, dtype=np.float64)
        for xi, s in layout.x0_symbols:
            X0[xi] = symbol_values[s]
    except KeyError as exc:
        raise ValueError(f"no value for symbol {exc.args[0]!r}") from None
    P = P.reshape(layout.n_p)
    I = np.zeros(layout.n_i, dtype=np.int64)
    for k, sy in enumerate(layout.synapses):
        I[layout.i_pre + k] = sy.pre_index
    _set_slots(layout, P, I, range(len(layout.synapses)))
    for ii, k in layout.signal_slots:
        I[ii] = k
    return P, X0, I


def _set_slots(layout: Layout, P: np.ndarray, I: np.ndarray, synapses) -> None:
    """The input slot of each synapse in ``synapses`` (indices), by the sign of its weight in P:
    the one rule of which slot a weight feeds. E094 when its target does not accept that sign."""
    bad = []
    for k in synapses:
        sy = layout.synapses[k]
        w = P[layout.w_base + k]
        side = weight_sign(w, sy.pos_slot >= 0)  # a zero weight: see model.weight_sign
        if side == "pos":
            slot, sign = sy.pos_slot, "non-negative"
        elif side == "neg":
            slot, sign = sy.neg_slot, "negative"
        else:
            raise UserError("E094", f"synapse {sy.pre} -> {sy.post} ({sy.where}): weight {sy.weight} is NaN")
        if slot < 0:
            bad.append((sy, w, sign))
            continue
        I[layout.i_slot + k] = slot
    if bad:
        sy, w, sign = bad[0]
        more = f" (and {len(bad) - 1} more)" if len(bad) > 1 else ""
        accepted = "negative" if sign == "non-negative" else "non-negative"
        raise UserError(
            "E094",
            f"synapse {sy.pre} -> {sy.post} ({sy.where}): weight {sy.weight} = {w:g} is {sign}, "
            f"but {sy.post} accepts only {accepted} weights from it{more}",
            "change the sign of the weight (--set NAME=VALUE) or give the target kind such an input")


def update_params(layout: Layout, P: np.ndarray, I: np.ndarray, symbol_values, names) -> None:
    """:func:`fill_params`'s P and I again, in place, where only the symbols ``names`` changed:
    their P slots, and the input slot of each synapse whose weight is one of them (a parameter
    event's exact update; the same arrays as a whole fill, tested)."""
    changed = []
    for name in names:
        for k in layout.p_slots.get(name, ()):
            P[k] = symbol_values[name]
            changed.append(k)
    n_syn = len(layout.synapses)
    _set_slots(layout, P, I, sorted(k - layout.w_base for k in changed if 0 <= k - layout.w_base < n_syn))
