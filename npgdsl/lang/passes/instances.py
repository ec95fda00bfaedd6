"""Elaborate, step 1: the instance tree of one circuit. Every module instanced (modules inside
modules, E050 recursion, E053 depth), every kind instance and family member a neuron site,
slots declared and filled from outside (`a.b.slot = Kind(...)`), names defined twice (E020).

Input: the Program, a circuit name, the :class:`Tables` (for diagnostics). Output:
:class:`Instances` -- the tree of :class:`Inst` and the neuron sites in source order.
The later steps read the tree; each fills the fields of an ``Inst`` it owns (see there).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any, Iterator, NamedTuple

from ... import model as M
from ... import syntax as S
from ...diagnostics import did_you_mean
from ..builtins import BUILTINS as BUILTIN_FUNCS
from ..dims import SIGNAL_QUANTITIES
from .resolve import Program
from .tables import Tables

MAX_MODULE_DEPTH = 64  # modules inside modules; deeper is E053


def max_neurons() -> int:
    """The largest circuit elaborated (E054 past it): ``NPGDSL_MAX_NEURONS``, default 1,000,000."""
    try:
        return max(1, int(os.environ.get("NPGDSL_MAX_NEURONS", "1000000")))
    except ValueError:
        return 1_000_000


class TooBig(Exception):
    """Elaboration stopped by a size limit (its diagnostic is already recorded)."""


class Inst:
    """A module instance while elaborating (internal, mutable). This step makes it and fills
    ``children`` and ``failed``; the module-scope step fills ``values``, ``muscles`` and
    ``feet``; the wiring step ``roles`` and ``moss``; the synergy step adds its names to
    ``children``."""

    __slots__ = ("path", "module", "parent", "call", "call_scope", "children", "values", "muscles", "feet",
                 "roles", "moss", "failed")

    def __init__(self, path: str, module: S.ModuleDecl, parent: "Inst | None",
                 call: S.ECall | None, call_scope: "Inst | None"):
        self.path = path
        self.module = module
        self.parent = parent
        self.call = call
        self.call_scope = call_scope
        # name -> ("neuron", kind, call, scope, span) | ("module", Inst) | ("family", kind, members, call, span)
        #       | ("slot", span) | ("filled", kind, span) | ("synergy", span)
        self.children: dict[str, tuple] = {}
        self.values: dict[str, Any] = {}  # module params and local params -> Num/RefV
        self.muscles: tuple[tuple[str, M.Span], ...] | None = None
        self.feet: tuple[tuple[str, M.Span], ...] | None = None
        self.roles: dict[str, Any] = {}  # "phase" / "gate" -> RefV of a neuron
        self.moss: S.MMoss | None = None
        self.failed: set[str] = set()  # names whose declaration was reported as an error

    def sub(self, name: str) -> str:
        return f"{self.path}.{name}" if self.path else name


class Site(NamedTuple):
    """Where a neuron comes from: its kind, its declaration, the call that gives its
    arguments (None for a synergy's part) and the instance whose scope evaluates them."""

    kind: str
    span: M.Span
    call: S.ECall | None
    scope: Inst


@dataclass
class Instances:
    """The instance tree of a circuit and its neurons (the synergy step adds its parts)."""

    circuit: str
    root: Inst
    sites: dict[str, Site] = field(default_factory=dict)  # neuron path -> site, in source order
    max_neurons: int = field(default_factory=max_neurons)

    def add_neuron(self, tables: Tables, path: str, kind: str, span: M.Span, call: S.ECall | None,
                   scope: Inst) -> None:
        if len(self.sites) >= self.max_neurons:
            tables.err("E054", f"circuit {self.circuit} has more than {self.max_neurons:,} neurons", span,
                       "a larger circuit needs NPGDSL_MAX_NEURONS set higher (and the memory for it)")
            raise TooBig
        self.sites[path] = Site(kind, span, call, scope)

    def walk(self, inst: Inst | None = None) -> Iterator[Inst]:
        """Every instance, parents before children, in source order."""
        inst = self.root if inst is None else inst
        yield inst
        for entry in inst.children.values():
            if entry[0] == "module":
                yield from self.walk(entry[1])

    def at(self, path: str) -> Inst | None:
        cur = self.root
        if not path:
            return cur
        for p in path.split("."):
            e = cur.children.get(p)
            if e is None or e[0] != "module":
                return None
            cur = e[1]
        return cur


def instances(prog: Program, circuit: str, tables: Tables) -> Instances:
    """The instance tree of ``circuit`` (raises TooBig past a size limit, its diagnostic made)."""
    decl = prog.modules[circuit]
    tree = Instances(circuit, Inst("", decl, None, None, None))
    _Builder(prog, tables, tree).structure(tree.root, [decl.name])
    for inst in list(tree.walk()):
        for st in inst.module.body:
            if isinstance(st, S.MInstance) and len(st.target.parts) > 1:
                _fill(prog, tables, tree, inst, st)
    return tree


def check_slots(tree: Instances, tables: Tables) -> None:
    """E033 for every slot that no enclosing module filled."""
    for inst in tree.walk():
        for n, e in inst.children.items():
            if e[0] == "slot":
                tables.err("E033", f"slot '{n}' of {inst.module.name} is never defined in "
                           f"{inst.path or tree.circuit}", e[1],
                           f"define it in the module that uses {inst.path or 'it'}: "
                           f"`{inst.path.split('.', 1)[-1] if '.' in inst.path else inst.path}.{n} = Kind(...)`")


def callee(prog: Program, tables: Tables, call: S.ECall) -> str | None:
    """What an instance statement instances: "kind", "module", or None after a diagnostic."""
    if call.fn in prog.kinds:
        return "kind"
    if call.fn in prog.modules and not prog.modules[call.fn].is_circuit:
        return "module"
    if call.fn in prog.modules:
        tables.err("E035", f"'{call.fn}' is a circuit; circuits cannot be instanced, modules can", call.fn_span,
                   f"write `module {call.fn} {{ ... }}` to make it a template")
        return None
    if call.fn in SIGNAL_QUANTITIES or call.fn in BUILTIN_FUNCS:
        tables.err("E035", f"'{call.fn}(...)' is not a kind or module; an instance needs a kind or module",
                   call.fn_span)
        return None
    cands = list(prog.kinds) + [m for m, d in prog.modules.items() if not d.is_circuit]
    tables.err("E011", f"unknown kind or module '{call.fn}'", call.fn_span, did_you_mean(call.fn, cands))
    return None


class _Builder:
    def __init__(self, prog: Program, tables: Tables, tree: Instances):
        self.prog = prog
        self.tables = tables
        self.tree = tree

    def declare(self, inst: Inst, name: str, entry: tuple, span: M.Span) -> bool:
        if name in inst.children or name in {p.name for p in inst.module.params}:
            prev = inst.children.get(name)
            notes = ()
            if prev is not None:
                pspan = prev[-1] if prev[0] != "module" else prev[1].call.span
                notes = (("first defined here", pspan),)
            self.tables.err("E020", f"'{name}' is defined twice in {inst.module.name}", span, notes=notes)
            return False
        inst.children[name] = entry
        return True

    def structure(self, inst: Inst, stack: list[str]) -> None:
        prog, tables, tree = self.prog, self.tables, self.tree
        for st in inst.module.body:
            if isinstance(st, S.MInstance) and len(st.target.parts) == 1:
                name = st.target.parts[0]
                what = callee(prog, tables, st.call)
                if what is None:
                    inst.failed.add(name)
                if what == "kind":
                    if self.declare(inst, name, ("neuron", st.call.fn, st.call, inst, st.target.span), st.target.span):
                        tree.add_neuron(tables, inst.sub(name), st.call.fn, st.target.span, st.call, inst)
                elif what == "module":
                    if len(stack) > MAX_MODULE_DEPTH:
                        tables.err("E053", f"modules nested more than {MAX_MODULE_DEPTH} levels deep "
                                   f"({' -> '.join(stack[:3])} -> ... -> {st.call.fn})", st.call.fn_span,
                                   "flatten the hierarchy: a module may hold several instances side by side")
                        raise TooBig
                    if st.call.fn in stack:
                        chain = " -> ".join(stack + [st.call.fn])
                        tables.err("E050", f"recursive template: {chain}", st.call.fn_span,
                                   "a module cannot contain itself, directly or through another module")
                        continue
                    child = Inst(inst.sub(name), prog.modules[st.call.fn], inst, st.call, inst)
                    if self.declare(inst, name, ("module", child), st.target.span):
                        self.structure(child, stack + [st.call.fn])
            elif isinstance(st, S.MFamily):
                what = callee(prog, tables, st.call)
                if what is None:
                    inst.failed.add(st.name)
                if what == "module":
                    tables.err("E035", f"a family [..] instances a kind; '{st.call.fn}' is a module", st.call.fn_span)
                    continue
                if what != "kind":
                    continue
                members = []
                seen = set()
                for m, sp in st.members:
                    if m in seen:
                        tables.err("E020", f"'{m}' appears twice in family {st.name}", sp)
                        continue
                    seen.add(m)
                    members.append(m)
                if self.declare(inst, st.name, ("family", st.call.fn, tuple(members), st.call, st.span), st.span):
                    for m in members:
                        tree.add_neuron(tables, f"{inst.sub(st.name)}.{m}", st.call.fn, st.span, st.call, inst)
            elif isinstance(st, S.MSlot):
                for n, sp in st.names:
                    self.declare(inst, n, ("slot", sp), sp)


def _fill(prog: Program, tables: Tables, tree: Instances, inst: Inst, st: S.MInstance) -> None:
    """``a.b.slot = Kind(...)``: a slot of an instance inside ``inst`` made a neuron."""
    parts = st.target.parts
    cur = inst
    for i, p in enumerate(parts[:-1]):
        entry = cur.children.get(p)
        if entry is None or entry[0] != "module":
            what = "no member" if entry is None else f"'{p}' is not a module instance"
            tables.err("E012", f"{'.'.join(parts[:i + 1])}: {what} of {cur.module.name}" if entry is None else
                       f"{'.'.join(parts[:i + 1])}: {what}", st.target.span,
                       did_you_mean(p, cur.children) if entry is None else None)
            return
        cur = entry[1]
    last = parts[-1]
    entry = cur.children.get(last)
    if entry is None:
        slots = [n for n, e in cur.children.items() if e[0] == "slot"]
        tables.err("E012", f"{st.target.text}: {cur.module.name} has no slot '{last}'", st.target.span,
                   did_you_mean(last, slots))
        return
    if entry[0] != "slot":
        if entry[0] == "filled":
            tables.err("E020", f"slot {st.target.text} is defined twice", st.target.span,
                       notes=(("first defined here", entry[2]),))
        else:
            tables.err("E034", f"{st.target.text} is not a slot; only slots declared with `slot` can be "
                       f"defined from outside their module", st.target.span)
        return
    if callee(prog, tables, st.call) != "kind":
        return
    cur.children[last] = ("filled", st.call.fn, st.target.span)
    tree.add_neuron(tables, cur.sub(last), st.call.fn, st.target.span, st.call, inst)
