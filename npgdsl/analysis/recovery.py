"""How a gait recovers after a perturbation (a push): strides until phases and speed are back."""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from .gait import _cdist, circ_stats, stride_phases
from .summary import analyze

__all__ = ["recovery"]


def recovery(trace: Mapping[str, Any], t_event: float, settle: float = 2.0, phase_tol: float = 0.05,
             speed_tol: float = 0.05) -> dict:
    """How a gait recovers after a perturbation at ``t_event`` (a push): the reference is the
    strides of the reference leg (LH, or the first leg) that end by ``t_event`` after
    ``settle``: each other leg's circular mean phase and the mean speed (``trunk.x`` over those
    strides). Every stride that starts after ``t_event`` gets its largest phase deviation from
    the reference and its speed (the stride's displacement over its period). ``strides`` is
    the number of strides after the event until the first one from which every stride is
    within ``phase_tol`` and ``speed_tol`` (relative), None when the trace never settles."""
    s = analyze(trace, settle=settle)
    tds = {leg: list(g.touchdowns) for leg, g in s.legs.items()}
    ref = s.phase_reference
    if ref is None or len(tds.get(ref, [])) < 3:
        return {"reference": ref, "strides": None, "after": [], "note": "too few strides"}
    t = np.asarray(trace["time"], dtype=float)
    x = np.asarray(trace["trunk.x"], dtype=float)
    sp = stride_phases(tds, ref)
    before = [st for st in sp if st[1] <= t_event]
    after = [st for st in sp if st[0] >= t_event]
    if not before:
        return {"reference": ref, "strides": None, "after": [], "note": "no stride before the event"}
    refph = {}
    for leg in tds:
        if leg != ref:
            refph[leg] = circ_stats([p[leg] for _, _, p in before if p.get(leg) is not None])[0]
    x_at = lambda tt: float(np.interp(tt, t, x))  # noqa: E731
    v_ref = (x_at(before[-1][1]) - x_at(before[0][0])) / (before[-1][1] - before[0][0])
    rows = []
    for a, b, ph in after:
        dev = max((_cdist(ph[leg], refph[leg]) if ph.get(leg) is not None and refph.get(leg) is not None else 1.0)
                  for leg in refph) if refph else 0.0
        v = (x_at(b) - x_at(a)) / (b - a)
        ok = dev <= phase_tol and abs(v - v_ref) <= speed_tol * abs(v_ref)
        rows.append({"t": a, "phase_dev": dev, "speed": v, "ok": ok})
    n = None
    for i in range(len(rows)):
        if all(r["ok"] for r in rows[i:]):
            n = i
            break
    return {"reference": ref, "phases": refph, "speed": v_ref, "strides": n, "after": rows}
