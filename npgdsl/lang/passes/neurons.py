"""Elaborate, step 3: each neuron's symbols. A kind instance's arguments bound to its kind's
parameters and evaluated in the caller's scope (a ``Num`` per numeric parameter, a body signal
per signal parameter), the kind's defaults for the rest, one symbol per state's initial value;
the ``init`` statements that override one; the parts a synergy makes (their parameters given
by the synergy or the kind's defaults).

Input: the :class:`Scope` (the Program, the instance tree with its neuron sites, the Tables).
Output: :class:`NeuronSymbols` (per neuron: parameter -> symbol, state -> initial-value symbol,
its signal bindings); the symbols and obligations go to the Tables.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ... import model as M
from ... import syntax as S
from ...diagnostics import did_you_mean
from ...units import describe_dim
from ..builtins import BUILTINS
from ..dims import ONE, XD
from .instances import Inst
from .netlist import Obligation
from .scope import Num, RefV, Scope, SigV

# per kind, once: its parameter names, each one's declared dimension, whether any dimension
# depends on a signal (``dim(s)``), each state's dimension, each parameter's obligation's name
KindPlan = tuple[list[str], dict[str, XD], bool, dict[str, XD], dict[str, str]]


@dataclass
class NeuronSymbols:
    """Per neuron path: parameter -> symbol, state -> initial-value symbol, signal bindings."""

    params: dict[str, dict[str, str]] = field(default_factory=dict)
    inits: dict[str, dict[str, str]] = field(default_factory=dict)
    signals: dict[str, list[M.SignalBinding]] = field(default_factory=dict)
    init_set: dict[str, M.Span] = field(default_factory=dict)  # `init` statements: symbol -> where
    plans: dict[str, KindPlan] = field(default_factory=dict)  # kind name -> its plan (a cache)

    def neurons(self, sites) -> tuple[M.Neuron, ...]:
        """The neuron records, in the order of ``sites`` (path -> Site)."""
        return tuple(M.Neuron(path=p, kind=info.kind, params=self.params.get(p, {}), inits=self.inits.get(p, {}),
                              signals=tuple(self.signals.get(p, ())), span=info.span) for p, info in sites.items())


def neuron_symbols(env: Scope) -> NeuronSymbols:
    """The symbols of every neuron the instance tree holds (the synergy step adds its own)."""
    ns = NeuronSymbols()
    for p in list(env.tree.sites):
        neuron_args(env, ns, p)
    return ns


def neuron_args(env: Scope, ns: NeuronSymbols, path: str) -> None:
    """The symbols of the neuron at ``path`` from its call's arguments (in its scope) and its
    kind's defaults: one per numeric parameter, one per state's initial value; its signals."""
    tables = env.tables
    info = env.tree.sites[path]
    kind = env.prog.kinds[info.kind]
    call: S.ECall = info.call
    scope: Inst = info.scope
    names, dims, any_signal_dims, state_dims, whats = _kind_plan(ns, kind)
    bound = env.bind_args(call, names, f"kind {kind.name}")
    params: dict[str, str] = {}
    sigs: list[M.SignalBinding] = []
    slot_sig: dict[str, str] = {}
    pending: list[tuple[M.ParamDecl, Num, str]] = []  # (parameter, value, symbol)
    for p in kind.params:
        arg = bound.get(p.name)
        if p.is_signal:
            if arg is None:
                tables.err("E031", f"kind {kind.name} needs signal '{p.name}'", call.span,
                           "e.g. length(IP), force(Sol), velocity(PB) or contact(foot)")
                continue
            v = env.value(scope, arg.value)
            if v is None:
                continue
            if not isinstance(v, SigV):
                tables.err("E062", f"parameter '{p.name}' of {kind.name} is a signal; expected length(M), "
                           f"velocity(M), force(M) or contact(F)", arg.span)
                continue
            sdecl = next(s for s in kind.signals if s.name == p.name)
            if sdecl.dim is not None and tables.signals[v.name].dim != sdecl.dim:
                tables.err("E040", f"signal '{p.name}' of {kind.name} must be {describe_dim(sdecl.dim)}; "
                           f"{v.name} is {describe_dim(tables.signals[v.name].dim)}", arg.span)
            sigs.append(M.SignalBinding(slot=p.name, signal=v.name))
            slot_sig[p.name] = v.name
            continue
        sym = f"{path}.{p.name}"
        params[p.name] = sym
        if arg is None:
            if p.default is None:
                tables.err("E031", f"kind {kind.name} needs argument '{p.name}'", call.span,
                           f"its parameters are ({', '.join(names)})")
                continue
            sexpr = kind_expr_to_sexpr(p.default, kind, path)
            tables.add_symbol(sym, dims[p.name], sexpr, "neuron_param", call.span)
            continue
        v = env.value(scope, arg.value)
        if v is None:
            continue
        if isinstance(v, SigV):
            tables.err("E062", f"parameter '{p.name}' of {kind.name} takes a number, not a signal", arg.span)
            continue
        if isinstance(v, RefV):
            tables.err("E035", f"parameter '{p.name}' of {kind.name} takes a number; '{v.path}' is a {v.what}",
                       arg.span)
            continue
        pending.append((p, v, sym))
        tables.symbols[sym] = None  # placeholder, dims set below
    sig_env = tuple(sorted(slot_sig.items()))
    sig_dims = {k: tables.signal_dim(n) for k, n in slot_sig.items()} if any_signal_dims else {}
    for p, v, sym in pending:
        expected = dims[p.name]
        tables.obligations.append(Obligation(expected, v.dim, v.span, whats[p.name], sig_env))
        concrete = expected.subst(sig_dims)
        tables.add_symbol(sym, concrete if not concrete.vars else ONE, v.sexpr, "neuron_param", v.span)
    # fix signal-dependent dims of defaulted params
    for p in kind.params if any_signal_dims else ():
        if p.signal_dims and not p.is_signal and params.get(p.name) in tables.symbols:
            sym = params[p.name]
            s = tables.symbols[sym]
            if s is not None and bound.get(p.name) is None:
                xd = XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims).subst(
                    {k: tables.signal_dim(n) for k, n in slot_sig.items()})
                tables.add_symbol(sym, xd if not xd.vars else ONE, s.default, s.origin, s.span)
    for _, _, sym in pending:  # placeholders not filled (none, unless a check above failed)
        if tables.symbols.get(sym, 0) is None:
            del tables.symbols[sym]
    ns.params[path] = params
    ns.signals[path] = sigs
    inits = {}
    for st in kind.states:
        sym = f"{path}.{st.name}.init"
        inits[st.name] = sym
        tables.add_symbol(sym, state_dims[st.name], kind_expr_to_sexpr(st.init, kind, path), "init", info.span)
    ns.inits[path] = inits


def _kind_plan(ns: NeuronSymbols, kind: M.KindDef) -> KindPlan:
    """Per kind, once: its parameter names, each one's declared dimension, whether any
    dimension depends on a signal (``dim(s)``), each state's dimension, and what each
    parameter's obligation is called."""
    plan = ns.plans.get(kind.name)
    if plan is None:
        dims = {p.name: XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims) for p in kind.params}
        plan = ([p.name for p in kind.params], dims, any(p.signal_dims for p in kind.params),
                {st.name: XD.of(st.dim) for st in kind.states},
                {p.name: f"argument '{p.name}' of {kind.name}" for p in kind.params})
        ns.plans[kind.name] = plan
    return plan


def init_statement(env: Scope, ns: NeuronSymbols, inst: Inst, st: S.MInit) -> None:
    """``init path.to.neuron.state = value``: that neuron's initial value of a state."""
    tables = env.tables
    parts = st.target.parts
    if len(parts) < 2:
        tables.err("E078", "init names a state of a neuron: `init path.to.neuron.state = value`", st.target.span)
        return
    ref = env.neuron_ref(inst, S.EPath(st.target.span, parts[:-1]), "pre")
    if ref is None:
        return
    path = ref[0]
    kind = env.prog.kinds[env.tree.sites[path].kind]
    state = parts[-1]
    states = [s.name for s in kind.states]
    if state not in states:
        tables.err("E078", f"{kind.name} has no state '{state}'", st.target.span,
                   did_you_mean(state, states) or (f"its states are {', '.join(states)}" if states else
                                                   f"{kind.name} has no states"))
        return
    sym = f"{path}.{state}.init"
    if sym in ns.init_set:
        tables.err("E020", f"the initial value of {path}.{state} is set twice", st.span,
                   notes=(("first set here", ns.init_set[sym]),))
        return
    val = env.value(inst, st.value, numeric=True)
    if not isinstance(val, Num):
        return
    ns.init_set[sym] = st.span
    sd = next(s.dim for s in kind.states if s.name == state)
    tables.obligations.append(Obligation(XD.of(sd), val.dim, val.span, f"the initial value of {state}"))
    tables.add_symbol(sym, XD.of(sd), val.sexpr, "init", st.span)


def synth_neuron(env: Scope, ns: NeuronSymbols, path: str, kind: M.KindDef, values: dict[str, Num],
                 span: M.Span) -> None:
    """A neuron made by a synergy: its parameters come from ``values`` or the kind's defaults."""
    tables = env.tables
    params = {}
    for p in kind.params:
        if p.is_signal:
            tables.err("E077", f"kind {kind.name} takes a signal and cannot be a synergy part here", span)
            continue
        sym = f"{path}.{p.name}"
        params[p.name] = sym
        v = values.get(p.name)
        if v is not None:
            exp = XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims)
            tables.obligations.append(Obligation(exp, v.dim, v.span, f"{p.name} of {kind.name}"))
            tables.add_symbol(sym, exp, v.sexpr, "neuron_param", span)
        elif p.default is not None:
            tables.add_symbol(sym, XD.of(p.dim), kind_expr_to_sexpr(p.default, kind, path), "neuron_param", span)
        else:
            tables.err("E031", f"kind {kind.name} needs '{p.name}', which a synergy does not provide", span)
    ns.params[path] = params
    ns.signals[path] = []
    inits = {}
    for st in kind.states:
        sym = f"{path}.{st.name}.init"
        inits[st.name] = sym
        tables.add_symbol(sym, XD.of(st.dim), kind_expr_to_sexpr(st.init, kind, path), "init", span)
    ns.inits[path] = inits


def kind_expr_to_sexpr(e: M.Expr, kind: M.KindDef, path: str) -> M.Expr:
    """A kind-level default (over the kind's params) -> a symbol expression over the symbols
    of the neuron at ``path`` (each numeric parameter ``p`` is the symbol ``path.p``)."""
    if isinstance(e, M.Num):  # the common case: a number, shared as it is
        return e
    numeric = {p.name for p in kind.params if not p.is_signal}

    def conv(x: M.Expr) -> M.Expr:
        if isinstance(x, M.Num):
            return x
        if isinstance(x, M.Ref):
            if x.role == "param" and x.name in numeric:
                return M.Ref(name=f"{path}.{x.name}", role="symbol")
            return M.Num(value=math.nan)
        if isinstance(x, M.Unary) and x.op == "neg":
            return M.Unary(op="neg", arg=conv(x.arg))
        if isinstance(x, M.Binary) and x.op in ("+", "-", "*", "/", "^"):
            return M.Binary(op=x.op, left=conv(x.left), right=conv(x.right))
        if isinstance(x, M.Call) and BUILTINS[x.fn].numeric:
            return M.Call(fn=x.fn, args=tuple(conv(a) for a in x.args))
        return M.Num(value=math.nan)

    return conv(e)
