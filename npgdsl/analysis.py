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
not finite.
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
    touchdowns: tuple[float, ...] = Field((), description="debounced touchdown times in the window")


class JointRange(_Out):
    """Range of one joint angle over the window (rad)."""

    min: float
    max: float
    range: float
    mean: float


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
            rows.append(("fell", f(self.fell) + (f" at {self.fall_time:.2f} s" if self.fall_time is not None else "")))
            rows.append(("phase_left_right", f(self.phase_left_right)))
        for leg, g in self.legs.items():
            rows.append((f"{leg}", (
                f"period {f(g.cycle_period, ' s')} (cv {f(g.cycle_period_cv, '', '.1%')}), "
                f"duty {f(g.duty_factor)}, stance {f(g.stance_duration, ' s')}, "
                f"swing {f(g.swing_duration, ' s')}, {g.cycles} cycles")))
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


def _cycles(time: np.ndarray, ivals: list[tuple[float, float]], settle: float, t_last: float):
    """Touchdown-to-touchdown cycles starting at or after ``settle``."""
    # an interval starting at the first sample is not an observed onset
    onsets = [(s, e) for s, e in ivals if s > time[0]]
    cyc = []
    for (s0, e0), (s1, _) in zip(onsets, onsets[1:]):
        if s0 < settle or s1 > t_last:
            continue
        cyc.append((s0, e0, s1))
    return onsets, cyc


def _leg_gait(time, contact, settle, min_gap, min_contact) -> LegGait:
    c = np.asarray(contact, dtype=float)
    on = np.nan_to_num(c, nan=0.0) > 0.5
    ivals, _ = debounce(time, on, min_gap, min_contact)
    onsets, cyc = _cycles(time, ivals, settle, float(time[-1]))
    w = time >= settle
    frac = float(np.mean(on[w])) if np.any(w) else None
    # count the gaps filled inside the window only
    ivals_w, filled_w = debounce(time[w], on[w], min_gap, min_contact) if np.any(w) else ([], 0)
    tds = tuple(round(s, 9) for s, _ in onsets if s >= settle)
    if not cyc:
        return LegGait(cycles=0, contact_fraction=frac, contact_losses=filled_w, touchdowns=tds)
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
        touchdowns=tds,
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
    _, cyc = _cycles(time, ivals, settle, float(time[-1]))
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
    min_gap: float = 0.05,
    min_contact: float = 0.03,
    fall_band: float = 0.25,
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

    w = time >= settle
    if not np.any(w):
        notes.append(f"trace ends at {time[-1]:.3f} s, before the {settle} s of settling: nothing analysed")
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

    # legs
    legs: dict[str, LegGait] = {}
    for leg in LEGS:
        key = f"{leg}.contact"
        if key in trace:
            legs[leg] = _leg_gait(time, arr(key), settle, min_gap, min_contact)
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
