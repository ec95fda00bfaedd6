"""The compiled half of the coupling loop: one call per physics step.

Every physics step crosses from Python into compiled code once (the Python loop), or many
steps run in one compiled call (``native_steps``, npgdsl/body/native.py):

    status = loop_step(i, flags, q, dq, imp, F, FI, R, RX)

``flags`` has bit k set when foot k touches the ground (DART's ``inCollision``), bit 41
(``CONTACT_FROM_GEOMETRY``) when the flags are to be computed from the feet's spheres'
geometry instead (:func:`foot_contacts`: chains of revolute joints about any axis, in joint
frames with any fixed rotation, feet of up to MAXS spheres; :func:`foot_tables`), and bit 40
(``GRF_FROM_IMPULSES``) when ``imp`` holds the feet's constraint impulses of the last step (6
per foot, in the foot's frame), from which
:func:`grf_from_impulses` computes each foot's vertical contact force (otherwise ``grf`` stays
as Python wrote it from DART's contact list); ``q`` and ``dq`` are the step's state; every
other array of the run (contact flags, foot forces, the controller's X, P, D, signals, the
body's B and BS, the torques, the hard-limit table, scratch) is a slice of one float64
buffer ``F``, and every int array (the controller's I, the body's BI, limit dofs and flags,
recorded neuron indices) a slice of one int64 buffer ``FI`` whose header holds the offset
and length of each part (:class:`Buffers`). A Numba call costs about 0.1 µs per array
argument to unbox, so packing turns the ~35 array arguments of the two calls per step that
this replaced into seven.

``loop_step`` and ``native_steps`` are generated into each kernel module, and written only
there (``codegen/kernel.py.tmpl``): :func:`sense` -> body_sense -> the controller ->
body_actuate -> :func:`post`. The open loop (no controller, ``X`` are the excitations; tests,
benchmarks, tonic standing) runs the same template rendered without the controller's call
(``codegen.open_loop_source``, loaded by ``sim.open_loop_kernel``). This module holds the
parts they call.

``post`` checks the state (non-finite q, dq, signal or torque; a leg joint faster than the
divergence bound), writes a trace row every ``stride`` steps (``R``: time, q, dq, contact, grf,
and per muscle activation, force, length, velocity; ``RX``: the recorded entries of ``X``) and
says when a DART hard limit must be armed or disarmed. Return value: -1 go on; -2 go on, but
re-arm the limits whose ``want`` differs from ``armed``; k >= 0 the index of the first bad
value: [0, nd) q, [nd, 2nd) dq, [2nd, 2nd + nsig) signal, then [.., + nd) torque.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from . import muscles as MK
from . import native as NT

# Parts of F (float64) and FI (int64), in order; FI[2k], FI[2k + 1] = offset, length of part k.
F_PARTS = ("contact", "grf", "X", "P", "D", "sig", "B", "BS", "tau", "lim_lo", "lim_hi", "fscal", "qprev", "kin",
           "scr")
I_PARTS = ("I", "BI", "lim_dof", "armed", "want", "rx_idx", "iscal", "kini")
HEADER = 2 * (len(F_PARTS) + len(I_PARTS))
# fscal: dt, divergence bound (rad/s), arming margin (rad); iscal: stride, first leg dof
S_DT, S_BOUND, S_MARGIN = 0, 1, 2
S_STRIDE, S_LEGDOF0 = 0, 1
# bits of the step's flags: imp holds the feet's constraint impulses of the last step; the
# contact flags are to be computed from the geometry (foot_contacts) instead of the mask
GRF_FROM_IMPULSES = 1 << 40
CONTACT_FROM_GEOMETRY = 1 << 41
# Foot chains (foot_tables). kin: a header of G_N floats (root kind 0 support / 1 free,
# support height, the support pivot in the trunk frame x y z, the ground box's centre x y z and
# half sizes x y z), then per foot KF_N floats: MAXS spheres (centre in the foot's frame x y z,
# radius), then per joint JN floats (the offset in the parent's frame x y z, the fixed rotation
# from the parent's frame to the joint's, row-major 3 x 3, the unit axis x y z). kini per foot
# KI_N ints: the number of joints and of spheres, then per joint its dof and its kind (J_PLANAR:
# no fixed rotation and the axis the parent's +-y, the sign in the axis; J_GENERAL: any).
MAXJ = 6
MAXS = 4
G_N = 11
JN = 15
KF_N = 4 * MAXS + JN * MAXJ
KI_N = 2 + 2 * MAXJ
J_PLANAR, J_GENERAL = 0, 1
# scr: scratch of the contact and foot-force maths (no allocation per step): the trunk's
# rotation, the chain's rotation, two products and the foot's rotation (3 x 3 each, row-major)
SCR_R, SCR_B, SCR_T, SCR_U = 0, 9, 18, 27
SCR_N = 45


def foot_tables(bw):
    """The foot-chain tables (kin, kini) of a built world (``BodyWorld``), and None; or None and
    the reason the compiled contact geometry cannot stand in for DART's contact list: then the
    contact flags cannot come from the feet's geometry (:func:`foot_contacts`) nor the foot
    forces from the feet's impulses (:func:`grf_from_impulses`), and the Python loop walks
    DART's contact list. Every number is read back from DART's own objects (joint axes and
    frames, shape offsets and radii), so the tables describe the world that runs."""
    import dartpy as dart

    skel = bw.skel
    nfeet = len(bw.feet)
    kin = np.zeros(G_N + nfeet * KF_N)
    kini = np.zeros(nfeet * KI_N, dtype=np.int64)
    P = bw.scenario.params
    g = bw.scenario.body.ground
    kin[0] = 0.0 if bw.root == "support" else 1.0
    kin[1] = P.get("support_height", 0.0) if bw.root == "support" else 0.0
    kin[2:5] = bw.pivot
    kin[5:8] = (0.0, 0.0, -g.size[2] / 2.0)  # world.py: the ground box's top at z = 0
    kin[8:11] = (g.size[0] / 2.0, g.size[1] / 2.0, g.size[2] / 2.0)
    foot_bodies = {bn.getName() for _, bn in bw.feet}
    for b in range(skel.getNumBodyNodes()):
        bn = skel.getBodyNode(b)
        if bn.getName() not in foot_bodies and any(bn.getShapeNode(i).hasCollisionAspect()
                                                   for i in range(bn.getNumShapeNodes())):
            return None, f"body {bn.getName()!r} collides, and only the feet's spheres are known"
    eye = np.eye(3)
    for k, (fs, bn) in enumerate(bw.feet):
        where = f"foot {fs.leg}"
        leg = bw.scenario.body.legs[fs.leg]
        by_child = {j.child: j for j in leg.joints}
        chain, seg = [], fs.segment
        while seg in by_child:
            chain.append(by_child[seg])
            seg = by_child[seg].parent
        chain.reverse()
        if seg != "trunk" or not 0 < len(chain) <= MAXJ:
            return None, f"{where}: not a chain of 1 to {MAXJ} joints from the trunk"
        bf, bi = G_N + k * KF_N, k * KI_N
        spheres = [bn.getShapeNode(i) for i in range(bn.getNumShapeNodes())
                   if bn.getShapeNode(i).hasCollisionAspect()]
        if not 0 < len(spheres) <= MAXS or any(not isinstance(s.getShape(), dart.dynamics.SphereShape)
                                               for s in spheres):
            return None, f"{where}: its colliding shapes are not 1 to {MAXS} spheres"
        kini[bi], kini[bi + 1] = len(chain), len(spheres)
        for m, sn in enumerate(spheres):
            kin[bf + 4 * m:bf + 4 * m + 3] = np.asarray(sn.getRelativeTranslation(), float)
            kin[bf + 4 * m + 3] = sn.getShape().getRadius()
        for n, j in enumerate(chain):
            J = skel.getJoint(j.name)
            if J.getType() != "RevoluteJoint" or not np.array_equal(
                    np.asarray(J.getTransformFromChildBodyNode().matrix()), np.eye(4)):
                return None, f"{where}: joint {j.name} is not a revolute joint at its child's origin"
            T = np.asarray(J.getTransformFromParentBodyNode().matrix(), float)
            ax = np.asarray(J.getAxis(), float)
            o = bf + 4 * MAXS + JN * n
            kin[o:o + 3] = T[:3, 3]
            kin[o + 3:o + 12] = T[:3, :3].ravel()
            kin[o + 12:o + 15] = ax
            planar = np.array_equal(T[:3, :3], eye) and ax[0] == 0.0 and ax[2] == 0.0 and abs(ax[1]) == 1.0
            kini[bi + 2 + 2 * n] = bw.dof[j.name]
            kini[bi + 3 + 2 * n] = J_PLANAR if planar else J_GENERAL
    return (kin, kini), None


class Buffers:
    """Packs named arrays into ``F`` and ``FI``; ``view(name)`` is the live slice.

    The caller's arrays are copied in; :meth:`copy_back` copies the state parts (X, sig, BS,
    tau, contact, grf) back into them, so a caller sees the same arrays updated as if they had
    been passed one by one."""

    def __init__(self, **parts):
        self._orig = parts
        fsize = sum(len(parts[k]) for k in F_PARTS)
        isize = HEADER + sum(len(parts[k]) for k in I_PARTS)
        self.F = np.zeros(max(fsize, 1), dtype=np.float64)
        self.FI = np.zeros(isize, dtype=np.int64)
        self._views = {}
        off = 0
        for k, name in enumerate(F_PARTS):
            a = np.asarray(parts[name], dtype=np.float64).ravel()
            self.FI[2 * k], self.FI[2 * k + 1] = off, len(a)
            self.F[off:off + len(a)] = a
            self._views[name] = self.F[off:off + len(a)]
            off += len(a)
        off = HEADER
        for k, name in enumerate(I_PARTS, start=len(F_PARTS)):
            a = np.asarray(parts[name], dtype=np.int64).ravel()
            self.FI[2 * k], self.FI[2 * k + 1] = off, len(a)
            self.FI[off:off + len(a)] = a
            self._views[name] = self.FI[off:off + len(a)]
            off += len(a)

    def view(self, name: str) -> np.ndarray:
        return self._views[name]

    def copy_back(self, names=("X", "sig", "BS", "tau", "contact", "grf")) -> None:
        for n in names:
            dst = self._orig[n]
            if isinstance(dst, np.ndarray) and dst.size == self._views[n].size and dst.flags.writeable:
                dst.ravel()[:] = self._views[n]


@njit(cache=True, inline="always")
def fviews(F, FI):
    """The F parts, in F_PARTS order, as views."""
    return (F[FI[0]:FI[0] + FI[1]], F[FI[2]:FI[2] + FI[3]], F[FI[4]:FI[4] + FI[5]],
            F[FI[6]:FI[6] + FI[7]], F[FI[8]:FI[8] + FI[9]], F[FI[10]:FI[10] + FI[11]],
            F[FI[12]:FI[12] + FI[13]], F[FI[14]:FI[14] + FI[15]], F[FI[16]:FI[16] + FI[17]],
            F[FI[18]:FI[18] + FI[19]], F[FI[20]:FI[20] + FI[21]], F[FI[22]:FI[22] + FI[23]],
            F[FI[24]:FI[24] + FI[25]], F[FI[26]:FI[26] + FI[27]], F[FI[28]:FI[28] + FI[29]])


@njit(cache=True, inline="always")
def iviews(FI):
    """The FI parts, in I_PARTS order, as views."""
    return (FI[FI[30]:FI[30] + FI[31]], FI[FI[32]:FI[32] + FI[33]], FI[FI[34]:FI[34] + FI[35]],
            FI[FI[36]:FI[36] + FI[37]], FI[FI[38]:FI[38] + FI[39]], FI[FI[40]:FI[40] + FI[41]],
            FI[FI[42]:FI[42] + FI[43]], FI[FI[44]:FI[44] + FI[45]])


@njit(cache=True, inline="always")
def set_contacts(flags, contact):
    """The contact flags (0.0 or 1.0) from the bit mask."""
    for k in range(contact.shape[0]):
        contact[k] = 1.0 if (flags >> k) & 1 else 0.0


@njit(cache=True, inline="always")
def _mul(A, B, C):
    """C = A B (3 x 3, row-major; C is neither A nor B)."""
    for r in range(3):
        for c in range(3):
            C[3 * r + c] = A[3 * r] * B[c] + A[3 * r + 1] * B[3 + c] + A[3 * r + 2] * B[6 + c]


@njit(cache=True, inline="always")
def _mul_ry(B, phi, C):
    """C = B R_y(phi) (R_y(phi): the rotation by phi about y)."""
    c, s = math.cos(phi), math.sin(phi)
    for r in range(3):
        b0, b1, b2 = B[3 * r], B[3 * r + 1], B[3 * r + 2]
        C[3 * r] = b0 * c + b1 * 0.0 + b2 * -s
        C[3 * r + 1] = b0 * 0.0 + b1 * 1.0 + b2 * 0.0
        C[3 * r + 2] = b0 * s + b1 * 0.0 + b2 * c


@njit(cache=True, inline="always")
def _rot_axis(ax, ay, az, th, C):
    """C = the rotation by th about the unit axis (ax, ay, az) (Rodrigues)."""
    c, s = math.cos(th), math.sin(th)
    v = 1.0 - c
    C[0], C[1], C[2] = c + ax * ax * v, ax * ay * v - az * s, ax * az * v + ay * s
    C[3], C[4], C[5] = ay * ax * v + az * s, c + ay * ay * v, ay * az * v - ax * s
    C[6], C[7], C[8] = az * ax * v - ay * s, az * ay * v + ax * s, c + az * az * v


@njit(cache=True, inline="always")
def _foot_frame(q, kin, kini, k, M, B, T, U):
    """Foot k's frame at positions q, in the trunk's frame: its rotation (into M) and its
    origin (returned as x, y, z). The chain's rotation is kept as B R_y(phi): a planar joint
    (about its parent's y, no fixed rotation) only adds its angle to phi, and B changes at a
    general joint only (B <- B R_y(phi) F Rot(axis, angle), phi <- 0; F the joint frame's fixed
    rotation, e.g. a girdle's pitch). A chain of planar joints keeps B the identity, whose
    products are exact: its numbers are those of the sums of angles, bit for bit."""
    bi = k * KI_N
    bf = G_N + k * KF_N + 4 * MAXS
    for m in range(9):
        B[m] = 0.0
    B[0] = B[4] = B[8] = 1.0
    x = 0.0
    y = 0.0
    z = 0.0
    phi = 0.0
    for j in range(kini[bi]):
        o = bf + JN * j
        jx, jy, jz = kin[o], kin[o + 1], kin[o + 2]
        c, s = math.cos(phi), math.sin(phi)
        vx = c * jx + s * jz  # R_y(phi) offset, then B
        vz = -s * jx + c * jz
        x += B[0] * vx + B[1] * jy + B[2] * vz
        y += B[3] * vx + B[4] * jy + B[5] * vz
        z += B[6] * vx + B[7] * jy + B[8] * vz
        th = q[kini[bi + 2 + 2 * j]]
        if kini[bi + 3 + 2 * j] == J_PLANAR:
            phi += kin[o + 13] * th
        else:
            _mul_ry(B, phi, M)  # M = B R_y(phi)
            _rot_axis(kin[o + 12], kin[o + 13], kin[o + 14], th, T)
            _mul(kin[o + 3:o + 12], T, U)  # U = F Rot(axis, angle)
            _mul(M, U, B)
            phi = 0.0
    _mul_ry(B, phi, M)
    return x, y, z


@njit(cache=True, inline="always")
def _clamp(v, h):
    """v clamped into [-h, h], and whether it was inside."""
    if v < -h:
        return -h, False
    if v > h:
        return h, False
    return v, True


@njit(cache=True, inline="always")
def _trunk_pose(qp, kin, R):
    """The trunk's rotation (row-major 3 x 3, into R) and origin (returned) at positions qp:
    support root (a slider at (x, 0, h), pitch about y at the pivot) or free (rotation
    vector, translation)."""
    if kin[0] == 0.0:  # support: slider at (x, 0, h), pitch about y at the pivot
        th = qp[1]
        c, s = math.cos(th), math.sin(th)
        R[0], R[1], R[2] = c, 0.0, s
        R[3], R[4], R[5] = 0.0, 1.0, 0.0
        R[6], R[7], R[8] = -s, 0.0, c
        px, py, pz = -kin[2], -kin[3], -kin[4]
        ox = qp[0] + R[0] * px + R[1] * py + R[2] * pz
        oy = R[3] * px + R[4] * py + R[5] * pz
        oz = kin[1] + R[6] * px + R[7] * py + R[8] * pz
    else:  # free: q = rotation vector, translation
        wx, wy, wz = qp[0], qp[1], qp[2]
        th = math.sqrt(wx * wx + wy * wy + wz * wz)
        if th < 1e-12:
            for m in range(9):
                R[m] = 0.0
            R[0] = R[4] = R[8] = 1.0
        else:
            kx, ky, kz = wx / th, wy / th, wz / th
            c, s = math.cos(th), math.sin(th)
            v = 1.0 - c
            R[0], R[1], R[2] = c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s
            R[3], R[4], R[5] = ky * kx * v + kz * s, c + ky * ky * v, ky * kz * v - kx * s
            R[6], R[7], R[8] = kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v
        ox, oy, oz = qp[3], qp[4], qp[5]
    return ox, oy, oz


@njit(cache=True, _nrt=False)
def foot_contacts(qp, kin, kini, contact, scr):
    """Each foot's contact flag as DART's collision detector decides it for the foot's spheres
    against the ground box (DARTCollide's sphere-box test: the sphere's centre clamped into the
    box; in contact when inside, or when the clamped point is no farther than the radius; a
    foot touches when any of its spheres does, as ``inCollision`` of its body), at ``qp``, the
    positions of the step's start, where DART ran its detection. The spheres' centres come from
    the trunk's pose and the leg's joint angles (:func:`_foot_frame`). Equal to
    ``inCollision`` of DART's last result, step for step (tests/test_body_loop.py)."""
    R = scr[SCR_R:SCR_R + 9]
    ox, oy, oz = _trunk_pose(qp, kin, R)
    B = scr[SCR_B:SCR_B + 9]
    T = scr[SCR_T:SCR_T + 9]
    U = scr[SCR_U:SCR_U + 9]
    M = scr[SCR_U + 9:SCR_U + 18]
    hx, hy, hz = kin[8], kin[9], kin[10]
    for k in range(contact.shape[0]):
        x, y, z = _foot_frame(qp, kin, kini, k, M, B, T, U)
        hit = 0.0
        for m in range(kini[k * KI_N + 1]):
            so = G_N + k * KF_N + 4 * m
            tx, ty, tz = kin[so], kin[so + 1], kin[so + 2]
            sx = x + M[0] * tx + M[1] * ty + M[2] * tz  # the centre in the trunk's frame
            sy = y + M[3] * tx + M[4] * ty + M[5] * tz
            sz = z + M[6] * tx + M[7] * ty + M[8] * tz
            # world, then the ground box's frame (axis-aligned, centre kin[5:8], half sizes kin[8:11])
            cx = ox + R[0] * sx + R[1] * sy + R[2] * sz
            cy = oy + R[3] * sx + R[4] * sy + R[5] * sz
            cz = oz + R[6] * sx + R[7] * sy + R[8] * sz
            bx, inx = _clamp(cx - kin[5], hx)
            by, iny = _clamp(cy - kin[6], hy)
            bz, inz = _clamp(cz - kin[7], hz)
            if inx and iny and inz:
                hit = 1.0
                break
            dx = bx + kin[5] - cx
            dy = by + kin[6] - cy
            dz = bz + kin[7] - cz
            if kin[so + 3] - math.sqrt(dx * dx + dy * dy + dz * dz) >= 0.0:
                hit = 1.0
                break
        contact[k] = hit


@njit(cache=True, _nrt=False)
def grf_from_impulses(qp, imp, dt, kin, kini, contact, grf, scr):
    """Each foot's vertical contact force (N, on the foot) from the constraint impulse DART
    applied to the foot's body in the last step (``imp``: 6 per foot, torque then force, in
    the foot's frame): the ground contacts of the foot's spheres are the only constraints that
    act on a foot's body (hard limits act on joints). DART builds the contacts at the step's
    start, so the force is turned into the world by the foot's orientation there (``qp``): the
    trunk's rotation, then the leg's chain (:func:`_foot_frame`). Equal to the sum of the
    forces of DART's contact list on the foot to round-off (tests/test_body_loop.py, for every
    root and the whole cat's abduction joints and two-sphere paws)."""
    R = scr[SCR_R:SCR_R + 9]
    _trunk_pose(qp, kin, R)
    B = scr[SCR_B:SCR_B + 9]
    T = scr[SCR_T:SCR_T + 9]
    U = scr[SCR_U:SCR_U + 9]
    M = scr[SCR_U + 9:SCR_U + 18]
    for k in range(grf.shape[0]):
        if contact[k] == 0.0:
            grf[k] = 0.0
            continue
        _foot_frame(qp, kin, kini, k, M, B, T, U)
        fx = imp[6 * k + 3] / dt
        fy = imp[6 * k + 4] / dt
        fz = imp[6 * k + 5] / dt
        gx = M[0] * fx + M[1] * fy + M[2] * fz  # in the trunk's frame
        gy = M[3] * fx + M[4] * fy + M[5] * fz
        gz = M[6] * fx + M[7] * fy + M[8] * fz
        grf[k] = R[6] * gx + R[7] * gy + R[8] * gz


@njit(cache=True, inline="always")
def sense(flags, imp, contact, grf, fs, qprev, kin, kini, scr):
    """Contact flags (from the mask, or from the geometry when the flags say so), and the foot
    forces from the feet's constraint impulses when the flags say they are given."""
    if flags & CONTACT_FROM_GEOMETRY:
        foot_contacts(qprev, kin, kini, contact, scr)
    else:
        set_contacts(flags, contact)
    if flags & GRF_FROM_IMPULSES:
        grf_from_impulses(qprev, imp, fs[S_DT], kin, kini, contact, grf, scr)


@njit(cache=True, inline="always")
def post(i, q, dq, contact, grf, X, sig, tau, BI, BS, R, RX, lim_lo, lim_hi, fs, lim_dof, armed, want,
         rx_idx, isc, qprev):
    """Divergence check, trace sample and hard-limit arming after the step's torques are
    known (see the module docstring for the return value).

    Hard limits are DART's position limits, a backstop behind the soft limits. DART's limit
    constraint costs time on every step for every enforced joint, so a limit is enforced only
    while its joint is within the margin of it (``want``); a joint slower than the divergence
    bound cannot cross the margin in one step, so the motion is the same."""
    nd = q.shape[0]
    bound = fs[S_BOUND]
    leg_dof0 = isc[S_LEGDOF0]
    for d in range(nd):
        if not math.isfinite(q[d]):
            return d
    for d in range(nd):
        v = dq[d]
        if not math.isfinite(v) or (d >= leg_dof0 and abs(v) > bound):
            return nd + d
    ns = sig.shape[0] // 2
    for k in range(ns):
        if not math.isfinite(sig[2 * k]):
            return 2 * nd + k
    for d in range(nd):
        if not math.isfinite(tau[d]):
            return 2 * nd + ns + d
    stride = isc[S_STRIDE]
    if i % stride == 0:
        j = i // stride
        if j < R.shape[0]:
            c = 0
            R[j, c] = i * fs[S_DT]
            c += 1
            for d in range(nd):
                R[j, c] = q[d]
                c += 1
            for d in range(nd):
                R[j, c] = dq[d]
                c += 1
            for k in range(contact.shape[0]):
                R[j, c] = contact[k]
                c += 1
            for k in range(grf.shape[0]):
                R[j, c] = grf[k]
                c += 1
            nm = BI[MK.H_NM]
            oms = BI[MK.H_OMS]
            for m in range(nm):
                o = oms + m * MK.MS
                R[j, c] = BS[o + MK.MS_ACT]
                R[j, c + 1] = BS[o + MK.MS_F]
                R[j, c + 2] = BS[o + MK.MS_X]
                R[j, c + 3] = BS[o + MK.MS_V]
                c += 4
            for k in range(rx_idx.shape[0]):
                RX[j, k] = X[rx_idx[k]]
    for d in range(nd):
        qprev[d] = q[d]
    margin = fs[S_MARGIN]
    change = False
    for k in range(lim_dof.shape[0]):
        x = q[lim_dof[k]]
        w = 1 if (x < lim_lo[k] + margin or x > lim_hi[k] - margin) else 0
        want[k] = w
        if w != armed[k]:
            change = True
    return -2 if change else -1


# ----------------------------------------------------------------------------------------
# The loop without Python (npgdsl/body/native.py): DART's own functions called from here.
# ----------------------------------------------------------------------------------------


@njit(cache=True, inline="always")
def native_read(NP, NF, nd, nf, sampled):
    """The step's q and dq into NF (DegreeOfFreedom::getPosition/getVelocity), and on sampled
    steps each foot's constraint impulse (BodyNode::getConstraintImpulse: 6 doubles)."""
    fp, fv = NP[NT.NP_GETP], NP[NT.NP_GETV]
    for k in range(nd):
        dof = NP[NT.NP_DOF0 + k]
        NF[k] = NT.call_d_p(fp, dof)
        NF[nd + k] = NT.call_d_p(fv, dof)
    if sampled:
        _impulses(NP, NF, 2 * nd, nd, nf)


@njit(cache=True, inline="always")
def _impulses(NP, out, off, nd, nf):
    """Each foot's constraint impulse (BodyNode::getConstraintImpulse: 6 doubles) into out[off:]."""
    fi = NP[NT.NP_GETIMP]
    for f in range(nf):
        v = NT.call_p_p(fi, NP[NT.NP_DOF0 + nd + f])  # const Eigen::Vector6d&
        for c in range(6):
            out[off + 6 * f + c] = NT.load_f64(v + 8 * c)


@njit(cache=True, _nrt=False)
def read_impulses(NP, imp):
    """The feet's constraint impulses of the last step into imp (6 per foot), for the Python
    loop: its foot forces then come from :func:`grf_from_impulses`, as the compiled loop's."""
    _impulses(NP, imp, 0, NP[NT.NP_ND], NP[NT.NP_NF])


@njit(cache=True, inline="always")
def _clock(NP):
    ts = NP.ctypes.data + 8 * NT.NP_TS
    NT.call_i_ip(NP[NT.NP_CLOCK], NT.CLOCK_MONOTONIC, ts)
    return NT.load_i64(ts) + 1e-9 * NT.load_i64(ts + 8)


@njit(cache=True, inline="always")
def native_step(NP, NF, tau, nd, timing):
    """The torques (DegreeOfFreedom::setForce), then World::step(resetCommand = NP[NP_RESET]:
    1, or 0 while a force event's external forces must persist; every dof's force is set
    before each step, so the joint forces are the same either way); timed runs add the
    seconds spent in World::step to NF's last slot."""
    fs = NP[NT.NP_SETF]
    for k in range(nd):
        NT.call_v_pd(fs, NP[NT.NP_DOF0 + k], tau[k])
    if timing:
        t0 = _clock(NP)
        NT.call_v_pb(NP[NT.NP_STEP], NP[NT.NP_WORLD], NP[NT.NP_RESET])
        NF[NF.shape[0] - 1] += _clock(NP) - t0
    else:
        NT.call_v_pb(NP[NT.NP_STEP], NP[NT.NP_WORLD], NP[NT.NP_RESET])


@njit(cache=True)
def clock_cost(NP, n):
    """Seconds one timed World::step adds per step in :func:`native_step` (two clock reads and
    a sum), measured over n pairs: benchmarks subtract it."""
    acc = 0.0
    t0 = _clock(NP)
    for _ in range(n):
        ts = _clock(NP)
        acc += _clock(NP) - ts
    return (_clock(NP) - t0) / n if acc >= 0.0 else -1.0
