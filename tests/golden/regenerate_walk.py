"""Regenerates the golden traces of the two walking experiments (issue 4).

    .venv/bin/python tests/golden/regenerate_walk.py                # both
    .venv/bin/python tests/golden/regenerate_walk.py hindlegs_walk  # one

Each case runs the repository's own circuit, body and scenario through the product path
(``npgdsl.body.sim.run_circuit``) for a few seconds and stores the signals that
tests/test_gait_golden.py compares, plus the gait metrics of the stored run (keys ``metric.*``).
Run it only after a change that is meant to change the walking dynamics (a tuned body value, a
controller change), and say why in the commit.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

# name -> (circuit, scenario, duration s, settle s for the metrics)
CASES = {
    "hindlegs_walk": ("circuits/hindlegs.circuit", "hindlegs", 4.0, 1.5),
    "forelegs_walk": ("circuits/forelegs.circuit", "forelegs", 4.0, 1.5),
    # issue 11: the PFCM drive steps 1 -> 2 at 2 s (a scenario event); metrics after the change
    "hindlegs_drive_step": ("circuits/hindlegs.circuit", "examples/scenarios/hindlegs_drive_step.yaml", 4.4, 2.6),
    # issue 11: the PFCM drive ramps linearly 1 -> 2 over 1.5-3.5 s (a scenario event); metrics after it
    "hindlegs_drive_ramp": ("circuits/hindlegs.circuit", "examples/scenarios/hindlegs_drive_ramp.yaml", 4.4, 2.6),
    # issue 10: the whole cat (cat_walk.circuit with its coordination and roll rules, the
    # scenario's start state and tuned values, circuits/bodies/cat_roll.yaml); metrics after 1.5 s
    "cat_walk": ("circuits/cat_walk.circuit", "cat", 4.0, 1.5),
}
# How each case is compared (tests/test_gait_golden.py): the window of the trace comparison (s),
# the scale of the trace tolerances, and the relative tolerance of the gait metrics. The values
# come from a sensitivity measurement (docs/walking.md, "Golden tests"): a 1e-9 rad change of a
# start angle, a stand-in for another CPU's round-off, must pass; a 1-3 % change of every Fmax must not.
COMPARE = {
    # the hind gait is a contracting limit cycle: a start perturbation decays, the whole run compares
    "hindlegs_walk": {"window": (0.0, 4.0), "scale": 0.1, "metric_rtol": 0.02},
    # the fore gait is not: a perturbation of 1e-9 grows to ~0.1 rad within a step of the second
    # touchdown (~0.33 s), so the trace compares, tightly, only before it; the metrics over the
    # whole run, with tolerances above their measured spread under such perturbations
    "forelegs_walk": {"window": (0.0, 0.3), "scale": 1e-4, "metric_rtol": 0.10},
    # the hind gait, before and after the drive step, the whole run: at drive 2 the gait contracts
    # less (a 1e-9 rad start change grows to 0.02 rad of hip angle and moves a touchdown by 10 ms by
    # 4.6-4.8 s), so the run stops at 4.4 s and the trace tolerances
    # are 5x the hindlegs_walk ones (still catching a 2 % change of every Fmax); the metrics are
    # those after the step (seconds 2.6-4.4, on the way to 0.74 m/s), hence its own speed band
    "hindlegs_drive_step": {"window": (0.0, 4.4), "scale": 0.5, "metric_rtol": 0.02, "speed": (0.6, 0.85)},
    # the drive ramp contracts as the walk does (a 1e-9 rad start change stays below 1e-8 rad over the
    # whole run; a 2 % change of every Fmax moves angles 0.13 rad): the whole run, hindlegs_walk's scale
    "hindlegs_drive_ramp": {"window": (0.0, 4.4), "scale": 0.1, "metric_rtol": 0.02, "speed": (0.6, 0.85)},
    # the whole cat is not contracting either, and it starts from a moment of its own walk
    # (quadruped.md #53, values #56): LH touches down at 0.066 s, and a 1e-9 rad change of a start
    # angle (or 1e-9 m of start height) moves that touchdown: 5-9e-6 rad of LH's ankle there, a
    # contact switch by 0.47 s. So the trace compares over the first 0.3 s with tolerances at 2e-4
    # of the hind ones (seven 1e-9 changes of start values pass, and a 0.3 % change of every
    # Fmax is caught: measured; at 0.5 s five of the seven fail), the metrics over seconds 1.5-4
    # within 3 %. (The start from the half bodies' walks had no such event in its first second:
    # 1 s at 1e-4 then; the walk start with #51's values had RH's lift-off flicker: 0.15 s.)
    "cat_walk": {"window": (0.0, 0.3), "scale": 2e-4, "metric_rtol": 0.03, "speed": (0.5, 0.7)},
}
# the signals kept (prefix match on the trace keys)
KEEP = ("trunk.x", "trunk.z", "trunk.pitch", "trunk.roll", "hip.z", "shoulder.z", ".angle", ".contact", ".activation",
        ".npg.extensor.H", ".npg.flexor.H")
METRICS = ("speed_mean", "cycle_period", "duty_factor", "phase_left_right")


def scenario(name: str):
    """The case's scenario (a file of the repository, or a built-in name)."""
    from npgdsl.body.scenario import load_scenario

    sc = CASES[name][1]
    return load_scenario(str(ROOT / sc) if sc.endswith(".yaml") else sc)


def run(name: str, sc=None) -> dict[str, np.ndarray]:
    """The case's run through the product path (``sc``: its scenario, changed by a test)."""
    from npgdsl.body.bind import body_checker
    from npgdsl.body.sim import run_circuit
    from npgdsl.frontend import check_files

    circuit, _, duration, _ = CASES[name]
    sc = scenario(name) if sc is None else sc
    res = check_files([str(ROOT / circuit)], body_checker=body_checker(sc.body, sc.legs))
    if not res.ok:
        raise SystemExit(f"{circuit} does not check")
    model = res.models[0]
    r, _ = run_circuit(model, sc, overrides=sc.circuit_overrides(model), duration=duration,
                       neurons=("LH.npg", "RH.npg", "LF.npg", "RF.npg"))
    if r.status != "ok":
        raise SystemExit(f"{name}: {r.message}")
    return keep(r.trace)


STRIDE = 2  # keep every 2nd recorded sample (2 ms): half the file, still 100+ samples per step


def keep(trace) -> dict[str, np.ndarray]:
    """The stored signals of a run's trace, every STRIDE-th sample."""
    out = {"time": np.asarray(trace["time"])[::STRIDE]}
    for k, v in trace.items():
        if any(k.endswith(s) or k == s for s in KEEP):
            out[k] = np.asarray(v)[::STRIDE]
    return out


def metrics(name: str, trace) -> dict[str, float]:
    """The gait metrics the golden test compares (means over both legs)."""
    from npgdsl.analysis import analyze

    s = analyze(trace, settle=CASES[name][3])
    legs = [g for g in s.legs.values() if g.cycles > 0]
    return {"speed_mean": s.speed_mean,
            "cycle_period": float(np.mean([g.cycle_period for g in legs])),
            "duty_factor": float(np.mean([g.duty_factor for g in legs])),
            "phase_left_right": s.phase_left_right}


def main(names: list[str]) -> None:
    for name in names or list(CASES):
        data = run(name)
        m = metrics(name, data)
        data.update({f"metric.{k}": np.asarray(v) for k, v in m.items()})
        path = HERE / f"{name}.npz"
        tmp = path.with_suffix(".tmp.npz")
        np.savez_compressed(tmp, **data)
        tmp.replace(path)
        print(f"wrote {path.relative_to(ROOT)} ({len(data) - 1} arrays, {len(data['time'])} samples); metrics {m}")


if __name__ == "__main__":
    main(sys.argv[1:])
