"""`npgc tune` battery runs with scenario events and their own duration (issue 10 item 5: the whole
cat tuned with `npgc tune` on a perturbed battery, pushes included; examples/sweeps/cat_tune.yaml)."""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from npgdsl.errors import UserError
from npgdsl.sweep.spec import load_tune, run_id
from npgdsl.sweep.summary import metric_names

ROOT = Path(__file__).resolve().parents[1]

TUNE = """\
tune: ev
target: hindlegs
duration: 3 s
settle: 1 s
parameters:
  hind_drive: {low: 0.5, high: 1.5}
objective:
  terms:
    - {expr: "abs(speed_mean - 0.6)", weight: 1}
    - {expr: "(0.5 * recovery_strides if recovered else 5) if events > 0 else 0", weight: 1}
  failed: 50
battery:
  - {name: nominal}
  - name: push
    duration: 2.5 s
    events: [{event: impulse, body: trunk, t: 1.5 s, J: "0.3, 0, 0 N*s"}]
  - name: step
    events: [{event: step, param: hind_drive, t: 1.5 s, value: 2}]
population: 2
generations: 1
seed: 3
"""


def _write(tmp_path, text, name="t.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_battery_runs_carry_their_events_and_duration(tmp_path):
    plan = load_tune(_write(tmp_path, TUNE))
    assert [b.name for b in plan.battery] == ["nominal", "push", "step"]
    assert [b.duration for b in plan.battery] == [None, 2.5, None]
    assert [len(b.events) for b in plan.battery] == [0, 1, 1]
    ev = plan.battery[1].events[0]
    assert ev.kind == "impulse" and ev.t0 == 1.5 and ev.vector == (0.3, 0.0, 0.0)
    jobs = plan.battery_jobs(plan.decode(plan.x0))
    (n0, id0, v0, j0), (n1, id1, v1, j1), (n2, id2, v2, j2) = jobs
    # a run without events keeps the id it had before battery runs could have them
    assert id0 == run_id(v0, 3.0) and "events" not in j0 and j0["duration"] == 3.0
    assert j1["duration"] == 2.5 and j1["events"] == (ev,) and id1 == run_id(v1, 2.5, (ev,))
    assert j2["duration"] == 3.0 and j2["events"][0].kind == "step"
    # the same overrides and duration with and without an event are different runs
    assert run_id(v0, 3.0) != run_id(v0, 3.0, plan.battery[2].events) and len({id0, id1, id2}) == 3


@pytest.mark.parametrize("old, new, line, code, words", [
    ("event: impulse, body: trunk", "event: impuls, body: trunk", 16, "B060", ["impuls"]),
    ("body: trunk,", "body: trunck,", 16, "B062", ["trunck"]),
    ('J: "0.3, 0, 0 N*s"', 'J: "0.3, 0, 0 N"', 16, "B061", ["J"]),
    ("param: hind_drive,", "param: hind_driv,", 18, "B063", ["did you mean 'hind_drive'"]),
    ("value: 2}", "value: 2 s}", 18, "B061", ["value"]),
    ("{event: step, param: hind_drive, t: 1.5 s, value: 2}", "{event: cut, signal: LH.foot.contakt, t: 1.5 s}", 18,
     "B064", ["did you mean 'LH.foot.contact'"]),
    ("duration: 2.5 s", "duration: 0.5 s", 15, "S014", ["longer than the settle"]),
    ("duration: 2.5 s", "duration: 2.5", 15, "S011", ["needs a unit"]),
])
def test_bad_battery_events_are_located(tmp_path, old, new, line, code, words):
    assert old in TUNE
    p = _write(tmp_path, TUNE.replace(old, new))
    with pytest.raises(UserError) as ei:
        load_tune(p)
    e = ei.value
    assert e.code == code, str(e)
    assert re.search(rf"{re.escape(str(p))}:{line}:\d+", str(e)), str(e)
    for w in words:
        assert w in str(e), str(e)


def test_event_metrics_are_metrics_of_a_body_target():
    names = metric_names("body", ["LH", "RH"])
    assert {"events", "recovery_strides", "recovered"} <= set(names)


def test_a_tune_runs_its_events(tmp_path):
    """Through run_tune: the push and the drive step act (each changes the speed of the same
    candidate), and the rows carry the event metrics that the objective reads."""
    from npgdsl.sweep.tune import run_tune

    res = run_tune(_write(tmp_path, TUNE), workers=1, out=tmp_path / "out")
    rows = [json.loads(x) for x in (tmp_path / "out" / "rows.jsonl").read_text().splitlines()]
    rows = [r for r in rows if "battery" in r]
    assert len(rows) == 2 * 3 and all(r["status"] == "ok" for r in rows), rows
    by = {}
    for r in rows:
        by.setdefault(json.dumps(r["params"]["hind_drive"]), {})[r["battery"]] = r["metrics"]
    for runs in by.values():
        nom, push, step = runs["nominal"], runs["push"], runs["step"]
        assert nom["events"] == 0 and push["events"] == 1 and step["events"] == 1
        assert nom["recovered"] is False and nom["recovery_strides"] is None
        assert abs(push["sim_time"] - 2.5) < 1e-3 and abs(nom["sim_time"] - 3.0) < 1e-3
        # a forward push of 0.3 N*s and a doubled drive each change the walk
        assert abs(push["speed_mean"] - nom["speed_mean"]) > 0.01, (push["speed_mean"], nom["speed_mean"])
        assert abs(step["speed_mean"] - nom["speed_mean"]) > 0.005, (step["speed_mean"], nom["speed_mean"])
        # the objective of each run is what the terms say of its metrics
    h = res.history[0]
    m = by[json.dumps(h["params"]["hind_drive"])]
    want_push = abs(m["push"]["speed_mean"] - 0.6) + (
        0.5 * m["push"]["recovery_strides"] if m["push"]["recovered"] else 5)
    assert h["runs"][0] == pytest.approx(abs(m["nominal"]["speed_mean"] - 0.6))
    assert h["runs"][1] == pytest.approx(want_push)


def test_the_cat_tune_file_loads():
    plan = load_tune(ROOT / "examples" / "sweeps" / "cat_tune.yaml")
    assert [b.name for b in plan.battery] == ["nominal", "dt_half", "v055", "fwd0", "fwd1", "back0"]
    assert [len(b.events) for b in plan.battery] == [0, 0, 0, 1, 1, 1]
    # the search starts where the scenario's set files leave the cat
    start = plan.decode(plan.x0)
    assert start["hind_drive"] == pytest.approx(1.0) and start["roll_place_gain"] == pytest.approx(5.0794, abs=1e-3)


EVENT_TOKENS = ["{", "}", "[", "]", ", ", ": ", "event", "impulse", "force", "step", "ramp", "cut", "body", "trunk",
                "LH.foot", "t", "from", "to", "J", "F", "param", "value", "start", "every", "signal", "hind_drive",
                "LH.contact", "1 s", "-1 s", "1e400 s", "nan", "0.5", "2 ms", "\"0, 0.3, 0 N*s\"", "\"1, 2 N\"",
                "'x'", "null", "~", "- ", "\n      ", "&a ", "*a", "1 s/m", "0 s"]


def test_fuzzed_battery_events_end_in_a_located_error_or_a_plan(tmp_path):
    """Whatever a battery entry's `events:` holds, loading the file gives a plan or a UserError
    (a located diagnostic), never another exception."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    head, tail = TUNE.split('events: [{event: impulse, body: trunk, t: 1.5 s, J: "0.3, 0, 0 N*s"}]')
    p = tmp_path / "f.yaml"

    @settings(max_examples=int(__import__("os").environ.get("NPGDSL_FUZZ_EXAMPLES", "300")), deadline=None, suppress_health_check=list(HealthCheck), database=None)
    @given(st.lists(st.sampled_from(EVENT_TOKENS), max_size=24).map("".join))
    def prop(text):
        p.write_text(head + "events: " + text + tail)
        try:
            load_tune(p)
        except UserError as e:
            assert e.code and str(e), text

    prop()


def test_a_bodyless_battery_run_takes_its_parameter_events(tmp_path):
    """A fictive target's battery run with a step event: the step acts (a bodyless run has no
    body to push: an impulse there is B062 when the file loads)."""
    from npgdsl.sweep.target import runtime_for

    text = """\
tune: fe
target: fictive
duration: 4 s
settle: 2 s
parameters:
  npg.extensor.T1.tau: {low: 50 ms, high: 400 ms}
objective:
  expr: "period"
battery:
  - {name: nominal}
  - name: slow
    events: [{event: step, param: npg.extensor.T1.tau, t: 0.5 s, value: 300 ms}]
generations: 1
"""
    plan = load_tune(_write(tmp_path, text))
    jobs = plan.battery_jobs(plan.decode(plan.x0))
    rt = runtime_for(plan.info.spec(plan.settle))
    (_, _, _, nominal), (_, _, _, slow) = jobs
    a, b = rt.run_many([nominal, slow])
    assert a["status"] == b["status"] == "ok"
    assert b["metrics"]["period"] > a["metrics"]["period"] + 0.05, (a["metrics"]["period"], b["metrics"]["period"])
    with pytest.raises(UserError) as ei:
        load_tune(_write(tmp_path, text.replace("{event: step, param: npg.extensor.T1.tau, t: 0.5 s, value: 300 ms}",
                                                 '{event: impulse, t: 1 s, J: "1, 0, 0 N*s"}'), "b.yaml"))
    assert ei.value.code == "B062"


def test_a_sweep_adds_its_events_to_every_run(tmp_path):
    """`events:` in a sweep file: checked when it loads (the same checks as a battery's), added to
    every run, in the run ids; a sweep without events keeps its ids."""
    from npgdsl.sweep.spec import load_sweep
    from npgdsl.sweep.sweep import run_sweep

    base = """\
sweep: ev
target: hindlegs
duration: 3 s
settle: 1 s
parameters:
  hind_drive: [1.0, 1.5]
metrics: [speed_mean, events, recovered]
"""
    pushed = base + 'events: [{event: impulse, body: trunk, t: 1.5 s, J: "0.3, 0, 0 N*s"}]\n'
    a = load_sweep(_write(tmp_path, base, "a.yaml"))
    b = load_sweep(_write(tmp_path, pushed, "b.yaml"))
    assert a.events == () and len(b.events) == 1
    assert [r.run_id for r in a.runs] == [run_id(r.values, 3.0) for r in a.runs]
    assert [r.run_id for r in b.runs] == [run_id(r.values, 3.0, b.events) for r in b.runs]
    assert b.task(b.runs[0])["events"] == b.events and "events" not in a.task(a.runs[0])
    ra = run_sweep(tmp_path / "a.yaml", workers=1, out=tmp_path / "ra")
    rb = run_sweep(tmp_path / "b.yaml", workers=1, out=tmp_path / "rb")
    fa, fb = ra.frame.sort_values("hind_drive"), rb.frame.sort_values("hind_drive")
    assert list(fa["events"]) == [0, 0] and list(fb["events"]) == [1, 1]
    assert (abs(fa["speed_mean"].values - fb["speed_mean"].values) > 0.01).all()
    with pytest.raises(UserError) as ei:
        load_sweep(_write(tmp_path, pushed.replace("body: trunk", "body: trunc"), "c.yaml"))
    assert ei.value.code == "B062" and re.search(r"c\.yaml:8:\d+", str(ei.value)), str(ei.value)
