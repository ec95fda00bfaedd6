"""``npgc lsp``: the language server of the circuit language (LSP over stdio, pygls).

* diagnostics as you type (``didOpen``/``didChange``, full sync): the front
  end's own :func:`~npgdsl.frontend.check_files` on the editor's text (every
  open document is given to it as an in-memory source), so the codes,
  messages and places are those of ``npgc check``; a diagnostic in an
  imported file is published on that file;
* hover on a kind (its equations), a parameter (value, unit, doc comment), a
  signal, a neuron, an instance, a unit ...;
* go to definition across imports (kinds, modules, params, instances and
  slots of the standard library's modules, muscles, states, imports);
* completion of names, members after ``.``, kinds and modules, units after a
  number, dimensions after ``:``;
* document symbols (kinds, modules, circuits, params, parts with their
  parameters, neurons, instances, synergies, muscles and feet).

Positions: the front end's spans are 1-based lines and columns in code
points; LSP's are 0-based, in the negotiated encoding (UTF-16 unless the
client offers another), converted by pygls's position codec.
"""
from __future__ import annotations

import asyncio
import logging
import os
from typing import Iterable

from lsprotocol import types as T
from pygls.lsp.server import LanguageServer
from pygls.uris import from_fs_path, to_fs_path

from .. import __version__
from ..diagnostics import Diagnostic
from ..frontend import CheckResult, check_files, display_path
from ..model import Span
from .index import Def, Index

log = logging.getLogger("npgdsl.lsp")

DEBOUNCE_S = 0.15  # wait this long after a keystroke before checking again

_SEVERITY = {"error": T.DiagnosticSeverity.Error, "warning": T.DiagnosticSeverity.Warning,
             "note": T.DiagnosticSeverity.Information, "info": T.DiagnosticSeverity.Information}

_SYMBOL_KIND = {
    "kind": T.SymbolKind.Class, "module": T.SymbolKind.Module, "circuit": T.SymbolKind.Namespace,
    "param": T.SymbolKind.Constant, "local_param": T.SymbolKind.Constant, "parts": T.SymbolKind.Struct,
    "kind_param": T.SymbolKind.TypeParameter, "module_param": T.SymbolKind.TypeParameter,
    "input": T.SymbolKind.Field, "state": T.SymbolKind.Property, "neuron": T.SymbolKind.Object,
    "instance": T.SymbolKind.Module, "family": T.SymbolKind.Array, "slot": T.SymbolKind.Interface,
    "muscle": T.SymbolKind.EnumMember, "foot": T.SymbolKind.EnumMember, "synergy": T.SymbolKind.Event,
}

_COMPLETION_KIND = {
    "kind": T.CompletionItemKind.Class, "module": T.CompletionItemKind.Module,
    "circuit": T.CompletionItemKind.Module, "param": T.CompletionItemKind.Constant,
    "local_param": T.CompletionItemKind.Constant, "parts": T.CompletionItemKind.Struct,
    "kind_param": T.CompletionItemKind.Variable, "module_param": T.CompletionItemKind.Variable,
    "input": T.CompletionItemKind.Field, "state": T.CompletionItemKind.Property,
    "neuron": T.CompletionItemKind.Variable, "instance": T.CompletionItemKind.Module,
    "family": T.CompletionItemKind.Enum, "slot": T.CompletionItemKind.Interface,
    "muscle": T.CompletionItemKind.EnumMember, "foot": T.CompletionItemKind.EnumMember,
    "synergy": T.CompletionItemKind.Event, "unit": T.CompletionItemKind.Unit,
    "dimension": T.CompletionItemKind.TypeParameter, "function": T.CompletionItemKind.Function,
    "signal": T.CompletionItemKind.Function, "constant": T.CompletionItemKind.Constant,
    "keyword": T.CompletionItemKind.Keyword,
}


def _path_of(uri: str) -> str:
    return to_fs_path(uri) or uri


def _uri_of(path: str) -> str:
    return from_fs_path(os.path.abspath(path)) or path


class CircuitServer(LanguageServer):
    """The server: one :class:`Index` per open document (the last one whose file parsed)."""

    def __init__(self):
        super().__init__("npgc-lsp", __version__, text_document_sync_kind=T.TextDocumentSyncKind.Full)
        self.indexes: dict[str, Index] = {}
        self.published: dict[str, set[str]] = {}  # document uri -> uris it published diagnostics on
        self.pending: dict[str, asyncio.Task] = {}

    # -- text and positions ---------------------------------------------------
    def lines_of(self, path: str, index: Index | None = None) -> list[str]:
        uri = _uri_of(path)
        doc = self.workspace.text_documents.get(uri)
        if doc is not None:
            return doc.lines
        if index is not None:
            for p, txt in index.texts.items():
                if os.path.realpath(p) == os.path.realpath(path):
                    return txt.text.splitlines(keepends=True)
        try:
            with open(path, encoding="utf-8") as f:
                return f.read().splitlines(keepends=True)
        except OSError:
            return []

    def to_range(self, span: Span | None, lines: list[str]) -> T.Range:
        if span is None:
            return T.Range(T.Position(0, 0), T.Position(0, 0))
        start = T.Position(span.line - 1, span.col - 1)
        if span.end_line is not None and span.end_col is not None:
            end = T.Position(span.end_line - 1, span.end_col - 1)
        else:
            end = T.Position(span.line - 1, span.col)  # one character
        codec = self.workspace.position_codec
        return T.Range(codec.position_to_client_units(lines, start), codec.position_to_client_units(lines, end))

    def from_position(self, uri: str, pos: T.Position) -> tuple[int, int, str]:
        """A client position -> (line, col) 1-based in code points, and that line's text."""
        doc = self.workspace.get_text_document(uri)
        lines = doc.lines
        p = self.workspace.position_codec.position_from_client_units(lines, pos)
        text = lines[p.line].rstrip("\r\n") if p.line < len(lines) else ""
        return p.line + 1, p.character + 1, text

    # -- checking -------------------------------------------------------------
    def sources(self) -> dict[str, str]:
        """Every open document's text, under the names the front end may look it up by."""
        out: dict[str, str] = {}
        for uri, doc in self.workspace.text_documents.items():
            path = to_fs_path(uri)
            if path is None:
                continue
            for name in {path, os.path.normpath(path), display_path(path)}:
                out[name] = doc.source
        return out

    def analyse(self, uri: str) -> Index | None:
        doc = self.workspace.text_documents.get(uri)
        if doc is None:
            return None
        path = display_path(_path_of(uri))  # the name `npgc check` would print for it
        sources = self.sources()
        sources[path] = doc.source
        result = check_files([path], sources=sources)
        try:
            index = Index(path, result)
        except Exception:  # noqa: BLE001 - a bug in the lookups must not cost the diagnostics
            log.exception("cannot index %s", path)
            index = Index(path, CheckResult((), result.diagnostics, result.sources, {}))
        if index.root is not None:
            self.indexes[uri] = index
        self.publish(uri, path, result.diagnostics, index)
        return self.indexes.get(uri)

    def publish(self, uri: str, path: str, diags: Iterable[Diagnostic], index: Index):
        real = os.path.realpath(path)
        by_file: dict[str, list[T.Diagnostic]] = {uri: []}
        for d in diags:
            target = uri if d.span is None or os.path.realpath(d.span.path) == real else _uri_of(d.span.path)
            lines = self.lines_of(path if target == uri else d.span.path, index)
            by_file.setdefault(target, []).append(self.to_lsp(d, lines, index))
        for other in self.published.get(uri, set()) - set(by_file):
            self.text_document_publish_diagnostics(T.PublishDiagnosticsParams(uri=other, diagnostics=[]))
        self.published[uri] = {u for u in by_file if u != uri}
        for target, items in by_file.items():
            self.text_document_publish_diagnostics(T.PublishDiagnosticsParams(uri=target, diagnostics=items))

    def to_lsp(self, d: Diagnostic, lines: list[str], index: Index) -> T.Diagnostic:
        message = d.message
        related = []
        for note, span in d.notes:
            if span is not None:
                related.append(T.DiagnosticRelatedInformation(
                    location=T.Location(uri=_uri_of(span.path), range=self.to_range(span, self.lines_of(span.path, index))),
                    message=note))
            else:
                message += f"\nnote: {note}"
        if d.hint:
            message += f"\nhelp: {d.hint}"
        return T.Diagnostic(range=self.to_range(d.span, lines), message=message, code=d.code, source="npgc",
                            severity=_SEVERITY.get(d.severity, T.DiagnosticSeverity.Hint),
                            related_information=related or None)

    def schedule(self, uri: str):
        task = self.pending.pop(uri, None)
        if task is not None:
            task.cancel()

        async def later():
            await asyncio.sleep(DEBOUNCE_S)
            self.pending.pop(uri, None)
            self.analyse(uri)

        self.pending[uri] = asyncio.ensure_future(later())

    def current(self, uri: str) -> Index | None:
        """The index of a document, checked now if an edit is waiting."""
        task = self.pending.pop(uri, None)
        if task is not None:
            task.cancel()
            return self.analyse(uri)
        if uri not in self.indexes:
            return self.analyse(uri)
        return self.indexes.get(uri)

    def importers_of(self, uri: str) -> list[str]:
        real = os.path.realpath(_path_of(uri))
        return [u for u, ix in self.indexes.items()
                if u != uri and u in self.workspace.text_documents
                and any(os.path.realpath(p) == real for p in ix.files)]

    # -- answers --------------------------------------------------------------
    def location(self, d: Def, index: Index) -> T.Location:
        if d.what == "file":
            return T.Location(uri=_uri_of(d.path), range=T.Range(T.Position(0, 0), T.Position(0, 0)))
        return T.Location(uri=_uri_of(d.path), range=self.to_range(d.span, self.lines_of(d.path, index)))

    def symbol(self, s: dict, lines: list[str]) -> T.DocumentSymbol:
        return T.DocumentSymbol(
            name=s["name"], detail=s["detail"], kind=_SYMBOL_KIND.get(s["what"], T.SymbolKind.Variable),
            range=self.to_range(s["range"], lines), selection_range=self.to_range(s["selection"], lines),
            children=[self.symbol(c, lines) for c in s["children"]] or None)


server = CircuitServer()


@server.feature(T.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: CircuitServer, params: T.DidOpenTextDocumentParams):
    ls.analyse(params.text_document.uri)
    for other in ls.importers_of(params.text_document.uri):
        ls.schedule(other)


@server.feature(T.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: CircuitServer, params: T.DidChangeTextDocumentParams):
    uri = params.text_document.uri
    ls.schedule(uri)
    for other in ls.importers_of(uri):
        ls.schedule(other)


@server.feature(T.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: CircuitServer, params: T.DidSaveTextDocumentParams):
    ls.current(params.text_document.uri)


@server.feature(T.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: CircuitServer, params: T.DidCloseTextDocumentParams):
    uri = params.text_document.uri
    task = ls.pending.pop(uri, None)
    if task is not None:
        task.cancel()
    ls.indexes.pop(uri, None)
    for u in ls.published.pop(uri, set()) | {uri}:
        ls.text_document_publish_diagnostics(T.PublishDiagnosticsParams(uri=u, diagnostics=[]))


def _find(ls: CircuitServer, params, look):
    """(the document's index, what ``look(index, line, col)`` finds at a request's position), or
    None before any index or where it finds nothing."""
    index = ls.current(params.text_document.uri)
    if index is None:
        return None
    line, col, _ = ls.from_position(params.text_document.uri, params.position)
    found = look(index, line, col)
    return None if found is None else (index, found)


@server.feature(T.TEXT_DOCUMENT_HOVER)
def hover(ls: CircuitServer, params: T.HoverParams) -> T.Hover | None:
    at = _find(ls, params, Index.hover)
    if at is None:
        return None
    index, (text, span) = at
    return T.Hover(contents=T.MarkupContent(kind=T.MarkupKind.Markdown, value=text),
                   range=ls.to_range(span, ls.lines_of(_path_of(params.text_document.uri), index)))


@server.feature(T.TEXT_DOCUMENT_DEFINITION)
def definition(ls: CircuitServer, params: T.DefinitionParams) -> T.Location | None:
    at = _find(ls, params, Index.definition)
    return None if at is None else ls.location(at[1], at[0])


@server.feature(T.TEXT_DOCUMENT_COMPLETION, T.CompletionOptions(trigger_characters=["."]))
def completion(ls: CircuitServer, params: T.CompletionParams) -> T.CompletionList:
    uri = params.text_document.uri
    index = ls.current(uri) or ls.indexes.get(uri)
    line, col, _ = ls.from_position(uri, params.position)
    items = []
    if index is not None:
        for label, what, detail in index.completions(line, col, ls.workspace.get_text_document(uri).source):
            items.append(T.CompletionItem(label=label, kind=_COMPLETION_KIND.get(what), detail=detail or None))
    return T.CompletionList(is_incomplete=False, items=items)


@server.feature(T.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
def document_symbol(ls: CircuitServer, params: T.DocumentSymbolParams) -> list[T.DocumentSymbol]:
    uri = params.text_document.uri
    index = ls.current(uri)
    if index is None:
        return []
    lines = ls.lines_of(_path_of(uri), index)
    return [ls.symbol(s, lines) for s in index.outline()]


def main() -> None:
    """Serve over stdin/stdout until the client says exit."""
    server.start_io()
