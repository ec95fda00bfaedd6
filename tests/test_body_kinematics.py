"""Stick-figure points from a trace agree with DART's own body transforms."""
from __future__ import annotations

import numpy as np
import pytest

from npgdsl.body.kinematics import stick_points
from npgdsl.body.scenario import load_scenario
from npgdsl.body.world import build_world


@pytest.mark.parametrize("scenario", ["hindlegs", "forelegs", "free"])
def test_points_match_dart(scenario):
    bw = build_world(load_scenario(scenario))
    skel = bw.skel
    rng = np.random.default_rng(3)
    q = skel.getPositions()
    legdofs = sorted(bw.dof.values())
    q[legdofs] += rng.uniform(-0.4, 0.4, len(legdofs))
    if bw.root == "free":
        q[0:3] = [0.0, 0.15, 0.0]  # a pitch only (rotation vector about y)
    else:
        q[bw.root_dofs[-1]] = 0.12  # the support's pitch
    skel.setPositions(q)
    # the trace's trunk pose, as npgdsl.body.sim writes it
    T = bw.trunk.getWorldTransform()
    R = T.rotation()
    tr = {"trunk.x": np.array([T.translation()[0]]), "trunk.z": np.array([T.translation()[2]]),
          "trunk.pitch": np.array([np.arctan2(-R[2, 0], R[0, 0])])}
    for name, d in bw.dof.items():
        tr[f"{name}.angle"] = np.array([q[d]])
    pts = stick_points(tr, bw.legs)
    for leg in bw.legs:
        for jt in leg.joints:
            child = skel.getBodyNode(jt.child) if hasattr(jt, "child") else None
            pos = child.getWorldTransform().translation()
            assert pts[f"{leg.name}.{jt.short}.x"][0] == pytest.approx(pos[0], abs=1e-9)
            assert pts[f"{leg.name}.{jt.short}.z"][0] == pytest.approx(pos[2], abs=1e-9)
        last = skel.getBodyNode(leg.joints[-1].child)
        foot = next(sg for sg in leg.segments if sg.name == last.getName())  # the link is listed after it
        assert foot.length > 0.02  # not the 5 mm link
        toe = last.getWorldTransform().multiply(np.array([0.0, 0.0, -foot.length]))
        assert pts[f"{leg.name}.toe.x"][0] == pytest.approx(toe[0], abs=1e-9)
        assert pts[f"{leg.name}.toe.z"][0] == pytest.approx(toe[2], abs=1e-9)


def test_the_cat_s_abduction_chains_match_dart_in_3d():
    """The whole cat (abduction joints about x in pitched girdle frames, then the sagittal
    joints): every joint and toe from the trace's keys, x and z from stick_points and y from
    lateral_points, is where DART puts it, for a trunk that rolls, pitches and yaws."""
    from npgdsl.body.kinematics import lateral_points, trunk_rotations

    bw = build_world(load_scenario("cat"))
    skel = bw.skel
    rng = np.random.default_rng(5)
    q = skel.getPositions()
    legdofs = sorted(bw.dof.values())
    q[legdofs] += rng.uniform(-0.4, 0.4, len(legdofs))
    q[0:3] = [0.2, -0.15, 0.3]  # a rotation vector: roll, pitch and yaw
    skel.setPositions(q)
    th = np.linalg.norm(q[0:3])
    tr = {"trunk.x": np.array([q[3]]), "trunk.z": np.array([q[5]]), "trunk.pitch": np.array([0.0]),
          "trunk.qw": np.array([np.cos(th / 2)])}
    for c, v in zip("xyz", q[0:3]):
        tr[f"trunk.q{c}"] = np.array([v * np.sin(th / 2) / th])
    for name, d in bw.dof.items():
        tr[f"{name}.angle"] = np.array([q[d]])
    rot = trunk_rotations(tr)
    assert np.allclose(rot[0], bw.trunk.getWorldTransform().rotation(), atol=1e-12)
    pts = stick_points(tr, bw.legs)
    pts.update(lateral_points(tr, bw.legs, rot, np.array([q[4]])))
    for leg in bw.legs:
        assert any(tuple(j.axis) != (0.0, 1.0, 0.0) for j in leg.joints)  # a 3D chain
        for jt in leg.joints:
            pos = skel.getBodyNode(jt.child).getWorldTransform().translation()
            for i, c in enumerate("xyz"):
                assert pts[f"{leg.name}.{jt.short}.{c}"][0] == pytest.approx(pos[i], abs=1e-9)
        last = skel.getBodyNode(leg.joints[-1].child)
        foot = next(sg for sg in leg.segments if sg.name == last.getName())  # the link is listed after it
        assert foot.length > 0.02  # not the 5 mm link
        toe = last.getWorldTransform().multiply(np.array([0.0, 0.0, -foot.length]))
        for i, c in enumerate("xyz"):
            assert pts[f"{leg.name}.toe.{c}"][0] == pytest.approx(toe[i], abs=1e-9)
