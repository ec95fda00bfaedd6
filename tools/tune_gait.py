#!/usr/bin/env python
"""Tune a walking experiment on a robustness battery (issue 4): CMA-ES over body, scenario and
circuit values, each candidate scored on perturbed runs, not on one nominal run.

    .venv/bin/python tools/tune_gait.py search tools/tune_spaces/hindlegs.yaml --out tools/tune_runs/hind1
    .venv/bin/python tools/tune_gait.py eval hindlegs [--cand tools/tune_runs/hind1/best.json] [--duration 12]

``search`` reads a *space* file (YAML):

    experiment: hindlegs           # or forelegs
    duration: 10                   # s per run (2 s settling + the analysed window)
    generations: 12
    popsize: 8
    sigma: 0.5                     # CMA-ES step, in units of each parameter's spread
    seed: 1
    start: {KEY: VALUE, ...}       # candidate the search starts from (gaitlib key syntax)
    battery: [nominal, dt/2, ...]  # names from tools/gaitlib.py BATTERY (default: all)
    params:
      - {key: "body:leg_types.hind.muscles.IP.fmax", unit: N, rel: 0.15}       # log-normal spread 15 %
      - {key: "scn:LH.hip", unit: deg, abs: 4, lo: -60, hi: -20}               # absolute spread 4 deg

Keys are the candidate keys of tools/gaitlib.py: ``body:<YAML key path>`` (written into the body
with the unit), ``scn:<scenario parameter>``, ``circ:<circuit param>``. A parameter's base value
is its value in ``start``, else in the current body / scenario / circuit files.

Scoring (lower is better): every candidate first runs the nominal condition; one that does not
walk there scores ``10 - partial`` and stops. One that walks runs the rest of the battery:

    J = -(number of battery runs that walk) + 0.5 * nominal error + 2 * dt/2 mismatch

where a run *walks* per ``gaitlib.judge`` (no fall, >= 4 cycles per leg, speed 0.5-0.7 m/s, period
CV < 5 %, left-right phase 0.5 +- 0.1, joints clear of the ground), the nominal error is
``|speed - 0.6|/0.03 + |phase - 0.5|/0.1 + max(0, 0.9 - period)/0.1 + max(0, 0.28 - swing)/0.04``
(the cat bands of biomech.md 5c; each term is 1 at the edge of its band; with ``cat_terms: true``
also half of ``cat_error``: toe drag in swing, ankle dorsiflexion, PEP) and the dt/2 mismatch is
the largest relative change of speed, period and duty between dt and dt/2 above 5 %.

Two worker processes (``--workers``), each compiling the kernel once and building its DART worlds
per run; a generation's runs are spread over them. Every evaluation is appended to
``OUT/log.jsonl`` as it finishes; ``OUT/best.json`` holds the best candidate; a search started
again with the same ``--out`` reads the log back and continues from the best candidate so far
(the CMA state restarts around it).
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import gaitlib  # noqa: E402

_R = None  # the worker's Runner


def _init(experiment: str, scenario_path: str | None):
    global _R
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    _R = gaitlib.Runner(experiment, scenario_path)


def _task(args):
    cid, cand, cond, perturb, duration = args
    t0 = time.perf_counter()
    try:
        res, sc = _R.run(cand, perturb, duration)
        j = gaitlib.judge(res, sc, _R.name)
    except Exception as e:  # noqa: BLE001 - a failed run is a result
        j = {"walks": False, "fails": [f"error: {type(e).__name__}: {str(e)[:200]}"]}
    j["wall"] = time.perf_counter() - t0
    return cid, cond, j


# --------------------------------------------------------------------------
# Parameters
# --------------------------------------------------------------------------


def _unit_factor(unit: str) -> float:
    from npgdsl.units import parse_quantity

    if not unit:
        return 1.0
    return parse_quantity("1 " + unit)[0]


def _get_path(d, path):
    for k in path.split("."):
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


class Space:
    def __init__(self, spec: dict, runner_base):
        self.spec = spec
        self.params = spec["params"]
        self.start = dict(spec.get("start") or {})
        self.base = []
        for p in self.params:
            f = _unit_factor(p.get("unit", ""))
            p["_f"] = f
            key = p["key"]
            if key in self.start:
                v = self._si(key, self.start[key], f)
            else:
                v = self._current(key, runner_base)
            if v is None:
                raise SystemExit(f"no base value for {key}: give it in 'start'")
            self.base.append(v)
        self.base = np.array(self.base)

    @staticmethod
    def _si(key, v, f):
        from npgdsl.units import parse_quantity

        if isinstance(v, str):
            return parse_quantity(v)[0] if not v.replace(".", "", 1).replace("-", "", 1).isdigit() else float(v)
        return float(v) if not key.startswith("body:") else float(v) * f

    @staticmethod
    def _current(key, R):
        from npgdsl.symbols import evaluate_symbols
        from npgdsl.units import parse_quantity

        if key.startswith("scn:"):
            return R.base.params.get(key[4:])
        if key.startswith("circ:"):
            return evaluate_symbols(R.model).get(key[5:])
        v = _get_path(R.body_src.data, key[5:])
        if v is None:
            return None
        return parse_quantity(v)[0] if isinstance(v, str) else float(v)

    def decode(self, z: np.ndarray) -> dict:
        """Candidate (gaitlib keys) for the normalised point z (0 = the base)."""
        cand = dict(self.start)
        for p, b, zi in zip(self.params, self.base, z):
            if "rel" in p:
                v = b * math.exp(float(zi) * p["rel"])
            else:
                v = b + float(zi) * p["abs"] * p["_f"]
            lo, hi = p.get("lo"), p.get("hi")
            if lo is not None:
                v = max(v, lo * p["_f"])
            if hi is not None:
                v = min(v, hi * p["_f"])
            key = p["key"]
            if key.startswith("body:"):
                u = p.get("unit", "")
                cand[key] = f"{v / p['_f']:.5g} {u}".strip() if u else float(f"{v:.5g}")
            else:
                cand[key] = float(f"{v:.6g}")
        return cand

    def encode(self, cand: dict) -> np.ndarray:
        z = []
        for p, b in zip(self.params, self.base):
            key = p["key"]
            if key not in cand:
                z.append(0.0)
                continue
            v = self._si(key, cand[key], p["_f"])
            z.append(math.log(v / b) / p["rel"] if "rel" in p else (v - b) / (p["abs"] * p["_f"]))
        return np.array(z)


# --------------------------------------------------------------------------
# Scoring
# --------------------------------------------------------------------------


def partial(j: dict) -> float:
    """0..1 credit for a run that does not walk (so that the search is not blind)."""
    if j.get("walks"):
        return 1.0
    c = min(j.get("cycles") or 0, 8) / 8.0
    s = j.get("speed")
    sp = max(0.0, 1.0 - abs(s - 0.6) / 0.4) if s is not None else 0.0
    alive = 0.0 if j.get("fell", True) else 1.0
    p = 0.4 * c * alive + 0.3 * sp * alive + 0.3 * c
    p -= 0.05 * len(j.get("fails", []))
    p -= 0.3 * min(1.0, (j.get("at_hard_limit") or 0.0) / 0.05)
    m = j.get("joint_clearance")
    if m is not None and m <= 0:
        p -= 0.2 * min(1.0, -m / 0.005)
    return p


CAT_TERMS = False  # set from the space file's `cat_terms` (hind legs): see cat_error


def cat_error(j: dict) -> float:
    """How far the nominal gait is from the cat (biomech.md 5d), each term 1 at 10 % / 10 deg past
    its edge: toe drag in swing above 10 % of the flexor phase; ankle dorsiflexion below 100 deg
    anatomical; thigh more than 10 deg behind vertical at the PEP (the cat's stays 9 deg forward)."""
    e = max(0.0, (j.get("drag") or 0.0) - 0.1) / 0.1
    if j.get("ankle_min_anat") is not None:
        e += max(0.0, 100.0 - j["ankle_min_anat"]) / 10.0
    if j.get("thigh_range") is not None:
        e += max(0.0, -j["thigh_range"][0] - 10.0) / 10.0
    return e


def nominal_error(j: dict) -> float:
    e = abs(j["speed"] - 0.6) / 0.03 + abs(j["phase"] - 0.5) / 0.1
    e += max(0.0, 0.9 - j["period"]) / 0.1 + max(0.0, 0.28 - (j.get("swing") or 0.0)) / 0.04
    if CAT_TERMS:
        e += 0.5 * cat_error(j)
    return e


def dt_mismatch(a: dict, b: dict) -> float:
    if not (a.get("walks") and b.get("walks")):
        return 1.0
    worst = 0.0
    for k in ("speed", "period", "duty"):
        if a.get(k) and b.get(k):
            worst = max(worst, abs(b[k] - a[k]) / abs(a[k]))
    return max(0.0, worst - 0.05) * 10.0


def score(results: dict) -> tuple[float, int, int]:
    """(J, runs that walk, runs) of a candidate's battery results."""
    nom = results.get("nominal")
    if nom is None or not nom.get("walks"):
        return 10.0 - partial(nom or {}), 0, len(results)
    n_walk = sum(1 for j in results.values() if j.get("walks"))
    J = -n_walk - 0.1 * sum(partial(j) for j in results.values() if not j.get("walks"))
    J += 0.5 * nominal_error(nom)
    if "dt/2" in results:
        J += 2.0 * dt_mismatch(nom, results["dt/2"])
    return J, n_walk, len(results)


# --------------------------------------------------------------------------
# Search
# --------------------------------------------------------------------------


def evaluate(pool, cands: list[dict], battery: dict, duration: float, log) -> list[dict]:
    """Battery results per candidate: nominal for all first, the rest for those that walk."""
    res = [dict() for _ in cands]
    jobs = [(i, c, "nominal", battery["nominal"], duration) for i, c in enumerate(cands)]
    for cid, cond, j in pool.imap_unordered(_task, jobs):
        res[cid][cond] = j
    jobs = [(i, c, k, p, duration) for i, c in enumerate(cands) if res[i]["nominal"].get("walks")
            for k, p in battery.items() if k != "nominal"]
    for cid, cond, j in pool.imap_unordered(_task, jobs):
        res[cid][cond] = j
    return res


def _brief(j: dict) -> str:
    if not j:
        return "-"
    if "speed" not in j or j.get("speed") is None:
        return ",".join(j.get("fails", []))[:40]
    per = j.get("period")
    return (f"{'W' if j.get('walks') else '.'} v{j['speed']:.3f} T{per if per is None else round(per, 3)} "
            f"ph{j['phase'] if j.get('phase') is None else round(j['phase'], 2)} {','.join(j.get('fails', []))}")


def search(args):
    global CAT_TERMS
    spec = yaml.safe_load(Path(args.space).read_text())
    exp = spec["experiment"]
    CAT_TERMS = bool(spec.get("cat_terms", False))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    R0 = gaitlib.Runner(exp, spec.get("scenario_path"))
    space = Space(spec, R0)
    full = gaitlib.battery_for(exp)
    names = spec.get("battery") or list(full)
    battery = {k: full[k] for k in names}
    duration = float(spec.get("duration", 10))
    import cma

    logp = out / "log.jsonl"
    best = None
    if logp.exists():
        for line in logp.read_text().splitlines():
            rec = json.loads(line)
            if best is None or rec["J"] < best["J"]:
                best = rec
    x0 = space.encode(best["cand"]) if best else np.zeros(len(space.params))
    es = cma.CMAEvolutionStrategy(x0, float(spec.get("sigma", 0.5)),
                                  {"popsize": int(spec.get("popsize", 8)), "seed": int(spec.get("seed", 1)),
                                   "verbose": -9, "bounds": [-4, 4]})
    gens = int(args.generations or spec.get("generations", 10))
    ctx = mp.get_context("fork")
    with ctx.Pool(args.workers, initializer=_init, initargs=(exp, spec.get("scenario_path"))) as pool:
        if best is None:  # score the start point first
            c0 = space.decode(x0)
            r0 = evaluate(pool, [c0], battery, duration, None)[0]
            J, nw, n = score(r0)
            best = {"gen": -1, "J": J, "walk": nw, "runs": n, "cand": c0, "results": r0}
            with logp.open("a") as f:
                f.write(json.dumps(best) + "\n")
            print(f"start: J={J:.2f} walks {nw}/{n} nominal {_brief(r0['nominal'])}", flush=True)
        for g in range(gens):
            t0 = time.time()
            X = es.ask()
            cands = [space.decode(x) for x in X]
            rs = evaluate(pool, cands, battery, duration, None)
            Js = []
            with logp.open("a") as f:
                for x, c, r in zip(X, cands, rs):
                    J, nw, n = score(r)
                    Js.append(J)
                    rec = {"gen": g, "J": J, "walk": nw, "runs": n, "cand": c, "results": r}
                    f.write(json.dumps(rec) + "\n")
                    if J < best["J"]:
                        best = rec
                        (out / "best.json").write_text(json.dumps(rec, indent=1))
            es.tell(X, Js)
            print(f"gen {g}: {time.time() - t0:.0f} s, J min {min(Js):.2f} median {np.median(Js):.2f}; best J "
                  f"{best['J']:.2f} walks {best['walk']}/{best['runs']} nominal {_brief(best['results']['nominal'])}",
                  flush=True)
    (out / "best.json").write_text(json.dumps(best, indent=1))
    print(json.dumps(best["cand"], indent=1))


def eval_cmd(args):
    exp = args.experiment
    cand = {}
    if args.cand:
        d = json.loads(Path(args.cand).read_text())
        cand = d.get("cand", d)
    full = gaitlib.battery_for(exp)
    names = args.conditions.split(",") if args.conditions else list(full)
    ctx = mp.get_context("fork")
    with ctx.Pool(args.workers, initializer=_init, initargs=(exp, args.scenario)) as pool:
        jobs = [(0, cand, k, full[k], args.duration) for k in names]
        rs = {cond: j for _, cond, j in pool.imap_unordered(_task, jobs)}
    for k in names:
        print(f"{k:14s} {_brief(rs[k])}")
    J, nw, n = score(rs)
    print(f"J = {J:.2f}, walks {nw}/{n}")
    if args.json:
        Path(args.json).write_text(json.dumps(rs, indent=1))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("search")
    s.add_argument("space")
    s.add_argument("--out", required=True)
    s.add_argument("--workers", type=int, default=2)
    s.add_argument("--generations", type=int)
    e = sub.add_parser("eval")
    e.add_argument("experiment", choices=list(gaitlib.CIRCUITS))
    e.add_argument("--cand")
    e.add_argument("--scenario")
    e.add_argument("--duration", type=float, default=10.0)
    e.add_argument("--conditions")
    e.add_argument("--workers", type=int, default=2)
    e.add_argument("--json")
    a = ap.parse_args(argv)
    search(a) if a.cmd == "search" else eval_cmd(a)


if __name__ == "__main__":
    main()
