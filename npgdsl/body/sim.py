"""The coupling loop: DART <-> muscles <-> controller, one compiled call per physics step.

Per step (docs/body.md, "The coupling loop"):

    q, dq   = skel.getPositions(), skel.getVelocities()
    contact = [result.inCollision(foot) for each foot]        (and the per-foot normal force
                                                               on sampled steps, or every step
                                                               when a circuit binds 'grf')
    coupled_step(q, dq, contact, grf, X, P, I, D, sig, B, BI, BS, tau, dt)   # one compiled call
    skel.setForces(tau); world.step()
    _post(...)                         # one compiled call: divergence check + trace sample

``coupled_step`` is the generated kernel's (the product path, see docs/internals.md); for
open-loop runs (tests, benchmarks, standing with tonic excitations) :func:`open_loop_step`
has the same signature and runs the muscles with ``X`` as the excitations.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numba import njit

from . import muscles as MK
from .bind import Binding, bind
from .muscles import body_actuate, body_init_fibres, body_sense
from .scenario import Scenario, load_scenario
from .kinematics import stick_points
from .world import BodyWorld, build_world


@njit(cache=True)
def open_loop_step(q, dq, contact, grf, X, P, I, D, sig, B, BI, BS, tau, dt):
    """The kernel ABI's ``coupled_step`` without a controller: ``X`` are the excitations."""
    body_sense(q, dq, contact, grf, B, BI, BS, sig)
    body_actuate(X, B, BI, BS, tau, dt)


# Distance (rad) from a hard limit within which DART enforces it; None: two steps at the
# divergence bound plus 0.05 rad (see _post). A huge value keeps every limit armed.
ARM_MARGIN: float | None = None


# columns of the raw sample row
@njit(cache=True)
def _post(i, stride, t, q, dq, contact, grf, sig, tau, BS, BI, bound, leg_dof0, R,
          lim_dof, lim_lo, lim_hi, margin, armed, want):
    """Check the state at time t (NaN, |dq| of a leg dof past ``bound``, NaN signal) and,
    every ``stride`` steps, write one trace row. Returns -1, -2 when a hard limit must be
    armed or disarmed (``want`` differs from ``armed``), or the index of the first bad
    value: [0, nd) q, [nd, 2nd) dq, [2nd, 2nd + nsig) signal values, then [.., + nd) torques.

    Hard limits are DART's position limits, a backstop behind the soft limits. DART's limit
    constraint costs time on every step for every enforced joint, so a limit is enforced
    only while its joint is within ``margin`` of it (``want``); a joint slower than the
    divergence bound cannot cross the margin in one step, so the motion is the same."""
    nd = q.shape[0]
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
    if i % stride == 0:
        j = i // stride
        if j < R.shape[0]:
            c = 0
            R[j, c] = t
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
    change = False
    for k in range(lim_dof.shape[0]):
        x = q[lim_dof[k]]
        w = 1 if (x < lim_lo[k] + margin or x > lim_hi[k] - margin) else 0
        want[k] = w
        if w != armed[k]:
            change = True
    return -2 if change else -1


@dataclass
class SimResult:
    trace: dict  # key -> 1D array (docs/body.md, "Trace keys")
    status: str  # "ok" or "diverged"
    message: str | None
    t_end: float
    steps: int
    wall: float  # s of wall time in the loop
    meta: dict = field(default_factory=dict)

    @property
    def realtime_factor(self) -> float:
        return self.t_end / self.wall if self.wall > 0 else float("inf")


def _foot_grf(result, shape_to_foot, out):
    out[:] = 0.0
    for c in result.getContacts():
        k = shape_to_foot.get(c.collisionObject1.getShapeFrame())
        if k is None:
            k = shape_to_foot.get(c.collisionObject2.getShapeFrame())
            if k is None:
                continue
            out[k] -= c.force[2]
        else:
            out[k] += c.force[2]


def simulate(bw: BodyWorld, binding: Binding, step_fn=open_loop_step, X=None, P=None, I=None, D=None,
             sig=None, duration: float | None = None, grf_every_step: bool | None = None,
             timing: bool = False, record_x: dict | None = None, progress=None) -> SimResult:
    """Run the coupling loop for ``duration`` (default: the scenario's) and return the trace.

    ``step_fn(q, dq, contact, grf, X, P, I, D, sig, B, BI, BS, tau, dt)`` is the generated
    kernel's ``coupled_step`` (or :func:`open_loop_step`). A diverging run stops at the
    first bad step with ``status == "diverged"`` and a message; the trace keeps every sample
    up to that point. ``record_x`` (trace key -> index into ``X``) adds those entries of ``X``
    (the controller's neuron outputs) to the trace at the sampled steps. ``progress(t, T)``,
    if given, is called about every 0.05 s of simulated time (and once at the end)."""
    sc = bw.scenario
    Pm = sc.params
    dt = bw.dt
    T = Pm["duration"] if duration is None else duration
    n = int(round(T / dt))
    stride = max(1, int(round(Pm["record_dt"] / dt)))
    nf = len(bw.feet)
    nm = len(binding.muscles)
    nd = bw.ndofs
    ns = len(binding.signals)
    E = np.empty(0)
    X = np.zeros(nm) if X is None else X
    P = E if P is None else P
    I = np.empty(0, dtype=np.int64) if I is None else I
    D = E if D is None else D
    if sig is None:
        sig = np.zeros(2 * max(binding.n_signals, 1))
    B, BI, BS = binding.B, binding.BI, binding.BS
    tau = np.zeros(nd)
    contact = np.zeros(nf)
    grf = np.zeros(nf)
    ncol = 1 + 2 * nd + 2 * nf + 4 * nm
    R = np.full((n // stride + 1, ncol), np.nan)
    rx_keys = list(record_x or {})
    rx_idx = np.array([record_x[k] for k in rx_keys], dtype=np.int64)
    RX = np.full((n // stride + 1, len(rx_keys)), np.nan)
    rec_x = len(rx_keys) > 0
    world, skel = bw.world, bw.skel
    feet_bn = [bn for _, bn in bw.feet]
    shape_to_foot = {bn.getShapeNode(1): k for k, bn in enumerate(feet_bn)}  # the toe sphere
    bound = Pm.get("max_joint_speed", 200.0)
    leg_dof0 = max(bw.root_dofs) + 1 if bw.root_dofs else 0
    if grf_every_step is None:
        grf_every_step = binding.uses_grf
    # hard limits armed near their stops only (see _post)
    lim_joints, lim_dof, lim_lo, lim_hi = [], [], [], []
    for jn in range(skel.getNumJoints()):
        J = skel.getJoint(jn)
        if J.getNumDofs() == 1 and J.areLimitsEnforced():
            lim_joints.append(J)
            lim_dof.append(J.getIndexInSkeleton(0))
            lim_lo.append(J.getPositionLowerLimit(0))
            lim_hi.append(J.getPositionUpperLimit(0))
    lim_dof = np.array(lim_dof, dtype=np.int64)
    lim_lo = np.array(lim_lo, dtype=np.float64)
    lim_hi = np.array(lim_hi, dtype=np.float64)
    margin = ARM_MARGIN if ARM_MARGIN is not None else 2.0 * bound * dt + 0.05
    armed = np.ones(len(lim_joints), dtype=np.int64)
    want = np.ones(len(lim_joints), dtype=np.int64)
    # initial sense (tendon fibres to equilibrium, signals at time 0)
    q0 = skel.getPositions()
    body_sense(q0, skel.getVelocities(), contact, grf, B, BI, BS, sig)
    body_init_fibres(B, BI, BS)
    getP, getV, setF, wstep = skel.getPositions, skel.getVelocities, skel.setForces, world.step
    lastres = world.getLastCollisionResult
    status, message, bad = "ok", None, -1
    i = 0
    t_step = 0.0
    pc = time.perf_counter
    t0 = time.perf_counter()
    try:
        every = max(1, int(round(0.05 / dt))) if progress is not None else n + 1
        for i in range(n):
            if i % every == 0 and progress is not None:
                progress(i * dt, n * dt)
            q = getP()
            dq = getV()
            r = lastres()
            for k in range(nf):
                contact[k] = r.inCollision(feet_bn[k])
            if grf_every_step or i % stride == 0:
                _foot_grf(r, shape_to_foot, grf)
            step_fn(q, dq, contact, grf, X, P, I, D, sig, B, BI, BS, tau, dt)
            bad = _post(i, stride, i * dt, q, dq, contact, grf, sig, tau, BS, BI, bound, leg_dof0, R,
                        lim_dof, lim_lo, lim_hi, margin, armed, want)
            if bad == -2:
                for k in range(len(lim_joints)):
                    if want[k] != armed[k]:
                        lim_joints[k].setLimitEnforcement(bool(want[k]))
                        armed[k] = want[k]
            elif bad >= 0:
                status = "diverged"
                message = _divergence_message(bad, i * dt, q, dq, sig, bw, binding, bound)
                break
            if rec_x and i % stride == 0:
                RX[i // stride] = X[rx_idx]
            setF(tau)
            if timing:
                ts = pc()
                wstep()
                t_step += pc() - ts
            else:
                wstep()
    finally:
        for J in lim_joints:  # leave the world as built (worlds are reused by sweeps)
            J.setLimitEnforcement(True)
    wall = time.perf_counter() - t0
    steps = i + 1 if status == "ok" else i
    if progress is not None:
        progress(steps * dt, n * dt)
    nrows = min(R.shape[0], (steps - 1) // stride + 1 if steps > 0 else 0)
    if status != "ok":
        nrows = min(R.shape[0], i // stride + (1 if i % stride == 0 else 0))
        # the failing row was checked before recording: keep rows strictly before it
        nrows = min(nrows, (i - 1) // stride + 1) if i > 0 else 0
    trace = _trace(bw, binding, R[:nrows])
    for c, k in enumerate(rx_keys):
        trace[k] = RX[:nrows, c].copy()
    meta = {"scenario": sc.name, "dt": dt, "record_dt": stride * dt, "params": dict(Pm), "steps": steps,
            "status": status, "message": message or "", "wall_s": wall}
    if timing:
        meta["world_step_s"] = t_step
    return SimResult(trace, status, message, steps * dt, steps, wall, meta)


def _divergence_message(bad, t, q, dq, sig, bw, binding, bound):
    nd = bw.ndofs
    names = {v: k for k, v in bw.dof.items()}
    names.update({d: f"root dof {d}" for d in bw.root_dofs})
    if bw.root == "support":
        names[0], names[1] = "support.x", "support.pitch"
    if bad < nd:
        return f"simulation diverged at t = {t:.4f} s: {names.get(bad, bad)} angle is {q[bad]} (not finite)"
    if bad < 2 * nd:
        d = bad - nd
        return (f"simulation diverged at t = {t:.4f} s: {names.get(d, d)} speed is {dq[d]:.4g} rad/s "
                f"(bound max_joint_speed = {bound:g} rad/s)")
    k = bad - 2 * nd
    nsig = len(sig) // 2
    if k >= nsig:
        d = k - nsig
        bad_m = [m.name for m in binding.muscles if any(bw.dof[sp.joint] == d for sp in m.spans)
                 and not np.isfinite(binding.BS[int(binding.BI[MK.H_OMS]) + binding.muscles.index(m) * MK.MS + MK.MS_F])]
        who = f" (force of {', '.join(bad_m)} not finite)" if bad_m else ""
        return f"simulation diverged at t = {t:.4f} s: the torque on {names.get(d, d)} is not finite{who}"
    sname = next((s[0] for s in binding.signals if s[1] == k), f"signal {k}")
    return f"simulation diverged at t = {t:.4f} s: signal {sname} is {sig[2 * k]} (not finite)"


def _rodrigues(rv):
    th = np.linalg.norm(rv, axis=1)
    R = np.tile(np.eye(3), (len(rv), 1, 1))
    nz = th > 1e-12
    k = np.zeros_like(rv)
    k[nz] = rv[nz] / th[nz, None]
    K = np.zeros((len(rv), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = k[:, 2], -k[:, 1], k[:, 0]
    s, c = np.sin(th)[:, None, None], np.cos(th)[:, None, None]
    return R + s * K + (1 - c) * (K @ K)


def _trace(bw: BodyWorld, binding: Binding, R: np.ndarray) -> dict:
    nd, nf, nm = bw.ndofs, len(bw.feet), len(binding.muscles)
    t = R[:, 0]
    q = R[:, 1:1 + nd]
    dq = R[:, 1 + nd:1 + 2 * nd]
    c0 = 1 + 2 * nd
    cont = R[:, c0:c0 + nf]
    grf = R[:, c0 + nf:c0 + 2 * nf]
    mus = R[:, c0 + 2 * nf:].reshape(len(R), nm, 4)
    tr = {"time": t}
    body = bw.scenario.body
    if bw.root == "support":
        px = bw.pivot[0]
        h = bw.scenario.params["support_height"]
        p, dp = q[:, 1], dq[:, 1]
        xo = q[:, 0] - px * np.cos(p)
        zo = h + px * np.sin(p)
        vx = dq[:, 0] + px * np.sin(p) * dp
        Rm = np.zeros((len(R), 3, 3))
        Rm[:, 0, 0], Rm[:, 0, 2], Rm[:, 1, 1], Rm[:, 2, 0], Rm[:, 2, 2] = np.cos(p), np.sin(p), 1, -np.sin(p), np.cos(p)
        tr["support.x"] = q[:, 0]
        tr["support.vx"] = dq[:, 0]
        tr["support.force"] = bw.support_damping * dq[:, 0]
        pitch = p
    else:
        Rm = _rodrigues(q[:, 0:3])
        xo, zo = q[:, 3], q[:, 5]
        vx = np.einsum("nij,nj->ni", Rm, dq[:, 3:6])[:, 0]
        fwd = Rm[:, :, 0]
        pitch = np.arctan2(-fwd[:, 2], fwd[:, 0])
        tr["trunk.roll"] = np.arctan2(Rm[:, 2, 1], Rm[:, 2, 2])
        tr["trunk.yaw"] = np.arctan2(fwd[:, 1], fwd[:, 0])
    tr["trunk.x"], tr["trunk.z"], tr["trunk.vx"], tr["trunk.pitch"] = xo, zo, vx, pitch
    for gname, g in body.girdles.items():
        if any(leg.girdle == gname for leg in bw.legs):
            pt = np.array([g.x, 0.0, g.z])
            tr[f"{gname}.z"] = zo + (Rm @ pt)[:, 2]
            tr[f"{gname}.x"] = xo + (Rm @ pt)[:, 0]
    for name, d in bw.dof.items():
        tr[f"{name}.angle"] = q[:, d]
        tr[f"{name}.speed"] = dq[:, d]
    for k, (f, _) in enumerate(bw.feet):
        tr[f"{f.leg}.contact"] = cont[:, k]
        tr[f"{f.leg}.grf"] = grf[:, k]
    for m, ms in enumerate(binding.muscles):
        tr[f"{ms.name}.activation"] = mus[:, m, 0]
        tr[f"{ms.name}.force"] = mus[:, m, 1]
        tr[f"{ms.name}.length"] = mus[:, m, 2]
        tr[f"{ms.name}.velocity"] = mus[:, m, 3]
    tr.update(stick_points(tr, bw.legs))  # <leg>.<joint>.x/.z and <leg>.toe.x/.z (m)
    return tr


def write_trace(path: str | Path, result: SimResult) -> Path:
    """Write the trace (and the run's metadata) as NPZ, whole or not at all."""
    from ..trace import write_npz

    return write_npz(Path(path), result.trace, result.meta)


def steady_support_force(trace: dict, t0: float = 2.0) -> float:
    """Mean support reaction force (N) after ``t0`` s: the forelegs' push by the paper's rule."""
    t = trace["time"]
    return float(np.mean(trace["support.force"][t >= t0]))


def run_open_loop(scenario: str | Scenario, excitations: dict | None = None, sets=None,
                  duration: float | None = None) -> SimResult:
    """A run with constant excitations per muscle (``{"LH.Sol": 0.2, ...}``; names may use
    ``*`` for the leg: ``{"*.Sol": 0.2}``) and no controller."""
    sc = load_scenario(scenario, sets) if isinstance(scenario, str) else scenario.with_overrides(sets)
    bw = build_world(sc)
    b = bind(bw)
    X = np.zeros(len(b.muscles))
    for k, v in (excitations or {}).items():
        leg, mu = k.split(".", 1)
        hit = False
        for i, m in enumerate(b.muscles):
            if m.short == mu and (leg == "*" or m.leg == leg):
                X[i] = v
                hit = True
        if not hit:
            raise KeyError(f"no muscle {k} in scenario {sc.name}")
    return simulate(bw, b, open_loop_step, X, duration=duration)


def run_circuit(model, scenario: str | Scenario = "hindlegs", sets=None, overrides=None, compiled=None,
                duration: float | None = None, neurons=None, progress=None) -> tuple[SimResult, object]:
    """The product path: compile ``model`` (a CheckedModel), bind it to the scenario's body and
    run the generated kernel's ``coupled_step`` in the loop. Returns (result, compiled); the
    result's trace also holds the neuron outputs at the sampled steps under their paths:
    every neuron (``neurons=None``), none (``()``), or those whose path starts with one of the
    given prefixes."""
    from ..run import compile_model

    sc = load_scenario(scenario, sets) if isinstance(scenario, str) else scenario.with_overrides(sets)
    c = compiled or compile_model(model)
    bw = build_world(sc)
    values, P, X, I, D = c.arrays(overrides, dt=bw.dt)
    lay = c.layout
    b = bind(bw, model, lay.output_index, lay.signal_index, n_signals=lay.n_signals)
    sig = np.zeros(2 * max(lay.n_signals, 1))
    # signals at time 0, then u(0) from them (docs/internals.md)
    body_sense(bw.skel.getPositions(), bw.skel.getVelocities(), np.zeros(len(bw.feet)), np.zeros(len(bw.feet)),
               b.B, b.BI, b.BS, sig)
    body_init_fibres(b.B, b.BI, b.BS)
    c.kernel.init_outputs(X, P, I, D, sig)
    paths = lay.neurons if neurons is None else [p for p in lay.neurons if p.startswith(tuple(neurons))]
    rec = {p: lay.output_index(p) for p in paths}
    res = simulate(bw, b, c.kernel.coupled_step, X, P, I, D, sig, duration=duration, record_x=rec,
                   progress=progress)
    return res, c
