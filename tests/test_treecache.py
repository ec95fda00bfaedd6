"""The syntax-tree cache (npgdsl/treecache.py): a hit is the parser's tree, type for type; a
changed, damaged or foreign entry is a miss; an unusable cache only costs the parse; a hit
imports no lark."""
from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from npgdsl import parser, treecache
from npgdsl.lang.passes.parse import parse_file

ROOT = Path(__file__).resolve().parents[1]


def _same(a, b) -> bool:
    if type(a) is not type(b):
        return False
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if dataclasses.is_dataclass(a):
        return all(_same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    if isinstance(a, float) and a != a:
        return b != b
    return a == b


def _circuits() -> list[Path]:
    found = set()
    for folder in ("circuits", "examples", "tests/fixtures/valid", "npgdsl"):
        found.update((ROOT / folder).rglob("*.circuit"))
    return sorted(found)


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    d = tmp_path / "cache"
    monkeypatch.setenv("NPGDSL_CACHE", str(d))
    return d


def test_every_project_circuit_comes_back_from_the_cache_as_the_parser_built_it(cache):
    n = 0
    for p in _circuits():
        text = p.read_text(encoding="utf-8")
        fresh, diags = parser.parse_text(text, str(p))
        if fresh is None:
            continue
        treecache.store(text, str(p), fresh.items)
        back = treecache.load(text, str(p))
        assert back is not None, p
        assert _same(back, fresh.items), p
        n += 1
    assert n > 40


def test_parse_serves_an_unchanged_file_and_reparses_a_changed_one(cache, monkeypatch):
    path = str(cache.parent / "a.circuit")
    text = 'import "std/neurons.circuit"\ncircuit C {\n    m = MotorNeuron()\n}\n'
    calls = []
    real = parser.parse_text
    monkeypatch.setattr(parser, "parse_text", lambda t, p: calls.append(p) or real(t, p))
    a, _ = parse_file(text, path)
    b, _ = parse_file(text, path)
    assert calls == [path]  # the second parse is a hit
    assert _same(a, b)
    changed = text.replace("m = ", "mn = ")
    c, _ = parse_file(changed, path)
    assert calls == [path, path] and c.items[1].body[0].target.text == "mn"
    # the entry is keyed by path: another path with the same text is its own entry
    parse_file(text, path + "2")
    assert len(calls) == 3
    assert len(list((cache / "syntax").glob("*.marshal"))) == 2


def test_errors_are_not_cached_and_damaged_entries_are_misses(cache):
    path = "x.circuit"
    bad = "circuit C {\n    m = \n}\n"
    tree, diags = parse_file(bad, path)
    assert tree is None and diags[0].code == "E001"
    assert not (cache / "syntax").exists()
    good = 'circuit C {\n}\n'
    parse_file(good, path)
    (entry,) = (cache / "syntax").glob("*.marshal")
    blob = entry.read_bytes()
    for damaged in (blob[:len(blob) // 2], blob[:-3] + b"xyz", b"garbage", b""):
        entry.write_bytes(damaged)
        assert treecache.load(good, path) is None
        tree, diags = parse_file(good, path)  # parsed again, and the entry rewritten
        assert tree is not None and not diags
        assert treecache.load(good, path) is not None


def test_an_unusable_cache_only_costs_the_parse(tmp_path, monkeypatch):
    text = 'circuit C {\n}\n'
    for where in ("/dev/null", str(tmp_path / "file")):
        (tmp_path / "file").write_text("x")
        monkeypatch.setenv("NPGDSL_CACHE", where)
        tree, diags = parse_file(text, "y.circuit")
        assert tree is not None and not diags
    ro = tmp_path / "ro"
    monkeypatch.setenv("NPGDSL_CACHE", str(ro))
    parse_file(text, "z.circuit")
    os.chmod(ro / "syntax", 0o500)
    try:
        assert treecache.load(text, "z.circuit") is not None  # a read-only cache still serves hits
        tree, _ = parse_file(text.replace("C", "D"), "z.circuit")  # and a miss still parses
        assert tree.items[0].name == "D"
    finally:
        os.chmod(ro / "syntax", 0o700)


def test_large_files_are_not_kept(cache):
    body = "".join(f"    m{i} = MotorNeuron()\n" for i in range(treecache.MAX_CACHED_CHARS // 20))
    text = 'import "std/neurons.circuit"\ncircuit C {\n' + body + "}\n"
    assert len(text) > treecache.MAX_CACHED_CHARS
    tree, _ = parse_file(text, "big.circuit")
    assert tree is not None
    assert treecache.load(text, "big.circuit") is None


def test_a_hit_imports_no_lark(cache):
    code = ("import sys, json; from npgdsl.frontend import check_files; "
            "r = check_files(['circuits/cat.circuit']); "
            "print(json.dumps([r.ok, 'lark' in sys.modules]))")
    env = dict(os.environ, NPGDSL_CACHE=str(cache), PYTHONPATH=str(ROOT))
    first = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True)
    second = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True)
    assert json.loads(first.stdout) == [True, True], first.stderr
    assert json.loads(second.stdout) == [True, False], second.stderr


def test_the_key_covers_the_code_that_builds_trees():
    """Every module that makes syntax nodes is hashed into the key (a change to the builder
    must not serve old trees)."""
    import re

    here = ROOT / "npgdsl"
    makers = {p.name for p in here.glob("*.py")
              if re.search(r"^from \.syntax import|^from \. import syntax", p.read_text(), re.M)
              and re.search(r"class _Build|def parse_text", p.read_text())}
    assert makers <= set(treecache._CODE), makers - set(treecache._CODE)
    assert {"syntax.py", "parser.py"} <= set(treecache._CODE)
    assert all((here / name).is_file() for name in treecache._CODE)
