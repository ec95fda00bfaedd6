"""Elaborate: names and values in an instance's scope -- the one evaluator of argument, weight
and parameter expressions. A value is a number (:class:`Num`: a symbol expression and its
dimension), a reference to a neuron, module, family or slot (:class:`RefV`) or a body signal
(:class:`SigV`). Evaluating records the dimension obligations it meets and the signals it
names in the :class:`Tables`, and makes a global ``param``'s symbol when first used.

Caches, per syntax node (alive as long as the program): a literal's value, a call's binding of
arguments to parameter names (every instance of a module binds its calls the same way).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ... import model as M
from ... import syntax as S
from ...diagnostics import did_you_mean
from ..builtins import BUILTINS, BUILTINS as BUILTIN_FUNCS, CONSTANTS as BUILTIN_CONSTS
from ..dims import FOOT_QUANTITIES, ONE, SIGNAL_QUANTITIES, XD, ZERO_DIM
from ..trunksig import TRUNK_SUBJECTS
from .instances import Inst, Instances
from .netlist import Obligation
from .resolve import Program, _arity_error, resolve_dim
from .tables import Tables


@dataclass(frozen=True)
class Num:
    """A numeric value during elaboration: a symbol expression (an Expr) with its dimension."""

    sexpr: M.Expr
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


class Scope:
    """Lookups and values over one circuit's instance tree (input: the Program, the tree;
    adds to: the Tables)."""

    def __init__(self, prog: Program, tree: Instances, tables: Tables):
        self.prog = prog
        self.tree = tree
        self.tables = tables
        self.global_done: set[str] = set()
        self.num_cache: dict[int, Num] = {}
        self.bound_cache: dict[tuple[int, tuple[str, ...]], dict[str, S.EArg]] = {}

    def _member(self, inst: Inst, name: str, span: M.Span) -> Any | None:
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

    def _names_visible(self, inst: Inst) -> list[str]:
        return list(inst.values) + list(inst.children) + list(self.prog.params) + list(BUILTIN_CONSTS)

    def lookup(self, inst: Inst, path: S.EPath) -> Any | None:
        first = path.parts[0]
        if first in inst.values:
            v = inst.values[first]
        elif first in inst.children:
            v = self._member(inst, first, path.span)
        elif first in self.prog.params:
            v = self._global_param(first, path.span)
        elif first in BUILTIN_CONSTS and len(path.parts) == 1:
            return Num(M.Num(value=BUILTIN_CONSTS[first]), ONE, path.span)
        else:
            if first not in inst.failed:  # an instance already reported (unknown kind): no echo
                self.tables.err("E010", f"unknown name '{first}'", path.span,
                                did_you_mean(first, self._names_visible(inst)))
            return None
        for i, p in enumerate(path.parts[1:], start=1):
            if v is None:
                return None
            if isinstance(v, RefV) and v.what == "module":
                sub = self.tree.at(v.path)
                nv = self._member(sub, p, path.span) if sub else None
                if nv is None:
                    self.tables.err("E012", f"'{'.'.join(path.parts[:i])}' ({v.type}) has no member '{p}'", path.span,
                                    did_you_mean(p, sub.children if sub else []))
                    return None
                v = nv
            elif isinstance(v, RefV) and v.what == "family":
                fam = self.tree.at(v.path.rsplit(".", 1)[0] if "." in v.path else "")
                entry = fam.children.get(v.path.rsplit(".", 1)[-1]) if fam else None
                members = entry[2] if entry else ()
                if p not in members:
                    self.tables.err("E012", f"family '{'.'.join(path.parts[:i])}' has no member '{p}'", path.span,
                                    did_you_mean(p, members))
                    return None
                v = RefV("neuron", f"{v.path}.{p}", v.type, path.span)
            elif isinstance(v, RefV) and v.what == "neuron":
                return ("channel", v, p, path.parts[i:])
            else:
                self.tables.err("E012", f"'{'.'.join(path.parts[:i])}' has no members", path.span)
                return None
        return v

    def _global_param(self, name: str, span: M.Span) -> Num:
        decl = self.prog.params[name]
        if name not in self.global_done:
            self.global_done.add(name)
            val = self.value(self.tree.root, decl.value, numeric=True)
            if isinstance(val, Num):
                dim = self.declared_dim(decl.dim, val, f"param {name}")
                self.tables.add_symbol(name, dim, val.sexpr, "param", decl.span, decl.doc)
        sym = self.tables.symbols.get(name)
        dim = XD.of(sym.dim) if sym else ONE
        return Num(M.Ref(name=name, role="symbol"), dim, span)

    def declared_dim(self, dimt, val: Num | None, what: str) -> XD:
        if dimt is not None:
            xd = resolve_dim(dimt, None, self.tables.diags) or ONE
            if val is not None:
                self.tables.obligations.append(Obligation(xd, val.dim, val.span, what))
            return xd
        if val is not None and isinstance(val.dim, XD):
            return val.dim
        return ONE

    def _muscle_owner(self, inst: Inst, attr: str) -> Inst | None:
        cur = inst
        while cur is not None:
            if getattr(cur, attr) is not None:
                return cur
            cur = cur.parent
        return None

    # ------------------------------------------------------------- values
    def value(self, inst: Inst, e: S.Expr, numeric: bool = False) -> Any:
        """Evaluate an argument or weight expression in an instance's scope."""
        if isinstance(e, S.ENum):
            num = self.num_cache.get(id(e))  # a module's literal, once for all its instances
            if num is None:
                if e.unit is None:
                    dim = ZERO_DIM if e.value == 0.0 else ONE
                else:
                    dim = XD(*e.scale_dim)
                num = self.num_cache[id(e)] = Num(M.Num(value=e.value), dim, e.span)
            return num
        if isinstance(e, S.EPath):
            v = self.lookup(inst, e)
            if isinstance(v, tuple):
                self.tables.err("E012", f"'{e.text}': a neuron has no members here", e.span)
                return None
            if numeric and isinstance(v, (RefV, SigV)):
                self.tables.err("E035", f"'{e.text}' is {'a ' + v.what if isinstance(v, RefV) else 'a signal'}; "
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
                if BUILTINS[e.fn].numeric:
                    arity_error = _arity_error(e)
                    if arity_error is not None:
                        self.tables.diags.append(arity_error)
                        return None
                return self._call_dims(e, args)
            if e.fn in self.prog.kinds or e.fn in self.prog.modules:
                self.tables.err("E035", f"'{e.fn}(...)' creates an instance; it cannot stand inside an expression",
                                e.span, f"declare it on its own line: `name = {e.fn}(...)`")
                return None
            self.tables.err("E016" if len(e.args) == 1 else "E015", f"unknown function or signal '{e.fn}'", e.fn_span,
                            did_you_mean(e.fn, list(SIGNAL_QUANTITIES) + list(BUILTIN_FUNCS)))
            return None
        if isinstance(e, S.EDeriv):
            self.tables.err("E010", f"d({e.name})/dt can only be used inside a kind", e.span)
            return None
        if isinstance(e, S.EUnary):
            if e.op == "not":
                self.tables.err("E046", "a condition cannot stand here; a number is expected", e.span)
                return None
            a = self.value(inst, e.arg, numeric=True)
            if a is None:
                return None
            return Num(M.Unary(op="neg", arg=a.sexpr), a.dim, e.span)
        if isinstance(e, S.EBinary):
            if e.op in ("<", "<=", ">", ">=", "==", "!=", "and", "or"):
                self.tables.err("E046", f"'{e.op}' makes a condition; a number is expected here", e.span)
                return None
            a = self.value(inst, e.left, numeric=True)
            b = self.value(inst, e.right, numeric=True)
            if a is None or b is None:
                return None
            return Num(M.Binary(op=e.op, left=a.sexpr, right=b.sexpr), self._bin_dim(e, a, b), e.span)
        raise AssertionError(e)

    def _bin_dim(self, e: S.EBinary, a: Num, b: Num):
        if e.op in ("+", "-"):
            if a.dim == ZERO_DIM:
                return b.dim
            if b.dim == ZERO_DIM:
                return a.dim
            if a.dim != b.dim:
                self.tables.obligations.append(Obligation(a.dim, b.dim, e.span,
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
            self.tables.obligations.append(Obligation(ONE, bd, e.right.span, "an exponent", code="E041"))
        if ad != ONE:
            if isinstance(e.right, S.ENum) and float(e.right.value).is_integer():
                return ad ** int(e.right.value)
            self.tables.obligations.append(Obligation(ONE, ad, e.left.span,
                                                      "the base of a non-integer power", code="E041"))
        return ad

    def _call_dims(self, e: S.ECall, args: list[Num]) -> Num:
        fn = e.fn
        rule = BUILTINS[fn].dim
        dims = [ONE if a.dim == ZERO_DIM else a.dim for a in args]
        if rule == "dimensionless":
            for a in args:
                self.tables.obligations.append(Obligation(ONE, a.dim, a.span, f"the argument of {fn}()", code="E042"))
            d: Any = ONE
        elif rule == "half":
            d0 = dims[0]
            d = XD(d0.m // 2, d0.kg // 2, d0.s // 2)
        elif rule == "same":
            d = dims[0] if dims else ONE
            for a in args[1:]:
                if a.dim != ZERO_DIM:
                    self.tables.obligations.append(Obligation(d, a.dim, a.span, f"an argument of {fn}()", code="E041"))
        else:
            self.tables.err("E046", f"{fn}() needs a condition and cannot be used here", e.span)
            d = ONE
        return Num(M.Call(fn=fn, args=tuple(a.sexpr for a in args)), d, e.span)

    def _trunk_signal(self, e: S.ECall) -> SigV | None:
        """``trunk(NAME)``: a body-level signal (lang/trunksig.py), or None after a located
        diagnostic (E030 for a malformed call, E016 for an unknown subject)."""
        if len(e.args) != 1 or e.args[0].name is not None or not isinstance(e.args[0].value, S.EPath) \
                or len(e.args[0].value.parts) != 1:
            self.tables.err("E030", "trunk(...) takes one name, a trunk signal", e.span,
                            f"write one of: {', '.join(f'trunk({s})' for s in TRUNK_SUBJECTS)}")
            return None
        subj = e.args[0].value.parts[0]
        if subj not in TRUNK_SUBJECTS:
            self.tables.err("E016", f"unknown trunk signal '{subj}' (the trunk gives {', '.join(TRUNK_SUBJECTS)})",
                            e.args[0].value.span, did_you_mean(subj, list(TRUNK_SUBJECTS)))
            return None
        name = f"trunk.{subj}"
        if name not in self.tables.signals:
            self.tables.signals[name] = M.Signal(name=name, leg="", subject=subj, quantity="trunk",
                                                 dim=TRUNK_SUBJECTS[subj], span=e.span)
        return SigV(name, "", subj, "trunk", e.span)

    def _signal(self, inst: Inst, e: S.ECall) -> SigV | None:
        q = e.fn
        if q == "trunk":  # body-level: trunk(roll), ... (lang/trunksig.py)
            return self._trunk_signal(e)
        if len(e.args) != 1 or e.args[0].name is not None or not isinstance(e.args[0].value, S.EPath) \
                or len(e.args[0].value.parts) != 1:
            what = "a foot" if q in FOOT_QUANTITIES else "a muscle"
            self.tables.err("E030", f"{q}(...) takes one name, {what}", e.span)
            return None
        subj = e.args[0].value.parts[0]
        sspan = e.args[0].value.span
        attr = "feet" if q in FOOT_QUANTITIES else "muscles"
        owner = self._muscle_owner(inst, attr)
        if owner is None:
            self.tables.err("E017" if attr == "muscles" else "E018",
                            f"{q}({subj}): no enclosing module declares its {attr}", e.span,
                            f"declare them in the leg module: `{attr} {subj}, ...`")
            return None
        names = [n for n, _ in getattr(owner, attr)]
        if subj not in names:
            self.tables.err("E017" if attr == "muscles" else "E018",
                            f"unknown {'foot' if attr == 'feet' else 'muscle'} '{subj}' ({owner.module.name} declares "
                            f"{', '.join(names)})", sspan, did_you_mean(subj, names))
            return None
        name = f"{owner.sub(subj)}.{q}"
        if name not in self.tables.signals:
            self.tables.signals[name] = M.Signal(name=name, leg=owner.path, subject=subj, quantity=q,
                                                 dim=SIGNAL_QUANTITIES[q], span=e.span)
        return SigV(name, owner.path, subj, q, e.span)

    # ------------------------------------------------------------- arguments
    def bind_args(self, call: S.ECall, names: list[str], what: str) -> dict[str, S.EArg]:
        """The arguments of ``call`` by parameter name (once per call: every instance of a
        module binds its calls the same way; a call with a mistake is bound, and reported,
        again)."""
        key = (id(call), tuple(names))
        bound = self.bound_cache.get(key)
        if bound is not None:
            return bound
        n_diags = len(self.tables.diags)
        bound = self._bind_args_now(call, names, what)
        if len(self.tables.diags) == n_diags:
            self.bound_cache[key] = bound
        return bound

    def _bind_args_now(self, call: S.ECall, names: list[str], what: str) -> dict[str, S.EArg]:
        bound: dict[str, S.EArg] = {}
        positional = [a for a in call.args if a.name is None]
        if len(positional) > len(names):
            self.tables.err("E030", f"{what} takes {len(names)} argument(s), {len(positional)} given",
                            positional[len(names)].span,
                            f"its parameters are ({', '.join(names)})" if names else f"{what} takes no arguments")
        for n, a in zip(names, positional):
            bound[n] = a
        seen_kw = False
        for a in call.args:
            if a.name is None:
                if seen_kw:
                    self.tables.err("E030", "a positional argument after a keyword argument", a.span)
                continue
            seen_kw = True
            if a.name not in names:
                self.tables.err("E032", f"{what} has no parameter '{a.name}'", a.span, did_you_mean(a.name, names))
                continue
            if a.name in bound:
                self.tables.err("E021", f"argument '{a.name}' of {what} is given twice", a.span)
                continue
            bound[a.name] = a
        return bound


    def neuron_ref(self, inst: Inst, path: S.EPath, role: str) -> tuple[str, str | None] | None:
        v = self.lookup(inst, path)
        if v is None:
            return None
        if isinstance(v, tuple) and v[0] == "channel":
            _, ref, ch, rest = v
            if role == "pre" or len(rest) != 1:
                self.tables.err("E012", f"'{path.text}': a neuron has no member '{ch}'" +
                                (" (inputs can only be named on the target of a synapse)" if role == "pre" else ""),
                                path.span)
                return None
            kind = self.prog.kinds[ref.type]
            inputs = [i.name for i in kind.inputs]
            if ch not in inputs:
                self.tables.err("E019", f"kind {kind.name} has no input '{ch}'", path.span,
                                did_you_mean(ch, inputs) or (f"its inputs are {', '.join(inputs)}" if inputs
                                                             else f"{kind.name} has no inputs"))
                return None
            return ref.path, ch
        if isinstance(v, RefV) and v.what == "neuron":
            return v.path, None
        if isinstance(v, RefV) and v.what == "slot":
            return v.path, None
        what = v.what if isinstance(v, RefV) else ("a signal" if isinstance(v, SigV) else "a number")
        self.tables.err("E013", f"'{path.text}' is {('a ' + what) if isinstance(v, RefV) else what}; a synapse "
                        f"connects neurons", path.span,
                        "name a neuron inside it, e.g. `npg.extensor.H`"
                        if isinstance(v, RefV) and v.what == "module" else None)
        return None
