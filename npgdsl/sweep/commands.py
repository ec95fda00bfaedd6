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


def _report(rows: list[tuple[str, str]]) -> int:
    """The closing table of a sweep or a tuning run, on stdout."""
    t = Table(show_header=False, box=None, pad_edge=False)
    t.add_column(style="bold")
    t.add_column()
    for k, v in rows:
        t.add_row(k, v)
    Console(highlight=False, soft_wrap=True).print(t)
    sys.stdout.flush()
    return 0


def _err() -> Console:
    return Console(stderr=True, highlight=False, soft_wrap=True)


def sweep_command(file: str, workers: int | None, scheduler: str | None, out: str | None) -> int:
    from .sweep import run_sweep

    res = run_sweep(_file(file), workers=workers, scheduler=scheduler, out=out, console=_err())
    table = (f"{res.table}  (and {res.csv.name})" if res.table is not None else
             f"incomplete: {res.out / 'rows.jsonl'} holds the finished rows; run again to finish")
    if res.design == "one-at-a-time" and res.table is not None:
        _effects(res)
    return _report([("runs", f"{res.total} ({res.ran} run now, {res.skipped} finished before)"),
                    ("failed", str(res.failed)), ("engine", res.engine), ("table", table),
                    ("wall time", f"{res.wall:.1f} s")])


def _effects(res) -> None:
    """A one-at-a-time sweep's effects on stdout: each value against the target's own run, in
    plain aligned columns (a pipe or a log keeps them whole)."""
    from .summary import one_at_a_time_effects

    metrics = [m for m in res.metrics if m != "diverged"][:8]
    rows = [("set", metrics)] + one_at_a_time_effects(res.frame.to_dict("records"), res.param_names, metrics)
    widths = [max(len(r[0]) for r in rows)] + [max(len(r[1][i]) for r in rows) for i in range(len(metrics))]
    print("one at a time: each value alone against the first row (values SI; change in brackets)")
    for name, cells in rows:
        print("  " + name.ljust(widths[0]) + "".join("  " + c.rjust(w) for c, w in zip(cells, widths[1:])))
    print()


def tune_command(file: str, workers: int | None, scheduler: str | None, out: str | None) -> int:
    from .tune import run_tune

    res = run_tune(_file(file), workers=workers, scheduler=scheduler, out=out, console=_err())
    return _report([("generations", f"{res.generations} (stop: {', '.join(res.stop) or 'interrupted'})"),
                    ("best objective", f"{res.best_value:.6g}"),
                    *[(f"  {k}", f"{v:.6g}") for k, v in res.best.items()],
                    ("best parameters", str(res.best_file)),
                    *([("plot", str(res.plot))] if res.plot is not None else []),
                    ("history", str(res.out / "history.csv")), ("runs now", str(res.evaluations)),
                    ("wall time", f"{res.wall:.1f} s")])


def set_file_args(paths) -> list[str]:
    """``--set-file`` files as ``NAME=VALUE`` strings, in order (a later file wins)."""
    from .spec import set_file_args as one

    out: list[str] = []
    for p in paths or ():
        if not Path(p).is_file():
            raise missing_file(p, "--set-file")
        out += one(p)
    return out
