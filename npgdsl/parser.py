"""The parser: source text -> :mod:`npgdsl.syntax` tree, with lark (LALR, contextual lexer)
on ``grammar/npgdsl.lark``; its tables come from the user cache (``parsecache``).

``npgdsl.syntax.parse`` is the entry point (it serves unchanged files from the tree
cache without importing this module). Syntax errors become :class:`Diagnostic` values
with the tokens the parser expected; the tree's depth and names are bounded before any
recursive pass sees it (E003, E005).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import lark
from lark import Lark, Token, Transformer, v_args

from .diagnostics import Diagnostic, did_you_mean
from .model import Span
from .resources import grammar_path
from .syntax import (MAX_NAME, MAX_SYNTAX_DEPTH, PARSER_OPTIONS, SODE, Bound, DBin, DName, DOf,
    DOne, DPow, DSignal, EArg, EBinary, ECall, EDeriv, ENum, EPath, EUnary, FBBlock, FBRow, FFItem,
    ImportDecl, KParam, KindDecl, MFamily, MInit, MInstance, MMoss, MNames, MParam, MParamDecl,
    MRecord, MRole, MSetFile, MSlot, MSynapse, MSynergy, ModuleDecl, Node, ParamDecl, PartsDecl,
    SAssign, SClamp, SInput, SOutput, SState, SWhen, SourceFileTree, SynEnd, SynStart)
from .units import parse_unit

# ----------------------------------------------------------------------------
# Parser
# ----------------------------------------------------------------------------




@lru_cache(maxsize=1)
def _parser() -> Lark:
    from .parsecache import cached_parser  # the LALR tables are kept in the user cache

    return cached_parser(grammar_path().read_text(), **PARSER_OPTIONS)


def _comment_after(text_lines: list[str], line: int) -> str:
    """The ``# ...`` comment on a source line (used as a doc string)."""
    if 1 <= line <= len(text_lines):
        src = text_lines[line - 1]
        i = src.find("#")
        if i >= 0:
            return src[i + 1 :].strip()
    return ""


def _comments_before(text_lines: list[str], line: int) -> str:
    out = []
    i = line - 2
    while i >= 0 and text_lines[i].strip().startswith("#"):
        out.append(text_lines[i].strip().lstrip("#").strip())
        i -= 1
    return "\n".join(reversed(out))


class BadLiteral(ValueError):
    def __init__(self, message: str, span: Span, hint: str):
        super().__init__(message)
        self.span = span
        self.hint = hint


def _literal(number: str, scale: float, span: Span) -> float:
    """A number as written, in SI: refused when a 64-bit float cannot hold it (E004)."""
    if not number.isascii():
        bad = next(c for c in number if not c.isascii())
        raise BadLiteral(f"the number {number!r} is written with {bad!r}, which is not an ASCII digit", span,
                         lookalike(bad) or "write numbers with the digits 0-9")
    v = float(number) * scale
    shown = number if len(number) <= 40 else number[:20] + "..." + number[-8:]
    if not math.isfinite(v):
        raise BadLiteral(f"the number {shown} is too large (a 64-bit float holds at most about 1.8e308)", span,
                         "write `inf` for an unbounded value")
    if v == 0.0 and any(c in "123456789" for c in number.split("e")[0].split("E")[0]):
        raise BadLiteral(f"the number {shown} is too small: it would be 0 (the smallest is about 5e-324)", span,
                         "write 0 if 0 is meant")
    return v


_CALLBACKS: dict[type, dict[str, tuple[Any, bool]]] = {}


def _callbacks(cls) -> dict[str, tuple[Any, bool]]:
    """Rule name -> (plain function, takes meta) for a Transformer class's callbacks
    (``@v_args(meta=True)`` methods take ``(self, meta, children)``, the others
    ``(self, children)``)."""
    table = _CALLBACKS.get(cls)
    if table is None:
        from lark.visitors import _VArgsWrapper, _vargs_meta

        table = {}
        for klass in reversed(cls.__mro__):
            if klass in (object, Transformer) or not issubclass(klass, Transformer):
                continue
            for name, attr in vars(klass).items():
                if name.startswith("_") or name == "transform":
                    continue
                if isinstance(attr, _VArgsWrapper):
                    if attr.visit_wrapper is not _vargs_meta:
                        raise TypeError(f"{cls.__name__}.{name}: only @v_args(meta=True) is supported")
                    table[name] = (attr.base_func, True)
                elif callable(attr):
                    table[name] = (attr, False)
        _CALLBACKS[cls] = table
    return table


def _infix(node, op: str):
    """The callback of a rule ``a OP b`` whose operator is fixed by the rule: ``node(span, op, a, b)``."""

    @v_args(meta=True)
    def build(self, meta, ch):
        return node(self._span(meta), op, ch[0], ch[1])

    return build


class _Build(Transformer):
    def __init__(self, path: str, text: str):
        super().__init__(visit_tokens=False)
        self._file = path
        self.lines = text.splitlines()

    def transform(self, tree):
        """lark's ``Transformer.transform``, without its per-node cost (a bound wrapper built
        on every callback, generators per child list): one table of this class's callbacks,
        one recursive walk. The depth is bounded beforehand (``_too_deep``); an exception in
        a callback is a ``VisitError`` as in lark."""
        table = _callbacks(type(self))
        default = self.__default__

        def walk(t):
            ch = [walk(c) if isinstance(c, lark.Tree) else c for c in t.children]
            entry = table.get(t.data)
            if entry is None:
                return default(t.data, ch, t.meta)
            f, meta = entry
            try:
                return f(self, t.meta, ch) if meta else f(self, ch)
            except lark.exceptions.GrammarError:
                raise
            except Exception as e:  # noqa: BLE001 - reported as lark does
                raise lark.exceptions.VisitError(t.data, t, e) from e

        return walk(tree)

    # -- helpers
    def _span(self, meta) -> Span:
        if getattr(meta, "empty", False) or not hasattr(meta, "line"):
            return Span(path=self._file, line=1, col=1)
        return Span(path=self._file, line=meta.line, col=meta.column,
                    end_line=meta.end_line, end_col=meta.end_column)

    def _tspan(self, tok: Token) -> Span:
        return Span(path=self._file, line=tok.line, col=tok.column,
                    end_line=tok.end_line, end_col=tok.end_column)

    # -- file
    def start(self, items):
        return tuple(i for i in items if isinstance(i, Node))

    @v_args(meta=True)
    def import_stmt(self, meta, ch):
        return ImportDecl(self._span(meta), ch[0][1:-1])

    @v_args(meta=True)
    def param_decl(self, meta, ch):
        name, dim, value = ch
        return ParamDecl(self._tspan(name), str(name), dim, value,
                         _comment_after(self.lines, meta.line) or _comments_before(self.lines, meta.line))

    # -- kinds
    @v_args(meta=True)
    def kind_def(self, meta, ch):
        name, *rest = ch
        params = tuple(p for p in rest if isinstance(p, KParam))
        stmts = [s for s in rest if isinstance(s, (list, Node)) and not isinstance(s, KParam)]
        flat: list = []
        for s in stmts:
            flat.extend(s if isinstance(s, list) else [s])
        return KindDecl(
            self._tspan(name), str(name), params,
            tuple(s for s in flat if isinstance(s, SInput)),
            tuple(s for s in flat if isinstance(s, SState)),
            tuple(s for s in flat if isinstance(s, SODE)),
            tuple(s for s in flat if isinstance(s, SClamp)),
            tuple(s for s in flat if isinstance(s, SWhen)),
            tuple(s for s in flat if isinstance(s, SOutput)),
            _comments_before(self.lines, meta.line),
        )

    def kparam(self, ch):
        name, typ, domain, default = ch
        return KParam(self._tspan(name), str(name), typ, default, tuple(domain))

    def domain(self, ch):
        return list(ch)

    @v_args(meta=True)
    def bound(self, meta, ch):
        op, tok = ch
        value = self.quantity(meta, [tok]) if tok.type == "QUANTITY" else self.num(meta, [tok])
        return Bound(self._span(meta), str(op), value)

    @v_args(meta=True)
    def signal_type(self, meta, ch):
        return DSignal(self._tspan(ch[0]), ch[1])

    def input_decl(self, ch):
        return list(ch)

    def input_item(self, ch):
        name, mode = ch
        return SInput(self._tspan(name), str(name), str(mode) if mode is not None else "all")

    def state_decl(self, ch):
        return list(ch)

    def state_item(self, ch):
        name, dim, init = ch
        return SState(self._tspan(name), str(name), dim, init)

    def ode(self, ch):
        tok, rhs = ch
        inner = str(tok)
        state = inner[inner.index("(") + 1 : inner.index(")")].strip()
        return SODE(self._tspan(tok), state, rhs)

    def clamp(self, ch):
        name, op, bound = ch
        return SClamp(self._tspan(name), str(name), str(op), bound)

    @v_args(meta=True)
    def when(self, meta, ch):
        cond, *assigns = ch
        return SWhen(self._span(meta), cond, tuple(a for a in assigns if isinstance(a, SAssign)))

    def assign(self, ch):
        name, value = ch[0], ch[1]
        return SAssign(self._tspan(name), str(name), value)

    @v_args(meta=True)
    def output(self, meta, ch):
        return SOutput(self._span(meta), ch[0])

    def empty(self, ch):
        return []

    # -- dims
    @v_args(meta=True)
    def dim_name(self, meta, ch):
        return DName(self._tspan(ch[0]), str(ch[0]))

    @v_args(meta=True)
    def dim_one(self, meta, ch):
        return DOne(self._tspan(ch[0])) if float(ch[0]) == 1.0 else DName(self._tspan(ch[0]), str(ch[0]))

    @v_args(meta=True)
    def dim_of(self, meta, ch):
        return DOf(self._span(meta), str(ch[0]))

    @v_args(meta=True)
    def dim_pow(self, meta, ch):
        return DPow(self._span(meta), ch[0], int(ch[1]))

    dim_mul = _infix(DBin, "*")
    dim_div = _infix(DBin, "/")

    # -- modules
    @v_args(meta=True)
    def module_def(self, meta, ch):
        name, *rest = ch
        params = tuple(p for p in rest if isinstance(p, MParam))
        body = self._flat(r for r in rest if not isinstance(r, MParam))
        return ModuleDecl(self._tspan(name), str(name), params, body, False,
                          _comments_before(self.lines, meta.line))

    @v_args(meta=True)
    def circuit_def(self, meta, ch):
        name, *rest = ch
        return ModuleDecl(self._tspan(name), str(name), (), self._flat(rest), True,
                          _comments_before(self.lines, meta.line))

    def _flat(self, items) -> tuple:
        out = []
        for r in items:
            if r is None:
                continue
            if isinstance(r, list):
                out.extend(r)
            else:
                out.append(r)
        return tuple(x for x in out if isinstance(x, Node))

    def mparam(self, ch):
        name, dim, default = ch
        return MParam(self._tspan(name), str(name), dim, default)

    @v_args(meta=True)
    def instance(self, meta, ch):
        return MInstance(self._span(meta), ch[0], ch[1])

    @v_args(meta=True)
    def family(self, meta, ch):
        name, *members, call = ch
        return MFamily(self._tspan(name), str(name),
                       tuple((str(m), self._tspan(m)) for m in members), call)

    @v_args(meta=True)
    def slot_decl(self, meta, ch):
        return MSlot(self._span(meta), tuple((str(n), self._tspan(n)) for n in ch))

    @v_args(meta=True)
    def synapse(self, meta, ch):
        return MSynapse(self._span(meta), ch[0], ch[1], ch[2])

    @v_args(meta=True)
    def local_param(self, meta, ch):
        name, dim, value = ch
        return MParamDecl(self._tspan(name), str(name), dim, value, _comment_after(self.lines, meta.line))

    @v_args(meta=True)
    def muscles(self, meta, ch):
        return MNames(self._span(meta), "muscles", tuple((str(n), self._tspan(n)) for n in ch))

    @v_args(meta=True)
    def feet(self, meta, ch):
        return MNames(self._span(meta), "feet", tuple((str(n), self._tspan(n)) for n in ch))

    @v_args(meta=True)
    def phase_decl(self, meta, ch):
        return MRole(self._span(meta), "phase", ch[0])

    @v_args(meta=True)
    def gate_decl(self, meta, ch):
        return MRole(self._span(meta), "gate", ch[0])

    @v_args(meta=True)
    def moss_decl(self, meta, ch):
        parts, drive, motors, gate = ch
        return MMoss(self._span(meta), str(parts), self._tspan(parts), drive, str(motors),
                     self._tspan(motors), gate)

    @v_args(meta=True)
    def init_stmt(self, meta, ch):
        return MInit(self._span(meta), ch[0], ch[1])

    @v_args(meta=True)
    def record_stmt(self, meta, ch):
        globs = [c for c in ch if isinstance(c, Token)]
        every = next((c for c in ch if isinstance(c, ENum)), None)
        return MRecord(self._span(meta), tuple(str(t)[1:-1] for t in globs), tuple(self._tspan(t) for t in globs),
                       every, any(c == "inputs" for c in ch if isinstance(c, str) and not isinstance(c, Token)))

    def rec_glob(self, ch):
        return ch[0]

    @v_args(meta=True)
    def rec_every(self, meta, ch):
        return self.quantity(meta, ch)

    def rec_inputs(self, ch):
        return "inputs"

    @v_args(meta=True)
    def set_file(self, meta, ch):
        return MSetFile(self._span(meta), str(ch[0])[1:-1])

    @v_args(meta=True)
    def parts_def(self, meta, ch):
        name, *items = ch
        return PartsDecl(self._tspan(name), str(name), tuple(items))

    def part_item(self, ch):
        return (str(ch[0]), str(ch[1]), self._tspan(ch[0]))

    # -- synergies
    @v_args(meta=True)
    def synergy(self, meta, ch):
        name, module, start, end, drive, *stmts = ch
        flat = self._flat(stmts)
        ff = tuple(x for s in flat if isinstance(s, _FFList) for x in s.items)
        fb = tuple(s for s in flat if isinstance(s, FBBlock))
        return MSynergy(self._tspan(name), str(name), module, start, end, ff, fb, drive)

    def syn_drive(self, ch):
        return ch[0]

    @v_args(meta=True)
    def start_time(self, meta, ch):
        _onset, offset, event = ch
        return SynStart(self._span(meta), offset, event)

    @v_args(meta=True)
    def start_event(self, meta, ch):
        return SynStart(self._span(meta), None, ch[0])

    @v_args(meta=True)
    def end_time(self, meta, ch):
        _onset, offset, event = ch
        return SynEnd(self._span(meta), offset, event)

    @v_args(meta=True)
    def end_phase(self, meta, ch):
        return SynEnd(self._span(meta), None, None)

    @v_args(meta=True)
    def end_event(self, meta, ch):
        return SynEnd(self._span(meta), None, ch[0])

    def offset_name(self, ch):
        return EPath(self._tspan(ch[0]), (str(ch[0]),))

    @v_args(meta=True)
    def feedforward(self, meta, ch):
        return _FFList(self._span(meta), tuple(ch))

    def ff_item(self, ch):
        name, weight = ch
        return FFItem(self._tspan(name), str(name), weight)

    @v_args(meta=True)
    def feedback(self, meta, ch):
        kwargs = tuple(a if isinstance(a, EArg) else EArg(a.span, None, a) for a in ch if isinstance(a, (EArg,)) )
        # positional arguments are not meaningful here; keep them to report
        others = tuple(EArg(a.span, None, a) for a in ch if isinstance(a, Node) and not isinstance(a, (EArg, FBRow)))
        rows = tuple(r for r in ch if isinstance(r, FBRow))
        return FBBlock(self._span(meta), kwargs + others, rows)

    @v_args(meta=True)
    def fb_row(self, meta, ch):
        *cells, muscle, weight = ch
        return FBRow(self._span(meta), tuple(cells), str(muscle), self._tspan(muscle), weight)

    # -- expressions
    @v_args(meta=True)
    def num(self, meta, ch):
        return ENum(self._tspan(ch[0]), _literal(str(ch[0]), 1.0, self._tspan(ch[0])), None)

    @v_args(meta=True)
    def quantity(self, meta, ch):
        tok = ch[0]
        text = str(tok)
        import re

        m = re.match(r"([+-]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)[ \t]*(.*)$", text)
        number, unit = m.group(1), m.group(2)
        scale, dim = parse_unit(unit)
        return ENum(self._tspan(tok), _literal(number, scale, self._tspan(tok)), unit, (dim.m, dim.kg, dim.s))

    @v_args(meta=True)
    def path(self, meta, ch):
        return EPath(self._span(meta), tuple(str(c) for c in ch))

    @v_args(meta=True)
    def call(self, meta, ch):
        name, *args = ch
        out = []
        for a in args:
            if a is None:
                continue
            out.append(a if isinstance(a, EArg) else EArg(a.span, None, a))
        return ECall(self._span(meta), str(name), self._tspan(name), tuple(out))

    @v_args(meta=True)
    def kwarg(self, meta, ch):
        return EArg(self._span(meta), str(ch[0]), ch[1])

    @v_args(meta=True)
    def deriv(self, meta, ch):
        inner = str(ch[0])
        return EDeriv(self._tspan(ch[0]), inner[inner.index("(") + 1 : inner.index(")")].strip())

    @v_args(meta=True)
    def neg(self, meta, ch):
        return EUnary(self._span(meta), "neg", ch[0])

    @v_args(meta=True)
    def not_op(self, meta, ch):
        return EUnary(self._span(meta), "not", ch[0])

    @v_args(meta=True)
    def binop(self, meta, ch):  # also `compare`: the operator is the middle token
        return EBinary(self._span(meta), str(ch[1]), ch[0], ch[2], self._tspan(ch[1]))

    compare = binop
    pow = _infix(EBinary, "^")
    and_op = _infix(EBinary, "and")
    or_op = _infix(EBinary, "or")


@dataclass(frozen=True)
class _FFList(Node):
    items: tuple[FFItem, ...]


# Human names for the grammar's terminals, used in "expected ..." messages.
_TOKEN_NAMES = {
    "NAME": "a name", "NUMBER": "a number", "QUANTITY": "a number with a unit",
    "STRING": 'a quoted path ("...")', "DERIV": "d(x)/dt", "LPAR": "'('", "RPAR": "')'",
    "LBRACE": "'{'", "RBRACE": "'}'", "LSQB": "'['", "RSQB": "']'", "COMMA": "','",
    "EQUAL": "'='", "COLON": "':'", "SEMICOLON": "';'", "DOT": "'.'", "__ANON_0": "'->'",
    "CMP_OP": "a comparison", "ADD_OP": "'+' or '-'", "MUL_OP": "'*' or '/'",
    "MINUS": "'-'", "PLUS": "'+'", "STAR": "'*'", "SLASH": "'/'", "CIRCUMFLEX": "'^'",
    "SIGNED_INT": "an integer", "INPUT_MODE": "'excitatory' or 'inhibitory'",
    "SIGNAL_T": "'signal'", "ONSET": "'onset'", "END": "'end'",
}


def _describe_expected(expected: set[str], parser: Lark) -> list[str]:
    names = []
    for t in sorted(expected):
        if t in _TOKEN_NAMES:
            names.append(_TOKEN_NAMES[t])
            continue
        try:
            td = parser.get_terminal(t)
            pat = td.pattern
            if pat.type == "str":
                names.append(f"'{pat.value}'")
                continue
        except Exception:  # pragma: no cover - defensive
            pass
        names.append(t.lower())
    # de-duplicate, keep order
    seen, out = set(), []
    for n in names:
        if n not in seen:
            seen.add(n)
            out.append(n)
    return out


def _token_text(tok) -> str:
    if tok is None or getattr(tok, "type", None) == "$END":
        return "the end of the file"
    return f"'{tok}'"


def parse_text(text: str, path: str) -> tuple[SourceFileTree | None, tuple[Diagnostic, ...]]:
    """Parse one file with lark (no cache: :func:`npgdsl.syntax.parse` is the entry point).
    Returns (tree, ()) or (None, diagnostics)."""
    parser = _parser()
    try:
        tree = parser.parse(text)
    except lark.exceptions.UnexpectedCharacters as e:
        span = Span(path=path, line=e.line, col=e.column)
        ch = text[e.pos_in_stream] if e.pos_in_stream < len(text) else ""
        hint = None
        if ch == '"':
            hint = "strings are only used by `import \"file.circuit\"` and `set \"file.yaml\"`"
        elif lookalike(ch) is not None:
            hint = lookalike(ch)
        expected = _describe_expected(set(e.allowed or ()), parser)
        msg = f"unexpected character {ch!r}"
        if expected:
            msg += "; expected " + _join_or(expected)
        return None, (Diagnostic("E002", msg, span, hint),)
    except lark.exceptions.UnexpectedToken as e:
        tok = e.token
        # a block left open: point at its '{' (at the end of the file, or where the next
        # top-level declaration starts inside it)
        opener = None
        if tok.type == "$END":
            opener = _unclosed_brace(text)
        elif str(tok) in _TOP_LEVEL and tok.start_pos is not None:
            opener = _unclosed_brace(text[: tok.start_pos])
        if opener is not None:
            line, col = opener
            where = "" if tok.type == "$END" else f" (the next declaration starts at {tok.line}:{tok.column})"
            return None, (Diagnostic("E001", f"this '{{' is never closed{where}",
                                     Span(path=path, line=line, col=col, end_line=line, end_col=col + 1),
                                     "a '{' block is not closed: add its '}'"),)
        if tok.type == "$END":
            lines = text.split("\n") or [""]
            span = Span(path=path, line=len(lines), col=len(lines[-1]) + 1)
        else:
            span = Span(path=path, line=tok.line, col=tok.column,
                        end_line=tok.end_line, end_col=tok.end_column)
        expected = _describe_expected(set(e.expected), parser)
        unit = _unknown_unit(text, tok)
        if unit is not None:
            from .units import UNITS

            return None, (Diagnostic("E014", f"unknown unit '{tok}'", span,
                                     did_you_mean(str(tok), UNITS) or f"the units are {', '.join(UNITS)}"),)
        msg = f"unexpected {_token_text(tok)}"
        if expected:
            msg += "; expected " + _join_or(expected[:8])
        hint = _syntax_hint(tok, expected)
        return None, (Diagnostic("E001", msg, span, hint),)
    except lark.exceptions.UnexpectedEOF:  # pragma: no cover - lalr raises UnexpectedToken
        lines = text.splitlines() or [""]
        span = Span(path=path, line=len(lines), col=len(lines[-1]) + 1)
        return None, (Diagnostic("E001", "unexpected end of file", span, None),)
    deep = _too_deep(tree, path)
    if deep is not None:
        return None, (deep,)
    try:
        items = _Build(path, text).transform(tree)
    except lark.exceptions.VisitError as e:
        orig = e.orig_exc
        if isinstance(orig, BadLiteral):
            return None, (Diagnostic("E004", str(orig), orig.span, orig.hint),)
        if isinstance(orig, KeyError):
            meta = getattr(e.obj, "meta", None)
            span = Span(path=path, line=getattr(meta, "line", 1), col=getattr(meta, "column", 1))
            return None, (Diagnostic("E014", f"unknown unit {orig.args[0]!r}", span, None),)
        raise
    return SourceFileTree(path=path, text=text, items=items), ()




def _too_deep(tree, path: str) -> Diagnostic | None:
    """E003 where the parse tree is nested deeper than MAX_SYNTAX_DEPTH (walked without
    recursion): every later pass walks the tree recursively."""
    stack = [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_SYNTAX_DEPTH:
            meta = node.meta
            span = Span(path=path, line=getattr(meta, "line", 1), col=getattr(meta, "column", 1))
            return Diagnostic("E003", f"this is nested more than {MAX_SYNTAX_DEPTH} levels deep "
                              f"(operators, parentheses or blocks)", span,
                              "split it: give parts their own `param` (a long sum, a deep chain of "
                              "operators or parentheses)")
        for ch in node.children:
            if isinstance(ch, lark.Tree):
                stack.append((ch, depth + 1))
            elif isinstance(ch, Token) and ch.type == "NAME" and len(ch) > MAX_NAME:
                return Diagnostic("E005", f"a name of {len(ch):,} characters; the longest is {MAX_NAME}",
                                  Span(path=path, line=ch.line, col=ch.column, end_line=ch.line,
                                       end_col=ch.column + 20), "choose a shorter name")
    return None


# characters that look like ASCII the language uses: (what to write, the character's name)
_LOOKALIKES = {
    "\u2212": ("-", "MINUS SIGN"), "\u2013": ("-", "EN DASH"), "\u2014": ("-", "EM DASH"),
    "\u00b5": ("u", "MICRO SIGN: write `us` for microseconds"), "\u03bc": ("u", "GREEK SMALL LETTER MU: write `us` for microseconds"),
    "\u03c4": ("tau", "GREEK SMALL LETTER TAU"), "\u00d7": ("*", "MULTIPLICATION SIGN"), "\u00b7": ("*", "MIDDLE DOT"),
    "\u22c5": ("*", "DOT OPERATOR"), "\u00f7": ("/", "DIVISION SIGN"), "\u2264": ("<=", "LESS-THAN OR EQUAL TO"),
    "\u2265": (">=", "GREATER-THAN OR EQUAL TO"), "\u2260": ("!=", "NOT EQUAL TO"), "\u2192": ("->", "RIGHTWARDS ARROW"),
    "\u201c": ('"', "LEFT DOUBLE QUOTATION MARK"), "\u201d": ('"', "RIGHT DOUBLE QUOTATION MARK"),
    "\u00a0": (" ", "NO-BREAK SPACE"), "\u2009": (" ", "THIN SPACE"), "\u00b0": ("deg", "DEGREE SIGN"),
}


def lookalike(ch: str) -> str | None:
    """A hint naming the ASCII spelling of a character that looks like one."""
    if ch in _LOOKALIKES:
        ascii_, name = _LOOKALIKES[ch]
        return f"'{ch}' (U+{ord(ch):04X} {name}) is not ASCII: write `{ascii_}`"
    if "\uff01" <= ch <= "\uff5e":  # full-width forms of ASCII
        return f"'{ch}' (U+{ord(ch):04X}) is a full-width character: write `{chr(ord(ch) - 0xFEE0)}`"
    return None


_TOP_LEVEL = {"circuit", "kind", "module", "param", "import", "parts"}


def _unclosed_brace(text: str) -> tuple[int, int] | None:
    """(line, col) of the last '{' that no '}' closes (comments and strings skipped)."""
    stack: list[tuple[int, int]] = []
    line, col, i, n = 1, 1, 0, len(text)
    while i < n:
        c = text[i]
        if c == "#":
            j = text.find("\n", i)
            j = n if j < 0 else j
            col += j - i
            i = j
            continue
        if c == '"':
            j = text.find('"', i + 1)
            j = n - 1 if j < 0 else j
            seg = text[i:j + 1]
            if "\n" in seg:
                line += seg.count("\n")
                col = len(seg) - seg.rfind("\n")
            else:
                col += len(seg)
            i = j + 1
            continue
        if c == "{":
            stack.append((line, col))
        elif c == "}" and stack:
            stack.pop()
        if c == "\n":
            line, col = line + 1, 1
        else:
            col += 1
        i += 1
    return stack[-1] if stack else None


def _unknown_unit(text: str, tok) -> str | None:
    """A name right after a number on the same line reads as a unit the language lacks."""
    if tok is None or tok.type != "NAME" or tok.start_pos is None:
        return None
    before = text[: tok.start_pos].rstrip(" \t")
    import re

    if re.search(r"(?<![A-Za-z_0-9.])[+-]?(\d+\.\d*|\.\d+|\d+)([eE][+-]?\d+)?$", before) and \
            text[len(before):tok.start_pos].strip(" \t") == "" and "\n" not in text[len(before):tok.start_pos]:
        return str(tok)
    return None


def _join_or(items: list[str]) -> str:
    if len(items) == 1:
        return items[0]
    return ", ".join(items[:-1]) + " or " + items[-1]


def _syntax_hint(tok, expected: list[str]) -> str | None:
    if tok is None:
        return None
    value = str(tok)
    if tok.type == "$END" and "'}'" in expected:
        return "a '{' block is not closed"
    if value in {"phase", "gate", "end", "onset", "in", "from", "to", "slot", "feet", "muscles",
                 "drive", "motors", "moss", "init", "param", "kind", "module", "circuit",
                 "synergy", "feedforward", "feedback", "parts", "signal", "dim", "input",
                 "state", "output", "clamp", "when", "import", "and", "or", "not", "record", "set"}:
        return f"'{value}' is a reserved word of the language; choose another name"
    if value == "=" and "'->'" in expected:
        return "a synapse is written `pre -> post weight`"
    return None
