"""Where things are in circuit sources: the lookups behind ``npgc lsp``.

The front end turns sources into a checked model; an editor asks other
questions of the same sources: *what is the name under the cursor, where is
it defined, what can be written here, what does this file declare*. This
module answers them from the front end's own passes (the syntax trees of
``parse`` and the global tables of ``resolve``, as :func:`npgdsl.frontend.check_files`
returns them in ``CheckResult.stages``), without elaborating anything again.

It has no editor protocol in it (that is :mod:`npgdsl.lsp.server`): every
position here is the front end's 1-based line and column (a
:class:`~npgdsl.model.Span`). It imports only the language side.

* :class:`Index` -- one analysed document and its imports;
  ``Index.at(line, col)`` is the :class:`Occurrence` under a position,
  ``Index.hover(...)`` its description (Markdown), ``Index.definition(...)``
  the :class:`Def` it names, ``Index.outline()`` the declarations of the
  document, ``Index.completions(...)`` what may be written at a position.
"""
from __future__ import annotations

import os
import re
from dataclasses import dataclass
from typing import Any

from .. import syntax as S
from ..frontend import FOOT_QUANTITIES, SIGNAL_QUANTITIES, CheckResult
from ..lang.builtins import BUILTINS as BUILTIN_FUNCS
from ..lang.builtins import CONSTANTS as BUILTIN_CONSTS
from ..lang.passes.parse import resolve_import
from ..model import Dim, Span
from ..units import DIMENSIONS, UNITS, describe_dim, format_dim, parse_unit

# What each signal quantity measures (the table "Legs: muscles, feet and
# signals" of docs/language.md; the dimensions are the front end's).
SIGNAL_MEANINGS: dict[str, str] = {
    "length": "x_M: the muscle's length / its natural length",
    "velocity": "v_M: the muscle's lengthening speed, in natural lengths per second (lengthening > 0)",
    "force": "f_M: the muscle's force",
    "contact": "1 while the foot touches the ground, else 0",
    "grf": "the foot's vertical ground reaction force (a direct leg-loading signal; not in the paper)",
    "trunk": "a body-level signal of the trunk: trunk(roll), trunk(pitch) (rad), trunk(roll_rate), "
             "trunk(pitch_rate) (1/s), trunk(forward_velocity), trunk(lateral_velocity), "
             "trunk(vertical_velocity) (m/s, + = forward, to the left, up); not in the paper",
}

INPUT_MODES: dict[str, str] = {
    "all": "sums u·w of its synapses",
    "excitatory": "sums u·w over the synapses of positive weight",
    "inhibitory": "sums u·|w| over the synapses of negative weight",
}

FUNCTION_DOCS: dict[str, str] = {b.name: b.doc for b in BUILTIN_FUNCS.values()}  # from the one registry

KEYWORDS = ("import", "param", "kind", "module", "circuit", "parts", "input", "state", "output", "clamp",
            "when", "signal", "dim", "slot", "muscles", "feet", "phase", "gate", "moss", "drive", "motors",
            "init", "set", "synergy", "in", "from", "to", "onset", "end", "feedforward", "feedback", "and",
            "or", "not", "excitatory", "inhibitory", "record")


# ----------------------------------------------------------------------------
# Definitions and occurrences
# ----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Def:
    """A declared thing: what it is, its name, where its name is written."""

    what: str  # kind module circuit param parts kind_param input state module_param local_param
    #            neuron instance family member slot muscle foot synergy file
    name: str
    span: Span  # the name (or, for a file, line 1)
    node: Any = None  # the syntax node that declares it
    owner: Any = None  # the KindDecl / ModuleDecl it belongs to (None: a file's item)
    path: str = ""  # the file it is written in
    callee: str | None = None  # neuron/instance/family: the kind or module it instances


@dataclass(frozen=True, eq=False)
class Occurrence:
    """A token of the document: what it is and, when it names a declaration, which."""

    span: Span
    what: str  # def ref unit signal function constant dimension import keyword
    target: Def | None = None
    text: str = ""  # the token (a unit, a function, a signal quantity ...)
    extra: Any = None  # signal: the subject's Def (muscle or foot) or name


def _size(span: Span) -> tuple[int, int]:
    return ((span.end_line or span.line) - span.line, (span.end_col or span.col + 1) - span.col)


class _Text:
    """A file's text with (line, col) <-> offset conversions (1-based, as lark)."""

    def __init__(self, text: str):
        self.text = text
        self.starts = [0]
        for m in re.finditer(r"\n", text):
            self.starts.append(m.end())

    def offset(self, line: int, col: int) -> int:
        if line - 1 >= len(self.starts):
            return len(self.text)
        return min(self.starts[line - 1] + col - 1, len(self.text))

    def pos(self, offset: int) -> tuple[int, int]:
        import bisect

        i = bisect.bisect_right(self.starts, offset) - 1
        return i + 1, offset - self.starts[i] + 1

    def slice(self, span: Span) -> str:
        a = self.offset(span.line, span.col)
        b = self.offset(span.end_line or span.line, span.end_col or span.col)
        return self.text[a:b]

    def name_span(self, path: str, offset: int, name: str) -> Span | None:
        """The span of ``name`` at or after ``offset``, skipping blanks, '.', and comments."""
        i = offset
        t = self.text
        while i < len(t):
            if t[i] in " \t\r\n.":
                i += 1
            elif t[i] == "#":
                j = t.find("\n", i)
                i = len(t) if j < 0 else j
            else:
                break
        if t.startswith(name, i):
            ln, c = self.pos(i)
            ln2, c2 = self.pos(i + len(name))
            return Span(path=path, line=ln, col=c, end_line=ln2, end_col=c2)
        return None

    def extent(self, line: int) -> tuple[int, int, int, int]:
        """(line, col, end_line, end_col) of the block item starting on ``line``: to its matching '}'."""
        t = self.text
        i = self.starts[line - 1] if line - 1 < len(self.starts) else len(t)
        depth = 0
        while i < len(t):
            ch = t[i]
            if ch == "#":
                j = t.find("\n", i)
                i = len(t) if j < 0 else j
                continue
            if ch == '"':
                j = t.find('"', i + 1)
                i = len(t) if j < 0 else j + 1
                continue
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
                if depth == 0:
                    i += 1
                    break
            i += 1
        ln, c = self.pos(i)
        return line, 1, ln, c


# ----------------------------------------------------------------------------
# The index
# ----------------------------------------------------------------------------


def _kind_entries(kind: S.KindDecl):
    """A kind's names (what, name, span, node, callee): its parameters, inputs and states."""
    for what, decls in (("kind_param", kind.params), ("input", kind.inputs), ("state", kind.states)):
        for x in decls:
            yield what, x.name, x.span, x, None


class Index:
    """One analysed document (``path``) with the files it imports."""

    def __init__(self, path: str, result: CheckResult):
        self.path = path
        self.result = result
        parsed = result.stages.get("parse")
        self.files: dict[str, S.SourceFileTree] = {f.path: f for f in (parsed.files if parsed else ())}
        self.texts: dict[str, _Text] = {p: _Text(f.text) for p, f in self.files.items()}
        self.root: S.SourceFileTree | None = self._find_root(path)
        self.kinds: dict[str, Def] = {}
        self.modules: dict[str, Def] = {}
        self.params: dict[str, Def] = {}
        self.parts: dict[str, Def] = {}
        for f in self.files.values():
            for item in f.items:
                d = self._item_def(item, f.path)
                if d is None:
                    continue
                table = {"kind": self.kinds, "module": self.modules, "circuit": self.modules,
                         "param": self.params, "parts": self.parts}[d.what]
                table.setdefault(d.name, d)
        self._scopes: dict[int, dict[str, Def]] = {}
        self.occurrences: list[Occurrence] = []
        self.items: list[tuple[Any, tuple[int, int, int, int]]] = []  # root items with their extents
        if self.root is not None:
            self._index_root()

    # -- tables ---------------------------------------------------------------
    def _find_root(self, path: str) -> S.SourceFileTree | None:
        if path in self.files:
            return self.files[path]
        real = os.path.realpath(path)
        for p, f in self.files.items():
            if os.path.realpath(p) == real:
                return f
        return None

    @staticmethod
    def _item_def(item, path: str) -> Def | None:
        if isinstance(item, S.KindDecl):
            return Def("kind", item.name, item.span, item, None, path)
        if isinstance(item, S.ModuleDecl):
            return Def("circuit" if item.is_circuit else "module", item.name, item.span, item, None, path)
        if isinstance(item, S.ParamDecl):
            return Def("param", item.name, item.span, item, None, path)
        if isinstance(item, S.PartsDecl):
            return Def("parts", item.name, item.span, item, None, path)
        return None

    def callable(self, name: str) -> Def | None:
        return self.kinds.get(name) or self.modules.get(name)

    @staticmethod
    def _names(owner, path: str, entries) -> dict[str, Def]:
        """A scope of ``owner``: a Def of each (what, name, span, node, callee) of ``entries``; the
        first of a name wins."""
        names: dict[str, Def] = {}
        for what, name, span, node, callee in entries:
            names.setdefault(name, Def(what, name, span, node, owner, path, callee))
        return names

    def _scope(self, decl, path: str, entries) -> dict[str, Def]:
        """The scope of a kind or module (``entries(decl)``), built once for every lookup in it."""
        key = id(decl)
        if key not in self._scopes:
            self._scopes[key] = self._names(decl, path, entries(decl))
        return self._scopes[key]

    def kind_scope(self, kind: S.KindDecl, path: str) -> dict[str, Def]:
        return self._scope(kind, path, _kind_entries)

    def module_scope(self, mod: S.ModuleDecl, path: str) -> dict[str, Def]:
        return self._scope(mod, path, self._module_entries)

    def _module_entries(self, mod: S.ModuleDecl):
        for p in mod.params:
            yield "module_param", p.name, p.span, p, None
        for st in mod.body:
            if isinstance(st, S.MInstance) and len(st.target.parts) == 1:
                callee = self.callable(st.call.fn)
                what = "instance" if callee is not None and callee.what in ("module", "circuit") else "neuron"
                yield what, st.target.parts[0], st.target.span, st, st.call.fn
            elif isinstance(st, S.MFamily):
                yield "family", st.name, st.span, st, st.call.fn
            elif isinstance(st, S.MSlot):
                for n, sp in st.names:
                    yield "slot", n, sp, st, None
            elif isinstance(st, S.MParamDecl):
                yield "local_param", st.name, st.span, st, None
            elif isinstance(st, S.MSynergy):
                yield "synergy", st.name, st.span, st, None

    def legs_names(self, mod: S.ModuleDecl, path: str, what: str) -> dict[str, Def]:
        one = "muscle" if what == "muscles" else "foot"
        return self._names(mod, path, ((one, n, sp, st, None) for st in mod.body
                                       if isinstance(st, S.MNames) and st.what == what for n, sp in st.names))

    def _leg_subject(self, mod: S.ModuleDecl | None, path: str, name: str, foot: bool) -> Def | None:
        """A muscle (or foot) named in a signal: the module's own, else a leg module that declares it."""
        what = "feet" if foot else "muscles"
        if mod is not None:
            own = self.legs_names(mod, path, what)
            if name in own:
                return own[name]
        for d in self.modules.values():
            found = self.legs_names(d.node, d.path, what)
            if name in found:
                return found[name]
        return None

    def members(self, d: Def | None) -> dict[str, Def]:
        """The names reachable with a '.' after ``d`` (as the elaborator's lookup: a module instance's
        neurons, instances, families and slots; a family's members; a neuron's inputs and states)."""
        if d is None:
            return {}
        mod = None
        if d.what in ("instance", "neuron") and d.callee:
            callee = self.callable(d.callee)
            if callee is None:
                return {}
            if callee.what == "kind":
                return {n: x for n, x in self.kind_scope(callee.node, callee.path).items()
                        if x.what in ("input", "state")}
            mod = callee
        elif d.what == "module_param" and isinstance(d.node.type, S.DName):
            mod = self.modules.get(d.node.type.name)
        elif d.what == "family":
            st: S.MFamily = d.node
            return {n: Def("neuron", n, sp, st, d.owner, d.path, st.call.fn) for n, sp in st.members}
        if mod is None:
            return {}
        return {n: x for n, x in self.module_scope(mod.node, mod.path).items()
                if x.what in ("neuron", "instance", "family", "slot")}

    def resolve_path(self, parts: tuple[str, ...], scope: dict[str, Def]) -> list[Def | None]:
        out: list[Def | None] = []
        cur: Def | None = scope.get(parts[0]) or self.params.get(parts[0])
        out.append(cur)
        for p in parts[1:]:
            cur = self.members(cur).get(p) if cur is not None else None
            out.append(cur)
        return out

    # -- walking the root file ------------------------------------------------
    def _add(self, span: Span | None, what: str, target: Def | None = None, text: str = "", extra=None):
        if span is not None:
            self.occurrences.append(Occurrence(span, what, target, text, extra))

    def _index_root(self):
        f = self.root
        assert f is not None
        txt = self.texts[f.path]
        for item in f.items:
            line = item.span.line
            if isinstance(item, (S.KindDecl, S.ModuleDecl, S.PartsDecl)):
                # the item starts at its keyword, which is on the name's line
                self.items.append((item, txt.extent(line)))
            else:
                self.items.append((item, (item.span.line, 1, item.span.end_line or item.span.line,
                                          item.span.end_col or item.span.col)))
            if isinstance(item, S.ImportDecl):
                found = resolve_import(item.target, f.path)
                target = Def("file", found, Span(path=found, line=1, col=1), None, None, found) if found else None
                self._add(item.span, "import", target, item.target)
            elif isinstance(item, S.ParamDecl):
                self._add(item.span, "def", self.params.get(item.name) or self._item_def(item, f.path))
                self._dim(item.dim, {}, f.path)
                self._expr(item.value, {}, None, f.path)
            elif isinstance(item, S.KindDecl):
                self._add(item.span, "def", self._item_def(item, f.path))
                self._kind(item, f.path)
            elif isinstance(item, S.ModuleDecl):
                self._add(item.span, "def", self._item_def(item, f.path))
                self._module(item, f.path)
            elif isinstance(item, S.PartsDecl):
                self._add(item.span, "def", self._item_def(item, f.path))
                for role, kind, sp in item.roles:
                    self._add(sp, "keyword", None, role)
                    ksp = txt.name_span(f.path, txt.offset(sp.end_line or sp.line, sp.end_col or sp.col), kind)
                    self._add(ksp, "ref", self.kinds.get(kind), kind)

    def _params(self, params, scope: dict, mod: S.ModuleDecl | None, path: str):
        """A kind's or module's parameter list: each a definition, its type and its default."""
        for p in params:
            self._add(p.span, "def", scope.get(p.name))
            self._dim(p.type, scope, path)
            if p.default is not None:
                self._expr(p.default, scope, mod, path)

    def _kind(self, k: S.KindDecl, path: str):
        scope = self.kind_scope(k, path)
        self._params(k.params, scope, None, path)
        for i in k.inputs:
            self._add(i.span, "def", scope.get(i.name))
        for s in k.states:
            self._add(s.span, "def", scope.get(s.name))
            self._dim(s.dim, scope, path)
            self._expr(s.init, scope, None, path)
        for o in k.odes:
            self._add(o.span, "ref", scope.get(o.state), o.state)
            self._expr(o.rhs, scope, None, path)
        for c in k.clamps:
            self._add(c.span, "ref", scope.get(c.state), c.state)
            self._expr(c.bound, scope, None, path)
        for w in k.whens:
            self._expr(w.cond, scope, None, path)
            for a in w.assigns:
                self._add(a.span, "ref", scope.get(a.name), a.name)
                self._expr(a.value, scope, None, path)
        for o in k.outputs:
            self._expr(o.expr, scope, None, path)

    def _module(self, m: S.ModuleDecl, path: str):
        scope = self.module_scope(m, path)
        self._params(m.params, scope, m, path)
        for st in m.body:
            if isinstance(st, S.MInstance):
                if len(st.target.parts) == 1:
                    self._add(st.target.span, "def", scope.get(st.target.parts[0]))
                else:
                    self._path(st.target, scope, path)
                self._call(st.call, scope, m, path)
            elif isinstance(st, S.MFamily):
                self._add(st.span, "def", scope.get(st.name))
                members = self.members(scope.get(st.name))
                for n, sp in st.members:
                    self._add(sp, "def", members.get(n))
                self._call(st.call, scope, m, path)
            elif isinstance(st, S.MSlot):
                for n, sp in st.names:
                    self._add(sp, "def", scope.get(n))
            elif isinstance(st, S.MSynapse):
                self._path(st.pre, scope, path)
                self._path(st.post, scope, path)
                self._expr(st.weight, scope, m, path)
            elif isinstance(st, S.MParamDecl):
                self._add(st.span, "def", scope.get(st.name))
                self._dim(st.dim, scope, path)
                self._expr(st.value, scope, m, path)
            elif isinstance(st, S.MNames):
                own = self.legs_names(m, path, st.what)
                for n, sp in st.names:
                    self._add(sp, "def", own.get(n))
            elif isinstance(st, S.MRole):
                self._path(st.target, scope, path)
            elif isinstance(st, S.MMoss):
                self._add(st.parts_span, "ref", self.parts.get(st.parts), st.parts)
                self._path(st.drive, scope, path)
                self._add(st.motors_span, "ref", scope.get(st.motors), st.motors)
                self._expr(st.gate, scope, m, path)
            elif isinstance(st, S.MInit):
                self._path(st.target, scope, path)
                self._expr(st.value, scope, m, path)
            elif isinstance(st, S.MSetFile):
                target = os.path.join(os.path.dirname(path), st.target)
                d = Def("file", target, Span(path=target, line=1, col=1), None, None, target) \
                    if os.path.isfile(target) else None
                self._add(st.span, "import", d, st.target)
            elif isinstance(st, S.MSynergy):
                self._synergy(st, scope, m, path)

    def _synergy(self, st: S.MSynergy, scope, m, path):
        self._add(st.span, "def", scope.get(st.name))
        self._path(st.module, scope, path)
        if st.drive is not None:
            self._path(st.drive, scope, path)
        for edge in (st.start, st.end):
            if edge.offset is not None:
                self._expr(edge.offset, scope, m, path)
            if edge.event is not None:
                self._path(edge.event, scope, path)
        for ff in st.feedforward:
            self._add(ff.span, "ref", self._leg_subject(m, path, ff.muscle, False), ff.muscle)
            self._expr(ff.weight, scope, m, path)
        sensory = None
        moss = next((s for s in m.body if isinstance(s, S.MMoss)), None)
        if moss is not None and moss.parts in self.parts:
            for role, kind, _sp in self.parts[moss.parts].node.roles:
                if role == "sensory":
                    sensory = self.kinds.get(kind)
        for fb in st.feedback:
            for a in fb.kwargs:
                if a.name is not None:
                    self._kwarg_name(a, sensory, path)
                self._expr(a.value, scope, m, path)
            for row in fb.rows:
                for c in row.cells:
                    self._expr(c, scope, m, path)
                self._add(row.muscle_span, "ref", self._leg_subject(m, path, row.muscle, False), row.muscle)
                self._expr(row.weight, scope, m, path)

    def _kwarg_name(self, a: S.EArg, callee: Def | None, path: str):
        sp = Span(path=path, line=a.span.line, col=a.span.col, end_line=a.span.line,
                  end_col=a.span.col + len(a.name))
        target = None
        if callee is not None:
            if callee.what == "kind":
                target = self.kind_scope(callee.node, callee.path).get(a.name)
                target = target if target is not None and target.what == "kind_param" else None
            else:
                target = self.module_scope(callee.node, callee.path).get(a.name)
                target = target if target is not None and target.what == "module_param" else None
        self._add(sp, "ref", target, a.name)

    def _call(self, c: S.ECall, scope, mod, path):
        callee = self.callable(c.fn)
        self._add(c.fn_span, "ref", callee, c.fn)
        for a in c.args:
            if a.name is not None:
                self._kwarg_name(a, callee, path)
            self._expr(a.value, scope, mod, path)

    def _path(self, p: S.EPath, scope: dict[str, Def], path: str):
        txt = self.texts[path]
        defs = self.resolve_path(p.parts, scope)
        off = txt.offset(p.span.line, p.span.col)
        for part, d in zip(p.parts, defs):
            sp = txt.name_span(path, off, part)
            if sp is None:
                break
            if d is None and len(p.parts) == 1 and part in BUILTIN_CONSTS:
                self._add(sp, "constant", None, part)
            else:
                self._add(sp, "ref", d, part)
            off = txt.offset(sp.end_line or sp.line, sp.end_col or sp.col)

    def _expr(self, e, scope: dict[str, Def], mod: S.ModuleDecl | None, path: str):
        if isinstance(e, S.ENum):
            if e.unit:
                self._add(e.span, "unit", None, e.unit.strip(), e)
        elif isinstance(e, S.EPath):
            self._path(e, scope, path)
        elif isinstance(e, S.ECall):
            if e.fn == "trunk" and len(e.args) == 1 and isinstance(e.args[0].value, S.EPath):
                # a body-level signal: its subject (roll, pitch, ...) is a word of the language
                self._add(e.args[0].value.span, "keyword", None, e.args[0].value.text)
                self._add(e.span, "signal", None, e.fn, (e.args[0].value.text, None, mod))
                return
            if mod is not None and e.fn in SIGNAL_QUANTITIES:
                subject = None
                if len(e.args) == 1 and isinstance(e.args[0].value, S.EPath) and len(e.args[0].value.parts) == 1:
                    arg = e.args[0].value
                    subject = self._leg_subject(mod, path, arg.parts[0], e.fn in FOOT_QUANTITIES)
                    self._add(arg.span, "ref", subject, arg.parts[0])
                    self._add(e.span, "signal", None, e.fn, (arg.parts[0], subject, mod))
                    return
                self._add(e.span, "signal", None, e.fn, (None, None, mod))
            elif e.fn in BUILTIN_FUNCS:
                self._add(e.fn_span, "function", None, e.fn)
            else:
                self._call(e, scope, mod, path)
                return
            for a in e.args:
                self._expr(a.value, scope, mod, path)
        elif isinstance(e, S.EDeriv):
            self._add(e.span, "ref", scope.get(e.name), e.name)
        elif isinstance(e, S.EUnary):
            self._expr(e.arg, scope, mod, path)
        elif isinstance(e, S.EBinary):
            self._expr(e.left, scope, mod, path)
            self._expr(e.right, scope, mod, path)

    def _dim(self, d, scope: dict[str, Def], path: str):
        if d is None:
            return
        if isinstance(d, S.DName):
            if d.name in DIMENSIONS:
                self._add(d.span, "dimension", None, d.name)
            elif d.name in self.modules:
                self._add(d.span, "ref", self.modules[d.name], d.name)
            elif d.name in UNITS:
                self._add(d.span, "unit", None, d.name)
            elif d.name == "neuron":
                self._add(d.span, "keyword", None, d.name)
        elif isinstance(d, S.DOf):
            self._add(d.span, "ref", scope.get(d.name), d.name)
        elif isinstance(d, S.DBin):
            self._dim(d.left, scope, path)
            self._dim(d.right, scope, path)
        elif isinstance(d, S.DPow):
            self._dim(d.base, scope, path)
        elif isinstance(d, S.DSignal):
            self._dim(d.dim, scope, path)

    # -- queries --------------------------------------------------------------
    def at(self, line: int, col: int) -> Occurrence | None:
        """The smallest occurrence whose span holds (line, col) (the character at col, or just after it)."""
        best = None
        for o in self.occurrences:
            sp = o.span
            end_line = sp.end_line or sp.line
            end_col = sp.end_col or sp.col + 1
            if (line, col) < (sp.line, sp.col) or (line, col) > (end_line, end_col):
                continue
            if best is None or _size(sp) < _size(best.span):
                best = o
        return best

    def definition(self, line: int, col: int) -> Def | None:
        o = self.at(line, col)
        return o.target if o is not None else None

    # -- hover ----------------------------------------------------------------
    def hover(self, line: int, col: int) -> tuple[str, Span] | None:
        o = self.at(line, col)
        if o is None:
            return None
        text = self.describe(o)
        return (text, o.span) if text else None

    def source_of(self, d: Def) -> str:
        """The declaring text of ``d`` (a whole kind or module, or one statement)."""
        txt = self.texts.get(d.path)
        if txt is None:
            return ""
        if d.what in ("kind", "module", "circuit", "parts"):
            l0, c0, l1, c1 = txt.extent(d.span.line)
            return txt.slice(Span(path=d.path, line=l0, col=c0, end_line=l1, end_col=c1)).rstrip()
        return txt.text.splitlines()[d.span.line - 1].strip() if d.span.line - 1 < len(txt.starts) else ""

    def _where(self, d: Def) -> str:
        return f"{d.path}:{d.span.line}"

    def describe(self, o: Occurrence) -> str:
        if o.what == "unit":
            text = _describe_unit(o.text)
            if isinstance(o.extra, S.ENum) and o.extra.scale_dim is not None:
                txt = self.texts.get(o.span.path)
                written = " ".join(txt.slice(o.span).split()) if txt is not None else o.text
                m, kg, s_ = o.extra.scale_dim
                text += f"\n\n`{written}` = {_format_value(o.extra.value, Dim(m=m, kg=kg, s=s_))[len('value: '):]}"
            return text
        if o.what == "dimension":
            dim = DIMENSIONS[o.text]
            return f"**dimension** `{o.text}`: {describe_dim(dim)}"
        if o.what == "function":
            return f"**built-in function** `{FUNCTION_DOCS.get(o.text, o.text)}`"
        if o.what == "constant":
            return f"**constant** `{o.text}` = {BUILTIN_CONSTS[o.text]}"
        if o.what == "signal":
            return self._describe_signal(o)
        if o.what == "import":
            if o.target is None:
                return f"`{o.text}`: not found"
            return f"**file** `{o.target.path}`"
        if o.what == "keyword":
            return ""
        if o.target is None:
            return ""
        return self.describe_def(o.target)

    def describe_def(self, d: Def) -> str:
        code = "```circuit\n{}\n```"
        n = d.node
        if d.what == "kind":
            k: S.KindDecl = n
            out = [f"**kind** `{k.name}`({', '.join(_kparam_text(self, d, p) for p in k.params)})"]
            if k.doc:
                out.append(k.doc)
            out.append(code.format(self.source_of(d)))
            integ = self._integration(k.name)
            if integ:
                out.append(integ)
            out.append(f"defined in `{self._where(d)}`")
            return "\n\n".join(out)
        if d.what in ("module", "circuit"):
            m: S.ModuleDecl = n
            sig = f"({', '.join(self._mparam_text(d.path, p) for p in m.params)})" if m.params else ""
            out = [f"**{d.what}** `{m.name}{sig}`"]
            if m.doc:
                out.append(m.doc)
            scope = self.module_scope(m, d.path)
            neurons = [x.name for x in scope.values() if x.what == "neuron"]
            inst = [f"{x.name}: {x.callee}" for x in scope.values() if x.what == "instance"]
            if neurons:
                out.append("neurons: " + ", ".join(f"`{x}`" for x in neurons))
            if inst:
                out.append("instances: " + ", ".join(f"`{x}`" for x in inst))
            out.append(f"defined in `{self._where(d)}`")
            return "\n\n".join(out)
        if d.what == "parts":
            return "\n\n".join([f"**parts** `{d.name}`", code.format(self.source_of(d)),
                                f"defined in `{self._where(d)}`"])
        if d.what in ("param", "local_param"):
            return self._describe_param(d)
        if d.what == "kind_param":
            p: S.KParam = n
            i = [x.name for x in d.owner.params].index(p.name) + 1
            txt = _kparam_text(self, d, p)
            return f"**parameter** `{txt}` of kind `{d.owner.name}` (argument {i})"
        if d.what == "module_param":
            p2: S.MParam = n
            return f"**parameter** `{self._mparam_text(d.path, p2)}` of module `{d.owner.name}`"
        if d.what == "input":
            i2: S.SInput = n
            return f"**input** `{i2.name}: {i2.mode}` of kind `{d.owner.name}`: {INPUT_MODES.get(i2.mode, '')}"
        if d.what == "state":
            s: S.SState = n
            txt = self.texts[d.path]
            init = txt.slice(s.init.span)
            dim = f": {txt.slice(s.dim.span)}" if s.dim is not None else ""
            out = [f"**state** `{s.name}{dim} = {init}` of kind `{d.owner.name}`"]
            for o in d.owner.odes:
                if o.state == s.name:
                    out.append(code.format(txt.slice(Span(path=d.path, line=o.span.line, col=o.span.col,
                                                          end_line=o.rhs.span.end_line, end_col=o.rhs.span.end_col))))
            return "\n\n".join(out)
        if d.what in ("neuron", "instance", "family"):
            callee = self.callable(d.callee) if d.callee else None
            word = {"neuron": "neuron", "instance": "instance", "family": "family of neurons"}[d.what]
            out = [f"**{word}** `{d.name}` in `{d.owner.name}`", code.format(self._stmt_text(d))]
            if callee is not None:
                if callee.what == "kind":
                    out.append(f"kind `{callee.name}`({', '.join(_kparam_text(self, callee, p) for p in callee.node.params)})")
                else:
                    ps = ", ".join(self._mparam_text(callee.path, p) for p in callee.node.params)
                    out.append(f"module `{callee.name}`({ps})")
            return "\n\n".join(out)
        if d.what == "slot":
            return f"**slot** `{d.name}` of module `{d.owner.name}`: a neuron defined by whoever uses the module"
        if d.what in ("muscle", "foot"):
            qs = [q for q in SIGNAL_QUANTITIES if (q in FOOT_QUANTITIES) == (d.what == "foot")]
            return (f"**{d.what}** `{d.name}` of leg module `{d.owner.name}`\n\n"
                    f"signals: " + ", ".join(f"`{q}({d.name})`" for q in qs))
        if d.what == "synergy":
            return f"**synergy** `{d.name}` in `{d.owner.name}`\n\n" + code.format(self.source_of(d))
        if d.what == "file":
            return f"**file** `{d.path}`"
        return ""

    def _stmt_text(self, d: Def) -> str:
        txt = self.texts[d.path]
        st = d.node
        start = st.span if isinstance(st, S.MInstance) else d.span
        if isinstance(st, S.MFamily):
            start = st.span
        end = st.call.span
        return " ".join(txt.slice(Span(path=d.path, line=start.line, col=start.col,
                                       end_line=end.end_line, end_col=end.end_col)).split())

    def _mparam_text(self, path: str, p: S.MParam) -> str:
        txt = self.texts[path]
        out = p.name
        if p.type is not None:
            out += ": " + txt.slice(p.type.span)
        if p.default is not None:
            out += " = " + txt.slice(p.default.span)
        return out

    def _integration(self, kind: str) -> str:
        prog = self.result.stages.get("resolve")
        k = prog.kinds.get(kind) if prog is not None else None
        if k is None or not k.odes:
            return ""
        rows = []
        for o in k.odes:
            how = "exponential Euler (affine)" if o.affine is not None else "forward Euler"
            rows.append(f"`{o.state}`: {how}")
        return "integration: " + ", ".join(rows)

    def _describe_param(self, d: Def) -> str:
        p = d.node
        txt = self.texts[d.path]
        written = txt.slice(p.value.span)
        dim_txt = f": {txt.slice(p.dim.span)}" if p.dim is not None else ""
        head = "**param**" if d.what == "param" else f"**param** (of each `{d.owner.name}` instance)"
        out = [f"{head} `{p.name}{dim_txt} = {written}`"]
        value = self._param_value(d)
        if value is not None:
            out.append(value)
        if p.doc:
            out.append(p.doc)
        out.append(f"defined in `{self._where(d)}`")
        return "\n\n".join(out)

    def _param_value(self, d: Def) -> str | None:
        """The SI value and unit of a param: from the elaborated circuit's symbol, else from its literal."""
        if d.what == "param":
            for model in self.result.models:
                for sym in model.symbols:
                    if sym.origin == "param" and sym.name == d.name:
                        from ..lang.symbols import evaluate_symbols  # noqa: PLC0415 - language side

                        try:
                            return _format_value(evaluate_symbols(model)[d.name], sym.dim)
                        except Exception:  # noqa: BLE001 - a description only
                            break
        v = d.node.value
        if isinstance(v, S.ENum):
            if v.unit:
                _scale, dim = parse_unit(v.unit)
                return _format_value(v.value, dim)
            return _format_value(v.value, DIMENSIONS["dimensionless"])
        if isinstance(v, S.EUnary) and v.op == "neg" and isinstance(v.arg, S.ENum):
            dim = parse_unit(v.arg.unit)[1] if v.arg.unit else DIMENSIONS["dimensionless"]
            return _format_value(-v.arg.value, dim)
        return None

    def _describe_signal(self, o: Occurrence) -> str:
        q = o.text
        subject, sd, mod = o.extra
        dim = SIGNAL_QUANTITIES[q]
        what = "foot" if q in FOOT_QUANTITIES else "muscle"
        out = [f"**signal** `{q}({subject or '…'})`: {SIGNAL_MEANINGS.get(q, '')}",
               f"dimension: {format_dim(dim)} ({describe_dim(dim)})"]
        if subject:
            if sd is not None:
                out.append(f"{what} `{subject}` of leg module `{sd.owner.name}` (`{self._where(sd)}`); "
                           f"in the model `<leg>.{subject}.{q}`")
            else:
                out.append(f"no {what} `{subject}` is declared")
            names = sorted({s.name for net in (self.result.stages.get("elaborate") or {}).values()
                            for s in getattr(net, "signals", ()) if s.subject == subject and s.quantity == q})
            if names:
                out.append("signals of this circuit: " + ", ".join(f"`{n}`" for n in names))
        return "\n\n".join(out)

    # -- outline --------------------------------------------------------------
    def outline(self) -> list[dict]:
        """The declarations of the document: dicts with name, what, detail, range, selection, children."""
        out = []
        if self.root is None:
            return out
        path = self.root.path
        for item, ext in self.items:
            d = self._item_def(item, path)
            if d is None:
                continue
            children = []
            if isinstance(item, S.KindDecl):
                for x in self.kind_scope(item, path).values():
                    children.append(_sym(x, x.span, _detail(x)))
            elif isinstance(item, S.ModuleDecl):
                for x in self.module_scope(item, path).values():
                    rng = x.node.span if isinstance(x.node, S.MInstance) else x.span
                    if isinstance(x.node, S.MInstance):
                        rng = Span(path=path, line=x.node.span.line, col=x.node.span.col,
                                   end_line=x.node.call.span.end_line, end_col=x.node.call.span.end_col)
                    children.append(_sym(x, rng, _detail(x)))
                for what in ("muscles", "feet"):
                    for x in self.legs_names(item, path, what).values():
                        children.append(_sym(x, x.span, x.what))
            rng = Span(path=path, line=ext[0], col=ext[1], end_line=ext[2], end_col=ext[3])
            if isinstance(item, S.ParamDecl):
                rng = Span(path=path, line=item.span.line, col=1, end_line=item.value.span.end_line,
                           end_col=item.value.span.end_col)
            out.append(_sym(d, rng, _detail(d), children))
        return out

    # -- completion -----------------------------------------------------------
    def enclosing_in(self, text: str, line: int) -> Any | None:
        """The kind or module whose block holds ``line`` in ``text`` (the editor's text, perhaps not parsing)."""
        lines = text.splitlines()
        for k in range(min(line, len(lines)) - 1, -1, -1):
            m = re.match(r"\s*(kind|module|circuit)\s+([A-Za-z_]\w*)", lines[k])
            if not m:
                continue
            t = _Text("\n".join(lines[k:]))
            _l0, _c0, l1, _c1 = t.extent(1)
            if k + l1 < line:
                return None  # the block closed before the cursor
            d = self.kinds.get(m.group(2)) if m.group(1) == "kind" else self.modules.get(m.group(2))
            return d.node if d is not None else None
        return None

    def completions(self, line: int, col: int, text: str) -> list[tuple[str, str, str]]:
        """(label, what, detail) of what may be written at (line, col) of ``text`` (the editor's text)."""
        lines = text.splitlines()
        line_text = lines[line - 1] if 0 < line <= len(lines) else ""
        before = line_text[: max(0, col - 1)]
        if re.search(r'"[^"]*$', before):
            return []
        if re.search(r"#", before):
            return []
        # a unit after a number: `10 m|`, `1/|`, `0.2 N*s/|`
        if _UNIT_PREFIX.search(before):
            return [(u, "unit", _unit_detail(u)) for u in UNITS]
        item = self.enclosing_in(text, line)
        path = self.root.path if self.root is not None else self.path
        scope: dict[str, Def] = {}
        mod = None
        if isinstance(item, S.KindDecl):
            scope = self.kind_scope(item, path)
        elif isinstance(item, S.ModuleDecl):
            scope = self.module_scope(item, path)
            mod = item
        # members after a dotted prefix: `npg.extensor.|`
        m = re.search(r"([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)*)\.(\w*)$", before)
        if m:
            defs = self.resolve_path(tuple(m.group(1).split(".")), scope)
            members = self.members(defs[-1]) if defs and defs[-1] is not None else {}
            return [(n, x.what, _detail(x)) for n, x in members.items()]
        # a type after ':' in a parameter or state list
        if re.search(r"[(,]\s*[A-Za-z_]\w*\s*:\s*\w*$", before) or re.search(r"\bstate\b.*:\s*\w*$", before) \
                or re.search(r"^\s*param\s+\w+\s*:\s*\w*$", before):
            out = [(n, "dimension", describe_dim(dd)) for n, dd in DIMENSIONS.items()]
            out += [(u, "unit", _unit_detail(u)) for u in UNITS]
            if isinstance(item, S.ModuleDecl):
                out += [(n, x.what, _detail(x)) for n, x in self.modules.items() if x.what == "module"]
                out.append(("neuron", "keyword", "a neuron argument"))
            if isinstance(item, S.KindDecl):
                out += [("signal", "keyword", "a signal argument"), ("dim", "keyword", "dim(s): the dimension of signal s")]
            return out
        out: list[tuple[str, str, str]] = []
        for n, x in scope.items():
            out.append((n, x.what, _detail(x)))
        for n, x in self.params.items():
            if n not in scope:
                out.append((n, "param", _detail(x)))
        if isinstance(item, S.KindDecl) or item is None:
            out += [(f, "function", FUNCTION_DOCS.get(f, f)) for f in BUILTIN_FUNCS]
            out += [(c, "constant", str(v)) for c, v in BUILTIN_CONSTS.items()]
        if mod is not None or item is None:
            out += [(n, x.what, _detail(x)) for n, x in self.kinds.items()]
            out += [(n, x.what, _detail(x)) for n, x in self.modules.items() if x.what == "module"]
            out += [(q, "signal", f"{q}(M): {SIGNAL_MEANINGS[q]}") for q in SIGNAL_QUANTITIES]
            if mod is not None:
                for what in ("muscles", "feet"):
                    for n, x in self.legs_names(mod, path, what).items():
                        out.append((n, x.what, f"{x.what} of {mod.name}"))
            out += [(f, "function", FUNCTION_DOCS.get(f, f)) for f in BUILTIN_FUNCS]
        out += [(k, "keyword", "") for k in KEYWORDS]
        seen, uniq = set(), []
        for row in out:
            if row[0] not in seen:
                seen.add(row[0])
                uniq.append(row)
        return uniq


# ----------------------------------------------------------------------------
# small helpers
# ----------------------------------------------------------------------------


_UNIT_PREFIX = re.compile(r"(?<![A-Za-z_0-9.])[+-]?(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?[ \t]*"
                          r"(/?([A-Za-z]+(\^-?\d+)?[*/])*[A-Za-z]*)$")


def _kparam_text(index: Index, d: Def, p: S.KParam) -> str:
    txt = index.texts.get(d.path)
    out = p.name
    if txt is None:
        return out
    if isinstance(p.type, S.DSignal):
        out += ": signal" + (f"({txt.slice(p.type.dim.span)})" if p.type.dim is not None else "")
    elif p.type is not None:
        out += ": " + txt.slice(p.type.span)
    if p.default is not None:
        out += " = " + txt.slice(p.default.span)
    return out


def _format_value(value: float | None, dim) -> str | None:
    if value is None:
        return None
    unit = format_dim(dim)
    shown = f"{value:.6g}" + ("" if unit == "1" else f" {unit}")
    return f"value: {shown} ({describe_dim(dim)})"


def _unit_detail(u: str) -> str:
    scale, dim = UNITS[u]
    si = format_dim(dim)
    return f"{scale:g} {si}" if si != "1" else f"{scale:g}"


def _describe_unit(text: str) -> str:
    try:
        scale, dim = parse_unit(text.lstrip("0123456789.eE+- \t"))
    except (KeyError, ValueError):
        return f"`{text}`: not a unit"
    return f"**unit** `{text}` = {scale:g} {format_dim(dim)} ({describe_dim(dim)})"


def _detail(d: Def) -> str:
    if d.what in ("neuron", "instance", "family") and d.callee:
        return f"{d.what}: {d.callee}"
    if d.what == "input":
        return f"input ({d.node.mode})"
    return d.what.replace("_", " ")


def _sym(d: Def, rng: Span, detail: str, children=None) -> dict:
    sel = d.span
    # the range must hold the selection
    if (rng.line, rng.col) > (sel.line, sel.col) or \
            ((rng.end_line or rng.line), (rng.end_col or rng.col)) < ((sel.end_line or sel.line), (sel.end_col or sel.col)):
        rng = sel
    return {"name": d.name, "what": d.what, "detail": detail, "range": rng, "selection": sel,
            "children": children or []}

