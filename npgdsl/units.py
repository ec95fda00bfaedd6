"""Units and dimensions: the one table of units the language knows.

A quantity literal is a number followed by a unit expression (``10 ms``,
``5 N``, ``1/N``, ``0.2 N*s/m``); it is converted to SI when parsed. A
dimension is a :class:`~npgdsl.model.Dim` (exponents of m, kg, s).
"""
from __future__ import annotations

import math
import re

from .frozen import Frozen


class Dim(Frozen):
    """A physical dimension as exponents of metre, kilogram and second."""

    m: int = 0
    kg: int = 0
    s: int = 0

    def __str__(self) -> str:  # pragma: no cover - trivial
        return format_dim(self)

DIMENSIONLESS = Dim()
TIME = Dim(s=1)
LENGTH = Dim(m=1)
MASS = Dim(kg=1)
FORCE = Dim(m=1, kg=1, s=-2)
SPEED = Dim(m=1, s=-1)
FREQUENCY = Dim(s=-1)
ANGULAR_SPEED = Dim(s=-1)
LIN_DAMPING = Dim(kg=1, s=-1)  # N*s/m
TORQUE = Dim(m=2, kg=1, s=-2)

# unit name -> (scale to SI, dimension)
UNITS: dict[str, tuple[float, Dim]] = {
    "s": (1.0, TIME),
    "ms": (1e-3, TIME),
    "us": (1e-6, TIME),
    "min": (60.0, TIME),
    "m": (1.0, LENGTH),
    "cm": (1e-2, LENGTH),
    "mm": (1e-3, LENGTH),
    "kg": (1.0, MASS),
    "g": (1e-3, MASS),
    "N": (1.0, FORCE),
    "mN": (1e-3, FORCE),
    "Hz": (1.0, FREQUENCY),
    "rad": (1.0, DIMENSIONLESS),
    "deg": (math.pi / 180.0, DIMENSIONLESS),
    "percent": (0.01, DIMENSIONLESS),
}

# Named dimensions usable in type positions (``tau: time``).
DIMENSIONS: dict[str, Dim] = {
    "time": TIME,
    "length": LENGTH,
    "mass": MASS,
    "force": FORCE,
    "speed": SPEED,
    "velocity": SPEED,
    "frequency": FREQUENCY,
    "torque": TORQUE,
    "dimensionless": DIMENSIONLESS,
}

_UNIT_ALT = "|".join(sorted((re.escape(u) for u in UNITS), key=len, reverse=True))


def dmul(a: Dim, b: Dim) -> Dim:
    return Dim(m=a.m + b.m, kg=a.kg + b.kg, s=a.s + b.s)


def ddiv(a: Dim, b: Dim) -> Dim:
    return Dim(m=a.m - b.m, kg=a.kg - b.kg, s=a.s - b.s)


def dpow(a: Dim, n: int) -> Dim:
    return Dim(m=a.m * n, kg=a.kg * n, s=a.s * n)


def is_dimensionless(d: Dim) -> bool:
    return d.m == 0 and d.kg == 0 and d.s == 0


_NAMED = [(FORCE, "N"), (TORQUE, "N*m")]


def format_dim(d: Dim) -> str:
    """A readable form of a dimension: ``1``, ``s``, ``N``, ``1/N``, ``m/s``."""
    if is_dimensionless(d):
        return "1"
    for named, sym in _NAMED:
        if d == named:
            return sym
        if d == Dim(m=-named.m, kg=-named.kg, s=-named.s):
            return "1/" + sym
    num, den = [], []
    # Express force-bearing dimensions through N when kg appears.
    rest = d
    n_force = 0
    if d.kg != 0:
        n_force = d.kg
        rest = ddiv(d, dpow(FORCE, n_force))
    parts = [("N", n_force), ("m", rest.m), ("kg", rest.kg), ("s", rest.s)]
    for sym, e in parts:
        if e > 0:
            num.append(sym if e == 1 else f"{sym}^{e}")
        elif e < 0:
            den.append(sym if e == -1 else f"{sym}^{-e}")
    top = "*".join(num) if num else "1"
    if den:
        return top + "/" + ("*".join(den) if len(den) == 1 else "(" + "*".join(den) + ")")
    return top


def describe_dim(d: Dim) -> str:
    """``a time (s)``, ``a force (N)``, ``a dimensionless number``."""
    if is_dimensionless(d):
        return "a dimensionless number"
    for name, nd in DIMENSIONS.items():
        if nd == d and name not in ("velocity", "dimensionless"):
            return f"a {name} ({format_dim(d)})"
    return f"a quantity in {format_dim(d)}"


def parse_unit(text: str) -> tuple[float, Dim]:
    """Parse a unit expression such as ``ms``, ``/N``, ``N*s/m``, ``m/s^2``.

    Raises ``KeyError`` with the unknown unit name, ``ValueError`` on bad form.
    """
    text = text.strip()
    scale, dim = 1.0, DIMENSIONLESS
    if not text:
        return scale, dim
    tokens = re.findall(r"[*/]|\^-?\d+|[A-Za-z_]+|\S", text)
    op = "*"
    i = 0
    if tokens and tokens[0] == "/":
        op = "/"
        i = 1
    expect_atom = True
    while i < len(tokens):
        t = tokens[i]
        if expect_atom:
            if t == "1" and i + 1 < len(tokens) and tokens[i + 1] == "/":
                i += 1
                expect_atom = False
                continue
            if not re.fullmatch(r"[A-Za-z_]+", t):
                raise ValueError(f"bad unit expression {text!r}")
            if t not in UNITS:
                raise KeyError(t)
            s, dd = UNITS[t]
            power = 1
            if i + 1 < len(tokens) and tokens[i + 1].startswith("^"):
                power = int(tokens[i + 1][1:])
                i += 1
            s, dd = s**power, dpow(dd, power)
            if op == "*":
                scale, dim = scale * s, dmul(dim, dd)
            else:
                scale, dim = scale / s, ddiv(dim, dd)
            expect_atom = False
        else:
            if t not in "*/":
                raise ValueError(f"bad unit expression {text!r}")
            op = t
            expect_atom = True
        i += 1
    if expect_atom:
        raise ValueError(f"bad unit expression {text!r}")
    return scale, dim


QUANTITY_RE = re.compile(
    r"^\s*(?P<num>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?inf)\s*(?P<unit>.*?)\s*$"
)


def parse_quantity(text: str) -> tuple[float, Dim]:
    """Parse ``"120ms"``, ``"5 N"``, ``"0.3"``, ``"1/N"`` into (SI value, dim)."""
    m = QUANTITY_RE.match(text)
    if not m:
        raise ValueError(f"not a number with an optional unit: {text!r}")
    value = float(m.group("num"))
    scale, dim = parse_unit(m.group("unit"))
    return value * scale, dim


def unit_for_value(value: float, dim: Dim) -> tuple[str, float] | None:
    """The unit in which ``value`` (SI, of dimension ``dim``) reads best (1 <= |v| < 1000
    when one allows it; no unit is made up for dimensions without one): (unit, value in it)."""
    cands = [(u, sc) for u, (sc, d) in UNITS.items() if d == dim and u not in ("min", "percent", "rad", "deg")]
    if not cands:
        return None
    cands.sort(key=lambda c: -c[1])
    mag = abs(value)
    if mag == 0.0 or not math.isfinite(mag):
        return cands[0][0], value / cands[0][1]
    for u, sc in cands:
        if mag / sc >= 1.0:
            return u, value / sc
    return cands[-1][0], value / cands[-1][1]
