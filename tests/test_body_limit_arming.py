"""Hard limits are armed only near their stops: the same motion, bit for bit, and the
backstop still holds a joint driven into its stop."""
from __future__ import annotations

import numpy as np
import pytest

from npgdsl.body import sim as S
from npgdsl.body.bind import bind
from npgdsl.body.scenario import load_scenario
from npgdsl.body.world import build_world


def _run(scenario, excitations, duration, margin, monkeypatch, sets=None):
    monkeypatch.setattr(S, "ARM_MARGIN", margin)
    return S.run_open_loop(scenario, excitations, sets=sets, duration=duration)


@pytest.mark.parametrize("scenario,exc", [
    ("hindlegs", {"*.Sol": 0.3, "*.VL": 0.3, "*.AB": 0.2}),   # stands, then sags
    ("forelegs", {"*.T": 0.2, "*.LD": 0.1}),
])
def test_arming_near_the_stops_changes_nothing(scenario, exc, monkeypatch):
    lazy = _run(scenario, exc, 1.5, None, monkeypatch)
    always = _run(scenario, exc, 1.5, 1e9, monkeypatch)
    assert lazy.status == always.status
    for k, v in always.trace.items():
        np.testing.assert_array_equal(lazy.trace[k], v, err_msg=k)


def test_the_backstop_still_stops_a_joint_at_its_hard_limit(monkeypatch):
    # AB fully on extends the hip past its soft limit into the hard stop (+40 deg)
    bw = build_world(load_scenario("hindlegs"))
    hip = next(j for leg in bw.legs for j in leg.joints if j.name == "LH.hip")
    res = _run("hindlegs", {"*.AB": 1.0}, 1.0, None, monkeypatch)
    q = res.trace["LH.hip.angle"]
    assert hip.upper - 0.01 < q.max() <= hip.upper + 5e-4
    # without the backstop the same drive goes past the stop (so the check above can fail)
    loose = _run("hindlegs", {"*.AB": 1.0}, 1.0, -1.0, monkeypatch)
    assert loose.trace["LH.hip.angle"].max() > hip.upper + 1.5e-3
    # the world is left with every limit enforced (sweeps reuse worlds)
    monkeypatch.setattr(S, "ARM_MARGIN", None)
    b = bind(bw)
    S.simulate(bw, b, S.open_loop_step, np.zeros(len(b.muscles)), duration=0.05)
    joints = [bw.skel.getJoint(i) for i in range(bw.skel.getNumJoints())]
    assert all(j.areLimitsEnforced() for j in joints if j.getNumDofs() == 1 and j.getName() in
               {js.name for leg in bw.legs for js in leg.joints})
