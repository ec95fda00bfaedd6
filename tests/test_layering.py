"""The layering (pyproject.toml [tool.importlinter]): the language never imports the body, the
sweeps or the CLI; the body never imports the CLI or the sweeps; no import cycles. Checked with
import-linter on the installed or checked-out package."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_the_import_contracts_hold():
    pytest.importorskip("importlinter")
    if not (ROOT / "pyproject.toml").is_file():
        pytest.skip("not a source checkout")
    lint = Path(sys.executable).parent / "lint-imports"
    r = subprocess.run([str(lint), "--config", str(ROOT / "pyproject.toml")], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out[-3000:]
    assert out.count("KEPT") >= 3 and "BROKEN" not in out


def test_the_language_runs_without_the_body():
    """Checking a circuit imports neither the body package nor dartpy (a fresh process)."""
    code = ("import sys; from npgdsl.frontend import check_files; "
            f"r = check_files([{str(ROOT / 'circuits' / 'cat.circuit')!r}]); assert r.ok; "
            "bad = [m for m in sys.modules if m.startswith('npgdsl.body') or m == 'dartpy']; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
