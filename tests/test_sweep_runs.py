"""Sweeps and tuning runs: engines agree, a killed sweep or tune resumes losing nothing,
tuning converges and is deterministic, failed runs are rows."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from npgdsl.sweep.spec import load_sweep
from npgdsl.sweep.store import RunStore
from npgdsl.sweep.sweep import run_sweep
from npgdsl.sweep.tune import run_tune

VOLATILE = ("wall_time", "sim_seconds", "host", "pid")


def _sweep_file(tmp_path, name="s.yaml", duration="3 s", extra="", runs=(3, 3)):
    taus = ", ".join(f"{100 + 40 * i} ms" for i in range(runs[0]))
    ws = ", ".join(f"{1.4 + 0.2 * i:.2f}" for i in range(runs[1]))
    p = tmp_path / name
    p.write_text(f"""\
sweep: test
target: fictive
duration: {duration}
settle: 0.5 s
parameters:
  npg.extensor.T1.tau: [{taus}]
  h_to_t1: [{ws}]
metrics: [period, duty, cycles, oscillating]
{extra}""")
    return p


def _stable(df: pd.DataFrame) -> pd.DataFrame:
    return df[[c for c in df.columns if c not in VOLATILE]].reset_index(drop=True)


def test_local_processes_and_local_cluster_give_the_same_table(tmp_path):
    p = _sweep_file(tmp_path, extra="vectorize: false\n")
    a = run_sweep(p, workers=2, out=tmp_path / "local")
    b = run_sweep(p, workers=2, scheduler="local", out=tmp_path / "dask")
    assert a.total == b.total == 9 and a.failed == 0
    ta, tb = pd.read_parquet(a.table), pd.read_parquet(b.table)
    pd.testing.assert_frame_equal(_stable(ta), _stable(tb))
    assert list(ta["index"]) == list(range(9))
    assert ta["period"].notna().sum() >= 6  # most points oscillate
    assert set(ta["pid"]) and len(set(ta["pid"])) <= 2
    assert os.getpid() not in set(ta["pid"]) | set(tb["pid"])  # the runs ran in the workers
    # the vectorised path (the circuit instanced B times, one kernel call) gives the same numbers
    from npgdsl.sweep.target import runtime_for

    plan = load_sweep(p)
    rt = runtime_for(plan.info.spec(plan.settle))
    tasks = [{**plan.task(r), "batch": 4} for r in plan.runs]
    batched = {r["run_id"]: r for r in rt.run_many(tasks)}
    for _, row in ta.iterrows():
        m = batched[row["run_id"]]["metrics"]
        for k in ("period", "duty", "cycles"):
            assert (m[k] is None and np.isnan(row[k])) or m[k] == row[k]
    csv = pd.read_csv(a.csv)
    assert len(csv) == 9 and list(csv["run_id"]) == list(ta["run_id"])


def _npgc(*args):
    return [sys.executable, "-m", "npgdsl.cli", *map(str, args)]


def _lines(path: Path) -> int:
    try:
        return path.read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


def _kill_when(cmd, path: Path, n_lines: int, timeout=60.0):
    """Start cmd in its own session; SIGKILL it (and its workers) once ``path`` has n_lines lines."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True)
    t0 = time.monotonic()
    try:
        while _lines(path) < n_lines:
            if proc.poll() is not None:
                raise AssertionError(f"finished before the kill: {proc.stderr.read().decode()[-2000:]}")
            if time.monotonic() - t0 > timeout:
                raise AssertionError("no progress")
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the worker processes it started
        except ProcessLookupError:
            pass
    return proc


def test_killed_sweep_resumes_with_every_row_once(tmp_path):
    p = _sweep_file(tmp_path, duration="40 s", runs=(6, 5), extra="vectorize: false\n")
    out = tmp_path / "out"
    plan = load_sweep(p)
    proc = _kill_when(_npgc("sweep", p, "--workers", 2, "--out", out), out / "rows.jsonl", 6)
    assert proc.returncode == -signal.SIGKILL
    done = _lines(out / "rows.jsonl")
    assert 6 <= done < len(plan.runs)
    assert not (out / "results.parquet").exists()
    # a torn last line, as a crash inside write() would leave it
    with open(out / "rows.jsonl", "ab") as f:
        f.write(b'{"run_id": "torn')
    r = subprocess.run(_npgc("sweep", p, "--workers", 2, "--out", out), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert f"{done} finished before" in r.stdout
    ids = [json.loads(line)["run_id"] for line in (out / "rows.jsonl").read_text().splitlines()]
    assert sorted(ids) == sorted(r_.run_id for r_ in plan.runs)  # every run exactly once
    df = pd.read_parquet(out / "results.parquet")
    assert list(df["run_id"]) == [r_.run_id for r_ in plan.runs] and (df["status"] == "ok").all()
    # a third run finds everything done and runs nothing
    r3 = run_sweep(p, out=out)
    assert r3.ran == 0 and r3.skipped == len(plan.runs)
    # another file into the same folder is refused
    from npgdsl.errors import UserError

    with pytest.raises(UserError, match="different sweep"):
        run_sweep(_sweep_file(tmp_path, "other.yaml", duration="2 s"), out=out)


def test_failed_runs_are_rows(tmp_path):
    # a positive weight onto PF (a kind with only an inhibitory input) is refused at run time (E094):
    # that run fails, the sweep does not
    p = tmp_path / "f.yaml"
    p.write_text("""\
target: fictive
duration: 1 s
settle: 0.2 s
parameters:
  npg.extensor.IP->npg.extensor.PF: [-1, 0.5]
  ti.level: [1, 1.2]
vectorize: false
""")
    res = run_sweep(p, workers=1, out=tmp_path / "o")
    df = pd.read_parquet(res.table)
    assert len(df) == 4
    bad = df[df["status"] != "ok"]
    assert len(bad) == 2 and (bad["npg.extensor.IP->npg.extensor.PF"] == 0.5).all()
    assert bad["error"].str.contains("E094").all() and (bad["status"] == "error").all()
    assert (df.loc[df["npg.extensor.IP->npg.extensor.PF"] == -1, "status"] == "ok").all()


TUNE = """\
tune: period
target: fictive
duration: 3 s
settle: 0.5 s
parameters:
  npg.extensor.T1.tau: {{low: 50 ms, high: 400 ms, log: true}}
  npg.flexor.T1.tau:   {{low: 50 ms, high: 400 ms, log: true}}
objective:
  terms:
    - {{expr: "abs(period - 0.5)", weight: 1}}
  failed: 5
battery:
  - {{name: nominal}}
  - {{name: fine, dt: 0.25 ms}}
population: 6
generations: {gens}
seed: 5
"""


def test_tune_converges_resumes_and_is_deterministic(tmp_path):
    import pickle

    p = tmp_path / "t.yaml"
    p.write_text(TUNE.format(gens=8))
    a = run_tune(p, workers=2, out=tmp_path / "a")
    first = min(h["objective"] for h in a.history if h["generation"] == 1)
    assert a.best_value < 0.01 and a.best_value < first / 3, (a.best_value, first)
    # the best file reads back through --set and reproduces the best candidate's nominal run
    from npgdsl.run import simulate
    from npgdsl.sweep.spec import load_set_file
    from npgdsl.sweep.summary import fictive_summary
    from npgdsl.sweep.target import resolve_target

    info = resolve_target("fictive", None, tmp_path)
    sets = [f"{k}={v}" for k, v in load_set_file(a.best_file).items()]
    tr = simulate(info.model, 3.0, 0.5e-3, sets)
    s = fictive_summary(tr["npg.extensor.H"], 0.5e-3, 0.5)
    best = min(a.history, key=lambda h: h["objective"])
    assert abs(s.period - 0.5) == pytest.approx(best["runs"][0], abs=1e-12)
    assert (tmp_path / "a" / "objective.png").stat().st_size > 1000
    hist = pd.read_csv(tmp_path / "a" / "history.csv")
    assert len(hist) == 8 * 6 and {"run.nominal", "run.fine"} <= set(hist.columns)
    # the same file killed (SIGKILL) inside generation 3, then resumed on one worker instead of
    # two (another completion order): the same generations, the same best
    out = tmp_path / "k"
    proc = _kill_when(_npgc("tune", p, "--workers", 2, "--out", out), out / "rows.jsonl", 2 * 12 + 3)
    assert proc.returncode == -signal.SIGKILL
    assert pickle.loads((out / "state.pkl").read_bytes())["generation"] == 2
    r = subprocess.run(_npgc("tune", p, "--workers", 1, "--out", out), capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    assert "resuming at generation 3" in r.stderr
    st = pickle.loads((out / "state.pkl").read_bytes())
    assert [h["objective"] for h in st["history"]] == [h["objective"] for h in a.history]
    assert [h["params"] for h in st["history"]] == [h["params"] for h in a.history]
    ids = [json.loads(line)["run_id"] for line in (out / "rows.jsonl").read_text().splitlines()]
    assert len(ids) == len(set(ids))  # the runs of generation 3 done before the kill were not redone
    assert (out / "best.yaml").read_text().split("\n", 1)[1] == a.best_file.read_text().split("\n", 1)[1]


def test_store_cuts_a_torn_line(tmp_path):
    s = RunStore(tmp_path, "fp", {"kind": "sweep"})
    s.append([{"run_id": "a", "metrics": {"x": float("nan")}, "status": "ok"}])
    s.close()
    with open(tmp_path / "rows.jsonl", "ab") as f:
        f.write(b'{"run_id": "b", "met')
    s = RunStore(tmp_path, "fp", {"kind": "sweep"})
    assert list(s.rows) == ["a"] and s.rows["a"]["metrics"]["x"] is None
    s.append([{"run_id": "b", "status": "ok"}, {"run_id": "a", "status": "ok"}])
    s.close()
    assert [json.loads(x)["run_id"] for x in (tmp_path / "rows.jsonl").read_text().splitlines()] == ["a", "b"]


def test_local_engine_forks_only_without_other_threads():
    """Workers fork from the parent's ready runtime, unless the parent runs other threads
    (a notebook kernel): then they start from a fork server."""
    import threading

    from npgdsl.sweep.engine import LocalEngine
    from npgdsl.sweep.target import resolve_target

    spec = resolve_target("fictive", None, Path(".")).spec(1.0)
    if threading.active_count() == 1:
        e = LocalEngine(spec, 1)
        try:
            assert e.method == "fork"
        finally:
            e.close()
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        e = LocalEngine(spec, 1)
        try:
            assert e.method in ("forkserver", "spawn")
            assert e.pool.submit(os.getpid).result() != os.getpid()
        finally:
            e.close()
    finally:
        stop.set()
        t.join()
