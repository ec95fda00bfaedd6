"""The bodies of ``npgc sweep`` and ``npgc tune`` (npgdsl/cli.py registers them)."""
from __future__ import annotations

import sys
from pathlib import Path

from rich.console import Console
from rich.table import Table

from ..errors import missing_file

__all__ = ["sweep_command", "tune_command", "set_file_args"]


def _file(path: str) -> Path:
    p = Path(path)
    if not p.is_file():
        raise missing_file(path, "sweep file" if "sweep" in path else "file")
    return p


def sweep_command(file: str, workers: int | None, scheduler: str | None, out: str | None) -> int:
    from .sweep import run_sweep

    err = Console(stderr=True, highlight=False, soft_wrap=True)
    res = run_sweep(_file(file), workers=workers, scheduler=scheduler, out=out, console=err)
    t = Table(show_header=False, box=None, pad_edge=False)
    t.add_column(style="bold")
    t.add_column()
    t.add_row("runs", f"{res.total} ({res.ran} run now, {res.skipped} finished before)")
    t.add_row("failed", str(res.failed))
    t.add_row("engine", res.engine)
    if res.table is not None:
        t.add_row("table", f"{res.table}  (and {res.csv.name})")
    else:
        t.add_row("table", f"incomplete: {res.out / 'rows.jsonl'} holds the finished rows; run again to finish")
    t.add_row("wall time", f"{res.wall:.1f} s")
    Console(highlight=False, soft_wrap=True).print(t)
    return 0


def tune_command(file: str, workers: int | None, scheduler: str | None, out: str | None) -> int:
    from .tune import run_tune

    err = Console(stderr=True, highlight=False, soft_wrap=True)
    res = run_tune(_file(file), workers=workers, scheduler=scheduler, out=out, console=err)
    t = Table(show_header=False, box=None, pad_edge=False)
    t.add_column(style="bold")
    t.add_column()
    t.add_row("generations", f"{res.generations} (stop: {', '.join(res.stop) or 'interrupted'})")
    t.add_row("best objective", f"{res.best_value:.6g}")
    for k, v in res.best.items():
        t.add_row(f"  {k}", f"{v:.6g}")
    t.add_row("best parameters", str(res.best_file))
    if res.plot is not None:
        t.add_row("plot", str(res.plot))
    t.add_row("history", str(res.out / "history.csv"))
    t.add_row("runs now", str(res.evaluations))
    t.add_row("wall time", f"{res.wall:.1f} s")
    Console(highlight=False, soft_wrap=True).print(t)
    sys.stdout.flush()
    return 0


def set_file_args(paths) -> list[str]:
    """``--set-file`` files as ``NAME=VALUE`` strings, in order (a later file wins)."""
    from .spec import set_file_args as one

    out: list[str] = []
    for p in paths or ():
        if not Path(p).is_file():
            raise missing_file(p, "--set-file")
        out += one(p)
    return out
