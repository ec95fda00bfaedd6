"""The coupling loop: DART <-> muscles <-> controller.

Per physics step (docs/body.md, "The coupling loop"): read q and dq; the contact flags and,
on sampled steps (every record_dt, or every step when a circuit binds 'grf'), the foot
forces; ``loop_step`` (one compiled function: muscles, controller, torques, divergence check,
trace sample; npgdsl/body/loop.py); set the torques; World::step.

Two loops run it, with the same run bit for bit (where the Python loop must take the foot
forces from DART's contact list, they agree with the impulses' to round-off):

* the loop without Python (the default; npgdsl/body/native.py): the generated
  ``native_steps`` calls DART's own functions from compiled code, many steps per call; the
  foot forces come from the feet's constraint impulses (loop.grf_from_impulses);
* the Python loop (the fallback when DART's functions cannot be bound or the feet's geometry
  is not known, or ``NATIVE_LOOP = False``): ``skel.getPositions()``, ``getVelocities()``,
  ``loop_step``, ``setForces``, ``world.step()`` per step; the contact flags from the feet's
  geometry and the foot forces from the feet's impulses, as the loop without Python, where it
  can; otherwise on sampled steps one walk over DART's contact list gives the contact flags
  and the foot forces.

``loop_step`` and ``native_steps`` are the generated kernel's (the product path, see
docs/internals.md). Open-loop runs (tests, benchmarks, standing with tonic excitations) use
those of :func:`open_loop_kernel`, the kernel template rendered for no circuit without the
controller's call, where ``X`` are the excitations: the loop is written once, in
codegen/kernel.py.tmpl. :func:`open_loop_step` is its ``coupled_step``, the older per-array
form of one step (body_sense + body_actuate), kept for tests that drive the muscles by hand.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import numpy as np

from . import muscles as MK
from . import native as NT
from .bind import Binding, bind
from .muscles import body_init_fibres, body_sense
from .scenario import Scenario, load_scenario
from .kinematics import lateral_points, stick_points
from .world import BodyWorld, build_world


_OPEN_LOOP = []


def open_loop_kernel():
    """The open loop's kernel module (npgdsl.codegen.open_loop_source): written into the kernel
    cache and imported once per process, so Numba's disk cache holds its machine code."""
    if not _OPEN_LOOP:
        from ..cache import load_kernel
        from ..codegen import open_loop_source

        _OPEN_LOOP.append(load_kernel(open_loop_source(), warm=False).module)
    return _OPEN_LOOP[0]


def open_loop_step(q, dq, contact, grf, X, P, I, D, sig, B, BI, BS, tau, dt):
    """The kernel ABI's ``coupled_step`` without a controller: ``X`` are the excitations."""
    open_loop_kernel().coupled_step(q, dq, contact, grf, X, P, I, D, sig, B, BI, BS, tau, dt)


# Distance (rad) from a hard limit within which DART enforces it; None: two steps at the
# divergence bound plus 0.05 rad (see loop.post). A huge value keeps every limit armed.
ARM_MARGIN: float | None = None
# The Python loop's contact flags and foot forces: where the body allows it (loop.foot_tables),
# the flags from the feet's spheres' geometry (loop.foot_contacts, DART's sphere-box test on
# the same positions), and where DART's functions can be bound the foot forces from the feet's
# impulses (loop.grf_from_impulses, read through BodyNode::getConstraintImpulse), the sources
# of the loop without Python; False: flags and forces from DART's collision result and contact
# list (the reference; tests).
CONTACTS_FROM_GEOMETRY = True
# The loop without Python where DART's functions can be bound and the feet's geometry is known
# (npgdsl/body/native.py): many steps per compiled call, the Python loop's run bit for bit
# (every trace key; against the reference sources of CONTACTS_FROM_GEOMETRY = False the
# foot forces agree to round-off); False: the Python loop.
NATIVE_LOOP = True
STOP_CHECK = 0.1  # s between the checks of the scenario parameters stop_height and stop_tilt (not in the paper)


def _native_world(bw):
    """The world's bound addresses (native.bind_native), bound once per world (sweeps reuse
    worlds) and kept in ``bw.extra``; None when they cannot be bound. Scratch zeroed."""
    old = bw.extra.get("native", False)
    if old is False or (old is not None and (old.world is not bw.world or old.skel is not bw.skel)):
        feet = [bn for _, bn in bw.feet]
        bw.extra["native"], bw.extra["native_why"] = NT.bind_or_why(bw.world, bw.skel, feet)
    nat = bw.extra["native"]
    if nat is not None:
        nat.NF[:] = 0.0
    return nat


def _warm(fn, args) -> None:
    """Compile a Numba function for these arguments' types, or load it from the disk cache,
    without running it (a plain Python function is left alone)."""
    if hasattr(fn, "compile") and hasattr(fn, "signatures"):
        from numba import typeof

        fn.compile(tuple(typeof(a) for a in args))


def _native_driver(step_fn):
    """The compiled multi-step driver for ``step_fn``: the kernel module's ``native_steps`` for
    its loop_step; None when there is none (a kernel generated before it, or a plain Python
    step function)."""
    g = getattr(getattr(step_fn, "py_func", None), "__globals__", None) or {}
    drive = g.get("native_steps")
    return drive if drive is not None and g.get("loop_step") is step_fn else None


@dataclass
class SimResult:
    trace: dict  # key -> 1D array (docs/body.md, "Trace keys")
    status: str  # "ok" or "diverged"
    message: str | None
    t_end: float
    steps: int
    wall: float  # s of wall time in the loop
    meta: dict = field(default_factory=dict)
    final_x: Optional[np.ndarray] = None  # run_circuit: the controller's X (outputs and states) after the last step
    final_q: Optional[np.ndarray] = None  # run_circuit: the skeleton's positions after the last step
    final_dq: Optional[np.ndarray] = None  # ... and its velocities (tools/cat_start.py --walk)
    final_bs: Optional[np.ndarray] = None  # ... and the body's state array (muscle activations, fibres)

    @property
    def realtime_factor(self) -> float:
        return self.t_end / self.wall if self.wall > 0 else float("inf")


def _toe(bn):
    """A foot's toe sphere: its body's last shape node (world.py), its only colliding shape."""
    return bn.getShapeNode(bn.getNumShapeNodes() - 1)


class _Feet:
    """Per-foot contact flags and vertical contact forces from DART's last collision result.

    ``mask(result)`` is the contact bit mask (bit k: foot k in collision), one
    ``inCollision`` per foot; ``forces(result, grf)`` walks the contact list once and
    returns the mask too. A contact's collision objects are mapped to feet through a cache
    keyed by the objects themselves (pybind11 returns the same wrapper for the same object),
    so ``getShapeFrame`` is called once per object, not once per contact."""

    def __init__(self, feet_bn):
        self.bn = list(feet_bn)
        # every shape node of a foot's body (only its toe spheres collide)
        self.shape_to_foot = {bn.getShapeNode(i): k for k, bn in enumerate(self.bn)
                              for i in range(bn.getNumShapeNodes())}
        self.obj = {}
        self.zero = [0.0] * len(self.bn)
        if len(self.bn) == 2:
            f0, f1 = self.bn
            self.mask = lambda r: r.inCollision(f0) + 2 * r.inCollision(f1)
        elif len(self.bn) == 4:
            f0, f1, f2, f3 = self.bn
            self.mask = lambda r: (r.inCollision(f0) + 2 * r.inCollision(f1) + 4 * r.inCollision(f2)
                                   + 8 * r.inCollision(f3))
        else:
            bits = [(1 << k, bn) for k, bn in enumerate(self.bn)]
            self.mask = lambda r: sum(b for b, bn in bits if r.inCollision(bn))

    def _foot(self, o):
        k = self.obj.get(o)
        if k is None:
            k = self.shape_to_foot.get(o.getShapeFrame(), -1)
            self.obj[o] = k
        return k

    def forces(self, result, grf):
        m = 0
        g = self.zero.copy()
        foot = self._foot
        for j in range(result.getNumContacts()):
            c = result.getContact(j)
            k = foot(c.collisionObject1)
            if k >= 0:
                m |= 1 << k
                g[k] += c.force[2]
                continue
            k = foot(c.collisionObject2)
            if k >= 0:
                m |= 1 << k
                g[k] -= c.force[2]
        grf[:] = g
        return m


def _foot_tables(bw: BodyWorld):
    """The foot-chain tables of npgdsl/body/loop.py, (kin, kini), or None when the compiled
    contact geometry does not know the feet (loop.foot_tables says why)."""
    from . import loop as LP

    return LP.foot_tables(bw)[0]


def simulate(bw: BodyWorld, binding: Binding, step_fn=None, X=None, P=None, I=None, D=None,
             sig=None, duration: float | None = None, grf_every_step: bool | None = None,
             timing: bool = False, record_x: dict | None = None, progress=None, events=None) -> SimResult:
    """Run the coupling loop for ``duration`` (default: the scenario's) and return the trace.

    ``step_fn(i, flags, q, dq, imp, F, FI, R, RX)`` is the generated kernel's ``loop_step``, or
    ``None`` (or :func:`open_loop_step`) for the open loop's (:func:`open_loop_kernel`), where
    ``X`` holds the muscles' excitations. A diverging run stops at the first bad step with
    ``status == "diverged"`` and a message; the trace keeps every sample up to that point.
    ``record_x`` (trace key -> index into ``X``) adds those entries of ``X`` (the
    controller's neuron outputs) to the trace at the sampled steps. ``progress(t, T)``, if
    given, is called about every 0.05 s of simulated time (and once at the end). ``X``,
    ``sig`` and the binding's ``BS`` are left updated, as the step leaves them. ``events``: a
    :class:`npgdsl.body.events.BodyEvents` (or None): the stepping runs in segments that end
    at its steps, where it applies them (impulses, forces, parameter updates, cuts)."""
    import gc

    from . import loop as LP

    if step_fn is None or step_fn is open_loop_step:
        step_fn = open_loop_kernel().loop_step
    sc = bw.scenario
    Pm = sc.params
    dt = bw.dt
    T = Pm["duration"] if duration is None else duration
    n = int(round(T / dt))
    stride = max(1, int(round(Pm["record_dt"] / dt)))
    nf = len(bw.feet)
    nm = len(binding.muscles)
    nd = bw.ndofs
    E = np.empty(0)
    X = np.zeros(nm) if X is None else X
    P = E if P is None else P
    I = np.empty(0, dtype=np.int64) if I is None else I
    D = E if D is None else D
    if sig is None:
        sig = np.zeros(2 * max(binding.n_signals, 1))
    B, BI, BS = binding.B, binding.BI, binding.BS
    ncol = 1 + 2 * nd + 2 * nf + 4 * nm
    rx_keys = list(record_x or {})
    from ..io.trace import check_trace_fits  # issue 15: refuse before the run, not at a MemoryError

    check_trace_fits(n // stride + 1, ncol + len(rx_keys) + nf * 6,
                     "shorten --duration, or record less often (--set record_dt=5ms)")
    R = np.full((n // stride + 1, ncol), np.nan)
    rx_idx = np.array([record_x[k] for k in rx_keys], dtype=np.int64)
    RX = np.full((n // stride + 1, len(rx_keys)), np.nan)
    world, skel = bw.world, bw.skel
    feet = _Feet([bn for _, bn in bw.feet])
    bound = Pm.get("max_joint_speed", 200.0)
    leg_dof0 = max(bw.root_dofs) + 1 if bw.root_dofs else 0
    if grf_every_step is None:
        grf_every_step = binding.uses_grf
    # hard limits armed near their stops only (see loop.post)
    lim_joints, lim_dof, lim_lo, lim_hi = [], [], [], []
    for jn in range(skel.getNumJoints()):
        J = skel.getJoint(jn)
        if J.getNumDofs() == 1 and J.areLimitsEnforced():
            lim_joints.append(J)
            lim_dof.append(J.getIndexInSkeleton(0))
            lim_lo.append(J.getPositionLowerLimit(0))
            lim_hi.append(J.getPositionUpperLimit(0))
    margin = ARM_MARGIN if ARM_MARGIN is not None else 2.0 * bound * dt + 0.05
    nl = len(lim_joints)
    # initial sense (tendon fibres to equilibrium, signals at time 0)
    contact0 = np.zeros(nf)
    body_sense(skel.getPositions(), skel.getVelocities(), contact0, np.zeros(nf), B, BI, BS, sig)
    body_init_fibres(B, BI, BS)
    tables, geo_why = LP.foot_tables(bw)
    geo_ok = tables is not None
    kin, kini = tables if geo_ok else (np.zeros(0), np.zeros(0, np.int64))
    q0 = skel.getPositions()
    buf = LP.Buffers(contact=contact0, grf=np.zeros(nf), X=X, P=P, D=D, sig=sig, B=B, BS=BS, tau=np.zeros(nd),
                     lim_lo=np.array(lim_lo), lim_hi=np.array(lim_hi), fscal=np.array([dt, bound, margin]),
                     qprev=q0, kin=kin, scr=np.zeros(LP.SCR_N),
                     I=I, BI=BI, lim_dof=np.array(lim_dof, dtype=np.int64), armed=np.ones(nl, dtype=np.int64),
                     want=np.ones(nl, dtype=np.int64), rx_idx=rx_idx, iscal=np.array([stride, leg_dof0]),
                     kini=kini)
    F, FI = buf.F, buf.FI
    grf, tau = buf.view("grf"), buf.view("tau")
    armed, want = buf.view("armed"), buf.view("want")
    use_geo = geo_ok and CONTACTS_FROM_GEOMETRY
    GEO = LP.CONTACT_FROM_GEOMETRY
    imp = np.zeros(6 * nf)  # the Python loop's foot forces come from the contact list, or (imp_nat)
    # from the feet's impulses read through DART's own function, as in the loop without Python
    getP, getV, setF, wstep = skel.getPositions, skel.getVelocities, skel.setForces, world.step
    lastres = world.getLastCollisionResult
    cmask, forces, read_imp = feet.mask, feet.forces, LP.read_impulses
    status, message, bad = "ok", None, -1
    i = 0
    t_step = 0.0
    pc = time.perf_counter
    every = max(1, int(round(0.05 / dt))) if progress is not None else n + 1
    # the loop without Python (native.py) when DART's functions can be bound for this world
    drive = _native_driver(step_fn) if (NATIVE_LOOP and geo_ok) else None
    nat = _native_world(bw) if drive is not None else None
    # why the Python loop runs (None: the loop without Python runs, or was not asked for)
    loop_why = (None if nat is not None or not NATIVE_LOOP else
                f"the compiled contact geometry does not know the feet ({geo_why})" if not geo_ok else
                "the step function has no compiled driver (a kernel generated before it, or plain Python)"
                if drive is None else bw.extra.get("native_why") or "DART's functions could not be bound")
    n_py = min(n, 1) if nat is not None else n  # step 0: no collision detection has run yet
    imp_nat = _native_world(bw) if use_geo and nat is None else None  # the Python loop's impulses

    # compile (or load from Numba's cache) before the clock starts: the wall time is the loop's
    _warm(step_fn, (0, 0, q0, q0, imp, F, FI, R, RX))
    if imp_nat is not None:
        _warm(read_imp, (imp_nat.NP, imp))
    if nat is not None:
        _warm(drive, (1, 1, bool(grf_every_step), bool(timing), F, FI, R, RX, nat.NP, nat.NF))
    rearms = 0
    ev = events
    next_ev = ev.next(0) if ev is not None else 1 << 62
    # the scenario parameters stop_height and stop_tilt (0 = off): the run ends once a girdle's
    # joint line is below the height, or the trunk's |roll| or |pitch| above the angle, checked
    # every STOP_CHECK s on the last recorded sample (a fallen body: sweeps and tuning need not
    # simulate the rest)
    stop_h = float(Pm.get("stop_height", 0.0) or 0.0)
    stop_a = float(Pm.get("stop_tilt", 0.0) or 0.0)
    stop_every = (max(stride, int(round(STOP_CHECK / dt / stride)) * stride) if stop_h > 0 or stop_a > 0
                  else n + 1)
    stopped: dict | None = None

    def fallen(k_exec: int) -> dict | None:
        """Whether the body is down after ``k_exec`` executed steps (its last recorded row)."""
        row = (k_exec - 1) // stride
        if row < 0 or not np.isfinite(R[row, 0]):
            return None
        tr1 = _trace(bw, binding, R[row:row + 1])
        t1 = float(R[row, 0])
        if stop_h > 0:
            low = [(float(tr1[f"{g}.z"][0]), g) for g in bw.scenario.body.girdles if f"{g}.z" in tr1]
            z, g = min(low) if low else (float(tr1["trunk.z"][0]), "trunk")
            if z < stop_h:
                return {"t": t1, "girdle": g, "z": z}
        if stop_a > 0:
            for k in ("trunk.roll", "trunk.pitch"):
                if k in tr1 and abs(float(tr1[k][0])) > stop_a:
                    return {"t": t1, "angle": k.split(".")[1], "value": float(tr1[k][0])}
        return None
    reset_cmd = 1

    def rearm():
        nonlocal rearms
        rearms += 1
        for k in range(nl):
            if want[k] != armed[k]:
                lim_joints[k].setLimitEnforcement(bool(want[k]))
                armed[k] = want[k]

    def dart_step():
        """The step's torques into DART, then World::step (timed in timed runs)."""
        nonlocal t_step
        setF(tau)
        if timing:
            ts = pc()
            wstep() if ev is None else wstep(bool(reset_cmd))
            t_step += pc() - ts
        elif ev is None:
            wstep()
        else:
            wstep(bool(reset_cmd))

    gc_was = gc.isenabled()
    gc.disable()  # the loop makes no reference cycles; a collection pass costs ~1 us per step
    t0 = time.perf_counter()
    try:
        for i in range(n_py):
            if i % every == 0 and progress is not None:
                progress(i * dt, n * dt)
            if i and i % stop_every == 0:
                stopped = fallen(i)
                if stopped is not None:
                    break
            if i == next_ev:
                reset_cmd = ev.apply(i, buf, nat)
                next_ev = ev.next(i + 1)
            q = getP()
            dq = getV()
            if imp_nat is not None and i:  # the sources of the loop without Python (read in Python)
                m = GEO
                if grf_every_step or i % stride == 0:
                    read_imp(imp_nat.NP, imp)
                    m |= LP.GRF_FROM_IMPULSES
            elif grf_every_step or i % stride == 0:  # flags and foot forces from DART's contact list
                m = forces(lastres(), grf)
            else:
                # flags from the toe spheres at the last step's start (loop.foot_contacts), or
                # DART's last collision result (and always on the first step: no detection yet)
                m = GEO if use_geo and i else cmask(lastres())
            bad = step_fn(i, m, q, dq, imp, F, FI, R, RX)
            if bad != -1:
                if bad == -2:
                    rearm()
                else:
                    status = "diverged"
                    buf.copy_back()
                    message = _divergence_message(bad, i * dt, q, dq, buf.view("sig"), bw, binding, bound)
                    break
            dart_step()
        if nat is not None and n > 1 and status == "ok":
            NP, NF = nat.NP, nat.NF
            chunk = min(every, max(1, int(round(0.05 / dt))))  # back in Python (Ctrl-C, progress)
            i = 1
            next_stop = stop_every
            while i < n:
                if i >= next_stop:
                    next_stop += stop_every
                    stopped = fallen(i)
                    if stopped is not None:
                        break
                if progress is not None and i % every == 0:
                    progress(i * dt, n * dt)
                if i == next_ev:
                    reset_cmd = ev.apply(i, buf, nat)
                    next_ev = ev.next(i + 1)
                j, bad = drive(i, min(n, (i // chunk + 1) * chunk, max(next_ev, i + 1)), bool(grf_every_step),
                               bool(timing), F, FI, R, RX, NP, NF)
                if bad == -1:
                    i = j
                    continue
                if bad == -2:  # re-arm in Python, then this step's torques and DART step
                    rearm()
                    dart_step()
                    i = j + 1
                    continue
                i = j
                status = "diverged"
                buf.copy_back()
                message = _divergence_message(bad, i * dt, nat.view(NT.NF_Q), nat.view(NT.NF_DQ),
                                              buf.view("sig"), bw, binding, bound)
                break
            if status == "ok" and stopped is None:
                i = n - 1
            t_step += NF[-1]
    finally:
        wall = time.perf_counter() - t0
        if gc_was:
            gc.enable()
        for J in lim_joints:  # leave the world as built (worlds are reused by sweeps)
            J.setLimitEnforcement(True)
        if ev is not None:
            ev.finish(nat)
        buf.copy_back()
    steps = i if stopped is not None else (i + 1 if status == "ok" else i)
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
    meta = {"scenario": sc.name, "scenario_file": str(Path(sc.path).resolve()),
            "body_file": str(Path(sc.body.path).resolve()), "dt": dt, "record_dt": stride * dt, "params": dict(Pm),
            "body_values": dict(getattr(sc.body, "overrides", None) or {}), "steps": steps,
            "status": status, "message": message or "", "wall_s": wall,
            "loop": "native" if nat is not None else "python", "limit_rearms": rearms,
            **({"loop_fallback": loop_why} if loop_why else {}),
            "leg_lengths": {leg.name: float(sum(sg.length for sg in leg.segments)) for leg in bw.legs},
            # the ground box's top face (x and y ranges, m): a foot beyond it walks on nothing
            "ground_extent": [[-sc.body.ground.size[0] / 2, sc.body.ground.size[0] / 2],
                              [-sc.body.ground.size[1] / 2, sc.body.ground.size[1] / 2]]}
    if ev is not None:
        meta["events"] = ev.describe()
    if stopped is not None:
        meta["stopped"] = {**stopped, "stop_height": stop_h, "stop_tilt": stop_a}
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
        vx = dq[:, 3]  # DART's FreeJoint: dq[3:6] is the origin's velocity in the world frame
        fwd = Rm[:, :, 0]
        pitch = np.arctan2(-fwd[:, 2], np.hypot(fwd[:, 0], fwd[:, 1]))  # the ZYX pitch, whatever the heading
        tr["trunk.roll"] = np.arctan2(Rm[:, 2, 1], Rm[:, 2, 2])
        tr["trunk.yaw"] = np.arctan2(fwd[:, 1], fwd[:, 0])
        # the full 3D pose, for `npgc view`: lateral position and the trunk's orientation as
        # a unit quaternion (trunk frame -> world), from the FreeJoint's rotation vector
        tr["trunk.y"] = q[:, 4]
        th = np.linalg.norm(q[:, 0:3], axis=1)
        half = np.sinc(th / (2 * np.pi)) / 2  # sin(th/2)/th, 1/2 at th = 0
        tr["trunk.qw"] = np.cos(th / 2)
        tr["trunk.qx"], tr["trunk.qy"], tr["trunk.qz"] = (q[:, k] * half for k in range(3))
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
    if bw.root == "free":  # the lateral position, for the top and front views (plots)
        tr["trunk.y"] = q[:, 4]
        tr.update(lateral_points(tr, bw.legs, Rm, q[:, 4]))
    return tr


def write_trace(path: str | Path, result: SimResult) -> Path:
    """Write the trace (and the run's metadata) as NPZ, whole or not at all."""
    from ..io.trace import write_npz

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
    return simulate(bw, b, None, X, duration=duration)


def run_circuit(model, scenario: str | Scenario = "hindlegs", sets=None, overrides=None, compiled=None,
                duration: float | None = None, neurons=None, progress=None, events=(),
                record=None) -> tuple[SimResult, object]:
    """The product path: compile ``model`` (a CheckedModel), bind it to the scenario's body and
    run the generated kernel's ``coupled_step`` in the loop. Returns (result, compiled); the
    result's trace also holds the neuron outputs at the sampled steps under their paths:
    every neuron (``neurons=None``), none (``()``), or those whose path starts with one of the
    given prefixes. ``events``: scenario events (npgdsl.events.Event) in addition to the
    scenario's own ``events:``."""
    from ..run import compile_model

    sc = load_scenario(scenario, sets) if isinstance(scenario, str) else scenario.with_overrides(sets)
    c = compiled or compile_model(model)
    bw = build_world(sc)
    res = run_bound(bw, sc, model, c, overrides, duration=duration, neurons=neurons, progress=progress,
                    events=events, record=record)
    return res, c


def run_bound(bw, sc: Scenario, model, c, overrides=None, duration: float | None = None, *, arrays=None,
              neurons=None, progress=None, events=(), timing: bool = False, record=None) -> SimResult:
    """The one body-run path, on a built world ``bw`` of scenario ``sc`` (npgc sim, sweeps,
    tuning, the benchmarks): the controller's arrays (``arrays`` from a caller's memo, else
    ``c.arrays(overrides)``), bound to the body; the signals at time 0 and u(0) from them
    (docs/internals.md); the scenario's events and ``events``; then the loop."""
    from .events import body_events

    values, P, X, I, D = arrays if arrays is not None else c.arrays(overrides, dt=bw.dt)
    lay = c.layout
    b = bind(bw, model, lay.output_index, lay.signal_index, n_signals=lay.n_signals)
    sig = np.zeros(2 * max(lay.n_signals, 1))
    # signals at time 0, then u(0) from them (docs/internals.md)
    body_sense(bw.skel.getPositions(), bw.skel.getVelocities(), np.zeros(len(bw.feet)), np.zeros(len(bw.feet)),
               b.B, b.BI, b.BS, sig)
    body_init_fibres(b.B, b.BI, b.BS)
    c.kernel.init_outputs(X, P, I, D, sig)
    record = record or model.record  # --record, else the circuit's `record` statements
    if record:  # globs of outputs and states (Layout.record_index), as a run without a body takes them
        from ..run import _chosen

        rec = _chosen(lay, record)
    else:
        paths = lay.neurons if neurons is None else [p for p in lay.neurons if p.startswith(tuple(neurons))]
        rec = {p: lay.output_index(p) for p in paths}
    evs = body_events(tuple(getattr(sc, "events", ())) + tuple(events or ()), bw, b, c, overrides)
    res = simulate(bw, b, c.kernel.loop_step, X, P, I, D, sig, duration=duration, record_x=rec,
                   progress=progress, events=evs, timing=timing)
    res.final_x = X  # the controller's state at the end (tools/cat_start.py starts from it)
    res.final_q, res.final_dq = np.array(bw.skel.getPositions()), np.array(bw.skel.getVelocities())
    res.final_bs = np.array(b.BS)
    return res
