#!/usr/bin/env python
"""A scripted CMA-ES search of the whole cat's coordination and roll parameters (issue 10).

    nice -n 10 env PYTHONPATH=. .venv/bin/python tools/cat_search.py --out runs/cat-search1 --gens 15

Why not ``npgc tune``: its gait summary's ``fell`` misses a cat that has rolled onto its back
(the trunk box's centre stays above the fall band; the analysis engineer's issue-10 work fixes
that), and the early stages need a graded score. This script scores each candidate by the time
to the first fall over ``--duration`` s, by the same criterion as ``fall_time`` below: a hip or
shoulder joint line below 12 cm, or |roll| or |pitch| above 35 deg, and by the speed error
once it stands. Every candidate is one run of the product path (``run_circuit`` on the ``cat``
scenario, its ``set_files`` included); ``history.jsonl`` records them all and ``best.yaml`` is an
overrides file (``set:``) usable as ``--set-file`` or a scenario's ``set_files``.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from npgdsl.body.bind import body_checker  # noqa: E402
from npgdsl.body.scenario import load_scenario  # noqa: E402
from npgdsl.body.sim import run_circuit  # noqa: E402
from npgdsl.frontend import check_files  # noqa: E402

# name: (low, high, unit of the bounds as written in best.yaml, scale from that unit to SI)
SPACE = {
    "roll_tone": (0.0, 0.5, "", 1.0),
    "roll_k_stance": (0.0, 3.0, "", 1.0),
    "roll_k_swing": (0.0, 3.0, "", 1.0),
    "roll_kp": (0.0, 60.0, "", 1.0),
    "roll_kv": (0.0, 1.0, "s", 1.0),
    "roll_k_len": (2.0, 120.0, "", 1.0),
    "roll_kv_len": (0.0, 0.5, "s", 1.0),
    "coord_contra": (0.0, 1.0, "", 1.0),
    "coord_contra_fore": (0.0, 1.0, "", 1.0),
    "coord_touch": (0.05, 3.0, "", 1.0),
    "coord_ipsi": (0.0, 4.0, "", 1.0),
    "coord_fore_hold": (0.0, 1.0, "", 1.0),
    "coord_fore_gate": (0.0, 1.0, "", 1.0),
    "coord_swing_delay": (40.0, 200.0, "ms", 1e-3),
    "coord_land_delay": (20.0, 400.0, "ms", 1e-3),
    "coord_land_force": (0.5, 10.0, "N", 1.0),
    "coord_unload": (0.0, 2.0, "", 1.0),
    "coord_unload_force": (1.0, 15.0, "N", 1.0),
    "coord_lift": (0.0, 3.0, "", 1.0),
    "coord_unload_t1": (0.0, 1.0, "", 1.0),
    "coord_catch": (0.2, 5.0, "", 1.0),
    "coord_catch_kp": (0.0, 60.0, "", 1.0),
    "coord_catch_kv": (0.0, 1.0, "s", 1.0),
    "coord_catch_roll": (0.0, 0.15, "", 1.0),
    "coord_diag": (0.0, 1.0, "", 1.0),
    "coord_hind_hold": (0.0, 1.0, "", 1.0),
    "coord_wta": (0.0, 3.0, "", 1.0),
    "roll_width": (-0.1, 0.3, "", 1.0),
    "roll_place": (0.0, 3.0, "", 1.0),
    "roll_place_gain": (1.0, 10.0, "s/m", 1.0),
    "coord_stay": (0.0, 3.0, "", 1.0),
    "coord_release": (0.0, 2.0, "", 1.0),
    "coord_release_delay": (50.0, 350.0, "ms", 1e-3),
    "coord_speed_place": (0.0, 1.5, "", 1.0),
    "coord_speed_ref": (0.5, 0.8, "m/s", 1.0),
    "coord_speed_gain": (2.0, 30.0, "s/m", 1.0),
    "coord_speed_tau": (0.05, 1.0, "s", 1.0),
    "fore_drive": (0.4, 1.2, "", 1.0),
    "hind_drive": (0.2, 1.5, "", 1.0),
    "land_soft_hind": (0.0, 0.15, "", 1.0),
    "land_soft_fore": (0.0, 0.3, "", 1.0),
    "pitch_k_fore": (0.0, 2.0, "", 1.0),
    "pitch_k_hind": (0.0, 2.0, "", 1.0),
    "pitch_kp": (1.0, 30.0, "", 1.0),
    "pitch_kv": (0.0, 1.0, "s", 1.0),
    "trunk_com": (0.0, 3.0, "cm", 1e-2),
    # the legs' own timing through the PFCM's top terms (circuits/std/pfcm.circuit), for a scenario
    # that switches them on at drive 1 (hind_drive_top / fore_drive_top below it; docs/quadruped.md #65)
    "hind_aep_top": (0.0, 1.0, "", 1.0),
    "hind_swing_ip": (0.0, 0.1, "", 1.0),
    "fore_retract_top": (0.0, 0.05, "", 1.0),
    "body.girdles.hip.pitch": (0.0, 12.0, "deg", math.pi / 180),
    "body.girdles.shoulder.pitch": (-8.0, 4.0, "deg", math.pi / 180),
}


def fall_time(tr, limit_z=0.12, limit_angle=math.radians(35)) -> float | None:
    t = tr["time"]
    bad = (tr["hip.z"] < limit_z) | (tr["shoulder.z"] < limit_z) | (np.abs(tr["trunk.roll"]) > limit_angle) \
        | (np.abs(tr["trunk.pitch"]) > limit_angle)
    k = np.flatnonzero(bad)
    return float(t[k[0]]) if len(k) else None


class Runner:
    def __init__(self, scenario="cat", circuit=None):
        sc = load_scenario(scenario)
        circ = circuit or sc.circuit or str(ROOT / "circuits" / f"{scenario}.circuit")
        r = check_files([circ], body_checker=body_checker(sc.body, sc.legs))
        if not r.ok:
            raise SystemExit("\n".join(d.headline() for d in r.diagnostics))
        self.model = r.models[0]
        self.scenario = scenario
        self.base = sc
        self.compiled = None

    def current(self) -> dict:
        """Every value as the scenario runs it (SI), from the one parameter namespace: circuit
        symbols under the scenario's set files, scenario parameters, body values."""
        from npgdsl.params import Namespace

        return {n: p.default for n, p in Namespace(self.model, self.base).params.items() if p.default is not None}

    def run(self, values: dict, duration: float, neurons=(), extra=()):
        # a battery entry may run another scenario of the same circuit: "scenario=cat_rigs"
        other = [e.split("=", 1)[1] for e in extra if e.startswith("scenario=")]
        events = []
        for e in extra:  # "impulse=T,Jx,Jy": a trunk impulse (N*s) at T s, as the acceptance's pushes
            if e.startswith("impulse="):
                from npgdsl.events import parse_event_text

                t, jx, jy = (float(v) for v in e.split("=", 1)[1].split(","))
                events.append(parse_event_text(f"impulse body=trunk t={t!r}s J={jx!r},{jy!r},0 N*s"))
        extra = [e for e in extra if not e.startswith(("scenario=", "impulse=", "dur="))]
        scen = list(extra) + [f"{k}={v * SPACE[k][3]!r}{_si_unit(SPACE[k][2])}" for k, v in values.items()
                if k in self.base.params or k.startswith("body.")]
        circ = {k: v * SPACE[k][3] for k, v in values.items() if not (k in self.base.params or k.startswith("body."))}
        sc = load_scenario(other[-1] if other else self.scenario, scen)
        circ = {**sc.circuit_overrides(self.model), **circ}
        out, self.compiled = run_circuit(self.model, sc, overrides=circ, compiled=self.compiled, duration=duration,
                                         neurons=neurons, events=events)
        return out


def _si_unit(u: str) -> str:
    return {"": "", "s": "s", "ms": "s", "cm": "m", "deg": "rad", "N": "N", "s/m": "s/m", "m/s": "m/s"}[u]


# the lateral-sequence walk: each leg's touchdown phase in LH's cycle
LATERAL = {"LF": 0.25, "RH": 0.5, "RF": 0.75}


def gait_error(tr, t0: float, t1: float, target=LATERAL) -> float | None:
    """The mean circular distance (0-0.5) of each leg's touchdown phase in LH's cycle from
    ``target`` over [t0, t1], times the vector strength (a drifting phase counts as 0.25
    off); None when LH makes fewer than three touchdowns there."""
    from npgdsl.analysis.gait import relative_phases
    from npgdsl.analysis.summary import leg_cycles

    t = tr["time"]
    sel = (t >= t0) & (t <= t1)
    if sel.sum() < 10:
        return None
    tds = {leg: [c[0] for c in leg_cycles(t[sel], tr[f"{leg}.contact"][sel], t0)] for leg in ("LH", *target)}
    if len(tds["LH"]) < 3:
        return None
    rel = relative_phases(tds, "LH")
    err = []
    for leg, want in target.items():
        m, r = rel[leg]["mean"], rel[leg]["strength"]
        if m is None:
            err.append(0.5)
            continue
        d = abs((m - want + 0.5) % 1.0 - 0.5)
        err.append(r * d + (1 - r) * 0.25)
    return float(np.mean(err))


def score(out, duration: float, gait: str | None = None, push_at: float | None = None,
          gait_weight: float = 20.0, speed: float = 0.6, duty: float | None = None,
          duty_weight: float = 50.0) -> tuple[float, dict]:
    tr = out.trace
    tf = fall_time(tr)
    t_end = tf if tf is not None else float(tr["time"][-1])
    x = tr["trunk.x"]
    t = tr["time"]
    k = np.searchsorted(t, t_end)
    sel = (t >= 1.0) & (t <= t_end)
    v = float((x[sel][-1] - x[sel][0]) / (t[sel][-1] - t[sel][0])) if sel.sum() > 10 else 0.0
    s = 3.0 * (duration - t_end) + (0 if tf is None else 5.0) + abs(v - speed) / 0.1
    info = {"fall": tf, "t_end": t_end, "speed": v, "x": float(x[min(k, len(x) - 1)])}
    if push_at is not None and tf is None:
        # a push survived: half a point per stride it takes to return (npgdsl.analysis.recovery:
        # phases within 0.05, speed within 5 %), 5 if it does not return in the run
        from npgdsl.analysis.recovery import recovery

        n = recovery(tr, push_at, settle=2.0).get("strides")
        info["recovery"] = n
        s += 5.0 if n is None else 0.5 * n
    if gait == "lateral":
        # gait_weight (20) per cycle of phase error (a trot: 0.17 off, 3.3), over the walk before any fall
        e = gait_error(tr, 1.0, t_end)
        info["gait_error"] = e
        s += gait_weight * (0.5 if e is None else e)
    if duty is not None and tf is None and push_at is None:
        # duty_weight (50) per unit of each leg's duty factor below ``duty`` (the acceptance's
        # analysis, npgdsl.analysis.analyze, after 2 s): 0.5 a leg per 0.01 short at the default
        from npgdsl.analysis import analyze

        legs = analyze(tr, settle=2.0).legs
        d = {leg: (legs[leg].duty_factor if leg in legs else None) for leg in ("LH", "RH", "LF", "RF")}
        info["duty"] = d
        s += duty_weight * sum(max(0.0, duty - (v if v is not None else 0.0)) for v in d.values())
    return s, info


def main(argv=None) -> int:
    import cma

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=str(ROOT / "runs/cat-search"))
    ap.add_argument("--duration", type=float, default=6.0)
    ap.add_argument("--gens", type=int, default=15)
    ap.add_argument("--pop", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--sigma", type=float, default=0.3)
    ap.add_argument("--scenario", default="cat", help="a scenario name or file (default cat)")
    ap.add_argument("--agg", choices=("mean", "max"), default="mean",
                    help="how the battery's scores combine: their mean, or the worst (a basin, not a spike)")
    ap.add_argument("--start", help="a best.yaml or history line's values (JSON) to start from")
    ap.add_argument("--battery", nargs="*", default=[],
                    help="extra runs per candidate, each a comma-separated list of scenario --set values "
                         "(e.g. start_speed=0.55m/s, or scenario=cat_rigs for another scenario of the same "
                         "circuit, or 'impulse=T,Jx,Jy;dur=12': a trunk push, scored by its recovery too); the "
                         "score is the mean over the nominal run and these")
    ap.add_argument("--fresh", type=json.loads, default=None,
                    help="JSON {name: value} of where values absent from --start begin (default: where the "
                         "scenario leaves them, the circuit's value under its set files, else the middle of their "
                         "range; with --fresh, every absent value at its given value or its range's low end)")
    ap.add_argument("--gait", choices=("lateral",), default=None,
                    help="also score the touchdown phases against the lateral-sequence walk (LF 0.25, RH 0.5, "
                         "RF 0.75 of LH's cycle)")
    ap.add_argument("--gait-weight", type=float, default=20.0,
                    help="with --gait: the score per cycle of mean phase error (default 20: a trot scores 3.3, as "
                         "much as about a second of fall)")
    ap.add_argument("--speed", type=float, default=0.6,
                    help="the speed the score asks for (m/s; default 0.6, the issue's walk): 1 per 0.1 m/s off")
    ap.add_argument("--duty", type=float, default=None,
                    help="also score every leg's duty factor below this (the acceptance asks 0.60-0.75), on the "
                         "runs without a push that walk to the end")
    ap.add_argument("--duty-weight", type=float, default=50.0,
                    help="with --duty: the score per unit of duty factor short, summed over the legs (default "
                         "50: 0.5 a leg per 0.01)")
    ap.add_argument("--params", nargs="*", default=None,
                    help="search only these SPACE names; the others keep the scenario's values (its set_files)")
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    R = Runner(a.scenario)
    names = list(a.params) if a.params else list(SPACE)
    bad = [n for n in names if n not in SPACE]
    if bad:
        raise SystemExit(f"not in the search space: {', '.join(bad)}")
    x0 = start_point(names, R.current(), _start_values(a.start) if a.start else None, a.fresh)
    es = cma.CMAEvolutionStrategy(x0, a.sigma, {"bounds": [0, 1], "popsize": a.pop, "seed": a.seed, "verbose": -9})
    best = None
    hist = open(out / "history.jsonl", "a")
    for g in range(a.gens):
        X = es.ask()
        F = []
        for x in X:
            vals = {n: float(SPACE[n][0] + xi * (SPACE[n][1] - SPACE[n][0])) for n, xi in zip(names, x)}
            try:
                ss, infos = [], []
                for extra in [""] + list(a.battery):
                    ex = _entries(extra)
                    dur = next((float(e[4:]) for e in ex if e.startswith("dur=")), a.duration)
                    push = next((float(e.split("=", 1)[1].split(",")[0]) for e in ex if e.startswith("impulse=")), None)
                    # a short run first: most candidates fall in it, and the long run is not needed
                    o = R.run(vals, min(2.0, dur), extra=ex)
                    if fall_time(o.trace) is None and dur > 2.0:
                        o = R.run(vals, dur, extra=ex)
                    s1, i1 = score(o, dur, a.gait, push, a.gait_weight, a.speed, a.duty, a.duty_weight)
                    ss.append(s1)
                    infos.append(i1)
                s = float(np.mean(ss) if a.agg == "mean" else np.max(ss))
                info = dict(infos[0])
                if a.battery:
                    info["battery_falls"] = [i.get("fall") for i in infos]
            except Exception as e:  # a candidate the body or the kernel refuses
                s, info = 100.0, {"error": str(e)[:200]}
            F.append(s)
            rec = {"gen": g, "score": s, **info, "values": vals}
            hist.write(json.dumps(rec) + "\n")
            hist.flush()
            if best is None or s < best["score"]:
                best = rec
                _write_best(out / "best.yaml", best)
        es.tell(X, F)
        print(f"gen {g}: best {min(F):.3f} median {float(np.median(F)):.3f}; so far {best['score']:.3f} "
              f"(fall {best.get('fall')}, speed {best.get('speed', 0):.3f})", flush=True)
    return 0


def start_point(names, current: dict, start: dict | None = None, fresh: dict | None = None) -> list[float]:
    """Where the search begins, in [0, 1] per name: a value of ``start`` (SPACE's units) if it has
    one; else with ``fresh`` its value there or its range's low end; else where the scenario
    leaves it (``current``: SI, ``Runner.current``), or mid-range for a name the circuit lacks."""
    def unit(n, v):
        lo, hi = SPACE[n][:2]
        return min(1.0, max(0.0, (v - lo) / (hi - lo)))

    x0 = []
    for n in names:
        if start and n in start:
            x0.append(unit(n, start[n]))
        elif fresh is not None:
            x0.append(unit(n, fresh.get(n, SPACE[n][0])))
        elif n in current:
            x0.append(unit(n, current[n] / SPACE[n][3]))
        else:
            x0.append(0.5)
    return x0


def _entries(extra: str) -> list[str]:
    """A battery entry's parts: comma-separated NAME=VALUE, except that impulse=T,Jx,Jy keeps
    its commas (separate parts with ';' then: "impulse=5.0,0.45,0;dur=12")."""
    if ";" in extra or extra.startswith("impulse="):
        return [e for e in extra.split(";") if e]
    return [e for e in extra.split(",") if e]


def _start_values(src: str) -> dict:
    """A start point: a best.yaml (its ``set:``, in the units SPACE writes), a JSON file or a JSON text."""
    p = Path(src)
    if p.exists() and p.suffix in (".yaml", ".yml"):
        import yaml

        out = {}
        for k, v in (yaml.safe_load(p.read_text()).get("set") or {}).items():
            if k in SPACE:
                out[k] = float(str(v).split()[0])
        return out
    return json.loads(p.read_text()) if p.exists() else json.loads(src)


def _write_best(path: Path, rec: dict) -> None:
    lines = [f"# tools/cat_search.py best: score {rec['score']:.4f}, fall {rec.get('fall')}, "
             f"speed {rec.get('speed', 0):.3f} m/s (generation {rec['gen']})", "set:"]
    for k, v in rec["values"].items():
        u = SPACE[k][2]
        lines.append(f'  "{k}": "{v!r} {u}"' if u else f'  "{k}": {v!r}')
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())
