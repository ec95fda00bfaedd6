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


def _walk(scenario, circuit, monkeypatch, from_cf):
    monkeypatch.setattr(S, "GRF_FROM_CONSTRAINTS", from_cf)
    sc = load_scenario(scenario)
    res = check_files([str(ROOT / "circuits" / circuit)], body_checker=body_checker(sc.body, sc.legs))
    out, _ = S.run_circuit(res.models[0], sc, duration=1.2, neurons=())
    assert out.status == "ok"
    return out.trace


@pytest.mark.parametrize("scenario,circuit", [("hindlegs", "hindlegs.circuit"), ("forelegs", "forelegs.circuit")])
def test_foot_forces_from_constraint_forces_equal_the_contact_list(scenario, circuit, monkeypatch):
    """The generalised constraint forces give each foot's vertical force to round-off, and
    the rest of the run is bit for bit the reference run's (contact flags from
    inCollision there, from the contact list in the reference)."""
    ref = _walk(scenario, circuit, monkeypatch, False)
    new = _walk(scenario, circuit, monkeypatch, True)
    assert ref.keys() == new.keys()
    for k in ref:
        if k.endswith(".grf"):
            assert np.max(np.abs(ref[k] - new[k])) < 1e-9, k
            assert np.max(ref[k]) > 5.0  # the feet were loaded
        else:
            assert np.array_equal(ref[k], new[k], equal_nan=True), k


def test_free_root_reads_the_contact_list():
    sc = load_scenario("free")
    from npgdsl.body.world import build_world

    assert S._foot_chains(build_world(sc)) is None  # a free trunk can roll: no constraint-force route
