"""Issue 12, start-up: what each command imports (no dartpy, no body package for bodyless runs,
no Numba or numpy for --help), and the parser tables kept in the user cache."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable

_PROBE = r"""
import json, sys
from npgdsl.cli import main
# the light modules of npgdsl/body: the scenario names, and YAML with places (read by set files;
# bound for npgdsl/io/ with the layering of issue 12)
LIGHT = ("npgdsl.body.catalog", "npgdsl.io.yamlsrc")
rc = main(sys.argv[1:])
heavy = sorted({m.split(".")[0] for m in sys.modules if m.split(".")[0] in ("dartpy", "numba", "numpy", "pandas", "matplotlib", "scipy", "rich")}
               | {m for m in sys.modules if m.startswith("npgdsl.body.") and m not in LIGHT})
print("\nPROBE " + json.dumps({"rc": rc, "modules": heavy}))
"""


def _probe(*argv, env=None) -> dict:
    p = subprocess.run([PY, "-c", _PROBE, *argv], cwd=ROOT, capture_output=True, text=True, timeout=300,
                       env=dict(os.environ, PYTHONPATH=str(ROOT), **(env or {})))
    line = [x for x in p.stdout.splitlines() if x.startswith("PROBE ")]
    assert line, p.stderr
    return json.loads(line[-1][6:])


def test_help_imports_neither_numpy_numba_nor_the_body():
    r = _probe("--help")
    assert r["rc"] == 0 and r["modules"] == [], r


def test_check_imports_no_numba_and_no_body():
    r = _probe("check", "circuits/cat.circuit")
    assert r["rc"] == 0 and r["modules"] == [], r


def test_a_bodyless_run_imports_no_dartpy(tmp_path):
    r = _probe("sim", "fictive", "--duration", "0.1", "--out", str(tmp_path / "f.npz"))
    assert r["rc"] == 0, r
    assert "dartpy" not in r["modules"] and "matplotlib" not in r["modules"], r
    assert "numba" in r["modules"]  # the kernel needs it
    assert "rich" not in r["modules"]  # no terminal: no progress display; the summary is plain text


def test_a_body_run_without_a_terminal_imports_no_rich(tmp_path):
    r = _probe("sim", "hindlegs", "--duration", "0.2", "--out", str(tmp_path / "h"))
    assert r["rc"] == 0 and "dartpy" in r["modules"] and "rich" not in r["modules"], r


def test_the_summary_pairs_are_laid_out_as_rich_lays_out_its_table(capsys, monkeypatch):
    """cli._print_pairs (the summary of `npgc sim`, `npgc info`): the same lines as rich's
    borderless two-column table at the same width, without rich's trailing spaces."""
    import io

    from rich.console import Console
    from rich.table import Table

    from npgdsl import cli

    rows = [("target", "hindlegs"), ("phase_left_right", "0.499"), ("empty", ""),
            ("LH", "period 0.865 s (cv 0.2%), duty 0.689, stance 0.596 s, swing 0.269 s, 10 cycles, and "
                   "a value long enough to wrap twice at eighty columns of a terminal window"),
            ("note", "two\nlines")]
    for width in (80, 60, 120):
        monkeypatch.setenv("COLUMNS", str(width))
        cli._print_pairs(rows)
        ours = capsys.readouterr().out
        buf = io.StringIO()
        t = Table(show_header=False, box=None, pad_edge=False)
        t.add_column()
        t.add_column()
        for k, v in rows:
            t.add_row(k, v)
        Console(file=buf, width=width).print(t)
        assert ours.splitlines() == [line.rstrip() for line in buf.getvalue().splitlines()], width


def test_the_parser_is_built_once_and_kept_in_the_cache(tmp_path):
    from lark import Lark

    from npgdsl import parsecache, parser
    from npgdsl.resources import grammar_path

    env = {"NPGDSL_CACHE": str(tmp_path / "c")}
    assert _probe("check", "examples/fictive.circuit", env=env)["rc"] == 0
    files = list((tmp_path / "c").glob("lark_*.marshal"))
    assert len(files) == 1
    # the cached tables parse every circuit as the grammar itself does (trees and errors)
    grammar = grammar_path().read_text()
    opts = dict(parser="lalr", lexer="contextual", propagate_positions=True, maybe_placeholders=True)
    cached = parsecache._read(files[0])
    fresh = Lark(grammar, **opts)
    assert cached is not None
    texts = [p.read_text() for p in sorted((ROOT / "circuits").rglob("*.circuit"))]
    texts += [p.read_text() for p in sorted((ROOT / "tests" / "fixtures" / "invalid").glob("*.circuit"))]
    real = parser._parser
    try:
        for t in texts:
            parser._parser = lambda: fresh
            a = parser.parse_text(t, "x.circuit")
            parser._parser = lambda: cached
            b = parser.parse_text(t, "x.circuit")
            assert repr(a) == repr(b)
    finally:
        parser._parser = real
    # a damaged cache file is noticed and rebuilt; an unusable cache folder only costs the build
    files[0].write_bytes(files[0].read_bytes()[:5000])
    assert parsecache._read(files[0]) is None
    shutil.rmtree(tmp_path / "c" / "syntax")  # the files' trees are cached too: make it parse
    shutil.rmtree(tmp_path / "c" / "check")  # and the clean check's outcome (npgdsl.checkcache)
    assert _probe("check", "examples/fictive.circuit", env=env)["rc"] == 0
    assert parsecache._read(files[0]) is not None
    assert _probe("check", "examples/fictive.circuit", env={"NPGDSL_CACHE": "/dev/null"})["rc"] == 0
