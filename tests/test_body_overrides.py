"""Body-file values as run parameters (``body.<key path>``): they change the built world and
binding, they are checked (unknown key, unit, no effect in the scenario), and the sweep
engine's world cache rebuilds when they change."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from npgdsl.body import muscles as MK
from npgdsl.body.bind import bind
from npgdsl.body.overrides import body_params, body_value
from npgdsl.body.scenario import load_scenario
from npgdsl.body.world import build_world
from npgdsl.errors import UserError

IP_FMAX = "body.leg_types.hind.muscles.IP.fmax"
THIGH = "body.leg_types.hind.segments.thigh.mass"
# legs in the air, at rest: every muscle force is isometric
STILL = ["support_height=0.6m", "solve_feet=0", "start_speed=0m/s", "LH.hip.speed=0rad/s"]


def _forces(sets, a=0.37):
    """Every muscle's force after one actuate at activation ``a`` and rest (N), by name."""
    bw = build_world(load_scenario("hindlegs", STILL + list(sets)))
    b = bind(bw)
    z = np.zeros(len(bw.feet))
    MK.body_sense(bw.skel.getPositions(), bw.skel.getVelocities(), z, z, b.B, b.BI, b.BS, np.zeros(2))
    oms = b.BI[MK.H_OMS]
    for i in range(len(b.muscles)):
        b.BS[oms + i * MK.MS + MK.MS_ACT] = a
    MK.body_actuate(np.full(len(b.muscles), a), b.B, b.BI, b.BS, np.zeros(bw.ndofs), 5e-4)
    return {m.name: float(b.BS[oms + i * MK.MS + MK.MS_F]) for i, m in enumerate(b.muscles)}


def test_fmax_of_a_leg_type_doubles_both_legs_isometric_force():
    base = load_scenario("hindlegs")
    f0 = body_value(base.body, IP_FMAX)
    assert f0 == pytest.approx(48.878)
    before = _forces([])
    after = _forces([f"{IP_FMAX}={2 * f0!r} N"])
    for name in before:
        if name.endswith(".IP"):
            assert after[name] == pytest.approx(2 * before[name], rel=1e-12), name
            assert before[name] > 0
        else:
            assert after[name] == before[name], name


def test_segment_mass_changes_the_dart_body_mass():
    sc = load_scenario("hindlegs", [f"{THIGH}=0.3 kg"])
    bw = build_world(sc)
    for leg in ("LH", "RH"):
        assert bw.skel.getBodyNode(f"{leg}.thigh").getMass() == pytest.approx(0.3)
        assert bw.skel.getBodyNode(f"{leg}.shank").getMass() == pytest.approx(0.05)
    assert build_world(load_scenario("hindlegs")).skel.getBodyNode("LH.thigh").getMass() == pytest.approx(0.12)


def test_derived_values_follow_what_the_file_states():
    """PB gives natural_length.fraction: its L0 is derived from it (0.85 x the longest
    length); it is settable as the fraction, and `l0` is refused with the name to use."""
    base = load_scenario("hindlegs").body
    pb = next(m for m in base.muscles() if m.name == "LH.PB")
    sc = load_scenario("hindlegs", ["body.leg_types.hind.muscles.PB.natural_length.fraction=0.8"])
    pb2 = next(m for m in sc.body.muscles() if m.name == "LH.PB")
    assert pb2.l0 == pytest.approx(pb.l0 * 0.8 / 0.85, rel=1e-12)
    assert pb2.x_ref == pytest.approx(pb.x_ref * 0.85 / 0.8, rel=1e-12)  # length_ref is the stated one
    with pytest.raises(UserError) as e:
        load_scenario("hindlegs", ["body.leg_types.hind.muscles.PB.l0=6 cm"])
    assert e.value.code == "B054" and "natural_length.fraction" in e.value.hint


def test_angles_need_their_unit_and_are_stored_in_rad():
    name = "body.leg_types.hind.joints.knee.soft.upper"
    sc = load_scenario("hindlegs", [f"{name}=130 deg"])
    j = next(j for j in sc.body.legs["LH"].joints if j.short == "knee")
    assert j.soft[1] == pytest.approx(math.radians(130))
    assert body_value(sc.body, name) == pytest.approx(math.radians(130))
    with pytest.raises(UserError) as e:
        load_scenario("hindlegs", [f"{name}=2.2"])
    assert e.value.code == "B054" and "deg" in e.value.message


@pytest.mark.parametrize("item, words, hint", [
    (f"{IP_FMAX}=50 m", ["expected a force", "length"], "a force"),
    (f"{IP_FMAX}=50", ["expected a force"], "a force"),
    ("body.leg_types.hind.muscles.IP.fmx=50 N", ["unknown body parameter"], f"did you mean '{IP_FMAX}'"),
    ("body.legs.LH.muscles.IP.fmax=50 N", ["unknown body parameter"], IP_FMAX),
    ("body.leg_types.hind.muscles.Sol.tendon.ratio=0.6", ["unknown body parameter"], "no 'tendon'"),
    ("body.leg_types.fore.muscles.T.fmax=300 N", ["no effect", "no leg of type 'fore'"], "hind"),
    ("body.trunk.mass=2 kg", ["no effect", "trunk_mass"], "--set trunk_mass="),
    ("body.leg_types.hind.joints.hip.range.0=50 deg", ["lower < upper"], None),
    ("body.leg_types.hind.muscles.IP.l0=-1 cm", ["lengths must be positive"], None),
])
def test_bad_body_values_are_b054_with_a_suggestion(item, words, hint):
    with pytest.raises(UserError) as e:
        load_scenario("hindlegs", [item])
    assert e.value.code == "B054"
    for w in words:
        assert w in e.value.message, e.value.message
    if hint is not None:
        assert e.value.hint and hint in e.value.hint, e.value.hint


def test_si_values_from_sweeps_mean_the_same_as_text():
    base = load_scenario("hindlegs")
    a = base.with_overrides({IP_FMAX: "60 N", "body.leg_types.hind.joints.knee.damping": "0.004 N*m*s/rad",
                             "support_height": "0.24 m"})
    b = base.with_values({IP_FMAX: 60.0, "body.leg_types.hind.joints.knee.damping": 0.004, "support_height": 0.24})
    assert a.body == b.body and a.params == b.params
    assert b.body.overrides == {IP_FMAX: 60.0, "body.leg_types.hind.joints.knee.damping": 0.004}
    # overrides accumulate on the file's body, a later value wins
    c = b.with_values({IP_FMAX: 70.0})
    assert body_value(c.body, IP_FMAX) == 70.0 and c.body.base is base.body
    assert body_value(c.body, "body.leg_types.hind.joints.knee.damping") == 0.004


def test_the_table_names_every_number_of_the_file():
    t = body_params(load_scenario("hindlegs").body)
    for n in (IP_FMAX, THIGH, "body.trunk.size.0", "body.girdles.hip.x", "body.activation.rise",
              "body.leg_types.hind.reference_posture.knee", "body.leg_types.hind.joints.hip.soft.stiffness",
              "body.leg_types.fore.muscles.B.arms.elbow", "body.legs.LF.offset",
              "body.leg_types.hind.muscles.Sol.curves.vmax", "body.leg_types.hind.joints.hip.stiffness"):
        assert n in t, n
    assert not any(".axis." in n for n in t)  # structure, not a value
    assert t["body.leg_types.hind.joints.hip.stiffness"].stated is False
    names = {p.name for p in load_scenario("hindlegs").body_parameters()}
    assert IP_FMAX in names and "body.leg_types.fore.muscles.B.fmax" not in names
    assert "body.trunk.mass" not in names  # the scenario's trunk_mass replaces it


def test_list_params_lists_body_values(capsys):
    from npgdsl.cli import main

    assert main(["sim", "hindlegs", "--list-params", "--json", "--filter", "body.*.IP.*"]) == 0
    rows = json.loads(capsys.readouterr().out)
    by = {r["name"]: r for r in rows}
    assert by[IP_FMAX]["value"] == pytest.approx(48.878) and by[IP_FMAX]["unit"] == "N"
    assert by[IP_FMAX]["origin"] == "body"
    assert all(".IP." in n for n in by)


def test_sweep_world_cache_rebuilds_when_a_body_value_changes(tmp_path):
    """Two runs with different body values in one worker differ, and each equals the same
    run in a fresh worker (a world built for one body is never reused for another)."""
    from npgdsl.sweep.spec import load_sweep
    from npgdsl.sweep.target import Runtime

    p = tmp_path / "b.yaml"
    p.write_text(f"""\
sweep: body
target: hindlegs
duration: 0.3 s
settle: 0.1 s
parameters:
  {THIGH}: [0.12 kg, 0.3 kg]
  body.leg_types.hind.muscles.AB.fmax: [366.98 N, 150 N]
metrics: [speed_mean, effort, joints.LH.hip.range, joints.LH.knee.range]
""")
    plan = load_sweep(p)
    assert plan.info.params[THIGH].origin == "body"
    tasks = [plan.task(r) for r in plan.runs]
    assert tasks[1]["scenario"] == {THIGH: 0.12, "body.leg_types.hind.muscles.AB.fmax": 150.0}
    rt = Runtime(plan.info.spec(plan.settle))
    runs = [rt.run(t) for t in tasks] + [rt.run(tasks[0])]
    assert all(r["status"] == "ok" for r in runs), [r["error"] for r in runs]
    assert rt.worlds_built == 4  # one per body; the last run reuses the first world
    m = [r["metrics"] for r in runs]
    keys = ["speed_mean", "effort", "joints.LH.hip.range", "joints.LH.knee.range"]
    assert all(m[4][k] == m[0][k] for k in keys)
    for i in range(1, 4):
        assert any(m[i][k] != m[0][k] for k in keys), i
    for i in (1, 3):
        fresh = Runtime(plan.info.spec(plan.settle)).run(tasks[i])["metrics"]
        assert all(fresh[k] == m[i][k] for k in keys), i


def test_sweep_files_name_bad_body_values_in_the_bodys_words(tmp_path):
    from npgdsl.sweep.spec import load_sweep

    for name, words in [("body.leg_types.fore.muscles.T.fmax", "no effect in scenario 'hindlegs'"),
                        ("body.leg_types.hind.muscles.IP.fmx", "unknown body parameter")]:
        p = tmp_path / "b.yaml"
        p.write_text(f"sweep: b\ntarget: hindlegs\nparameters:\n  {name}: [10 N, 20 N]\n")
        with pytest.raises(UserError) as e:
            load_sweep(p)
        assert e.value.code == "S012" and "b.yaml:4:3" in e.value.message and words in e.value.message
    p.write_text(f"sweep: b\ntarget: hindlegs\nparameters:\n  {IP_FMAX}: [10 N, 20 m]\n")
    with pytest.raises(UserError) as e:
        load_sweep(p)
    assert e.value.code == "S011" and "b.yaml:4:" in e.value.message and "expected a force" in e.value.message
    p.write_text(f"sweep: b\ntarget: fictive\nparameters:\n  {IP_FMAX}: [10 N]\n")
    with pytest.raises(UserError) as e:
        load_sweep(p)
    assert e.value.code == "S012" and "body scenarios" in e.value.hint
