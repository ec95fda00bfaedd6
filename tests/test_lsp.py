"""``npgc lsp``: a real LSP client (pygls's) talks to the server as a subprocess over stdio.

One server for the module (started with ``npgc lsp`` from the repository
root, as an editor would from its workspace): open documents, receive
diagnostics (the same as ``npgc check``'s, file by file), edit to fix them,
hover, go to definition into the standard library, complete, list symbols.
"""
from __future__ import annotations

import asyncio
import os
import re
import subprocess
import sys
from pathlib import Path

import lsprotocol.types as T  # pygls and lsprotocol are dependencies of npgdsl (pyproject.toml)
import pytest
from pygls.lsp.client import BaseLanguageClient
from pygls.uris import from_fs_path, to_fs_path

ROOT = Path(__file__).resolve().parents[1]
NPGC = Path(sys.executable).with_name("npgc")
TIMEOUT = 15.0


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


class Session:
    """A client with a loop of its own, driven synchronously by the tests."""

    def __init__(self):
        self.loop = asyncio.new_event_loop()
        self.client = BaseLanguageClient("npgdsl-tests", "1")
        self.diags: dict[str, list] = {}
        self.changed = asyncio.Condition()
        self.versions: dict[str, int] = {}

        @self.client.feature(T.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        async def _published(params):
            async with self.changed:
                self.diags.setdefault(params.uri, []).append(list(params.diagnostics))
                self.changed.notify_all()

    def run(self, coro):
        return self.loop.run_until_complete(asyncio.wait_for(coro, TIMEOUT))

    def start(self):
        cmd = [str(NPGC), "lsp"] if NPGC.exists() else [sys.executable, "-m", "npgdsl.cli", "lsp"]
        self.run(self.client.start_io(*cmd, cwd=str(ROOT), env=_env()))
        caps = T.ClientCapabilities(text_document=T.TextDocumentClientCapabilities(
            document_symbol=T.DocumentSymbolClientCapabilities(hierarchical_document_symbol_support=True)))
        self.init = self.run(self.client.initialize_async(T.InitializeParams(
            capabilities=caps, root_uri=from_fs_path(str(ROOT)), process_id=os.getpid())))
        self.client.initialized(T.InitializedParams())

    def stop(self):
        try:
            self.run(self.client.shutdown_async(None))
            self.client.exit(None)
            self.run(self._wait_exit())
        finally:
            self.loop.close()

    async def _wait_exit(self):
        server = self.client._server
        if server is not None:
            await server.wait()

    # -- documents
    def count(self, uri: str) -> int:
        return len(self.diags.get(uri, []))

    def wait_diagnostics(self, uri: str, after: int) -> list:
        async def wait():
            async with self.changed:
                await self.changed.wait_for(lambda: self.count(uri) > after)
            return self.diags[uri][-1]

        return self.run(wait())

    def open(self, path: Path, text: str | None = None) -> tuple[str, list]:
        uri = from_fs_path(str(path))
        n = self.count(uri)
        self.versions[uri] = 1
        text = path.read_text() if text is None else text
        self.client.text_document_did_open(T.DidOpenTextDocumentParams(
            T.TextDocumentItem(uri=uri, language_id="circuit", version=1, text=text)))
        return uri, self.wait_diagnostics(uri, n)

    def change(self, uri: str, text: str) -> list:
        n = self.count(uri)
        self.versions[uri] += 1
        self.client.text_document_did_change(T.DidChangeTextDocumentParams(
            T.VersionedTextDocumentIdentifier(uri=uri, version=self.versions[uri]),
            [T.TextDocumentContentChangeWholeDocument(text=text)]))
        return self.wait_diagnostics(uri, n)

    def close(self, uri: str):
        self.client.text_document_did_close(T.DidCloseTextDocumentParams(T.TextDocumentIdentifier(uri)))

    def hover(self, uri, line, char):
        return self.run(self.client.text_document_hover_async(
            T.HoverParams(T.TextDocumentIdentifier(uri), T.Position(line, char))))

    def definition(self, uri, line, char):
        return self.run(self.client.text_document_definition_async(
            T.DefinitionParams(T.TextDocumentIdentifier(uri), T.Position(line, char))))

    def complete(self, uri, line, char):
        r = self.run(self.client.text_document_completion_async(
            T.CompletionParams(T.TextDocumentIdentifier(uri), T.Position(line, char))))
        items = r.items if isinstance(r, T.CompletionList) else r
        return {i.label: i for i in items}

    def symbols(self, uri):
        return self.run(self.client.text_document_document_symbol_async(
            T.DocumentSymbolParams(T.TextDocumentIdentifier(uri))))


@pytest.fixture(scope="module")
def lsp():
    s = Session()
    s.start()
    yield s
    s.stop()


def _pos(text: str, needle: str, nth: int = 0, offset: int = 0) -> tuple[int, int]:
    """The 0-based (line, character) of the nth occurrence of needle (+ offset characters)."""
    i = -1
    for _ in range(nth + 1):
        i = text.index(needle, i + 1)
    i += offset
    line = text.count("\n", 0, i)
    return line, i - (text.rfind("\n", 0, i) + 1)


def _def_line(path: Path, pattern: str) -> int:
    """The 0-based line of the first line of path matching pattern."""
    for k, line in enumerate(path.read_text().splitlines()):
        if re.search(pattern, line):
            return k
    raise AssertionError(f"{pattern!r} not in {path}")


# ----------------------------------------------------------------------------


def test_initialize_advertises_the_features(lsp):
    caps = lsp.init.capabilities
    assert caps.hover_provider and caps.definition_provider and caps.document_symbol_provider
    assert caps.completion_provider is not None and "." in caps.completion_provider.trigger_characters
    assert caps.text_document_sync.change == T.TextDocumentSyncKind.Full
    assert lsp.init.server_info.name == "npgc-lsp"


def test_diagnostics_are_npgc_checks_for_every_invalid_fixture(lsp):
    """Each invalid fixture: the server's diagnostics are `npgc check`'s (code, message, line, column)."""
    files = sorted((ROOT / "tests" / "fixtures" / "invalid").glob("*.circuit"))
    assert len(files) > 40
    rel = [str(f.relative_to(ROOT)) for f in files]
    r = subprocess.run([str(NPGC), "check", *rel] if NPGC.exists() else
                       [sys.executable, "-m", "npgdsl.cli", "check", *rel],
                       cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 1
    expected: dict[str, list[str]] = {}
    for line in r.stderr.splitlines():
        m = re.match(r"^(\S+\.circuit):(\d+):(\d+): (\w+)\[(\w+)\]: (.*)$", line)
        if m:
            expected.setdefault(m.group(1), []).append(line)
    assert set(expected) == set(rel)  # every invalid fixture has a diagnostic at a place
    for f, name in zip(files, rel):
        uri, diags = lsp.open(f)
        got = []
        for d in diags:
            message = re.split(r"\n(?:help|note): ", d.message)[0]
            sev = {T.DiagnosticSeverity.Error: "error", T.DiagnosticSeverity.Warning: "warning"}[d.severity]
            got.append(f"{name}:{d.range.start.line + 1}:{d.range.start.character + 1}: {sev}[{d.code}]: {message}")
            assert d.source == "npgc"
        assert got == expected.get(name, []), name
        # the fixture's own expectation: "# expect: CODE at LINE:COL"
        want = re.search(r"# expect: (E\d+) at (\d+):(\d+)", f.read_text())
        if want:
            code, line, col = want.group(1), int(want.group(2)), int(want.group(3))
            assert any(d.code == code and d.range.start == T.Position(line - 1, col - 1) for d in diags), name
        lsp.close(uri)


def test_an_edit_that_fixes_the_error_clears_the_diagnostics(lsp):
    path = ROOT / "tests" / "fixtures" / "invalid" / "E010_unknown_name.circuit"
    text = path.read_text()
    uri, diags = lsp.open(path)
    assert [d.code for d in diags] == ["E010"]
    (d,) = diags
    line, char = _pos(text, "bb 1.0")
    assert d.range == T.Range(T.Position(line, char), T.Position(line, char + 2))
    assert d.severity == T.DiagnosticSeverity.Error
    assert "unknown name 'bb'" in d.message and "did you mean 'b'?" in d.message
    # an unsaved edit: fixed
    assert lsp.change(uri, text.replace("a -> bb 1.0", "a -> b 1.0")) == []
    # and broken again, differently: a syntax error where the weight is missing
    diags = lsp.change(uri, text.replace("a -> bb 1.0", "a -> b"))
    assert [d.code for d in diags] == ["E001"]
    assert diags[0].range.start.line == text.splitlines().index("}")
    lsp.close(uri)


def test_an_untitled_document_is_checked_too(lsp):
    uri = "untitled:Untitled-1"
    n = lsp.count(uri)
    lsp.versions[uri] = 1
    lsp.client.text_document_did_open(T.DidOpenTextDocumentParams(T.TextDocumentItem(
        uri=uri, language_id="circuit", version=1,
        text='import "std/neurons.circuit"\ncircuit C {\n    a = Interneuorn(0.1, 1, 10 ms)\n}\n')))
    (d,) = lsp.wait_diagnostics(uri, n)
    assert d.code == "E011" and d.range.start == T.Position(2, 8) and "did you mean 'Interneuron'?" in d.message
    assert lsp.change(uri, 'import "std/neurons.circuit"\ncircuit C {\n    a = Interneuron(0.1, 1, 10 ms)\n}\n') == []
    lsp.close(uri)


def test_columns_are_utf16_code_units(lsp, tmp_path):
    """The front end counts code points; LSP (by default) UTF-16 units: an emoji before an error is two."""
    text = 'import "std/neurons.circuit"\ncircuit C {\n    a = Tonic(1)  set "\u00e9\U0001F600.yaml"  a -> bb 1\n}\n'
    uri, diags = lsp.open(tmp_path / "wide.circuit", text)
    (d,) = [d for d in diags if d.code == "E010"]
    col = text.splitlines()[2].index("bb")  # code points
    assert d.range == T.Range(T.Position(2, col + 1), T.Position(2, col + 3))
    # a position from the client is in UTF-16 units too: just after `a` (read as code points: the '-')
    h = lsp.hover(uri, 2, col + 1 - 4)
    assert h is not None and "neuron** `a` in `C`" in h.contents.value
    lsp.close(uri)


def test_an_unsaved_imported_file_is_checked_from_the_editor(lsp, tmp_path):
    lib = tmp_path / "lib.circuit"
    main = tmp_path / "main.circuit"
    lib.write_text("kind K(tau: time) {\n    state x = 0\n    d(x)/dt = -x / tau\n    output x\n}\n")
    main.write_text('import "lib.circuit"\ncircuit C {\n    k = K(10 ms)\n}\n')
    lib_uri, diags = lsp.open(lib)
    assert diags == []
    main_uri, diags = lsp.open(main)
    assert diags == []
    # break the library in the editor (not on disk): the importer's check reports it in the library
    n = lsp.count(lib_uri)
    lsp.change(lib_uri, lib.read_text().replace("d(x)/dt = -x / tau", "d(x)/dt = -x"))
    diags = lsp.wait_diagnostics(lib_uri, n)
    while not diags:
        diags = lsp.wait_diagnostics(lib_uri, lsp.count(lib_uri))
    assert [d.code for d in diags] == ["E043"]
    assert diags[0].range.start.line == 2
    lsp.close(main_uri)
    lsp.close(lib_uri)


def test_hover_on_a_kind_shows_its_equations(lsp):
    path = ROOT / "examples" / "hopf.circuit"
    text = path.read_text()
    uri, diags = lsp.open(path)
    assert diags == []
    h = lsp.hover(uri, *_pos(text, "Hopf(mu = 1"))
    value = h.contents.value
    assert h.contents.kind == T.MarkupKind.Markdown
    assert "kind** `Hopf`(mu, omega: frequency, alpha: frequency)" in value
    assert "d(x)/dt = alpha * (mu + drive - x^2 - y^2) * x - omega * y" in value
    assert "`x`: forward Euler" in value  # not affine: the integration the compiler picks
    line, char = _pos(text, "Hopf(mu = 1")
    assert h.range == T.Range(T.Position(line, char), T.Position(line, char + 4))
    # a standard kind, defined in an imported file
    h = lsp.hover(uri, *_pos(text, "Tonic(0.5)"))
    assert "kind** `Tonic`(level)" in h.contents.value and "output level" in h.contents.value
    assert "std/neurons.circuit" in h.contents.value
    # a kind's parameter, in its equations
    h = lsp.hover(uri, *_pos(text, "omega * y"))
    assert "parameter** `omega: frequency` of kind `Hopf` (argument 2)" in h.contents.value
    lsp.close(uri)


def test_hover_on_params_and_signals(lsp):
    path = ROOT / "circuits" / "hindlegs.circuit"
    text = path.read_text()
    uri, diags = lsp.open(path)
    assert diags == []
    # a param where it is used: its value with its unit, and its doc comment
    h = lsp.hover(uri, *_pos(text, "tau = fb_tau", offset=6))
    v = h.contents.value
    assert "`fb_tau = 5 ms`" in v and "value: 0.005 s (a time (s))" in v
    assert "the time constant of the Table 5 feedback sensory neurons" in v
    # a dimensionless one
    v = lsp.hover(uri, *_pos(text, "gate moss_gate", offset=5)).contents.value
    assert "`moss_gate = -2.0`" in v and "value: -2 (a dimensionless number)" in v
    # a signal: its meaning, dimension, muscle and the circuit's signals
    v = lsp.hover(uri, *_pos(text, "force(Sol)")).contents.value
    assert "signal** `force(Sol)`" in v and "dimension: N" in v
    assert "`LH.Sol.force`, `RH.Sol.force`" in v
    v = lsp.hover(uri, *_pos(text, "contact(foot)")).contents.value
    assert "signal** `contact(foot)`" in v and "foot `foot` of leg module `HindLeg`" in v
    # a quantity's unit
    v = lsp.hover(uri, *_pos(text, "50 ms", offset=3)).contents.value
    assert "unit** `ms` = 0.001 s" in v and "`50 ms` = 0.05 s (a time (s))" in v
    v = lsp.hover(uri, *_pos(text, "0.007/N")).contents.value
    assert "`0.007/N` = 0.007 1/N" in v
    # a module parameter through a keyword argument
    v = lsp.hover(uri, *_pos(text, "NPG(ti = ti, ip_drive", offset=13)).contents.value
    assert "parameter** `ip_drive = 2.71` of module `NPG`" in v
    lsp.close(uri)


def test_definition_goes_into_the_standard_library(lsp):
    path = ROOT / "circuits" / "hindlegs.circuit"
    text = path.read_text()
    npg = ROOT / "circuits" / "std" / "npg.circuit"
    neurons = ROOT / "circuits" / "std" / "neurons.circuit"
    uri, _ = lsp.open(path)

    def where(needle, offset=0, nth=0):
        loc = lsp.definition(uri, *_pos(text, needle, nth, offset))
        assert loc is not None, needle
        loc = loc[0] if isinstance(loc, list) else loc
        return Path(to_fs_path(loc.uri)).resolve(), loc.range

    # a module, an instance inside it, a slot of the instance's module
    f, r = where("NPG(ti")
    assert f == npg.resolve() and r.start.line == _def_line(npg, r"^module NPG\b")
    assert r.start.character == len("module ")
    f, r = where("npg.extensor.PF", offset=4)
    assert f == npg.resolve() and r.start.line == _def_line(npg, r"^\s*extensor\s*=")
    f, r = where("npg.extensor.PF", offset=13)
    assert f == npg.resolve() and r.start.line == _def_line(npg, r"^\s*slot PF")
    # a kind of the library, and a state of it through an instance path
    f, r = where("Sensory(length(IP)")
    assert f == neurons.resolve() and r.start.line == _def_line(neurons, r"^kind Sensory\b")
    f, r = where("LH.npg.extensor.H.xp", offset=len("LH.npg.extensor.H."))
    assert f == neurons.resolve() and r.start.line == _def_line(neurons, r"^kind Interneuron") + 2
    # a param of this file, the parts of moss.circuit, an import
    f, r = where("tau = fb_tau", offset=6)
    assert f == path.resolve() and r.start.line == _def_line(path, r"^param fb_tau")
    f, r = where("moss PaperMOSS", offset=5)
    assert f.name == "moss.circuit" and r.start.line == _def_line(f, r"^parts PaperMOSS")
    f, r = where('import "std/npg.circuit"', offset=10)
    assert f == npg.resolve() and r.start.line == 0
    # a muscle named in a signal
    f, r = where("length(IP)", offset=7)
    assert f == path.resolve() and r.start.line == _def_line(path, r"^\s*muscles IP")
    lsp.close(uri)


def test_completion_of_names_members_kinds_and_units(lsp, tmp_path):
    path = tmp_path / "scratch.circuit"  # never saved: the editor's text only
    text = ('import "std/neurons.circuit"\nimport "std/npg.circuit"\n\n'
            "param drive_level = 1.5  # the tonic level\n\n"
            "circuit C {\n    ti = Tonic(drive_level)\n    npg = NPG(ti = ti)\n"
            "    npg.extensor.PF = Tonic(0)\n    npg.extensor.NF = Tonic(0)\n"
            "    npg.flexor.PF = Tonic(0)\n    npg.flexor.NF = Tonic(0)\n}\n")
    uri, diags = lsp.open(path, text)
    assert diags == []
    line = text.splitlines().index("}")
    # the editor's text as the user types: a member after '.'
    typing = text.replace("\n}\n", "\n    x = Interneuron(0.1, 1, 10 m)\n    npg.\n}\n")
    lsp.change(uri, typing)  # (not valid: the last good analysis still answers)
    items = lsp.complete(uri, line + 1, len("    npg."))
    assert {"extensor", "flexor"} <= set(items) and "ti" not in items
    items = lsp.complete(uri, line, len("    x = Interneuron(0.1, 1, 10 m"))
    assert {"ms", "m", "cm", "s", "N", "deg"} <= set(items)
    assert items["ms"].kind == T.CompletionItemKind.Unit and items["ms"].detail == "0.001 s"
    assert "Tonic" not in items
    # names in the circuit: neurons, params, kinds, modules, signals
    items = lsp.complete(uri, line, len("    "))
    assert {"ti", "npg", "drive_level", "Interneuron", "Tonic", "NPG", "PhaseModule", "length"} <= set(items)
    assert items["Interneuron"].kind == T.CompletionItemKind.Class
    assert items["NPG"].kind == T.CompletionItemKind.Module
    assert items["drive_level"].kind == T.CompletionItemKind.Constant
    lsp.close(uri)


def test_completion_of_members_of_an_instance(lsp, tmp_path):
    path = tmp_path / "members.circuit"
    text = ('import "std/neurons.circuit"\nimport "std/npg.circuit"\n'
            "circuit C {\n    ti = Tonic(1)\n    npg = NPG(ti = ti)\n"
            "    npg.extensor.PF = Tonic(0)\n    npg.extensor.NF = Tonic(0)\n"
            "    npg.flexor.PF = Tonic(0)\n    npg.flexor.NF = Tonic(0)\n"
            "    init npg.extensor.H.xp = 1\n}\n")
    uri, diags = lsp.open(path, text)
    assert diags == []
    line, char = _pos(text, "init npg.extensor.H.xp", offset=len("init npg.extensor."))
    items = lsp.complete(uri, line, char)
    assert {"H", "Q", "T1", "T2", "IP", "PF", "NF"} <= set(items)
    assert items["PF"].kind == T.CompletionItemKind.Interface  # a slot
    line, char = _pos(text, "init npg.extensor.H.xp", offset=len("init npg.extensor.H."))
    items = lsp.complete(uri, line, char)
    assert set(items) == {"xp", "xm", "exc", "inh"}  # a neuron's states and inputs
    lsp.close(uri)


def test_document_symbols(lsp):
    path = ROOT / "circuits" / "hindlegs.circuit"
    text = path.read_text()
    uri, _ = lsp.open(path)
    syms = lsp.symbols(uri)
    top = {s.name: s for s in syms}
    assert list(top) == ["moss_gate", "fb_tau", "ip_drive", "hind_drive", "hind_k_support", "hind_k_touchdown",
                         "hind_k_high", "hind_k_support_high", "hind_k_touchdown_high", "hind_retract",
                         "hind_drive_top", "hind_top_offset", "hind_hold", "hind_swing_ip", "hind_land",
                         "hind_land_delay", "hind_push_top", "hind_retract_top", "hind_aep_top", "hind_touchdown_top",
                         "hind_pb_top", "HindLeg", "HindLegs"]
    assert top["fb_tau"].kind == T.SymbolKind.Constant
    leg = top["HindLeg"]
    assert leg.kind == T.SymbolKind.Module and top["HindLegs"].kind == T.SymbolKind.Namespace
    kids = {c.name: c for c in leg.children}
    assert {"ti", "npg", "mn", "touch", "liftoff", "swing", "touchdown", "stance", "IP", "foot"} <= set(kids)
    assert kids["ti"].kind == T.SymbolKind.Object and kids["ti"].detail == "neuron: Tonic"
    assert kids["npg"].kind == T.SymbolKind.Module and kids["npg"].detail == "instance: NPG"
    # the module's range is its whole block; the selection is its name
    lines = text.splitlines()
    assert leg.range.start.line == _def_line(path, r"^module HindLeg") and lines[leg.range.end.line].startswith("}")
    assert leg.selection_range.start == T.Position(leg.range.start.line, len("module "))
    for c in leg.children:
        assert leg.range.start <= c.range.start and c.range.end <= leg.range.end
        assert c.range.start <= c.selection_range.start and c.selection_range.end <= c.range.end
    lsp.close(uri)
    # a library file: its kinds with their parameters, states and inputs
    neurons = ROOT / "circuits" / "std" / "neurons.circuit"
    uri, _ = lsp.open(neurons)
    top = {s.name: s for s in lsp.symbols(uri)}
    assert {"Interneuron", "Sensory", "MotorNeuron", "Tonic"} <= set(top)
    assert top["Interneuron"].kind == T.SymbolKind.Class
    assert [c.name for c in top["Interneuron"].children] == ["theta", "gain", "tau", "exc", "inh", "xp", "xm"]
    lsp.close(uri)


def test_the_server_imports_only_the_language_side():
    code = ("import sys, npgdsl.lsp.server\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[:2] in (['npgdsl','body'], ['npgdsl','sweep'],"
            " ['npgdsl','cli']))\nprint(bad); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stdout + r.stderr


# ----------------------------------------------------------------------------
# The lookups in process, on every file of the project (no protocol)


def _project_circuits() -> list[Path]:
    return sorted(ROOT.glob("circuits/**/*.circuit")) + sorted(ROOT.glob("examples/*.circuit")) + \
        sorted((ROOT / "tests" / "fixtures" / "valid").rglob("*.circuit"))


def test_every_name_of_every_circuit_answers_hover_and_definition():
    """Every name of every project circuit names its declaration (the invalid fixtures are indexed by the
    server in the diagnostics test above)."""
    from npgdsl.frontend import check_files, display_path
    from npgdsl.lsp.index import Index

    resolved = 0
    for f in _project_circuits():
        path = display_path(str(f))
        index = Index(path, check_files([path]))
        assert index.outline()
        for o in index.occurrences:
            index.hover(o.span.line, o.span.col)
            d = index.definition(o.span.line, o.span.col)
            if o.what in ("def", "ref"):
                assert d is not None, (path, o)
                resolved += 1
                assert d.name == o.text or o.what == "def", (path, o)
                # the definition's span is the name, written in its file
                lines = Path(d.path).read_text().splitlines()
                assert lines[d.span.line - 1][d.span.col - 1:].startswith(d.name), (path, o, d)
            elif o.what in ("unit", "signal", "function", "dimension", "constant"):
                assert index.hover(o.span.line, o.span.col) is not None, (path, o)
    assert resolved > 1400, resolved


def test_a_document_being_typed_never_breaks_the_lookups():
    """hindlegs.circuit cut anywhere (as while typing): check, index, complete, hover at the cut."""
    from npgdsl.frontend import check_files
    from npgdsl.lsp.index import Index

    path = "circuits/hindlegs.circuit"
    full = (ROOT / path).read_text()
    last_good = None
    for cut in range(0, len(full), 97):
        text = full[:cut]
        result = check_files([path], sources={path: text})
        index = Index(path, result)
        if index.root is not None:
            last_good = index
        use = index if index.root is not None else last_good
        if use is None:
            continue
        line = text.count("\n") + 1
        col = len(text) - (text.rfind("\n") + 1) + 1
        items = use.completions(line, col, text)
        before = text[text.rfind("\n") + 1:]
        # after a dotted prefix with only a stale index (the cut text does not parse), the members of
        # an instance defined after that index's text cannot be known: nothing is a fair answer
        stale_dotted = index.root is None and re.search(r"\w\.\w*$", before)
        if not stale_dotted:
            assert bool(items) == ("#" not in before and before.count('"') % 2 == 0), (cut, before)
        use.hover(line, col)
        use.definition(line, col)
        use.outline()
