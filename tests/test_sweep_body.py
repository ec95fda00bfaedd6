"""Body scenarios in sweeps: a worker reuses its DART world across runs and gets the same runs."""
from __future__ import annotations

from pathlib import Path

from npgdsl.sweep.spec import load_sweep

TIMING = ("wall_time", "realtime_factor")  # metrics that measure the machine, not the run


def _m(r):
    return {k: v for k, v in r["metrics"].items() if k not in TIMING}


def test_world_reuse_gives_the_same_runs(tmp_path):
    p = tmp_path / "b.yaml"
    p.write_text("""\
sweep: body
target: hindlegs
duration: 0.3 s
settle: 0.1 s
parameters:
  support_height: [0.234 m, 0.229 m]
  start_speed: [0.5 m/s, 0.3 m/s]
metrics: [speed_mean, fell, effort, joints.LH.hip.range]
""")
    plan = load_sweep(p)
    from npgdsl.sweep.target import Runtime

    rt = Runtime(plan.info.spec(plan.settle))  # a fresh runtime (no world yet)
    tasks = [plan.task(r) for r in plan.runs]
    first = [rt.run(t) for t in tasks]
    assert all(r["status"] == "ok" for r in first), [r["error"] for r in first]
    # one world: the support height is set in place (world.IN_PLACE_PARAMS), start_speed
    # only resets the world
    assert rt.worlds_built == 1
    again = [rt.run(t) for t in reversed(tasks)][::-1]
    assert rt.worlds_built == 1
    for a, b in zip(first, again):
        assert _m(a) == _m(b)
    for k in range(len(tasks)):  # each equals a run in a world built for it alone
        fresh = Runtime(plan.info.spec(plan.settle)).run(tasks[k])
        assert _m(fresh) == _m(first[k])
    assert first[0]["metrics"]["effort"] > 0 and first[0]["metrics"]["joints.LH.hip.range"] > 0
    assert _m(first[0]) != _m(first[1])
