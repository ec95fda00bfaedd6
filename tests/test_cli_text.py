"""npgdsl/cli_text.py: on the pinned typer, text values, flags and numbers left at their
defaults reach the commands without pydantic; every value is what typer's own adapters give."""
from __future__ import annotations

from typing import Optional

import pytest
import typer
import typer.core as core
from typer.testing import CliRunner

import npgdsl.cli  # noqa: F401 - installs it
from npgdsl import cli_text


def test_installed_on_the_pinned_typer():
    assert typer.__version__ == cli_text.TYPER_VERSION
    assert cli_text.installed() and hasattr(core.build_runtime_param, "__wrapped__")


def _app(seen: list):
    app = typer.Typer()

    @app.command()
    def cmd(files: list[str] = typer.Argument(...),
            name: Optional[str] = typer.Option(None, "--name"),
            word: str = typer.Option("w", "--word"),
            flag: bool = typer.Option(False, "--flag"),
            many: Optional[list[str]] = typer.Option(None, "--many"),
            x: float = typer.Option(2.0, "--x", min=0.0),
            low: float = typer.Option(-1.0, "--low", min=0.0),  # a default outside its bounds
            n: Optional[int] = typer.Option(None, "--n", min=1, max=5),
            k: int = typer.Option(3, "--k")) -> None:
        seen.append((files, name, word, flag, many, x, low, n, k))

    @app.command()
    def other() -> None:
        pass

    return app


@pytest.mark.parametrize("argv", [
    ["cmd", "a"], ["cmd", "a", "b", "--name", "N", "--word", "", "--flag"],
    ["cmd", "é", "--many", "1", "--many", "two", "--x", "0.5", "--low", "1", "--n", "5", "--k", "7"],
    ["cmd", "a", "--x", "-1"], ["cmd", "a", "--n", "9"], ["cmd", "a", "--k", "zz"], ["cmd", "a", "--x", "1e-3"],
    ["cmd"], ["cmd", "a", "--name"],
])
def test_every_value_and_error_is_the_one_typer_gives(argv, monkeypatch):
    results = []
    for patched in (True, False):
        if not patched:
            monkeypatch.setattr(core, "build_runtime_param", core.build_runtime_param.__wrapped__)
        seen: list = []
        r = CliRunner().invoke(_app(seen), argv)
        results.append((r.exit_code, r.output, seen, [type(v) for v in (seen[0] if seen else ())]))
    assert results[0] == results[1]
