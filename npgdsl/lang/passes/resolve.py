"""Pass resolve: syntax trees -> Program: global tables of kinds, modules, params and
parts; kind bodies resolved to expression trees, each ODE's affine form found."""
from __future__ import annotations

import os
from dataclasses import dataclass

from ... import model as M
from ... import syntax as S
from ...diagnostics import Diagnostic, did_you_mean
from ...units import DIMENSIONLESS, DIMENSIONS, UNITS
from ..builtins import BUILTINS, BUILTINS as BUILTIN_FUNCS, CONSTANTS as BUILTIN_CONSTS
from ..dims import ONE, XD
from .parse import Parsed

SYNERGY_ROLES = ("window", "feedforward", "sensory", "gain")

@dataclass(frozen=True)
class Program:
    files: tuple[S.SourceFileTree, ...]
    roots: tuple[str, ...]
    kinds: dict[str, M.KindDef]
    kind_decls: dict[str, S.KindDecl]
    modules: dict[str, S.ModuleDecl]
    params: dict[str, S.ParamDecl]
    parts: dict[str, S.PartsDecl]
    circuits: tuple[str, ...]  # circuits declared in the root files, in order


def _span_of(node) -> M.Span:
    return node.span


def resolve_dim(d: S.DimT | None, signals: set[str] | None, diags: list[Diagnostic]) -> XD | None:
    """A dimension as written (``time``, ``N/m``, ``1/dim(s)``) -> XD."""
    if d is None:
        return None
    if isinstance(d, S.DOne):
        return ONE
    if isinstance(d, S.DName):
        if d.name in DIMENSIONS:
            return XD.of(DIMENSIONS[d.name])
        if d.name in UNITS:
            return XD.of(UNITS[d.name][1])
        hint = did_you_mean(d.name, list(DIMENSIONS) + list(UNITS))
        diags.append(Diagnostic("E044", f"unknown dimension '{d.name}'; expected a dimension "
                                f"({', '.join(k for k in DIMENSIONS if k != 'velocity')}) or a unit",
                                d.span, hint))
        return None
    if isinstance(d, S.DOf):
        if signals is None or d.name not in signals:
            diags.append(Diagnostic("E044", f"dim({d.name}): '{d.name}' is not a signal parameter of this kind",
                                    d.span, "declare it first, e.g. `s: signal`"))
            return None
        return XD(vars=((d.name, 1),))
    if isinstance(d, S.DPow):
        b = resolve_dim(d.base, signals, diags)
        return None if b is None else b ** d.power
    if isinstance(d, S.DBin):
        a = resolve_dim(d.left, signals, diags)
        b = resolve_dim(d.right, signals, diags)
        if a is None or b is None:
            return None
        return a * b if d.op == "*" else a / b
    if isinstance(d, S.DSignal):
        return None
    raise AssertionError(d)


class _KindResolver:
    """Resolves one kind's body: every name gets its role; ODEs get their affine form."""

    def __init__(self, decl: S.KindDecl, diags: list[Diagnostic]):
        self.decl = decl
        self.diags = diags
        self.signals = [p.name for p in decl.params if isinstance(p.type, S.DSignal)]
        self.params = [p.name for p in decl.params if not isinstance(p.type, S.DSignal)]
        self.inputs = [i.name for i in decl.inputs]
        self.states = [s.name for s in decl.states]
        self.signal_dims: dict[str, XD | None] = {}

    def names(self) -> list[str]:
        return self.signals + self.params + self.inputs + self.states + list(BUILTIN_CONSTS)

    def expr(self, e: S.Expr, allowed: set[str]) -> M.Expr:
        if isinstance(e, S.ENum):
            return M.Num(value=e.value)
        if isinstance(e, S.EPath):
            if len(e.parts) > 1:
                self.diags.append(Diagnostic("E010", f"'{e.text}': dotted names are not allowed inside a kind",
                                             e.span, "a kind sees only its own parameters, inputs, signals and states"))
                return M.Num(value=0.0)
            n = e.parts[0]
            role = self._role(n)
            if role is None or role not in allowed:
                if role is not None:
                    self.diags.append(Diagnostic("E010", f"'{n}' cannot be used here (it is {self._a(role)})", e.span))
                else:
                    self.diags.append(Diagnostic("E010", f"unknown name '{n}' in kind {self.decl.name}", e.span,
                                                 did_you_mean(n, self.names())))
                return M.Num(value=0.0)
            if role == "const":
                return M.Num(value=BUILTIN_CONSTS[n])
            return M.Ref(name=n, role=role)
        if isinstance(e, S.EDeriv):
            if e.name not in self.signals:
                hint = None
                if e.name in self.states:
                    hint = f"'{e.name}' is a state; write its equation as a statement `d({e.name})/dt = ...`"
                else:
                    hint = did_you_mean(e.name, self.signals)
                self.diags.append(Diagnostic("E062", f"d({e.name})/dt in an expression needs a signal parameter; "
                                             f"'{e.name}' is not one", e.span, hint))
                return M.Num(value=0.0)
            if "signal_rate" not in allowed:
                self.diags.append(Diagnostic("E010", f"d({e.name})/dt cannot be used here", e.span))
                return M.Num(value=0.0)
            return M.Ref(name=e.name, role="signal_rate")
        if isinstance(e, S.EUnary):
            return M.Unary(op=e.op, arg=self.expr(e.arg, allowed))
        if isinstance(e, S.EBinary):
            return M.Binary(op=e.op, left=self.expr(e.left, allowed), right=self.expr(e.right, allowed))
        if isinstance(e, S.ECall):
            if e.fn not in BUILTIN_FUNCS:
                self.diags.append(Diagnostic("E015", f"unknown function '{e.fn}'", e.fn_span,
                                             did_you_mean(e.fn, BUILTIN_FUNCS)))
                return M.Num(value=0.0)
            arity_error = _arity_error(e)
            if arity_error is not None:
                self.diags.append(arity_error)
            for a in e.args:
                if a.name is not None:
                    self.diags.append(Diagnostic("E032", f"{e.fn}() takes no keyword arguments", a.span))
            return M.Call(fn=e.fn, args=tuple(self.expr(a.value, allowed) for a in e.args))
        raise AssertionError(e)

    @staticmethod
    def _a(role: str) -> str:
        return {"param": "a parameter", "state": "a state", "input": "an input", "signal": "a signal"}.get(role, role)

    def _role(self, n: str) -> str | None:
        if n in self.states:
            return "state"
        if n in self.inputs:
            return "input"
        if n in self.signals:
            return "signal"
        if n in self.params:
            return "param"
        if n in BUILTIN_CONSTS:
            return "const"
        return None

    def resolve(self) -> M.KindDef:
        d = self.decl
        diags = self.diags
        seen: dict[str, M.Span] = {}
        for nm, sp in ([(p.name, p.span) for p in d.params] + [(i.name, i.span) for i in d.inputs]
                       + [(s.name, s.span) for s in d.states]):
            if nm in seen:
                diags.append(Diagnostic("E020", f"'{nm}' is declared twice in kind {d.name}", sp,
                                        notes=(("first declared here", seen[nm]),)))
            seen[nm] = sp
        sigset = set(self.signals)
        params: list[M.ParamDecl] = []

        for p in d.params:
            if isinstance(p.type, S.DSignal):
                if p.domain:
                    diags.append(Diagnostic("E044", f"signal parameter '{p.name}' cannot have a domain", p.span))
                if p.default is not None:
                    diags.append(Diagnostic("E035", f"signal parameter '{p.name}' cannot have a default", p.span))
                sd = resolve_dim(p.type.dim, None, diags) if p.type.dim is not None else None
                params.append(M.ParamDecl(name=p.name, dim=sd.base() if sd else DIMENSIONLESS, is_signal=True))
                self.signal_dims[p.name] = sd
                continue
            xd = resolve_dim(p.type, sigset, diags) if p.type is not None else ONE
            xd = xd or ONE
            default = self.expr(p.default, {"param", "const"}) if p.default is not None else None
            domain = []
            for b in p.domain:
                if b.op not in ("<", "<=", ">", ">="):
                    diags.append(Diagnostic("E044", f"a domain bound is one of <, <=, >, >=; not '{b.op}'", b.span))
                    continue
                bd = XD(*b.value.scale_dim) if b.value.unit is not None else ONE
                if b.value.value != 0.0 and bd != xd:
                    diags.append(Diagnostic("E040", f"the bound of '{p.name}' must be {xd.describe()}, got "
                                            f"{bd.describe()}", b.value.span))
                    continue
                domain.append((b.op, b.value.value))
            params.append(M.ParamDecl(name=p.name, dim=xd.base(), signal_dims=xd.vars, default=default,
                                      domain=tuple(domain)))
        states = []
        for s in d.states:
            xd = resolve_dim(s.dim, sigset, diags) if s.dim is not None else ONE
            states.append(M.StateDecl(name=s.name, dim=(xd or ONE).base(),
                                      init=self.expr(s.init, {"param", "const"})))
        body_roles = {"param", "state", "input", "signal", "signal_rate", "const"}
        odes = []
        ode_seen: dict[str, M.Span] = {}
        for o in d.odes:
            if o.state not in self.states:
                diags.append(Diagnostic("E070", f"d({o.state})/dt: '{o.state}' is not a state of kind {d.name}",
                                        o.span, did_you_mean(o.state, self.states) or
                                        f"declare it: `state {o.state} = 0`"))
                continue
            if o.state in ode_seen:
                diags.append(Diagnostic("E073", f"a second equation for d({o.state})/dt", o.span,
                                        notes=(("the first is here", ode_seen[o.state]),)))
                continue
            ode_seen[o.state] = o.span
            rhs = self.expr(o.rhs, body_roles)
            odes.append(M.ODE(state=o.state, rhs=rhs, affine=affine_form(rhs, o.state), span=o.span))
        clamps = []
        for c in d.clamps:
            if c.state not in self.states:
                diags.append(Diagnostic("E078", f"clamp: '{c.state}' is not a state of kind {d.name}", c.span,
                                        did_you_mean(c.state, self.states)))
                continue
            clamps.append(M.Clamp(state=c.state, op=c.op if c.op in ("<=", ">=") else "<=",
                                  bound=self.expr(c.bound, body_roles), span=c.span))
            if c.op not in ("<=", ">="):
                diags.append(Diagnostic("E046", f"clamp takes <= or >=, not {c.op}", c.span))
        resets = []
        for w in d.whens:
            assigns = []
            for a in w.assigns:
                if a.name not in self.states:
                    role = self._role(a.name)
                    diags.append(Diagnostic(
                        "E071", f"'{a.name}' is {self._a(role) if role else 'not declared'}; only states can be assigned",
                        a.span, did_you_mean(a.name, self.states)))
                    continue
                assigns.append((a.name, self.expr(a.value, body_roles)))
            resets.append(M.Reset(cond=self.expr(w.cond, body_roles), assigns=tuple(assigns), span=w.span))
        if not d.outputs:
            diags.append(Diagnostic("E072", f"kind {d.name} has no output", d.span, "add `output <expression>`"))
            output: M.Expr = M.Num(value=0.0)
        else:
            for extra in d.outputs[1:]:
                diags.append(Diagnostic("E020", f"kind {d.name} has a second output", extra.span,
                                        notes=(("the first is here", d.outputs[0].span),)))
            output = self.expr(d.outputs[0].expr, body_roles)
        return M.KindDef(
            name=d.name, params=tuple(params),
            inputs=tuple(M.InputDecl(name=i.name, mode=i.mode) for i in d.inputs),
            signals=tuple(M.SignalDecl(name=s, dim=self.signal_dims[s].base() if self.signal_dims.get(s) else None)
                          for s in self.signals),
            states=tuple(states), odes=tuple(odes), clamps=tuple(clamps), resets=tuple(resets),
            output=output, span=d.span, output_span=d.outputs[0].span if d.outputs else None, doc=d.doc,
        )


# -- affine decomposition of an ODE right-hand side ---------------------------


def _contains(e: M.Expr, x: str) -> bool:
    if isinstance(e, M.Ref):
        return e.role == "state" and e.name == x
    if isinstance(e, M.Num):
        return False
    if isinstance(e, M.Unary):
        return _contains(e.arg, x)
    if isinstance(e, M.Binary):
        return _contains(e.left, x) or _contains(e.right, x)
    if isinstance(e, M.Call):
        return any(_contains(a, x) for a in e.args)
    raise AssertionError(e)


def _is_zero(e: M.Expr) -> bool:
    return isinstance(e, M.Num) and e.value == 0.0


def _add(a: M.Expr, b: M.Expr, op: str = "+") -> M.Expr:
    if _is_zero(b):
        return a
    if _is_zero(a):
        return b if op == "+" else M.Unary(op="neg", arg=b)
    return M.Binary(op=op, left=a, right=b)


def _mul(a: M.Expr, b: M.Expr) -> M.Expr:
    if _is_zero(a) or _is_zero(b):
        return M.Num(value=0.0)
    if isinstance(a, M.Num) and a.value == 1.0:
        return b
    if isinstance(b, M.Num) and b.value == 1.0:
        return a
    return M.Binary(op="*", left=a, right=b)


def _div(a: M.Expr, b: M.Expr) -> M.Expr:
    if _is_zero(a):
        return M.Num(value=0.0)
    return M.Binary(op="/", left=a, right=b)


def _affine(e: M.Expr, x: str) -> tuple[M.Expr, M.Expr] | None:
    zero = M.Num(value=0.0)
    if not _contains(e, x):
        return e, zero
    if isinstance(e, M.Ref):
        return zero, M.Num(value=1.0)
    if isinstance(e, M.Unary) and e.op == "neg":
        r = _affine(e.arg, x)
        if r is None:
            return None
        a, b = r
        return (zero if _is_zero(a) else M.Unary(op="neg", arg=a)), (zero if _is_zero(b) else M.Unary(op="neg", arg=b))
    if isinstance(e, M.Binary):
        if e.op in ("+", "-"):
            l, r = _affine(e.left, x), _affine(e.right, x)
            if l is None or r is None:
                return None
            return _add(l[0], r[0], e.op), _add(l[1], r[1], e.op)
        if e.op == "*":
            l, r = _affine(e.left, x), _affine(e.right, x)
            if l is None or r is None:
                return None
            if _is_zero(l[1]):
                return _mul(e.left, r[0]), _mul(e.left, r[1])
            if _is_zero(r[1]):
                return _mul(l[0], e.right), _mul(l[1], e.right)
            return None
        if e.op == "/" and not _contains(e.right, x):
            l = _affine(e.left, x)
            if l is None:
                return None
            return _div(l[0], e.right), _div(l[1], e.right)
    return None


def _only_params(e: M.Expr) -> bool:
    if isinstance(e, M.Num):
        return True
    if isinstance(e, M.Ref):
        return e.role == "param"
    if isinstance(e, M.Unary):
        return _only_params(e.arg)
    if isinstance(e, M.Binary):
        return _only_params(e.left) and _only_params(e.right)
    if isinstance(e, M.Call):
        return all(_only_params(a) for a in e.args)
    return False


def affine_form(rhs: M.Expr, x: str) -> M.Affine | None:
    """``rhs == a + b*x`` with a, b free of x, or None (then forward Euler)."""
    r = _affine(rhs, x)
    if r is None:
        return None
    a, b = r
    return M.Affine(a=a, b=b, b_is_parametric=_only_params(b))


def resolve(parsed: Parsed) -> tuple[Program, tuple[Diagnostic, ...]]:
    diags: list[Diagnostic] = []
    kinds: dict[str, M.KindDef] = {}
    kind_decls: dict[str, S.KindDecl] = {}
    modules: dict[str, S.ModuleDecl] = {}
    params: dict[str, S.ParamDecl] = {}
    parts: dict[str, S.PartsDecl] = {}
    where: dict[str, M.Span] = {}
    circuits: list[str] = []
    for f in parsed.files:
        for item in f.items:
            name = getattr(item, "name", None)
            if name is None:
                continue
            if name in where:
                diags.append(Diagnostic("E020", f"'{name}' is defined twice", item.span,
                                        notes=(("first defined here", where[name]),)))
                continue
            where[name] = item.span
            if isinstance(item, S.KindDecl):
                kind_decls[name] = item
                kinds[name] = _KindResolver(item, diags).resolve()
            elif isinstance(item, S.ModuleDecl):
                modules[name] = item
                if item.is_circuit and os.path.realpath(f.path) in parsed.roots:
                    circuits.append(name)
                if not item.is_circuit:
                    for st in item.body:
                        if isinstance(st, S.MRecord):
                            diags.append(Diagnostic("E055", f"`record` in module {name}: what a run records goes "
                                                    "in a circuit", st.span,
                                                    "write `record \"...\"` inside `circuit NAME { ... }`"))
                        if isinstance(st, S.MSetFile):
                            diags.append(Diagnostic(
                                "E097", f"`set \"{st.target}\"` in module {name}: an overrides file goes in a circuit",
                                st.span, "its names are symbol paths from the circuit (LH.npg.extensor.T1.tau): "
                                         "write `set \"FILE\"` inside `circuit NAME { ... }`"))
            elif isinstance(item, S.ParamDecl):
                params[name] = item
            elif isinstance(item, S.PartsDecl):
                parts[name] = item
    for p in parts.values():
        seen_roles = set()
        for role, kind, span in p.roles:
            if role not in SYNERGY_ROLES:
                diags.append(Diagnostic("E077", f"unknown synergy part '{role}'", span,
                                        did_you_mean(role, SYNERGY_ROLES) or f"the parts are {', '.join(SYNERGY_ROLES)}"))
            elif kind not in kinds:
                diags.append(Diagnostic("E011", f"unknown kind '{kind}' for synergy part '{role}'", span,
                                        did_you_mean(kind, kinds)))
            seen_roles.add(role)
        missing = [r for r in SYNERGY_ROLES if r not in seen_roles]
        if missing:
            diags.append(Diagnostic("E077", f"parts {p.name} does not name the kind for: {', '.join(missing)}",
                                    p.span))
    return Program(parsed.files, parsed.roots, kinds, kind_decls, modules, params, parts, tuple(circuits)), tuple(diags)


def _arity_error(e: S.ECall) -> Diagnostic | None:
    """E030 when a call of a built-in function has the wrong number of arguments."""
    b = BUILTINS[e.fn]
    n = len(e.args)
    if b.arity_ok(n):
        return None
    want = f"{b.min_args}" if b.max_args == b.min_args else f"at least {b.min_args}"
    return Diagnostic("E030", f"{e.fn}() takes {want} argument(s), got {n}", e.span)
