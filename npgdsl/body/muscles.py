"""Brown, Scott & Loeb 1996 Hill-type muscles, compiled (the body half of the kernel ABI).

Two Numba functions are called by the generated kernel's ``coupled_step`` once per
physics step (see docs/internals.md, "The kernel ABI", and docs/body.md):

    body_sense(q, dq, contact, grf, B, BI, BS, sig)
        geometry -> MTU length and speed of every muscle, moment arms, soft joint-limit
        torques; writes the bound sensory signals (value and rate) into ``sig``.
    body_actuate(X, B, BI, BS, tau, dt)
        motor-neuron outputs (read from ``X``) -> activation (first order) ->
        Brown-Scott-Loeb force (optionally through a series-elastic tendon solved
        implicitly) -> joint torques ``tau``.

Everything a muscle needs is packed by :mod:`npgdsl.body.bind` into three flat arrays:

    B   float64  body constants (muscle parameters, moment-arm model, soft limits)
    BI  int64    body indices (counts, offsets, dof indices, X and sig indices)
    BS  float64  body state (activation, fibre length, last force, moment arms, ...)

The layout constants below are the single definition of that packing; ``bind.py``
imports them. Pure-numpy reference curves (``fl_ref``, ``fv_ref``, ``pe1_ref``,
``pe2_ref``, ``se_ref``) are written independently of the compiled ones and are
what the tests compare against.

Conventions (docs/body.md): lengths in m inside the kernel, normalised fibre length
x = L_fibre / L0, normalised fibre velocity v = dL_fibre/dt / L0 (L0/s, negative when
shortening); moment arm r_j = -dL_MTU/dtheta_j, so a muscle pulling with force F
produces the torque F * r_j on dof j.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

# --------------------------------------------------------------------------
# Layout of BI (int64)
# --------------------------------------------------------------------------
# header
H_NM = 0  # number of muscles
H_NS = 1  # number of (muscle, joint) spans
H_NK = 2  # number of bound signals
H_NF = 3  # number of feet
H_ND = 4  # number of dofs of the skeleton
H_NL = 5  # number of soft-limited dofs
H_NG = 6  # number of constant generalised forces (support push)
H_OMI = 7  # BI offset of the muscle int table
H_OSI = 8  # BI offset of the span int table
H_OKI = 9  # BI offset of the signal table
H_OLI = 10  # BI offset of the soft-limit dof table
H_OGI = 11  # BI offset of the generalised-force dof table
H_OMF = 12  # B offset of the muscle float table
H_OSF = 13  # B offset of the span float table
H_OLF = 14  # B offset of the soft-limit float table
H_OGF = 15  # B offset of the generalised-force float table
H_OMS = 16  # BS offset of the muscle state table
H_OSS = 17  # BS offset of the span state table (moment arms)
H_OJS = 18  # BS offset of the per-dof torque scratch (soft limits)
H_SIZE = 20

# muscle int table, stride MI
MI_TENDON = 0  # 1: series-elastic tendon, fibre length is a state
MI_XIDX = 1  # index into X of the motor-neuron output, -1: no actuator (excitation 0)
MI_SPAN0 = 2  # first span of this muscle
MI_NSPAN = 3  # number of spans
MI = 4

# muscle float table, stride MF
MF_FMAX = 0  # maximal isometric force F0 (N)
MF_L0 = 1  # optimal ("natural") fibre length (m)
MF_LREF = 2  # MTU length at the reference posture (m)
MF_LT0 = 3  # tendon length at F0 (m); 0 without tendon
MF_TACT = 4  # activation time constant, rising (s)
MF_TDEACT = 5  # activation time constant, falling (s)
MF_LMAX = 6  # Lmax / L0 for PE1
MF_BETA = 7
MF_OMEGA = 8
MF_RHO = 9
MF_VMAX = 10
MF_CV0 = 11
MF_CV1 = 12
MF_AV0 = 13
MF_AV1 = 14
MF_AV2 = 15
MF_BV = 16
MF_C1 = 17
MF_K1 = 18
MF_LR1 = 19
MF_ETA = 20
MF_C2 = 21
MF_K2 = 22
MF_LR2 = 23
MF_CT = 24
MF_KT = 25
MF_LRT = 26
MF_ACT0 = 27  # initial activation (used by bind to fill BS)
MF = 28

# span int table, stride SI
SI_TYPE = 0  # 0: constant arm, 1: triangle (attachment geometry)
SI_DOF = 1  # dof index in q / tau
SI_MUSCLE = 2
SI = 3

# span float table, stride SF
SF_R = 0  # constant arm r (m), signed: r = -dL/dtheta
SF_THREF = 1  # reference angle (rad)
SF_A = 2  # triangle: distance joint-origin (m)
SF_B = 3  # triangle: distance joint-insertion (m)
SF_GREF = 4  # triangle: angle at the joint at the reference posture (rad)
SF_SIGN = 5  # triangle: +1 if the muscle shortens as theta grows
SF = 6

# signal table, stride KI
KI_SLOT = 0  # signal index k (sig[2k], sig[2k+1])
KI_QTY = 1  # 0 length, 1 velocity, 2 force, 3 contact, 4 grf, 5 trunk
KI_SUBJ = 2  # muscle index or foot index
KI = 3
Q_LENGTH, Q_VELOCITY, Q_FORCE, Q_CONTACT, Q_GRF, Q_TRUNK = 0, 1, 2, 3, 4, 5
# Q_TRUNK subjects (npgdsl.lang.trunksig.TRUNK_CODES): 0 roll, 1 pitch, 2 roll rate, 3 pitch rate,
# 4 lateral velocity, 5 vertical velocity, 6 forward velocity; + 8 (TRUNK_FREE) on a free root (q[0:3] the rotation
# vector, dq[0:3] the body-frame angular velocity, dq[3:6] the origin's velocity in the world
# frame), else the support root (q[1] the pitch joint, roll locked at 0, no lateral motion)
Q_CUT = -1  # a signal cut by a scenario event (npgdsl/events.py): value and rate 0

# soft-limit table: LI (dof), LF (lower onset, upper onset, k, w, max torque)
LI = 1
LF_LO, LF_HI, LF_K, LF_W, LF_TMAX = 0, 1, 2, 3, 4
LF = 5

# generalised forces: GI (dof), GF (value)
GI = 1
GF = 1

# muscle state, stride MS
MS_ACT = 0  # activation
MS_X = 1  # normalised fibre length
MS_V = 2  # normalised fibre velocity (L0/s)
MS_F = 3  # last applied MTU force (N)
MS_FPREV = 4  # the force before that (N)
MS_LMTU = 5  # MTU length (m), from geometry
MS_VMTU = 6  # MTU speed (m/s), from geometry
MS_DT = 7  # dt of the last actuate (s); 0 before the first
MS_XPREV = 8  # fibre length at the previous step (tendon muscles)
MS_VPREV = 9  # the fibre velocity before the last update (for the velocity rate)
MS_EDT = 10  # activation factors exp(-dt/tau) below, cached for this dt ...
MS_ETA = 11  # ... and this rising ...
MS_ETD = 12  # ... and falling time constant
MS_EUP = 13  # exp(-dt / MF_TACT)
MS_EDOWN = 14  # exp(-dt / MF_TDEACT)
MS = 15


# --------------------------------------------------------------------------
# Muscle curves (compiled). p is the muscle float row.
# --------------------------------------------------------------------------


@njit(cache=True, inline="always")
def _fl(x, beta, omega, rho):
    if x <= 0.0:
        return 0.0
    return math.exp(-(abs((x**beta - 1.0) / omega) ** rho))


@njit(cache=True, inline="always")
def _fv(x, v, vmax, cv0, cv1, av0, av1, av2, bv):
    if v <= 0.0:  # shortening
        if v <= vmax:
            return 0.0
        den = vmax + (cv0 + cv1 * x) * v
        if den >= 0.0:  # past the pole of the fast-twitch branch at short lengths
            return 0.0
        f = (vmax - v) / den
        if f < 0.0:
            return 0.0
        if f > 1.0:
            return 1.0
        return f
    # lengthening
    return (bv - (av0 + av1 * x + av2 * x * x) * v) / (bv + v)


@njit(cache=True, inline="always")
def _pe1(x, v, lmax, c1, k1, lr1, eta):
    z = (x / lmax - lr1) / k1
    if z > 30.0:
        sp = z
    else:
        sp = math.log(math.exp(z) + 1.0)
    return c1 * k1 * sp + eta * v


@njit(cache=True, inline="always")
def _pe2(x, c2, k2, lr2):
    z = k2 * (x - lr2)
    if z < 0.0 and c2 < 0.0:  # exp(z) <= 1, so f >= 0 below: no exp needed for the answer 0
        return 0.0
    f = c2 * (math.exp(z) - 1.0)
    if f > 0.0:
        return 0.0
    return f


@njit(cache=True, inline="always")
def _se(xt, ct, kt, lrt):
    z = (xt - lrt) / kt
    if z > 30.0:
        return ct * kt * z
    return ct * kt * math.log(math.exp(z) + 1.0)


@njit(cache=True, inline="always")
def _fibre_force(a, x, v, B, o):
    """Normalised fibre force (active + passive), F / F0."""
    fl = _fl(x, B[o + MF_BETA], B[o + MF_OMEGA], B[o + MF_RHO])
    fv = _fv(x, v, B[o + MF_VMAX], B[o + MF_CV0], B[o + MF_CV1], B[o + MF_AV0],
             B[o + MF_AV1], B[o + MF_AV2], B[o + MF_BV])
    act = a * (fl * fv + _pe2(x, B[o + MF_C2], B[o + MF_K2], B[o + MF_LR2]))
    if act < 0.0:
        act = 0.0
    return act + _pe1(x, v, B[o + MF_LMAX], B[o + MF_C1], B[o + MF_K1], B[o + MF_LR1],
                      B[o + MF_ETA])


@njit(cache=True, inline="always")
def _tendon_force(x, lm, B, o):
    """Normalised tendon force F_SE / F0 of a tendon muscle whose fibre has the normalised length
    x in an MTU of length lm (m): the tendon is stretched to (lm - x L0) / LT0."""
    return _se((lm - x * B[o + MF_L0]) / B[o + MF_LT0], B[o + MF_CT], B[o + MF_KT], B[o + MF_LRT])


@njit(cache=True, inline="always")
def _tendon_fibre(a, lm, lo, hi, n, moving, xold, dt, B, o):
    """The normalised fibre length x of a tendon muscle at which fibre and tendon force balance,
    F_fibre(a, x, v) = F_SE(x), by n halvings of [lo, hi] (their difference increases with x);
    the fibre velocity v is (x - xold) / dt (backward Euler) if ``moving``, else 0 (isometric)."""
    for _ in range(n):
        x = 0.5 * (lo + hi)
        v = (x - xold) / (dt * 1.0) if moving else 0.0
        if _fibre_force(a, x, v, B, o) - _tendon_force(x, lm, B, o) > 0.0:
            hi = x
        else:
            lo = x
    return 0.5 * (lo + hi)


# --------------------------------------------------------------------------
# The two ABI entry points.
# --------------------------------------------------------------------------



@njit(cache=True, inline="always")
def _put(sig, k, value, rate):
    """Bound signal k: its value at sig[2k], its rate at sig[2k + 1]."""
    sig[2 * k] = value
    sig[2 * k + 1] = rate


@njit(cache=True, inline="always")
def _value_and_rate(sig, k, BS, o, cur, prev):
    """Signal k's value (muscle state slot ``cur``) and its rate (against slot ``prev`` over
    the muscle's last step; 0 before the first step)."""
    dt = BS[o + MS_DT]
    _put(sig, k, BS[o + cur], (BS[o + cur] - BS[o + prev]) / dt if dt > 0.0 else 0.0)


@njit(cache=True, inline="always")
def _limit_torque(past, k, w, tmax):
    """The size of a soft limit's restoring torque ``past`` (rad) beyond its onset:
    k (exp(past / w) - 1), the exponent capped at 50, the torque at tmax."""
    t = k * (math.exp(min(past / w, 50.0)) - 1.0)
    if t > tmax:
        t = tmax
    return t


@njit(cache=True, _nrt=False)
def body_sense(q, dq, contact, grf, B, BI, BS, sig):
    nm = BI[H_NM]
    ns = BI[H_NS]
    omi = BI[H_OMI]
    osi = BI[H_OSI]
    omf = BI[H_OMF]
    osf = BI[H_OSF]
    oms = BI[H_OMS]
    oss = BI[H_OSS]
    ojs = BI[H_OJS]
    # MTU length and speed: reference length plus the sum of the span contributions.
    for m in range(nm):
        BS[oms + m * MS + MS_LMTU] = B[omf + m * MF + MF_LREF]
        BS[oms + m * MS + MS_VMTU] = 0.0
    for s in range(ns):
        si = osi + s * SI
        sf = osf + s * SF
        d = BI[si + SI_DOF]
        m = BI[si + SI_MUSCLE]
        th = q[d]
        if BI[si + SI_TYPE] == 0:
            r = B[sf + SF_R]
            dl = -r * (th - B[sf + SF_THREF])
        else:
            a = B[sf + SF_A]
            b = B[sf + SF_B]
            sg = B[sf + SF_SIGN]
            g = B[sf + SF_GREF] - sg * (th - B[sf + SF_THREF])
            g0 = B[sf + SF_GREF]
            ell = math.sqrt(a * a + b * b - 2.0 * a * b * math.cos(g))
            ell0 = math.sqrt(a * a + b * b - 2.0 * a * b * math.cos(g0))
            dl = ell - ell0
            r = sg * a * b * math.sin(g) / ell
        BS[oss + s] = r
        BS[oms + m * MS + MS_LMTU] += dl
        BS[oms + m * MS + MS_VMTU] -= r * dq[d]
    # Fibre length and speed of rigid-tendon muscles follow the geometry directly.
    for m in range(nm):
        o = oms + m * MS
        if BI[omi + m * MI + MI_TENDON] == 0:
            l0 = B[omf + m * MF + MF_L0]
            BS[o + MS_VPREV] = BS[o + MS_V]
            BS[o + MS_X] = BS[o + MS_LMTU] / l0
            BS[o + MS_V] = BS[o + MS_VMTU] / l0
    # Soft joint limits: exponential restoring torques, kept for body_actuate.
    nd = BI[H_ND]
    for d in range(nd):
        BS[ojs + d] = 0.0
    nl = BI[H_NL]
    oli = BI[H_OLI]
    olf = BI[H_OLF]
    for i in range(nl):
        d = BI[oli + i * LI]
        f = olf + i * LF
        th = q[d]
        k = B[f + LF_K]
        w = B[f + LF_W]
        tmax = B[f + LF_TMAX]
        t = 0.0
        if th < B[f + LF_LO]:
            t = _limit_torque(B[f + LF_LO] - th, k, w, tmax)
        elif th > B[f + LF_HI]:
            t = -_limit_torque(th - B[f + LF_HI], k, w, tmax)
        BS[ojs + d] = t
    # Bound signals.
    nk = BI[H_NK]
    oki = BI[H_OKI]
    for i in range(nk):
        ki = oki + i * KI
        k = BI[ki + KI_SLOT]
        qty = BI[ki + KI_QTY]
        j = BI[ki + KI_SUBJ]
        if qty == Q_LENGTH:
            _put(sig, k, BS[oms + j * MS + MS_X], BS[oms + j * MS + MS_V])
        elif qty == Q_VELOCITY:
            _value_and_rate(sig, k, BS, oms + j * MS, MS_V, MS_VPREV)
        elif qty == Q_FORCE:
            _value_and_rate(sig, k, BS, oms + j * MS, MS_F, MS_FPREV)
        elif qty == Q_CONTACT:
            _put(sig, k, 1.0 if contact[j] != 0 else 0.0, 0.0)
        elif qty == Q_CUT:
            _put(sig, k, 0.0, 0.0)
        elif qty == Q_GRF:
            _put(sig, k, grf[j], 0.0)
        else:  # Q_TRUNK: an angle and its rate, a rate alone (subject 2, 3), a velocity (4 lateral, 5 vertical, 6 forward)
            u = j % 8
            if u >= 4:
                if j >= 8:
                    _put(sig, k, trunk_velocity(q, dq, u), 0.0)
                else:  # the support: no lateral or vertical motion; forward, the support's slider (dq[0])
                    _put(sig, k, dq[0] if u == 6 else 0.0, 0.0)
            else:
                v, r = trunk_angles(q, dq, j)
                if u >= 2:
                    _put(sig, k, r, 0.0)
                else:
                    _put(sig, k, v, r)


@njit(cache=True, inline="always")
def trunk_velocity(q, dq, u):
    """A FreeJoint trunk's velocity (DART's dq[3:6]: its origin's velocity in the world frame):
    u == 5 the vertical (world z, + up); u == 4 the lateral, across the heading (the world
    velocity along the horizontal left axis of the trunk's yaw, + = to the left); u == 6 the
    forward, along the heading (the horizontal forward axis of its yaw)."""
    if u == 5:
        return dq[5]
    wx, wy, wz = q[0], q[1], q[2]
    th = math.sqrt(wx * wx + wy * wy + wz * wz)
    level = dq[3] if u == 6 else dq[4]  # the world axis itself, for a trunk with no (or a vertical) heading
    if th < 1e-12:
        return level
    kx, ky, kz = wx / th, wy / th, wz / th
    c, s = math.cos(th), math.sin(th)
    r00, r10 = c + kx * kx * (1.0 - c), ky * kx * (1.0 - c) + kz * s  # the forward axis in the world
    n = math.sqrt(r00 * r00 + r10 * r10)
    if n <= 0.0:
        return level
    if u == 6:
        return (r00 * dq[3] + r10 * dq[4]) / n
    return (-r10 * dq[3] + r00 * dq[4]) / n


@njit(cache=True, inline="always")
def trunk_angles(q, dq, j):
    """The trunk's roll (j % 2 == 0) or pitch (j % 2 == 1) and its time derivative, from the
    root's positions and velocities: j >= 8 a FreeJoint (rotation vector, body-frame angular
    velocity), else the support's pitch joint q[1] (roll locked). roll = atan2(R21, R22) and
    pitch = atan2(-R20, hypot(R21, R22)) (R = Rz(yaw) Ry(pitch) Rx(roll): independent of the
    heading), as the trace's trunk.roll and trunk.pitch (sim._trace);
    dR/dt = R [w]x."""
    if j < 8:
        if j % 2 == 1:
            return q[1], dq[1]
        return 0.0, 0.0
    wx, wy, wz = q[0], q[1], q[2]
    th = math.sqrt(wx * wx + wy * wy + wz * wz)
    if th < 1e-12:
        r20, r21, r22 = 0.0, 0.0, 1.0
    else:
        kx, ky, kz = wx / th, wy / th, wz / th
        c, s = math.cos(th), math.sin(th)
        v = 1.0 - c
        r20, r21, r22 = kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v
    ox, oy, oz = dq[0], dq[1], dq[2]
    if j % 2 == 0:
        d21 = -r20 * oz + r22 * ox
        d22 = r20 * oy - r21 * ox
        n = r21 * r21 + r22 * r22
        return math.atan2(r21, r22), ((r22 * d21 - r21 * d22) / n if n > 0.0 else 0.0)
    # pitch = asin(-R20), whatever the heading: d pitch/dt = -dR20/dt / cos(pitch)
    d20 = r21 * oz - r22 * oy
    c = math.sqrt(r21 * r21 + r22 * r22)
    return math.atan2(-r20, c), (-d20 / c if c > 0.0 else 0.0)


@njit(cache=True, _nrt=False)
def body_actuate(X, B, BI, BS, tau, dt):
    nm = BI[H_NM]
    ns = BI[H_NS]
    nd = BI[H_ND]
    omi = BI[H_OMI]
    osi = BI[H_OSI]
    omf = BI[H_OMF]
    oms = BI[H_OMS]
    oss = BI[H_OSS]
    ojs = BI[H_OJS]
    for d in range(nd):
        tau[d] = BS[ojs + d]
    ng = BI[H_NG]
    ogi = BI[H_OGI]
    ogf = BI[H_OGF]
    for i in range(ng):
        tau[BI[ogi + i * GI]] += B[ogf + i * GF]
    for m in range(nm):
        mi = omi + m * MI
        o = omf + m * MF
        s = oms + m * MS
        # activation: first order, separate rising and falling time constants
        xi = BI[mi + MI_XIDX]
        u = 0.0
        if xi >= 0:
            u = X[xi]
            if u < 0.0:
                u = 0.0
            elif u > 1.0:
                u = 1.0
        a = BS[s + MS_ACT]
        ta = B[o + MF_TACT]
        td = B[o + MF_TDEACT]
        if BS[s + MS_EDT] != dt or BS[s + MS_ETA] != ta or BS[s + MS_ETD] != td:
            BS[s + MS_EDT] = dt
            BS[s + MS_ETA] = ta
            BS[s + MS_ETD] = td
            BS[s + MS_EUP] = math.exp(-dt / ta)
            BS[s + MS_EDOWN] = math.exp(-dt / td)
        a = u + (a - u) * (BS[s + MS_EUP] if u > a else BS[s + MS_EDOWN])
        BS[s + MS_ACT] = a
        f0 = B[o + MF_FMAX]
        l0 = B[o + MF_L0]
        if BI[mi + MI_TENDON] == 0:
            f = f0 * _fibre_force(a, BS[s + MS_X], BS[s + MS_V], B, o)
        else:
            # Backward Euler on the fibre length x: F_fibre(a, x, (x - x_old)/dt) = F_SE(x).
            lm = BS[s + MS_LMTU]
            xold = BS[s + MS_X]
            hi_ = lm / l0
            if hi_ <= 0.05:
                hi_ = 0.05 + 1e-6
            x = _tendon_fibre(a, lm, 0.05, hi_, 40, True, xold, dt, B, o)
            BS[s + MS_VPREV] = BS[s + MS_V]
            BS[s + MS_XPREV] = xold
            BS[s + MS_X] = x
            BS[s + MS_V] = (x - xold) / dt
            f = f0 * _tendon_force(x, lm, B, o)
        BS[s + MS_FPREV] = BS[s + MS_F]
        BS[s + MS_F] = f
        BS[s + MS_DT] = dt
    for sp in range(ns):
        si = osi + sp * SI
        m = BI[si + SI_MUSCLE]
        tau[BI[si + SI_DOF]] += BS[oms + m * MS + MS_F] * BS[oss + sp]


# --------------------------------------------------------------------------
# Pure-numpy references (written from the equations, not from the code above).
# --------------------------------------------------------------------------

SLOW = dict(beta=2.30, omega=1.12, rho=1.62, vmax=-7.88, cv0=5.88, cv1=0.0, av0=-4.70,
            av1=8.41, av2=-5.34, bv=0.35)
FAST = dict(beta=1.55, omega=0.75, rho=2.12, vmax=-9.15, cv0=-5.70, cv1=9.18, av0=-1.53,
            av1=0.0, av2=0.0, bv=0.69)
PASSIVE = dict(c1=23.0, k1=0.046, lr1=1.17, eta=0.01, c2=-0.02, k2=-21.0, lr2=0.70)
TENDON = dict(ct=27.8, kt=0.0047, lrt=0.964)


def fl_ref(x, beta, omega, rho):
    x = np.asarray(x, float)
    return np.exp(-np.abs((np.power(x, beta) - 1.0) / omega) ** rho)


def fv_ref(x, v, vmax, cv0, cv1, av0, av1, av2, bv, **_ignored):
    """Brown et al. FV; shortening branch clipped to [0, 1] (docs/body.md)."""
    x = np.asarray(x, float)
    v = np.asarray(v, float)
    x, v = np.broadcast_arrays(x, v)
    out = np.empty(x.shape)
    sh = v <= 0
    with np.errstate(divide="ignore", invalid="ignore"):
        den = vmax + (cv0 + cv1 * x) * v
        fsh = np.where((v > vmax) & (den < 0), (vmax - v) / den, 0.0)
        out[sh] = np.clip(fsh, 0.0, 1.0)[sh]
        fl = (bv - (av0 + av1 * x + av2 * x * x) * v) / (bv + v)
    out[~sh] = fl[~sh]
    return out


def pe1_ref(x, v, lmax, c1, k1, lr1, eta):
    x = np.asarray(x, float)
    return c1 * k1 * np.logaddexp(0.0, (x / lmax - lr1) / k1) + eta * np.asarray(v, float)


def pe2_ref(x, c2, k2, lr2):
    x = np.asarray(x, float)
    return np.minimum(c2 * (np.exp(k2 * (x - lr2)) - 1.0), 0.0)


def se_ref(xt, ct, kt, lrt):
    return ct * kt * np.logaddexp(0.0, (np.asarray(xt, float) - lrt) / kt)


def force_ref(a, x, v, fmax, lmax, fibre, passive=PASSIVE):
    """Rigid-tendon MTU force (N) from the references: F0*(max(0, a(FL FV + PE2)) + PE1)."""
    act = a * (fl_ref(x, fibre["beta"], fibre["omega"], fibre["rho"]) * fv_ref(x, v, **fibre)
               + pe2_ref(x, passive["c2"], passive["k2"], passive["lr2"]))
    return fmax * (np.maximum(act, 0.0) + pe1_ref(x, v, lmax, passive["c1"], passive["k1"],
                                                  passive["lr1"], passive["eta"]))


@njit(cache=True)
def body_init_fibres(B, BI, BS):
    """Set each tendon muscle's fibre length to isometric equilibrium at its current
    activation and MTU length (call after one ``body_sense``); rigid muscles untouched."""
    nm = BI[H_NM]
    omi = BI[H_OMI]
    omf = BI[H_OMF]
    oms = BI[H_OMS]
    for m in range(nm):
        if BI[omi + m * MI + MI_TENDON] == 0:
            continue
        o = omf + m * MF
        s = oms + m * MS
        lm = BS[s + MS_LMTU]
        x = _tendon_fibre(BS[s + MS_ACT], lm, 0.05, max(lm / B[o + MF_L0], 0.05 + 1e-6), 50, False, 0.0, 0.0, B, o)
        BS[s + MS_X] = x
        BS[s + MS_XPREV] = x
        BS[s + MS_V] = 0.0
        BS[s + MS_VPREV] = 0.0
        BS[s + MS_F] = B[o + MF_FMAX] * _tendon_force(x, lm, B, o)
        BS[s + MS_FPREV] = BS[s + MS_F]
