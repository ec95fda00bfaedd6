"""The front end: source files -> :class:`~npgdsl.model.CheckedModel`.

Named passes, each a pure function of the previous pass's value (plus the
diagnostics it found):

    parse      files (and their imports) -> syntax trees           (npgdsl.syntax)
    resolve    syntax trees -> Program: global tables, kinds resolved
    elaborate  Program -> Netlist per circuit: templates instanced, names
               resolved to dotted paths, synergies expanded, symbols made
    units      Program + Netlist -> dimension diagnostics
    bindings   Netlist (+ a body, optional) -> binding diagnostics
    assemble   Netlist -> CheckedModel

``check_files(paths)`` runs them all and returns every model and every
diagnostic; ``run_passes(paths, until=NAME)`` stops after a pass (used by
``npgc compile --dump``).
"""
from __future__ import annotations

import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

from . import model as M
from . import syntax as S
from .diagnostics import Diagnostic, did_you_mean
from .resources import circuits_dir
from .trunksig import trunk_signal
from .units import DIMENSIONS, DIMENSIONLESS, FORCE, FREQUENCY, UNITS, describe_dim, format_dim

PASSES: tuple[tuple[str, str], ...] = (
    ("parse", "source text and imports -> syntax trees (grammar/npgdsl.lark)"),
    ("resolve", "global tables of kinds, modules, params and parts; kind bodies resolved"),
    ("elaborate", "templates instanced, names resolved to dotted paths, synergies expanded, symbols made "
                  "(a circuit's `set \"FILE\"` overrides applied to their defaults)"),
    ("units", "dimensions of kind equations, arguments and weights checked"),
    ("bindings", "signals, feet and motor neurons checked against the legs (and a body, if given)"),
    ("assemble", "the checked model (pydantic, JSON schema: npgc schema)"),
    ("lower", "the checked model -> flat arrays and offsets (npgdsl.lower)"),
    ("codegen", "the layout -> kernel source (npgdsl.codegen, templates in codegen/)"),
)

SIGNAL_QUANTITIES: dict[str, M.Dim] = {
    "length": DIMENSIONLESS,  # normalised by the muscle's natural length
    "velocity": FREQUENCY,  # natural lengths per second
    "force": FORCE,
    "contact": DIMENSIONLESS,  # 0 or 1
    "grf": FORCE,  # the foot's vertical ground reaction force
    "trunk": DIMENSIONLESS,  # a body-level signal of the trunk (npgdsl/trunksig.py); dim per subject
}
FOOT_QUANTITIES = ("contact", "grf")

BUILTIN_FUNCS = {"exp": 1, "log": 1, "sqrt": 1, "abs": 1, "tanh": 1, "min": -2, "max": -2,
                 "clip": 3, "select": 3}
BUILTIN_CONSTS = {"inf": math.inf, "pi": math.pi}
SYNERGY_ROLES = ("window", "feedforward", "sensory", "gain")


# ============================================================================
# Dimensions with signal variables (for kinds like Sensory)
# ============================================================================


@dataclass(frozen=True)
class XD:
    m: int = 0
    kg: int = 0
    s: int = 0
    vars: tuple[tuple[str, int], ...] = ()

    @staticmethod
    def of(d: M.Dim) -> "XD":
        return XD(d.m, d.kg, d.s)

    def _v(self) -> dict[str, int]:
        return dict(self.vars)

    def __mul__(self, o: "XD") -> "XD":
        v = self._v()
        for k, p in o.vars:
            v[k] = v.get(k, 0) + p
        return XD(self.m + o.m, self.kg + o.kg, self.s + o.s, tuple(sorted((k, p) for k, p in v.items() if p)))

    def __truediv__(self, o: "XD") -> "XD":
        return self * o ** -1

    def __pow__(self, n: int) -> "XD":
        return XD(self.m * n, self.kg * n, self.s * n, tuple((k, p * n) for k, p in self.vars))

    def base(self) -> M.Dim:
        return M.Dim(m=self.m, kg=self.kg, s=self.s)

    def subst(self, env: dict[str, M.Dim]) -> "XD":
        out = XD(self.m, self.kg, self.s)
        for k, p in self.vars:
            if k in env:
                out = out * XD.of(env[k]) ** p
            else:
                out = out * XD(vars=((k, p),))
        return out

    def __str__(self) -> str:
        txt = format_dim(self.base()) if (self.m or self.kg or self.s) else ""
        for k, p in self.vars:
            piece = f"dim({k})" + (f"^{p}" if p not in (1, -1) else "")
            if p < 0:
                txt = (txt or "1") + "/" + piece
            else:
                txt = (txt + "*" if txt else "") + piece
        return txt or "1"

    def describe(self) -> str:
        if not self.vars:
            return describe_dim(self.base())
        return f"a quantity in {self}"


ONE = XD()
ZERO_DIM = "any"  # a bare 0 fits every dimension
BOOL = "bool"


# ============================================================================
# Pass: parse (with imports)
# ============================================================================


@dataclass(frozen=True)
class Parsed:
    files: tuple[S.SourceFileTree, ...]
    roots: tuple[str, ...]  # the files the user named


def _read(path: str) -> str | None:
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except (OSError, UnicodeDecodeError):
        return None


def resolve_import(target: str, importer: str) -> str | None:
    """An import is looked up beside the importing file, then in the library (circuits/)."""
    cands = [Path(importer).parent / target, circuits_dir() / target]
    for c in cands:
        if c.is_file():
            return display_path(str(c))
    return None


def parse_pass(paths: Sequence[str], sources: dict[str, str] | None = None) -> tuple[Parsed, tuple[Diagnostic, ...]]:
    sources = dict(sources or {})
    diags: list[Diagnostic] = []
    files: list[S.SourceFileTree] = []
    seen: set[str] = set()
    roots = []

    def load(path: str, span: M.Span | None):
        key = os.path.realpath(path)
        if key in seen:
            return
        seen.add(key)
        text = sources.get(path, sources.get(os.path.normpath(path)))
        path = display_path(path) if text is None else path
        if text is None:
            text = _read(path)
        if text is None:
            if span is None:
                diags.append(Diagnostic("E092", f"cannot read file '{path}'", None,
                                        "check the path" if not os.path.exists(path) else None))
            return
        tree, d = S.parse(text, path)
        diags.extend(d)
        if tree is None:
            return
        files.append(tree)
        for item in tree.items:
            if isinstance(item, S.ImportDecl):
                found = resolve_import(item.target, path)
                if found is None:
                    lib = sorted(str(p.relative_to(circuits_dir())) for p in circuits_dir().rglob("*.circuit"))
                    hint = did_you_mean(item.target, lib)
                    diags.append(Diagnostic(
                        "E051", f"import not found: '{item.target}' (looked beside {path} and in the library {circuits_dir()})",
                        item.span, hint))
                else:
                    load(found, item.span)

    for p in paths:
        roots.append(os.path.realpath(p))
        load(p, None)
    return Parsed(tuple(files), tuple(roots)), tuple(diags)


# ============================================================================
# Pass: resolve
# ============================================================================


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
            arity = BUILTIN_FUNCS[e.fn]
            n = len(e.args)
            if (arity > 0 and n != arity) or (arity < 0 and n < -arity):
                want = f"{arity}" if arity > 0 else f"at least {-arity}"
                self.diags.append(Diagnostic("E030", f"{e.fn}() takes {want} argument(s), got {n}", e.span))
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
                if p.default is not None:
                    diags.append(Diagnostic("E035", f"signal parameter '{p.name}' cannot have a default", p.span))
                sd = resolve_dim(p.type.dim, None, diags) if p.type.dim is not None else None
                params.append(M.ParamDecl(name=p.name, dim=sd.base() if sd else DIMENSIONLESS, is_signal=True))
                self.signal_dims[p.name] = sd
                continue
            xd = resolve_dim(p.type, sigset, diags) if p.type is not None else ONE
            xd = xd or ONE
            default = self.expr(p.default, {"param", "const"}) if p.default is not None else None
            params.append(M.ParamDecl(name=p.name, dim=xd.base(), signal_dims=xd.vars, default=default))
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


# ============================================================================
# Pass: elaborate
# ============================================================================


@dataclass(frozen=True)
class Num:
    """A numeric value during elaboration: an SExpr with its dimension."""

    sexpr: M.SExpr
    dim: Any  # XD, or ZERO_DIM for a bare 0
    span: M.Span


@dataclass(frozen=True)
class RefV:
    what: str  # "neuron" | "module" | "family" | "slot"
    path: str
    type: str  # kind or module name ("" for an unfilled slot)
    span: M.Span


@dataclass(frozen=True)
class SigV:
    name: str
    leg: str
    subject: str
    quantity: str
    span: M.Span


@dataclass(frozen=True)
class Obligation:
    """A dimension the units pass must check: ``actual`` must equal ``expected``."""

    expected: XD
    actual: Any  # XD | ZERO_DIM | BOOL
    span: M.Span
    what: str  # e.g. "argument 'tau' of Interneuron"
    signal_env: tuple[tuple[str, str], ...] = ()  # kind signal slot -> model signal name
    code: str = "E040"


@dataclass(frozen=True)
class Netlist:
    circuit: str
    span: M.Span
    neurons: tuple[M.Neuron, ...]
    synapses: tuple[M.Synapse, ...]
    symbols: tuple[M.Symbol, ...]
    signals: tuple[M.Signal, ...]
    legs: tuple[M.Leg, ...]
    actuators: tuple[M.Actuator, ...]
    obligations: tuple[Obligation, ...]
    extra_sources: tuple[M.SourceFile, ...] = ()  # overrides files of `set "FILE"`


class _Inst:
    """A module instance while elaborating (internal, mutable)."""

    def __init__(self, path: str, module: S.ModuleDecl, parent: "_Inst | None",
                 call: S.ECall | None, call_scope: "_Inst | None"):
        self.path = path
        self.module = module
        self.parent = parent
        self.call = call
        self.call_scope = call_scope
        # name -> ("neuron", kind, call, scope, span) | ("module", _Inst) | ("family", kind, members, call, span)
        #       | ("slot", span)
        self.children: dict[str, tuple] = {}
        self.values: dict[str, Any] = {}  # module params and local params -> Num/RefV
        self.muscles: tuple[tuple[str, M.Span], ...] | None = None
        self.feet: tuple[tuple[str, M.Span], ...] | None = None
        self.roles: dict[str, RefV] = {}
        self.moss: S.MMoss | None = None

    def sub(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name


class _Elaborator:
    def __init__(self, prog: Program, circuit: str):
        self.prog = prog
        self.circuit = circuit
        self.diags: list[Diagnostic] = []
        self.neurons: dict[str, dict] = {}  # path -> {kind, span, call, scope}
        self.neuron_order: list[str] = []
        self.symbols: dict[str, M.Symbol] = {}
        self.synapses: list[M.Synapse] = []
        self.syn_keys: dict[tuple[str, str, str | None], M.Span] = {}
        self.signals: dict[str, M.Signal] = {}
        self.legs: list[M.Leg] = []
        self.actuators: list[M.Actuator] = []
        self.obligations: list[Obligation] = []
        self.neuron_params: dict[str, dict[str, str]] = {}
        self.neuron_inits: dict[str, dict[str, str]] = {}
        self.neuron_signals: dict[str, list[M.SignalBinding]] = {}
        self.neuron_slot_sig: dict[str, dict[str, str]] = {}
        self.init_overrides: dict[str, M.Span] = {}
        self.global_done: set[str] = set()
        self._folding: set[str] = set()

    # ---------------------------------------------------------------- helpers
    def err(self, code, msg, span, hint=None, notes=()):
        self.diags.append(Diagnostic(code, msg, span, hint, tuple(notes)))

    def add_symbol(self, name, dim: XD | None, default: M.SExpr, origin, span, doc=""):
        d = (dim or ONE).base() if isinstance(dim, XD) else DIMENSIONLESS
        self.symbols[name] = M.Symbol(name=name, dim=d, default=default, origin=origin, span=span, doc=doc)

    def fold(self, e: M.SExpr) -> float:
        """The default value of a symbol expression (for compile-time sign checks)."""
        if isinstance(e, M.SNum):
            return e.value
        if isinstance(e, M.SRef):
            sym = self.symbols.get(e.name)
            if sym is None or e.name in self._folding:
                return math.nan
            self._folding.add(e.name)
            try:
                return self.fold(sym.default)
            finally:
                self._folding.discard(e.name)
        if isinstance(e, M.SUnary):
            return -self.fold(e.arg)
        if isinstance(e, M.SBinary):
            a, b = self.fold(e.left), self.fold(e.right)
            try:
                return {"+": a + b, "-": a - b, "*": a * b}[e.op] if e.op in "+-*" else (
                    a / b if e.op == "/" else a ** b)
            except (ZeroDivisionError, OverflowError):
                return math.nan
        if isinstance(e, M.SCall):
            args = [self.fold(a) for a in e.args]
            try:
                return _call_builtin(e.fn, args)
            except (ValueError, OverflowError):
                return math.nan
        raise AssertionError(e)

    # ------------------------------------------------------------ structure
    def build(self) -> Netlist:
        decl = self.prog.modules[self.circuit]
        root = _Inst("", decl, None, None, None)
        self.root = root
        self._structure(root, [decl.name])
        self._fills(root)
        self._wire(root)
        self._check_slots(root)
        neurons = []
        for p in self.neuron_order:
            info = self.neurons[p]
            neurons.append(M.Neuron(path=p, kind=info["kind"], params=self.neuron_params.get(p, {}),
                                    inits=self.neuron_inits.get(p, {}),
                                    signals=tuple(self.neuron_signals.get(p, ())), span=info["span"]))
        return Netlist(self.circuit, decl.span, tuple(neurons), tuple(self.synapses),
                       tuple(self.symbols[k] for k in self.symbols), tuple(self.signals.values()),
                       tuple(self.legs), tuple(self.actuators), tuple(self.obligations))

    def _callee(self, call: S.ECall) -> str | None:
        if call.fn in self.prog.kinds:
            return "kind"
        if call.fn in self.prog.modules and not self.prog.modules[call.fn].is_circuit:
            return "module"
        if call.fn in self.prog.modules:
            self.err("E035", f"'{call.fn}' is a circuit; circuits cannot be instanced, modules can", call.fn_span,
                     f"write `module {call.fn} {{ ... }}` to make it a template")
            return None
        if call.fn in SIGNAL_QUANTITIES or call.fn in BUILTIN_FUNCS:
            self.err("E035", f"'{call.fn}(...)' is not a kind or module; an instance needs a kind or module",
                     call.fn_span)
            return None
        cands = list(self.prog.kinds) + [m for m, d in self.prog.modules.items() if not d.is_circuit]
        self.err("E011", f"unknown kind or module '{call.fn}'", call.fn_span, did_you_mean(call.fn, cands))
        return None

    def _declare(self, inst: _Inst, name: str, entry: tuple, span: M.Span) -> bool:
        if name in inst.children or name in {p.name for p in inst.module.params}:
            prev = inst.children.get(name)
            notes = ()
            if prev is not None:
                pspan = prev[-1] if prev[0] != "module" else prev[1].call.span
                notes = (("first defined here", pspan),)
            self.err("E020", f"'{name}' is defined twice in {inst.module.name}", span, notes=notes)
            return False
        inst.children[name] = entry
        return True

    def _structure(self, inst: _Inst, stack: list[str]):
        for st in inst.module.body:
            if isinstance(st, S.MInstance) and len(st.target.parts) == 1:
                name = st.target.parts[0]
                what = self._callee(st.call)
                if what == "kind":
                    if self._declare(inst, name, ("neuron", st.call.fn, st.call, inst, st.target.span), st.target.span):
                        self._new_neuron(inst.sub(name), st.call.fn, st.target.span, st.call, inst)
                elif what == "module":
                    if st.call.fn in stack:
                        chain = " -> ".join(stack + [st.call.fn])
                        self.err("E050", f"recursive template: {chain}", st.call.fn_span,
                                 "a module cannot contain itself, directly or through another module")
                        continue
                    child = _Inst(inst.sub(name), self.prog.modules[st.call.fn], inst, st.call, inst)
                    if self._declare(inst, name, ("module", child), st.target.span):
                        self._structure(child, stack + [st.call.fn])
            elif isinstance(st, S.MFamily):
                what = self._callee(st.call)
                if what == "module":
                    self.err("E035", f"a family [..] instances a kind; '{st.call.fn}' is a module", st.call.fn_span)
                    continue
                if what != "kind":
                    continue
                members = []
                seen = set()
                for m, sp in st.members:
                    if m in seen:
                        self.err("E020", f"'{m}' appears twice in family {st.name}", sp)
                        continue
                    seen.add(m)
                    members.append(m)
                if self._declare(inst, st.name, ("family", st.call.fn, tuple(members), st.call, st.span), st.span):
                    for m in members:
                        self._new_neuron(f"{inst.sub(st.name)}.{m}", st.call.fn, st.span, st.call, inst)
            elif isinstance(st, S.MSlot):
                for n, sp in st.names:
                    self._declare(inst, n, ("slot", sp), sp)

    def _new_neuron(self, path, kind, span, call, scope):
        self.neurons[path] = {"kind": kind, "span": span, "call": call, "scope": scope}
        self.neuron_order.append(path)

    def _walk(self, inst: _Inst):
        yield inst
        for entry in inst.children.values():
            if entry[0] == "module":
                yield from self._walk(entry[1])

    def _fills(self, root: _Inst):
        for inst in list(self._walk(root)):
            for st in inst.module.body:
                if isinstance(st, S.MInstance) and len(st.target.parts) > 1:
                    self._fill(inst, st)

    def _fill(self, inst: _Inst, st: S.MInstance):
        parts = st.target.parts
        cur = inst
        for i, p in enumerate(parts[:-1]):
            entry = cur.children.get(p)
            if entry is None or entry[0] != "module":
                what = "no member" if entry is None else f"'{p}' is not a module instance"
                self.err("E012", f"{'.'.join(parts[:i + 1])}: {what} of {cur.module.name}" if entry is None else
                         f"{'.'.join(parts[:i + 1])}: {what}", st.target.span,
                         did_you_mean(p, cur.children) if entry is None else None)
                return
            cur = entry[1]
        last = parts[-1]
        entry = cur.children.get(last)
        if entry is None:
            slots = [n for n, e in cur.children.items() if e[0] == "slot"]
            self.err("E012", f"{st.target.text}: {cur.module.name} has no slot '{last}'", st.target.span,
                     did_you_mean(last, slots))
            return
        if entry[0] != "slot":
            if entry[0] == "filled":
                self.err("E020", f"slot {st.target.text} is defined twice", st.target.span,
                         notes=(("first defined here", entry[2]),))
            else:
                self.err("E034", f"{st.target.text} is not a slot; only slots declared with `slot` can be "
                         f"defined from outside their module", st.target.span)
            return
        if self._callee(st.call) != "kind":
            return
        cur.children[last] = ("filled", st.call.fn, st.target.span)
        self._new_neuron(cur.sub(last), st.call.fn, st.target.span, st.call, inst)

    def _check_slots(self, root: _Inst):
        for inst in self._walk(root):
            for n, e in inst.children.items():
                if e[0] == "slot":
                    self.err("E033", f"slot '{n}' of {inst.module.name} is never defined in "
                             f"{inst.path or self.circuit}", e[1],
                             f"define it in the module that uses {inst.path or 'it'}: "
                             f"`{inst.path.split('.', 1)[-1] if '.' in inst.path else inst.path}.{n} = Kind(...)`")

    # ------------------------------------------------------------- lookups
    def _member(self, inst: _Inst, name: str, span: M.Span) -> Any | None:
        e = inst.children.get(name)
        if e is None:
            return None
        kind = e[0]
        if kind == "neuron":
            return RefV("neuron", inst.sub(name), e[1], span)
        if kind == "filled":
            return RefV("neuron", inst.sub(name), e[1], span)
        if kind == "module":
            return RefV("module", e[1].path, e[1].module.name, span)
        if kind == "family":
            return RefV("family", inst.sub(name), e[1], span)
        if kind == "slot":
            return RefV("slot", inst.sub(name), "", span)
        return None

    def _inst_at(self, path: str) -> _Inst | None:
        cur = self.root
        if not path:
            return cur
        for p in path.split("."):
            e = cur.children.get(p)
            if e is None or e[0] != "module":
                return None
            cur = e[1]
        return cur

    def _names_visible(self, inst: _Inst) -> list[str]:
        return list(inst.values) + list(inst.children) + list(self.prog.params) + list(BUILTIN_CONSTS)

    def lookup(self, inst: _Inst, path: S.EPath) -> Any | None:
        first = path.parts[0]
        if first in inst.values:
            v = inst.values[first]
        elif first in inst.children:
            v = self._member(inst, first, path.span)
        elif first in self.prog.params:
            v = self._global_param(first, path.span)
        elif first in BUILTIN_CONSTS and len(path.parts) == 1:
            return Num(M.SNum(value=BUILTIN_CONSTS[first]), ONE, path.span)
        else:
            self.err("E010", f"unknown name '{first}'", path.span, did_you_mean(first, self._names_visible(inst)))
            return None
        for i, p in enumerate(path.parts[1:], start=1):
            if v is None:
                return None
            if isinstance(v, RefV) and v.what == "module":
                sub = self._inst_at(v.path)
                nv = self._member(sub, p, path.span) if sub else None
                if nv is None:
                    self.err("E012", f"'{'.'.join(path.parts[:i])}' ({v.type}) has no member '{p}'", path.span,
                             did_you_mean(p, sub.children if sub else []))
                    return None
                v = nv
            elif isinstance(v, RefV) and v.what == "family":
                fam = self._inst_at(v.path.rsplit(".", 1)[0] if "." in v.path else "")
                entry = fam.children.get(v.path.rsplit(".", 1)[-1]) if fam else None
                members = entry[2] if entry else ()
                if p not in members:
                    self.err("E012", f"family '{'.'.join(path.parts[:i])}' has no member '{p}'", path.span,
                             did_you_mean(p, members))
                    return None
                v = RefV("neuron", f"{v.path}.{p}", v.type, path.span)
            elif isinstance(v, RefV) and v.what == "neuron":
                return ("channel", v, p, path.parts[i:])
            else:
                self.err("E012", f"'{'.'.join(path.parts[:i])}' has no members", path.span)
                return None
        return v

    def _global_param(self, name: str, span: M.Span) -> Num:
        decl = self.prog.params[name]
        if name not in self.global_done:
            self.global_done.add(name)
            val = self.value(self.root, decl.value, numeric=True)
            if isinstance(val, Num):
                dim = self._declared_dim(decl.dim, val, f"param {name}")
                self.add_symbol(name, dim, val.sexpr, "param", decl.span, decl.doc)
        sym = self.symbols.get(name)
        dim = XD.of(sym.dim) if sym else ONE
        return Num(M.SRef(name=name), dim, span)

    def _declared_dim(self, dimt, val: Num | None, what: str) -> XD:
        if dimt is not None:
            xd = resolve_dim(dimt, None, self.diags) or ONE
            if val is not None:
                self.obligations.append(Obligation(xd, val.dim, val.span, what))
            return xd
        if val is not None and isinstance(val.dim, XD):
            return val.dim
        return ONE

    def _muscle_owner(self, inst: _Inst, attr: str) -> _Inst | None:
        cur = inst
        while cur is not None:
            if getattr(cur, attr) is not None:
                return cur
            cur = cur.parent
        return None

    # ------------------------------------------------------------- values
    def value(self, inst: _Inst, e: S.Expr, numeric: bool = False) -> Any:
        """Evaluate an argument or weight expression in an instance's scope."""
        if isinstance(e, S.ENum):
            if e.unit is None:
                dim = ZERO_DIM if e.value == 0.0 else ONE
            else:
                dim = XD(*e.scale_dim)
            return Num(M.SNum(value=e.value), dim, e.span)
        if isinstance(e, S.EPath):
            v = self.lookup(inst, e)
            if isinstance(v, tuple):
                self.err("E012", f"'{e.text}': a neuron has no members here", e.span)
                return None
            if numeric and isinstance(v, (RefV, SigV)):
                self.err("E035", f"'{e.text}' is {'a ' + v.what if isinstance(v, RefV) else 'a signal'}; "
                         f"a number is expected here", e.span)
                return None
            return v
        if isinstance(e, S.ECall):
            if e.fn in SIGNAL_QUANTITIES:
                return self._signal(inst, e)
            if e.fn in BUILTIN_FUNCS:
                args = [self.value(inst, a.value, numeric=True) for a in e.args]
                if any(a is None for a in args):
                    return None
                return self._call_dims(e, args)
            if e.fn in self.prog.kinds or e.fn in self.prog.modules:
                self.err("E035", f"'{e.fn}(...)' creates an instance; it cannot stand inside an expression",
                         e.span, f"declare it on its own line: `name = {e.fn}(...)`")
                return None
            self.err("E016" if len(e.args) == 1 else "E015", f"unknown function or signal '{e.fn}'", e.fn_span,
                     did_you_mean(e.fn, list(SIGNAL_QUANTITIES) + list(BUILTIN_FUNCS)))
            return None
        if isinstance(e, S.EDeriv):
            self.err("E010", f"d({e.name})/dt can only be used inside a kind", e.span)
            return None
        if isinstance(e, S.EUnary):
            if e.op == "not":
                self.err("E046", "a condition cannot stand here; a number is expected", e.span)
                return None
            a = self.value(inst, e.arg, numeric=True)
            if a is None:
                return None
            return Num(M.SUnary(op="neg", arg=a.sexpr), a.dim, e.span)
        if isinstance(e, S.EBinary):
            if e.op in ("<", "<=", ">", ">=", "==", "!=", "and", "or"):
                self.err("E046", f"'{e.op}' makes a condition; a number is expected here", e.span)
                return None
            a = self.value(inst, e.left, numeric=True)
            b = self.value(inst, e.right, numeric=True)
            if a is None or b is None:
                return None
            return Num(M.SBinary(op=e.op, left=a.sexpr, right=b.sexpr), self._bin_dim(e, a, b), e.span)
        raise AssertionError(e)

    def _bin_dim(self, e: S.EBinary, a: Num, b: Num):
        if e.op in ("+", "-"):
            if a.dim == ZERO_DIM:
                return b.dim
            if b.dim == ZERO_DIM:
                return a.dim
            if a.dim != b.dim:
                self.obligations.append(Obligation(a.dim, b.dim, e.span,
                                                   f"the right side of '{e.op}'", code="E041"))
            return a.dim
        ad = ONE if a.dim == ZERO_DIM else a.dim
        bd = ONE if b.dim == ZERO_DIM else b.dim
        if e.op == "*":
            return ad * bd
        if e.op == "/":
            return ad / bd
        # power
        if bd != ONE:
            self.obligations.append(Obligation(ONE, bd, e.right.span, "an exponent", code="E041"))
        if ad != ONE:
            if isinstance(e.right, S.ENum) and float(e.right.value).is_integer():
                return ad ** int(e.right.value)
            self.obligations.append(Obligation(ONE, ad, e.left.span,
                                               "the base of a non-integer power", code="E041"))
        return ad

    def _call_dims(self, e: S.ECall, args: list[Num]) -> Num:
        fn = e.fn
        dims = [ONE if a.dim == ZERO_DIM else a.dim for a in args]
        if fn in ("exp", "log", "tanh"):
            for a in args:
                self.obligations.append(Obligation(ONE, a.dim, a.span, f"the argument of {fn}()", code="E042"))
            d: Any = ONE
        elif fn == "sqrt":
            d0 = dims[0]
            d = XD(d0.m // 2, d0.kg // 2, d0.s // 2)
        elif fn in ("min", "max", "clip", "abs"):
            d = dims[0] if dims else ONE
            for a in args[1:]:
                if a.dim != ZERO_DIM:
                    self.obligations.append(Obligation(d, a.dim, a.span, f"an argument of {fn}()", code="E041"))
        else:
            self.err("E046", f"{fn}() needs a condition and cannot be used here", e.span)
            d = ONE
        return Num(M.SCall(fn=fn, args=tuple(a.sexpr for a in args)), d, e.span)

    def _signal(self, inst: _Inst, e: S.ECall) -> SigV | None:
        q = e.fn
        if q == "trunk":  # body-level: trunk(roll), ... (npgdsl/trunksig.py)
            return trunk_signal(self, e)
        if len(e.args) != 1 or e.args[0].name is not None or not isinstance(e.args[0].value, S.EPath) \
                or len(e.args[0].value.parts) != 1:
            what = "a foot" if q in FOOT_QUANTITIES else "a muscle"
            self.err("E030", f"{q}(...) takes one name, {what}", e.span)
            return None
        subj = e.args[0].value.parts[0]
        sspan = e.args[0].value.span
        attr = "feet" if q in FOOT_QUANTITIES else "muscles"
        owner = self._muscle_owner(inst, attr)
        if owner is None:
            self.err("E017" if attr == "muscles" else "E018",
                     f"{q}({subj}): no enclosing module declares its {attr}", e.span,
                     f"declare them in the leg module: `{attr} {subj}, ...`")
            return None
        names = [n for n, _ in getattr(owner, attr)]
        if subj not in names:
            self.err("E017" if attr == "muscles" else "E018",
                     f"unknown {'foot' if attr == 'feet' else 'muscle'} '{subj}' ({owner.module.name} declares "
                     f"{', '.join(names)})", sspan, did_you_mean(subj, names))
            return None
        name = f"{owner.sub(subj)}.{q}"
        if name not in self.signals:
            self.signals[name] = M.Signal(name=name, leg=owner.path, subject=subj, quantity=q,
                                          dim=SIGNAL_QUANTITIES[q], span=e.span)
        return SigV(name, owner.path, subj, q, e.span)

    # ---------------------------------------------------------------- wiring
    def _bind_args(self, call: S.ECall, names: list[str], what: str) -> dict[str, S.EArg]:
        bound: dict[str, S.EArg] = {}
        positional = [a for a in call.args if a.name is None]
        if len(positional) > len(names):
            self.err("E030", f"{what} takes {len(names)} argument(s), {len(positional)} given",
                     positional[len(names)].span,
                     f"its parameters are ({', '.join(names)})" if names else f"{what} takes no arguments")
        for n, a in zip(names, positional):
            bound[n] = a
        seen_kw = False
        for a in call.args:
            if a.name is None:
                if seen_kw:
                    self.err("E030", "a positional argument after a keyword argument", a.span)
                continue
            seen_kw = True
            if a.name not in names:
                self.err("E032", f"{what} has no parameter '{a.name}'", a.span, did_you_mean(a.name, names))
                continue
            if a.name in bound:
                self.err("E021", f"argument '{a.name}' of {what} is given twice", a.span)
                continue
            bound[a.name] = a
        return bound

    def _wire(self, root: _Inst):
        for inst in self._walk(root):
            self._bind_module_params(inst)
            for st in inst.module.body:
                if isinstance(st, S.MParamDecl):
                    val = self.value(inst, st.value, numeric=True)
                    if isinstance(val, Num):
                        name = inst.sub(st.name)
                        dim = self._declared_dim(st.dim, val, f"param {st.name}")
                        self.add_symbol(name, dim, val.sexpr, "module_param", st.span, st.doc)
                        if st.name in inst.values or st.name in inst.children:
                            self.err("E020", f"'{st.name}' is defined twice in {inst.module.name}", st.span)
                        inst.values[st.name] = Num(M.SRef(name=name), dim, st.span)
                elif isinstance(st, S.MNames):
                    if getattr(inst, st.what) is not None:
                        self.err("E020", f"{st.what} declared twice in {inst.module.name}", st.span)
                    seen = set()
                    for n, sp in st.names:
                        if n in seen:
                            self.err("E020", f"'{n}' is listed twice in {st.what}", sp)
                        seen.add(n)
                    setattr(inst, st.what, st.names)
            if inst.muscles is not None or inst.feet is not None:
                self.legs.append(M.Leg(path=inst.path, module=inst.module.name,
                                       muscles=tuple(n for n, _ in inst.muscles or ()),
                                       feet=tuple(n for n, _ in inst.feet or ()), span=inst.module.span,
                                       instance_span=inst.call.span if inst.call else None,
                                       name_spans={n: sp for n, sp in (inst.muscles or ()) + (inst.feet or ())}))
        for p in list(self.neuron_order):
            self._neuron_args(p)
        for inst in self._walk(root):
            for st in inst.module.body:
                if isinstance(st, S.MSynapse):
                    self._synapse(inst, st)
                elif isinstance(st, S.MRole):
                    v = self.value(inst, st.target)
                    if isinstance(v, RefV) and v.what == "neuron":
                        inst.roles[st.what] = v
                    elif v is not None:
                        self.err("E013", f"{st.what} must name a neuron; '{st.target.text}' is a {v.what}"
                                 if isinstance(v, RefV) else f"{st.what} must name a neuron", st.target.span)
                elif isinstance(st, S.MMoss):
                    if inst.moss is not None:
                        self.err("E020", "a second moss declaration", st.span)
                    inst.moss = st
        for inst in self._walk(root):
            for st in inst.module.body:
                if isinstance(st, S.MSynergy):
                    self._synergy(inst, st)
                elif isinstance(st, S.MInit):
                    self._init(inst, st)
            if inst.moss is not None:
                self._actuators(inst)

    def _bind_module_params(self, inst: _Inst):
        decl = inst.module
        names = [p.name for p in decl.params]
        bound = self._bind_args(inst.call, names, f"module {decl.name}") if inst.call else {}
        for p in decl.params:
            ptype = p.type.name if isinstance(p.type, S.DName) else None
            is_ref = ptype is not None and (ptype == "neuron" or ptype in self.prog.modules)
            arg = bound.get(p.name)
            scope = inst.call_scope
            expr = arg.value if arg is not None else p.default
            if arg is None:
                scope = inst
            if expr is None:
                self.err("E031", f"module {decl.name} needs argument '{p.name}'",
                         inst.call.span if inst.call else decl.span,
                         notes=(("declared here", p.span),))
                continue
            val = self.value(scope, expr)
            if val is None:
                continue
            if is_ref:
                if not isinstance(val, RefV):
                    self.err("E035", f"argument '{p.name}' of {decl.name} must be "
                             f"{'a neuron' if ptype == 'neuron' else 'an instance of ' + ptype}", val.span)
                    continue
                want = "neuron" if ptype == "neuron" else "module"
                if val.what not in (want,) and not (want == "neuron" and val.what == "slot"):
                    self.err("E035", f"argument '{p.name}' of {decl.name} must be "
                             f"{'a neuron' if want == 'neuron' else 'an instance of ' + ptype}; "
                             f"'{val.path}' is a {val.what}", val.span)
                    continue
                if want == "module" and val.type != ptype:
                    self.err("E035", f"argument '{p.name}' of {decl.name} must be an instance of {ptype}; "
                             f"'{val.path}' is a {val.type}", val.span)
                    continue
                inst.values[p.name] = val
                continue
            if isinstance(val, RefV):
                self.err("E035", f"argument '{p.name}' of {decl.name} must be a number; '{val.path}' is a "
                         f"{val.what}", val.span, f"declare the parameter as `{p.name}: neuron` or "
                         f"`{p.name}: <module>` to pass an instance")
                continue
            if isinstance(val, SigV):
                self.err("E062", f"argument '{p.name}' of {decl.name} is a signal; modules take numbers and "
                         f"instances", val.span)
                continue
            sym = inst.sub(p.name)
            if p.type is not None:
                dim = resolve_dim(p.type, None, self.diags) or ONE
                self.obligations.append(Obligation(dim, val.dim, val.span,
                                                   f"argument '{p.name}' of module {decl.name}"))
            else:
                dim = val.dim if isinstance(val.dim, XD) else ONE
            self.add_symbol(sym, dim, val.sexpr, "module_param", p.span)
            inst.values[p.name] = Num(M.SRef(name=sym), dim, p.span)

    def _neuron_args(self, path: str):
        info = self.neurons[path]
        kind = self.prog.kinds[info["kind"]]
        call: S.ECall = info["call"]
        scope: _Inst = info["scope"]
        names = [p.name for p in kind.params]
        bound = self._bind_args(call, names, f"kind {kind.name}")
        params: dict[str, str] = {}
        sigs: list[M.SignalBinding] = []
        slot_sig: dict[str, str] = {}
        pending: list[tuple[M.ParamDecl, Num]] = []
        for p in kind.params:
            arg = bound.get(p.name)
            if p.is_signal:
                if arg is None:
                    self.err("E031", f"kind {kind.name} needs signal '{p.name}'", call.span,
                             "e.g. length(IP), force(Sol), velocity(PB) or contact(foot)")
                    continue
                v = self.value(scope, arg.value)
                if v is None:
                    continue
                if not isinstance(v, SigV):
                    self.err("E062", f"parameter '{p.name}' of {kind.name} is a signal; expected length(M), "
                             f"velocity(M), force(M) or contact(F)", arg.span)
                    continue
                sdecl = next(s for s in kind.signals if s.name == p.name)
                if sdecl.dim is not None and self.signals[v.name].dim != sdecl.dim:
                    self.err("E040", f"signal '{p.name}' of {kind.name} must be {describe_dim(sdecl.dim)}; "
                             f"{v.name} is {describe_dim(self.signals[v.name].dim)}", arg.span)
                sigs.append(M.SignalBinding(slot=p.name, signal=v.name))
                slot_sig[p.name] = v.name
                continue
            sym = f"{path}.{p.name}"
            params[p.name] = sym
            if arg is None:
                if p.default is None:
                    self.err("E031", f"kind {kind.name} needs argument '{p.name}'", call.span,
                             f"its parameters are ({', '.join(names)})")
                    continue
                sexpr = _kind_expr_to_sexpr(p.default, params)
                self.add_symbol(sym, XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims), sexpr, "neuron_param", call.span)
                continue
            v = self.value(scope, arg.value)
            if v is None:
                continue
            if isinstance(v, SigV):
                self.err("E062", f"parameter '{p.name}' of {kind.name} takes a number, not a signal", arg.span)
                continue
            if isinstance(v, RefV):
                self.err("E035", f"parameter '{p.name}' of {kind.name} takes a number; '{v.path}' is a {v.what}",
                         arg.span)
                continue
            pending.append((p, v))
            self.symbols[sym] = None  # placeholder, dims set below
        for p, v in pending:
            sym = f"{path}.{p.name}"
            expected = XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims)
            env = tuple(sorted(slot_sig.items()))
            self.obligations.append(Obligation(expected, v.dim, v.span,
                                               f"argument '{p.name}' of {kind.name}", env))
            concrete = expected.subst({k: self._sig_dim(n) for k, n in slot_sig.items()})
            self.add_symbol(sym, concrete if not concrete.vars else ONE, v.sexpr, "neuron_param", v.span)
        # fix signal-dependent dims of defaulted params
        for p in kind.params:
            if p.signal_dims and not p.is_signal and params.get(p.name) in self.symbols:
                sym = params[p.name]
                s = self.symbols[sym]
                if s is not None and bound.get(p.name) is None:
                    xd = XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims).subst(
                        {k: self._sig_dim(n) for k, n in slot_sig.items()})
                    self.add_symbol(sym, xd if not xd.vars else ONE, s.default, s.origin, s.span)
        self.symbols = {k: v for k, v in self.symbols.items() if v is not None}
        self.neuron_params[path] = params
        self.neuron_signals[path] = sigs
        self.neuron_slot_sig[path] = slot_sig
        inits = {}
        for st in kind.states:
            sym = f"{path}.{st.name}.init"
            inits[st.name] = sym
            self.add_symbol(sym, XD.of(st.dim), _kind_expr_to_sexpr(st.init, params), "init", info["span"])
        self.neuron_inits[path] = inits

    def _sig_dim(self, signal_name: str) -> M.Dim:
        return self.signals[signal_name].dim

    def _neuron_ref(self, inst: _Inst, path: S.EPath, role: str) -> tuple[str, str | None] | None:
        v = self.lookup(inst, path)
        if v is None:
            return None
        if isinstance(v, tuple) and v[0] == "channel":
            _, ref, ch, rest = v
            if role == "pre" or len(rest) != 1:
                self.err("E012", f"'{path.text}': a neuron has no member '{ch}'" +
                         (" (inputs can only be named on the target of a synapse)" if role == "pre" else ""),
                         path.span)
                return None
            kind = self.prog.kinds[ref.type]
            inputs = [i.name for i in kind.inputs]
            if ch not in inputs:
                self.err("E019", f"kind {kind.name} has no input '{ch}'", path.span,
                         did_you_mean(ch, inputs) or (f"its inputs are {', '.join(inputs)}" if inputs
                                                      else f"{kind.name} has no inputs"))
                return None
            return ref.path, ch
        if isinstance(v, RefV) and v.what == "neuron":
            return v.path, None
        if isinstance(v, RefV) and v.what == "slot":
            return v.path, None
        what = v.what if isinstance(v, RefV) else ("a signal" if isinstance(v, SigV) else "a number")
        self.err("E013", f"'{path.text}' is {('a ' + what) if isinstance(v, RefV) else what}; a synapse "
                 f"connects neurons", path.span,
                 "name a neuron inside it, e.g. `npg.extensor.H`" if isinstance(v, RefV) and v.what == "module" else None)
        return None

    def _channels(self, post: str, channel: str | None, w: float, span: M.Span) -> tuple[str | None, str | None] | None:
        kind = self.prog.kinds[self.neurons[post]["kind"]]
        modes = {i.name: i.mode for i in kind.inputs}
        if channel is not None:
            m = modes[channel]
            pos = channel if m in ("all", "excitatory") else None
            neg = channel if m in ("all", "inhibitory") else None
        else:
            if not modes:
                self.err("E060", f"{post} ({kind.name}) has no inputs; it cannot be the target of a synapse", span)
                return None
            pc = [n for n, m in modes.items() if m in ("all", "excitatory")]
            nc = [n for n, m in modes.items() if m in ("all", "inhibitory")]
            pos = pc[0] if len(pc) == 1 else None
            neg = nc[0] if len(nc) == 1 else None
            need = pc if w >= 0 or math.isnan(w) else nc
            if len(need) > 1:
                self.err("E061", f"{post} ({kind.name}) has several inputs that take this synapse: "
                         f"{', '.join(need)}", span, f"name one: `-> {post.rsplit('.', 1)[-1]}.{need[0]}`")
                return None
        sel = pos if (w >= 0 or math.isnan(w)) else neg
        if sel is None:
            sign = "positive" if w >= 0 else "negative"
            acc = [n for n, m in modes.items() if m in (("all", "excitatory") if w >= 0 else ("all", "inhibitory"))]
            self.err("E060", f"a {sign} weight ({w:g}) cannot feed {post} ({kind.name})" +
                     (f" input '{channel}' ({modes[channel]})" if channel else ""), span,
                     f"inputs that take {sign} weights: {', '.join(acc)}" if acc else
                     f"{kind.name} takes no {sign} weights")
            return None
        return pos, neg

    def _add_synapse(self, pre: str, post: str, channel: str | None, weight: Num, span: M.Span,
                     sym_name: str | None = None):
        key = (pre, post, channel)
        if key in self.syn_keys:
            self.err("E022", f"a second synapse {pre} -> {post}", span,
                     "add the weights into one synapse", notes=(("the first is here", self.syn_keys[key]),))
            return
        self.syn_keys[key] = span
        self.obligations.append(Obligation(ONE, weight.dim, weight.span, "a synaptic weight"))
        name = sym_name or (f"{pre}->{post}" + (f".{channel}" if channel else ""))
        self.add_symbol(name, ONE, weight.sexpr, "weight", span)
        ch = self._channels(post, channel, self.fold(weight.sexpr), span)
        if ch is None:
            return
        self.synapses.append(M.Synapse(pre=pre, post=post, channel_pos=ch[0], channel_neg=ch[1],
                                       weight=name, span=span))

    def _synapse(self, inst: _Inst, st: S.MSynapse):
        pre = self._neuron_ref(inst, st.pre, "pre")
        post = self._neuron_ref(inst, st.post, "post")
        w = self.value(inst, st.weight, numeric=True)
        if pre is None or post is None or not isinstance(w, Num):
            return
        if pre[0] not in self.neurons or post[0] not in self.neurons:
            return  # an unfilled slot: reported by the slot check
        self._add_synapse(pre[0], post[0], post[1], w, st.span)

    def _init(self, inst: _Inst, st: S.MInit):
        parts = st.target.parts
        if len(parts) < 2:
            self.err("E078", "init names a state of a neuron: `init path.to.neuron.state = value`", st.target.span)
            return
        ref = self._neuron_ref(inst, S.EPath(st.target.span, parts[:-1]), "pre")
        if ref is None:
            return
        path = ref[0]
        kind = self.prog.kinds[self.neurons[path]["kind"]]
        state = parts[-1]
        states = [s.name for s in kind.states]
        if state not in states:
            self.err("E078", f"{kind.name} has no state '{state}'", st.target.span,
                     did_you_mean(state, states) or (f"its states are {', '.join(states)}" if states else
                                                     f"{kind.name} has no states"))
            return
        sym = f"{path}.{state}.init"
        if sym in self.init_overrides:
            self.err("E020", f"the initial value of {path}.{state} is set twice", st.span,
                     notes=(("first set here", self.init_overrides[sym]),))
            return
        val = self.value(inst, st.value, numeric=True)
        if not isinstance(val, Num):
            return
        self.init_overrides[sym] = st.span
        sd = next(s.dim for s in kind.states if s.name == state)
        self.obligations.append(Obligation(XD.of(sd), val.dim, val.span, f"the initial value of {state}"))
        self.add_symbol(sym, XD.of(sd), val.sexpr, "init", st.span)

    # --------------------------------------------------------------- synergies
    def _parts(self, inst: _Inst) -> dict[str, M.KindDef] | None:
        moss = inst.moss
        decl = self.prog.parts.get(moss.parts)
        if decl is None:
            self.err("E011", f"unknown parts '{moss.parts}'", moss.parts_span, did_you_mean(moss.parts, self.prog.parts))
            return None
        roles = {r: self.prog.kinds.get(k) for r, k, _ in decl.roles}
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
                self.err("E077", f"kind {k.name} cannot be the synergy {role}: it lacks "
                         f"{', '.join(sorted(missing))}", moss.parts_span,
                         "see docs/language.md, 'Synergies', for what each part must declare")
                ok = False
        return roles if ok else None

    def _synergy(self, inst: _Inst, st: S.MSynergy):
        if inst.moss is None:
            self.err("E075", f"synergy {st.name}: {inst.module.name} has no moss declaration", st.span,
                     "add `moss PARTS drive TONIC motors FAMILY gate WEIGHT` to the module")
            return
        if st.name in inst.children or st.name in inst.values:
            self.err("E020", f"'{st.name}' is defined twice in {inst.module.name}", st.span)
            return
        inst.children[st.name] = ("synergy", st.span)
        roles = self._parts(inst)
        modv = self.value(inst, st.module)
        if roles is None or modv is None:
            return
        if not isinstance(modv, RefV) or modv.what != "module":
            self.err("E074", f"synergy {st.name}: '{st.module.text}' is not a module instance", st.module.span)
            return
        phase_inst = self._inst_at(modv.path)
        ph, gt = phase_inst.roles.get("phase"), phase_inst.roles.get("gate")
        if ph is None or gt is None:
            miss = " and ".join(n for n, v in (("phase", ph), ("gate", gt)) if v is None)
            self.err("E074", f"synergy {st.name}: module {phase_inst.module.name} declares no {miss}", st.module.span,
                     f"add `phase H` and `gate IP` (the neurons that mark the phase) to module {phase_inst.module.name}")
            return
        moss = inst.moss
        drive = self._neuron_ref(inst, moss.drive, "pre")
        motors = inst.children.get(moss.motors)
        if drive is None:
            return
        if motors is None or motors[0] != "family":
            self.err("E010", f"motors '{moss.motors}' is not a family of motor neurons in {inst.module.name}",
                     moss.motors_span, did_you_mean(moss.motors, [n for n, e in inst.children.items()
                                                                  if e[0] == "family"]))
            return
        gate = self.value(inst, moss.gate, numeric=True)
        if not isinstance(gate, Num):
            return
        base = inst.sub(st.name)
        one = lambda sp: Num(M.SNum(value=1.0), ONE, sp)  # noqa: E731
        # -- the window
        wk = roles["window"]
        win = f"{base}.window"
        start_off = self.value(inst, st.start.offset, numeric=True) if st.start.offset is not None else None
        end_off = self.value(inst, st.end.offset, numeric=True) if st.end.offset is not None else None
        tvals = {
            "t_start": start_off or Num(M.SNum(value=0.0), ZERO_DIM, st.start.span),
            "t_end": end_off or Num(M.SNum(value=math.inf), ZERO_DIM, st.end.span),
            "start_on_event": Num(M.SNum(value=1.0 if st.start.event else 0.0), ONE, st.start.span),
            "end_on_event": Num(M.SNum(value=1.0 if st.end.event else 0.0), ONE, st.end.span),
        }
        self._new_neuron(win, wk.name, st.span, None, inst)
        self._synth_neuron(win, wk, tvals, {}, st.span)
        self._add_synapse(ph.path, win, "phase", one(st.span), st.span)
        self._add_synapse(gt.path, win, "gate", gate, st.span)
        for ev, chan in ((st.start.event, "start_event"), (st.end.event, "end_event")):
            if ev is None:
                continue
            r = self._neuron_ref(inst, ev, "pre")
            if r is not None:
                self._add_synapse(r[0], win, chan, one(ev.span), ev.span)
        members = motors[2]
        muscles = [n for n, _ in (inst.muscles or ())]

        def motor(m: str, span: M.Span) -> str | None:
            if m not in members:
                code = "E076" if m in muscles else "E017"
                self.err(code, f"'{m}' has no motor neuron in family {moss.motors}" if m in muscles else
                         f"unknown muscle '{m}'", span, did_you_mean(m, members))
                return None
            return f"{inst.sub(moss.motors)}.{m}"

        fk, gk, sk = roles["feedforward"], roles["gain"], roles["sensory"]
        for item in st.feedforward:
            mn = motor(item.muscle, item.span)
            if mn is None:
                continue
            im = f"{base}.IM_{item.muscle}"
            if im in self.neurons:
                self.err("E020", f"muscle {item.muscle} is driven twice in synergy {st.name}", item.span)
                continue
            self._new_neuron(im, fk.name, item.span, None, inst)
            self._synth_neuron(im, fk, {}, {}, item.span)
            w = self.value(inst, item.weight, numeric=True)
            if isinstance(w, Num):
                self._add_synapse(drive[0], im, "drive", w, item.span)
            self._add_synapse(win, im, "window", one(item.span), item.span)
            self._add_synapse(im, mn, None, one(item.span), item.span)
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
                self._new_neuron(f"{fb}.SN", sk.name, row.span, call, inst)
                self._neuron_args(f"{fb}.SN")
                self._new_neuron(f"{fb}.gain", fk.name, row.span, None, inst)
                self._synth_neuron(f"{fb}.gain", fk, {}, {}, row.span)
                self._new_neuron(f"{fb}.VG", gk.name, row.span, None, inst)
                self._synth_neuron(f"{fb}.VG", gk, {}, {}, row.span)
                w = self.value(inst, row.weight, numeric=True)
                if isinstance(w, Num):
                    self._add_synapse(drive[0], f"{fb}.gain", "drive", w, row.weight.span)
                self._add_synapse(win, f"{fb}.gain", "window", one(row.span), row.span)
                self._add_synapse(f"{fb}.SN", f"{fb}.VG", "signal", one(row.span), row.span)
                self._add_synapse(f"{fb}.gain", f"{fb}.VG", "gain", one(row.span), row.span)
                self._add_synapse(f"{fb}.VG", mn, None, one(row.span), row.span)

    def _synth_neuron(self, path: str, kind: M.KindDef, values: dict[str, Num], _sig, span: M.Span):
        """A neuron made by a synergy: its parameters come from ``values`` or the kind's defaults."""
        params = {}
        for p in kind.params:
            if p.is_signal:
                self.err("E077", f"kind {kind.name} takes a signal and cannot be a synergy part here", span)
                continue
            sym = f"{path}.{p.name}"
            params[p.name] = sym
            v = values.get(p.name)
            if v is not None:
                exp = XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims)
                self.obligations.append(Obligation(exp, v.dim, v.span, f"{p.name} of {kind.name}"))
                self.add_symbol(sym, exp, v.sexpr, "neuron_param", span)
            elif p.default is not None:
                self.add_symbol(sym, XD.of(p.dim), _kind_expr_to_sexpr(p.default, params), "neuron_param", span)
            else:
                self.err("E031", f"kind {kind.name} needs '{p.name}', which a synergy does not provide", span)
        self.neuron_params[path] = params
        self.neuron_signals[path] = []
        inits = {}
        for st in kind.states:
            sym = f"{path}.{st.name}.init"
            inits[st.name] = sym
            self.add_symbol(sym, XD.of(st.dim), _kind_expr_to_sexpr(st.init, params), "init", span)
        self.neuron_inits[path] = inits

    def _actuators(self, inst: _Inst):
        moss = inst.moss
        fam = inst.children.get(moss.motors)
        if fam is None or fam[0] != "family":
            return
        muscles = [n for n, _ in (inst.muscles or ())]
        for m in fam[2]:
            if m not in muscles:
                self.err("E017", f"motor neuron {moss.motors}.{m}: '{m}' is not a muscle of {inst.module.name}",
                         fam[4], did_you_mean(m, muscles))
                continue
            self.actuators.append(M.Actuator(leg=inst.path, muscle=m, neuron=f"{inst.sub(moss.motors)}.{m}",
                                             span=fam[4]))


def _kind_expr_to_sexpr(e: M.Expr, params: dict[str, str]) -> M.SExpr:
    """A kind-level default (over the kind's params) -> an SExpr over the neuron's symbols."""
    if isinstance(e, M.Num):
        return M.SNum(value=e.value)
    if isinstance(e, M.Ref):
        if e.role == "param" and e.name in params:
            return M.SRef(name=params[e.name])
        return M.SNum(value=math.nan)
    if isinstance(e, M.Unary):
        return M.SUnary(op="neg", arg=_kind_expr_to_sexpr(e.arg, params))
    if isinstance(e, M.Binary) and e.op in ("+", "-", "*", "/", "^"):
        return M.SBinary(op=e.op, left=_kind_expr_to_sexpr(e.left, params),
                         right=_kind_expr_to_sexpr(e.right, params))
    if isinstance(e, M.Call):
        return M.SCall(fn=e.fn, args=tuple(_kind_expr_to_sexpr(a, params) for a in e.args))
    return M.SNum(value=math.nan)


def _call_builtin(fn: str, args: list[float]) -> float:
    if fn == "exp":
        return math.exp(args[0])
    if fn == "log":
        return math.log(args[0])
    if fn == "sqrt":
        return math.sqrt(args[0])
    if fn == "abs":
        return abs(args[0])
    if fn == "tanh":
        return math.tanh(args[0])
    if fn == "min":
        return min(args)
    if fn == "max":
        return max(args)
    if fn == "clip":
        return min(max(args[0], args[1]), args[2])
    raise ValueError(fn)


def elaborate(prog: Program, circuit: str) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    el = _Elaborator(prog, circuit)
    net = el.build()
    diags = list(el.diags)
    if not any(d.severity == "error" for d in diags):
        net, d = apply_set_files(prog.modules[circuit], net)
        diags.extend(d)
    return net, tuple(diags)


# --------------------------------------------------------------------------
# `set "FILE"` in a circuit: an overrides file's values become symbol defaults
# --------------------------------------------------------------------------


def _looks_like_run_parameter(name: str, legs: Iterable[str]) -> str | None:
    """What a name that is no circuit symbol is, if it is a scenario or body parameter."""
    from .body.scenario import LEG_PARAM_RE, PARAMS

    if name.startswith("body."):
        return "a body value"
    if name in PARAMS:
        return "a scenario parameter"
    m = LEG_PARAM_RE.match(name)
    if m and m.group("leg") in set(legs):
        return "a scenario parameter (a start angle or speed)"
    return None


def apply_set_files(decl: S.ModuleDecl, net: Netlist) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    """The ``set "FILE"`` statements of circuit ``decl``, in order (a later one wins): each
    entry of the overrides file must name a symbol of the circuit and carry its unit; its
    value replaces the symbol's default (symbols whose defaults refer to it follow, and
    ``--set`` still wins over it). Diagnostics point into the YAML file (E097), or at the
    statement for a missing file (E092)."""
    from .errors import UserError
    from .setfile import read_set_file
    from .symbols import parse_override

    stmts = [st for st in decl.body if isinstance(st, S.MSetFile)]
    if not stmts:
        return net, ()
    diags: list[Diagnostic] = []
    table = {sym.name: sym for sym in net.symbols}
    new: dict[str, M.Symbol] = {}
    sources = list(net.extra_sources)
    for st in stmts:
        p = Path(st.target)
        found = p if p.is_absolute() else Path(st.span.path).parent / p
        if not found.is_file():
            diags.append(Diagnostic("E092", f"overrides file not found: '{st.target}' (looked beside {st.span.path})",
                                    st.span, "the path is relative to this circuit file"))
            continue
        shown = display_path(str(found))
        try:
            entries = read_set_file(found, "E097", "E097")
        except UserError as e:
            diags.append(Diagnostic("E097", e.message, st.span, e.hint))
            continue
        sources.append(M.SourceFile(path=shown, sha256=hashlib.sha256(found.read_bytes()).hexdigest()))
        note = (("imported by this `set`", st.span),)
        for e in entries:
            kl, kc = e.src.key_marks.get(("set", e.name), (1, 1))
            vl, vc = e.src.marks.get(("set", e.name), (kl, kc))
            kspan = M.Span(path=shown, line=kl, col=kc, end_line=kl, end_col=kc + len(e.name))
            vspan = M.Span(path=shown, line=vl, col=vc)
            if e.name not in table:
                what = _looks_like_run_parameter(e.name, [leg.path.rsplit(".", 1)[-1] for leg in net.legs])
                if what is not None:
                    diags.append(Diagnostic(
                        "E097", f"'{e.name}' is {what}, not a symbol of circuit {decl.name}: a circuit's `set` takes "
                                f"circuit symbols only", kspan,
                        "give this file to a scenario (`set_files:` in the scenario file) or to `npgc sim --set-file`, "
                        "which apply every kind of parameter", note))
                else:
                    diags.append(Diagnostic("E097", f"'{e.name}' is not a symbol of circuit {decl.name}", kspan,
                                            did_you_mean(e.name, table) or
                                            "`npgc sim FILE --list-params` lists the symbols", note))
                continue
            try:
                _, v = parse_override(table, f"{e.name}={e.text()}")
            except UserError as x:
                diags.append(Diagnostic("E097", x.message.replace("--set ", "", 1), vspan,
                                        x.hint.replace("--set ", "") if x.hint else None, note))
                continue
            sym = table[e.name]
            doc = (sym.doc + " " if sym.doc else "") + f"(set by {shown})"
            new[e.name] = sym.model_copy(update={"default": M.SNum(value=v), "doc": doc})
    if not new and not sources:
        return net, tuple(diags)
    import dataclasses

    symbols = tuple(new.get(sym.name, sym) for sym in net.symbols)
    return dataclasses.replace(net, symbols=symbols, extra_sources=tuple(sources)), tuple(diags)


# ============================================================================
# Pass: units
# ============================================================================


class _KindDims:
    def __init__(self, kind: M.KindDef, diags: list[Diagnostic]):
        self.kind = kind
        self.diags = diags
        self.p = {p.name: XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims) for p in kind.params if not p.is_signal}
        self.sig = {s.name: XD.of(s.dim) if s.dim is not None else XD(vars=((s.name, 1),)) for s in kind.signals}
        self.st = {s.name: XD.of(s.dim) for s in kind.states}

    def err(self, code, msg, span):
        self.diags.append(Diagnostic(code, msg, span))

    def dim(self, e: M.Expr, span: M.Span):
        if isinstance(e, M.Num):
            return ZERO_DIM if e.value == 0.0 else ONE
        if isinstance(e, M.Ref):
            if e.role == "param":
                return self.p.get(e.name, ONE)
            if e.role == "state":
                return self.st.get(e.name, ONE)
            if e.role == "input":
                return ONE
            if e.role == "signal":
                return self.sig.get(e.name, ONE)
            if e.role == "signal_rate":
                return self.sig.get(e.name, ONE) / XD(s=1)
        if isinstance(e, M.Unary):
            d = self.dim(e.arg, span)
            if e.op == "not":
                if d != BOOL:
                    self.err("E046", "'not' needs a condition", span)
                return BOOL
            if d == BOOL:
                self.err("E046", "a condition cannot be negated with '-'; use 'not'", span)
                return ONE
            return d
        if isinstance(e, M.Binary):
            a, b = self.dim(e.left, span), self.dim(e.right, span)
            if e.op in ("and", "or"):
                if a != BOOL or b != BOOL:
                    self.err("E046", f"'{e.op}' joins conditions (comparisons)", span)
                return BOOL
            if BOOL in (a, b):
                self.err("E046", f"a condition cannot be used with '{e.op}'", span)
                return ONE
            if e.op in ("+", "-", "<", "<=", ">", ">=", "==", "!="):
                if a != ZERO_DIM and b != ZERO_DIM and a != b:
                    self.err("E041", f"'{e.op}' between {_desc(a)} and {_desc(b)} in kind {self.kind.name}", span)
                res = b if a == ZERO_DIM else a
                return BOOL if e.op not in ("+", "-") else res
            ad = ONE if a == ZERO_DIM else a
            bd = ONE if b == ZERO_DIM else b
            if e.op == "*":
                return ad * bd
            if e.op == "/":
                return ad / bd
            if e.op == "^":
                if bd != ONE:
                    self.err("E041", "an exponent must be dimensionless", span)
                if ad != ONE:
                    if isinstance(e.right, M.Num) and float(e.right.value).is_integer():
                        return ad ** int(e.right.value)
                    self.err("E041", "a dimensioned base needs an integer exponent", span)
                return ad
        if isinstance(e, M.Call):
            ds = [self.dim(a, span) for a in e.args]
            if e.fn in ("exp", "log", "tanh"):
                if ds and ds[0] not in (ONE, ZERO_DIM):
                    self.err("E042", f"the argument of {e.fn}() must be dimensionless, it is {_desc(ds[0])} "
                             f"(kind {self.kind.name})", span)
                return ONE
            if e.fn == "sqrt":
                d0 = ONE if ds[0] == ZERO_DIM else ds[0]
                return XD(d0.m // 2, d0.kg // 2, d0.s // 2)
            if e.fn == "select":
                if ds and ds[0] != BOOL:
                    self.err("E046", "the first argument of select() is a condition", span)
                rest = [d for d in ds[1:] if d != ZERO_DIM]
                if len(rest) == 2 and rest[0] != rest[1]:
                    self.err("E041", f"select() between {_desc(rest[0])} and {_desc(rest[1])}", span)
                return rest[0] if rest else ONE
            real = [d for d in ds if d != ZERO_DIM]
            for d in real[1:]:
                if d != real[0]:
                    self.err("E041", f"{e.fn}() of {_desc(real[0])} and {_desc(d)}", span)
            return real[0] if real else ZERO_DIM
        return ONE

    def check(self):
        k = self.kind
        for o in k.odes:
            want = self.st[o.state] / XD(s=1)
            got = self.dim(o.rhs, o.span)
            if got not in (want, ZERO_DIM):
                self.err("E043", f"d({o.state})/dt must be {_desc(want)} ({o.state} is {_desc(self.st[o.state])}, "
                         f"per second); the right-hand side is {_desc(got)}", o.span)
        for c in k.clamps:
            got = self.dim(c.bound, c.span)
            if got not in (self.st[c.state], ZERO_DIM):
                self.err("E041", f"clamp {c.state}: the bound is {_desc(got)}, {c.state} is {_desc(self.st[c.state])}",
                         c.span)
        for r in k.resets:
            if self.dim(r.cond, r.span) != BOOL:
                self.err("E046", "when needs a condition (a comparison such as `x >= 1`)", r.span)
            for name, val in r.assigns:
                got = self.dim(val, r.span)
                if got not in (self.st[name], ZERO_DIM):
                    self.err("E041", f"{name} is {_desc(self.st[name])}; the value assigned is {_desc(got)}", r.span)
        ospan = k.output_span or k.span
        got = self.dim(k.output, ospan)
        if got not in (ONE, ZERO_DIM):
            self.err("E045", f"the output of kind {k.name} must be dimensionless (a rate between 0 and 1); "
                     f"it is {_desc(got)}", ospan)


def _desc(d) -> str:
    if d == BOOL:
        return "a condition"
    if d == ZERO_DIM:
        return "zero"
    return d.describe()


def units(prog: Program, net: Netlist | None) -> tuple[Diagnostic, ...]:
    diags: list[Diagnostic] = []
    for k in prog.kinds.values():
        _KindDims(k, diags).check()
    if net is not None:
        sigdims = {s.name: s.dim for s in net.signals}
        for ob in net.obligations:
            exp = ob.expected.subst({slot: sigdims[name] for slot, name in ob.signal_env if name in sigdims})
            act = ob.actual
            if act == ZERO_DIM or act == exp:
                continue
            if exp.vars:
                continue  # the signal was not bound (reported elsewhere)
            msg = f"{ob.what} must be {exp.describe()}, got {_desc(act)}"
            hint = None
            if act == ONE and exp != ONE:
                unit = _unit_for(exp)
                hint = f"write it with a unit, e.g. `{unit}`" if unit else "give it a unit"
            elif exp == ONE and isinstance(act, XD):
                hint = "remove the unit" if ob.code == "E040" else None
            diags.append(Diagnostic(ob.code, msg, ob.span, hint))
    return tuple(diags)


def _unit_for(d: XD) -> str | None:
    table = {XD(s=1): "10 ms", XD.of(FORCE): "5 N", XD(m=1): "2 cm", XD.of(FORCE) ** -1: "1/N",
             XD(s=1) / XD.of(FORCE): "0.1 s/N", XD(s=-1): "10 Hz", XD(m=1, s=-1): "0.6 m/s"}
    return table.get(d)


# ============================================================================
# Pass: bindings
# ============================================================================

BodyChecker = Callable[[M.CheckedModel], Sequence[Diagnostic]]


def bindings(net: Netlist) -> tuple[Diagnostic, ...]:
    """Signals refer to declared muscles and feet (checked while elaborating);
    every declared muscle of a leg with motors has its motor neuron."""
    diags: list[Diagnostic] = []
    acts = {(a.leg, a.muscle) for a in net.actuators}
    legs_with_motors = {a.leg for a in net.actuators}
    for leg in net.legs:
        if leg.path not in legs_with_motors:
            continue
        for m in leg.muscles:
            if (leg.path, m) not in acts:
                diags.append(Diagnostic("E076", f"muscle {m} of {leg.path or leg.module} has no motor neuron",
                                        leg.span, "add it to the motor family"))
    return tuple(diags)


# ============================================================================
# Pass: assemble
# ============================================================================


def assemble(prog: Program, net: Netlist) -> M.CheckedModel:
    used_kinds = sorted({n.kind for n in net.neurons})
    srcs = tuple(M.SourceFile(path=f.path, sha256=hashlib.sha256(f.text.encode()).hexdigest()) for f in prog.files)
    srcs += tuple(net.extra_sources)
    return M.CheckedModel(
        name=net.circuit, sources=srcs, kinds={k: prog.kinds[k] for k in used_kinds},
        neurons=net.neurons, synapses=net.synapses, symbols=net.symbols, signals=net.signals,
        legs=net.legs, actuators=net.actuators, span=net.span,
    )


# ============================================================================
# Driver
# ============================================================================


@dataclass(frozen=True)
class CheckResult:
    models: tuple[M.CheckedModel, ...]
    diagnostics: tuple[Diagnostic, ...]
    sources: dict[str, str] = field(default_factory=dict)
    stages: dict[str, Any] = field(default_factory=dict)  # pass name -> value (for --dump)

    @property
    def ok(self) -> bool:
        return not any(d.severity == "error" for d in self.diagnostics)


def _dedupe(diags: Iterable[Diagnostic]) -> tuple[Diagnostic, ...]:
    seen, out = set(), []
    for d in diags:
        key = (d.code, d.message, d.span.path if d.span else None, d.span.line if d.span else None,
               d.span.col if d.span else None)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return tuple(out)


def display_path(path: str) -> str:
    """One name per file: relative to the working directory when inside it."""
    real = os.path.realpath(path)
    try:
        rel = os.path.relpath(real)
    except ValueError:  # pragma: no cover - other drive on Windows
        return real
    return real if rel.startswith("..") else rel


def check_files(paths: Sequence[str], sources: dict[str, str] | None = None,
                body_checker: BodyChecker | None = None, circuit: str | None = None,
                require_circuit: bool = False) -> CheckResult:
    """Run every front-end pass on each of ``paths`` (with its imports).

    Each file named is checked as a program of its own (so two files may both
    declare ``circuit C``); files without a ``circuit`` are checked as
    libraries (their kinds and modules). ``body_checker``, if given, adds the
    diagnostics of binding each model to a body (issue 3). Never raises for a
    user's mistake.
    """
    models: list[M.CheckedModel] = []
    diags: list[Diagnostic] = []
    srcs: dict[str, str] = {}
    stages: dict[str, Any] = {}
    for p in paths:
        r = _check_one(p, sources, body_checker, circuit, require_circuit)
        models.extend(r.models)
        diags.extend(r.diagnostics)
        srcs.update(r.sources)
        if not stages:
            stages = dict(r.stages)
        else:
            stages.setdefault("elaborate", {}).update(r.stages.get("elaborate", {}))
    diags = list(_dedupe(diags))
    return CheckResult(tuple(models) if not diags else tuple(), tuple(diags), srcs, stages)


def _check_one(path: str, sources, body_checker, circuit, require_circuit) -> CheckResult:
    parsed, d0 = parse_pass([path], sources)
    srcs = {f.path: f.text for f in parsed.files}
    stages: dict[str, Any] = {"parse": parsed}
    diags = list(d0)
    prog, d1 = resolve(parsed)
    stages["resolve"] = prog
    diags.extend(d1)
    circuits = [c for c in prog.circuits if circuit is None or c == circuit]
    if circuit is not None and not circuits and not d0:
        diags.append(Diagnostic("E052", f"no circuit named '{circuit}' in {path}", None,
                                did_you_mean(circuit, prog.circuits)))
    if require_circuit and not prog.circuits and not d0:
        diags.append(Diagnostic("E052", f"no circuit in {path}", None,
                                "a file to simulate needs `circuit NAME { ... }`"))
    models = []
    nets = {}
    units_diags = list(units(prog, None))
    for c in circuits:
        net, d2 = elaborate(prog, c)
        nets[c] = net
        diags.extend(d2)
        u = units(prog, net)
        units_diags.extend(u)
        b = bindings(net)
        diags.extend(b)
        if not d2 and not u and not b and not d0 and not d1:
            m = assemble(prog, net)
            if body_checker is not None:
                bd = list(body_checker(m))
                diags.extend(bd)
                if bd:
                    continue
            models.append(m)
    diags.extend(units_diags)
    stages["elaborate"] = nets
    diags = list(_dedupe(diags))
    diags.sort(key=lambda d: (d.span.path if d.span else "", d.span.line if d.span else 0,
                              d.span.col if d.span else 0))
    return CheckResult(tuple(models) if not diags else tuple(), tuple(diags), srcs, stages)


def _jsonable(x: Any) -> Any:
    import dataclasses

    if isinstance(x, M.Frozen):
        return x.model_dump(mode="json")
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        out = {"node": type(x).__name__}
        for f in dataclasses.fields(x):
            if f.name == "text":
                continue
            out[f.name] = _jsonable(getattr(x, f.name))
        return out
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return x


def dump_stage(result: CheckResult, stage: str) -> str:
    """The value a front-end pass produced, as JSON (``npgc compile --dump STAGE``)."""
    import json

    if stage == "assemble":
        value: Any = [m.model_dump(mode="json") for m in result.models]
    elif stage == "parse":
        value = [_jsonable(f) for f in result.stages["parse"].files]
    elif stage == "resolve":
        prog: Program = result.stages["resolve"]
        value = {"kinds": _jsonable(prog.kinds), "modules": sorted(prog.modules), "params": sorted(prog.params),
                 "parts": sorted(prog.parts), "circuits": list(prog.circuits)}
    elif stage == "elaborate":
        value = {name: {"neurons": _jsonable(n.neurons), "synapses": _jsonable(n.synapses),
                        "symbols": _jsonable(n.symbols), "signals": _jsonable(n.signals),
                        "legs": _jsonable(n.legs), "actuators": _jsonable(n.actuators)}
                 for name, n in result.stages.get("elaborate", {}).items()}
    elif stage in ("units", "bindings"):
        value = [{"code": d.code, "message": d.message, "at": _jsonable(d.span)} for d in result.diagnostics]
    else:
        raise KeyError(stage)
    return json.dumps(value, indent=1)
