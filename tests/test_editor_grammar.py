"""The VS Code package (editors/vscode/): its TextMate grammar on every project circuit, its extension.

The grammar is run by VS Code's own engine (the npm packages vscode-textmate
and vscode-oniguruma, installed by ``npm ci`` from the committed
package-lock.json into a folder of this test's own): every token that is not
whitespace gets a scope besides ``source.circuit``, none gets an
``invalid.*`` scope, and its reading agrees with the language's lexer
(grammar/npgdsl.lark): each quantity, number, string, d(x)/dt and comment of
the file is scoped as one. Skipped, with the reason, where node or npm is
missing.
"""
from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from lark import Token

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "editors" / "vscode"
GRAMMAR = PKG / "syntaxes" / "circuit.tmLanguage.json"


def project_circuits() -> list[Path]:
    files = sorted(ROOT.glob("circuits/**/*.circuit")) + sorted(ROOT.glob("examples/*.circuit")) + \
        sorted((ROOT / "tests" / "fixtures" / "valid").rglob("*.circuit"))
    assert len(files) > 50
    return files


@pytest.fixture(scope="module")
def node_modules(tmp_path_factory) -> Path:
    node, npm = shutil.which("node"), shutil.which("npm")
    if node is None or npm is None:
        pytest.skip("node and npm are needed to run the TextMate engine (vscode-textmate)")
    d = tmp_path_factory.mktemp("vscode-npm")
    for f in ("package.json", "package-lock.json"):
        shutil.copy(PKG / f, d / f)
    r = subprocess.run([npm, "ci", "--no-audit", "--no-fund", "--ignore-scripts"], cwd=d,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (d / "node_modules" / "vscode-textmate").is_dir()
    return d


@pytest.fixture(scope="module")
def tokens(node_modules, tmp_path_factory) -> dict[str, list[dict]]:
    out = tmp_path_factory.mktemp("tokens") / "tokens.json"
    files = [str(f.relative_to(ROOT)) for f in project_circuits()]
    r = subprocess.run(["node", str(PKG / "test" / "grammar.test.js"), "--modules", str(node_modules),
                        "--json", str(out), *files], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(rf"^{len(files)} passed, 0 failed$", r.stdout, re.M), r.stdout
    by_file: dict[str, list[dict]] = {}
    for t in json.loads(out.read_text()):
        by_file.setdefault(t["file"], []).append(t)
    assert set(by_file) == set(files)
    return by_file


def test_every_token_of_every_project_circuit_is_scoped_and_none_is_invalid(tokens):
    for name, toks in tokens.items():
        lines = [ln.rstrip("\r") for ln in (ROOT / name).read_text().split("\n")]
        for t in toks:
            text = lines[t["line"]][t["start"]:t["end"]]
            if not text.strip():
                continue
            assert len(t["scopes"]) >= 2 and t["scopes"][0] == "source.circuit", (name, t, text)
            assert not any(s.startswith("invalid") for s in t["scopes"]), (name, t, text)


def _scopes_over(toks: list[dict], line: int, start: int, end: int) -> list[list[str]]:
    """The scopes of the non-blank TextMate tokens that cover [start, end) of a 0-based line."""
    return [t["scopes"] for t in toks if t["line"] == line and t["start"] < end and t["end"] > start]


def test_the_grammar_reads_the_files_as_the_language_lexer_does(tokens):
    """Quantities, numbers, strings, derivatives and input modes where lark finds them; comments too."""
    from npgdsl.parser import _parser

    want = {"QUANTITY": "meta.quantity", "NUMBER": "constant.numeric", "STRING": "string.quoted",
            "DERIV": "meta.derivative", "INPUT_MODE": "storage.modifier.input"}
    checked = dict.fromkeys(want, 0)
    checked["COMMENT"] = checked["NAME"] = 0
    for name, toks in tokens.items():
        text = (ROOT / name).read_text()
        tree = _parser().parse(text)
        for tok in tree.scan_values(lambda v: isinstance(v, Token)):
            if tok.line != tok.end_line:
                continue
            over = _scopes_over(toks, tok.line - 1, tok.column - 1, tok.end_column - 1)
            assert over, (name, tok)
            if tok.type in want:
                assert all(any(s.startswith(want[tok.type]) for s in sc) for sc in over), (name, tok, over)
                checked[tok.type] += 1
            elif tok.type == "NAME":  # a name is never read as a number, unit, string or comment
                for sc in over:
                    assert not any(s.startswith(("constant.numeric", "keyword.other.unit", "string", "comment"))
                                   for s in sc), (name, tok, over)
                checked["NAME"] += 1
        for k, line in enumerate(text.splitlines()):
            i = _comment_start(line)
            if i is not None:
                over = _scopes_over(toks, k, i, len(line))
                assert over and all(any(s.startswith("comment.line") for s in sc) for sc in over), (name, k + 1)
                checked["COMMENT"] += 1
    assert all(n > 0 for n in checked.values()), checked


def _comment_start(line: str) -> int | None:
    in_string = False
    for i, ch in enumerate(line):
        if ch == '"':
            in_string = not in_string
        elif ch == "#" and not in_string:
            return i
    return None


def test_the_grammar_knows_the_languages_units_and_keywords():
    """The grammar's units are the QUANTITY terminal's of grammar/npgdsl.lark; its keywords the docs'."""
    lark_text = (ROOT / "grammar" / "npgdsl.lark").read_text()
    quantity = next(line for line in lark_text.splitlines() if line.startswith("QUANTITY"))
    lark_units = set(re.search(r"\((ms\|[^)]*)\)", quantity).group(1).split("|"))
    g = json.loads(GRAMMAR.read_text())
    tm_units = set(re.search(r"\(\?:(ms\|[^)]*)\)", g["repository"]["quantity"]["match"]).group(1).split("|"))
    assert tm_units == lark_units
    # every reserved word of docs/language.md has a keyword-like scope rule
    doc = (ROOT / "docs" / "language.md").read_text()
    block = re.search(r"Reserved words.*?`([^`]*)`\.", doc, re.S).group(1)
    reserved = set(block.split())
    text = json.dumps(g["repository"]["keyword"]) + json.dumps(g["repository"]["type"]) + \
        json.dumps(g["repository"]["call"])
    missing = {w for w in reserved if not re.search(rf"[|(]{w}[|)]", text)}
    assert not missing, missing


def test_the_package_declares_the_language_grammar_and_server_setting():
    pkg = json.loads((PKG / "package.json").read_text())
    (lang,) = pkg["contributes"]["languages"]
    assert lang["extensions"] == [".circuit"] and (PKG / lang["configuration"]).is_file()
    (gram,) = pkg["contributes"]["grammars"]
    assert gram["language"] == lang["id"] and (PKG / gram["path"]).resolve() == GRAMMAR.resolve()
    assert json.loads(GRAMMAR.read_text())["scopeName"] == gram["scopeName"]
    props = pkg["contributes"]["configuration"]["properties"]
    assert props["npgdsl.server.path"]["default"] == "npgc" and props["npgdsl.server.args"]["default"] == ["lsp"]
    assert (PKG / pkg["main"]).is_file()
    lock = json.loads((PKG / "package-lock.json").read_text())
    for dep in ("vscode-textmate", "vscode-oniguruma", "vscode-languageclient"):
        assert lock["packages"][f"node_modules/{dep}"]["version"] in (
            {**pkg.get("dependencies", {}), **pkg.get("devDependencies", {})}[dep],)
    conf = json.loads((PKG / "language-configuration.json").read_text())
    assert conf["comments"]["lineComment"] == "#"


def test_the_extension_starts_npgc_lsp(node_modules):
    r = subprocess.run(["node", str(PKG / "test" / "extension.test.js")], cwd=PKG, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert re.search(r"^4 passed, 0 failed$", r.stdout, re.M), r.stdout
