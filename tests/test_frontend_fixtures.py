"""Every error code has an invalid fixture (with the code, line and column it
must report) and a valid twin that differs only where the mistake is."""
from __future__ import annotations

import importlib.util
import os
import re
from pathlib import Path

import pytest

from npgdsl.diagnostics import CODES, render
from npgdsl.frontend import check_files

FIX = Path(__file__).resolve().parent / "fixtures"
INVALID = sorted((FIX / "invalid").glob("*.circuit"))
EXPECT = re.compile(r"# expect: (E\d{3}) at (\d+):(\d+)")


def _generator():
    spec = importlib.util.spec_from_file_location("fixture_generate", FIX / "generate.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_there_are_at_least_30_invalid_fixtures():
    assert len(INVALID) >= 30


def test_fixture_files_match_their_generator(tmp_path):
    gen = _generator()
    gen.write(tmp_path)
    for sub in ("valid", "invalid"):
        made = {p.name: p.read_text() for p in (tmp_path / sub).glob("*.circuit")}
        have = {p.name: p.read_text() for p in (FIX / sub).glob("*.circuit")}
        assert made == have, f"tests/fixtures/{sub} is stale: run tests/fixtures/generate.py"


@pytest.mark.parametrize("path", INVALID, ids=[p.stem for p in INVALID])
def test_invalid_fixture_reports_code_line_and_column(path: Path):
    m = EXPECT.match(path.read_text().splitlines()[0])
    assert m, f"{path.name} has no '# expect:' line"
    code, line, col = m.group(1), int(m.group(2)), int(m.group(3))
    assert code in CODES
    res = check_files([str(path)])
    assert not res.ok and not res.models
    here = os.path.realpath(path)
    got = [(d.code, d.span.line, d.span.col) for d in res.diagnostics
           if d.span and os.path.realpath(d.span.path) == here]
    assert (code, line, col) in got, f"expected {code} at {line}:{col}, got {got}"
    for d in res.diagnostics:
        text = render(d, res.sources)
        assert text.startswith(d.headline())
        if d.span is not None and os.path.realpath(d.span.path) == here:
            assert "^" in text, text


@pytest.mark.parametrize("path", INVALID, ids=[p.stem for p in INVALID])
def test_valid_twin_has_no_diagnostics(path: Path):
    twin = FIX / "valid" / path.name
    res = check_files([str(twin)])
    assert res.ok, "\n".join(render(d, res.sources) for d in res.diagnostics)
