"""How the legs are coordinated: phases relative to a reference leg, footfall order, and Danner
et al.'s classification of every stride (docs/analysis.md).

Everything here works on touchdown times (the debounced touchdowns of
:func:`npgdsl.analysis.summary.analyze`, ``LegGait.touchdowns``) and per-cycle duty factors, so
it can be tested on synthetic footfalls.

*Phase of leg X relative to the reference leg R* (LH, or the first leg present): for each
touchdown of X inside a cycle ``[t_k, t_k+1)`` of R, ``(t_X - t_k) / (t_k+1 - t_k)``. Over the
window: the circular mean (0-1) and the vector strength (the length of the mean unit vector,
1 = the same phase every cycle, 0 = no relation).

*Footfall order*: in each stride (a cycle of R), the legs in the order of their first touchdown
in it, starting with R (``LH-LF-RH-RF`` is the cat's lateral-sequence walk); the most common
order and the fraction of strides that have it.

*Danner et al.'s rule* (Danner, Shevtsova, Frigon & Rybak 2017, from their simulator's code;
../shared/reference/quadruped-anchors.md), per stride of LH, with phases of the stride's
touchdowns of RH (hind left-right), RF (diagonal) and LF (same-side fore-hind) and the mean duty
factor of the four legs' cycles that start in the stride, in this order (the first that holds):

========  ===============================================================================
walk      duty > 0.5, hind left-right in [0.25, 0.75], diagonal in [0.1, 0.4] or [0.6, 0.9]
trot      hind left-right in [0.25, 0.75], diagonal <= 0.1 or >= 0.9, fore-hind in [0.25, 0.75]
pace      hind left-right in [0.25, 0.75], fore-hind <= 0.1 or >= 0.9 (added: not in the
          reference's list; the rule's complement of trot)
gallop    fore-hind in [0.25, 0.75], hind left-right in [0.025, 0.25] or [0.75, 0.975]
bound     hind left-right <= 0.025 or >= 0.975
========  ===============================================================================

and ``unclassified`` otherwise (or when a leg has no touchdown in the stride).
"""
from __future__ import annotations

from collections import Counter
from typing import Mapping, Sequence

import numpy as np

GAITS = ("walk", "trot", "pace", "gallop", "bound", "unclassified")
QUAD = ("LH", "RH", "LF", "RF")


def circ_stats(phases: Sequence[float]) -> tuple[float | None, float | None]:
    """(circular mean in [0, 1), vector strength in [0, 1]) of phases in cycles."""
    if len(phases) == 0:
        return None, None
    z = np.mean(np.exp(2j * np.pi * np.asarray(phases, dtype=float)))
    r = float(abs(z))
    if r < 1e-9:
        return None, r
    return float(np.angle(z) / (2 * np.pi)) % 1.0, r


def phases_in(ref: Sequence[float], other: Sequence[float]) -> list[tuple[int, float]]:
    """(cycle index k of ``ref``, phase) of every touchdown of ``other`` inside a cycle of ``ref``."""
    R = np.asarray(ref, dtype=float)
    out = []
    for t in other:
        k = int(np.searchsorted(R, t, side="right")) - 1
        if 0 <= k < len(R) - 1:
            out.append((k, float((t - R[k]) / (R[k + 1] - R[k]))))
    return out


def relative_phases(touchdowns: Mapping[str, Sequence[float]], ref: str) -> dict[str, dict]:
    """Per leg other than ``ref``: circular mean, vector strength and count of its phases."""
    out = {}
    for leg, tds in touchdowns.items():
        if leg == ref:
            continue
        ph = [p for _, p in phases_in(touchdowns[ref], tds)]
        m, r = circ_stats(ph)
        out[leg] = {"mean": m, "strength": r, "n": len(ph)}
    return out


def footfall_orders(touchdowns: Mapping[str, Sequence[float]], ref: str) -> list[str]:
    """The order of the legs' first touchdowns in each complete stride of ``ref``."""
    R = list(touchdowns[ref])
    legs = [leg for leg in touchdowns if leg != ref]
    out = []
    for k in range(len(R) - 1):
        firsts = []
        for leg in legs:
            t = [x for x in touchdowns[leg] if R[k] <= x < R[k + 1]]
            if not t:
                break
            firsts.append((t[0], leg))
        else:
            out.append("-".join([ref] + [leg for _, leg in sorted(firsts)]))
    return out


def _inb(x, lo, hi):
    return lo <= x <= hi


def danner_class(duty: float | None, lr: float | None, diag: float | None, fh: float | None) -> str:
    """Danner et al.'s gait of one stride (see the module doc). Phases in [0, 1)."""
    if lr is None or diag is None or fh is None:
        return "unclassified"
    if duty is not None and duty > 0.5 and _inb(lr, 0.25, 0.75) and (_inb(diag, 0.1, 0.4) or _inb(diag, 0.6, 0.9)):
        return "walk"
    if _inb(lr, 0.25, 0.75) and (diag <= 0.1 or diag >= 0.9) and _inb(fh, 0.25, 0.75):
        return "trot"
    if _inb(lr, 0.25, 0.75) and (fh <= 0.1 or fh >= 0.9):
        return "pace"
    if _inb(fh, 0.25, 0.75) and (_inb(lr, 0.025, 0.25) or _inb(lr, 0.75, 0.975)):
        return "gallop"
    if lr <= 0.025 or lr >= 0.975:
        return "bound"
    return "unclassified"


def classify_strides(touchdowns: Mapping[str, Sequence[float]],
                     duties: Mapping[str, Sequence[tuple[float, float]]]) -> list[dict]:
    """Every complete LH stride of a four-legged trace: its start, phases, duty and gait.

    ``duties``: per leg, (touchdown time, duty factor) of each of its complete cycles."""
    if not all(leg in touchdowns for leg in QUAD):
        return []
    R = list(touchdowns["LH"])
    out = []
    for k in range(len(R) - 1):
        a, b = R[k], R[k + 1]

        def first(leg):
            t = [x for x in touchdowns[leg] if a <= x < b]
            return (t[0] - a) / (b - a) if t else None

        ds = []
        for leg in QUAD:
            d = [du for td, du in duties.get(leg, ()) if a <= td < b]
            if d:
                ds.append(d[0])
        duty = float(np.mean(ds)) if len(ds) == len(QUAD) else None
        lr, diag, fh = first("RH"), first("RF"), first("LF")
        out.append({"t": float(a), "period": float(b - a), "duty": duty, "lr": lr, "diag": diag, "fh": fh,
                    "gait": danner_class(duty, lr, diag, fh)})
    return out


def gait_fractions(strides: Sequence[dict]) -> dict[str, float]:
    if not strides:
        return {}
    c = Counter(s["gait"] for s in strides)
    return {g: c[g] / len(strides) for g in GAITS if c[g]}


def most_common(items: Sequence[str]) -> tuple[str | None, float | None]:
    if not items:
        return None, None
    name, n = Counter(items).most_common(1)[0]
    return name, n / len(items)


def stride_phases(touchdowns: Mapping[str, Sequence[float]], ref: str) -> list[tuple[float, float, dict]]:
    """(start, end, {leg: phase of its first touchdown in the stride or None}) of every complete
    stride of ``ref``."""
    R = list(touchdowns[ref])
    out = []
    for k in range(len(R) - 1):
        a, b = R[k], R[k + 1]
        ph = {}
        for leg, tds in touchdowns.items():
            if leg == ref:
                continue
            t = [x for x in tds if a <= x < b]
            ph[leg] = (t[0] - a) / (b - a) if t else None
        out.append((float(a), float(b), ph))
    return out


def _cdist(a: float, b: float) -> float:
    d = abs(a - b) % 1.0
    return min(d, 1.0 - d)
