"""Sweep benchmarks (issue 5), printed as ratios from one run:

1. scaling: the same body sweep (hindlegs, 16 runs of 5 s over support heights of nominal +- 1 cm)
   on 1 and on 2 local workers (goal >= 1.8x), beside the machine's own ceiling: the same runs
   as 1 and 2 plain processes without the engine (a machine whose two cores are not
   independent caps every scaling figure; the engine's share of that ceiling is printed);
2. per-run overhead against the simulation itself for those 5 s runs (goal <= 10 %): the sweep's wall
   time, minus the one-time start (pool, worker runtimes: measured with a one-run sweep of 10 ms),
   over the time spent in the physics loop;
3. fictive: variants per second, vectorised (the circuit instanced B times, one kernel call) against
   one at a time, in one process.

    .venv/bin/python benchmarks/bench_sweep.py [--quick]
"""
from __future__ import annotations

import argparse
import statistics
import json
import tempfile
import time
from pathlib import Path


def _settle(duration: str) -> str:
    """1 s of settling for runs of seconds (half the run when shorter), none for tiny runs."""
    if not duration.endswith(" s"):
        return "0 s"
    return f"{min(1.0, 0.5 * float(duration.split()[0])):g} s"


def _body_sweep(dirpath: Path, n: int, duration: str) -> Path:
    # support heights within the walking range of docs/walking.md (nominal +- 1 cm)
    heights = ", ".join(f"{0.234 - 0.01 + 0.02 * i / max(1, n - 1):.4f} m" for i in range(n))
    p = dirpath / f"body_{n}_{duration.replace(' ', '')}.yaml"
    p.write_text(f"""\
sweep: bench
target: hindlegs
duration: {duration}
settle: {_settle(duration)}
parameters:
  support_height: [{heights}]
metrics: [speed_mean, fell, effort]
""")
    return p


def _timed_sweep(path: Path, workers: int, out: Path):
    from rich.console import Console

    from npgdsl.sweep.sweep import run_sweep

    quiet = Console(stderr=True, quiet=True)
    t0 = time.perf_counter()
    res = run_sweep(path, workers=workers, out=out, console=quiet)
    wall = time.perf_counter() - t0
    assert res.ran == res.total and res.failed == 0, (res.failed, res.frame["error"].tolist())
    return wall, res.frame


def _child(spec, tasks, barrier, out):
    from npgdsl.sweep.target import runtime_for

    rt = runtime_for(spec)
    rt.run({**tasks[0], "run_id": "warm", "duration": 0.01})
    barrier.wait()
    t0 = time.perf_counter()
    for t in tasks:
        rt.run(t)
    out.put((t0, time.perf_counter()))


def _independent(path: Path, procs: int) -> float:
    """The same runs as plain processes without the engine (no pool, no scheduling, no result
    rows), forked from this process with its runtime ready, as the engine's workers are: procs
    processes each run their share; wall time from the moment all are ready to the last one
    done. The ratio for 1 and 2 processes is what this machine's cores give two such processes,
    the ceiling against which the engine's scaling is read."""
    import multiprocessing as mp

    from npgdsl.sweep.spec import load_sweep

    from npgdsl.sweep.target import runtime_for

    plan = load_sweep(path)
    spec = plan.info.spec(plan.settle)
    tasks = [plan.task(r) for r in plan.runs]
    runtime_for(spec).run({**tasks[0], "run_id": "warm", "duration": 0.01})
    # forked from this ready process, as the engine's workers are (where fork exists)
    ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() else "spawn")
    barrier, out = ctx.Barrier(procs), ctx.Queue()
    ps = [ctx.Process(target=_child, args=(spec, tasks[k::procs], barrier, out)) for k in range(procs)]
    for p in ps:
        p.start()
    times = [out.get() for _ in ps]
    for p in ps:
        p.join()
    return max(t1 for _, t1 in times) - min(t0 for t0, _ in times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer and shorter runs (a smoke test)")
    ap.add_argument("--runs", type=int, default=16, help="runs of the scaling sweep (default 16)")
    ap.add_argument("--rounds", type=int, default=2, help="rounds of the four scaling measurements (medians)")
    args = ap.parse_args()
    n, dur = (2, "1 s") if args.quick else (args.runs, "5 s")
    import os

    results: dict = {"load_before": os.getloadavg()[0]}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        # warm the caches (kernel, Numba, the parent's runtime) so every timed sweep starts alike
        _timed_sweep(_body_sweep(tmp, 1, "10 ms"), 1, tmp / "warm")
        t_start1, _ = _timed_sweep(_body_sweep(tmp, 1, "10 ms"), 1, tmp / "start1")
        t_start2, _ = _timed_sweep(_body_sweep(tmp, 2, "10 ms"), 2, tmp / "start2")
        p = _body_sweep(tmp, n, dur)
        rounds = []
        for r in range(args.rounds):  # the machine's speed drifts: alternate the order, take medians
            order = [("w", 1), ("i", 1), ("w", 2), ("i", 2)] if r % 2 == 0 else [("i", 2), ("w", 2), ("i", 1), ("w", 1)]
            got = {}
            for kind, k in order:
                if kind == "w":
                    got[("w", k)] = _timed_sweep(p, k, tmp / f"w{k}_{r}")
                else:
                    got[("i", k)] = _independent(p, k)
            rounds.append(got)
        med = lambda v: float(statistics.median(v))  # noqa: E731
        w1 = med([g[("w", 1)][0] for g in rounds])
        w2 = med([g[("w", 2)][0] for g in rounds])
        ind1 = med([g[("i", 1)] for g in rounds])
        ind2 = med([g[("i", 2)] for g in rounds])
        df1 = rounds[0][("w", 1)][1]
        sp = med([(g[("w", 1)][0] - t_start1) / (g[("w", 2)][0] - t_start2) for g in rounds])
        ceil = med([g[("i", 1)] / g[("i", 2)] for g in rounds])
        sim = float(df1["sim_seconds"].sum())
        results["scaling"] = {"runs": n, "duration": dur, "rounds": args.rounds, "wall_1": w1, "wall_2": w2,
                              "speedup": med([g[("w", 1)][0] / g[("w", 2)][0] for g in rounds]),
                              "speedup_without_start": sp, "independent_1": ind1, "independent_2": ind2,
                              "machine_ceiling": ceil, "engine_efficiency": sp / ceil}
        # overhead from each 1-worker sweep against its own runs' physics-loop time
        per_round = []
        for g in rounds:
            w, df = g[("w", 1)]
            sim_r = float(df["sim_seconds"].sum())
            per_round.append(((w - t_start1) / sim_r - 1.0, w / sim_r - 1.0, float(df["wall_time"].sum()) / sim_r - 1.0))
        results["overhead"] = {"sim_seconds": sim, "start_seconds": t_start1,
                               "per_run_overhead": med([o[0] for o in per_round]),
                               "overhead_with_start": med([o[1] for o in per_round]),
                               "in_worker_overhead": med([o[2] for o in per_round])}

    # fictive: vectorised vs one at a time
    from npgdsl.sweep.target import resolve_target, runtime_for
    from npgdsl.sweep.vector import batch_for, run_batch

    info = resolve_target("fictive", None, Path("."))
    rt = runtime_for(info.spec(1.0))
    nv = 64 if args.quick else 256
    B = 32
    tasks = [{"run_id": str(i), "duration": 5.0, "dt": 0.5e-3,
              "circuit": {"npg.extensor.T1.tau": 0.08 + 0.3 * i / nv, "h_to_t1": 1.4 + (i % 8) * 0.1}}
             for i in range(nv)]
    rt.run(tasks[0])
    batch_for(rt.comp, B)  # compile (or load) the B-fold kernel outside the timing
    run_batch(rt, tasks[:B], B)
    t_ones, t_vecs = [], []
    for _ in range(3):  # alternate (the machine drifts); medians
        t0 = time.perf_counter()
        one = [rt.run(t) for t in tasks]
        t_ones.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        vec = run_batch(rt, tasks, B)
        t_vecs.append(time.perf_counter() - t0)
    t_one, t_vec = statistics.median(t_ones), statistics.median(t_vecs)
    same = all(a["metrics"] == b["metrics"] for a, b in zip(one, vec))
    results["fictive_vectorised"] = {"variants": nv, "batch": B, "one_at_a_time_per_s": nv / t_one,
                                     "vectorised_per_s": nv / t_vec, "ratio": t_one / t_vec, "identical": same}

    s, o, v = results["scaling"], results["overhead"], results["fictive_vectorised"]
    import os

    print(f"load average before/after: {results['load_before']:.2f} / {os.getloadavg()[0]:.2f} on "
          f"{os.cpu_count()} cores (other processes on the machine distort the scaling figure)")
    print(f"engine: body scenario hindlegs, {s['runs']} runs of {s['duration']} (local processes, fork); "
          f"medians of {s['rounds']} rounds")
    print(f"scaling 1 -> 2 workers:      {s['speedup']:.2f}x   (without the one-time start: "
          f"{s['speedup_without_start']:.2f}x; goal >= 1.8x)")
    print(f"machine ceiling:             {s['machine_ceiling']:.2f}x   (the same runs as 1 and 2 plain processes "
          f"without the engine: {s['independent_1']:.2f} s vs {s['independent_2']:.2f} s); the engine reaches "
          f"{100 * s['engine_efficiency']:.0f} % of it")
    print(f"per-run overhead:            {100 * o['per_run_overhead']:.1f} %  of the simulation "
          f"(in the worker {100 * o['in_worker_overhead']:.1f} %; with the one-time start of "
          f"{o['start_seconds']:.1f} s: {100 * o['overhead_with_start']:.1f} %; goal <= 10 %)")
    print(f"fictive variants/s:          {v['vectorised_per_s']:.0f} vectorised (B={v['batch']}) vs "
          f"{v['one_at_a_time_per_s']:.0f} one at a time = {v['ratio']:.2f}x  (identical results: {v['identical']})")
    print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
