"""The compiled coupling step (npgdsl/body/loop.py): packed buffers, foot forces from the
constraint forces, and the same run as the reference path through DART's contact list."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import npgdsl.body.sim as S
from npgdsl.body import loop as LP
from npgdsl.body.bind import body_checker
from npgdsl.body.scenario import load_scenario
from npgdsl.frontend import check_files

ROOT = Path(__file__).resolve().parents[1]



def _same_but_grf_round_off(ref, new):
    """Every key bit for bit, but the feet's forces (to round-off: the contact list against
    the constraint impulses)."""
    for k in ref:
        if k.endswith(".grf"):
            scale = max(1.0, float(np.max(np.abs(ref[k]))))
            assert np.max(np.abs(ref[k] - new[k])) < 1e-9 * scale, k
        else:
            assert np.array_equal(ref[k], new[k], equal_nan=True), k

def test_buffers_pack_views_and_copy_back():
    X = np.arange(3.0)
    parts = {n: np.zeros(0) for n in LP.F_PARTS}
    parts.update({n: np.zeros(0, np.int64) for n in LP.I_PARTS})
    parts.update(X=X, sig=np.array([1.0, 2.0]), BI=np.array([7, 8, 9]), iscal=np.array([2, 3, -1]))
    buf = LP.Buffers(**parts)
    fv = LP.fviews(buf.F, buf.FI)
    iv = LP.iviews(buf.FI)
    assert np.array_equal(fv[LP.F_PARTS.index("X")], X)
    assert np.array_equal(fv[LP.F_PARTS.index("sig")], [1.0, 2.0])
    assert np.array_equal(iv[LP.I_PARTS.index("BI")], [7, 8, 9])
    assert np.array_equal(iv[LP.I_PARTS.index("iscal")], [2, 3, -1])
    buf.view("X")[:] = [5.0, 6.0, 7.0]  # the compiled views alias F ...
    assert np.array_equal(LP.fviews(buf.F, buf.FI)[LP.F_PARTS.index("X")], [5.0, 6.0, 7.0])
    assert np.array_equal(X, [0.0, 1.0, 2.0])  # ... the caller's array changes at copy_back
    buf.copy_back()
    assert np.array_equal(X, [5.0, 6.0, 7.0])


def _walk(scenario, circuit, monkeypatch, fast):
    """fast: the loop without Python (flags from the geometry, forces from the feet's
    impulses); else the Python loop with flags and forces from DART's contact list."""
    monkeypatch.setattr(S, "NATIVE_LOOP", fast)
    monkeypatch.setattr(S, "CONTACTS_FROM_GEOMETRY", fast)
    sc = load_scenario(scenario)
    res = check_files([str(ROOT / "circuits" / circuit)], body_checker=body_checker(sc.body, sc.legs))
    out, _ = S.run_circuit(res.models[0], sc, duration=1.2, neurons=())
    assert out.status == "ok"
    return out.trace


@pytest.mark.parametrize("scenario,circuit", [("hindlegs", "hindlegs.circuit"), ("forelegs", "forelegs.circuit")])
def test_fast_contacts_and_forces_equal_dart_s_contact_list(scenario, circuit, monkeypatch):
    """The toe spheres' geometry gives DART's contact flags, the feet's constraint impulses
    each foot's vertical force to round-off, and the rest of the run is bit for bit the
    reference run's (flags and forces from DART's contact list there)."""
    from npgdsl.body.world import build_world

    assert S._foot_tables(build_world(load_scenario(scenario))) is not None  # the fast routes apply
    ref = _walk(scenario, circuit, monkeypatch, False)
    new = _walk(scenario, circuit, monkeypatch, True)
    assert ref.keys() == new.keys()
    for k in ref:
        if k.endswith(".grf"):
            assert np.max(np.abs(ref[k] - new[k])) < 1e-9, k
            assert np.max(ref[k]) > 5.0  # the feet were loaded
        else:
            assert np.array_equal(ref[k], new[k], equal_nan=True), k


def test_free_root_contacts_and_forces_in_3d(monkeypatch):
    """The free cat (FreeJoint trunk that rolls and yaws, four legs) dropped on its feet: flags
    from the geometry equal DART's step for step, the feet's impulses turned by the feet's full
    3D orientation give the contact list's forces to round-off, the motion bit for bit."""
    from npgdsl.body.world import build_world

    sc = load_scenario("free")
    assert S._foot_tables(build_world(sc)) is not None
    runs = []
    for fast in (False, True):
        monkeypatch.setattr(S, "CONTACTS_FROM_GEOMETRY", fast)
        monkeypatch.setattr(S, "NATIVE_LOOP", fast)
        # one-sided excitations: the cat tips over sideways (roll about 2 rad) on its toes
        r = S.run_open_loop("free", {"LH.VL": 0.3, "LF.T": 0.3, "*.Sol": 0.2, "RH.AB": 0.1}, duration=0.6)
        assert r.meta["loop"] == ("native" if fast else "python")
        runs.append(r.trace)
    ref, new = runs
    assert sum(ref[f"{leg}.contact"].sum() for leg in ("LH", "RH", "LF", "RF")) > 100  # it landed
    assert np.max(np.abs(ref["trunk.roll"])) > 0.5 and np.max(np.abs(ref["trunk.yaw"])) > 0.05  # 3D
    assert max(np.max(ref[f"{leg}.grf"]) for leg in ("LH", "RH", "LF", "RF")) > 10.0
    _same_but_grf_round_off(ref, new)


def test_trace_metadata_records_the_body_values():
    r = S.run_open_loop("hindlegs", {}, ["body.leg_types.hind.muscles.IP.fmax=60N"], duration=0.01)
    assert r.meta["body_values"] == {"body.leg_types.hind.muscles.IP.fmax": 60.0}
    assert S.run_open_loop("hindlegs", {}, duration=0.01).meta["body_values"] == {}


# ---- the whole cat (circuits/bodies/cat_roll.yaml): abduction joints about x in pitched girdle
# frames, 5 mm links, paws of two spheres; the compiled loop knows them (issue 10 item 6)


@pytest.mark.parametrize("oblique", [False, True])
def test_the_cat_s_chains_are_dart_s_frames(oblique):
    """loop._foot_frame gives each foot body's pose as DART computes it (rotation and origin,
    through the trunk's pose), for random postures of the free cat: the abduction joints are
    general joints, the others planar, each paw two spheres. ``oblique``: every abduction
    axis and every knee or elbow axis turned to an oblique unit axis in DART itself (the
    tables are read from DART's joints)."""
    from npgdsl.body.world import build_world

    bw = build_world(load_scenario("cat"))
    if oblique:
        for name in bw.dof:
            if name.endswith((".abduction", ".knee", ".elbow")):
                a = np.array([0.8, 0.36, -0.48]) if name.endswith("abduction") else np.array([0.28, 0.96, 0.0])
                bw.skel.getJoint(name).setAxis(a / np.linalg.norm(a))
    (kin, kini), why = LP.foot_tables(bw)
    assert why is None
    for k in range(len(bw.feet)):
        b = k * LP.KI_N
        assert kini[b + 1] == 2  # two spheres
        kinds = list(kini[b + 3:b + 3 + 2 * kini[b]:2])
        assert kinds == ([LP.J_GENERAL, LP.J_PLANAR, LP.J_GENERAL, LP.J_PLANAR] if oblique else
                         [LP.J_GENERAL, LP.J_PLANAR, LP.J_PLANAR, LP.J_PLANAR])
    rng = np.random.default_rng(7)
    scr = np.zeros(LP.SCR_N)
    q0 = bw.skel.getPositions()
    for _ in range(20):
        q = q0 + rng.uniform(-0.6, 0.6, len(q0))
        bw.skel.setPositions(q)
        R = scr[LP.SCR_R:LP.SCR_R + 9]
        o = np.array(LP._trunk_pose(q, kin, R))
        R = R.reshape(3, 3)
        for k, (_, bn) in enumerate(bw.feet):
            M = np.zeros(9)
            p = np.array(LP._foot_frame(q, kin, kini, k, M, np.zeros(9), np.zeros(9), np.zeros(9)))
            T = np.asarray(bw.skel.getBodyNode(bn.getName()).getWorldTransform().matrix())
            assert np.allclose(R @ M.reshape(3, 3), T[:3, :3], rtol=0, atol=1e-14)
            assert np.allclose(o + R @ p, T[:3, 3], rtol=0, atol=1e-14)
    bw.skel.setPositions(q0)


def test_the_cat_s_contacts_and_forces_equal_dart_s_contact_list(monkeypatch):
    """The free cat on its abduction joints and two-sphere paws, falling over sideways under
    one-sided excitations, every step recorded: the flags from the geometry equal DART's
    (the contact list's) step for step, the feet's impulses give the contact list's forces to
    round-off, and everything else is bit for bit."""
    exc = {"LH.ABD": 0.6, "RF.ADD": 0.5, "LF.T": 0.3, "*.Sol": 0.2, "RH.AB": 0.1, "LH.VL": 0.3}
    runs = []
    for fast in (False, True):
        monkeypatch.setattr(S, "CONTACTS_FROM_GEOMETRY", fast)
        monkeypatch.setattr(S, "NATIVE_LOOP", fast)
        r = S.run_open_loop("cat", exc, sets=["record_dt=0.5ms"], duration=0.8)
        assert r.meta["loop"] == ("native" if fast else "python") and r.status == "ok"
        runs.append(r.trace)
    ref, new = runs
    legs = ("LH", "RH", "LF", "RF")
    flips = sum(int(np.abs(np.diff(ref[f"{leg}.contact"])).sum()) for leg in legs)
    assert sum(ref[f"{leg}.contact"].sum() for leg in legs) > 500 and flips > 4  # landed, lifted off
    assert np.max(np.abs(ref["trunk.roll"])) > 0.3  # a roll, not a planar fall
    assert min(np.ptp(ref[f"{leg}.abduction.angle"]) for leg in legs) > 0.05  # every abduction moved
    assert max(np.max(ref[f"{leg}.grf"]) for leg in legs) > 10.0
    _same_but_grf_round_off(ref, new)


def test_the_walking_cat_runs_compiled_and_is_the_python_loop_s_bit_for_bit(monkeypatch):
    """The whole cat's controller (it binds grf) with a sideways push: the loop without Python
    and the Python loop (which reads the same feet's impulses) give every key of the trace
    bit for bit, hard-limit re-arming included."""
    from npgdsl.events import parse_event_text

    sc = load_scenario("cat")
    m = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs)).models[0]
    ev = [parse_event_text("impulse body=trunk t=0.6s J=0,0.31,0 N*s", sc.body_names())]
    runs, rearms = [], []
    for native in (True, False):
        monkeypatch.setattr(S, "NATIVE_LOOP", native)
        out, _ = S.run_circuit(m, sc, duration=1.0, overrides=sc.circuit_overrides(m), events=ev)
        assert out.status == "ok" and out.meta["loop"] == ("native" if native else "python")
        assert "loop_fallback" not in out.meta
        runs.append(out.trace)
        rearms.append(out.meta["limit_rearms"])
    a, b = runs
    assert a.keys() == b.keys() and max(np.max(a[f"{leg}.grf"]) for leg in ("LH", "RH", "LF", "RF")) > 5.0
    assert rearms[0] == rearms[1] > 0  # the compiled loop left for Python to re-arm limits, and came back
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k


def test_a_body_the_geometry_does_not_know_runs_in_python_and_says_why():
    from npgdsl.body.bind import bind
    from npgdsl.body.world import build_world

    bw = build_world(load_scenario("cat"))
    bw.trunk.getShapeNode(0).createCollisionAspect()  # the trunk's box now collides too
    tables, why = LP.foot_tables(bw)
    assert tables is None and "body 'trunk' collides" in why
    r = S.simulate(bw, bind(bw), None, duration=0.01)
    assert r.meta["loop"] == "python" and "body 'trunk' collides" in r.meta["loop_fallback"]
