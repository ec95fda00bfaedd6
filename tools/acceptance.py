#!/usr/bin/env python
"""Issue 4's acceptance measurement: the long runs, the dt/2 runs and the robustness battery of
both walking experiments, with the repository's own files (no candidate), printed as tables;
and issue 10's of the whole cat (``cat``: tools/acceptance_cat.py).

    .venv/bin/python tools/acceptance.py                 # the half bodies, everything (~2-4 min on 2 cores)
    .venv/bin/python tools/acceptance.py cat             # the whole cat: 22 runs of 30 s, 16 pushes (~4-6 min)
    .venv/bin/python tools/acceptance.py hindlegs --json out.json
    .venv/bin/python tools/acceptance.py --no-ranges     # skip the range scans

Every run goes through the product path (``npgdsl.body.sim.run_circuit`` via tools/gaitlib.py),
12 s each, metrics over seconds 2-12 (``npgdsl.analysis.analyze`` plus the checks of
``npgdsl.analysis.walks``). A run *walks* when ``walks.judge`` finds no fall, >= 4 cycles per leg,
speed 0.5-0.7 m/s, period CV < 5 %, phase 0.5 +- 0.1 and knee/ankle (elbow/wrist) joints clear of
the ground. The script exits 1 if a
nominal acceptance criterion of issue 4 fails.
"""
from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import acceptance_cat  # noqa: E402
import gaitlib  # noqa: E402

DUR = 12.0
_R: dict = {}


def _init():
    pass


def _task(args):
    exp, name, perturb, want_trace = args
    if exp not in _R:
        _R[exp] = gaitlib.Runner(exp)
    R = _R[exp]
    t0 = time.perf_counter()
    try:
        res, sc = R.run({}, perturb, DUR)
        j = gaitlib.judge(res, sc, exp)
        j["rtf"] = res.realtime_factor
        if want_trace and res.status == "ok":
            j["timing"] = gaitlib.joint_timing(res.trace, exp)
            j["timing_ok"] = gaitlib.timing_ok(j["timing"], exp)
    except Exception as e:  # noqa: BLE001
        j = {"walks": False, "fails": [f"error: {type(e).__name__}: {e}"]}
    j["wall"] = time.perf_counter() - t0
    return exp, name, j


def conditions(exp: str, ranges: bool) -> list[tuple[str, dict]]:
    bat = gaitlib.battery_for(exp)
    conds = list(bat.items())
    if not ranges:
        return conds
    d = math.radians
    legs = gaitlib.LEGS[exp]
    j0 = gaitlib.JOINTS[exp][0]
    for cm in (-2, -1.5, -0.5, 0.5, 1.5, 2):
        conds.append((f"support{cm:+g}cm", gaitlib.support_shift(exp, cm / 100)))
    if exp == "hindlegs":
        for f in (0.5, 0.6, 1.5, 2.0):
            conds.append((f"damping*{f:g}", {"support_damping": ("mul", f)}))
    else:
        for f in (0.0, 0.25, 2.0, 3.0):
            conds.append((f"push*{f:g}", {"push": ("mul", f)}))
    for v in (0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 1.0):
        conds.append((f"v0={v:g}", {"start_speed": ("set", v)}))
    for a in (-6, -3, 3, 6):
        conds.append((f"{legs[0]}.{j0}{a:+d}deg", {f"{legs[0]}.{j0}": ("add", d(a))}))
        conds.append((f"{legs[1]}.{j0}{a:+d}deg", {f"{legs[1]}.{j0}": ("add", d(a))}))
    for a in (-2, 2):
        conds.append((f"pitch{a:+d}deg", {"start_pitch": ("add", d(a))}))
    for f in (0.8, 1.2):
        conds.append((f"fmax*{f:g}", {"fmax_scale": ("set", f)}))
    conds.append(("friction 0.8", {"friction": ("set", 0.8)}))
    return conds


fmt = gaitlib.fmt


def report(exp: str, rs: dict) -> tuple[str, bool]:
    nom, half = rs["nominal"], rs.get("dt/2", {})
    L = [f"## {exp}", ""]
    verdicts = gaitlib.Verdicts(L)
    row = verdicts.row

    L += ["| metric | measured | target | |", "|---|---|---|---|"]
    sp = nom.get("speed")
    row("mean forward speed (m/s)", fmt(sp), "0.60 +- 0.05 (goal +- 0.03)", sp is not None and abs(sp - 0.6) <= 0.05)
    row("fall (girdle height band, settled vs min)", f"{fmt(nom.get('girdle_z'))} m mean, min {fmt(nom.get('girdle_z_min'))}, "
        f"SD {fmt(nom.get('girdle_z_sd'), '.4f')}", "no fall", nom.get("fell") is False)
    row("inner joints' clearance above their capsule radius (m)", fmt(nom.get("joint_clearance"), ".4f"),
        "> 0 (only the feet touch the ground)", (nom.get("joint_clearance") or 0) > 0)
    per = nom.get("period")
    L.append(f"| cycle period (s) | {fmt(per)} | 0.90-1.10 (cat) | "
             f"{'in band' if per and 0.9 <= per <= 1.1 else 'differs: docs/walking.md'} |")
    row("period CV (worst leg)", fmt(nom.get("cv"), ".4f"), "< 0.05", (nom.get("cv") or 1) < 0.05)
    row("left-right phase", fmt(nom.get("phase")), "0.5 +- 0.1", nom.get("phase") is not None and abs(nom["phase"] - 0.5) <= 0.1)
    L.append(f"| duty factor (foot contact) | {fmt(nom.get('duty'))} | 0.62-0.70 | |")
    L.append(f"| stance / swing (s) | {fmt(nom.get('stance'))} / {fmt(nom.get('swing'))} | 0.60-0.75 / 0.28-0.36 | |")
    L.append(f"| toe drag: flexor phase with the foot in contact | {fmt(nom.get('drag'))} | 0 | |")
    L.append(f"| NPG extensor / flexor phase (s) | {fmt(nom.get('npg_extensor'))} / {fmt(nom.get('npg_flexor'))} | | |")
    L.append(f"| stride v*T (m) | {fmt((sp or 0) * (nom.get('period') or 0))} | 0.55-0.65 | |")
    L.append(f"| trunk pitch (deg) | {fmt(nom.get('pitch'))} | | |")
    if nom.get("support_force") is not None:
        L.append(f"| support reaction force (N) | {fmt(nom.get('support_force'), '.4f')} | | |")
    row("time within 1 deg of a hard limit", fmt(nom.get("at_hard_limit"), ".4f") +
        (f" ({nom['limit_worst']})" if nom.get("limit_worst") else ""), "0", (nom.get("at_hard_limit") or 0) == 0)
    L.append(f"| real-time factor | {fmt(nom.get('rtf'), '.1f')} | | |")
    L.append("")
    tm = nom.get("timing", {})
    tok = nom.get("timing_ok", {})
    if tm:
        L += ["| leg | " + " | ".join(k for k in next(iter(tm.values()))) + " |",
              "|---|" + "---|" * len(next(iter(tm.values())))]
        for leg, d in tm.items():
            L.append(f"| {leg} | " + " | ".join(fmt(v, ".2f") for v in d.values()) + " |")
        L.append("")
        L += ["| joint timing (biomech.md 5d) | measured | target | |", "|---|---|---|---|"]
        for leg, checks in tok.items():
            for k, good in checks.items():
                row(f"{leg}: {k}", "yes" if good else "no", "yes", good)
        L.append("")
    if half:
        L += ["| dt/2 (0.25 ms) | dt | dt/2 | change |", "|---|---|---|---|"]
        for k in ("speed", "period", "duty", "stance", "swing", "phase"):
            a, b = nom.get(k), half.get(k)
            ch = f"{100 * (b - a) / a:+.2f} %" if a and b is not None else "-"
            L.append(f"| {k} | {fmt(a)} | {fmt(b)} | {ch} |")
        conv = all(nom.get(k) and half.get(k) is not None and abs(half[k] - nom[k]) / nom[k] <= 0.05
                   for k in ("speed", "period", "duty"))
        L.append("")
        L += ["| dt convergence | measured | target | |", "|---|---|---|---|"]
        row("converged (speed, period, duty within 5 % at dt/2)", "yes" if conv else "no", "yes", conv)
        L.append("")
    L += ["| condition | walks | speed | period | CV | phase | fails |", "|---|---|---|---|---|---|---|"]
    nw = 0
    for name, j in rs.items():
        nw += bool(j.get("walks"))
        L.append(f"| {name} | {'yes' if j.get('walks') else 'no'} | {fmt(j.get('speed'))} | {fmt(j.get('period'))} | "
                 f"{fmt(j.get('cv'), '.4f')} | {fmt(j.get('phase'))} | {', '.join(j.get('fails', []))} |")
    L.append("")
    L.append(f"{nw} of {len(rs)} conditions walk.")
    L.append("")
    return "\n".join(L), verdicts.ok


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("experiments", nargs="*", default=["hindlegs", "forelegs"],
                    help="hindlegs, forelegs, cat (default: the half bodies)")
    ap.add_argument("--no-ranges", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", help="write every run's metrics to this file")
    ap.add_argument("--from-json", help="print the tables of an earlier --json file, run nothing")
    a = ap.parse_args(argv)
    halves = [e for e in a.experiments if e != "cat"]
    if a.from_json:
        return 0 if _print_reports(a.experiments, json.loads(Path(a.from_json).read_text()), not a.no_ranges) else 1
    jobs = []
    for exp in halves:
        for name, p in conditions(exp, not a.no_ranges):
            jobs.append((exp, name, p, name == "nominal"))
    results: dict = {exp: {} for exp in halves}
    t0 = time.time()

    def log(what, j):
        verdict = "walks" if j.get("walks") else j.get("fails") if "fails" in j else (
            f"falls at {j['fall_time']:.2f} s" if j.get("fell") and j.get("fall_time") else "no fall" if not j.get("fell")
            else j.get("error") or "falls")
        print(f"[{time.time() - t0:.0f} s] {what}: {verdict}", file=sys.stderr, flush=True)

    with mp.get_context("fork").Pool(a.workers) as pool:
        for i, (exp, name, j) in enumerate(pool.imap_unordered(_task, jobs), 1):
            results[exp][name] = j
            log(f"{i}/{len(jobs)} {exp} {name}", j)
        if "cat" in a.experiments:
            results["cat"] = acceptance_cat.run_all(pool, log)
    all_ok = _print_reports(a.experiments, results, not a.no_ranges)
    if a.json:
        Path(a.json).write_text(json.dumps(results, default=str))
    return 0 if all_ok else 1


def _print_reports(experiments, results: dict, ranges: bool) -> bool:
    """Print each experiment's tables; True if every acceptance criterion holds."""
    all_ok = True
    for exp in experiments:
        if exp == "cat":
            text, ok = acceptance_cat.report(results["cat"])
        else:
            order = [n for n, _ in conditions(exp, ranges)]
            text, ok = report(exp, {n: results[exp][n] for n in order if n in results[exp]})
        all_ok &= ok
        print(text)
    return all_ok


if __name__ == "__main__":
    sys.exit(main())
