"""Run summaries for sweeps and tuning: what a run's metrics are, by name.

Two targets, two summaries:

* **fictive** (no body): :class:`FictiveSummary`, the rhythm of one NPG read
  from the output of ``<npg>.extensor.H``. A cycle runs from one onset of
  ``H > 0.5`` (an upward crossing, interpolated between samples) to the next;
  the extensor phase of a cycle lasts until the first downward crossing.
* **body** (a DART scenario): the gait summary of :func:`npgdsl.analysis.analyze`
  flattened into dotted names (``speed_mean``, ``legs.LH.cycle_period``,
  ``joints.LH.hip.range``, ``phase_pairs.LH_RH``; characters other than
  letters, digits, ``_`` and ``.`` in a key become ``_``) plus a few aggregates over
  the legs (``cycle_period``, ``duty_factor``, ...), ``effort`` (the mean of
  the squared muscle activations over the window) and ``diverged``.

:func:`metric_names` lists every metric a target offers; the sweep and tune
files are checked against it.
"""
from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

__all__ = ["FictiveSummary", "fictive_summary", "body_metrics", "metric_names", "flatten", "BODY_DERIVED",
           "THRESHOLD", "one_at_a_time_effects"]

THRESHOLD = 0.5


class FictiveSummary(BaseModel):
    """The rhythm of a bodyless run (times in s). Every field is a sweep metric."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    period: float | None = Field(None, description="mean cycle period (onset to onset of H > 0.5), s")
    period_cv: float | None = Field(None, description="coefficient of variation of the cycle period")
    frequency: float | None = Field(None, description="1 / period, Hz")
    duty: float | None = Field(None, description="mean fraction of a cycle with H > 0.5 (extensor phase)")
    extensor_duration: float | None = Field(None, description="mean time with H > 0.5 per cycle, s")
    flexor_duration: float | None = Field(None, description="period - extensor_duration, s")
    cycles: int = Field(0, description="complete cycles after the settling time")
    oscillating: bool = Field(False, description="at least two complete cycles")
    h_max: float | None = Field(None, description="largest H over the window")
    h_min: float | None = Field(None, description="smallest H over the window")
    finite: bool = Field(True, description="every H sample is finite")
    sim_time: float = Field(0.0, description="simulated time, s")


def _crossings(h: np.ndarray, dts: float, thr: float, up: bool) -> np.ndarray:
    """Interpolated times where h crosses thr upwards (h[i-1] <= thr < h[i]) or downwards."""
    above = h > thr
    if up:
        i = np.flatnonzero(~above[:-1] & above[1:]) + 1
    else:
        i = np.flatnonzero(above[:-1] & ~above[1:]) + 1
    h0, h1 = h[i - 1], h[i]
    frac = np.where(h1 != h0, (thr - h0) / np.where(h1 != h0, h1 - h0, 1.0), 0.0)
    return (i - 1 + frac) * dts


def fictive_summary(h: np.ndarray, dts: float, settle: float, thr: float = THRESHOLD) -> FictiveSummary:
    """The rhythm of the samples ``h`` (taken every ``dts`` s from t = 0) after ``settle`` s."""
    h = np.asarray(h, dtype=np.float64).reshape(-1)
    sim_time = float((h.size - 1) * dts) if h.size else 0.0
    finite = bool(np.all(np.isfinite(h)))
    if h.size < 2:
        return FictiveSummary(finite=finite, sim_time=sim_time)
    first = int(math.ceil(settle / dts - 1e-9))
    w = h[first:] if first < h.size else h[:0]
    hmax = float(np.nanmax(w)) if w.size and np.any(np.isfinite(w)) else None
    hmin = float(np.nanmin(w)) if w.size and np.any(np.isfinite(w)) else None
    if not finite:
        return FictiveSummary(finite=False, h_max=hmax, h_min=hmin, sim_time=sim_time)
    ups = _crossings(h, dts, thr, True)
    downs = _crossings(h, dts, thr, False)
    ups = ups[ups >= settle - 1e-12]
    T, ext = [], []
    for a, b in zip(ups[:-1], ups[1:]):
        k = np.searchsorted(downs, a, side="right")
        if k < downs.size and downs[k] < b:
            T.append(b - a)
            ext.append(downs[k] - a)
    if not T:
        return FictiveSummary(h_max=hmax, h_min=hmin, sim_time=sim_time)
    Ta, Ea = np.array(T), np.array(ext)
    period = float(Ta.mean())
    cv = float(np.std(Ta, ddof=1) / period) if Ta.size >= 2 and period > 0 else None
    return FictiveSummary(
        period=period, period_cv=cv, frequency=1.0 / period if period > 0 else None,
        duty=float(np.mean(Ea / Ta)), extensor_duration=float(Ea.mean()), flexor_duration=float((Ta - Ea).mean()),
        cycles=int(Ta.size), oscillating=bool(Ta.size >= 2), h_max=hmax, h_min=hmin, sim_time=sim_time)


# --------------------------------------------------------------------------
# Body runs: the gait summary, flattened
# --------------------------------------------------------------------------

_BAD = re.compile(r"[^A-Za-z0-9_.]")

# aggregates over the legs present: name -> (leg field, how)
BODY_DERIVED: dict[str, tuple[str | None, str]] = {
    "cycle_period": ("cycle_period", "mean"),
    "cycle_period_cv": ("cycle_period_cv", "max"),
    "duty_factor": ("duty_factor", "mean"),
    "load_fraction": ("load_fraction", "mean"),
    "stance_duration": ("stance_duration", "mean"),
    "swing_duration": ("swing_duration", "mean"),
    "cycles": ("cycles", "min"),
    "effort": (None, "mean of the squared muscle activations over the window"),
    "diverged": (None, "the run stopped early (not finite, or a joint speed past max_joint_speed)"),
    "sim_time": (None, "simulated time reached, s"),
    "duration": (None, "the run's planned duration, s (sim_time is shorter when it stopped: diverged, or stop_height)"),
    "stopped": (None, "the run stopped itself on a fallen body (the scenario parameter stop_height)"),
    "events": (None, "how many events a tune battery's run adds (0 without)"),
    "recovery_strides": (None, "after the first added event: strides until the gait is back "
                               "(npgdsl.analysis.recovery: phases within 0.05, speed within 5 %); "
                               "None without an event or when it does not come back"),
    "recovered": (None, "the gait came back after the first added event (False without an event)"),
    "gait_switch_count": (None, "switches between settled gaits (npgdsl.analysis.gait.gait_switches)"),
    "walk_trot_speed": (None, "forward speed of the first walk -> trot switch, m/s (None without one)"),
    "trot_walk_speed": (None, "forward speed of the first trot -> walk switch after it, m/s"),
    "walk_trot_hysteresis": (None, "walk_trot_speed - trot_walk_speed, m/s (npgdsl.analysis.gait.gait_hysteresis)"),
}


def _key(k: Any) -> str:
    return _BAD.sub("_", str(k))


def flatten(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested mappings to dotted names; lists and tuples (e.g. touchdown times) are dropped."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        name = f"{prefix}{_key(k)}"
        if isinstance(v, Mapping):
            out.update(flatten(v, name + "."))
        elif isinstance(v, (list, tuple)):
            continue
        else:
            out[name] = v
    return out


def _agg(vals: Sequence[float], how: str):
    v = [x for x in vals if x is not None and (not isinstance(x, float) or math.isfinite(x))]
    if not v:
        return None
    if how == "mean":
        return float(np.mean(v))
    if how == "max":
        return float(np.max(v))
    if how == "min":
        return int(np.min(v)) if all(isinstance(x, int) for x in v) else float(np.min(v))
    raise ValueError(how)


def body_metrics(summary, trace: Mapping[str, np.ndarray], settle: float, diverged: bool,
                 walk: Mapping[str, Any] | None = None, events: Sequence[Any] = (),
                 duration: float | None = None, stopped: bool = False) -> dict[str, Any]:
    """Every metric of a body run: the flattened gait summary plus the aggregates, and ``walk``
    (npgdsl.analysis.walks.walk_metrics: ``walks``, ``walk_score``, ...) when given. ``events``:
    the events the run added (a tune battery's, npgdsl.events.Event): how many, and how the gait
    recovers after the first (npgdsl.analysis.recovery, from ``settle`` on)."""
    from ..analysis.gait import gait_hysteresis

    d = summary.model_dump(exclude={"notes"})
    out = flatten(d)
    legs = d.get("legs") or {}
    for name, (field, how) in BODY_DERIVED.items():
        if field is not None:
            out[name] = _agg([g.get(field) for g in legs.values()], how)
    t = np.asarray(trace.get("time", np.zeros(0)))
    w = t >= settle
    acts = [np.asarray(v)[w] for k, v in trace.items() if k.endswith(".activation")]
    if acts and np.any(w):
        a = np.concatenate(acts)
        out["effort"] = float(np.mean(a * a)) if np.all(np.isfinite(a)) else None
    else:
        out["effort"] = None
    out["diverged"] = bool(diverged)
    out["sim_time"] = float(t[-1]) if t.size else 0.0
    out["duration"] = float(duration) if duration is not None else out["sim_time"]
    out["stopped"] = bool(stopped)
    out["events"] = len(events)
    out["recovery_strides"], out["recovered"] = None, False
    if events and "trunk.x" in trace and t.size:
        from ..analysis.recovery import recovery

        n = recovery(trace, min(e.t0 for e in events), settle=settle).get("strides")
        out["recovery_strides"], out["recovered"] = n, n is not None
    sw = list(d.get("gait_switches") or ())
    out["gait_switch_count"] = len(sw)
    h = next((x for x in gait_hysteresis(sw) if x["gaits"] == ("walk", "trot")), None)
    first = next((x for x in sw if (x["from_gait"], x["to_gait"]) == ("walk", "trot")), None)
    out["walk_trot_speed"] = first["speed"] if first else None
    out["trot_walk_speed"] = h["down"] if h else None
    out["walk_trot_hysteresis"] = h["width"] if h else None
    if walk:
        out.update(walk)
    return out


def _scalar_fields(cls: type[BaseModel]) -> list[str]:
    import typing

    names = []
    for name, f in cls.model_fields.items():
        ann = f.annotation
        args = typing.get_args(ann)
        base = {a for a in (args or (ann,)) if a is not type(None)}
        if base <= {int, float, bool, str}:
            names.append(name)
    return names


def metric_names(kind: str, legs: Sequence[str] = (), joints: Sequence[str] = ()) -> list[str]:
    """Every metric of a target. ``legs``: the scenario's legs; ``joints``: ``<leg>.<joint>`` names."""
    if kind == "fictive":
        return list(FictiveSummary.model_fields)
    from ..analysis import PAIRS, GaitSummary, JointRange, LegGait

    names = [n for n in _scalar_fields(GaitSummary) if n != "notes"]
    for leg in legs:
        names += [f"legs.{leg}.{f}" for f in _scalar_fields(LegGait)]
    for a, b in PAIRS:
        if a in legs and b in legs:
            names.append(f"phase_pairs.{_key(f'{a}-{b}')}")
    for j in joints:
        names += [f"joints.{j}.{f}" for f in _scalar_fields(JointRange)]
    names += list(BODY_DERIVED)
    from ..analysis import GIRDLE_LEGS, Girdle, LegPhase
    from ..analysis.walks import WALK_METRICS

    for g, pair in GIRDLE_LEGS.items():
        if any(leg in legs for leg in pair):
            names += [f"girdles.{g}.{f}" for f in _scalar_fields(Girdle)]
    ref = "LH" if "LH" in legs else (legs[0] if legs else None)
    for leg in legs:
        if leg != ref:
            names += [f"phases.{leg}.{f}" for f in _scalar_fields(LegPhase)]
    names += [f"trunk_angles.{a}.{f}" for a in (("roll", "pitch", "yaw") if len(legs) > 2 else ("pitch",))
              for f in _scalar_fields(JointRange)]
    if any(set(legs) == set(pair) for pair in GIRDLE_LEGS.values()):
        names += list(WALK_METRICS)
    return list(dict.fromkeys(names))


def one_at_a_time_effects(rows: Sequence[Mapping[str, Any]], params: Sequence[str],
                          metrics: Sequence[str]) -> list[tuple[str, list[str]]]:
    """The table of a one-at-a-time sweep, as text: the first row (no parameter set) with its
    metrics, then each row as ``name=value`` (SI) with every numeric metric's value and its change
    from the first row, e.g. ``0.619 (+0.019)``; a run that did not finish says its status.
    ``rows``: the results table's rows in the plan's order."""
    def num(v):
        return isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, (bool, np.bool_)) \
            and math.isfinite(float(v))

    def fmt(v):
        if v is None or (isinstance(v, float) and math.isnan(v)):
            return "-"
        if isinstance(v, (bool, np.bool_)):
            return "yes" if v else "no"
        return f"{float(v):.4g}" if num(v) else str(v)

    if not rows:
        return []
    base = rows[0]
    out = [("(its own values)", [fmt(base.get(m)) for m in metrics])]
    for r in rows[1:]:
        name = next((f"{p}={fmt(r.get(p))}" for p in params
                     if r.get(p) is not None and not (isinstance(r.get(p), float) and math.isnan(r.get(p)))), "?")
        if r.get("status", "ok") != "ok":
            out.append((name, [str(r.get("status"))] + [""] * (len(metrics) - 1)))
            continue
        cells = []
        for m in metrics:
            v, b = r.get(m), base.get(m)
            cells.append(f"{fmt(v)} ({float(v) - float(b):+.2g})" if num(v) and num(b) and float(v) != float(b)
                         else fmt(v))
        out.append((name, cells))
    return out
