"""Gait analysis of a trace (issue 4): a pure function over arrays.

:func:`analyze` takes any mapping of names to 1-D arrays (an NPZ loaded with
``numpy.load``, a dict built in a test, the arrays of a :class:`Trace`) and
returns a :class:`GaitSummary`. It never looks at anything but the keys and
values it is given, so the same numbers come out of ``npgc sim --json``,
``npgc analyze TRACE`` and a user's script.

Keys it reads (issue 3 documents them; units SI):

==========================  ================================================
``time``                    s, strictly increasing
``trunk.x``, ``trunk.vx``   m, m/s: forward position and speed
``trunk.z``                 m: trunk height (the fall criterion)
``<leg>.contact``           0 or 1: foot contact (legs ``LH RH LF RF``)
``<leg>.grf``               N: normal ground-reaction force (optional)
``<leg>.<joint>.angle``     rad: joint angles (ranges of motion)
``<P>.extensor.H``,         bodyless (fictive) traces: the NPG modules'
``<P>.flexor.H``            H outputs give the rhythm of each NPG ``P``
==========================  ================================================

Run metadata (``steps`` or ``n_steps``, ``realtime_factor``, ``wall_time`` or
``run_seconds``; the real-time factor is computed from the simulated span and
the wall time when absent) is read from the optional ``meta`` argument, or from keys ``meta.<name>`` (0-d or 1-element
arrays) when the trace carries them, or from a ``__meta__`` key holding a
JSON string.

Method
------
*Cycles* are counted from touchdown to touchdown. The contact signal is
thresholded at 0.5 and then **debounced**: gaps in contact shorter than
``min_gap`` (default 50 ms) are filled, since a rigid paw loses contact
briefly 4-8 times per stance (``forelegs-feasibility.md``), and contacts
shorter than ``min_contact`` (default 30 ms; a toe scuff in swing) are
dropped. Only cycles that start at or after ``settle`` and end inside the
trace count. Per cycle: period ``T``, stance (touchdown to liftoff), swing
``T - stance``, duty ``stance / T``. A leg's figures are the means over its
cycles; ``cycle_period_cv`` is the sample standard deviation of ``T`` over
its mean (``None`` with fewer than two cycles).

*Left-right phase* of a pair (``LH-RH``, ``LF-RF``) is where the right leg's
touchdowns fall inside the left leg's cycles (0 = together, 0.5 =
alternating), averaged on the circle. ``phase_left_right`` is the hind pair's
value, or the fore pair's when the trace has no hind legs.

*Speed* is the forward displacement ``trunk.x`` over the analysed window
divided by its duration (the mean of ``trunk.vx`` when there is no
``trunk.x``).

*Fall*: the settled height is the median of ``trunk.z`` over the first
second after ``settle``; the run fell when the height leaves
``settled * (1 ± fall_band)`` (default 25 %) after ``settle``, or when it is
not finite, or when a girdle *collapsed*.

*Collapse* (a half body sitting down on a support that holds the trunk's
other end, a whole body lying down): for each girdle in the trace
(``hip.z``, ``shoulder.z``), its standing height is the median height over
the first second after ``settle``, and its leg length the summed segment
lengths of its legs (run metadata ``leg_lengths``, written by the body run
from the body file; else the distances between the trace's stick points at
the first sample). The girdle collapsed when, after ``settle``, its height
falls below ``COLLAPSE_DROP`` (0.8) times its standing height, or when its
standing height itself is below ``COLLAPSE_LEG`` (0.6) times the leg length
(it sat down before the window started). Both values are ``# not in the paper``
(docs/deviations.md).

The coordination of the legs (phases relative to LH, footfall order, Danner
et al.'s class of every stride) is computed in :mod:`npgdsl.analysis.gait`;
trunk roll/pitch/yaw ranges and heading drift here. docs/analysis.md.
"""
from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

LEGS = ("LH", "RH", "LF", "RF")
PAIRS = (("LH", "RH"), ("LF", "RF"))
JOINTS = ("hip", "knee", "ankle", "shoulder", "elbow", "wrist")
META_KEYS = ("steps", "realtime_factor", "wall_time", "dt")

SUMMARY_VERSION = 1

# Debouncing of the contact signal (one set, used by every caller: analyze, plots, walks)
MIN_GAP = 0.05  # not in the paper: s; contact losses shorter than this are filled (rigid paw chatter)
MIN_CONTACT = 0.03  # not in the paper: s; contacts shorter than this are dropped (toe scuffs in swing)
FALL_BAND = 0.25  # not in the paper: relative band of the trunk height around its settled value
COLLAPSE_DROP = 0.8  # not in the paper: a girdle below this fraction of its standing height collapsed
COLLAPSE_LEG = 0.6  # not in the paper: a standing girdle height below this fraction of the leg length
GIRDLE_LEGS = {"hip": ("LH", "RH"), "shoulder": ("LF", "RF")}
CHAINS = {"hip": ("hip", "knee", "ankle", "toe"), "shoulder": ("shoulder", "elbow", "wrist", "toe")}


NO_FORCE = 1e-6  # N: a contact carrying less vertical force than this carries none (DART leaves +-1e-15 N)
LOAD_FORCE = 0.5  # N: a paw carrying more vertical force than this is loaded (legs.<leg>.load_fraction)


class _Out(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class LegGait(_Out):
    """Stepping of one leg, from its foot contact (times in s)."""

    cycles: int = Field(description="complete touchdown-to-touchdown cycles in the window")
    cycle_period: float | None = None
    cycle_period_cv: float | None = None
    duty_factor: float | None = None
    stance_duration: float | None = None
    swing_duration: float | None = None
    contact_fraction: float | None = Field(None, description="raw (not debounced) fraction of samples in contact")
    contact_losses: int = Field(0, description="brief contact losses filled by the debouncing")
    contact_without_force: float | None = Field(
        None, description="fraction of the window's samples with the contact flag set and no vertical ground "
                          "force (<leg>.grf below 1 uN): the toe grazing the ground (docs/analysis.md); None "
                          "without a grf trace")
    load_fraction: float | None = Field(
        None, description="fraction of the window's samples with the paw loaded (<leg>.grf above LOAD_FORCE, "
                          "0.5 N): over a steady window, the duty factor by load rather than by contact "
                          "(docs/analysis.md); None without a grf trace")
    touchdowns: tuple[float, ...] = Field((), description="debounced touchdown times in the window")
    cycle_starts: tuple[float, ...] = Field((), description="touchdown time of each complete cycle")
    cycle_duties: tuple[float, ...] = Field((), description="duty factor of each complete cycle")


class JointRange(_Out):
    """Range of one joint angle over the window (rad)."""

    min: float
    max: float
    range: float
    mean: float


class LegPhase(_Out):
    """A leg's touchdowns relative to the reference leg's cycles (analysis.gait)."""

    mean: float | None = Field(None, description="circular mean phase, 0-1")
    strength: float | None = Field(None, description="vector strength, 0-1 (1: the same phase every cycle)")
    n: int = 0


class Stride(_Out):
    """One stride (a cycle of LH) and its class by Danner et al.'s rule (analysis.gait)."""

    t: float
    period: float
    duty: float | None = None
    lr: float | None = Field(None, description="phase of RH in the stride (hind left-right)")
    diag: float | None = Field(None, description="phase of RF (diagonal)")
    fh: float | None = Field(None, description="phase of LF (same-side fore-hind)")
    gait: str = "unclassified"
    speed: float | None = Field(None, description="forward speed over the stride (trunk.x), m/s")
    drive: float | None = Field(None, description="mean descending drive over the stride (<LH>.pfcm.D), if recorded")


class GaitSwitch(_Out):
    """A switch between two settled gaits (analysis.gait.gait_switches)."""

    from_gait: str
    to_gait: str
    t: float = Field(description="start of the first stride of the new gait, s")
    t_from: float = Field(description="end of the last stride of the old gait, s")
    strides: int = Field(description="strides between the two gaits (0: a clean switch)")
    speed: float | None = Field(None, description="mean forward speed over the switch's strides, m/s")
    drive: float | None = None


class Girdle(_Out):
    """Height of a girdle (hip or shoulder) over the window, and its collapse threshold (m)."""

    standing: float | None = None
    min: float | None = None
    max: float | None = None
    leg_length: float | None = None
    threshold: float | None = Field(None, description="COLLAPSE_DROP x standing: below it the girdle collapsed")
    standing_min: float | None = Field(None, description="COLLAPSE_LEG x leg length: a standing height below it "
                                                         "is a collapse")
    collapsed: bool = False
    collapse_time: float | None = None


class Rhythm(_Out):
    """The rhythm of one NPG in a bodyless trace (times in s)."""

    cycles: int
    period: float | None = None
    period_cv: float | None = None
    extensor_duration: float | None = None
    flexor_duration: float | None = None


class GaitSummary(_Out):
    """What ``npgc analyze`` and ``npgc sim --json`` report. Field names are stable."""

    summary_version: int = SUMMARY_VERSION
    settle: float = Field(description="s of settling skipped before the analysis window")
    t_start: float | None = None
    t_end: float | None = None
    window: float = Field(0.0, description="length of the analysed window (t_end - t_start), s")
    has_body: bool = False
    speed_mean: float | None = Field(None, description="m/s")
    fell: bool | None = None
    fall_time: float | None = None
    trunk_height_settled: float | None = None
    trunk_height_min: float | None = None
    trunk_height_max: float | None = None
    legs: dict[str, LegGait] = Field(default_factory=dict)
    phase_left_right: float | None = None
    phase_pairs: dict[str, float | None] = Field(default_factory=dict)
    joints: dict[str, JointRange] = Field(default_factory=dict)
    npg: dict[str, Rhythm] = Field(default_factory=dict)
    # issue 10: collapse, coordination of four legs, the trunk's attitude
    collapsed: bool | None = Field(None, description="a girdle collapsed (see the module doc)")
    collapse_time: float | None = None
    fall_reason: str | None = Field(None, description="trunk height, not finite, or <girdle> collapsed")
    girdles: dict[str, Girdle] = Field(default_factory=dict)
    left_ground_time: float | None = Field(None, description="when a foot first passed the edge of the ground "
                                                           "box (the run's ground_extent), s")
    phase_reference: str | None = Field(None, description="the leg the phases are relative to (LH)")
    phases: dict[str, LegPhase] = Field(default_factory=dict)
    footfall_order: str | None = None
    footfall_order_fraction: float | None = None
    strides: tuple[Stride, ...] = ()
    gait: str | None = Field(None, description="the most common class of Danner et al.'s rule")
    gait_fractions: dict[str, float] = Field(default_factory=dict)
    walk_fraction: float | None = Field(None, description="fraction of strides Danner's rule calls walk")
    gait_switches: tuple[GaitSwitch, ...] = ()
    trunk_angles: dict[str, JointRange] = Field(default_factory=dict)
    heading_drift: float | None = Field(None, description="yaw at the end minus yaw at the start of the window, rad")
    heading_drift_max: float | None = Field(None, description="largest |yaw - yaw at the start| in the window, rad")
    steps: int | None = None
    realtime_factor: float | None = None
    wall_time: float | None = None
    notes: tuple[str, ...] = ()

    def table(self) -> list[tuple[str, str]]:
        """(name, formatted value) rows for a human-readable summary."""
        rows: list[tuple[str, str]] = []

        def f(v: Any, unit: str = "", fmt: str = ".3f") -> str:
            if v is None:
                return "-"
            if isinstance(v, bool):
                return "yes" if v else "no"
            return f"{v:{fmt}}{unit}"

        rows.append(("window", f"{f(self.t_start, ' s', '.2f')} .. {f(self.t_end, ' s', '.2f')}"))
        if self.has_body:
            rows.append(("speed_mean", f(self.speed_mean, " m/s")))
            rows.append(("fell", f(self.fell) + (f" at {self.fall_time:.2f} s" if self.fall_time is not None else "")
                         + (f" ({self.fall_reason})" if self.fall_reason else "")))
            rows.append(("phase_left_right", f(self.phase_left_right)))
            for name, g in self.girdles.items():
                rows.append((f"{name} height", f"standing {f(g.standing, ' m')}, min {f(g.min, ' m')}, "
                                                f"collapse below {f(g.threshold, ' m')} "
                                                f"(standing at least {f(g.standing_min, ' m')})"))
            if self.phases:
                rows.append((f"phase vs {self.phase_reference}", ", ".join(
                    f"{leg} {f(p.mean, '', '.2f')} (R {f(p.strength, '', '.2f')})" for leg, p in self.phases.items())))
            if self.footfall_order:
                rows.append(("footfall order", f"{self.footfall_order} ({self.footfall_order_fraction:.0%} of strides)"))
            if self.gait_fractions:
                rows.append(("gait (Danner)", ", ".join(f"{g} {v:.0%}" for g, v in self.gait_fractions.items())
                             + f" of {len(self.strides)} strides"))
            for sw in self.gait_switches:
                rows.append(("gait switch", f"{sw.from_gait} -> {sw.to_gait} at {sw.t:.2f} s, {f(sw.speed, ' m/s')}"
                             + (f", drive {sw.drive:.3g}" if sw.drive is not None else "")
                             + f", {sw.strides} stride{'s' if sw.strides != 1 else ''} between"))
            for name, a in self.trunk_angles.items():
                rows.append((f"trunk {name}", f"{math.degrees(a.min):.1f} .. {math.degrees(a.max):.1f} deg"))
            if self.heading_drift is not None:
                rows.append(("heading drift", f"{math.degrees(self.heading_drift):.1f} deg "
                                              f"(max {math.degrees(self.heading_drift_max):.1f})"))
        for leg, g in self.legs.items():
            rows.append((f"{leg}", (
                f"period {f(g.cycle_period, ' s')} (cv {f(g.cycle_period_cv, '', '.1%')}), "
                f"duty {f(g.duty_factor)}, stance {f(g.stance_duration, ' s')}, "
                f"swing {f(g.swing_duration, ' s')}, {g.cycles} cycles"
                + (f"; contact without force {g.contact_without_force:.1%} of the samples"
                   if g.contact_without_force is not None and g.contact_without_force >= 0.005 else "")
                + (f"; loaded {g.load_fraction:.1%}" if g.load_fraction is not None else ""))))
        for name, j in self.joints.items():
            rows.append((name, f"{math.degrees(j.min):.1f} .. {math.degrees(j.max):.1f} deg (ROM {math.degrees(j.range):.1f})"))
        for name, r in self.npg.items():
            rows.append((f"npg {name}", (
                f"period {f(r.period, ' s')} (cv {f(r.period_cv, '', '.1%')}), extensor {f(r.extensor_duration, ' s')}, "
                f"flexor {f(r.flexor_duration, ' s')}, {r.cycles} cycles")))
        if self.steps is not None:
            rows.append(("steps", str(self.steps)))
        if self.realtime_factor is not None:
            rows.append(("realtime_factor", f"{self.realtime_factor:.1f}x"))
        return rows


# --------------------------------------------------------------------------
# Interval helpers
# --------------------------------------------------------------------------


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Half-open index ranges [i, j) where ``mask`` is True."""
    if mask.size == 0:
        return []
    m = mask.astype(np.int8)
    d = np.diff(np.concatenate(([0], m, [0])))
    starts = np.flatnonzero(d == 1)
    ends = np.flatnonzero(d == -1)
    return list(zip(starts.tolist(), ends.tolist()))


def debounce(time: np.ndarray, on: np.ndarray, min_gap: float, min_on: float) -> tuple[list[tuple[float, float]], int]:
    """Debounced on-intervals ``(start, end)`` in time, and the number of gaps filled.

    Gaps shorter than ``min_gap`` between two on-runs are filled first, then
    on-runs shorter than ``min_on`` are dropped. An interval's end is the time
    of its first off sample (or the last time when it runs to the end); a start
    at the first sample is kept (the caller decides whether it is an onset).
    """
    t = np.asarray(time, dtype=float)
    runs = _runs(np.asarray(on, dtype=bool))
    n = t.size

    def t_end(j: int) -> float:
        return float(t[j]) if j < n else float(t[-1])

    ivals = [(float(t[i]), t_end(j), i) for i, j in runs]
    merged: list[list[float]] = []
    filled = 0
    for s, e, i in ivals:
        if merged and s - merged[-1][1] < min_gap:
            merged[-1][1] = e
            filled += 1
        else:
            merged.append([s, e, i])
    # a short interval at the very start is censored, not a scuff: keep it
    out = [(s, e) for s, e, i in merged if e - s >= min_on or i == 0]
    return out, filled


def _cv(x: np.ndarray) -> float | None:
    if x.size < 2:
        return None
    m = float(np.mean(x))
    return float(np.std(x, ddof=1) / m) if m > 0 else None


def _circ_mean(phases: list[float]) -> float | None:
    if not phases:
        return None
    z = np.mean(np.exp(2j * np.pi * np.asarray(phases)))
    if abs(z) < 1e-9:
        return None
    return float(np.angle(z) / (2 * np.pi)) % 1.0


def cycles(time: np.ndarray, ivals: list[tuple[float, float]], settle: float, t_last: float):
    """(onsets, cycles): the on-intervals that start after the first sample, and the
    touchdown-to-touchdown cycles ``(touchdown, liftoff, next touchdown)`` starting at or
    after ``settle`` and ending by ``t_last``."""
    # an interval starting at the first sample is not an observed onset
    onsets = [(s, e) for s, e in ivals if s > time[0]]
    cyc = []
    for (s0, e0), (s1, _) in zip(onsets, onsets[1:]):
        if s0 < settle or s1 > t_last:
            continue
        cyc.append((s0, e0, s1))
    return onsets, cyc


def contact_on(contact) -> np.ndarray:
    """The contact signal thresholded at 0.5 (NaN = no contact)."""
    return np.nan_to_num(np.asarray(contact, dtype=float), nan=0.0) > 0.5


def leg_cycles(time, contact, settle: float, min_gap: float = MIN_GAP, min_contact: float = MIN_CONTACT):
    """(touchdown, liftoff, next touchdown) of each complete cycle of a contact signal after
    ``settle`` (debounced as :func:`analyze` does)."""
    t = np.asarray(time, dtype=float)
    ivals, _ = debounce(t, contact_on(contact), min_gap, min_contact)
    return cycles(t, ivals, settle, float(t[-1]))[1]


def _leg_gait(time, contact, settle, min_gap, min_contact, grf=None) -> LegGait:
    on = contact_on(contact)
    ivals, _ = debounce(time, on, min_gap, min_contact)
    onsets, cyc = cycles(time, ivals, settle, float(time[-1]))
    w = time >= settle
    frac = float(np.mean(on[w])) if np.any(w) else None
    gw = np.asarray(grf, dtype=float)[w] if grf is not None and np.any(w) else None  # the window's foot force
    graze = float(np.mean(on[w] & ~(gw > NO_FORCE))) if gw is not None else None
    loaded = float(np.mean(gw > LOAD_FORCE)) if gw is not None else None
    # count the gaps filled inside the window only
    ivals_w, filled_w = debounce(time[w], on[w], min_gap, min_contact) if np.any(w) else ([], 0)
    tds = tuple(round(s, 9) for s, _ in onsets if s >= settle)
    if not cyc:
        return LegGait(cycles=0, contact_fraction=frac, contact_losses=filled_w, contact_without_force=graze,
                       load_fraction=loaded, touchdowns=tds)
    T = np.array([s1 - s0 for s0, _, s1 in cyc])
    stance = np.array([min(e0, s1) - s0 for s0, e0, s1 in cyc])
    swing = T - stance
    return LegGait(
        cycles=len(cyc),
        cycle_period=float(T.mean()),
        cycle_period_cv=_cv(T),
        duty_factor=float(np.mean(stance / T)),
        stance_duration=float(stance.mean()),
        swing_duration=float(swing.mean()),
        contact_fraction=frac,
        contact_losses=filled_w,
        contact_without_force=graze,
        load_fraction=loaded,
        touchdowns=tds,
        cycle_starts=tuple(float(s0) for s0, _, _ in cyc),
        cycle_duties=tuple(float(x) for x in stance / T),
    )


def _pair_phase(left: LegGait, right: LegGait) -> float | None:
    L = list(left.touchdowns)
    if len(L) < 2 or not right.touchdowns:
        return None
    ph = []
    for tr in right.touchdowns:
        k = np.searchsorted(L, tr, side="right") - 1
        if 0 <= k < len(L) - 1:
            ph.append((tr - L[k]) / (L[k + 1] - L[k]))
    return _circ_mean(ph)


def _rhythm(time, ext, flx, settle) -> Rhythm:
    """Cycles of an NPG from extensor onset to extensor onset (H above 0.5, with hysteresis)."""
    e = np.asarray(ext, dtype=float)
    f = np.asarray(flx, dtype=float)
    # the extensor phase: extensor H dominates; hysteresis against ties
    dom = np.zeros(e.shape, dtype=bool)
    state = bool(e[0] > f[0])
    for i in range(e.size):
        if state and f[i] > e[i] + 0.05:
            state = False
        elif not state and e[i] > f[i] + 0.05:
            state = True
        dom[i] = state
    ivals, _ = debounce(time, dom, 0.0, 0.0)
    _, cyc = cycles(time, ivals, settle, float(time[-1]))
    if not cyc:
        return Rhythm(cycles=0)
    T = np.array([s1 - s0 for s0, _, s1 in cyc])
    ext_d = np.array([min(e0, s1) - s0 for s0, e0, s1 in cyc])
    return Rhythm(cycles=len(cyc), period=float(T.mean()), period_cv=_cv(T),
                  extensor_duration=float(ext_d.mean()), flexor_duration=float((T - ext_d).mean()))


def _scalar(v: Any) -> float | None:
    try:
        a = np.asarray(v)
        if a.dtype.kind in "US":
            return None
        return float(a.reshape(-1)[0]) if a.size else None
    except (TypeError, ValueError):
        return None


def _stop_reason(stopped: Mapping[str, Any]) -> str:
    if "angle" in stopped:
        return (f"trunk {stopped['angle']} beyond stop_tilt ({math.degrees(float(stopped.get('stop_tilt', 0.0))):g} deg): "
                "the run stopped")
    return (f"{stopped.get('girdle', 'a girdle')} below stop_height ({float(stopped.get('stop_height', 0.0)):g} m): "
            "the run stopped")


def read_meta(trace: Mapping[str, Any]) -> dict[str, Any]:
    """Run metadata carried inside a trace (``__meta__`` JSON or ``meta.*`` keys)."""
    meta: dict[str, Any] = {}
    for key in ("__meta__", "meta"):
        if key in trace:
            try:
                raw = np.asarray(trace[key])
                text = raw.item() if raw.shape == () else raw.reshape(-1)[0]
                if isinstance(text, bytes):
                    text = text.decode()
                if isinstance(text, str):
                    meta.update(json.loads(text))
            except (ValueError, TypeError, json.JSONDecodeError):
                pass
    for k in list(trace.keys()):
        if k.startswith("meta.") and k != "meta.json":
            v = _scalar(trace[k])
            if v is not None:
                meta[k[5:]] = v
    return meta


def analyze(
    trace: Mapping[str, Any],
    settle: float = 2.0,
    *,
    meta: Mapping[str, Any] | None = None,
    min_gap: float = MIN_GAP,
    min_contact: float = MIN_CONTACT,
    fall_band: float = FALL_BAND,
) -> GaitSummary:
    """The gait summary of ``trace`` after ``settle`` seconds (see the module doc)."""
    if "time" not in trace:
        raise ValueError("trace has no 'time' array")
    time = np.asarray(trace["time"], dtype=float).reshape(-1)
    notes: list[str] = []
    md = dict(read_meta(trace))
    if meta:
        md.update(meta)

    def meta_val(name, cast):
        v = md.get(name)
        if v is None:
            return None
        try:
            v = cast(v)
        except (TypeError, ValueError):
            return None
        return v if not (isinstance(v, float) and not math.isfinite(v)) else None

    if md.get("steps") is None and md.get("n_steps") is not None:
        md["steps"] = md["n_steps"]
    if md.get("wall_time") is None and md.get("run_seconds") is not None:
        md["wall_time"] = md["run_seconds"]
    base = dict(settle=float(settle), steps=meta_val("steps", lambda x: int(float(x))),
                realtime_factor=meta_val("realtime_factor", float), wall_time=meta_val("wall_time", float))
    if base["realtime_factor"] is None and base["wall_time"] and time.size > 1:
        base["realtime_factor"] = float(time[-1] - time[0]) / base["wall_time"]
    base["has_body"] = any(k in trace for k in ("trunk.x", "trunk.vx", "trunk.z")) or \
        any(f"{leg}.contact" in trace for leg in LEGS)
    if time.size < 2:
        return GaitSummary(**base, notes=("trace has fewer than two samples",))

    stopped = md.get("stopped") if isinstance(md.get("stopped"), Mapping) else None
    w = time >= settle
    if not np.any(w):
        notes.append(f"trace ends at {time[-1]:.3f} s, before the {settle} s of settling: nothing analysed")
        if stopped:  # the run stopped itself on a fallen body (stop_height): a fall all the same
            return GaitSummary(**base, fell=True, fall_time=float(stopped.get("t", time[-1])),
                               fall_reason=_stop_reason(stopped), notes=tuple(notes))
        return GaitSummary(**base, notes=tuple(notes))
    tw = time[w]
    t0, t1 = float(tw[0]), float(tw[-1])
    out: dict[str, Any] = dict(base, t_start=t0, t_end=t1, window=t1 - t0)

    def arr(key):
        return np.asarray(trace[key], dtype=float).reshape(-1)


    # speed
    if "trunk.x" in trace and t1 > t0:
        x = arr("trunk.x")[w]
        out["speed_mean"] = float((x[-1] - x[0]) / (t1 - t0)) if np.all(np.isfinite(x[[0, -1]])) else None
    elif "trunk.vx" in trace:
        vx = arr("trunk.vx")[w]
        out["speed_mean"] = float(np.mean(vx)) if np.all(np.isfinite(vx)) else None

    # fall
    if "trunk.z" in trace:
        z = arr("trunk.z")[w]
        first = tw <= t0 + 1.0
        ref = float(np.median(z[first])) if np.all(np.isfinite(z[first])) else float("nan")
        finite = np.isfinite(z)
        out["trunk_height_min"] = float(np.min(z[finite])) if finite.any() else None
        out["trunk_height_max"] = float(np.max(z[finite])) if finite.any() else None
        if math.isfinite(ref):
            out["trunk_height_settled"] = ref
            lo, hi = ref * (1 - fall_band), ref * (1 + fall_band)
            bad = ~finite | (z < min(lo, hi)) | (z > max(lo, hi))
        else:
            bad = ~finite
        out["fell"] = bool(bad.any())
        if bad.any():
            out["fall_time"] = float(tw[np.argmax(bad)])
            out["fall_reason"] = "trunk height not finite" if not finite[np.argmax(bad)] else "trunk height"

    # collapse of a girdle
    girdles = _girdles(trace, md, w, tw, t0)
    if girdles:
        out["girdles"] = girdles
        coll = [(g.collapse_time, name) for name, g in girdles.items() if g.collapsed]
        out["collapsed"] = bool(coll)
        if coll:
            tc, name = min(coll, key=lambda x: (x[0] if x[0] is not None else -1.0))
            out["collapse_time"] = tc
            if not out.get("fell"):
                out["fell"] = True
                out["fall_time"] = tc
                out["fall_reason"] = f"{name} collapsed"
            elif out.get("fall_time") is not None and tc is not None and tc < out["fall_time"]:
                out["fall_time"] = tc
                out["fall_reason"] = f"{name} collapsed"
        elif out.get("fell") is None:
            out["fell"] = False

    if stopped and not out.get("fell"):  # down below stop_height before the band or a collapse saw it
        out["fell"], out["fall_time"], out["fall_reason"] = True, float(stopped.get("t", t1)), _stop_reason(stopped)
    if out.get("fell") and out.get("fall_time") is not None and len(tw) and out["fall_time"] <= float(tw[0]):
        notes.append(f"fallen already when the window begins at {float(tw[0]):.2f} s ({out.get('fall_reason')}): "
                     f"the fall is at or before then; a shorter settle (--settle) dates it")

    # the ground's edge (the body file's ground box, in the run's metadata)
    t_off = _left_ground(trace, tw, w, md.get("ground_extent"))
    if t_off is not None:
        out["left_ground_time"] = t_off
        notes.append(f"a foot passed the edge of the ground at {t_off:.2f} s (the body file's ground.size): "
                     "what follows is no walk on the ground")
        if out.get("fell") and out.get("fall_time") is not None and out["fall_time"] >= t_off:
            out["fall_reason"] = f"left the ground at {t_off:.2f} s, then {out.get('fall_reason')}"

    # legs
    legs: dict[str, LegGait] = {}
    for leg in LEGS:
        key = f"{leg}.contact"
        if key in trace:
            legs[leg] = _leg_gait(time, arr(key), settle, min_gap, min_contact,
                                  arr(f"{leg}.grf") if f"{leg}.grf" in trace else None)
            if legs[leg].cycles == 0:
                notes.append(f"{leg}: no complete step cycle after {settle} s")
    out["legs"] = legs
    pairs: dict[str, float | None] = {}
    for a, b in PAIRS:
        if a in legs and b in legs:
            pairs[f"{a}-{b}"] = _pair_phase(legs[a], legs[b])
    out["phase_pairs"] = pairs
    for name in ("LH-RH", "LF-RF"):
        if pairs.get(name) is not None:
            out["phase_left_right"] = pairs[name]
            break
    out.update(_coordination(legs))
    if out.get("strides"):
        out.update(_switches(trace, time, out["strides"], out.get("phase_reference") or "LH"))
    out.update(_attitude(trace, w))

    # joints
    joints: dict[str, JointRange] = {}
    for key in sorted(trace.keys()):
        m = re.fullmatch(r"(LH|RH|LF|RF)\.(\w+)\.angle", key)
        if m:
            a = arr(key)[w]
            a = a[np.isfinite(a)]
            if a.size:
                joints[f"{m.group(1)}.{m.group(2)}"] = JointRange(
                    min=float(a.min()), max=float(a.max()), range=float(a.max() - a.min()), mean=float(a.mean()))
    out["joints"] = joints

    # NPG rhythms (every trace that has both H outputs of an NPG)
    npg: dict[str, Rhythm] = {}
    for key in sorted(trace.keys()):
        if key.endswith(".extensor.H"):
            prefix = key[: -len(".extensor.H")]
            fkey = prefix + ".flexor.H"
            if fkey in trace:
                npg[prefix] = _rhythm(time, arr(key), arr(fkey), settle)
    out["npg"] = npg
    if not out["has_body"] and not npg:
        notes.append("no body keys and no NPG outputs in the trace: nothing to analyse")
    out["notes"] = tuple(notes)
    return GaitSummary(**out)


# --------------------------------------------------------------------------
# issue 10: collapse, coordination, attitude
# --------------------------------------------------------------------------


def leg_lengths(trace: Mapping[str, Any], meta: Mapping[str, Any] | None = None) -> dict[str, float]:
    """Each leg's length (m, the sum of its segments): run metadata ``leg_lengths`` (the body
    file's), else the distances between the trace's stick points at the first sample."""
    given = (meta or {}).get("leg_lengths")
    if isinstance(given, Mapping) and given:
        return {k: float(v) for k, v in given.items()}
    out = {}
    for girdle, legs in GIRDLE_LEGS.items():
        chain = CHAINS[girdle]
        for leg in legs:
            keys = [(f"{leg}.{p}.x", f"{leg}.{p}.z") for p in chain]
            if all(kx in trace and kz in trace for kx, kz in keys):
                pts = [np.array([float(np.asarray(trace[kx]).reshape(-1)[0]), float(np.asarray(trace[kz]).reshape(-1)[0])])
                       for kx, kz in keys]
                out[leg] = float(sum(np.linalg.norm(b - a) for a, b in zip(pts, pts[1:])))
    return out


def _left_ground(trace, tw, w, extent) -> float | None:
    """The first time in the window when a toe (``<leg>.toe.x`` / ``.y``) is beyond the
    ground's ``extent`` ([[x lo, x hi], [y lo, y hi]]), or None."""
    if not extent:
        return None
    first = None
    for axis, (lo, hi) in zip("xy", extent):
        for k in trace.keys():
            if k.endswith(f".toe.{axis}"):
                v = np.asarray(trace[k], dtype=float)[w]
                off = (v < lo) | (v > hi)
                if off.any():
                    t = float(tw[np.argmax(off)])
                    first = t if first is None else min(first, t)
    return first


def _girdles(trace, meta, w, tw, t0) -> dict[str, Girdle]:
    lengths = leg_lengths(trace, meta)
    out = {}
    for girdle, legs in GIRDLE_LEGS.items():
        key = f"{girdle}.z"
        if key not in trace:
            continue
        z = np.asarray(trace[key], dtype=float).reshape(-1)[w]
        first = tw <= t0 + 1.0
        finite = np.isfinite(z)
        stand = float(np.median(z[first])) if np.all(np.isfinite(z[first])) else None
        L = [lengths[leg] for leg in legs if leg in lengths]
        leg_len = float(np.mean(L)) if L else None
        thr = COLLAPSE_DROP * stand if stand is not None else None
        low = COLLAPSE_LEG * leg_len if leg_len is not None else None
        collapsed, tc = False, None
        if stand is not None:
            if low is not None and stand < low:
                collapsed, tc = True, float(tw[0])
            else:
                bad = ~finite | (z < thr)
                if bad.any():
                    collapsed, tc = True, float(tw[np.argmax(bad)])
        out[girdle] = Girdle(standing=stand, min=float(np.min(z[finite])) if finite.any() else None,
                             max=float(np.max(z[finite])) if finite.any() else None, leg_length=leg_len,
                             threshold=thr, standing_min=low, collapsed=collapsed, collapse_time=tc)
    return out


def _coordination(legs: Mapping[str, LegGait]) -> dict[str, Any]:
    from . import gait as G

    tds = {leg: list(g.touchdowns) for leg, g in legs.items()}
    if len(tds) < 2:
        return {}
    ref = "LH" if "LH" in tds else next(iter(tds))
    if len(tds[ref]) < 2:
        return {"phase_reference": ref}
    out: dict[str, Any] = {"phase_reference": ref,
                           "phases": {leg: LegPhase(**d) for leg, d in G.relative_phases(tds, ref).items()}}
    orders = G.footfall_orders(tds, ref)
    out["footfall_order"], out["footfall_order_fraction"] = G.most_common(orders)
    duties = {leg: list(zip(g.cycle_starts, g.cycle_duties)) for leg, g in legs.items()}
    strides = G.classify_strides(tds, duties)
    if strides:
        out["strides"] = tuple(Stride(**s) for s in strides)
        out["gait_fractions"] = G.gait_fractions(strides)
        out["gait"] = G.most_common([s["gait"] for s in strides])[0]
        out["walk_fraction"] = out["gait_fractions"].get("walk", 0.0)
    return out


def _switches(trace, time, strides, ref: str) -> dict[str, Any]:
    """Each stride's forward speed and drive, and the switches between settled gaits."""
    from . import gait as G

    rows = [s.model_dump() for s in strides]
    if "trunk.x" in trace:
        for r, v in zip(rows, G.stride_speeds(rows, time, np.asarray(trace["trunk.x"], dtype=float).reshape(-1))):
            r["speed"] = v
    dkey = f"{ref}.pfcm.D"
    if dkey in trace:
        for r, v in zip(rows, G.stride_means(rows, time, np.asarray(trace[dkey], dtype=float).reshape(-1))):
            r["drive"] = v
    return {"strides": tuple(Stride(**r) for r in rows),
            "gait_switches": tuple(GaitSwitch(**sw) for sw in G.gait_switches(rows))}


def _attitude(trace, w) -> dict[str, Any]:
    out: dict[str, Any] = {}
    angles = {}
    for name in ("roll", "pitch", "yaw"):
        key = f"trunk.{name}"
        if key in trace:
            a = np.asarray(trace[key], dtype=float).reshape(-1)[w]
            a = a[np.isfinite(a)]
            if a.size:
                if name != "pitch":  # roll and yaw wrap at +-pi (pitch stays in +-pi/2)
                    a = np.unwrap(a)
                angles[name] = JointRange(min=float(a.min()), max=float(a.max()), range=float(a.max() - a.min()),
                                          mean=float(a.mean()))
    if angles:
        out["trunk_angles"] = angles
    if "trunk.yaw" in trace:
        y = np.asarray(trace["trunk.yaw"], dtype=float).reshape(-1)[w]
        if y.size and np.all(np.isfinite(y)):
            y = np.unwrap(y)
            out["heading_drift"] = float(y[-1] - y[0])
            out["heading_drift_max"] = float(np.max(np.abs(y - y[0])))
    return out
