"""Body benchmark (issue 3): wall time per step, bare DART step vs the full coupled step, and
real-time factors. Prints one table of figures from one run.

    .venv/bin/python benchmarks/bench_body.py [--seconds 4]

* coupled step: the whole loop per physics step (read q and dq, contact flags, the foot
  forces on sampled steps, loop_step: muscles, controller, divergence check and trace sample;
  the torques, World::step): the run's wall time per step, less the cost of the timers around
  World::step (calibrated beside the run). The native loop (npgdsl/body/native.py) calls
  DART's functions from compiled code, many steps per call; the Python loop (its fallback) is
  one Python iteration with dartpy calls per step. The controller row runs both.
* bare step: the time inside world.step() in the same steps (same states, same contacts), so
  the ratio is the cost of everything that is not DART, and the machine's drift cancels.
* the controller: the generated kernel of circuits/hindlegs.circuit when the front end and
  code generator are importable, otherwise constant excitations (open loop), and says which.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

STAND = {"*.AB": 0.08, "*.VL": 0.3, "*.Sol": 0.1, "*.Gas": 0.0, "*.IP": 0.05, "*.TA": 0.1, "*.PB": 0.02}
STAND_SETS = ["start_speed=0m/s", "LH.hip.speed=0rad/s", "RH.foot_height=0cm", "RH.hip=-30deg", "LH.hip=-30deg",
              "LH.ankle=-60deg", "RH.ankle=-60deg", "start_pitch=-4deg", "support_damping=5N*s/m"]


def _timer_cost(native: bool, n=200_000):
    """Wall time (us) the loop's timing adds per step: two clock reads and a sum, in compiled
    code (the native loop, npgdsl/body/native.py) or in Python (the Python loop)."""
    if native:
        from npgdsl.body.loop import clock_cost
        from npgdsl.body.native import bind_native
        from npgdsl.body.scenario import load_scenario
        from npgdsl.body.world import build_world

        if "NP" not in _NATIVE:
            bw = build_world(load_scenario("hindlegs"))
            _NATIVE.update(NP=bind_native(bw.world, bw.skel).NP, keep=bw)
        return clock_cost(_NATIVE["NP"], n) * 1e6
    pc = time.perf_counter
    t_step = 0.0
    t0 = pc()
    for _ in range(n):
        ts = pc()
        t_step += pc() - ts
    return (pc() - t0) / n * 1e6


_NATIVE: dict = {}


def _row(name, run, repeats):
    """``run(timing)`` -> (SimResult, dt). Each timed run measures the whole step and the time
    inside world.step() at once, so the machine's drift (which is large here) cancels in the
    ratio; the coupled step is the timed run's wall time per step less the timers' own cost
    (calibrated beside it). ``repeats`` runs; medians and the range of the ratio."""
    pers, bares, ratios, rtfs = [], [], [], []
    first = run(True)[0]
    loop = first.meta.get("loop", "python")  # which loop runs (its timers are calibrated)
    if first.meta.get("loop_fallback"):
        print(f"  ({name}: the Python loop runs: {first.meta['loop_fallback']})")
    for _ in range(repeats):
        cost = _timer_cost(loop == "native")
        timed, dt = run(True)
        if timed.meta.get("loop", "python") != loop:
            print(f"  ({name}: a timed run ran the {timed.meta.get('loop')} loop: {timed.meta.get('loop_fallback')})")
        cost = 0.5 * (cost + _timer_cost(loop == "native"))
        bare = timed.meta["world_step_s"] / timed.steps * 1e6
        per = timed.wall / timed.steps * 1e6 - cost
        pers.append(per)
        bares.append(bare)
        ratios.append(per / bare)
        rtfs.append(dt * 1e6 / per)
    med = lambda v: float(np.median(v))  # noqa: E731
    name = f"{name}, {loop} loop"
    print(f"{name:<52} dt {dt * 1e3:.2f} ms  coupled {med(pers):6.1f} us/step  bare world.step {med(bares):6.1f} "
          f"us/step  ratio {med(ratios):4.2f} [{min(ratios):.2f}-{max(ratios):.2f}]  RTF {med(rtfs):5.1f}x")
    return med(pers), med(bares)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seconds", type=float, default=4.0)
    ap.add_argument("--repeats", type=int, default=5, help="runs per row (medians)")
    a = ap.parse_args()
    from npgdsl.body.bind import bind
    from npgdsl.body.scenario import load_scenario
    from npgdsl.body.sim import run_bound, run_circuit, simulate
    from npgdsl.body.world import build_world

    def open_loop(name, exc, sets, timing=False):
        sc = load_scenario(name, sets)
        bw = build_world(sc)
        b = bind(bw)
        X = np.zeros(len(b.muscles))
        for k, v in exc.items():
            for i, m in enumerate(b.muscles):
                if m.short == k.split(".", 1)[1]:
                    X[i] = v
        return simulate(bw, b, None, X, duration=a.seconds, timing=timing), bw.dt

    open_loop("hindlegs", STAND, STAND_SETS)  # JIT warm-up
    print(f"npgdsl body benchmark, {a.seconds:g} s simulated per run, {a.repeats} runs per row (one process, one "
          "core); ratio = coupled step / world.step measured in the same steps, median [range]")
    _row("hindlegs, tonic standing (open loop)", lambda t: open_loop("hindlegs", STAND, STAND_SETS, t), a.repeats)
    try:
        from npgdsl.body.bind import body_checker
        from npgdsl.frontend import check_files

        r = check_files([str(ROOT / "circuits/hindlegs.circuit")], body_checker=body_checker(str(ROOT / "circuits/bodies/cat.yaml")))
        model = r.models[0]
        res0, comp = run_circuit(model, "hindlegs", duration=0.01)
        from npgdsl.body.scenario import load_scenario as ls
        def coupled(timing):
            sc = ls("hindlegs")
            bw = build_world(sc)  # the one body-run path (what npgc sim and the sweeps run)
            return run_bound(bw, sc, model, comp, duration=a.seconds, neurons=(), timing=timing), bw.dt

        _row(f"hindlegs + generated controller ({res0.status})", coupled, a.repeats)
        import npgdsl.body.sim as S

        S.NATIVE_LOOP = False  # the same, one Python-level iteration per step (the fallback)
        _row(f"hindlegs + generated controller ({res0.status})", coupled, a.repeats)
        S.NATIVE_LOOP = True
    except Exception as e:  # the front end / codegen not there yet
        print(f"hindlegs + generated controller: not run ({type(e).__name__}: {e})")
    _row("free, passive (open loop)", lambda t: open_loop("free", {}, ["activation_init=0"], t), a.repeats)
    # the whole cat walking (issue 10): the `cat` scenario with its circuit and its tuned values,
    # its abduction joints and two-sphere paws in the compiled contact geometry (the native loop)
    import npgdsl.body.sim as S
    from npgdsl.body.bind import body_checker
    from npgdsl.frontend import check_files
    from npgdsl.run import compile_model

    cat = load_scenario("cat")
    cm = check_files([cat.circuit], body_checker=body_checker(cat.body, cat.legs)).models[0]
    ccomp = compile_model(cm)
    over = cat.circuit_overrides(cm)

    def walking_cat(timing):
        bw = build_world(cat)
        return run_bound(bw, cat, cm, ccomp, over, duration=a.seconds, neurons=(), timing=timing), bw.dt

    name = f"cat, walking ({len(cm.neurons)} neurons, 4 legs, free)"
    _row(name, walking_cat, a.repeats)
    S.NATIVE_LOOP = False  # the same walk in the Python loop (the fallback), for the comparison
    _row(name, walking_cat, a.repeats)
    S.NATIVE_LOOP = True


if __name__ == "__main__":
    main()
