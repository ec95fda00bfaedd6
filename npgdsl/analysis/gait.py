"""How the legs are coordinated: phases relative to a reference leg, footfall order, and Danner
et al.'s classification of every stride (docs/analysis.md).

Everything here works on touchdown times (the debounced touchdowns of
:func:`npgdsl.analysis.summary.analyze`, ``LegGait.touchdowns``) and per-cycle duty factors, so
it can be tested on synthetic footfalls.

*Phase of leg X relative to the reference leg R* (LH, or the first leg present): for each
touchdown of X inside a cycle ``[t_k, t_k+1)`` of R, ``(t_X - t_k) / (t_k+1 - t_k)``. Over the
window: the circular mean (0-1) and the vector strength (the length of the mean unit vector,
1 = the same phase every cycle, 0 = no relation).

*A leg's touchdown in a stride* (a cycle ``[a, b)`` of R; :func:`stride_touchdown`, the one rule
that the footfall order, Danner's classification and the push recovery use): its first touchdown
in the stride, or, when it has none there, its touchdown nearest to the stride within ``WRAP``
(0.1) of the stride's length before ``a`` or after ``b``, at phase ``(t - a) / (b - a)`` modulo 1.
A leg that lands with R (a trot's diagonal partner) has a phase near 0 that jitters across the
stride's start: one stride then holds two of its touchdowns and the next none, and the second
is not a missing step but a phase of 0.98 or 0.01.

*Footfall order*: in each stride (a cycle of R), the legs in the order of their touchdowns' phases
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

and ``unclassified`` otherwise (or when a leg has no touchdown for the stride).

*Gait switches* (:func:`gait_switches`, issue 11's walk -> trot -> walk): a run *settles* in a gait
when at least ``SWITCH_HOLD`` (3) consecutive strides have that class; a switch is the change from
one settled gait to the next settled one of another class. It is placed at the first stride of the
new gait (``t``); ``strides`` is how many strides lie between the last stride of the old gait and
that one (0: a clean switch); ``speed`` and ``drive`` are the mean forward speed and drive of the
strides from the last old one to the first new one. A brief excursion (fewer than ``SWITCH_HOLD``
strides of another class, then the old gait again) is not a switch. :func:`gait_hysteresis` pairs
a switch A -> B with the next B -> A: the speeds up and down and their difference.
"""
from __future__ import annotations

from collections import Counter
from typing import Mapping, Sequence

import numpy as np

GAITS = ("walk", "trot", "pace", "gallop", "bound", "unclassified")
QUAD = ("LH", "RH", "LF", "RF")
WRAP = 0.1  # a touchdown this close outside a stride (a fraction of its length) stands for phase ~0
SWITCH_HOLD = 3  # strides of one class for a gait to count as settled  # not in the paper: a choice of the analysis


def stride_touchdown(tds: Sequence[float], a: float, b: float, wrap: float = WRAP) -> tuple[float, float] | None:
    """(time, phase in [0, 1)) of a leg's touchdown for the stride ``[a, b)`` of the reference
    leg: its first touchdown inside, else the nearest one within ``wrap`` of the stride's length
    before ``a`` or after ``b`` (see the module doc); None when there is none."""
    T = b - a
    inside = [x for x in tds if a <= x < b]
    if inside:
        return float(inside[0]), float((inside[0] - a) / T)
    near = [x for x in tds if a - wrap * T <= x < a or b <= x < b + wrap * T]
    if not near:
        return None
    x = min(near, key=lambda x: (a - x) if x < a else (x - b))
    return float(x), float(((x - a) / T) % 1.0)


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
            td = stride_touchdown(touchdowns[leg], R[k], R[k + 1])
            if td is None:
                break
            firsts.append((td[1], leg))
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

        tdk = {leg: ((a, 0.0) if leg == "LH" else stride_touchdown(touchdowns[leg], a, b)) for leg in QUAD}

        ds = []
        for leg in QUAD:  # the duty of each leg's cycle that starts at its touchdown for the stride
            if tdk[leg] is not None:
                # (touchdowns are rounded to 1e-9 s, cycle starts are not: matched within 1 us)
                d = [du for td, du in duties.get(leg, ()) if abs(td - tdk[leg][0]) < 1e-6]
                if d:
                    ds.append(d[0])
        duty = float(np.mean(ds)) if len(ds) == len(QUAD) else None
        lr, diag, fh = (None if tdk[leg] is None else tdk[leg][1] for leg in ("RH", "RF", "LF"))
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
    """(start, end, {leg: the phase of its touchdown for the stride (:func:`stride_touchdown`) or
    None}) of every complete stride of ``ref``."""
    R = list(touchdowns[ref])
    out = []
    for k in range(len(R) - 1):
        a, b = R[k], R[k + 1]
        ph = {}
        for leg, tds in touchdowns.items():
            if leg == ref:
                continue
            td = stride_touchdown(tds, a, b)
            ph[leg] = None if td is None else td[1]
        out.append((float(a), float(b), ph))
    return out


def _cdist(a: float, b: float) -> float:
    d = abs(a - b) % 1.0
    return min(d, 1.0 - d)


def stride_means(strides: Sequence[dict], time, values) -> list[float | None]:
    """The mean of ``values`` (sampled at ``time``) over each stride [t, t + period); None where
    the stride holds no finite sample."""
    t = np.asarray(time, dtype=float)
    v = np.asarray(values, dtype=float)
    out: list[float | None] = []
    for st in strides:
        m = (t >= st["t"]) & (t < st["t"] + st["period"]) & np.isfinite(v)
        out.append(float(np.mean(v[m])) if m.any() else None)
    return out


def stride_speeds(strides: Sequence[dict], time, x) -> list[float | None]:
    """The forward speed of each stride: the displacement of ``x`` over it divided by its period."""
    t = np.asarray(time, dtype=float)
    x = np.asarray(x, dtype=float)
    out: list[float | None] = []
    for st in strides:
        a, b = st["t"], st["t"] + st["period"]
        if b <= a or a < t[0] or b > t[-1]:
            out.append(None)
            continue
        xa, xb = np.interp(a, t, x), np.interp(b, t, x)
        out.append(float((xb - xa) / (b - a)) if np.isfinite(xa) and np.isfinite(xb) else None)
    return out


def _mean(xs) -> float | None:
    xs = [x for x in xs if x is not None]
    return float(np.mean(xs)) if xs else None


def gait_switches(strides: Sequence[dict], hold: int = SWITCH_HOLD) -> list[dict]:
    """The switches between settled gaits in a run's strides (the module doc). Each stride is a
    dict with ``t``, ``period``, ``gait`` and optionally ``speed`` and ``drive``; each switch:
    ``from_gait``, ``to_gait``, ``t``, ``t_from`` (the end of the old gait's last stride), ``strides``,
    ``speed``, ``drive`` (None where the strides lack them)."""
    runs: list[tuple[str, int, int]] = []  # (gait, first index, last index) of each run of one class
    for i, st in enumerate(strides):
        g = st["gait"]
        if runs and runs[-1][0] == g and runs[-1][2] == i - 1:
            runs[-1] = (g, runs[-1][1], i)
        else:
            runs.append((g, i, i))
    settled = [r for r in runs if r[0] != "unclassified" and r[2] - r[1] + 1 >= hold]
    out = []
    for (ga, _, ia), (gb, ib, _) in zip(settled, settled[1:]):
        if ga == gb:
            continue  # an excursion: the same gait again
        span = strides[ia:ib + 1]
        out.append({"from_gait": ga, "to_gait": gb, "t": float(strides[ib]["t"]),
                    "t_from": float(strides[ia]["t"] + strides[ia]["period"]), "strides": ib - ia - 1,
                    "speed": _mean(s.get("speed") for s in span), "drive": _mean(s.get("drive") for s in span)})
    return out


def gait_hysteresis(switches: Sequence[dict]) -> list[dict]:
    """Each switch A -> B paired with the next unpaired switch B -> A after it: ``{"gaits": (A, B),
    "t_up", "t_down", "up": the speed of A -> B, "down": of B -> A, "width": up - down,
    "drive_up", "drive_down"}`` (None where a speed or a drive is unknown)."""
    used: set[int] = set()
    out = []
    for i, a in enumerate(switches):
        if i in used:
            continue
        j = next((j for j in range(i + 1, len(switches)) if j not in used
                  and switches[j]["from_gait"] == a["to_gait"] and switches[j]["to_gait"] == a["from_gait"]), None)
        if j is None:
            continue
        used.update((i, j))
        b = switches[j]
        up, down = a["speed"], b["speed"]
        out.append({"gaits": (a["from_gait"], a["to_gait"]), "t_up": a["t"], "t_down": b["t"], "up": up, "down": down,
                    "width": (up - down) if up is not None and down is not None else None,
                    "drive_up": a["drive"], "drive_down": b["drive"]})
    return out
