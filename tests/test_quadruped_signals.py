"""Issue 10: body-level trunk signals, and the whole cat's body file (base:, abduction joints,
paws), bound and checked like the leg signals and body values."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from npgdsl.body.bind import body_checker
from npgdsl.body.scenario import load_scenario
from npgdsl.body.schema import load_body
from npgdsl.body.sim import run_circuit
from npgdsl.errors import UserError
from npgdsl.frontend import check_files

ROOT = Path(__file__).resolve().parents[1]

PROBE = """
import "{root}/circuits/{legs}"
kind Rate(s: signal(dimensionless), unit: time = 1 s) {{
    output d(s)/dt * unit
}}
module Probe {{
    roll = Relay(trunk(roll))
    pitch = Relay(trunk(pitch))
    roll_rate = Rate(trunk(roll))
    pitch_rate = Rate(trunk(pitch))
    roll_rate2 = Sensory(trunk(roll_rate), -100/s, 0.001 s, 0, 0.1 ms)
    lateral = Sensory(trunk(lateral_velocity), -10 m/s, 0.01 s/m, 0, 0.1 ms)
    vertical = Sensory(trunk(vertical_velocity), -10 m/s, 0.01 s/m, 0, 0.1 ms)
    forward = Sensory(trunk(forward_velocity), -10 m/s, 0.01 s/m, 0, 0.1 ms)
}}
circuit P {{
{body}
    probe = Probe()
}}
"""


def _probe(tmp_path, legs_file, body, scenario, duration, sets=()):
    p = tmp_path / "probe.circuit"
    p.write_text(PROBE.format(root=ROOT, legs=legs_file, body=body))
    sc = load_scenario(scenario, list(sets))
    res = check_files([str(p)], body_checker=body_checker(sc.body, sc.legs))
    assert res.ok, [d.headline() for d in res.diagnostics]
    (m,) = res.models
    sig = {s.name: s for s in m.signals}
    assert sig["trunk.roll"].leg == "" and sig["trunk.roll"].quantity == "trunk"
    out, _ = run_circuit(m, sc, duration=duration, neurons=("probe.",))
    assert out.status == "ok"
    return out.trace


def test_trunk_signals_follow_the_free_trunk(tmp_path):
    # the uncoupled whole cat, started lopsided (one hind leg forward, one foreleg back), topples
    # within a second: roll, pitch and their rates all move
    body = "\n".join(f"    {l} = {k}()" for l, k in (("LH", "HindLeg"), ("RH", "HindLeg"), ("LF", "ForeLeg"),
                                                    ("RF", "ForeLeg")))
    tr = _probe(tmp_path, "cat.circuit", body, "free", 1.0, ["LH.hip=-20deg", "RF.shoulder=25deg"])
    t = tr["time"]
    for q in ("roll", "pitch"):
        want = tr[f"trunk.{q}"]
        got = tr[f"probe.{q}"]
        assert np.ptp(want) > 0.05, q  # it moved
        # the relay reads the step's state; the trace row is the same step's
        assert np.max(np.abs(got - want)) < 1e-9, q
        rate = tr[f"probe.{q}_rate"]
        num = np.gradient(want, t)
        ok = np.abs(want) < 1.2  # away from the atan2 wrap of a trunk upside down
        err = np.abs(rate - num)[ok]
        assert np.median(err) < 0.02 * max(1.0, np.max(np.abs(num[ok]))), q
    # trunk(roll_rate) equals the rate supplied with trunk(roll): a Sensory of it
    # (offset -100/s, gain 1 ms) reads 0.1 + rate/1000 after its 0.1 ms filter
    s2 = tr["probe.roll_rate2"]
    assert np.median(np.abs((s2 - 0.1) * 1000 - tr["probe.roll_rate"])[t > 0.01]) < 0.5
    # trunk(lateral_velocity) and trunk(vertical_velocity): the trunk origin's velocity (from the
    # trace's positions) across its heading (the trace's yaw) and up; the Sensory (offset
    # -10 m/s, gain 0.01 s/m) reads 0.1 + v/100
    vx, vy, vz = (np.gradient(tr[f"trunk.{c}"], t) for c in "xyz")
    yaw = tr["trunk.yaw"]
    assert np.max(np.abs(tr["trunk.vx"] - vx)[t > 0.01]) < 0.05  # the trace's forward velocity
    for key, want in (("lateral", -np.sin(yaw) * vx + np.cos(yaw) * vy), ("vertical", vz),
                      ("forward", np.cos(yaw) * vx + np.sin(yaw) * vy)):
        got = (tr[f"probe.{key}"] - 0.1) * 100
        assert np.ptp(want) > 0.05, key  # the trunk moves sideways and down as it topples
        assert np.median(np.abs(got - want)[t > 0.01]) < 0.01 * np.max(np.abs(want)), key


def test_trunk_pitch_on_the_support_root(tmp_path):
    body = "    LH = HindLeg()\n    RH = HindLeg()"
    tr = _probe(tmp_path, "hindlegs.circuit", body, "hindlegs", 0.5)
    assert np.max(np.abs(tr["probe.pitch"] - tr["trunk.pitch"])) < 1e-12
    assert np.all(tr["probe.roll"] == 0.0)
    for key in ("lateral", "vertical"):  # 0 on the support
        assert np.allclose(tr[f"probe.{key}"][tr["time"] > 0.01], 0.1), key
    # forward: the support's own velocity, after the Sensory's 0.1 ms filter (half a step of lag)
    fwd = (tr["probe.forward"] - 0.1) * 100
    assert np.ptp(tr["support.vx"]) > 0.05
    assert np.median(np.abs(fwd - tr["support.vx"])[tr["time"] > 0.01]) < 0.01 * np.max(np.abs(tr["support.vx"]))
    num = np.gradient(tr["trunk.pitch"], tr["time"])
    assert np.median(np.abs(tr["probe.pitch_rate"] - num)) < 0.02


def test_a_trunk_signal_binds_to_every_body():
    # no leg: the body checker has nothing to refuse (every body has a trunk)
    sc = load_scenario("hindlegs")
    res = check_files([str(ROOT / "circuits/cat_walk.circuit")], body_checker=body_checker(sc.body, sc.legs))
    # cat_walk's legs LF, RF are not in hindlegs: E080 for them, none for the trunk signals
    assert not res.ok
    assert all("trunk" not in d.message for d in res.diagnostics)


def test_the_whole_cat_body_merges_over_the_cat():
    base = load_body(ROOT / "circuits/bodies/cat.yaml")
    cat = load_body(ROOT / "circuits/bodies/cat_roll.yaml")
    assert cat.name == "cat_roll"
    for leg in ("LH", "RH", "LF", "RF"):
        b, c = base.legs[leg], cat.legs[leg]
        assert c.joints[0].short == "abduction"
        side = 1.0 if c.side == "left" else -1.0
        assert c.joints[0].axis == (side, 0.0, 0.0 * side)  # mirrored: + = abduction on both sides
        assert {m.short for m in c.muscles} == {m.short for m in b.muscles} | {"ABD", "ADD"}
        # every value of the base survives where the child says nothing
        bm = {m.short: m for m in b.muscles}
        for m in c.muscles:
            if m.short in bm:
                assert m == bm[m.short]
        foot = next(s for s in c.segments if s.collide)
        assert foot.paw_width == pytest.approx(0.04)
    assert cat.trunk == base.trunk


def _child(tmp_path, text):
    p = tmp_path / "child.yaml"
    p.write_text("base: " + str(ROOT / "circuits/bodies/cat_roll.yaml") + "\nbody: child\n" + text)
    return p


def test_a_paw_wider_than_a_cat_is_refused_at_its_place(tmp_path):
    p = _child(tmp_path, "leg_types:\n  hind:\n    segments:\n      foot: {paw_width: 5 cm}\n")
    with pytest.raises(UserError) as e:
        load_body(p)
    assert e.value.code == "B003"
    assert f"{p}:6:13" in e.value.message and "at most a cat's, 4 cm" in e.value.message


def test_an_unknown_key_of_a_child_file_is_located_in_it(tmp_path):
    p = _child(tmp_path, "trunk:\n  mas: 3 kg\n")
    with pytest.raises(UserError) as e:
        load_body(p)
    assert e.value.code == "B002" and f"{p}:4:3" in e.value.message
    assert "mass" in (e.value.hint or "")


def test_a_bad_value_of_the_base_is_located_in_the_base(tmp_path):
    base = tmp_path / "base.yaml"
    base.write_text((ROOT / "circuits/bodies/cat.yaml").read_text().replace("mass: 3.5 kg", "mass: 3.5 m"))
    p = tmp_path / "child.yaml"
    p.write_text("base: base.yaml\nbody: child\n")
    with pytest.raises(UserError) as e:
        load_body(p)
    assert e.value.code == "B003" and str(base) in e.value.message


def test_girdle_pitch_turns_the_legs_frame(tmp_path):
    from npgdsl.body.world import build_world

    sc = load_scenario("cat", [f"body.girdles.hip.pitch={math.radians(5)}rad"])
    bw = build_world(sc)
    hip = bw.skel.getJoint("LH.abduction")
    R = np.asarray(hip.getTransformFromParentBodyNode().rotation())
    assert R[0, 2] == pytest.approx(math.sin(math.radians(5)))
    assert sc.body.legs["LF"].joints[0].pitch == sc.body.girdles["shoulder"].pitch
    assert sc.body.legs["LF"].joints[1].pitch == 0.0  # only the girdle's own joints turn


def test_trunk_pitch_does_not_depend_on_the_heading():
    """trunk(pitch) and its rate on a trunk turned far from x (yaw 1.2 rad): the ZYX pitch
    (the forward axis's elevation), not atan2(-R20, R00), which grows as 1/cos(yaw)."""
    from npgdsl.body.muscles import trunk_angles
    from npgdsl.body.world import _rotation_vector

    w = np.array([0.3, -0.2, 0.1])  # body-frame angular velocity
    for yaw in (0.0, 1.2, -2.5):
        q = np.zeros(6)
        q[0:3] = _rotation_vector(yaw, 0.2, 0.1)
        dq = np.concatenate([w, np.zeros(3)])
        p, dp = trunk_angles(q, dq, 9)
        r, _ = trunk_angles(q, dq, 8)
        assert abs(p - 0.2) < 1e-12 and abs(r - 0.1) < 1e-12
        # the rate against a finite difference of the pitch along R(t + h) = R exp(h [w]x)
        from npgdsl.body.sim import _rodrigues

        h = 1e-6
        R1 = _rodrigues(q[None, 0:3])[0] @ _rodrigues(h * w[None, :])[0]
        a1 = (math.atan2(R1[2, 1], R1[2, 2]), math.atan2(-R1[2, 0], math.hypot(R1[2, 1], R1[2, 2])),
              math.atan2(R1[1, 0], R1[0, 0]))
        q1 = np.zeros(6)
        q1[0:3] = _rotation_vector(a1[2], a1[1], a1[0])
        assert abs((trunk_angles(q1, dq, 9)[0] - p) / h - dp) < 1e-5
        assert abs((trunk_angles(q1, dq, 8)[0] - r) / h - trunk_angles(q, dq, 8)[1]) < 1e-5
