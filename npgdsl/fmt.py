"""``npgc fmt``: one canonical layout for ``.circuit`` files.

The formatter works on the file's tokens, comments included (a second parse
of the one grammar, ``grammar/npgdsl.lark``, that keeps every token and
collects the ``# ...`` comments through a lexer callback). It never changes
a token's text and never moves one to another line (but for a ``{`` alone on
its line); it sets the whitespace:

* indentation: four spaces per open ``{``; a line that continues an open
  ``(`` or ``[`` starts one column after it, one that continues a statement
  otherwise four more spaces; a line that starts with ``}`` is at its
  block's level; a ``{`` alone on a line joins the line before;
* spacing inside a line: one space around ``=``, ``->``, binary operators,
  ``and``/``or``, after ``,`` and ``:``; none inside ``( )``/``[ ]``, around
  ``.`` and ``^``, after a unary ``-``, around ``*``/``/`` of a dimension
  (``time/dim(s)``); two spaces between statements written on one line
  (``{ t = 0  open = 0 }``) and at least two before a trailing comment;
* blank lines: at most one in a row, none at the start of the file, after a
  ``{`` or before a ``}``; one before and after every top-level ``kind``,
  ``module``, ``circuit`` and ``parts`` that spans several lines (before its
  doc comment); the file ends with one newline; no trailing spaces;
* tables: the rows of a synapse list (``pre -> post weight``, the synapses of
  one block), of a ``feedback`` table, of a ``parts`` block, a run of
  instances of one kind (``H = Interneuron(0.1, 1, 10 ms)``) and a run of
  ``param`` lines are aligned in columns (each cell of a row, and the
  trailing comments, start in the same column). A table keeps the padding its
  author wrote (a gap of two or more spaces holds its column, and widens when
  a row needs it), so a column can line up with a header comment; a signed
  number may hang its sign one column left of its column if it is written so.
  Comment lines keep their text exactly.

The result is checked: it must parse to the same syntax tree (spans aside)
and hold the same comments, else the formatter raises :class:`FmtBug` rather
than write it. Language side only: no body, sweep or cli import.
"""
from __future__ import annotations

import dataclasses
import difflib
import threading
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Iterable

from lark import Lark, Token, Tree

from .diagnostics import Diagnostic
from .model import Span
from .resources import grammar_path
from .lang.passes.parse import parse_file as parse
from .syntax import PARSER_OPTIONS

INDENT = 4
COMMENT_GAP = 2  # spaces before a trailing comment, at least
STMT_GAP = 2  # spaces between two statements written on one line

# Statement rules (after the grammar's aliases): a token that starts one of
# these starts a statement.
_STATEMENTS = {
    "import_stmt", "param_decl", "kind_def", "module_def", "circuit_def", "parts_def", "part_item",
    "input_decl", "state_decl", "ode", "clamp", "when", "output", "assign", "empty",
    "instance", "family", "slot_decl", "synapse", "local_param", "muscles", "feet", "phase_decl",
    "gate_decl", "moss_decl", "init_stmt", "set_file", "synergy", "feedforward", "feedback", "fb_row",
}
_TOP_BLOCKS = {"kind_def", "module_def", "circuit_def", "parts_def"}
_CALL_PARENS = {"call", "kind_def", "module_def", "signal_type", "dim_of"}  # `f(`, not `f (`


class FmtBug(RuntimeError):
    """The formatter's output would not parse to the same file: a bug, never written."""


# ----------------------------------------------------------------------------
# Tokens with comments
# ----------------------------------------------------------------------------

_lock = threading.Lock()
_comments: list[Token] = []


@lru_cache(maxsize=1)
def _full_parser() -> Lark:
    return Lark(grammar_path().read_text(), **PARSER_OPTIONS, keep_all_tokens=True,
                lexer_callbacks={"COMMENT": _comments.append})


def _parse_full(text: str) -> tuple[Tree, list[Token]]:
    """The parse tree with every token, and the comments (in order)."""
    with _lock:
        _comments.clear()
        tree = _full_parser().parse(text)
        comments = list(_comments)
        _comments.clear()
    return tree, comments


@dataclass
class _Tok:
    tok: Token
    parent: str  # the rule (alias) the token is a child of
    starts: list = field(default_factory=list)  # statement trees this token starts
    ends: bool = False  # the last token of a statement
    comment: bool = False

    @property
    def text(self) -> str:
        return str(self.tok)

    @property
    def line(self) -> int:
        return self.tok.line

    @property
    def col(self) -> int:  # 0-based
        return self.tok.column - 1

    @property
    def end_col(self) -> int:
        return self.tok.end_column - 1


def _tokens(tree: Tree) -> list[_Tok]:
    out: list[_Tok] = []

    def walk(t: Tree) -> None:
        first = len(out)
        for ch in t.children:
            if ch is None:
                continue
            if isinstance(ch, Tree):
                walk(ch)
            else:
                out.append(_Tok(ch, t.data))
        if t.data in _STATEMENTS and len(out) > first:
            out[first].starts.append(t)
            out[-1].ends = True

    walk(tree)
    return out


def _end_tok(node, index: dict[int, int], last: bool) -> int | None:
    """The position (in the token list) of a subtree's or token's first (or ``last``) token."""
    if node is None:
        return None
    if isinstance(node, Token):
        return index.get(id(node))
    for ch in (reversed(node.children) if last else node.children):
        i = _end_tok(ch, index, last)
        if i is not None:
            return i
    return None


def _first_tok(node, index: dict[int, int]) -> int | None:
    return _end_tok(node, index, False)


def _last_tok(node, index: dict[int, int]) -> int | None:
    return _end_tok(node, index, True)


# ----------------------------------------------------------------------------
# Spacing
# ----------------------------------------------------------------------------


def _gap(a: _Tok, b: _Tok, src_gap: int) -> int:
    """The canonical number of spaces between two tokens on one line."""
    if b.comment:
        return COMMENT_GAP
    at, bt = a.text, b.text
    if at == ";":
        return 1
    if b.starts and a.ends and bt != ";":
        return STMT_GAP
    if bt in (",", ";", ")", "]"):
        return 0
    if at in ("(", "["):
        return 0
    if bt == ":" and b.parent != "when":
        return 0
    if at == "." or bt == ".":
        return 0
    if at == "-" and a.parent == "neg":
        # `-x`; but `- 1` stays apart: `-1` would read as one number
        return 1 if bt[:1].isdigit() or bt[:1] == "." else 0
    if bt == "(":
        # the parenthesis of a call or a declaration; `feedback (...)` and a
        # parenthesised expression (`Y (0.2)`, `not (x > 1)`) keep a space
        return 0 if b.parent in _CALL_PARENS else 1
    if bt == "[" and a.tok.type == "NAME":
        return 0
    if at == "^" or bt == "^":
        return 0
    if a.parent in ("dim_mul", "dim_div") and at in ("*", "/") or \
            b.parent in ("dim_mul", "dim_div") and bt in ("*", "/"):
        return min(src_gap, 1)  # `time/dim(s)` as written, `m / s` too
    return 1


def _signed(t: _Tok) -> bool:
    return t.text[:1] in "+-" and (t.tok.type in ("NUMBER", "QUANTITY") or t.parent == "neg")


# ----------------------------------------------------------------------------
# Lines
# ----------------------------------------------------------------------------


@dataclass
class _Line:
    src_line: int
    toks: list[_Tok]  # code tokens, then at most one trailing comment
    blank_before: int = 0
    joined: bool = False  # a `{` from the next line was joined to it

    @property
    def comment_only(self) -> bool:
        return len(self.toks) == 1 and self.toks[0].comment

    @property
    def code(self) -> list[_Tok]:
        return [t for t in self.toks if not t.comment]


def _lines(toks: list[_Tok]) -> list[_Line]:
    lines: list[_Line] = []
    last = 0  # the line the previous token ends on
    for t in sorted(toks, key=lambda t: (t.line, t.col)):
        if lines and t.line == last:  # (a token may span lines: `d(x<newline>)/dt`)
            lines[-1].toks.append(t)
        else:
            lines.append(_Line(t.line, [t], blank_before=t.line - last - 1 if lines else 0))
        last = t.tok.end_line
    # a `{` alone at the start of a line joins the code line before it
    merged: list[_Line] = []
    for ln in lines:
        if merged and ln.toks[0].text == "{" and not merged[-1].comment_only:
            prev = merged[-1]
            code, com = prev.code, [t for t in prev.toks if t.comment]
            if ln.toks[-1].comment:  # both have comments: keep the line as it is
                if com:
                    merged.append(ln)
                    continue
            prev.toks = code + ln.toks + com
            prev.joined = True
            continue
        merged.append(ln)
    return merged


@dataclass
class _Row:
    """A table row: a line, the token positions where its cells start."""
    line: int  # index into the lines
    cells: list[int]  # positions (in the line's tokens) of the cells' first tokens
    key: tuple = ()

    @property
    def preserve(self) -> bool:
        """Whether the row keeps its author's padding (a param row aligns only its comment)."""
        return self.key[0] != "param"


def _layout(line: _Line, indent: int, preserve: bool, forced: dict[int, int] | None = None,
            upto: int | None = None) -> list[int]:
    """The output column of each token of a line (up to and including ``upto``)."""
    forced = forced or {}
    toks = line.toks
    cols: list[int] = []
    src0 = toks[0].col
    joined = line.joined
    n = len(toks) if upto is None else upto + 1
    for i in range(n):
        t = toks[i]
        if i == 0:
            cols.append(indent)
            continue
        a = toks[i - 1]
        src_gap = t.col - a.end_col if t.line == a.tok.end_line else 1
        g = _gap(a, t, src_gap)
        low = cols[-1] + len(a.text) + g
        if i in forced:
            pos = max(low, forced[i])
        elif (preserve or t.comment) and src_gap >= 2 and not joined:
            pos = max(low, indent + t.col - src0)
        else:
            pos = low
        cols.append(pos)
    return cols


def _render(line: _Line, cols: list[int]) -> str:
    out = ""
    for t, c in zip(line.toks, cols):
        out += " " * (c - len(out)) + t.text.rstrip()
    return out.rstrip()


# ----------------------------------------------------------------------------
# Tables
# ----------------------------------------------------------------------------


def _tables(tree: Tree, toks: list[_Tok], lines: list[_Line]) -> list[list[_Row]]:
    """The runs of table rows (each a list of rows that align together)."""
    index = {id(t.tok): i for i, t in enumerate(toks)}
    line_of: dict[int, int] = {}  # token position -> line index
    pos_in_line: dict[int, int] = {}
    for li, ln in enumerate(lines):
        for j, t in enumerate(ln.toks):
            k = index.get(id(t.tok))
            if k is not None:
                line_of[k] = li
                pos_in_line[k] = j

    def row_of(stmt: Tree, cell_nodes: Iterable, key: tuple, allow_multiline: bool = False) -> _Row | None:
        first, last = _first_tok(stmt, index), _last_tok(stmt, index)
        if first is None or pos_in_line.get(first) != 0:
            return None  # not at the start of its line
        li = line_of[first]
        if line_of[last] != li and not allow_multiline:
            return None
        cells = []
        for node in cell_nodes:
            k = _first_tok(node, index)
            if k is None or line_of.get(k) != li:
                return None
            cells.append(pos_in_line[k])
        return _Row(li, cells, key)

    def children(t: Tree) -> list:
        return [c for c in t.children if c is not None]

    def instance_row(stmt: Tree) -> _Row | None:
        target, eq, call = children(stmt)
        one_line = None
        first, last = _first_tok(stmt, index), _last_tok(stmt, index)
        if first is not None and last is not None and line_of.get(first) == line_of.get(last):
            args = [c for c in children(call)[2:-1] if not (isinstance(c, Token) and c.type == "COMMA")]
            fn = str(children(call)[0])
            one_line = row_of(stmt, [eq] + args, ("instance", fn, len(args)))
        if one_line is not None:
            return one_line
        fn = str(children(call)[0]) if isinstance(call, Tree) and call.data == "call" else ""
        return row_of(stmt, [eq], ("instance", fn, "lines"), allow_multiline=True)

    runs: list[list[_Row]] = []

    def block(stmts: list) -> None:
        """Group the statements of one block into runs of rows with one key."""
        cur: list[_Row] = []

        def flush():
            if cur:
                runs.append(list(cur))
            cur.clear()

        for st in stmts:
            if not isinstance(st, Tree):
                continue
            row = None
            if st.data == "synapse":
                ch = children(st)
                row = row_of(st, ch[1:], ("synapse",))
            elif st.data == "fb_row":
                ch = children(st)
                row = row_of(st, ch[1:], ("fb", len(ch)))
            elif st.data == "part_item":
                row = row_of(st, children(st)[1:], ("part",))
            elif st.data == "instance":
                row = instance_row(st)
            elif st.data in ("param_decl", "local_param"):
                row = row_of(st, [], ("param",))
            if row is None:
                flush()
                continue
            if cur:
                prev, kind = cur[-1], row.key[0]
                between = lines[prev.line + 1: row.line + 1]
                gap = any(ln.blank_before or ln.comment_only for ln in between)
                if kind == "instance":  # one kind, no blank or comment line between
                    joins = prev.key[0] == kind and prev.key[1] == row.key[1] and not gap
                else:  # synapses and table rows: across blank and comment lines
                    joins = prev.key == row.key and not (gap and kind == "param")
                if not joins:
                    flush()
                elif prev.key != row.key:
                    # instances of one kind written differently: align only their `=`
                    key = ("instance", row.key[1], "lines")
                    for r in cur + [row]:
                        r.cells, r.key = r.cells[:1], key
            cur.append(row)
        flush()

    def visit(t: Tree) -> None:
        kids = [c for c in t.children if isinstance(c, Tree)]
        if t.data in ("start", "module_def", "circuit_def", "parts_def", "feedback"):
            block(kids)
        for c in kids:
            visit(c)

    visit(tree)
    return runs


def _snap(run: list[_Row], lines: list[_Line], indent: int) -> dict[int, dict[int, int]]:
    """Forced columns, per line index, that align a run's cells (and trailing comments)."""
    forced: dict[int, dict[int, int]] = {r.line: {} for r in run}
    ncells = min(len(r.cells) for r in run)
    targets = [[r.cells[k] for k in range(ncells)] for r in run]
    for r, cells in zip(run, targets):
        ln = lines[r.line]
        if ln.toks[-1].comment:
            cells.append(len(ln.toks) - 1)
    for k in range(max(len(c) for c in targets)):  # the code cells, then the comments' column
        want = []
        for r, cells in zip(run, targets):
            if k >= len(cells):
                continue
            j = cells[k]
            ln = lines[r.line]
            cols = _layout(ln, indent, r.preserve, forced[r.line], upto=j)
            a, t = ln.toks[j - 1], ln.toks[j]
            low = cols[-2] + len(a.text) + _gap(a, t, 1)
            want.append((r, j, cols[-1], low))
        if not want:
            continue
        col = max(w for _, _, w, _ in want)
        for r, j, w, low in want:
            t = lines[r.line].toks[j]
            pos = col - 1 if _signed(t) and w == col - 1 and low <= col - 1 else col
            forced[r.line][j] = pos
    return forced


# ----------------------------------------------------------------------------
# The formatter
# ----------------------------------------------------------------------------


def _format_tokens(tree: Tree, comments: list[Token]) -> str:
    toks = _tokens(tree)
    toks += [_Tok(c, "", comment=True) for c in comments]
    lines = _lines(toks)
    if not lines:
        return ""
    runs = _tables(tree, sorted((t for t in toks if not t.comment), key=lambda t: (t.line, t.col)), lines)
    row_run: dict[int, list[_Row]] = {}
    table_lines: set[int] = set()  # rows that keep their author's padding
    for run in runs:
        for r in run:
            row_run[r.line] = run
            if r.preserve:
                table_lines.add(r.line)
    # a multi-line top-level definition has a blank line before it (before
    # its doc comment) and after it
    blank_before: set[int] = set()
    tline = {id(t.tok): i for i, ln in enumerate(lines) for t in ln.toks}
    for item in tree.children:
        if isinstance(item, Tree) and item.data in _TOP_BLOCKS:
            toks_of = list(item.scan_values(lambda v: isinstance(v, Token)))
            o, c = tline[id(toks_of[0])], tline[id(toks_of[-1])]
            if o == c:
                continue
            while o > 0 and lines[o - 1].comment_only and lines[o].blank_before == 0:
                o -= 1
            blank_before.update({o, c + 1})

    out: list[str] = []
    depth = 0
    parens: list[int] = []  # output columns of the open ( and [
    forced_by_line: dict[int, dict[int, int]] = {}
    for li, ln in enumerate(lines):
        first = ln.toks[0]
        # blank lines: at most one; none at the start, after `{` or before `}`
        if li > 0:
            blank = ln.blank_before > 0 or li in blank_before
            prev_code = lines[li - 1].code
            if prev_code and prev_code[-1].text == "{" or first.text == "}":
                blank = False
            if blank:
                out.append("")
        # indentation
        if parens:
            indent = parens[-1] + 1
        else:
            d = depth - (1 if first.text == "}" else 0)
            indent = INDENT * max(d, 0)
            if not (first.starts or first.comment or first.text in ("{", "}", ";")):
                indent += INDENT  # the rest of a statement begun on a line before
        if li in row_run and li not in forced_by_line:
            run = row_run[li]
            for line_idx, f in _snap(run, lines, indent).items():
                forced_by_line[line_idx] = f
        cols = _layout(ln, indent, li in table_lines, forced_by_line.get(li))
        out.append(_render(ln, cols))
        for t, c in zip(ln.toks, cols):
            if t.comment:
                continue
            if t.text in ("(", "["):
                parens.append(c)
            elif t.text in (")", "]") and parens:
                parens.pop()
            elif t.text == "{":
                depth += 1
            elif t.text == "}":
                depth -= 1
    return "\n".join(out) + "\n" if out else ""


def _strip(obj):
    """A syntax tree with its spans removed, for comparison."""
    if isinstance(obj, Span):
        return None
    if dataclasses.is_dataclass(obj):
        return (type(obj).__name__,) + tuple(
            _strip(getattr(obj, f.name)) for f in dataclasses.fields(obj) if f.name not in ("path", "text"))
    if isinstance(obj, (tuple, list)):
        return tuple(_strip(x) for x in obj)
    return obj


def syntax_key(text: str, path: str = "<string>"):
    """The file's syntax tree without spans (None if it does not parse): what fmt keeps."""
    tree, diags = parse(text, path)
    return None if tree is None else _strip(tree.items)


def comment_texts(text: str) -> list[str]:
    """The texts of a file's comments, in order."""
    _, comments = _parse_full(text)
    return [str(c).rstrip() for c in comments]


def format_source(text: str, path: str = "<string>") -> tuple[str | None, tuple[Diagnostic, ...]]:
    """The canonical layout of a circuit file's text, or (None, diagnostics) for a syntax error."""
    tree, diags = parse(text, path)
    if tree is None:
        return None, diags
    full, comments = _parse_full(text)
    new = _format_tokens(full, comments)
    new_tree, new_diags = parse(new, path)
    if new_tree is None or _strip(new_tree.items) != _strip(tree.items):
        raise FmtBug(f"{path}: the formatted text would not parse to the same circuit")
    if comment_texts(new) != [str(c).rstrip() for c in comments]:
        raise FmtBug(f"{path}: the formatted text would not keep the comments")
    return new, ()


@dataclass(frozen=True)
class FmtResult:
    path: str
    old: str
    new: str | None  # None: not formatted (syntax error)
    diagnostics: tuple[Diagnostic, ...] = ()

    @property
    def changed(self) -> bool:
        return self.new is not None and self.new != self.old

    def diff(self) -> str:
        if not self.changed:
            return ""
        return "".join(difflib.unified_diff(self.old.splitlines(keepends=True), self.new.splitlines(keepends=True),
                                            fromfile=f"{self.path} (original)", tofile=f"{self.path} (formatted)"))


def circuit_files(paths: Iterable[str]) -> list[Path]:
    """Files, and the ``.circuit`` files under directories, in order."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(p.rglob("*.circuit")))
        else:
            out.append(p)
    return out


def format_file(path: str | Path, write: bool = False) -> FmtResult:
    """Format one file; with ``write``, replace it (atomically) if it changes."""
    from .io.atomic import atomic_write_text

    path = Path(path)
    try:
        old = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        return FmtResult(str(path), "", None, (Diagnostic("E092", f"cannot read file '{path}' (not UTF-8 text)", None),))
    new, diags = format_source(old, str(path))
    res = FmtResult(str(path), old, new, diags)
    if write and res.changed:
        atomic_write_text(path, new)
    return res


def run(paths: Iterable[str], check: bool = False, diff: bool = False, out=None, err=None) -> int:
    """``npgc fmt``: format files in place (or, with ``check``/``diff``, only report).

    Returns the exit code: 1 if a file has a syntax error (reported, left
    untouched) or, with ``check``, if a file would change; else 0.
    """
    import sys

    from .diagnostics import render
    from .errors import missing_file

    out = out or sys.stdout
    err = err or sys.stderr
    files = circuit_files(paths)
    for f in files:
        if not f.is_file():
            raise missing_file(f)
    code, changed, errors = 0, 0, 0
    for f in files:
        res = format_file(f, write=not (check or diff))
        if res.diagnostics:
            for d in res.diagnostics:
                err.write(render(d, {res.path: res.old}) + "\n")
            errors += 1
            code = 1
            continue
        if not res.changed:
            continue
        changed += 1
        if diff:
            out.write(res.diff())
        if check:
            code = 1
            out.write(f"would reformat {res.path}\n")
        elif not diff:
            out.write(f"reformatted {res.path}\n")
    out.flush()
    verb = "would be reformatted" if check or diff else "reformatted"
    err.write(f"{changed} file{'s' if changed != 1 else ''} {verb}, {len(files) - changed - errors} unchanged"
              + (f", {errors} with syntax errors (left as they are)" if errors else "") + "\n")
    return code
