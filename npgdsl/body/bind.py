"""Binding a circuit to a body: names checked, and the flat arrays B, BI, BS packed.

* :func:`check_binding` (model, body) -> diagnostics (code E080, at the circuit's span, with a
  did-you-mean) for every leg, muscle, foot, signal and actuator the circuit names that the
  body does not have. The front end calls it from its ``bindings`` pass.
* :func:`bind` (world, model, output_index, signal_index) -> :class:`Binding`: the arrays the
  compiled ``body_sense``/``body_actuate`` read (layout in :mod:`npgdsl.body.muscles`).

A circuit leg (``Leg.path``) binds to the body leg of the same name, or, for a dotted path,
of its last component (``cat.LH`` -> ``LH``). A circuit foot binds to the body foot of that
name or alias (``foot``/``paw`` for the hind foot, ``hand``/``paw``/``foot`` for the fore).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from ..diagnostics import Diagnostic, did_you_mean
from ..errors import UserError
from . import muscles as MK
from .schema import BodySpec, LegSpec

QTY = {"length": MK.Q_LENGTH, "velocity": MK.Q_VELOCITY, "force": MK.Q_FORCE, "contact": MK.Q_CONTACT,
       "grf": MK.Q_GRF, "trunk": MK.Q_TRUNK}


def trunk_subject(subject: str, root: str) -> int:
    """The signal table's subject of a trunk signal: the subject's code (npgdsl.lang.trunksig) plus
    TRUNK_FREE for a free root (the FreeJoint's rotation vector and velocities) rather than the
    support's pitch joint."""
    from ..lang.trunksig import TRUNK_CODES, TRUNK_FREE

    return TRUNK_CODES[subject] + (TRUNK_FREE if root == "free" else 0)


def body_leg_name(path: str, body: BodySpec) -> Optional[str]:
    if path in body.legs:
        return path
    last = path.rsplit(".", 1)[-1]
    return last if last in body.legs else None


def _foot_of(leg: LegSpec, name: str):
    for k, f in enumerate(leg.feet):
        if name == f.short or name in f.aliases:
            return k, f
    return None, None


def check_binding(model, body: BodySpec, legs_present=None) -> tuple[Diagnostic, ...]:
    """Every body name the circuit uses must exist (and, if ``legs_present`` is given, be
    part of the scenario). Returns diagnostics; an empty tuple means the circuit binds."""
    diags = []
    legmap = {}
    for leg in model.legs:
        bl = body_leg_name(leg.path, body)
        where = leg.instance_span or leg.span
        if bl is None:
            diags.append(Diagnostic("E080", f"leg '{leg.path}' is not a leg of body '{body.name}'", where,
                                    did_you_mean(leg.path.rsplit('.', 1)[-1], body.legs) or
                                    f"the body's legs are {', '.join(body.legs)}"))
            continue
        if legs_present is not None and bl not in legs_present:
            diags.append(Diagnostic("E080", f"leg '{leg.path}' is not part of this scenario (it has {', '.join(legs_present)})",
                                    where, "choose a scenario with this leg"))
            continue
        legmap[leg.path] = bl
        bleg = body.legs[bl]
        names = [m.short for m in bleg.muscles]
        for mu in leg.muscles:
            if mu not in names:
                diags.append(Diagnostic("E080", f"muscle '{mu}' is not a muscle of body leg '{bl}' ({bleg.type})",
                                        leg.name_spans.get(mu, leg.span),
                                        did_you_mean(mu, names) or f"its muscles are {', '.join(names)}"))
        fnames = [n for f in bleg.feet for n in (f.short,) + f.aliases]
        for ft in leg.feet:
            if _foot_of(bleg, ft)[0] is None:
                diags.append(Diagnostic("E080", f"foot '{ft}' is not a foot of body leg '{bl}'",
                                        leg.name_spans.get(ft, leg.span),
                                        did_you_mean(ft, fnames) or f"its feet are {', '.join(fnames)}"))
    reported = {(d.span.line, d.span.col, d.message) for d in diags if d.span}
    for s in model.signals:
        if s.quantity == "trunk":
            continue  # every body has a trunk; its subject was checked by the front end
        bl = legmap.get(s.leg) or body_leg_name(s.leg, body)
        if bl is None or (legs_present is not None and bl not in legs_present):
            continue  # the leg's own diagnostic covers it
        bleg = body.legs[bl]
        if s.quantity in ("contact", "grf"):
            if _foot_of(bleg, s.subject)[0] is None:
                fn = [n for f in bleg.feet for n in (f.short,) + f.aliases]
                d = Diagnostic("E080", f"foot '{s.subject}' is not a foot of body leg '{bl}'", s.span,
                               did_you_mean(s.subject, fn) or f"its feet are {', '.join(fn)}")
                if (s.span.line, s.span.col, d.message) not in reported:
                    diags.append(d)
        else:
            names = [m.short for m in bleg.muscles]
            if s.subject not in names:
                d = Diagnostic("E080", f"muscle '{s.subject}' is not a muscle of body leg '{bl}'", s.span,
                               did_you_mean(s.subject, names) or f"its muscles are {', '.join(names)}")
                if (s.span.line, s.span.col, d.message) not in reported:
                    diags.append(d)
    for a in model.actuators:
        bl = legmap.get(a.leg) or body_leg_name(a.leg, body)
        if bl is None or (legs_present is not None and bl not in legs_present):
            continue
        names = [m.short for m in body.legs[bl].muscles]
        if a.muscle not in names:
            diags.append(Diagnostic("E080", f"motor neuron '{a.neuron}' drives '{a.muscle}', not a muscle of body leg '{bl}'",
                                    a.span, did_you_mean(a.muscle, names)))
    return tuple(diags)


@dataclass
class Binding:
    B: np.ndarray
    BI: np.ndarray
    BS: np.ndarray
    muscles: list  # MuscleSpec, in kernel order
    feet: list  # FootSpec, in kernel order (= world.feet)
    x_index: np.ndarray  # per muscle: index into X of its motor neuron (-1: none)
    signals: list = field(default_factory=list)  # (signal name, slot, quantity, subject index)
    n_signals: int = 0
    uses_grf: bool = False

    def muscle_state(self, m: int, what: int) -> float:
        return float(self.BS[int(self.BI[MK.H_OMS]) + m * MK.MS + what])

    def initial_state(self) -> np.ndarray:
        return self._bs0.copy()


def bind(bw, model=None, output_index: Callable[[str], int] | None = None,
         signal_index: Callable[[str], int] | None = None, n_signals: int | None = None) -> Binding:
    """Pack the body of world ``bw`` for the kernel.

    With a ``model`` (CheckedModel), each muscle's motor neuron is found among
    ``model.actuators`` and its X index is ``output_index(neuron_path)``; each model signal
    gets slot ``signal_index(name)`` (default: its position in ``model.signals``). Without a
    model (open-loop runs and tests), muscle i reads its excitation from ``X[i]``.
    """
    body = bw.scenario.body
    P = bw.scenario.params
    muscles = bw.muscles
    feet = [f for f, _ in bw.feet]
    midx = {m.name: i for i, m in enumerate(muscles)}
    x_index = np.full(len(muscles), -1, dtype=np.int64)
    sigs = []
    if model is None:
        x_index[:] = np.arange(len(muscles))
    else:
        diags = check_binding(model, body, bw.scenario.legs)
        if diags:
            from ..diagnostics import render

            raise UserError("E080", "the circuit does not bind to the body:\n" + "\n".join(render(d) for d in diags),
                            diags[0].hint)
        if output_index is None:
            raise ValueError("bind(model=...) needs output_index (Layout.output_index)")
        for a in model.actuators:
            bl = body_leg_name(a.leg, body)
            x_index[midx[f"{bl}.{a.muscle}"]] = int(output_index(a.neuron))
        for k, s in enumerate(model.signals):
            bl = body_leg_name(s.leg, body)
            slot = int(signal_index(s.name)) if signal_index is not None else k
            if s.quantity == "trunk":
                sigs.append((s.name, slot, MK.Q_TRUNK, trunk_subject(s.subject, bw.root)))
                continue
            if s.quantity in ("contact", "grf"):
                fk = next(i for i, f in enumerate(feet) if f.leg == bl and (f.short == s.subject or s.subject in f.aliases))
                sigs.append((s.name, slot, QTY[s.quantity], fk))
            else:
                sigs.append((s.name, slot, QTY[s.quantity], midx[f"{bl}.{s.subject}"]))
        if n_signals is None:
            n_signals = len(model.signals)
    spans = [(i, sp) for i, m in enumerate(muscles) for sp in m.spans]
    limits = [(bw.dof[j.name], j.soft) for leg in bw.legs for j in leg.joints if j.soft is not None]
    gforces = []
    if bw.root == "support" and P.get("push", 0.0) != 0.0:
        gforces.append((bw.root_dofs[0], P["push"]))
    nm, ns, nk, nl, ng = len(muscles), len(spans), len(sigs), len(limits), len(gforces)
    # BI
    omi = MK.H_SIZE
    osi = omi + nm * MK.MI
    oki = osi + ns * MK.SI
    oli = oki + nk * MK.KI
    ogi = oli + nl * MK.LI
    BI = np.zeros(ogi + ng * MK.GI, dtype=np.int64)
    omf = 0
    osf = omf + nm * MK.MF
    olf = osf + ns * MK.SF
    ogf = olf + nl * MK.LF
    B = np.zeros(ogf + ng * MK.GF)
    oms = 0
    oss = oms + nm * MK.MS
    ojs = oss + ns
    BS = np.zeros(ojs + bw.ndofs)
    hdr = {MK.H_NM: nm, MK.H_NS: ns, MK.H_NK: nk, MK.H_NF: len(feet), MK.H_ND: bw.ndofs, MK.H_NL: nl, MK.H_NG: ng,
           MK.H_OMI: omi, MK.H_OSI: osi, MK.H_OKI: oki, MK.H_OLI: oli, MK.H_OGI: ogi, MK.H_OMF: omf,
           MK.H_OSF: osf, MK.H_OLF: olf, MK.H_OGF: ogf, MK.H_OMS: oms, MK.H_OSS: oss, MK.H_OJS: ojs}
    for k, v in hdr.items():
        BI[k] = v
    scale = P.get("fmax_scale", 1.0)
    a0 = P.get("activation_init", 0.0)
    s0 = 0
    for i, m in enumerate(muscles):
        o = omi + i * MK.MI
        BI[o + MK.MI_TENDON] = 1 if m.lt0 > 0 else 0
        BI[o + MK.MI_XIDX] = x_index[i]
        BI[o + MK.MI_SPAN0] = s0
        BI[o + MK.MI_NSPAN] = len(m.spans)
        s0 += len(m.spans)
        f = omf + i * MK.MF
        c = m.curves
        vals = {MK.MF_FMAX: m.fmax * scale, MK.MF_L0: m.l0, MK.MF_LREF: m.l_ref, MK.MF_LT0: m.lt0,
                MK.MF_TACT: m.tact, MK.MF_TDEACT: m.tdeact, MK.MF_LMAX: m.lmax, MK.MF_BETA: c["beta"],
                MK.MF_OMEGA: c["omega"], MK.MF_RHO: c["rho"], MK.MF_VMAX: c["vmax"], MK.MF_CV0: c["cv0"],
                MK.MF_CV1: c["cv1"], MK.MF_AV0: c["av0"], MK.MF_AV1: c["av1"], MK.MF_AV2: c["av2"],
                MK.MF_BV: c["bv"], MK.MF_C1: c["c1"], MK.MF_K1: c["k1"], MK.MF_LR1: c["lr1"],
                MK.MF_ETA: c["eta"], MK.MF_C2: c["c2"], MK.MF_K2: c["k2"], MK.MF_LR2: c["lr2"],
                MK.MF_CT: c.get("ct", MK.TENDON["ct"]), MK.MF_KT: c.get("kt", MK.TENDON["kt"]),
                MK.MF_LRT: c.get("lrt", MK.TENDON["lrt"]), MK.MF_ACT0: a0}
        for k, v in vals.items():
            B[f + k] = v
        BS[oms + i * MK.MS + MK.MS_ACT] = P.get(f"{m.name}.activation", a0)  # a start state's, or every muscle's
        BS[oms + i * MK.MS + MK.MS_X] = m.x_ref
    for s, (i, sp) in enumerate(spans):
        o = osi + s * MK.SI
        BI[o + MK.SI_TYPE] = sp.kind
        BI[o + MK.SI_DOF] = bw.dof[sp.joint]
        BI[o + MK.SI_MUSCLE] = i
        f = osf + s * MK.SF
        B[f + MK.SF_R] = sp.r
        B[f + MK.SF_THREF] = sp.theta_ref
        B[f + MK.SF_A] = sp.a
        B[f + MK.SF_B] = sp.b
        B[f + MK.SF_GREF] = sp.gamma_ref
        B[f + MK.SF_SIGN] = sp.sign
    for k, (name, slot, qty, subj) in enumerate(sigs):
        o = oki + k * MK.KI
        BI[o + MK.KI_SLOT] = slot
        BI[o + MK.KI_QTY] = qty
        BI[o + MK.KI_SUBJ] = subj
    for k, (d, soft) in enumerate(limits):
        BI[oli + k * MK.LI] = d
        f = olf + k * MK.LF
        B[f + MK.LF_LO], B[f + MK.LF_HI], B[f + MK.LF_K], B[f + MK.LF_W], B[f + MK.LF_TMAX] = soft
    for k, (d, val) in enumerate(gforces):
        BI[ogi + k * MK.GI] = d
        B[ogf + k * MK.GF] = val
    b = Binding(B, BI, BS, list(muscles), feet, x_index, sigs, n_signals or 0,
                any(q == MK.Q_GRF for _, _, q, _ in sigs))
    b._bs0 = BS.copy()
    return b


def body_checker(body: BodySpec | str, legs_present=None):
    """A ``frontend.BodyChecker``: ``check_files(..., body_checker=body_checker(body))``."""
    if not isinstance(body, BodySpec):
        from .schema import load_body

        body = load_body(body)

    def check(model):
        return check_binding(model, body, legs_present)

    return check
