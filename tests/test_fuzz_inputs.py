"""The fuzzing of tools/fuzz.py at a size that fits CI: YAML files and command lines never end
in an internal error (circuit text: tests/test_frontend_fuzz.py)."""
from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _fuzz():
    spec = importlib.util.spec_from_file_location("fuzz", ROOT / "tools" / "fuzz.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("kind,examples", [("yaml", 25), ("cli", 40)])
def test_no_input_ends_in_an_internal_error(kind, examples, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert _fuzz().run(kind, examples) >= examples // 2  # hypothesis may stop early on a small space
