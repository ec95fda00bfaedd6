"""Issue 10's acceptance of the whole cat (``tools/acceptance.py cat``): the `cat` scenario with
the repository's own files, through the product path (tools/gaitlib.py's Runner, the circuit
values of the scenario's ``set_files`` applied), every measure from ``npgdsl.analysis``.

* **nominal** and **dt/2**: 30 s runs, measured over seconds 5-30 (``analyze(settle=5)``):
  fall, speed, each leg's touchdown phase relative to LH (circular mean, vector strength), the
  footfall order, Danner et al.'s class of every stride, duty factor and period CV per leg, the
  trunk's roll and pitch ranges, the heading drift; dt/2 against dt (speed, period, duty);
* **pushes**: trunk impulses giving the whole body a velocity change of +-0.1 m/s sideways and
  +-0.15 m/s fore-aft (J = the body's mass times it, DART's mass), each at four moments of the
  cycle (LH's first touchdown after 6 s, then a quarter, a half and three quarters of LH's
  period later), 12 s runs: no fall, and ``npgdsl.analysis.recovery``'s strides until every
  leg's phase is back within 0.05 and the speed within 5 % (the target: at most 3);
* **robustness**: 20 conditions none of the searches tuned on (they used nominal, dt/2 and a
  start speed of 0.55 and 0.65 m/s): start speed 0.5 / 0.7 m/s, start pitch +-2 deg, start
  height +-5 mm, LH's hip and LF's shoulder start angle +-3 deg, Fmax x0.9 / x1.1, friction
  0.7 / 0.85 / 1.2 / 1.5, trunk mass x0.9 / x1.1, and two combinations. A condition *walks*
  when the 30 s run does not fall, its speed is 0.6 +- 0.06 m/s and every leg's period CV is
  below 5 %; the target is at least 80 % of them.
* **basin**: 10 more nominal runs whose start speed differs from the scenario's by +-1 ... +-5
  micrometres per second (a change no measure could see), and one at dt/4 (0.125 ms). A walk with
  a basin survives them all; their spread of fall times is the honest measure of how far a
  walk's "no fall" carries (one run is one sample), and dt/4 against dt/2 says where the step's
  limit lies.
"""
from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import gaitlib  # noqa: E402

EXP = "cat"
LEGS = gaitlib.LEGS[EXP]
DUR = 30.0
SETTLE = 5.0  # s: the issue's window is seconds 5-30
FALL_SETTLE = 1.0  # s: falls are looked for from here on (the start state is a walk already)
PUSH_DUR = 12.0
PUSH_AFTER = 6.0  # s: the first push moment is LH's first touchdown after this
PUSHES = {"left +0.1": (0.0, 0.1), "right -0.1": (0.0, -0.1), "forward +0.15": (0.15, 0.0), "back -0.15": (-0.15, 0.0)}
NEURONS = tuple(f"{leg}.npg." for leg in LEGS)


def robustness() -> list[tuple[str, dict]]:
    d = math.radians
    c: list[tuple[str, dict]] = []
    for v in (0.5, 0.7):
        c.append((f"v0={v:g}", {"start_speed": ("set", v)}))
    for a in (-2, 2):
        c.append((f"pitch{a:+d}deg", {"start_pitch": ("add", d(a))}))
    for mm in (-5, 5):
        c.append((f"height{mm:+d}mm", {"start_height": ("add", mm / 1000)}))
    for joint in ("LH.hip", "LF.shoulder"):
        for a in (-3, 3):
            c.append((f"{joint}{a:+d}deg", {joint: ("add", d(a))}))
    for f in (0.9, 1.1):
        c.append((f"fmax*{f:g}", {"fmax_scale": ("set", f)}))
    for mu in (0.7, 0.85, 1.2, 1.5):
        c.append((f"friction {mu:g}", {"friction": ("set", mu)}))
    for f in (0.9, 1.1):
        c.append((f"trunk mass*{f:g}", {"trunk_mass": ("mul", f)}))
    c.append(("fmax*0.9 friction 0.7", {"fmax_scale": ("set", 0.9), "friction": ("set", 0.7)}))
    c.append(("trunk mass*1.1 fmax*0.9", {"trunk_mass": ("mul", 1.1), "fmax_scale": ("set", 0.9)}))
    return c


def basin_offsets(n: int) -> tuple[int, ...]:
    """The first n start-speed changes, in micrometres/s: 0, +1, -1, +2, -2, ... (examples/sweeps/cat_basin.yaml
    runs the same sequence, its 0 the scenario's own start)."""
    return tuple((i + 1) // 2 * (1 if i % 2 else -1) for i in range(n))


BASIN_UM_S = basin_offsets(11)[1:]  # start speed changes of the basin runs: +-1 ... +-5 micrometres/s


def basin() -> list[tuple[str, dict]]:
    return [(f"v0{k:+d}um/s", {"start_speed": ("add", k * 1e-6)}) for k in BASIN_UM_S] + [("dt/4", {"dt": ("mul", 0.25)})]


def conditions() -> list[tuple[str, dict]]:
    """The 30 s runs: nominal, dt/2, the robustness battery and the basin runs (the pushes come
    from nominal)."""
    return [("nominal", {}), ("dt/2", {"dt": ("mul", 0.5)}), *robustness(), *basin()]


def _until(trace, t_end: float) -> dict:
    """The trace's samples up to ``t_end``."""
    import numpy as np

    t = np.asarray(trace["time"])
    keep = t <= t_end
    return {k: (np.asarray(v)[keep] if np.ndim(v) == 1 and len(v) == len(t) else v) for k, v in trace.items()}


def measure(res) -> dict:
    """The acceptance measures of one run over seconds 5 to its end; for a run that falls (at
    any time after 1 s), the gait's measures over seconds 5 to 1 s before the fall
    (``window``), none if that is shorter than 3 s."""
    from npgdsl.analysis import analyze

    whole = analyze(res.trace, settle=FALL_SETTLE)  # a fall at any time after the first second
    s, window = analyze(res.trace, settle=SETTLE), (SETTLE, float(res.trace["time"][-1]))
    if whole.fell and whole.fall_time is not None:
        window = (SETTLE, whole.fall_time - 1.0)
        s = analyze(_until(res.trace, window[1]), settle=SETTLE) if window[1] >= SETTLE + 3.0 else None
    if s is None:  # it fell before 8 s: no gait to measure
        return {"status": res.status, "fell": True, "fall_time": whole.fall_time, "fall_reason": whole.fall_reason,
                "window": None, "speed": None, "phases": {}, "period": {}, "cv": {}, "duty": {},
                "rtf": res.realtime_factor, "lh_touchdowns": []}
    legs = {leg: s.legs[leg] for leg in LEGS if leg in s.legs}
    ph = {leg: (p.mean, p.strength) for leg, p in s.phases.items()}
    lf, rf = ph.get("LF", (None, None))[0], ph.get("RF", (None, None))[0]
    ang = {k: (math.degrees(a.min), math.degrees(a.max)) for k, a in s.trunk_angles.items()}
    return {
        "status": res.status, "fell": bool(whole.fell), "fall_time": whole.fall_time,
        "fall_reason": whole.fall_reason, "window": window, "speed": s.speed_mean,
        "phase_reference": s.phase_reference, "phases": ph,
        "rf_after_lf": ((rf - lf) % 1.0) if lf is not None and rf is not None else None,
        "footfall_order": s.footfall_order, "footfall_order_fraction": s.footfall_order_fraction,
        "gait": s.gait, "gait_fractions": dict(s.gait_fractions), "walk_fraction": s.walk_fraction,
        "strides": len(s.strides),
        "period": {leg: g.cycle_period for leg, g in legs.items()},
        "cv": {leg: g.cycle_period_cv for leg, g in legs.items()},
        "duty": {leg: g.duty_factor for leg, g in legs.items()},
        "load_fraction": {leg: g.load_fraction for leg, g in legs.items()},
        "roll_deg": ang.get("roll"), "pitch_deg": ang.get("pitch"),
        "heading_drift_deg": math.degrees(s.heading_drift) if s.heading_drift is not None else None,
        "lh_touchdowns": list(s.legs["LH"].touchdowns) if "LH" in s.legs else [],
        "rtf": res.realtime_factor,
    }


def walks(m: dict) -> bool:
    """A robustness condition walks: no fall, speed 0.6 +- 0.06 m/s, every period CV < 5 %."""
    cvs = list(m.get("cv", {}).values())
    return (not m.get("fell") and m.get("speed") is not None and abs(m["speed"] - 0.6) <= 0.06
            and len(cvs) == len(LEGS) and all(c is not None and c < 0.05 for c in cvs))


def push_events(nominal: dict, mass: float) -> list[tuple[str, float, str]]:
    """(name, time, event text) of the 16 pushes, placed in the nominal run's cycle."""
    tds = [t for t in nominal.get("lh_touchdowns", []) if t >= PUSH_AFTER]
    period = nominal.get("period", {}).get("LH")
    if not tds or not period:
        return []
    out = []
    for name, (dvx, dvy) in PUSHES.items():
        for k in range(4):
            t = tds[0] + k * period / 4
            J = f"{mass * dvx:.6g},{mass * dvy:.6g},0 N*s"
            out.append((f"{name} at {k}/4", t, f"impulse body=trunk t={t:.4f}s J={J}"))
    return out


def measure_push(res, t_event: float) -> dict:
    from npgdsl.analysis import analyze
    from npgdsl.analysis.recovery import recovery

    s = analyze(res.trace, settle=2.0)
    rec = recovery(res.trace, t_event, settle=2.0)
    return {"status": res.status, "fell": bool(s.fell), "fall_time": s.fall_time, "t": t_event,
            "strides": rec.get("strides"), "note": rec.get("note")}


_R: dict = {}


def _runner():
    if EXP not in _R:
        _R[EXP] = gaitlib.Runner(EXP)
    return _R[EXP]


def task(job):
    """One run in a worker: ("run", name, perturbation) or ("push", name, t, event text)."""
    from npgdsl.events import parse_event_text

    t0 = time.perf_counter()
    try:
        if job[0] == "run":
            _, name, perturb = job
            res, _ = _runner().run({}, perturb, DUR, neurons=NEURONS)
            m = measure(res)
        else:
            _, name, t, text = job
            res, _ = _runner().run({}, None, PUSH_DUR, neurons=NEURONS, events=(parse_event_text(text),))
            m = measure_push(res, t)
            m["event"] = text
    except Exception as e:  # noqa: BLE001 - a run that fails is a row that says so
        m = {"error": f"{type(e).__name__}: {e}", "fell": True}
    m["wall"] = time.perf_counter() - t0
    return job[0], name, m


def run_all(pool, log) -> dict:
    """Every run: nominal first (the pushes are placed in its cycle), then the rest in the pool."""
    kind, _, nom = task(("run", "nominal", {}))
    log("cat nominal", nom)
    out = {"runs": {"nominal": nom}, "pushes": {}}
    mass = _runner().mass()
    out["mass"] = mass
    jobs = [("run", n, p) for n, p in conditions() if n != "nominal"]
    jobs += [("push", n, t, text) for n, t, text in push_events(nom, mass)]
    for kind, name, m in pool.imap_unordered(task, jobs):
        out["runs" if kind == "run" else "pushes"][name] = m
        log(f"cat {name}", m)
    return out


def _f(v, f=".3f"):
    return gaitlib.fmt(v, f, ".1f")


def report(res: dict) -> tuple[str, bool]:
    runs, pushes = res["runs"], res.get("pushes", {})
    nom, half = runs["nominal"], runs.get("dt/2", {})
    w = nom.get("window")
    L = ["## cat", "", (f"The `cat` scenario, 30 s, measured over seconds {w[0]:g}-{w[1]:.1f} (npgdsl.analysis"
                        + ("; the run falls: its gait up to 1 s before the fall" if nom.get("fell") else "") + ")."
                        if w else "The `cat` scenario, 30 s: it falls before 8 s, no gait to measure."), ""]
    verdicts = gaitlib.Verdicts(L)
    row = verdicts.row

    L += ["| measure | measured | target | |", "|---|---|---|---|"]
    sp = nom.get("speed")
    row("speed (m/s)", _f(sp), "0.6 +- 0.06", sp is not None and abs(sp - 0.6) <= 0.06)
    row("falls", f"at {nom['fall_time']:.2f} s ({nom.get('fall_reason')})" if nom.get("fell") and nom.get("fall_time")
        else _f(nom.get("fell")), "none", nom.get("fell") is False)
    ph = nom.get("phases", {})
    lf = ph.get("LF", (None, None))
    rh = ph.get("RH", (None, None))
    row("LF touchdown after LH (cycle)", f"{_f(lf[0])} (R {_f(lf[1], '.2f')})", "0.15-0.40",
        lf[0] is not None and 0.15 <= lf[0] <= 0.40)
    row("RH touchdown after LH", f"{_f(rh[0])} (R {_f(rh[1], '.2f')})", "0.50 +- 0.05",
        rh[0] is not None and abs(rh[0] - 0.5) <= 0.05)
    rf = nom.get("rf_after_lf")
    row("RF touchdown after LF", _f(rf), "0.50 +- 0.05", rf is not None and abs(rf - 0.5) <= 0.05)
    row("footfall order", f"{nom.get('footfall_order')} ({_f(nom.get('footfall_order_fraction'), '.0%')} of strides)",
        "LH-LF-RH-RF", nom.get("footfall_order") == "LH-LF-RH-RF")
    wf = nom.get("walk_fraction")
    row("Danner's rule: walk", f"{_f(wf, '.0%')} of {nom.get('strides')} strides ({nom.get('gait')}: "
        + ", ".join(f"{g} {v:.0%}" for g, v in (nom.get("gait_fractions") or {}).items()) + ")",
        ">= 95 %", wf is not None and wf >= 0.95)
    duty = nom.get("duty", {})
    row("duty factor", ", ".join(f"{leg} {_f(v)}" for leg, v in duty.items()), "0.60-0.75 every leg",
        len(duty) == len(LEGS) and all(v is not None and 0.60 <= v <= 0.75 for v in duty.values()))
    from npgdsl.analysis.summary import LOAD_FORCE

    loaded = nom.get("load_fraction") or {}
    if loaded:  # not a criterion of the issue: the same stance by the paw's load (docs/analysis.md)
        L.append(f"| duty by load (paw above {LOAD_FORCE:g} N) | "
                 f"{', '.join(f'{leg} {_f(v)}' for leg, v in loaded.items())} | (the issue's duty is by contact) | |")
    cv = nom.get("cv", {})
    row("period CV", ", ".join(f"{leg} {_f(v, '.1%')}" for leg, v in cv.items()), "< 5 % every leg",
        len(cv) == len(LEGS) and all(v is not None and v < 0.05 for v in cv.values()))
    L.append(f"| period (s) | {', '.join(f'{leg} {_f(v)}' for leg, v in nom.get('period', {}).items())} | "
             f"0.90-1.10 (cat) | |")
    roll, pitch = nom.get("roll_deg"), nom.get("pitch_deg")
    row("roll (deg)", _f(roll), "within +-8", roll is not None and max(abs(roll[0]), abs(roll[1])) <= 8)
    row("pitch (deg)", _f(pitch), "within +-10", pitch is not None and max(abs(pitch[0]), abs(pitch[1])) <= 10)
    hd = nom.get("heading_drift_deg")
    row("heading drift (deg)", _f(hd, ".1f"), "< 10", hd is not None and abs(hd) < 10)
    L.append(f"| real-time factor | {_f(nom.get('rtf'), '.1f')} | >= 8 (bench_body.py) | |")
    L.append("")
    if half:
        L += ["| dt/2 (0.25 ms) | dt | dt/2 | change |", "|---|---|---|---|"]
        conv = not half.get("fell") and not nom.get("fell")
        pairs = [("speed", nom.get("speed"), half.get("speed"))]
        for k in ("period", "duty"):
            for leg in LEGS:
                pairs.append((f"{k} {leg}", (nom.get(k) or {}).get(leg), (half.get(k) or {}).get(leg)))
        for name, a, b in pairs:
            ch = (b - a) / a if a and b is not None else None
            conv &= ch is not None and abs(ch) <= 0.05
            L.append(f"| {name} | {_f(a)} | {_f(b)} | {_f(ch, '+.1%')} |")
        L.append(f"| falls | {_f(nom.get('fall_time'), '.2f')} | {_f(half.get('fall_time'), '.2f')} | |")
        L += ["", "| dt/2 | measured | target | |", "|---|---|---|---|"]
        row("speed, period and duty within 5 % at dt/2, no fall", _f(conv), "yes", conv)
        L.append("")
    if pushes:
        L += [f"Pushes (the body's mass {res.get('mass', 0):.3f} kg; 12 s runs):", "",
              "| push | at (s) | falls | strides to recover | |", "|---|---|---|---|---|"]
        good_all = True
        for name in sorted(pushes):
            m = pushes[name]
            good = not m.get("fell") and m.get("strides") is not None and m["strides"] <= 3
            good_all &= good
            fell = f"at {m['fall_time']:.2f} s" if m.get("fell") and m.get("fall_time") else _f(m.get("fell"))
            L.append(f"| {name} | {_f(m.get('t'), '.2f')} | {fell} | {_f(m.get('strides'), 'd')} "
                     f"{m.get('note') or ''} | {'pass' if good else 'fail'} |")
        L += ["", "| pushes | measured | target | |", "|---|---|---|---|"]
        npass = sum(not m.get("fell") and m.get("strides") is not None and m["strides"] <= 3 for m in pushes.values())
        row("no fall, back in <= 3 strides", f"{npass} of {len(pushes)}", f"{len(pushes)} of {len(pushes)}", good_all)
        L.append("")
    rob = [(n, runs[n]) for n, _ in robustness() if n in runs]
    if rob:
        L += ["| condition | walks | falls | speed | CV (worst) | gait |", "|---|---|---|---|---|---|"]
        for n, m in rob:
            cvs = [v for v in (m.get("cv") or {}).values() if v is not None]
            L.append(f"| {n} | {_f(walks(m))} | {_f(m.get('fall_time'), '.2f') if m.get('fell') else 'no'} | "
                     f"{_f(m.get('speed'))} | {_f(max(cvs) if cvs else None, '.1%')} | {m.get('gait') or '-'} |")
        nw = sum(walks(m) for _, m in rob)
        L += ["", "| robustness | measured | target | |", "|---|---|---|---|"]
        row("conditions that walk (not tuned on)", f"{nw} of {len(rob)}", ">= 80 %", nw >= 0.8 * len(rob))
        L.append("")
    bas = [(n, runs[n]) for n, _ in basin() if n in runs and n != "dt/4"]
    if bas:
        falls = [m.get("fall_time") if m.get("fell") else None for _, m in bas]
        ft = sorted(DUR if f is None else f for f in falls)
        L += ["Basin (start speed changed by micrometres per second; 30 s each):", "",
              "| run | falls |", "|---|---|"]
        L += [f"| {n} | {_f(f, '.2f') if f is not None else 'no'} |" for (n, _), f in zip(bas, falls)]
        q4 = runs.get("dt/4", {})
        L += [f"| dt/4 (0.125 ms) | {_f(q4.get('fall_time'), '.2f') if q4.get('fell') else 'no'} |", ""]
        nok = sum(f is None for f in falls)
        L += ["| basin | measured | target | |", "|---|---|---|---|"]
        row("runs without a fall", f"{nok} of {len(bas)} (fall times, 30 s for no fall: median {statistics.median(ft):.2f} s, "
            f"mean {sum(ft) / len(ft):.2f} s)", f"{len(bas)} of {len(bas)}", nok == len(bas))
        L.append("")
    return "\n".join(L), verdicts.ok
