"""The rhythm of any named signals of a trace (circuits that are not NPGs): ``npgc analyze
TRACE --signals GLOB``. Each signal is "on" above its level (by default half-way between its
10th and 90th percentiles after settling, with a hysteresis of 5 % of that range); its cycles
run from onset to onset (the same debouncing and cycle rules as the gait analysis: `cycles`,
`debounce`). The phase of each signal is the circular mean of its onsets within the first
signal's cycles."""
from __future__ import annotations

import fnmatch
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .summary import _circ_mean, _cv, cycles, debounce

__all__ = ["signal_rhythms", "match_signals"]

HYSTERESIS = 0.05  # of the signal's 10-90 % range  # not in the paper: a choice of the analysis


def match_signals(trace: Mapping[str, Any], patterns: Sequence[str]) -> list[str]:
    """The trace keys (time series as long as ``time``) that the globs match, in trace order."""
    n = len(np.asarray(trace["time"]))
    keys = [k for k in trace if k != "time" and np.asarray(trace[k]).shape == (n,)]
    out = []
    for pat in patterns:
        hits = [k for k in keys if fnmatch.fnmatchcase(k, pat) and k not in out]
        if not hits:
            raise KeyError(pat)
        out += hits
    return out


def _on(y: np.ndarray, level: float, band: float) -> np.ndarray:
    on = np.zeros(y.shape, dtype=bool)
    state = bool(y[0] > level)
    for i, v in enumerate(y):
        if state and v < level - band:
            state = False
        elif not state and v > level + band:
            state = True
        on[i] = state
    return on


def signal_rhythms(trace: Mapping[str, Any], names: Sequence[str], settle: float = 2.0,
                   level: float | None = None) -> dict[str, dict[str, Any]]:
    """name -> {cycles, period, period_cv, duty, level, phase} (phase relative to ``names[0]``)."""
    t = np.asarray(trace["time"], dtype=float)
    w = t >= settle
    out: dict[str, dict[str, Any]] = {}
    onsets_of: dict[str, list[float]] = {}
    for name in names:
        y = np.asarray(trace[name], dtype=float)
        yw = y[w] if w.any() else y
        lo, hi = (float(np.percentile(yw, 10)), float(np.percentile(yw, 90))) if yw.size else (0.0, 0.0)
        lev = (lo + hi) / 2 if level is None else float(level)
        ivals, _ = debounce(t, _on(y, lev, HYSTERESIS * (hi - lo)), 0.0, 0.0)
        _, cyc = cycles(t, ivals, settle, float(t[-1]))
        row: dict[str, Any] = {"cycles": len(cyc), "level": lev, "period": None, "period_cv": None, "duty": None,
                               "phase": None}
        if cyc and hi > lo:
            T = np.array([s1 - s0 for s0, _, s1 in cyc])
            on = np.array([min(e0, s1) - s0 for s0, e0, s1 in cyc])
            row.update(period=float(T.mean()), period_cv=_cv(T), duty=float((on / T).mean()))
        out[name] = row
        onsets_of[name] = [s0 for s0, _, _ in cyc]
    ref = onsets_of.get(names[0], []) if names else []
    for name in names:
        if not ref or out[name]["cycles"] == 0:
            continue
        ph = []
        for a, b in zip(ref, ref[1:]):
            ph += [(s - a) / (b - a) for s in onsets_of[name] if a <= s < b]
        out[name]["phase"] = 0.0 if name == names[0] else _circ_mean(ph)
    return out
