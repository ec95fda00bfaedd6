"""Pass elaborate: Program -> Netlist of one circuit: templates instanced, names resolved
to dotted paths, synergies expanded, symbols made. Synapses leave it as wires (their
channels are chosen by the signs pass)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, NamedTuple

from ... import model as M
from ... import syntax as S
from ...diagnostics import Diagnostic, did_you_mean
from ...units import DIMENSIONLESS, describe_dim
from ..builtins import BUILTINS, BUILTINS as BUILTIN_FUNCS, CONSTANTS as BUILTIN_CONSTS
from ..dims import FOOT_QUANTITIES, ONE, SIGNAL_QUANTITIES, XD, ZERO_DIM
from ..trunksig import TRUNK_SUBJECTS
from .resolve import SYNERGY_ROLES, Program, _arity_error, resolve_dim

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


class Obligation(NamedTuple):
    """A dimension the units pass must check: ``actual`` must equal ``expected`` (a named
    tuple: a large circuit makes one per argument)."""

    expected: XD
    actual: Any  # XD | ZERO_DIM | BOOL
    span: M.Span
    what: str  # e.g. "argument 'tau' of Interneuron"
    signal_env: tuple[tuple[str, str], ...] = ()  # kind signal slot -> model signal name
    code: str = "E040"


@dataclass(frozen=True)
class Wire:
    """A synapse before the signs pass: which channel of ``post`` takes it depends on the
    sign of its weight, known only once a circuit's `set` files have been applied."""

    pre: str
    post: str
    post_kind: str
    channel: str | None  # the input the source names (`-> H.excitatory`), if any
    weight: str  # symbol name
    span: M.Span


@dataclass(frozen=True)
class Netlist:
    circuit: str
    span: M.Span
    neurons: tuple[M.Neuron, ...]
    wires: tuple[Wire, ...]  # the synapses, channels not yet chosen (pass signs)
    symbols: tuple[M.Symbol, ...]
    signals: tuple[M.Signal, ...]
    legs: tuple[M.Leg, ...]
    actuators: tuple[M.Actuator, ...]
    obligations: tuple[Obligation, ...]
    extra_sources: tuple[M.SourceFile, ...] = ()  # overrides files of `set "FILE"`
    synapses: tuple[M.Synapse, ...] = ()  # filled by the signs pass
    defaults: dict | None = None  # symbol -> SI value of its default (the values pass)
    record: tuple[str, ...] = ()  # the circuit's `record` patterns
    record_dt: float | None = None  # `record every T`
    record_inputs: bool = False  # `record inputs`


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
        self.failed: set[str] = set()  # names whose declaration was reported as an error

    def sub(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name


MAX_MODULE_DEPTH = 64  # modules inside modules; deeper is E053


def max_neurons() -> int:
    """The largest circuit elaborated (E054 past it): ``NPGDSL_MAX_NEURONS``, default 1,000,000."""
    import os

    try:
        return max(1, int(os.environ.get("NPGDSL_MAX_NEURONS", "1000000")))
    except ValueError:
        return 1_000_000


class _TooBig(Exception):
    """Elaboration stopped by a size limit (its diagnostic is already recorded)."""


# a symbol record without validation: add_symbol builds every field itself (a large circuit
# has hundreds of thousands of symbols)
_SYMBOL = M.Symbol.builder()

class _Elaborator:
    def __init__(self, prog: Program, circuit: str):
        self.prog = prog
        self.circuit = circuit
        self.max_neurons = max_neurons()
        self.diags: list[Diagnostic] = []
        self.neurons: dict[str, dict] = {}  # path -> {kind, span, call, scope}
        self.neuron_order: list[str] = []
        self.symbols: dict[str, M.Symbol] = {}
        self.wires: list[Wire] = []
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
        self.kind_plans: dict[str, tuple[list[str], dict[str, XD], bool, dict[str, XD]]] = {}
        # per syntax node (alive as long as the program): a literal's value, a call's binding
        self.num_cache: dict[int, Num] = {}
        self.bound_cache: dict[tuple[int, tuple[str, ...]], dict[str, S.EArg]] = {}

    # ---------------------------------------------------------------- helpers
    def err(self, code, msg, span, hint=None, notes=()):
        self.diags.append(Diagnostic(code, msg, span, hint, tuple(notes)))

    def add_symbol(self, name, dim: XD | None, default: M.Expr, origin, span, doc=""):
        d = (dim or ONE).base() if isinstance(dim, XD) else DIMENSIONLESS
        self.symbols[name] = _SYMBOL(name, d, default, origin, span, doc)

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
        return Netlist(self.circuit, decl.span, tuple(neurons), tuple(self.wires),
                       tuple(self.symbols[k] for k in self.symbols), tuple(self.signals.values()),
                       tuple(self.legs), tuple(self.actuators), tuple(self.obligations),
                       record=self._record(decl, neurons), record_dt=self._record_every(decl),
                       record_inputs=any(st.inputs for st in decl.body if isinstance(st, S.MRecord)))

    def _record_every(self, decl: S.ModuleDecl) -> float | None:
        every = [st.every for st in decl.body if isinstance(st, S.MRecord) and st.every is not None]
        if not every:
            return None
        e = every[-1]
        if XD(*e.scale_dim) != XD(s=1) or not e.value > 0:
            self.err("E040", f"record every {e.unit and f'{e.value:g} s' or e.value}: the interval is a positive time",
                     e.span, "e.g. `record every 1 ms`")
            return None
        return e.value

    def _record(self, decl: S.ModuleDecl, neurons) -> tuple[str, ...]:
        """The circuit's ``record`` patterns, each matching some neuron output or state (E055)."""
        import fnmatch

        stmts = [st for st in decl.body if isinstance(st, S.MRecord)]
        if not stmts:
            return ()
        keys = [n.path for n in neurons] + [f"{n.path}.{st.name}" for n in neurons
                                            for st in self.prog.kinds[n.kind].states]
        paths = {n.path for n in neurons}
        out = []
        for st in stmts:
            for pat, sp in zip(st.patterns, st.spans):
                wild = any(c in pat for c in "*?[")
                if not any(fnmatch.fnmatchcase(k, pat) for k in keys) and not (
                        not wild and any(p == pat or p.startswith(pat + ".") for p in paths)):
                    self.err("E055", f"record \"{pat}\": no neuron output or state of circuit {self.circuit} "
                             f"matches it", sp, did_you_mean(pat, keys) or "a state is `<neuron>.<state>`; "
                             "globs: `*` and `?`")
                out.append(pat)
        return tuple(out)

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
                if what is None:
                    inst.failed.add(name)
                if what == "kind":
                    if self._declare(inst, name, ("neuron", st.call.fn, st.call, inst, st.target.span), st.target.span):
                        self._new_neuron(inst.sub(name), st.call.fn, st.target.span, st.call, inst)
                elif what == "module":
                    if len(stack) > MAX_MODULE_DEPTH:
                        self.err("E053", f"modules nested more than {MAX_MODULE_DEPTH} levels deep "
                                 f"({' -> '.join(stack[:3])} -> ... -> {st.call.fn})", st.call.fn_span,
                                 "flatten the hierarchy: a module may hold several instances side by side")
                        raise _TooBig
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
                if what is None:
                    inst.failed.add(st.name)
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
        if len(self.neurons) >= self.max_neurons:
            self.err("E054", f"circuit {self.circuit} has more than {self.max_neurons:,} neurons", span,
                     "a larger circuit needs NPGDSL_MAX_NEURONS set higher (and the memory for it)")
            raise _TooBig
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
            return Num(M.Num(value=BUILTIN_CONSTS[first]), ONE, path.span)
        else:
            if first not in inst.failed:  # an instance already reported (unknown kind): no echo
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
        return Num(M.Ref(name=name, role="symbol"), dim, span)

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
                if BUILTINS[e.fn].numeric:
                    arity_error = _arity_error(e)
                    if arity_error is not None:
                        self.diags.append(arity_error)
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
            return Num(M.Unary(op="neg", arg=a.sexpr), a.dim, e.span)
        if isinstance(e, S.EBinary):
            if e.op in ("<", "<=", ">", ">=", "==", "!=", "and", "or"):
                self.err("E046", f"'{e.op}' makes a condition; a number is expected here", e.span)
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
        rule = BUILTINS[fn].dim
        dims = [ONE if a.dim == ZERO_DIM else a.dim for a in args]
        if rule == "dimensionless":
            for a in args:
                self.obligations.append(Obligation(ONE, a.dim, a.span, f"the argument of {fn}()", code="E042"))
            d: Any = ONE
        elif rule == "half":
            d0 = dims[0]
            d = XD(d0.m // 2, d0.kg // 2, d0.s // 2)
        elif rule == "same":
            d = dims[0] if dims else ONE
            for a in args[1:]:
                if a.dim != ZERO_DIM:
                    self.obligations.append(Obligation(d, a.dim, a.span, f"an argument of {fn}()", code="E041"))
        else:
            self.err("E046", f"{fn}() needs a condition and cannot be used here", e.span)
            d = ONE
        return Num(M.Call(fn=fn, args=tuple(a.sexpr for a in args)), d, e.span)

    def _trunk_signal(self, e: S.ECall) -> SigV | None:
        """``trunk(NAME)``: a body-level signal (lang/trunksig.py), or None after a located
        diagnostic (E030 for a malformed call, E016 for an unknown subject)."""
        if len(e.args) != 1 or e.args[0].name is not None or not isinstance(e.args[0].value, S.EPath) \
                or len(e.args[0].value.parts) != 1:
            self.err("E030", "trunk(...) takes one name, a trunk signal", e.span,
                     f"write one of: {', '.join(f'trunk({s})' for s in TRUNK_SUBJECTS)}")
            return None
        subj = e.args[0].value.parts[0]
        if subj not in TRUNK_SUBJECTS:
            self.err("E016", f"unknown trunk signal '{subj}' (the trunk gives {', '.join(TRUNK_SUBJECTS)})",
                     e.args[0].value.span, did_you_mean(subj, list(TRUNK_SUBJECTS)))
            return None
        name = f"trunk.{subj}"
        if name not in self.signals:
            self.signals[name] = M.Signal(name=name, leg="", subject=subj, quantity="trunk",
                                          dim=TRUNK_SUBJECTS[subj], span=e.span)
        return SigV(name, "", subj, "trunk", e.span)

    def _signal(self, inst: _Inst, e: S.ECall) -> SigV | None:
        q = e.fn
        if q == "trunk":  # body-level: trunk(roll), ... (lang/trunksig.py)
            return self._trunk_signal(e)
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
        """The arguments of ``call`` by parameter name (once per call: every instance of a
        module binds its calls the same way; a call with a mistake is bound, and reported,
        again)."""
        key = (id(call), tuple(names))
        bound = self.bound_cache.get(key)
        if bound is not None:
            return bound
        n_diags = len(self.diags)
        bound = self._bind_args_now(call, names, what)
        if len(self.diags) == n_diags:
            self.bound_cache[key] = bound
        return bound

    def _bind_args_now(self, call: S.ECall, names: list[str], what: str) -> dict[str, S.EArg]:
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
                        inst.values[st.name] = Num(M.Ref(name=name, role="symbol"), dim, st.span)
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
            # a value passed by the caller is reported at the caller's argument, not in the module
            where = val.span if arg is not None else p.span
            self.add_symbol(sym, dim, val.sexpr, "module_param", where)
            inst.values[p.name] = Num(M.Ref(name=sym, role="symbol"), dim, where)

    def _neuron_args(self, path: str):
        info = self.neurons[path]
        kind = self.prog.kinds[info["kind"]]
        call: S.ECall = info["call"]
        scope: _Inst = info["scope"]
        names, dims, any_signal_dims, state_dims = self._kind_plan(kind)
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
                sexpr = _kind_expr_to_sexpr(p.default, kind, path)
                self.add_symbol(sym, dims[p.name], sexpr, "neuron_param", call.span)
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
        env = tuple(sorted(slot_sig.items()))
        sig_dims = {k: self._sig_dim(n) for k, n in slot_sig.items()} if any_signal_dims else {}
        for p, v in pending:
            sym = f"{path}.{p.name}"
            expected = dims[p.name]
            self.obligations.append(Obligation(expected, v.dim, v.span,
                                               f"argument '{p.name}' of {kind.name}", env))
            concrete = expected.subst(sig_dims)
            self.add_symbol(sym, concrete if not concrete.vars else ONE, v.sexpr, "neuron_param", v.span)
        # fix signal-dependent dims of defaulted params
        for p in kind.params if any_signal_dims else ():
            if p.signal_dims and not p.is_signal and params.get(p.name) in self.symbols:
                sym = params[p.name]
                s = self.symbols[sym]
                if s is not None and bound.get(p.name) is None:
                    xd = XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims).subst(
                        {k: self._sig_dim(n) for k, n in slot_sig.items()})
                    self.add_symbol(sym, xd if not xd.vars else ONE, s.default, s.origin, s.span)
        for p, _ in pending:  # placeholders not filled (none, unless a check above failed)
            if self.symbols.get(f"{path}.{p.name}", 0) is None:
                del self.symbols[f"{path}.{p.name}"]
        self.neuron_params[path] = params
        self.neuron_signals[path] = sigs
        self.neuron_slot_sig[path] = slot_sig
        inits = {}
        for st in kind.states:
            sym = f"{path}.{st.name}.init"
            inits[st.name] = sym
            self.add_symbol(sym, state_dims[st.name], _kind_expr_to_sexpr(st.init, kind, path), "init", info["span"])
        self.neuron_inits[path] = inits

    def _kind_plan(self, kind: M.KindDef) -> tuple[list[str], dict[str, XD], bool, dict[str, XD]]:
        """Per kind, once: its parameter names, each one's declared dimension, whether any
        dimension depends on a signal (``dim(s)``), and each state's dimension."""
        plan = self.kind_plans.get(kind.name)
        if plan is None:
            dims = {p.name: XD(p.dim.m, p.dim.kg, p.dim.s, p.signal_dims) for p in kind.params}
            plan = ([p.name for p in kind.params], dims, any(p.signal_dims for p in kind.params),
                    {st.name: XD.of(st.dim) for st in kind.states})
            self.kind_plans[kind.name] = plan
        return plan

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
        self.wires.append(Wire(pre, post, self.neurons[post]["kind"], channel, name, span))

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
        drive = self._neuron_ref(inst, st.drive if st.drive is not None else moss.drive, "pre")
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
        one = lambda sp: Num(M.Num(value=1.0), ONE, sp)  # noqa: E731
        # -- the window
        wk = roles["window"]
        win = f"{base}.window"
        start_off = self.value(inst, st.start.offset, numeric=True) if st.start.offset is not None else None
        end_off = self.value(inst, st.end.offset, numeric=True) if st.end.offset is not None else None
        tvals = {
            "t_start": start_off or Num(M.Num(value=0.0), ZERO_DIM, st.start.span),
            "t_end": end_off or Num(M.Num(value=math.inf), ZERO_DIM, st.end.span),
            "start_on_event": Num(M.Num(value=1.0 if st.start.event else 0.0), ONE, st.start.span),
            "end_on_event": Num(M.Num(value=1.0 if st.end.event else 0.0), ONE, st.end.span),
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
                self.add_symbol(sym, XD.of(p.dim), _kind_expr_to_sexpr(p.default, kind, path), "neuron_param", span)
            else:
                self.err("E031", f"kind {kind.name} needs '{p.name}', which a synergy does not provide", span)
        self.neuron_params[path] = params
        self.neuron_signals[path] = []
        inits = {}
        for st in kind.states:
            sym = f"{path}.{st.name}.init"
            inits[st.name] = sym
            self.add_symbol(sym, XD.of(st.dim), _kind_expr_to_sexpr(st.init, kind, path), "init", span)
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


def _kind_expr_to_sexpr(e: M.Expr, kind: M.KindDef, path: str) -> M.Expr:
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


def elaborate(prog: Program, circuit: str) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    el = _Elaborator(prog, circuit)
    try:
        net = el.build()
    except _TooBig:
        decl = prog.modules[circuit]
        net = Netlist(circuit, decl.span, (), (), (), (), (), (), ())
    return net, tuple(el.diags)
