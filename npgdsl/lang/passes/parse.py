"""Pass parse: the files named and their imports -> syntax trees (grammar/npgdsl.lark).

All file reading of the front end happens here."""
from __future__ import annotations

import os
import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from ... import model as M
from ... import syntax as S
from ...diagnostics import Diagnostic, did_you_mean, display_path
from ...resources import circuits_dir

def parse_file(text: str, path: str) -> tuple[S.SourceFileTree | None, tuple[Diagnostic, ...]]:
    """One file's syntax tree: (tree, ()) or (None, diagnostics). A file parsed before with
    the same text comes from the user cache (``npgdsl.treecache``; lark is then not even
    imported), any other from the parser (``npgdsl.parser``)."""
    from ... import treecache

    items = treecache.load(text, path)
    if items is not None:
        return S.SourceFileTree(path=path, text=text, items=items), ()
    from ...parser import parse_text

    tree, diags = parse_text(text, path)
    if tree is not None:
        treecache.store(text, path, tree.items)
    return tree, diags


@dataclass(frozen=True)
class Parsed:
    files: tuple[S.SourceFileTree, ...]
    roots: tuple[str, ...]  # the files the user named
    # each `set "FILE"` statement (set_file_key) -> (shown path, sha256, entries) or its Diagnostic
    set_files: dict = field(default_factory=dict)
    # every path the pass looked at on disk, in order: (absolute path, sha256 of its bytes, or
    # None where no file was found: an import's first place to look). The result of the
    # passes is a function of these (and the compiler): npgdsl.checkcache keeps it by them.
    # None when a text came from ``sources`` (an editor's buffer) or a file could not be read.
    inputs: tuple[tuple[str, str | None], ...] | None = ()


def _read(path: str) -> tuple[str | None, str | None, tuple[int, int] | None]:
    """(text, None, None), or (None, why it cannot be read, (line, col) of a byte that is not UTF-8)."""
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_SOURCE_BYTES + 1)
    except IsADirectoryError:
        return None, "is a folder, not a file", None
    except OSError as e:
        return None, e.strerror or str(e), None
    if len(data) > MAX_SOURCE_BYTES:
        return None, f"larger than {MAX_SOURCE_BYTES // 1_000_000} MB", None
    try:
        return data.decode("utf-8"), None, None
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        return None, f"not UTF-8 text (byte 0x{data[e.start]:02x})", (line, col)


MAX_SOURCE_BYTES = 50_000_000


def _is_file(p: Path) -> bool:
    try:
        return p.is_file()
    except (OSError, ValueError):  # a name too long for the system, a NUL byte
        return False


def resolve_import(target: str, importer: str, misses: list | None = None) -> str | None:
    """An import is looked up beside the importing file, then in the library (circuits/).
    The places looked at that hold no file are appended to ``misses`` (if given)."""
    cands = [Path(importer).parent / target, circuits_dir() / target]
    for c in cands:
        if _is_file(c):
            return display_path(str(c))
        if misses is not None:
            misses.append(str(c))
    return None


def _sha(text: str) -> str:
    """The sha256 of a file's bytes, from its text (UTF-8 decodes and encodes back exactly)."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def parse_pass(paths: Sequence[str], sources: dict[str, str] | None = None) -> tuple[Parsed, tuple[Diagnostic, ...]]:
    sources = dict(sources or {})
    diags: list[Diagnostic] = []
    files: list[S.SourceFileTree] = []
    seen: set[str] = set()
    roots = []
    set_files: dict = {}
    inputs: list[tuple[str, str | None]] | None = []

    def load(path: str, span: M.Span | None):
        nonlocal inputs
        key = os.path.realpath(path)
        if key in seen:
            return
        seen.add(key)
        text = sources.get(path, sources.get(os.path.normpath(path)))
        path = display_path(path) if text is None else path
        why = at = None
        if text is not None:
            inputs = None  # a buffer, not a file: nothing on disk says what was checked
        else:
            text, why, at = _read(path)
            if inputs is not None:
                if text is None:
                    inputs = None
                else:
                    inputs.append((os.path.abspath(path), _sha(text)))
        if text is None:
            shown = path if len(path) <= 200 else path[:100] + "..." + path[-40:]
            if span is None:
                exists = os.path.lexists(path) if len(path) < 4096 else False
                where = M.Span(path=path, line=at[0], col=at[1]) if at else None
                diags.append(Diagnostic("E092", f"cannot read file '{shown}': {why}", where,
                                        "check the path" if not exists else
                                        "save the circuit file as UTF-8" if at else None))
            else:
                diags.append(Diagnostic("E091", f"cannot read imported file '{shown}': {why}", span,
                                        "an imported circuit file is UTF-8 text" if "UTF-8" in (why or "")
                                        else None))
            return
        tree, d = parse_file(text, path)
        diags.extend(d)
        if tree is None:
            return
        files.append(tree)
        for item in tree.items:
            if isinstance(item, S.ModuleDecl):
                for st in item.body:
                    if isinstance(st, S.MSetFile):
                        got = set_files[set_file_key(st)] = read_set_file_statement(st)
                        if inputs is not None:
                            found = _set_file_path(st)
                            inputs.append((os.path.abspath(found), got[1] if isinstance(got, tuple) else None))
        for item in tree.items:
            if isinstance(item, S.ImportDecl):
                if not item.target.endswith(".circuit"):
                    diags.append(Diagnostic("E051", "an import names a .circuit file", item.span,
                                            f"write `import \"{Path(item.target[:200]).stem}.circuit\"`"))
                    continue
                misses: list[str] = []
                found = resolve_import(item.target, path, misses)
                if inputs is not None:
                    inputs.extend((os.path.abspath(m), None) for m in misses)
                if found is None:
                    lib = sorted(str(p.relative_to(circuits_dir())) for p in circuits_dir().rglob("*.circuit"))
                    hint = did_you_mean(item.target, lib)
                    target = item.target if len(item.target) <= 200 else item.target[:100] + "..."
                    diags.append(Diagnostic(
                        "E051", f"import not found: '{target}' (looked beside {path} and in the library {circuits_dir()})",
                        item.span, hint))
                else:
                    load(found, item.span)

    for p in paths:
        roots.append(os.path.realpath(p))
        load(p, None)
    return Parsed(tuple(files), tuple(roots), set_files, tuple(inputs) if inputs is not None else None), tuple(diags)


def set_file_key(st: S.MSetFile) -> tuple[str, int, int]:
    return (st.span.path, st.span.line, st.span.col)


def _set_file_path(st: S.MSetFile) -> Path:
    p = Path(st.target)
    return p if p.is_absolute() else Path(st.span.path).parent / p


def read_set_file_statement(st: S.MSetFile):
    """Read the overrides file of one `set "FILE"` statement (relative to its circuit file):
    (shown path, sha256, entries), or the Diagnostic (E092 not found, E097 a bad file)."""
    from ...errors import UserError
    from ...io.setfile import read_set_file

    found = _set_file_path(st)
    if not found.is_file():
        return Diagnostic("E092", f"overrides file not found: '{st.target}' (looked beside {st.span.path})",
                          st.span, "the path is relative to this circuit file")
    try:
        entries = read_set_file(found, "E097", "E097")
        sha = hashlib.sha256(found.read_bytes()).hexdigest()
    except UserError as e:
        return Diagnostic("E097", e.message, st.span, e.hint)
    except OSError as e:
        return Diagnostic("E097", f"cannot read overrides file '{st.target}': {e.strerror or e}", st.span)
    return display_path(str(found)), sha, entries
