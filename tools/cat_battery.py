#!/usr/bin/env python
"""The whole cat's battery (issue 10; docs/quadruped.md): the ``cat`` scenario as its files say,
plus optional overrides, run at nominal, dt/2, start speed 0.55 and 0.65 m/s; prints each
condition's time to fall (tools/cat_search.py's criterion) and speed.

    nice -n 10 env PYTHONPATH=. .venv/bin/python tools/cat_battery.py [--scenario cat] [--duration 30] [--set name=value ...]

``--set`` values are circuit params (``coord_lift=1``) or scenario parameters
(``start_speed=0.6m/s``); ``--set-file`` adds ``set:`` overrides files (as cat_best.yaml) over the
scenario's own, in order, then ``--set``. A start state from ``tools/cat_start.py --out X.yaml``:
``--set-file X.yaml --set-file circuits/tuning/cat_best.yaml`` (the start file also writes the
girdle pitches, which cat_best.yaml sets).

``--ensemble N`` runs N starts instead, whose start speed differs from the scenario's by 0, +1, -1,
+2, -2, ... micrometres/s (the "basin" of tools/acceptance.py cat; docs/quadruped.md #33), and
prints the mean and median fall time and how many walk the whole run; ``--dt 0.25ms`` runs every
condition at that step. The walk is chaotic (two starts 1 um/s apart part within seconds), so its
fall time is a distribution, and an ensemble's mean is the figure that compares two sets of values.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT.parent))

import cat_search as C  # noqa: E402
from npgdsl.body.scenario import load_scenario  # noqa: E402
from npgdsl.body.sim import run_circuit  # noqa: E402

BATTERY = {"nominal": [], "dt_half": ["dt=0.25ms"], "v0.55": ["start_speed=0.55m/s"],
           "v0.65": ["start_speed=0.65m/s"]}


def _value(v: str):
    try:
        return float(v)
    except ValueError:
        return v


def _si(R: C.Runner, name: str, v):
    """A circuit value as SI: a number as it is, a text with its unit (``"0.2 s"``) parsed as
    ``--set`` parses it."""
    if isinstance(v, (int, float)):
        return float(v)
    from npgdsl.lang.symbols import parse_override, symbol_table

    return parse_override(symbol_table(R.model), f"{name}={v}")[1]


def run_battery(R: C.Runner, sets: dict, duration: float, conditions=tuple(BATTERY)) -> dict:
    res = {}
    for name in conditions:
        scen = list(BATTERY[name]) + [f"{k}={v}" for k, v in sets.items() if k in R.base.params or k.startswith("body.")]
        circ = {k: _si(R, k, v) for k, v in sets.items() if not (k in R.base.params or k.startswith("body."))}
        sc = load_scenario(R.scenario, scen)
        ov = {**sc.circuit_overrides(R.model), **circ}
        out, R.compiled = run_circuit(R.model, sc, overrides=ov, compiled=R.compiled, duration=duration)
        tr = out.trace
        tf = C.fall_time(tr)
        t = tr["time"]
        t1 = tf if tf is not None else float(t[-1])
        sel = (t >= 1.0) & (t <= t1)
        v = float((tr["trunk.x"][sel][-1] - tr["trunk.x"][sel][0]) / (t[sel][-1] - t[sel][0])) if sel.sum() > 10 else 0.0
        res[name] = {"fall": tf, "speed": round(v, 4)}
    return res


def ensemble(n: int, v0: float) -> list[str]:
    """Add n start-speed conditions to BATTERY (v0 + 0, +1, -1, +2, ... um/s); their names."""
    from acceptance_cat import basin_offsets

    names = []
    for d in basin_offsets(n):
        name = f"v0{d:+d}um/s"
        BATTERY[name] = [f"start_speed={v0 + d * 1e-6!r}m/s"]
        names.append(name)
    return names


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", default="cat", help="a scenario name or .yaml file (default: cat)")
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--set", nargs="*", default=[])
    ap.add_argument("--set-file", action="append", default=[])
    ap.add_argument("--only", nargs="*", default=list(BATTERY), choices=list(BATTERY))
    ap.add_argument("--ensemble", type=int, default=0, metavar="N",
                    help="N starts whose start speed differs by 0, +-1, +-2, ... um/s, instead of the battery")
    ap.add_argument("--dt", help="the step of every run (e.g. 0.25ms)")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    sets = {}
    import yaml

    for f in a.set_file:
        for k, v in (yaml.safe_load(Path(f).read_text()).get("set") or {}).items():
            sets[k] = v
    for s in a.set:
        k, v = s.split("=", 1)
        sets[k] = _value(v)
    R = C.Runner(a.scenario)
    only = list(a.only)
    if a.ensemble:
        only = ensemble(a.ensemble, load_scenario(a.scenario).params["start_speed"])
    if a.dt:
        for name in only:
            BATTERY[name] = list(BATTERY[name]) + [f"dt={a.dt}"]
    res = run_battery(R, sets, a.duration, only)
    falls = [r["fall"] if r["fall"] is not None else a.duration for r in res.values()]
    print(json.dumps(res), f"worst {min(falls):.2f} sum {sum(falls):.2f}", flush=True)
    if a.ensemble:
        walks = sum(r["fall"] is None for r in res.values())
        print(f"ensemble of {len(falls)}{' at dt ' + a.dt if a.dt else ''}: fall time mean {np.mean(falls):.2f} s, "
              f"median {np.median(falls):.2f} s; {walks} of {len(falls)} walk {a.duration:g} s", flush=True)
    if a.json:
        Path(a.json).write_text(json.dumps({"sets": sets, "result": res}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
