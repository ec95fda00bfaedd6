"""``npgc sweep``: run every point of a sweep file, resumably, and tabulate the results."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rich.console import Console

from .engine import make_engine
from .spec import SweepPlan, load_sweep
from .store import RunStore
from .target import runtime_for

__all__ = ["run_sweep", "SweepResult", "begin", "outcome", "progress_bar", "warm_up", "chunk_jobs"]


@dataclass
class SweepResult:
    out: Path
    total: int
    ran: int  # runs executed by this invocation
    skipped: int  # finished before (resumed)
    failed: int  # rows whose status is not ok (all rows)
    table: Path | None
    csv: Path | None
    wall: float
    engine: str
    frame: Any = None
    design: str = "grid"
    param_names: list = field(default_factory=list)
    metrics: list = field(default_factory=list)


def progress_bar(console: Console, what: str):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, \
        TimeRemainingColumn

    return Progress(TextColumn(f"[bold]{what}"), BarColumn(), MofNCompleteColumn(), TextColumn("done"),
                    TextColumn("[red]{task.fields[failed]} failed"), TimeElapsedColumn(), TextColumn("ETA"),
                    TimeRemainingColumn(), console=console, disable=not console.is_terminal, transient=False)


def warm_up(spec, tasks: list[dict], batch: int | None) -> None:
    """Compile everything a worker will need once, here in the parent, so that every worker
    loads it from the kernel cache (and Numba's) instead of compiling it again."""
    rt = runtime_for(spec)
    probe = []
    for t in tasks[: (2 if batch else 1)]:
        d = 2 * (t.get("dt") or (rt.scenario.params["dt"] if rt.scenario is not None else 0.5e-3))
        probe.append({**t, "run_id": f"warm-{len(probe)}", "duration": d, "trace": None,
                      **({"batch": batch} if batch else {})})
    if probe:
        rt.run_many(probe)


def chunk_jobs(tasks: list[dict], workers: int, vectorize: bool, kind: str, max_batch: int = 32) -> tuple[list, int | None]:
    """Group tasks into jobs: one per body run; vectorised batches (or small groups) of bodyless runs."""
    if kind == "body" or not tasks:
        return [[t] for t in tasks], None
    per = max(1, min(max_batch, math.ceil(len(tasks) / max(1, workers))))
    if vectorize and per > 1:
        jobs = [[{**t, "batch": per} for t in tasks[i:i + per]] for i in range(0, len(tasks), per)]
        return jobs, per
    per = max(1, min(8, per))
    return [tasks[i:i + per] for i in range(0, len(tasks), per)], None


def outcome(res: dict) -> dict:
    """What a stored row (of a sweep or a tune run) keeps of a worker's result besides its metrics."""
    return {k: res.get(k) for k in ("status", "error", "wall_time", "sim_seconds", "host", "pid")}


def _row(plan: SweepPlan, run, res: dict, trace: str | None) -> dict:
    m = res.get("metrics") or {}
    return {"run_id": run.run_id, "index": run.index, "params": run.params,
            "metrics": {k: m.get(k) for k in plan.metrics}, **outcome(res), "trace": trace}


def begin(load, path: str | Path, out: str | Path | None, console: Console | None):
    """The start of a sweep and of a tune run: (console, plan, results folder, the runtime's spec,
    the folder's store, locked: use it in a ``with``). The folder is ``out`` or runs/KIND-NAME/."""
    console = console or Console(stderr=True, highlight=False)
    plan = load(path)
    out = Path(out) if out else Path("runs") / f"{plan.kind}-{plan.name}"
    return console, plan, out, plan.info.spec(plan.settle), RunStore(out, plan.fingerprint, plan.manifest())


def run_sweep(path: str | Path, workers: int | None = None, scheduler: str | None = None,
              out: str | Path | None = None, console: Console | None = None) -> SweepResult:
    t_start = time.perf_counter()
    console, plan, out, spec, store = begin(load_sweep, path, out, console)
    with store:
        by_id = {r.run_id: r for r in plan.runs}
        todo = [r for r in plan.runs if r.run_id not in store]
        skipped = len(plan.runs) - len(todo)
        tdir = out / "traces"
        tasks = []
        for r in todo:
            tp = str(tdir / f"{r.run_id}.npz") if plan.trace else None
            tasks.append(plan.task(r, tp))
        if plan.duplicates:
            console.print(f"note: {plan.duplicates} duplicate point(s) of the sweep dropped (same parameters)")
        engine_name = "nothing to run"
        failed0 = sum(1 for rid in by_id if rid in store and store.rows[rid].get("status") != "ok")
        ran = 0
        if tasks:
            n_workers = workers
            jobs, batch = chunk_jobs(tasks, n_workers or _cpus(), plan.vectorize, plan.info.kind)
            warm_up(spec, tasks, batch)
            engine = make_engine(spec, workers, scheduler)
            engine_name = engine.description
            console.print(f"sweep {plan.name}: {len(tasks)} run(s) on {engine_name}"
                          + (f" ({skipped} finished before)" if skipped else "") + f" -> {out}")
            failed = failed0
            try:
                with progress_bar(console, plan.name) as prog:
                    bar = prog.add_task(plan.name, total=len(plan.runs), completed=skipped, failed=failed)
                    for results in engine.run(jobs):
                        rows = []
                        for res in results:
                            run = by_id[res["run_id"]]
                            rows.append(_row(plan, run, res, str(tdir / f"{run.run_id}.npz")
                                              if plan.trace and res.get("status") == "ok" else None))
                        store.append(rows)
                        ran += len(rows)
                        failed += sum(1 for r in rows if r["status"] != "ok")
                        prog.update(bar, advance=len(rows), failed=failed)
            finally:
                engine.close()
        df = store.table([r.run_id for r in plan.runs], plan.param_names, plan.metrics,
                         extra=("host", "pid") + (("trace",) if plan.trace else ()))
        complete = len(df) == len(plan.runs)
        pq = csv = None
        if complete:
            pq, csv = store.consolidate(df)
        failed = int((df["status"] != "ok").sum()) if len(df) else 0
    return SweepResult(out, len(plan.runs), ran, skipped, failed, pq, csv, time.perf_counter() - t_start,
                       engine_name, df, plan.design, list(plan.param_names), list(plan.metrics))


def _cpus() -> int:
    import os

    return os.cpu_count() or 1
