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
        toe = last.getWorldTransform().multiply(np.array([0.0, 0.0, -leg.segments[-1].length]))
        assert pts[f"{leg.name}.toe.x"][0] == pytest.approx(toe[0], abs=1e-9)
        assert pts[f"{leg.name}.toe.z"][0] == pytest.approx(toe[2], abs=1e-9)
