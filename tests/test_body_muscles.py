"""Muscle curves, moment arms and torques of the compiled body kernel (issue 3)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from npgdsl.body import muscles as MK
from npgdsl.body.bind import bind
from npgdsl.body.scenario import load_scenario
from npgdsl.body.world import build_world

# the body as issue 3 left it (see tests/fixtures/body/cat_issue3.yaml)
FIX = Path(__file__).resolve().parent / "fixtures" / "body"
ROOT = Path(__file__).resolve().parents[1]
FIB = {"slow": MK.SLOW, "fast": MK.FAST}


@pytest.mark.parametrize("kind", ["slow", "fast"])
def test_fl_fv_against_equations(kind):
    p = FIB[kind]
    xs = np.linspace(0.4, 1.6, 41)
    for x in xs:
        # FL(L) = exp(-|(L^beta - 1)/omega|^rho)   (Brown et al. 1996)
        want = math.exp(-abs((x ** p["beta"] - 1) / p["omega"]) ** p["rho"])
        assert MK._fl(x, p["beta"], p["omega"], p["rho"]) == pytest.approx(want, rel=1e-12)
        assert MK.fl_ref(x, p["beta"], p["omega"], p["rho"]) == pytest.approx(want, rel=1e-12)
    assert MK._fl(1.0, p["beta"], p["omega"], p["rho"]) == 1.0
    args = [p[k] for k in ("vmax", "cv0", "cv1", "av0", "av1", "av2", "bv")]
    for x in (0.7, 1.0, 1.2):
        assert MK._fv(x, 0.0, *args) == pytest.approx(1.0)
        assert MK._fv(x, p["vmax"], *args) == 0.0
        for v in np.linspace(-3, 3, 25):
            if v <= 0:
                want = (p["vmax"] - v) / (p["vmax"] + (p["cv0"] + p["cv1"] * x) * v)
                want = min(max(want, 0.0), 1.0)
            else:
                want = (p["bv"] - (p["av0"] + p["av1"] * x + p["av2"] * x * x) * v) / (p["bv"] + v)
            assert MK._fv(x, v, *args) == pytest.approx(want, rel=1e-12)
            assert float(MK.fv_ref(x, v, **p)) == pytest.approx(want, rel=1e-12)
    # shortening lowers and lengthening raises the force
    assert MK._fv(1.0, -1.0, *args) < 1.0 < MK._fv(1.0, 1.0, *args)


def test_passive_curves_against_equations():
    c = MK.PASSIVE
    for x in np.linspace(0.5, 1.6, 23):
        for v in (-1.0, 0.0, 0.5):
            want = c["c1"] * c["k1"] * math.log(math.exp((x / 1.2 - c["lr1"]) / c["k1"]) + 1) + c["eta"] * v
            assert MK._pe1(x, v, 1.2, c["c1"], c["k1"], c["lr1"], c["eta"]) == pytest.approx(want, rel=1e-9, abs=1e-12)
            assert float(MK.pe1_ref(x, v, 1.2, c["c1"], c["k1"], c["lr1"], c["eta"])) == pytest.approx(want, rel=1e-9, abs=1e-12)
        want2 = min(c["c2"] * (math.exp(c["k2"] * (x - c["lr2"])) - 1), 0.0)
        assert MK._pe2(x, c["c2"], c["k2"], c["lr2"]) == pytest.approx(want2, abs=1e-15)
    assert MK._pe2(0.8, c["c2"], c["k2"], c["lr2"]) == 0.0  # only in compression
    assert MK._pe2(0.6, c["c2"], c["k2"], c["lr2"]) < 0.0
    assert MK._pe1(1.0, 0.0, 1.2, c["c1"], c["k1"], c["lr1"], 0.0) < 1e-3  # slack at L0
    assert MK._pe1(1.5, 0.0, 1.2, c["c1"], c["k1"], c["lr1"], 0.0) > 1.0
    t = MK.TENDON
    assert MK._se(1.0, t["ct"], t["kt"], t["lrt"]) == pytest.approx(float(MK.se_ref(1.0, **t)))
    assert MK._se(1.0, t["ct"], t["kt"], t["lrt"]) == pytest.approx(1.0, abs=0.05)  # F0 at LT0


def _world(sets=(), body_text=None, tmp_path=None, scenario=None):
    sets = ["support_height=0.6m", "solve_feet=0", "start_speed=0m/s", "LH.hip.speed=0rad/s", *sets]
    sc = load_scenario(scenario or str(FIX / "hindlegs.yaml"), sets)
    if body_text is not None:
        from npgdsl.body.schema import load_body

        p = tmp_path / "cat.yaml"
        p.write_text(body_text)
        sc.body = load_body(p)
    return build_world(sc)


def test_force_from_kernel_matches_reference():
    bw = _world()
    b = bind(bw)
    q, dq = bw.skel.getPositions(), bw.skel.getVelocities()
    sig = np.zeros(2)
    z = np.zeros(len(bw.feet))
    MK.body_sense(q, dq, z, z, b.B, b.BI, b.BS, sig)
    a = 0.37
    oms = b.BI[MK.H_OMS]
    for i in range(len(b.muscles)):
        b.BS[oms + i * MK.MS + MK.MS_ACT] = a
    X = np.full(len(b.muscles), a)
    tau = np.zeros(bw.ndofs)
    MK.body_actuate(X, b.B, b.BI, b.BS, tau, 5e-4)
    for i, m in enumerate(b.muscles):
        x = b.BS[oms + i * MK.MS + MK.MS_X]
        # rigid tendon: x = x_ref - sum r (theta - theta_ref) / L0
        xw = m.x_ref - sum(sp.r * (q[bw.dof[sp.joint]] - sp.theta_ref) for sp in m.spans) / m.l0
        assert x == pytest.approx(xw, rel=1e-12)
        fib = FIB[m.fibre]
        want = MK.force_ref(a, x, 0.0, m.fmax, m.lmax, fib)
        assert b.BS[oms + i * MK.MS + MK.MS_F] == pytest.approx(float(want), rel=1e-10), m.name


GEOM_IP = "IP:  {fmax: 44.0 N,  l0: 4.07 cm, x_ref: 0.812, fibre: fast, arms: {hip: {origin: 2 cm, insertion: 5 cm, angle_ref: 70 deg, sign: -1}}}"


def test_moment_arm_is_minus_dL_dtheta(tmp_path):
    text = (FIX / "cat_issue3.yaml").read_text()
    old = next(l for l in text.splitlines() if l.strip().startswith("IP:"))
    text = text.replace(old, "      " + GEOM_IP)
    text = text.replace("Sol: {fmax: 35.7 N,  l0: 3.83 cm, x_ref: 0.914, fibre: slow, arms: {ankle: 1.41 cm}}",
                        "Sol: {fmax: 35.7 N,  l0: 3.83 cm, x_ref: 0.914, fibre: slow, arms: {ankle: 1.41 cm}, tendon: {ratio: 0.63}}")
    bw = _world(body_text=text, tmp_path=tmp_path)
    b = bind(bw)
    sig = np.zeros(2)
    z = np.zeros(len(bw.feet))
    oms, oss = b.BI[MK.H_OMS], b.BI[MK.H_OSS]
    spans = [(i, sp) for i, m in enumerate(b.muscles) for sp in m.spans]
    kinds = {sp.kind for _, sp in spans}
    assert kinds == {0, 1}
    h = 1e-6
    for th in (-0.8, -0.3, 0.2):
        for sidx, (i, sp) in enumerate(spans):
            d = bw.dof[sp.joint]
            q = bw.skel.getPositions()
            q[d] = th
            dq = np.zeros_like(q)
            MK.body_sense(q, dq, z, z, b.B, b.BI, b.BS, sig)
            r = b.BS[oss + sidx]
            q[d] = th + h
            MK.body_sense(q, dq, z, z, b.B, b.BI, b.BS, sig)
            lp = b.BS[oms + i * MK.MS + MK.MS_LMTU]
            q[d] = th - h
            MK.body_sense(q, dq, z, z, b.B, b.BI, b.BS, sig)
            lm = b.BS[oms + i * MK.MS + MK.MS_LMTU]
            assert r == pytest.approx(-(lp - lm) / (2 * h), rel=1e-5, abs=1e-9), (sp.joint, b.muscles[i].name, th)
    # the geometric arm varies with the angle; the constant one does not
    ip = next(k for k, (i, sp) in enumerate(spans) if b.muscles[i].name == "LH.IP")
    rs = []
    for th in (-1.0, 0.0):
        q = bw.skel.getPositions()
        q[bw.dof["LH.hip"]] = th
        MK.body_sense(q, np.zeros_like(q), z, z, b.B, b.BI, b.BS, sig)
        rs.append(b.BS[oss + ip])
    assert rs[0] < 0 and rs[1] < 0 and abs(rs[0] - rs[1]) > 3e-4


def test_tendon_fibre_solves_equilibrium(tmp_path):
    text = (FIX / "cat_issue3.yaml").read_text()
    text = text.replace("Sol: {fmax: 35.7 N,  l0: 3.83 cm, x_ref: 0.914, fibre: slow, arms: {ankle: 1.41 cm}}",
                        "Sol: {fmax: 35.7 N,  l0: 3.83 cm, x_ref: 0.914, fibre: slow, arms: {ankle: 1.41 cm}, tendon: {ratio: 0.63}}")
    bw = _world(body_text=text, tmp_path=tmp_path)
    b = bind(bw)
    i = next(k for k, m in enumerate(b.muscles) if m.name == "LH.Sol")
    m = b.muscles[i]
    oms = b.BI[MK.H_OMS] + i * MK.MS
    X = np.zeros(len(b.muscles))
    X[i] = 0.5
    q = bw.skel.getPositions()
    z = np.zeros(len(bw.feet))
    sig = np.zeros(2)
    tau = np.zeros(bw.ndofs)
    for _ in range(400):  # isometric, activation settles, fibre creeps to equilibrium
        MK.body_sense(q, np.zeros_like(q), z, z, b.B, b.BI, b.BS, sig)
        MK.body_actuate(X, b.B, b.BI, b.BS, tau, 5e-4)
    x = b.BS[oms + MK.MS_X]
    a = b.BS[oms + MK.MS_ACT]
    lm = b.BS[oms + MK.MS_LMTU]
    ffib = MK.force_ref(a, x, b.BS[oms + MK.MS_V], m.fmax, m.lmax, MK.SLOW)
    fse = m.fmax * MK.se_ref((lm - x * m.l0) / m.lt0, **MK.TENDON)
    assert float(ffib) == pytest.approx(float(fse), rel=1e-4)
    assert b.BS[oms + MK.MS_F] == pytest.approx(float(fse), rel=1e-9)
    assert abs(b.BS[oms + MK.MS_V]) < 1e-3


def test_isometric_torque_at_locked_joint_is_force_times_arm():
    """Lock every joint (coinciding hard limits); the torque applied at the ankle is the sum of
    force x arm of the muscles spanning it, and Sol alone adds its force (from the reference
    curves) times its arm."""
    import dartpy as dart

    from npgdsl.body.sim import open_loop_step

    out, out_x = {}, {}
    for a in (0.0, 0.6):
        bw = _world()
        q0 = bw.skel.getPositions()
        for j in range(bw.skel.getNumJoints()):
            jt = bw.skel.getJoint(j)
            if jt.getNumDofs() == 1:  # locked by coinciding hard limits
                d0 = jt.getIndexInSkeleton(0)
                jt.setPositionLowerLimit(0, q0[d0])
                jt.setPositionUpperLimit(0, q0[d0])
                jt.setLimitEnforcement(True)
        b = bind(bw)
        i = next(k for k, m in enumerate(b.muscles) if m.name == "LH.Sol")
        X = np.zeros(len(b.muscles))
        X[i] = a
        oms = b.BI[MK.H_OMS] + i * MK.MS
        b.BS[oms + MK.MS_ACT] = a
        tau = np.zeros(bw.ndofs)
        z = np.zeros(len(bw.feet))
        sig = np.zeros(2)
        for _ in range(400):
            q, dq = bw.skel.getPositions(), bw.skel.getVelocities()
            open_loop_step(q, dq, z, z, X, np.empty(0), np.empty(0, np.int64), np.empty(0), sig, b.B, b.BI, b.BS, tau, bw.dt)
            bw.skel.setForces(tau)
            bw.world.step()
        d = bw.dof["LH.ankle"]
        spans = [(k, sp) for k, m in enumerate(b.muscles) for sp in m.spans]
        oss = b.BI[MK.H_OSS]
        arms = {(b.muscles[k].name, sp.joint): b.BS[oss + s_] for s_, (k, sp) in enumerate(spans)}
        ft = sum(b.BS[b.BI[MK.H_OMS] + k * MK.MS + MK.MS_F] * arms[(b.muscles[k].name, sp.joint)]
                 for k, sp in spans if sp.joint == "LH.ankle")
        soft = b.BS[b.BI[MK.H_OJS] + d]
        out_x[a] = b.BS[oms + MK.MS_X]
        out[a] = (bw.skel.getConstraintForces()[d], b.BS[oms + MK.MS_F], arms[("LH.Sol", "LH.ankle")], tau[d], ft + soft)
    (c0, f0, _, t0, s0), (c1, f1, r, t1, s1) = out[0.0], out[0.6]
    assert f1 > 5.0 and r == pytest.approx(0.0141)
    m = next(mm for mm in bind(_world()).muscles if mm.name == "LH.Sol")
    x1 = out_x[0.6]
    assert f1 == pytest.approx(float(MK.force_ref(0.6, x1, 0.0, m.fmax, m.lmax, MK.SLOW)), rel=0.02)
    # the torque the kernel applies is the sum of force x arm over the muscles at the ankle
    assert t1 == pytest.approx(s1, rel=1e-12) and t0 == pytest.approx(s0, rel=1e-12, abs=1e-15)
    # and DART's lock holds exactly that extra torque: Sol's force x its arm
    assert t1 - t0 == pytest.approx((f1 - f0) * r, rel=0.05)
    # DART's generalised constraint force at the limit-locked joints is not used as the
    # reference: with coinciding limits it oscillates between steps (-0.25 .. -0.50 N*m here
    # for a 0.28 N*m muscle torque), so it cannot check the torque to better than 50 %.
