"""Parameter domains (``kind K(tau: time > 0)``): which neuron parameters lie outside them.

One function for both times a value is judged: at check time on the defaults (the values
pass, E049 at the value's place) and at run time on the values after ``--set`` (E090).
"""
from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping

from .. import model as M
from ..units import UNITS, unit_for_value

__all__ = ["violations", "describe_bound"]

_HOLDS = {"<": lambda v, b: v < b, "<=": lambda v, b: v <= b, ">": lambda v, b: v > b, ">=": lambda v, b: v >= b}


def violations(kinds: Mapping[str, M.KindDef], neurons: Iterable[M.Neuron],
               values: Mapping[str, float]) -> Iterator[tuple[M.Neuron, M.ParamDecl, str, float, str, float]]:
    """(neuron, parameter, symbol, value, op, bound) for each bound a value breaks (NaN breaks every bound;
    a symbol without a value, already reported elsewhere, is skipped)."""
    for n in neurons:
        kd = kinds.get(n.kind)
        if kd is None:
            continue
        for p in kd.params:
            if not p.domain:
                continue
            sym = n.params.get(p.name)
            v = values.get(sym) if sym is not None else None
            if v is None:
                continue
            for op, bound in p.domain:
                if not _HOLDS[op](v, bound):
                    yield n, p, sym, v, op, bound


def describe_bound(p: M.ParamDecl, op: str, bound: float, value: float) -> str:
    """``must be > 0 ms; it is -25 ms``: in the unit the value reads best in."""
    best = unit_for_value(value if math.isfinite(value) else bound, p.dim)
    if best is None:
        return f"must be {op} {bound:g}; it is {value:g}"
    unit = best[0]
    scale = UNITS[unit][0]
    return f"must be {op} {bound / scale:g} {unit}; it is {value / scale:g} {unit}"
