"""Does a half body walk? The verdict of issue 4's walking experiments, the joint timing of
biomech.md 5d, and the ``walks`` metrics of ``npgc tune`` (docs/analysis.md, docs/sweeps.md).

Formerly tools/gaitlib.py's ``judge``, ``joint_timing`` and ``timing_ok`` and tools/tune_gait.py's
scores; now one place, on :func:`npgdsl.analysis.analyze` (its debouncing, cycles and collapse)
and the trace's stick points (npgdsl/body/kinematics.py, the project's one forward kinematics).

:func:`judge` takes a trace, the run's status and its body (a ``BodySpec``) and the legs; a run
*walks* when it did not fall (``analyze``'s fall, which includes a girdle collapse, or a standing
girdle lower than ``WALK_GIRDLE_MIN``), has >= 4 cycles per leg, speed 0.5-0.7 m/s, period
CV < 5 %, left-right phase 0.5 +- 0.1, the inner joints clear of the ground (only the feet touch
it) and no joint within 1 deg of a hard limit more than 0.2 % of the time.
"""
from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np

from .summary import GIRDLE_LEGS, analyze, leg_cycles

# The walking verdict's bands (issue 4; docs/walking.md, docs/deviations.md section 5)
WALK_SPEED = (0.5, 0.7)  # not in the paper: m/s
WALK_PHASE_TOL = 0.1  # not in the paper: |left-right phase - 0.5|
WALK_CV_MAX = 0.05  # not in the paper
WALK_CYCLES_MIN = 4  # not in the paper
WALK_GIRDLE_MIN = 0.17  # not in the paper: m; a standing girdle lower than this does not walk (cat hip 0.20-0.24 m)
WALK_LIMIT_TOL = math.radians(1.0)  # not in the paper: "near a hard limit"
WALK_LIMIT_MAX = 0.002  # not in the paper: fraction of the window allowed near a hard limit

GIRDLE_JOINTS = {"hip": ("hip", "knee", "ankle"), "shoulder": ("shoulder", "elbow", "wrist")}


def girdle_of(legs: Sequence[str]) -> str:
    for g, ls in GIRDLE_LEGS.items():
        if set(legs) <= set(ls):
            return g
    raise ValueError(f"legs {tuple(legs)} are not one girdle's pair")


def judge(trace: Mapping[str, Any], status: str, body, legs: Sequence[str], settle: float = 2.0,
          t_end: float | None = None) -> dict:
    """Gait metrics of one half-body run plus the verdict ``walks`` and the reasons it fails."""
    tr = trace
    out: dict[str, Any] = {"status": status, "t_end": t_end}
    fails = []
    if status != "ok" or len(tr["time"]) < 10 or tr["time"][-1] < settle + 2:
        out.update(walks=False, fails=["diverged" if status != "ok" else "short"])
        return out
    girdle = girdle_of(legs)
    joints = GIRDLE_JOINTS[girdle]
    s = analyze(tr, settle=settle)
    out["speed"] = s.speed_mean
    out["phase"] = s.phase_left_right
    t = np.asarray(tr["time"])
    w = t >= settle
    gz = np.asarray(tr[f"{girdle}.z"])
    gd = s.girdles.get(girdle)
    ref = gd.standing
    out["girdle_z"] = float(np.mean(gz[w]))
    out["girdle_z_min"] = float(np.min(gz[w]))
    out["girdle_z_sd"] = float(np.std(gz[w]))
    fell = bool(s.fell) or (ref is not None and ref < WALK_GIRDLE_MIN)
    out["fell"] = fell
    per, cv, duty, st, sw = [], [], [], [], []
    for leg in legs:
        lg = s.legs.get(leg)
        if lg is None or lg.cycles < 3:
            per.append(None)
            continue
        per.append(lg.cycle_period)
        cv.append(lg.cycle_period_cv or 0.0)
        duty.append(lg.duty_factor)
        st.append(lg.stance_duration)
        sw.append(lg.swing_duration)
    out["cycles"] = min((s.legs[l].cycles if l in s.legs else 0) for l in legs)
    out["period"] = float(np.mean([p for p in per if p is not None])) if any(p is not None for p in per) else None
    out["cv"] = max(cv) if cv else None
    out["duty"] = float(np.mean(duty)) if duty else None
    out["stance"] = float(np.mean(st)) if st else None
    out["swing"] = float(np.mean(sw)) if sw else None
    ext = [r.extensor_duration for k, r in s.npg.items() if r.extensor_duration]
    flx = [r.flexor_duration for k, r in s.npg.items() if r.flexor_duration]
    out["npg_extensor"] = float(np.mean(ext)) if ext else None
    out["npg_flexor"] = float(np.mean(flx)) if flx else None
    near = 0.0
    jr = {}
    lim = []
    for leg in legs:
        for j in body.legs[leg].joints:
            a = np.asarray(tr[f"{j.name}.angle"])[w]
            jr[j.name] = (float(np.degrees(a.min())), float(np.degrees(a.max())))
            frac = float(np.mean((a < j.lower + WALK_LIMIT_TOL) | (a > j.upper - WALK_LIMIT_TOL)))
            near = max(near, frac)
            lim.append((frac, j.name))
    out["joints"] = jr
    out["at_hard_limit"] = near
    # clearance: nothing but the foot touches the ground. Only the toe sphere collides in DART,
    # so check geometrically (the trace's stick points) that the two inner joints (knee and
    # ankle, elbow and wrist) stay higher than the radius of the capsules that meet there
    clear = []
    for leg in legs:
        segs = body.legs[leg].segments
        for k, jn in enumerate(joints[1:3]):
            z = np.asarray(tr[f"{leg}.{jn}.z"])
            r = max(segs[k].radius, segs[k + 1].radius)
            clear.append(float(np.min(z[w])) - r)
    out["joint_clearance"] = min(clear)
    out["limit_worst"] = max(lim)[1] if max(lim)[0] > 0 else None
    p = np.asarray(tr["trunk.pitch"])[w]
    out["pitch"] = (float(np.degrees(p.min())), float(np.degrees(p.max())))
    drag = []
    for leg in legs:
        ek, fk = f"{leg}.npg.extensor.H", f"{leg}.npg.flexor.H"
        if ek in tr and fk in tr:
            flex = (np.asarray(tr[fk]) > np.asarray(tr[ek]))[w]
            c = np.asarray(tr[f"{leg}.contact"])[w] > 0.5
            if flex.any():
                drag.append(float(np.mean(c[flex])))
    out["drag"] = max(drag) if drag else None
    if girdle == "hip":
        out["ankle_min_anat"] = min(180 + jr[f"{leg}.ankle"][0] for leg in legs)
        th = [np.degrees(-(p + np.asarray(tr[f"{leg}.hip.angle"])[w])) for leg in legs]
        out["thigh_range"] = (float(min(x.min() for x in th)), float(max(x.max() for x in th)))
    out["support_force"] = float(np.mean(np.asarray(tr["support.force"])[w])) if "support.force" in tr else None
    if fell:
        fails.append("fell")
    if out["cycles"] < WALK_CYCLES_MIN:
        fails.append("cycles")
    if out["speed"] is None or not (WALK_SPEED[0] <= out["speed"] <= WALK_SPEED[1]):
        fails.append("speed")
    if out["cv"] is None or out["cv"] >= WALK_CV_MAX:
        fails.append("cv")
    if out["phase"] is None or abs(out["phase"] - 0.5) > WALK_PHASE_TOL:
        fails.append("phase")
    if out["joint_clearance"] <= 0.0:
        fails.append("clearance")
    if out["at_hard_limit"] > WALK_LIMIT_MAX:
        fails.append("hard-limit")
    out["fails"] = fails
    out["walks"] = not fails
    return out


# --------------------------------------------------------------------------
# Scores (formerly tools/tune_gait.py)
# --------------------------------------------------------------------------


def partial(j: dict) -> float:
    """0..1 credit for a run that does not walk (so that a search is not blind); 1 if it walks."""
    if j.get("walks"):
        return 1.0
    c = min(j.get("cycles") or 0, 8) / 8.0
    s = j.get("speed")
    sp = max(0.0, 1.0 - abs(s - 0.6) / 0.4) if s is not None else 0.0
    alive = 0.0 if j.get("fell", True) else 1.0
    p = 0.4 * c * alive + 0.3 * sp * alive + 0.3 * c
    p -= 0.05 * len(j.get("fails", []))
    p -= 0.3 * min(1.0, (j.get("at_hard_limit") or 0.0) / 0.05)
    m = j.get("joint_clearance")
    if m is not None and m <= 0:
        p -= 0.2 * min(1.0, -m / 0.005)
    return p


def cat_error(j: dict) -> float:
    """How far the gait is from the cat (biomech.md 5d), each term 1 at 10 % / 10 deg past its
    edge: toe drag in swing above 10 % of the flexor phase; ankle dorsiflexion below 100 deg
    anatomical; thigh more than 10 deg behind vertical at the PEP (the cat's stays 9 deg forward)."""
    e = max(0.0, (j.get("drag") or 0.0) - 0.1) / 0.1
    if j.get("ankle_min_anat") is not None:
        e += max(0.0, 100.0 - j["ankle_min_anat"]) / 10.0
    if j.get("thigh_range") is not None:
        e += max(0.0, -j["thigh_range"][0] - 10.0) / 10.0
    return e


def walk_error(j: dict) -> float | None:
    """The distance of a walking run from the cat bands of biomech.md 5c (each term 1 at the edge
    of its band): |speed - 0.6|/0.03 + |phase - 0.5|/0.1 + max(0, 0.9 - period)/0.1 +
    max(0, 0.28 - swing)/0.04. None when the run has no speed, phase or period."""
    if j.get("speed") is None or j.get("phase") is None or j.get("period") is None:
        return None
    e = abs(j["speed"] - 0.6) / 0.03 + abs(j["phase"] - 0.5) / 0.1
    e += max(0.0, 0.9 - j["period"]) / 0.1 + max(0.0, 0.28 - (j.get("swing") or 0.0)) / 0.04
    return e


# metric name -> description: what a body run of a half body adds to the sweep / tune metrics
WALK_METRICS = {
    "walks": "the run walks (judge: no fall, cycles, speed, CV, phase, clearance, hard limits)",
    "walk_partial": "0..1 credit of a run that does not walk (1 if it walks)",
    "walk_score": "-1 if the run walks, else -0.1 * walk_partial (sum it over a battery: -runs that walk)",
    "walk_error": "distance from the cat bands (speed, phase, period, swing), 0 at the centre",
    "cat_error": "distance from the cat's joint pattern (toe drag, ankle, thigh at PEP)",
    "joint_clearance": "m: inner joints above their capsule radius (> 0: only the feet touch the ground)",
    "at_hard_limit": "largest fraction of the window a joint spends within 1 deg of a hard limit",
    "toe_drag": "largest fraction of the flexor phase with the foot in contact",
    "girdle_z_min": "m: lowest girdle height in the window",
}


def walk_metrics(trace: Mapping[str, Any], status: str, body, legs: Sequence[str], settle: float) -> dict:
    """The ``WALK_METRICS`` of a half-body run (all None for other legs, e.g. the whole cat)."""
    try:
        girdle_of(legs)
    except ValueError:
        return {k: None for k in WALK_METRICS}
    j = judge(trace, status, body, legs, settle)
    p = partial(j)
    return {"walks": bool(j.get("walks")), "walk_partial": p,
            "walk_score": -1.0 if j.get("walks") else -0.1 * p, "walk_error": walk_error(j),
            "cat_error": cat_error(j) if "speed" in j else None, "joint_clearance": j.get("joint_clearance"),
            "at_hard_limit": j.get("at_hard_limit"), "toe_drag": j.get("drag"), "girdle_z_min": j.get("girdle_z_min")}


# --------------------------------------------------------------------------
# Joint timing (biomech.md 5d)
# --------------------------------------------------------------------------


def joint_timing(trace, legs: Sequence[str], settle: float = 2.0, yield_window: float = 0.15) -> dict:
    """The phase pattern of biomech.md 5d, per leg, averaged over the analysed cycles.

    Hind legs (DART signs: hip + = extension, knee + = flexion, ankle + = extension):
      hip_ext_stance   fraction of stance samples (debounced contact) in which the hip extends
      hip_ext_loaded   the same over the stance samples with a vertical GRF above 1 N (a toe that
                       drags in early swing counts as contact, not as load)
      hip_flex_swing   fraction of swing samples in which the hip flexes
      knee_yield       deg of knee flexion in the first 150 ms after touchdown
      ankle_yield      deg of ankle dorsiflexion in the first 150 ms after touchdown
      ankle_push       deg of ankle extension from its stance minimum to liftoff
    Forelegs (shoulder + = retraction, elbow + = extension, wrist + = flexion):
      shoulder_ret_stance, shoulder_pro_swing (fractions), elbow_yield (deg of elbow flexion in
      the first 150 ms), wrist_stance (mean wrist angle in stance, deg; < 0 = hyperextended),
      wrist_swing_max (deg of flexion in swing).
    Angles in degrees, ranges of motion over the window per joint (anatomical where biomech.md
    uses anatomical angles: knee 180 - q, ankle 180 + q, elbow 180 + q)."""
    t = np.asarray(trace["time"])
    hind = girdle_of(legs) == "hip"
    out = {}
    for leg in legs:
        cyc = leg_cycles(t, trace[f"{leg}.contact"], settle)
        if not cyc:
            continue
        j0, j1, j2 = GIRDLE_JOINTS["hip" if hind else "shoulder"]
        a0 = np.degrees(np.asarray(trace[f"{leg}.{j0}.angle"]))
        a1 = np.degrees(np.asarray(trace[f"{leg}.{j1}.angle"]))
        a2 = np.degrees(np.asarray(trace[f"{leg}.{j2}.angle"]))
        d0 = np.gradient(a0, t)
        grf = np.asarray(trace[f"{leg}.grf"]) if f"{leg}.grf" in trace else None
        rec: dict[str, list] = {}

        def add(k, v):
            rec.setdefault(k, []).append(float(v))

        for td, lo, nx in cyc:
            st = (t >= td) & (t < lo)
            sw = (t >= lo) & (t < nx)
            ey = (t >= td) & (t <= td + yield_window)
            i_td = int(np.searchsorted(t, td))
            i_lo = min(int(np.searchsorted(t, lo)), len(t) - 1)
            if not st.any() or not sw.any():
                continue
            if hind:
                add("hip_ext_stance", np.mean(d0[st] > 0))
                if grf is not None and (st & (grf > 1.0)).any():
                    add("hip_ext_loaded", np.mean(d0[st & (grf > 1.0)] > 0))
                add("hip_flex_swing", np.mean(d0[sw] < 0))
                add("knee_yield", a1[ey].max() - a1[i_td])
                add("ankle_yield", a2[i_td] - a2[ey].min())
                add("ankle_push", a2[i_lo] - a2[st].min())
                add("hip_td", a0[i_td])
                add("hip_lo", a0[i_lo])
            else:
                add("shoulder_ret_stance", np.mean(d0[st] > 0))
                if grf is not None and (st & (grf > 1.0)).any():
                    add("shoulder_ret_loaded", np.mean(d0[st & (grf > 1.0)] > 0))
                add("shoulder_pro_swing", np.mean(d0[sw] < 0))
                add("elbow_yield", a1[i_td] - a1[ey].min())
                add("wrist_stance", a2[st].mean())
                add("wrist_swing_max", a2[sw].max())
                add("shoulder_td", a0[i_td])
                add("shoulder_lo", a0[i_lo])
        w = t >= settle
        d = {k: float(np.mean(v)) for k, v in rec.items()}
        pitch = np.degrees(np.asarray(trace["trunk.pitch"]))
        if hind:
            d["rom_hip"] = float(np.ptp(a0[w]))
            d["knee_anat"] = (float(180 - a1[w].max()), float(180 - a1[w].min()))
            d["ankle_anat"] = (float(180 + a2[w].min()), float(180 + a2[w].max()))
            thigh = -(pitch + a0)  # thigh forward of vertical, deg
            d["thigh_fwd"] = (float(thigh[w].min()), float(thigh[w].max()))
        else:
            d["rom_shoulder"] = float(np.ptp(a0[w]))
            d["elbow_anat"] = (float(180 + a1[w].min()), float(180 + a1[w].max()))
            hum = pitch + a0  # humerus behind vertical, deg
            d["humerus_back"] = (float(hum[w].min()), float(hum[w].max()))
            d["wrist"] = (float(a2[w].min()), float(a2[w].max()))
        out[leg] = d
    return out


def timing_ok(tm: dict, legs: Sequence[str]) -> dict:
    """Pass/fail of the 5d pattern per leg."""
    hind = girdle_of(legs) == "hip"
    res = {}
    for leg, d in tm.items():
        if hind:
            res[leg] = {"hip extends in stance (foot loaded, GRF > 1 N)": d.get("hip_ext_loaded", 0) >= 0.9,
                        "hip flexes in swing": d.get("hip_flex_swing", 0) >= 0.6,
                        "knee yields after touchdown": d.get("knee_yield", 0) >= 2.0,
                        "ankle yields at touchdown": d.get("ankle_yield", 0) >= 2.0,
                        "ankle extends in late stance": d.get("ankle_push", 0) >= 5.0}
        else:
            res[leg] = {"shoulder retracts in stance (paw loaded, GRF > 1 N)": d.get("shoulder_ret_loaded", 0) >= 0.9,
                        "shoulder protracts in swing": d.get("shoulder_pro_swing", 0) >= 0.6,
                        "elbow yields after touchdown": d.get("elbow_yield", 0) >= 2.0,
                        "wrist hyperextended in stance": d.get("wrist_stance", 0) < 0.0}
    return res
