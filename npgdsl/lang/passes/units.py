"""Pass units: every dimension check: kind equations, and the obligations the elaborator
recorded (arguments, weights, expressions over signals)."""
from __future__ import annotations

from ... import model as M
from ... import syntax as S
from ...diagnostics import Diagnostic
from ...units import FORCE
from ..builtins import BUILTINS
from ..dims import BOOL, ONE, XD, ZERO_DIM
from .elaborate import Netlist
from .resolve import Program

def _child(syn, cls, attr: str):
    return getattr(syn, attr) if isinstance(syn, cls) else None


class _KindDims:
    def __init__(self, kind: M.KindDef, diags: list[Diagnostic], decl: S.KindDecl | None = None):
        self.kind = kind
        # the syntax of each equation, by the span the checked model keeps of it
        self.syn: dict = {}
        if decl is not None:
            for o in decl.odes:
                self.syn[o.span] = o.rhs
            for c in decl.clamps:
                self.syn[c.span] = c.bound
            for w in decl.whens:
                self.syn[w.span] = w.cond
                for a in w.assigns:
                    self.syn[(w.span, a.name)] = a.value
            for out in decl.outputs[:1]:
                self.syn[("output", out.span)] = out.expr
        self.diags = diags
        self.p = {p.name: XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims) for p in kind.params if not p.is_signal}
        self.sig = {s.name: XD.of(s.dim) if s.dim is not None else XD(vars=((s.name, 1),)) for s in kind.signals}
        self.st = {s.name: XD.of(s.dim) for s in kind.states}

    def err(self, code, msg, span):
        self.diags.append(Diagnostic(code, msg, span))

    def dim(self, e: M.Expr, span: M.Span, syn: S.Expr | None = None):
        """The dimension of ``e``; ``syn`` is the syntax it was resolved from (when known),
        so that an error points at the offending term rather than the whole equation."""
        if syn is not None:
            span = syn.span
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
            d = self.dim(e.arg, span, _child(syn, S.EUnary, 'arg'))
            if e.op == "not":
                if d != BOOL:
                    self.err("E046", "'not' needs a condition", span)
                return BOOL
            if d == BOOL:
                self.err("E046", "a condition cannot be negated with '-'; use 'not'", span)
                return ONE
            return d
        if isinstance(e, M.Binary):
            a, b = self.dim(e.left, span, _child(syn, S.EBinary, 'left')), self.dim(e.right, span, _child(syn, S.EBinary, 'right'))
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
            sargs = [x.value for x in syn.args] if isinstance(syn, S.ECall) and len(syn.args) == len(e.args) else [None] * len(e.args)
            ds = [self.dim(a, span, sa) for a, sa in zip(e.args, sargs)]
            rule = BUILTINS[e.fn].dim if e.fn in BUILTINS else "same"
            if rule == "dimensionless":
                if ds and ds[0] not in (ONE, ZERO_DIM):
                    self.err("E042", f"the argument of {e.fn}() must be dimensionless, it is {_desc(ds[0])} "
                             f"(kind {self.kind.name})", sargs[0].span if sargs[0] is not None else span)
                return ONE
            if rule == "half":
                d0 = ONE if ds[0] == ZERO_DIM else ds[0]
                return XD(d0.m // 2, d0.kg // 2, d0.s // 2)
            if rule == "select":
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
            got = self.dim(o.rhs, o.span, self.syn.get(o.span))
            if got not in (want, ZERO_DIM):
                self.err("E043", f"d({o.state})/dt must be {_desc(want)} ({o.state} is {_desc(self.st[o.state])}, "
                         f"per second); the right-hand side is {_desc(got)}", o.span)
        for c in k.clamps:
            got = self.dim(c.bound, c.span, self.syn.get(c.span))
            if got not in (self.st[c.state], ZERO_DIM):
                self.err("E041", f"clamp {c.state}: the bound is {_desc(got)}, {c.state} is {_desc(self.st[c.state])}",
                         c.span)
        for r in k.resets:
            if self.dim(r.cond, r.span, self.syn.get(r.span)) != BOOL:
                self.err("E046", "when needs a condition (a comparison such as `x >= 1`)", r.span)
            for name, val in r.assigns:
                got = self.dim(val, r.span, self.syn.get((r.span, name)))
                if got not in (self.st[name], ZERO_DIM):
                    self.err("E041", f"{name} is {_desc(self.st[name])}; the value assigned is {_desc(got)}", r.span)
        ospan = k.output_span or k.span
        got = self.dim(k.output, ospan, self.syn.get(("output", ospan)))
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
    for name, k in prog.kinds.items():
        _KindDims(k, diags, prog.kind_decls.get(name)).check()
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
