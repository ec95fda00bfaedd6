"""Diagnostics: what the compiler tells a user about their source.

Every diagnostic has a stable code (the table below, also in
docs/language.md), a message that says what was expected, a place
(``PATH:LINE:COL``) and, where one exists, a suggestion. ``render`` prints

    circuits/x.circuit:12:5: error[E010]: unknown name 'T3'
       12 |     T3 -> H 4.0
          |     ^^
    help: did you mean 'T2'?
"""
from __future__ import annotations

import difflib
import os
from dataclasses import dataclass, field
from typing import Iterable, Mapping

from .model import Span

# code -> short title (the documentation of each code is in docs/language.md)
CODES: dict[str, str] = {
    "E001": "syntax error: unexpected token",
    "E002": "syntax error: unexpected character",
    "E003": "nested too deeply",
    "E004": "a number a 64-bit float cannot hold",
    "E005": "a name too long",
    "E010": "unknown name",
    "E011": "unknown kind or module",
    "E012": "unknown member of an instance",
    "E013": "not a neuron",
    "E014": "unknown unit",
    "E015": "unknown function",
    "E016": "unknown signal quantity",
    "E017": "unknown muscle",
    "E018": "unknown foot",
    "E019": "unknown input channel",
    "E020": "duplicate definition",
    "E021": "argument given twice",
    "E022": "duplicate synapse",
    "E030": "too many arguments",
    "E031": "missing argument",
    "E032": "unknown keyword argument",
    "E033": "slot never defined",
    "E034": "not a slot",
    "E035": "wrong kind of argument",
    "E040": "unit mismatch",
    "E041": "dimension mismatch in an expression",
    "E042": "argument of a function must be dimensionless",
    "E043": "ODE right-hand side has the wrong dimension",
    "E044": "bad dimension",
    "E045": "output must be dimensionless",
    "E046": "condition expected",
    "E047": "a value that is not a finite number",
    "E048": "defaults that refer to each other",
    "E049": "a parameter outside its kind's domain",
    "E050": "recursive template",
    "E051": "import not found",
    "E052": "no circuit",
    "E053": "modules nested too deeply",
    "E054": "circuit too large",
    "E055": "a record pattern that matches nothing, or `record` outside a circuit",
    "E060": "weight sign not accepted by the target",
    "E061": "ambiguous input channel",
    "E062": "kind needs a signal / signal where a number is expected",
    "E070": "ODE for an undeclared state",
    "E071": "assignment to something that is not a state",
    "E072": "kind has no output",
    "E073": "two ODEs for one state",
    "E074": "synergy module declares no phase or gate",
    "E075": "synergy without a moss declaration",
    "E076": "muscle has no motor neuron",
    "E077": "synergy parts incomplete",
    "E078": "unknown state",
    "E080": "unknown body name (binding)",
    "E089": "bad --dump",
    "E090": "bad --set",
    "E091": "bad input file",
    "E092": "file not found",
    "E093": "a symbol's default cannot be evaluated",
    "E094": "a weight's sign is not accepted by its target (at run time)",
    "E095": "bad --dt or --duration",
    "E096": "the simulation diverged",
    "E097": "bad overrides file of a circuit's `set`",
    # npgc export --lems (npgdsl/export/lems.py, docs/exchange.md)
    "E100": "a signal cannot be exported to LEMS",
    "E101": "an expression with no LEMS form",
    "E102": "the order of clamps and resets cannot be kept in LEMS",
}


@dataclass(frozen=True)
class Diagnostic:
    code: str
    message: str
    span: Span | None
    hint: str | None = None
    notes: tuple[tuple[str, Span | None], ...] = field(default_factory=tuple)
    severity: str = "error"

    def headline(self) -> str:
        where = f"{self.span.path}:{self.span.line}:{self.span.col}: " if self.span else ""
        return f"{where}{self.severity}[{self.code}]: {self.message}"


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    cands = sorted(set(candidates))
    best = difflib.get_close_matches(name, cands, n=1, cutoff=0.6)
    if not best:
        lower = {c.lower(): c for c in cands}
        if name.lower() in lower:
            best = [lower[name.lower()]]
    return f"did you mean '{best[0]}'?" if best else None


QUOTED_SUFFIXES = (".circuit", ".yaml", ".yml")  # files whose lines a diagnostic may quote
_WIDE = 120  # a longer source line is shown as a window around the caret


def _shown(text: str) -> str:
    """A source line as printed: tabs to 4 columns, other control characters as spaces."""
    out = []
    for ch in text:
        if ch == "\t":
            out.append(" " * (4 - len("".join(out)) % 4))
        elif ch < " " or ch in "\x7f\x85\u2028\u2029":
            out.append(" ")
        else:
            out.append(ch)
    return "".join(out)


def _caret_lines(span: Span, source: str | None) -> list[str]:
    if source is None:
        return []
    lines = source.split("\n")  # lines as the parser counts them (\f or U+2028 do not end one)
    if not (1 <= span.line <= len(lines)):
        return []
    raw = lines[span.line - 1].rstrip("\r")
    col = max(1, min(span.col, len(raw) + 1))
    end = col + 1
    if span.end_line == span.line and span.end_col and span.end_col > span.col:
        end = min(span.end_col, len(raw) + 1)
    start = len(_shown(raw[: col - 1]))  # caret columns in the printed line
    stop = max(start + 1, len(_shown(raw[: max(end, col + 1) - 1])))
    text = _shown(raw)
    if len(text) > _WIDE:
        lo = max(0, min(start - _WIDE // 2, len(text) - _WIDE))
        hi = lo + _WIDE
        text = ("..." if lo else "") + text[lo:hi] + ("..." if hi < len(text) else "")
        shift = lo - (3 if lo else 0)
        start, stop = start - shift, min(stop - shift, len(text))
    gutter = f"{span.line:>5} | "
    pad = " " * (len(gutter) - 2) + "| "
    return [gutter + text, pad + " " * start + "^" * max(1, stop - start)]


def render(diag: Diagnostic, sources: Mapping[str, str] | None = None) -> str:
    """The full text of a diagnostic: headline, source line with caret, help."""
    sources = sources or {}
    out = [diag.headline()]
    if diag.span is not None:
        src = sources.get(diag.span.path)
        if src is None and diag.span.path.endswith(QUOTED_SUFFIXES):
            try:
                with open(diag.span.path, encoding="utf-8") as f:
                    src = f.read()
            except (OSError, UnicodeDecodeError):  # not a text file: no line to quote
                src = None
        out.extend(_caret_lines(diag.span, src))
    for note, span in diag.notes:
        if span is not None:
            out.append(f"note: {note} ({span.path}:{span.line}:{span.col})")
        else:
            out.append(f"note: {note}")
    if diag.hint:
        out.append(f"help: {diag.hint}")
    return "\n".join(out)


def display_path(path: str) -> str:
    """One name per file: relative to the working directory when inside it."""
    real = os.path.realpath(path)
    try:
        rel = os.path.relpath(real)
    except ValueError:  # pragma: no cover - other drive on Windows
        return real
    return real if rel.startswith("..") else rel
