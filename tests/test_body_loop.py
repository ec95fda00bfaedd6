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
    for k in ref:
        if k.endswith(".grf"):
            scale = max(1.0, float(np.max(np.abs(ref[k]))))
            assert np.max(np.abs(ref[k] - new[k])) < 1e-9 * scale, k
        else:
            assert np.array_equal(ref[k], new[k], equal_nan=True), k


def test_trace_metadata_records_the_body_values():
    r = S.run_open_loop("hindlegs", {}, ["body.leg_types.hind.muscles.IP.fmax=60N"], duration=0.01)
    assert r.meta["body_values"] == {"body.leg_types.hind.muscles.IP.fmax": 60.0}
    assert S.run_open_loop("hindlegs", {}, duration=0.01).meta["body_values"] == {}
