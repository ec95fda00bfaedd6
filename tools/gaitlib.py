"""Shared machinery of tools/tune_gait.py and tools/acceptance.py: run a walking experiment
through the product path (``npgdsl.body.sim.run_circuit``) with a *candidate* (changes to the
body file, the scenario's parameters and the circuit's ``param``s) under a *perturbation*
(one condition of the robustness battery), and judge the gait.

A candidate is a flat dict of named values:

    "body:<dotted key path in the body YAML>"   a string with a unit ("44 N", "1.5 cm") or None
                                                 (None deletes the key; used to swap keys such as
                                                 PB's ``natural_length`` for ``l0``)
    "scn:<scenario parameter>"                   SI float (support_height, LH.hip, ...)
    "circ:<circuit param>"                       SI float (ip_drive, moss_gate, ...)

The body is rebuilt from the YAML data with the changes applied and validated by the same
pydantic schema and resolver as ``load_body``, so a candidate means exactly what the same
values written into ``circuits/bodies/cat.yaml`` mean.

A perturbation is a dict ``{param: (op, value)}`` on scenario parameters, ``op`` one of
``set``, ``add``, ``mul``. ``BATTERY`` lists the standard conditions.
"""
from __future__ import annotations

import copy
import dataclasses
import math
from pathlib import Path
from typing import Any, Mapping

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CIRCUITS = {"hindlegs": "circuits/hindlegs.circuit", "forelegs": "circuits/forelegs.circuit"}
LEGS = {"hindlegs": ("LH", "RH"), "forelegs": ("LF", "RF")}
JOINTS = {"hindlegs": ("hip", "knee", "ankle"), "forelegs": ("shoulder", "elbow", "wrist")}
GIRDLE = {"hindlegs": "hip", "forelegs": "shoulder"}
SEG = {"hindlegs": ("thigh", "shank", "foot"), "forelegs": ("humerus", "radius", "hand")}
LEG_TYPE = {"hindlegs": "hind", "forelegs": "fore"}
NEURON_PREFIXES = ("LH.npg.", "RH.npg.", "LF.npg.", "RF.npg.")

# A support moved by dh starts with the trunk pitched so that the legs' girdle starts at the
# same height (girdle 0.28 m from the pivot; hind: + pitch = front lower, so a higher front
# support needs a more negative pitch; fore: the pivot is at the rear, the opposite sign);
# without it a raised support leaves the stance foot of the start posture in the air.
PIVOT_TO_GIRDLE = 0.28


def support_shift(exp: str, dh: float) -> dict[str, tuple[str, float]]:
    """Support moved by ``dh``; the trunk starts pitched so that the girdle starts at the same
    height, and the girdle joints of both legs turned back by the same angle, so that the legs
    start in the same posture in the world frame (their start angles are relative to the trunk)."""
    sign = -1.0 if exp == "hindlegs" else 1.0
    dp = sign * math.asin(dh / PIVOT_TO_GIRDLE)
    j0 = JOINTS[exp][0]
    out = {"support_height": ("add", dh), "start_pitch": ("add", dp)}
    for leg in LEGS[exp]:
        out[f"{leg}.{j0}"] = ("add", -dp)
    return out


# The robustness battery: name -> perturbation. "dt/2" is also the convergence check.
BATTERY: dict[str, dict[str, tuple[str, float]]] = {
    "nominal": {},
    "dt/2": {"dt": ("mul", 0.5)},
    "support+1cm": support_shift("hindlegs", 0.01),
    "support-1cm": support_shift("hindlegs", -0.01),
    "fmax*0.9": {"fmax_scale": ("set", 0.9)},
    "fmax*1.1": {"fmax_scale": ("set", 1.1)},
    "v0=0.3": {"start_speed": ("set", 0.3)},
    "v0=0.8": {"start_speed": ("set", 0.8)},
    "damping*0.75": {"support_damping": ("mul", 0.75)},
    "damping*1.33": {"support_damping": ("mul", 1.33)},
    "pitch-1.5deg": {"start_pitch": ("add", math.radians(-1.5))},
    "stance hip-4deg": {"LH.hip": ("add", math.radians(-4))},
    "stance hip+4deg": {"LH.hip": ("add", math.radians(4))},
    "v0=0.6": {"start_speed": ("set", 0.6)},
}
FORE_BATTERY: dict[str, dict[str, tuple[str, float]]] = {
    k: v for k, v in BATTERY.items() if not k.startswith(("damping", "pitch", "stance"))}
FORE_BATTERY.update({"support+1cm": support_shift("forelegs", 0.01), "support-1cm": support_shift("forelegs", -0.01),
                     "push*0.5": {"push": ("mul", 0.5)}, "push*1.5": {"push": ("mul", 1.5)}})


def battery_for(scenario: str) -> dict:
    return BATTERY if scenario == "hindlegs" else FORE_BATTERY


# --------------------------------------------------------------------------
# Building and running
# --------------------------------------------------------------------------


def _set_path(d: dict, path: str, value):
    keys = path.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    if value is None:
        d.pop(keys[-1], None)
    else:
        d[keys[-1]] = copy.deepcopy(value)


class Runner:
    """Compiles the experiment's circuit once and runs candidates under perturbations.

    One per process (tools/tune_gait.py's workers each build one)."""

    def __init__(self, scenario: str, scenario_path: str | None = None):
        from npgdsl.body.bind import body_checker
        from npgdsl.body.scenario import load_scenario
        from npgdsl.body.yamlsrc import load_located
        from npgdsl.frontend import check_files
        from npgdsl.run import compile_model

        self.name = scenario
        self.base = load_scenario(scenario_path or scenario)
        self.body_src = load_located(self.base.body.path, "B001")
        res = check_files([str(ROOT / CIRCUITS[scenario])], body_checker=body_checker(self.base.body))
        if not res.ok:
            raise SystemExit(f"{CIRCUITS[scenario]} does not check")
        self.model = res.models[0]
        self.compiled = compile_model(self.model)

    def body(self, cand: Mapping[str, Any]):
        from npgdsl.body.schema import BodyFile, resolve

        changes = {k[5:]: v for k, v in cand.items() if k.startswith("body:")}
        if not changes:
            return self.base.body
        data = copy.deepcopy(self.body_src.data)
        for path, v in changes.items():
            _set_path(data, path, v)
        return resolve(BodyFile.model_validate(data), self.body_src)

    def scenario(self, cand: Mapping[str, Any], perturb: Mapping[str, tuple[str, float]] | None = None):
        params = dict(self.base.params)
        params.update({k[4:]: float(v) for k, v in cand.items() if k.startswith("scn:")})
        for k, (op, v) in (perturb or {}).items():
            if op == "set":
                params[k] = v
            elif op == "add":
                params[k] = params.get(k, 0.0) + v
            elif op == "mul":
                params[k] = params.get(k, 0.0) * v
            else:
                raise ValueError(op)
        return dataclasses.replace(self.base, body=self.body(cand), params=params)

    def run(self, cand: Mapping[str, Any], perturb=None, duration: float = 12.0, neurons=NEURON_PREFIXES):
        """(SimResult, scenario) of one run."""
        from npgdsl.body.sim import run_circuit

        sc = self.scenario(cand, perturb)
        circ = {k[5:]: float(v) for k, v in cand.items() if k.startswith("circ:")}
        res, _ = run_circuit(self.model, sc, None, circ or None, compiled=self.compiled, duration=duration,
                             neurons=neurons)
        return res, sc


# --------------------------------------------------------------------------
# Judging a gait
# --------------------------------------------------------------------------


def leg_points(trace, scenario_obj, experiment: str, leg: str):
    """World (x, z) of the girdle joint, the two inner joints and the toe of ``leg`` per sample."""
    body = scenario_obj.body
    lt = body.legs[leg]
    segs = {s.name.split(".", 1)[-1]: s for s in lt.segments}
    L = [segs[n].length for n in SEG[experiment]]
    g = GIRDLE[experiment]
    x0, z0 = np.asarray(trace[f"{g}.x"]), np.asarray(trace[f"{g}.z"])
    p = np.asarray(trace["trunk.pitch"])
    a = p.copy()
    pts = [(x0, z0)]
    x, z = x0, z0
    for j, Lj in zip(JOINTS[experiment], L):
        a = a + np.asarray(trace[f"{leg}.{j}.angle"])
        x = x - Lj * np.sin(a)
        z = z - Lj * np.cos(a)
        pts.append((x, z))
    return pts


def judge(res, sc, experiment: str, settle: float = 2.0) -> dict:
    """Gait metrics of one run plus the battery verdict ``walks`` and the reasons it fails."""
    from npgdsl.analysis import analyze

    tr = res.trace
    out: dict[str, Any] = {"status": res.status, "t_end": res.t_end}
    legs = LEGS[experiment]
    fails = []
    if res.status != "ok" or len(tr["time"]) < 10 or tr["time"][-1] < settle + 2:
        out.update(walks=False, fails=["diverged" if res.status != "ok" else "short"])
        return out
    s = analyze(tr, settle=settle)
    out["speed"] = s.speed_mean
    out["phase"] = s.phase_left_right
    t = np.asarray(tr["time"])
    w = t >= settle
    g = GIRDLE[experiment]
    gz = np.asarray(tr[f"{g}.z"])
    ref = float(np.median(gz[w & (t <= settle + 1.0)]))
    out["girdle_z"] = float(np.mean(gz[w]))
    out["girdle_z_min"] = float(np.min(gz[w]))
    out["girdle_z_sd"] = float(np.std(gz[w]))
    fell = bool(s.fell) or float(np.min(gz[w])) < 0.8 * ref or ref < 0.17
    out["fell"] = fell
    per = []
    cv = []
    duty = []
    st = []
    sw = []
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
    # NPG phases (extensor = the controller's stance phase)
    ext = [r.extensor_duration for k, r in s.npg.items() if r.extensor_duration]
    flx = [r.flexor_duration for k, r in s.npg.items() if r.flexor_duration]
    out["npg_extensor"] = float(np.mean(ext)) if ext else None
    out["npg_flexor"] = float(np.mean(flx)) if flx else None
    # joints: range, time near the hard stops
    body = sc.body
    near = 0.0
    jr = {}
    for leg in legs:
        for j in body.legs[leg].joints:
            a = np.asarray(tr[f"{j.name}.angle"])[w]
            jr[j.name] = (float(np.degrees(a.min())), float(np.degrees(a.max())))
            tol = math.radians(1.0)
            near = max(near, float(np.mean((a < j.lower + tol) | (a > j.upper - tol))))
    out["joints"] = jr
    out["at_hard_limit"] = near
    # clearance: nothing but the foot touches the ground. Only the toe sphere collides in DART,
    # so check geometrically that the two inner joints (knee and ankle, elbow and wrist) stay
    # higher than the radius of the capsules that meet there (the margin, m, must be > 0)
    clear = []
    for leg in legs:
        pts = leg_points(tr, sc, experiment, leg)
        segs = sc.body.legs[leg].segments
        for k, (x, z) in enumerate(pts[1:3]):
            r = max(segs[k].radius, segs[k + 1].radius)
            clear.append(float(np.min(z[w])) - r)
    out["joint_clearance"] = min(clear)
    lim = []
    for leg in legs:
        for j in body.legs[leg].joints:
            a = np.asarray(tr[f"{j.name}.angle"])[w]
            lim.append((float(np.mean((a < j.lower + math.radians(1)) | (a > j.upper - math.radians(1)))), j.name))
    out["limit_worst"] = max(lim)[1] if max(lim)[0] > 0 else None
    p = np.asarray(tr["trunk.pitch"])[w]
    out["pitch"] = (float(np.degrees(p.min())), float(np.degrees(p.max())))
    # toe drag: the fraction of the NPG flexor (swing) phase with the foot still in contact
    drag = []
    for leg in legs:
        ek, fk = f"{leg}.npg.extensor.H", f"{leg}.npg.flexor.H"
        if ek in tr and fk in tr:
            flex = (np.asarray(tr[fk]) > np.asarray(tr[ek]))[w]
            c = np.asarray(tr[f"{leg}.contact"])[w] > 0.5
            if flex.any():
                drag.append(float(np.mean(c[flex])))
    out["drag"] = max(drag) if drag else None
    j1, j2 = JOINTS[experiment][1], JOINTS[experiment][2]
    if experiment == "hindlegs":
        out["ankle_min_anat"] = min(180 + jr[f"{leg}.ankle"][0] for leg in legs)
        th = [np.degrees(-(p + np.asarray(tr[f"{leg}.hip.angle"])[w])) for leg in legs]
        out["thigh_range"] = (float(min(x.min() for x in th)), float(max(x.max() for x in th)))
    out["support_force"] = float(np.mean(np.asarray(tr["support.force"])[w])) if "support.force" in tr else None
    # verdict
    if fell:
        fails.append("fell")
    if out["cycles"] < 4:
        fails.append("cycles")
    if out["speed"] is None or not (0.5 <= out["speed"] <= 0.7):
        fails.append("speed")
    if out["cv"] is None or out["cv"] >= 0.05:
        fails.append("cv")
    if out["phase"] is None or abs(out["phase"] - 0.5) > 0.1:
        fails.append("phase")
    if out["joint_clearance"] <= 0.0:
        fails.append("clearance")
    if out["at_hard_limit"] > 0.002:
        fails.append("hard-limit")
    out["fails"] = fails
    out["walks"] = not fails
    return out


def fmt_value(v: float, unit: str) -> str:
    """A value in ``unit`` as the body file writes it."""
    return f"{v:.4g} {unit}"


# --------------------------------------------------------------------------
# Joint timing (biomech.md 5d)
# --------------------------------------------------------------------------


def _leg_cycles(trace, leg, settle):
    """(touchdown, liftoff, next touchdown) times of the analysed cycles of ``leg``."""
    from npgdsl.analysis import _cycles, debounce

    t = np.asarray(trace["time"])
    on = np.nan_to_num(np.asarray(trace[f"{leg}.contact"], float)) > 0.5
    ivals, _ = debounce(t, on, 0.05, 0.03)
    _, cyc = _cycles(t, ivals, settle, float(t[-1]))
    return cyc


def joint_timing(trace, experiment: str, settle: float = 2.0, yield_window: float = 0.15) -> dict:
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
    out = {}
    for leg in LEGS[experiment]:
        cyc = _leg_cycles(trace, leg, settle)
        if not cyc:
            continue
        j0, j1, j2 = JOINTS[experiment]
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
            if experiment == "hindlegs":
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
        if experiment == "hindlegs":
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


def timing_ok(tm: dict, experiment: str) -> dict:
    """Pass/fail of the 5d pattern per leg."""
    res = {}
    for leg, d in tm.items():
        if experiment == "hindlegs":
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


# --------------------------------------------------------------------------
# Writing a candidate into the repository's files
# --------------------------------------------------------------------------


def _span(lines, path: list[str]):
    """Line range [i, j) of the YAML node at ``path`` (block mapping keys, inline at the end)."""
    import re

    i, j, indent = 0, len(lines), -1
    for k, key in enumerate(path):
        pat = re.compile(rf"^(\s*){re.escape(key)}:\s*")
        for n in range(i, j):
            m = pat.match(lines[n])
            if m and len(m.group(1)) > indent:
                ind = len(m.group(1))
                end = n + 1
                while end < j and (not lines[end].strip() or lines[end].lstrip().startswith("#")
                                   or len(lines[end]) - len(lines[end].lstrip()) > ind):
                    end += 1
                rest = path[k + 1:]
                if rest and "{" in lines[n][m.end():].split("#")[0]:
                    return n, end, rest  # the remaining keys are inside an inline mapping on this line
                i, j, indent = n, end, ind
                break
        else:
            raise KeyError(".".join(path))
    return i, j, []


def apply_candidate(cand: Mapping[str, Any], body_path: Path, scenario_path: Path, note: str) -> list[str]:
    """Write the ``body:`` and ``scn:`` values of ``cand`` into the body and scenario files in
    place (comments kept; ``note`` appended to each changed line). ``circ:`` values are returned
    as lines for the circuit file (left to the user). Returns a list of what changed."""
    import re

    changed = []
    lines = body_path.read_text().splitlines()
    for key, v in cand.items():
        if not key.startswith("body:") or v is None:
            continue
        path = key[5:].split(".")
        val = v if isinstance(v, str) else f"{v:.4g}"
        i, j, inner = _span(lines, path)
        if not inner:  # a block key: "key: value  # comment"
            m = re.match(r"^(\s*[^:]+:\s*)([^#]*?)(\s*(#.*)?)$", lines[i])
            old = m.group(2)
            comment = m.group(3) or ""
            lines[i] = m.group(1) + val + (comment if note in comment else (comment + (" " if comment else "  # ") + note))
        else:
            line = lines[i]
            code, _, comment = line.partition("#")
            if len(inner) == 1:
                pat = re.compile(rf"(\b{re.escape(inner[0])}:\s*)([^,{{}}]+?)(\s*[,}}])")
            else:
                pat = re.compile(rf"(\b{re.escape(inner[0])}:\s*\{{[^}}]*?\b{re.escape(inner[1])}:\s*)([^,}}]+?)(\s*[,}}])")
            m = pat.search(code)
            if m is None:
                raise KeyError(key)
            old = m.group(2)
            code = code[:m.start(2)] + val + code[m.end(2):]
            comment = comment.strip()
            lines[i] = code.rstrip() + "   # " + (comment if note in comment else (comment + "; " if comment else "") + note)
        changed.append(f"{key}: {old} -> {val}")
    body_path.write_text("\n".join(lines) + "\n")
    lines = scenario_path.read_text().splitlines()
    for key, v in cand.items():
        if not key.startswith("scn:"):
            continue
        name = key[4:]
        for n, line in enumerate(lines):
            m = re.match(rf"^(\s+{re.escape(name)}:\s*)(\S+(?: \S+)?)(\s*(#.*)?)$", line)
            if m:
                unit = m.group(2).split(" ", 1)[1] if " " in m.group(2) else ""
                f = 1.0
                if unit:
                    from npgdsl.units import parse_quantity

                    f = parse_quantity("1 " + unit)[0]
                val = f"{float(v) / f:.4g}" + (f" {unit}" if unit else "")
                comment = (m.group(3) or "").strip()
                comment = comment[1:].strip() if comment.startswith("#") else comment
                lines[n] = (m.group(1) + val).ljust(30) + "  # " + (comment if note in comment else
                                                                     (comment + "; " if comment else "") + note)
                changed.append(f"{key}: {m.group(2)} -> {val}")
                break
        else:
            raise KeyError(f"{key} not in {scenario_path}")
    scenario_path.write_text("\n".join(lines) + "\n")
    for key, v in cand.items():
        if key.startswith("circ:"):
            changed.append(f"{key}: set to {v} in the circuit file by hand")
    return changed
