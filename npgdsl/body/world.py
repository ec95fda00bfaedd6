"""The DART world of a scenario: skeleton, ground, contacts, start state.

``build_world(scenario)`` returns a :class:`BodyWorld`. Choices (dartpy-notes.md):

* DARTCollisionDetector, set before any skeleton is added (FCL turns capsules into
  10 cm spheres); capsule segments; only the feet have a collision aspect, so there is one
  contact per foot; a welded box ground with its top at z = 0.
* Passive joint damping and springs are DART's implicit joint damping/springs; hard
  limits are DART position limits (a backstop); soft exponential limits are computed in
  the muscle kernel (``body_sense``).
* DART's deactivation (sleeping of resting skeletons) off: a muscle-driven body is never
  frozen, and the step skips its rest-detection pass.
* Root: ``support`` = prismatic x (fixed height, implicit damping c on forward motion) ->
  1 g slider -> revolute pitch at the support point -> trunk (roll and yaw locked);
  ``free`` = FreeJoint.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import UserError
from .scenario import Scenario
from .schema import BodySpec, LegSpec


def _iso(t=(0.0, 0.0, 0.0)):
    import dartpy as dart

    T = dart.math.Isometry3()
    T.set_identity()
    T.set_translation(np.asarray(t, float))
    return T


def _rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@dataclass
class BodyWorld:
    scenario: Scenario
    world: object
    skel: object
    ground: object
    dt: float
    ndofs: int
    root: str  # "support" or "free"
    root_dofs: tuple  # indices of the root dofs
    dof: dict  # "<leg>.<joint>" -> dof index
    legs: tuple  # LegSpec of the legs present
    feet: list  # (FootSpec, BodyNode)
    foot_radius: list
    foot_length: list
    trunk: object
    pivot: tuple = (0.0, 0.0, 0.0)  # support point in the trunk frame
    support_damping: float = 0.0
    push: float = 0.0
    extra: dict = field(default_factory=dict)

    @property
    def muscles(self):
        return [m for leg in self.legs for m in leg.muscles]

    def foot_lowest(self):
        """Height of the lowest point of each foot capsule (m), for the current positions."""
        out = []
        for (fs, bn), r, L in zip(self.feet, self.foot_radius, self.foot_length):
            T = bn.getWorldTransform()
            p0 = T.translation()
            p1 = T.multiply(np.array([0.0, 0.0, -L])) if hasattr(T, "multiply") else None
            if p1 is None:
                R = T.rotation()
                p1 = p0 + R @ np.array([0.0, 0.0, -L])
            out.append(p1[2] - r)
        return out

    def toe_point(self, i):
        fs, bn = self.feet[i]
        L = self.foot_length[i]
        return np.array([0.0, 0.0, -L])


# Scenario parameters that a built world takes in place (sweeps reuse a world across runs
# that differ only in these and in the start state; npgdsl/sweep/target.py).
IN_PLACE_PARAMS = frozenset({"support_height", "support_damping"})


def apply_in_place(bw: BodyWorld, sc: Scenario) -> None:
    """Set the IN_PLACE_PARAMS of ``sc`` on a built world (the support's height and damping)."""
    if bw.root != "support":
        return
    P = sc.params
    slide = bw.skel.getJoint("support.x")
    slide.setTransformFromParentBodyNode(_iso((0.0, 0.0, P["support_height"])))
    slide.setDampingCoefficient(0, P.get("support_damping", 0.0))
    bw.support_damping = P.get("support_damping", 0.0)


def build_world(sc: Scenario) -> BodyWorld:
    import dartpy as dart

    D = dart.dynamics
    body: BodySpec = sc.body
    P = sc.params
    dt = P["dt"]
    world = dart.simulation.World(sc.name)
    world.setTimeStep(dt)
    world.setGravity([0.0, 0.0, -9.81])
    world.getConstraintSolver().setCollisionDetector(dart.collision.DARTCollisionDetector())
    # DART 6.20 puts skeletons that move slower than 1 cm/s for 0.5 s to sleep (frozen until
    # disturbed), and pays a rest-detection pass every step for it (about 8 % of the walk's
    # World::step). A body driven by muscles is never to be frozen: off. Every walk, standing
    # run and drop measured gives the same trace bit for bit either way (docs/body.md).
    deact = world.getDeactivationOptions()
    deact.mEnabled = False
    world.setDeactivationOptions(deact)

    skel = D.Skeleton(sc.name)
    tr = body.trunk
    mass = P.get("trunk_mass", tr.mass)
    com = P.get("trunk_com", tr.com)
    sx, sy, sz = tr.size
    box_I = np.diag([mass * (sy * sy + sz * sz) / 12.0, mass * (sx * sx + sz * sz) / 12.0,
                     mass * (sx * sx + sy * sy) / 12.0])
    root_dofs = ()
    pivot = (0.0, 0.0, 0.0)
    if sc.root == "support":
        sup = body.supports[sc.support]
        pivot = (body.girdles[sup.at].x, 0.0, 0.0)
        p = D.PrismaticJointProperties()
        p.mName = "support.x"
        p.mAxis = np.array([1.0, 0.0, 0.0])
        p.mT_ParentBodyToJoint = _iso((0.0, 0.0, P["support_height"]))
        slide, slider = skel.createPrismaticJointAndBodyNodePair(None, p)
        slider.setName("support.slider")
        slider.setInertia(D.Inertia(1e-3, np.zeros(3), np.diag([1e-7, 1e-7, 1e-7])))  # the 1 g slider
        slide.setDampingCoefficient(0, P.get("support_damping", 0.0))
        pr = D.RevoluteJointProperties()
        pr.mName = "support.pitch"
        pr.mAxis = np.array([0.0, 1.0, 0.0])
        pr.mT_ChildBodyToJoint = _iso(pivot)
        pitch, trunk = skel.createRevoluteJointAndBodyNodePair(slider, pr)
        pitch.setPositionLowerLimit(0, -math.radians(60))
        pitch.setPositionUpperLimit(0, math.radians(60))
        pitch.setLimitEnforcement(True)
        root_dofs = (0, 1)
    else:
        fj, trunk = skel.createFreeJointAndBodyNodePair(None)
        fj.setName("root")
        root_dofs = tuple(range(6))
    trunk.setName("trunk")
    trunk.setInertia(D.Inertia(mass, np.array([com, 0.0, 0.0]), box_I))
    sn = trunk.createShapeNode(D.BoxShape(np.array([sx, sy, sz])))
    sn.createVisualAspect()

    dof = {}
    feet = []
    radii, lengths = [], []
    legs = []
    bodies = {"trunk": trunk}
    seglen = {}
    for lname in sc.legs:
        leg: LegSpec = body.legs[lname]
        legs.append(leg)
        segs = {s.name: s for s in leg.segments}
        for j in leg.joints:
            parent = bodies[j.parent]
            seg = segs[j.child]
            p = D.RevoluteJointProperties()
            p.mName = j.name
            p.mAxis = np.array(j.axis)
            p.mT_ParentBodyToJoint = _iso(j.offset)
            if j.pitch:
                p.mT_ParentBodyToJoint.set_rotation(_rot_y(j.pitch))  # a girdle's `pitch`
            joint, bn = skel.createRevoluteJointAndBodyNodePair(parent, p)
            bn.setName(seg.name)
            bn.setInertia(D.Inertia(seg.mass, np.array([0.0, 0.0, -seg.length / 2.0]), np.diag(seg.inertia)))
            cap = bn.createShapeNode(D.CapsuleShape(seg.radius, seg.length))
            cap.setRelativeTranslation(np.array([0.0, 0.0, -seg.length / 2.0]))
            cap.createVisualAspect()
            if seg.collide:
                # digitigrade paw: the foot touches the ground only at its distal end, a
                # sphere of the capsule's radius at the toe (one contact per foot)
                # (paw_width: two spheres across the toe, outer edges paw_width apart)
                half = max(0.0, seg.paw_width / 2.0 - seg.radius) if seg.paw_width else None
                for y in ((0.0,) if half is None else (-half, half)):
                    toe = bn.createShapeNode(D.SphereShape(seg.radius))
                    toe.setRelativeTranslation(np.array([0.0, y, -seg.length]))
                    toe.createCollisionAspect()
                    dyn = toe.createDynamicsAspect()
                    dyn.setFrictionCoeff(P.get("friction", body.ground.friction))
                    dyn.setRestitutionCoeff(body.ground.restitution)
            joint.setPositionLowerLimit(0, j.lower)
            joint.setPositionUpperLimit(0, j.upper)
            joint.setLimitEnforcement(True)
            joint.setDampingCoefficient(0, j.damping)
            if j.stiffness:
                joint.setSpringStiffness(0, j.stiffness)
                joint.setRestPosition(0, j.rest)
            bodies[seg.name] = bn
            seglen[seg.name] = seg.length
            dof[j.name] = joint.getIndexInSkeleton(0)
        for f in leg.feet:
            bn = bodies[f.segment]
            seg = segs[f.segment]
            if not seg.collide:
                raise UserError("B005", f"{body.path}: foot '{f.name}' is on segment '{f.segment}', which does not collide",
                                "set 'collide: true' on the foot segment")
            feet.append((f, bn))
            radii.append(seg.radius)
            lengths.append(seg.length)

    ground = D.Skeleton("ground")
    _, gb = ground.createWeldJointAndBodyNodePair(None)
    gx, gy, gz = body.ground.size
    g = gb.createShapeNode(D.BoxShape(np.array([gx, gy, gz])))
    g.setRelativeTranslation(np.array([0.0, 0.0, -gz / 2.0]))
    g.createCollisionAspect()
    gd = g.createDynamicsAspect()
    gd.setFrictionCoeff(P.get("friction", body.ground.friction))
    gd.setRestitutionCoeff(body.ground.restitution)
    ground.setMobile(False)
    world.addSkeleton(skel)
    world.addSkeleton(ground)

    bw = BodyWorld(sc, world, skel, ground, dt, skel.getNumDofs(), sc.root, root_dofs, dof, tuple(legs),
                   feet, radii, lengths, trunk, pivot, P.get("support_damping", 0.0), P.get("push", 0.0))
    set_start(bw)
    return bw


def _lowest(bn, L, r):
    """Height of the foot's lowest point: the toe sphere's centre, at (0, 0, -L) in the foot's
    frame, less its radius (the toe sphere is the only colliding shape of a foot). The world z
    of that centre is p_z + R_zz * (-L) (the other two terms of R @ (0, 0, -L) are zeros)."""
    T = bn.getWorldTransform()
    return T.translation()[2] + T.rotation()[2, 2] * (-L) - r


def _rotation_vector(yaw: float, pitch: float, roll: float) -> np.ndarray:
    """The rotation vector (axis times angle) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cy, sy, cp, sp, cr, sr = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch), math.cos(roll), math.sin(roll)
    R = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                  [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                  [-sp, cp * sr, cp * cr]])
    c = max(-1.0, min(1.0, 0.5 * (np.trace(R) - 1.0)))
    th = math.acos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if th < 1e-9:
        return 0.5 * w
    if math.pi - th < 1e-6:
        raise UserError("B055", "the start orientation is a half turn (roll, pitch and yaw near 180 deg)")
    return th / (2.0 * math.sin(th)) * w


def set_start(bw: BodyWorld) -> None:
    """Put the skeleton in the scenario's start state: joint angles from the parameters,
    the solved joint of each leg adjusted so the foot's lowest point is at
    ``<leg>.foot_height``, forward speed, and (``foot_still``) a stance toe at rest."""
    sc = bw.scenario
    P = sc.params
    skel = bw.skel
    q = np.zeros(bw.ndofs)
    dq = np.zeros(bw.ndofs)
    pitch = P.get("start_pitch", 0.0)
    if bw.root == "support":
        q[1] = pitch
        dq[0] = P.get("start_speed", 0.0)
        dq[1] = P.get("start_omega_y", 0.0)  # the pitch joint's speed
    else:
        # FreeJoint q = [rotation vector, translation]; the trunk centre at start_height.
        # dq = [angular velocity in the trunk's frame, the origin's velocity in the world frame]
        roll, yaw = P.get("start_roll", 0.0), P.get("start_yaw", 0.0)
        if roll == 0.0 and yaw == 0.0:
            q[1] = pitch
        else:  # R = Rz(yaw) Ry(pitch) Rx(roll), the trace's trunk.roll/pitch/yaw (sim._trace)
            q[0:3] = _rotation_vector(yaw, pitch, roll)
        q[5] = P.get("start_height", 0.25)
        v, vl = P.get("start_speed", 0.0), P.get("start_lateral_speed", 0.0)
        dq[3] = v * math.cos(yaw) - vl * math.sin(yaw)  # along and across the heading
        dq[4] = v * math.sin(yaw) + vl * math.cos(yaw)
        dq[5] = P.get("start_vertical_speed", 0.0)
        dq[0:3] = [P.get("start_omega_x", 0.0), P.get("start_omega_y", 0.0), P.get("start_omega_z", 0.0)]
    for name, i in bw.dof.items():
        if name in P:
            q[i] = P[name]
        if name + ".speed" in P:
            dq[i] = P[name + ".speed"]
    skel.setPositions(q)
    for k, (fs, bn) in enumerate(bw.feet):
        st = sc.start.get(fs.leg)
        if st is None or st.solve is None or not P.get("solve_feet", 1.0):
            continue
        target = P.get(f"{fs.leg}.foot_height", 0.0)
        jname = f"{fs.leg}.{st.solve}"
        i = bw.dof[jname]
        j = next(jj for jj in bw.scenario.body.legs[fs.leg].joints if jj.name == jname)
        lo, hi = j.lower, j.upper
        guess = q[i]

        def f(th):
            q[i] = th
            skel.setPositions(q)
            return _lowest(bn, bw.foot_length[k], bw.foot_radius[k]) - target

        n = 120
        grid = np.linspace(lo, hi, n + 1)
        vals = np.array([f(th) for th in grid])
        roots = [m for m in range(n) if vals[m] == 0 or vals[m] * vals[m + 1] < 0]
        if not roots:
            q[i] = guess
            skel.setPositions(q)
            raise UserError("B055", f"scenario '{sc.name}': no angle of {jname} in [{math.degrees(lo):.0f}, "
                            f"{math.degrees(hi):.0f}] deg puts the foot at {target * 100:.1f} cm "
                            f"(closest {vals.min() * 100:+.1f} .. {vals.max() * 100:+.1f} cm)",
                            "change the support height / start height or the other start angles")
        m = min(roots, key=lambda m: abs(grid[m] - guess))
        a, b = grid[m], grid[m + 1]
        fa = vals[m]
        for _ in range(60):
            c = 0.5 * (a + b)
            if c == a or c == b:  # adjacent doubles: every further step would change nothing
                break
            fc = f(c)
            if (fc < 0) == (fa < 0):
                a, fa = c, fc
            else:
                b = c
        q[i] = 0.5 * (a + b)
        skel.setPositions(q)
    skel.setPositions(q)
    skel.setVelocities(dq)
    # stance toe at rest: least-squares leg joint speeds cancelling the toe's x/z velocity
    # (the start block's foot_still, or the run parameter <leg>.foot_still, which wins)
    for k, (fs, bn) in enumerate(bw.feet):
        st = sc.start.get(fs.leg)
        if not P.get(f"{fs.leg}.foot_still", float(st is not None and st.foot_still)):
            continue
        idx = [bw.dof[j.name] for j in bw.scenario.body.legs[fs.leg].joints]
        off = np.array([0.0, 0.0, -bw.foot_length[k]])
        Jd = np.asarray(bn.getLinearJacobian(off))  # 3 x dependent dofs, world frame
        J = np.zeros((3, bw.ndofs))
        for c in range(bn.getNumDependentGenCoords()):
            J[:, bn.getDependentGenCoordIndex(c)] = Jd[:, c]
        v = J @ dq
        Jl = J[[0, 2]][:, idx]
        ddq = np.linalg.lstsq(Jl, -v[[0, 2]], rcond=None)[0]
        dq[idx] += ddq
        skel.setVelocities(dq)
    bw.world.setTime(0.0)
