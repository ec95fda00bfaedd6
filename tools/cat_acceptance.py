#!/usr/bin/env python
"""Issue 10's acceptance measures of the whole cat, as far as they are built (the push battery,
Danner's classification and the analysis package are the `analysis` branch's): one run of the
`cat` scenario through the product path (its files as they are), and the same at dt/2.

    nice -n 10 env PYTHONPATH=. .venv/bin/python tools/cat_acceptance.py [--duration 30] [--json out.json]

Prints: the fall time (hip or shoulder joint line below 12 cm, or |roll| or |pitch| above 35 deg:
tools/cat_search.py's criterion), and over seconds 5 to the end (or to 1 s before the fall, if
it falls after 7 s): the speed, per leg the period (CV) and duty factor of the NPG (extensor phase
fraction) and of the foot contact (npgdsl.analysis), each leg's lift-off phase relative to LH
(circular mean and vector strength R of the NPG flexor onsets), the lift-off order, the roll and
pitch ranges and the heading drift.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT.parent))

import cat_search as C  # noqa: E402
from npgdsl.analysis import analyze  # noqa: E402

LEGS = ("LH", "RH", "LF", "RF")


def onsets(t, h):
    k = np.flatnonzero((h[1:] >= 0.5) & (h[:-1] < 0.5)) + 1
    return t[k]


def measure(tr, t0: float = 5.0) -> dict:
    t = tr["time"]
    tf = C.fall_time(tr)
    t1 = float(t[-1]) if tf is None else tf - 1.0
    out = {"fall": tf, "window": [t0, t1]}
    if t1 - t0 < 2.0:
        out["note"] = "too short a window before the fall"
        t0 = 1.0
        out["window"] = [t0, t1]
        if t1 - t0 < 1.0:
            return out
    w = (t >= t0) & (t <= t1)
    x = tr["trunk.x"][w]
    out["speed"] = float((x[-1] - x[0]) / (t[w][-1] - t[w][0]))
    out["roll_deg"] = [float(np.degrees(tr["trunk.roll"][w].min())), float(np.degrees(tr["trunk.roll"][w].max()))]
    out["pitch_deg"] = [float(np.degrees(tr["trunk.pitch"][w].min())), float(np.degrees(tr["trunk.pitch"][w].max()))]
    yaw = np.unwrap(tr["trunk.yaw"][w])
    out["heading_drift_deg"] = float(np.degrees(yaw[-1] - yaw[0]))
    legs = {}
    ons = {}
    for leg in LEGS:
        f = tr[f"{leg}.npg.flexor.H"]
        on = onsets(t, f)
        on = on[(on >= t0) & (on <= t1)]
        ons[leg] = on
        per = np.diff(on)
        e = tr[f"{leg}.npg.extensor.H"][w] >= 0.5
        legs[leg] = {"cycles": int(len(per)), "period": float(per.mean()) if len(per) else None,
                     "period_cv": float(per.std() / per.mean()) if len(per) > 1 else None,
                     "npg_duty": float(e.mean())}
    g = analyze({k: v for k, v in tr.items() if k == "time" or k.endswith(".contact") or k.startswith("trunk.")},
                settle=t0)
    for leg in LEGS:
        lg = g.legs.get(leg) if g.legs else None
        if lg is not None:
            legs[leg]["contact_duty"] = lg.duty_factor
            legs[leg]["contact_period"] = lg.cycle_period
    out["legs"] = legs
    # lift-off phases relative to LH
    ref = ons["LH"]
    phases = {}
    if len(ref) >= 3:
        T = np.diff(ref)
        for leg in LEGS[1:]:
            ph = []
            for s in ons[leg]:
                k = np.searchsorted(ref, s) - 1
                if 0 <= k < len(T):
                    ph.append((s - ref[k]) / T[k])
            if ph:
                z = np.mean(np.exp(2j * np.pi * np.array(ph)))
                phases[leg] = {"mean": float((np.angle(z) / (2 * np.pi)) % 1.0), "R": float(abs(z))}
    out["phase_vs_LH"] = phases
    order = sorted(phases, key=lambda k: phases[k]["mean"])
    out["liftoff_order"] = " -> ".join(["LH"] + order)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--json")
    ap.add_argument("--no-half-dt", action="store_true")
    a = ap.parse_args(argv)
    R = C.Runner()
    keep = tuple(f"{leg}.npg." for leg in LEGS)
    res = {}
    for name, sets in (("nominal", []), ("dt_half", ["dt=0.25ms"])):
        if name == "dt_half" and a.no_half_dt:
            continue
        from npgdsl.body.scenario import load_scenario
        from npgdsl.body.sim import run_circuit

        sc = load_scenario("cat", sets)
        out, _ = run_circuit(R.model, sc, overrides=sc.circuit_overrides(R.model), duration=a.duration,
                             neurons=tuple(f"{leg}.npg.{m}.H" for leg in LEGS for m in ("extensor", "flexor")))
        m = measure(out.trace)
        m["realtime_factor"] = out.realtime_factor
        res[name] = m
        print(f"== {name}")
        print(json.dumps(m, indent=1))
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
