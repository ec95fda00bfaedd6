"""docs/api.md: every ```python block runs, in order, in one namespace, from the project root.

The blocks' own ``assert`` statements are the claims the page makes; this test
fails when one of them stops being true (or a block raises).
"""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "api.md"
BLOCK = re.compile(r"^```python\n(.*?)^```$", re.S | re.M)


def _blocks() -> list[str]:
    return BLOCK.findall(DOC.read_text())


def test_the_page_has_examples_that_assert():
    blocks = _blocks()
    assert len(blocks) >= 8
    assert all("assert" in b for b in blocks)


def test_examples_run(monkeypatch, tmp_path):
    import tempfile

    monkeypatch.chdir(ROOT)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))  # the page's mkdtemp() lands here
    ns: dict = {"__name__": "docs_api"}
    page = DOC.read_text()
    for i, code in enumerate(_blocks()):
        line = page[: page.index(code)].count("\n") + 1
        exec(compile(code, f"{DOC}:{line} (block {i + 1})", "exec"), ns)
    assert ns["tmp"].parent == tmp_path


def test_readme_links_the_page():
    assert "docs/api.md" in (ROOT / "README.md").read_text()
