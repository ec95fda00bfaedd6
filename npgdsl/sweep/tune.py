"""``npgc tune``: CMA-ES over a tune file's parameters, each candidate scored on a battery of runs.

Each generation: ``ask`` the candidates (in [0, 1] per parameter, mapped to the
bounds, linearly or on a log scale), expand every candidate into its battery of
perturbed runs, run them all on the engine (any completion order), score every
candidate in the plan's order, ``tell``, then save, atomically:

``DIR/state.pkl``      the CMA-ES object, NumPy's global RNG state (cma draws from
                       it) and the history: a killed run resumes at the generation
                       it was in, and the finished runs of that generation are read
                       back from ``DIR/rows.jsonl`` instead of being run again
``DIR/history.csv``    one row per candidate: generation, candidate, parameters,
                       objective, and the term value of each battery run
``DIR/best.yaml``      the best parameters as an overrides file (``npgc sim --set-file``,
                       ``set_files:`` of a sweep or tune file)
``DIR/objective.png``  best, median and best-so-far objective per generation
"""
from __future__ import annotations

import io
import pickle
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from rich.console import Console

from .engine import make_engine
from .spec import TunePlan, load_tune, write_set_file
from .sweep import begin, outcome, progress_bar, warm_up
from ..io.atomic import atomic_write_bytes

__all__ = ["run_tune", "TuneResult", "plot_history"]

STATE_VERSION = 1


@dataclass
class TuneResult:
    out: Path
    generations: int
    best_value: float
    best: dict[str, float]
    best_file: Path
    plot: Path | None
    history: list[dict]
    evaluations: int  # runs executed by this invocation
    wall: float
    engine: str
    stop: dict


def _atomic(path: Path, data: bytes) -> None:
    atomic_write_bytes(path, data, fsync=True)


def _new_es(plan: TunePlan):
    import cma

    opts = {"seed": plan.seed, "bounds": [0.0, 1.0], "verbose": -9, "maxiter": plan.generations,
            "verb_log": 0, "verb_disp": 0, "tolflatfitness": 10 ** 9}
    if plan.population:
        opts["popsize"] = plan.population
    if len(plan.names) == 1:
        # cma needs at least 2 dimensions: a second, inert coordinate
        x0 = list(plan.x0) + [0.5]
    else:
        x0 = list(plan.x0)
    return cma.CMAEvolutionStrategy(x0, plan.sigma, opts)


def plot_history(history: list[dict], path: Path, title: str) -> Path | None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover
        return None
    gens = sorted({h["generation"] for h in history})
    if not gens:
        return None
    best = [min(h["objective"] for h in history if h["generation"] == g) for g in gens]
    med = [float(np.median([h["objective"] for h in history if h["generation"] == g])) for g in gens]
    so_far = list(np.minimum.accumulate(best))
    fig, ax = plt.subplots(figsize=(6, 3.6), dpi=120)
    ax.plot(gens, med, "o-", color="0.6", label="median of the generation", ms=3)
    ax.plot(gens, best, "o-", color="C0", label="best of the generation", ms=3)
    ax.plot(gens, so_far, "-", color="C3", label="best so far")
    if all(v > 0 for v in best + med):
        ax.set_yscale("log")
    ax.set_xlabel("generation")
    ax.set_ylabel("objective")
    ax.set_title(title)
    ax.legend(fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    _atomic(path, buf.getvalue())
    return path


def _write_history(history: list[dict], plan: TunePlan, path: Path) -> None:
    import pandas as pd

    cols = ["generation", "candidate", *plan.names, "objective", *[f"run.{b[0]}" for b in plan.battery]]
    df = pd.DataFrame.from_records([{**{"generation": h["generation"], "candidate": h["candidate"],
                                        "objective": h["objective"]}, **h["params"],
                                     **{f"run.{n}": v for n, v in zip([b[0] for b in plan.battery], h["runs"])}}
                                    for h in history], columns=cols)
    _atomic(path, df.to_csv(index=False).encode())


def run_tune(path: str | Path, workers: int | None = None, scheduler: str | None = None,
             out: str | Path | None = None, console: Console | None = None) -> TuneResult:
    t_start = time.perf_counter()
    console, plan, out, spec, store = begin(load_tune, path, out, console)
    with store:
        state_path = out / "state.pkl"
        if state_path.exists():
            with open(state_path, "rb") as f:
                st = pickle.load(f)
            if st.get("version") != STATE_VERSION or st.get("fingerprint") != plan.fingerprint:
                from ..errors import UserError

                raise UserError("S031", f"{state_path} belongs to another tuning run", "give another --out DIR")
            es, history = st["es"], st["history"]
            np.random.set_state(st["np_random"])
            gen = st["generation"]
            console.print(f"tune {plan.name}: resuming at generation {gen + 1} of {plan.generations} ({out})")
        else:
            es = _new_es(plan)
            history, gen = [], 0
        engine = None
        evaluations = 0
        engine_name = "nothing to run"
        try:
            while gen < plan.generations and not es.stop():
                X = es.ask()
                cands = [plan.decode(np.asarray(x)[: len(plan.names)]) for x in X]
                per_cand: list[list[str]] = []
                tasks: dict[str, dict] = {}
                for c in cands:
                    ids = []
                    for bname, rid, vals, job in plan.battery_jobs(c):
                        ids.append(rid)
                        if rid not in tasks and rid not in store:
                            tasks[rid] = {**job, "params": vals, "battery": bname}
                    per_cand.append(ids)
                todo = list(tasks.values())
                if todo:
                    if engine is None:
                        warm_up(spec, todo, None)
                        engine = make_engine(spec, workers, scheduler)
                        engine_name = engine.description
                        console.print(f"tune {plan.name}: {len(plan.names)} parameter(s), population {len(X)}, "
                                      f"battery of {len(plan.battery)}, on {engine_name} -> {out}")
                    jobs = [[{k: v for k, v in t.items() if k not in ("params", "battery")}] for t in todo]
                    with progress_bar(console, f"generation {gen + 1}/{plan.generations}") as prog:
                        failed = 0
                        bar = prog.add_task("gen", total=len(todo), failed=0)
                        for results in engine.run(jobs):
                            rows = []
                            for r in results:
                                t = tasks[r["run_id"]]
                                rows.append({"run_id": r["run_id"], "generation": gen, "battery": t["battery"],
                                             "params": t["params"], "metrics": r.get("metrics") or {},
                                             **outcome(r)})
                            store.append(rows)
                            evaluations += len(rows)
                            failed += sum(1 for r in rows if r["status"] != "ok")
                            prog.update(bar, advance=len(rows), failed=failed)
                fvals = []
                for i, (c, ids) in enumerate(zip(cands, per_cand)):
                    rows = [store.rows[rid] for rid in ids]
                    f, vals = plan.value([(r.get("status"), r.get("metrics")) for r in rows])
                    fvals.append(f)
                    history.append({"generation": gen + 1, "candidate": i, "params": c, "objective": f, "runs": vals})
                es.tell(X, fvals)
                gen += 1
                best = min(history, key=lambda h: (h["objective"], h["generation"], h["candidate"]))
                console.print(f"generation {gen}/{plan.generations}: best {min(fvals):.6g}, "
                              f"median {float(np.median(fvals)):.6g}, best so far {best['objective']:.6g}")
                state = {"version": STATE_VERSION, "fingerprint": plan.fingerprint, "es": es,
                         "np_random": np.random.get_state(), "generation": gen, "history": history}
                _atomic(state_path, pickle.dumps(state))
                _write_outputs(plan, history, out)
        finally:
            if engine is not None:
                engine.close()
        if not history:
            from ..errors import UserError

            raise UserError("S032", f"tune {plan.name}: no generation was evaluated")
        best_file, plot = _write_outputs(plan, history, out)
        best = min(history, key=lambda h: (h["objective"], h["generation"], h["candidate"]))
    return TuneResult(out, gen, best["objective"], best["params"], best_file, plot, history, evaluations,
                      time.perf_counter() - t_start, engine_name, dict(es.stop()))


def _write_outputs(plan: TunePlan, history: list[dict], out: Path):
    best = min(history, key=lambda h: (h["objective"], h["generation"], h["candidate"]))
    _write_history(history, plan, out / "history.csv")
    fixed = {k: v for k, v in plan.fixed.items() if plan.info.params[k].origin != "run"}
    values = {**fixed, **best["params"]}
    values = {k: v for k, v in values.items() if plan.info.params[k].origin != "run"}
    header = (f"best parameters of `npgc tune {Path(plan.path).name}` ({plan.name}): objective "
              f"{best['objective']:.6g} at generation {best['generation']}, candidate {best['candidate']}\n"
              f"use: npgc sim {plan.info.name if plan.info.kind == 'body' else plan.info.circuit_path} "
              f"--set-file best.yaml, or `set_files: [best.yaml]` in a sweep, tune"
              f"{' or scenario' if plan.info.kind == 'body' else ''} file")
    if all(plan.info.params[k].origin not in ("scenario", "body") for k in values):
        header += f"\nor, in circuit {plan.info.model.name}: set \"best.yaml\" (the path relative to the circuit file)"
    if any(plan.info.params[k].origin == "run" for k in plan.fixed):
        header += "\nnot included: dt of the bodyless runs (pass --dt to npgc sim)"
    best_file = write_set_file(out / "best.yaml", values, plan.info, header)
    plot = plot_history(history, out / "objective.png", f"npgc tune {plan.name}")
    return best_file, plot
