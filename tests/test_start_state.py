"""A free body's whole start state as scenario parameters (issue 10, docs/body.md "Start"):
the trunk's roll, yaw and six velocities, each muscle's activation, which toes start at rest;
and tools/cat_start.py --walk, which writes a moment of the cat's own walk with them."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from npgdsl.body.scenario import load_scenario
from npgdsl.body.world import build_world
from npgdsl.errors import UserError

ROOT = Path(__file__).resolve().parents[1]


def _angles(R):
    """The trace's roll, pitch and yaw (npgdsl.body.sim: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    return math.atan2(R[2, 1], R[2, 2]), math.atan2(-R[2, 0], math.hypot(R[2, 1], R[2, 2])), math.atan2(R[1, 0], R[0, 0])


def test_the_trunk_starts_at_the_given_roll_pitch_yaw_and_velocities():
    sets = ["start_roll=0.12rad", "start_pitch=-0.2rad", "start_yaw=0.7rad", "start_speed=0.5m/s",
            "start_lateral_speed=-0.1m/s", "start_vertical_speed=0.05m/s", "start_omega_x=0.3rad/s",
            "start_omega_y=-0.2rad/s", "start_omega_z=0.1rad/s"]
    bw = build_world(load_scenario("free", sets + ["solve_feet=0"]))
    R = bw.trunk.getWorldTransform().rotation()
    assert np.allclose(_angles(R), (0.12, -0.2, 0.7), atol=1e-12)
    dq = bw.skel.getVelocities()
    # the speeds are along and across the heading; DART's dq[3:6] is the world-frame velocity
    c, s = math.cos(0.7), math.sin(0.7)
    assert np.allclose(dq[3:6], [0.5 * c + 0.1 * s, 0.5 * s - 0.1 * c, 0.05], atol=1e-15)
    assert np.allclose(dq[0:3], [0.3, -0.2, 0.1], atol=0)


def test_a_pitch_alone_is_the_old_start_bit_for_bit():
    """Without roll and yaw the rotation vector is (0, pitch, 0) as before (bit-identical runs)."""
    bw = build_world(load_scenario("free", ["start_pitch=-0.1rad"]))
    q = bw.skel.getPositions()
    assert list(q[0:3]) == [0.0, -0.1, 0.0]


def test_each_muscle_can_start_at_its_own_activation():
    from npgdsl.body.bind import bind
    from npgdsl.body import muscles as MK

    sc = load_scenario("free", ["LH.VL.activation=0.4", "activation_init=0.1"])
    bw = build_world(sc)
    b = bind(bw)
    names = [m.name for m in bw.muscles]
    act = {n: b.BS[int(b.BI[MK.H_OMS]) + i * MK.MS + MK.MS_ACT] for i, n in enumerate(names)}
    assert act["LH.VL"] == 0.4
    assert all(v == 0.1 for n, v in act.items() if n != "LH.VL")


def test_a_wrong_start_activation_is_refused_with_a_suggestion():
    with pytest.raises(UserError) as e:
        load_scenario("free", ["LH.VLL.activation=0.4"])
    assert e.value.code == "B054" and "LH.VL.activation" in (e.value.hint or "")
    with pytest.raises(UserError) as e:
        load_scenario("free", ["LH.VL.activation=1.5"])
    assert e.value.code == "B054" and "<= 1" in e.value.message


def _toe_speed(bw, leg):
    k = next(i for i, (fs, _) in enumerate(bw.feet) if fs.leg == leg)
    bn = bw.feet[k][1]
    return np.asarray(bn.getLinearVelocity(np.array([0.0, 0.0, -bw.foot_length[k]])))


def test_foot_still_as_a_parameter_overrides_the_start_block():
    """cat_rigs' start block holds LH's and RF's toes still; <leg>.foot_still turns that off
    and on per leg."""
    base = build_world(load_scenario("cat_rigs"))
    assert np.abs(_toe_speed(base, "LH")[[0, 2]]).max() < 1e-9
    assert np.abs(_toe_speed(base, "RH")[[0, 2]]).max() > 0.05
    bw = build_world(load_scenario("cat_rigs", ["LH.foot_still=0", "RH.foot_still=1"]))
    assert np.abs(_toe_speed(bw, "LH")[[0, 2]]).max() > 0.05
    assert np.abs(_toe_speed(bw, "RH")[[0, 2]]).max() < 1e-9


def test_the_walk_snapshot_continues_the_walk(tmp_path):
    """tools/cat_start.py --walk: the cat started from a moment of cat_rigs' walk follows that
    walk (the snapshot carries every state but the fibres' velocities and DART's contact
    solver's warm start): 50 ms later its roll, pitch and height are the original's."""
    sys.path.insert(0, str(ROOT / "tools"))
    import cat_start

    from npgdsl.body.sim import run_circuit
    from npgdsl.body.bind import body_checker
    from npgdsl.frontend import check_files

    out = tmp_path / "start.yaml"
    w = cat_start.walk_snapshot("cat_rigs", 0.35, 2.0, str(out))
    scen = tmp_path / "cat_snap.yaml"
    scen.write_text(f"scenario: cat_snap\ndoc: from the snapshot\nextends: cat_rigs\nset_files:\n  - {out}\n")
    sc0, sc1 = load_scenario("cat_rigs", ["record_dt=0.5ms"]), load_scenario(str(scen), ["record_dt=0.5ms"])
    model = check_files([sc0.circuit], body_checker=body_checker(sc0.body, sc0.legs)).models[0]
    a, comp = run_circuit(model, sc0, overrides=sc0.circuit_overrides(model), duration=w["t"] + 0.05, neurons=())
    b, _ = run_circuit(model, sc1, overrides=sc1.circuit_overrides(model), compiled=comp, duration=0.05, neurons=())
    for key, tol in (("trunk.roll", math.radians(0.1)), ("trunk.pitch", math.radians(0.1)), ("trunk.z", 5e-4)):
        assert abs(a.trace[key][-1] - b.trace[key][-1]) < tol, key
    # the start itself: the same trunk angles, to round-off
    i = int(round(w["t"] / 0.0005))  # the sample after step n: the state the snapshot holds
    assert abs(a.trace["trunk.roll"][i] - b.trace["trunk.roll"][0]) < 1e-12
    assert abs(a.trace["trunk.pitch"][i] - b.trace["trunk.pitch"][0]) < 1e-12


def _npgc(*args):
    import subprocess

    return subprocess.run([sys.executable, "-m", "npgdsl.cli", *map(str, args)], capture_output=True, text=True)


def test_save_state_then_start_there_on_a_support_rig(tmp_path):
    """npgc sim --save-state: hindlegs run 1 s, its state saved; a run from the file starts where
    the first ended (the rig's pitch and speed, every joint, every neuron); the file reads back
    exactly (every value repr-exact with its unit)."""
    import numpy as np

    st = tmp_path / "state.yaml"
    r = _npgc("sim", "hindlegs", "-t", "1", "--save-state", st, "-o", tmp_path / "a.npz", "--set", "record_dt=0.5ms")
    assert r.returncode == 0, r.stderr
    text = st.read_text()
    assert text.startswith("# The state of hindlegs at t = 1 s") and '"start_omega_y":' in text
    assert '"LH.hip": "' in text and ' rad"' in text and '"LH.VL.activation":' in text
    r = _npgc("sim", "hindlegs", "-t", "0.01", "--set-file", st, "-o", tmp_path / "b.npz", "--set", "record_dt=0.5ms")
    assert r.returncode == 0, r.stderr
    # the same run one step longer: its last sample is the state after the 1 s run's last step
    r = _npgc("sim", "hindlegs", "-t", "1.0005", "-o", tmp_path / "c.npz", "--set", "record_dt=0.5ms")
    assert r.returncode == 0, r.stderr
    b, c = np.load(tmp_path / "b.npz"), np.load(tmp_path / "c.npz")
    assert abs(c["time"][-1] - 1.0) < 1e-12
    for k in ("trunk.pitch", "support.vx", "LH.hip.angle", "RH.knee.angle", "LH.ankle.speed",
              "LH.npg.extensor.H", "RH.npg.flexor.H"):  # the body, and neurons with a state
        assert abs(b[k][0] - c[k][-1]) < 1e-12, (k, b[k][0], c[k][-1])
    # each muscle's activation state is the run's (the one its next step starts from); the
    # circuit's summed inputs are not carried, so the motor neurons, whose output is a function
    # of their inputs, start from zero input (npgdsl.body.snapshot)
    from npgdsl.io.setfile import read_set_file

    saved = {e.name: float(e.text().split()[0]) for e in read_set_file(st)}
    assert saved["LH.VL.activation"] == c["LH.VL.activation"][-2]
    assert b["LH.mn.VL"][0] == 0.0 and c["LH.mn.VL"][-1] > 0.1


def test_save_state_is_refused_without_a_body_and_not_written_for_a_stopped_run(tmp_path):
    st = tmp_path / "state.yaml"
    r = _npgc("sim", str(ROOT / "circuits" / "hindlegs.circuit"), "-t", "0.1", "--save-state", st, "-o", tmp_path / "f.npz")
    assert r.returncode != 0 and "E091" in r.stderr and "Traceback" not in r.stderr
    assert not st.exists()
    # a run that diverges (a joint-speed bound no walk can keep): no state file
    r = _npgc("sim", "hindlegs", "-t", "0.2", "--set", "max_joint_speed=0.01rad/s", "--save-state", st,
              "-o", tmp_path / "d.npz")
    assert r.returncode != 0 and "E096" in r.stderr
    assert not st.exists()


def test_the_committed_walk_start_is_what_its_command_writes(tmp_path):
    """circuits/tuning/cat_start.yaml is `tools/cat_start.py --walk`'s output for the files as
    committed (cat_rigs, its start and tuned values): a change of those that is not followed by
    regenerating the start fails here."""
    sys.path.insert(0, str(ROOT / "tools"))
    import cat_start
    from npgdsl.io.setfile import read_set_file

    out = tmp_path / "start.yaml"
    cat_start.walk_snapshot("cat_rigs", 0.35, 10.0, str(out))
    got = {e.name: e.text() for e in read_set_file(out)}
    want = {e.name: e.text() for e in read_set_file(ROOT / "circuits" / "tuning" / "cat_start.yaml")}
    assert set(got) == set(want)
    diff = [k for k in want if got[k] != want[k]]
    assert not diff, (f"{len(diff)} values differ (first: {diff[0]}: {got[diff[0]]} against {want[diff[0]]}); "
                      "regenerate: PYTHONPATH=. .venv/bin/python tools/cat_start.py --walk")
