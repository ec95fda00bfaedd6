"""The one registry of the language's built-in functions.

Every part of the compiler that meets a function call asks this table: the
front end (arity, the dimension rule, check-time folding), the symbol
evaluator (``strict`` values of defaults), the interpreter (``ieee`` values,
the kernel's floating-point behaviour) and code generation (the ``numba`` text,
and the ``source`` text of the comments). A function is added here once.

Two evaluation modes, one definition each:

``ieee``    what the generated kernel computes (Numba with ``error_model="numpy"``):
            x/0 is ±inf or nan, exp overflows to inf, log and sqrt of a negative
            number are nan. Used by :mod:`npgdsl.interp`, the kernel's oracle.
``strict``  for values a user writes as numbers (symbol defaults, ``--set``):
            anything not a finite real number is an :class:`EvalError`, which the
            caller reports with its location.

Dimension rules (``dim``), applied by the units checks (:mod:`npgdsl.frontend`):

``dimensionless``   every argument dimensionless, the result dimensionless (exp, log, tanh)
``half``            the result has half the argument's exponents (sqrt)
``same``            every argument has the first's dimension, and so has the result
                    (abs, min, max, clip)
``select``          the first argument is a condition, the other two share a dimension
                    that is the result's
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["Builtin", "BUILTINS", "CONSTANTS", "EvalError", "get", "ieee_div", "ieee_pow",
           "strict_div", "strict_pow"]


class EvalError(ArithmeticError):
    """A strict evaluation met a value that is not a finite real number."""


_INF = math.inf


# --------------------------------------------------------------------------
# IEEE forms (the kernel's behaviour)
# --------------------------------------------------------------------------


def ieee_div(a: float, b: float) -> float:
    a = float(a)
    b = float(b)
    if b == 0.0:
        if a == 0.0 or math.isnan(a):
            return math.nan
        return math.copysign(_INF, a) * math.copysign(1.0, b)
    return a / b


def ieee_pow(a: float, b: float) -> float:
    try:
        return math.pow(a, b)
    except ValueError:
        if a == 0.0:
            return _INF
        return math.nan
    except OverflowError:
        return _INF if a > 0 or float(b).is_integer() and int(b) % 2 == 0 else -_INF


def _ieee_exp(x):
    try:
        return math.exp(x)
    except OverflowError:
        return _INF


def _ieee_log(x):
    if x == 0.0:
        return -_INF
    if x < 0.0:
        return math.nan
    return math.log(x)


def _ieee_sqrt(x):
    return math.nan if x < 0.0 else math.sqrt(x)


# --------------------------------------------------------------------------
# Strict forms (user-written numbers)
# --------------------------------------------------------------------------


def checked(v: float, what: str, *args: float) -> float:
    """``v``, the result of ``what`` on ``args``, unless it is NaN, or infinite from finite
    arguments (an overflow): an unbounded ``inf`` written by the user may pass through."""
    if math.isnan(v) or (math.isinf(v) and all(math.isfinite(a) for a in args)):
        raise EvalError(f"{what} is {v!r}, not a finite number")
    return v


def strict_div(a: float, b: float) -> float:
    if b == 0.0:
        raise EvalError(f"division by zero ({a!r} / 0)")
    return checked(a / b, f"{a!r} / {b!r}", a, b)


def strict_pow(a: float, b: float) -> float:
    try:
        v = math.pow(a, b)
    except (ValueError, OverflowError, ZeroDivisionError) as exc:
        raise EvalError(f"{a!r} ^ {b!r} is not defined ({exc})") from None
    return checked(v, f"{a!r} ^ {b!r}", a, b)


def _strict(fn: Callable[..., float], name: str) -> Callable[..., float]:
    def call(*args: float) -> float:
        try:
            v = float(fn(*args))
        except (ValueError, OverflowError, ZeroDivisionError) as exc:
            shown = ", ".join(repr(a) for a in args)
            raise EvalError(f"{name}({shown}) is not defined ({exc})") from None
        return checked(v, f"{name}({', '.join(repr(a) for a in args)})", *args)

    return call


def _clip(x, lo, hi):
    return min(max(x, lo), hi)


def _min(*xs):
    return min(xs)


def _max(*xs):
    return max(xs)


# --------------------------------------------------------------------------
# Numba text
# --------------------------------------------------------------------------


def _call_text(fn: str) -> Callable[[list[str]], str]:
    return lambda args: f"{fn}({', '.join(args)})"


def _minmax_text(fn: str) -> Callable[[list[str]], str]:
    return lambda args: args[0] if len(args) == 1 else f"{fn}({', '.join(args)})"


@dataclass(frozen=True)
class Builtin:
    name: str
    min_args: int
    max_args: int | None  # None: any number from min_args on
    dim: str  # the dimension rule (module docstring)
    ieee: Callable[..., float] | None  # None: evaluated by the caller (select is lazy)
    strict: Callable[..., float] | None
    numba: Callable[[list[str]], str]  # the kernel text, from the arguments' texts
    doc: str
    lems: str | None = None  # the LEMS (NeuroML) function of one argument, if LEMS has it

    def arity_ok(self, n: int) -> bool:
        return n >= self.min_args and (self.max_args is None or n <= self.max_args)

    @property
    def arity_text(self) -> str:
        if self.max_args == self.min_args:
            return f"{self.min_args} argument{'s' if self.min_args != 1 else ''}"
        if self.max_args is None:
            return f"at least {self.min_args} arguments"
        return f"{self.min_args} to {self.max_args} arguments"

    @property
    def numeric(self) -> bool:
        """Usable where a number is expected outside a kind (not a condition)."""
        return self.dim != "select"


_LEMS = {"exp": "exp", "log": "log", "sqrt": "sqrt", "abs": "abs", "tanh": "tanh"}


def _b(name, lo, hi, dim, ieee, strict, numba, doc) -> Builtin:
    return Builtin(name, lo, hi, dim, ieee, strict, numba, doc, _LEMS.get(name))


BUILTINS: dict[str, Builtin] = {b.name: b for b in (
    _b("exp", 1, 1, "dimensionless", _ieee_exp, _strict(math.exp, "exp"), _call_text("math.exp"), "exp(x): e to the x (x dimensionless)"),
    _b("log", 1, 1, "dimensionless", _ieee_log, _strict(math.log, "log"), _call_text("math.log"), "log(x): the natural logarithm (x dimensionless)"),
    _b("sqrt", 1, 1, "half", _ieee_sqrt, _strict(math.sqrt, "sqrt"), _call_text("math.sqrt"), "sqrt(x): the square root"),
    _b("abs", 1, 1, "same", abs, _strict(abs, "abs"), _call_text("abs"), "abs(x): the absolute value"),
    _b("tanh", 1, 1, "dimensionless", math.tanh, _strict(math.tanh, "tanh"), _call_text("math.tanh"),
       "tanh(x): the hyperbolic tangent (x dimensionless)"),
    _b("min", 2, None, "same", _min, _strict(_min, "min"), _minmax_text("min"), "min(a, b, ...): the least of its arguments"),
    _b("max", 2, None, "same", _max, _strict(_max, "max"), _minmax_text("max"), "max(a, b, ...): the greatest of its arguments"),
    _b("clip", 3, 3, "same", _clip, _strict(_clip, "clip"), lambda a: f"min(max({a[0]}, {a[1]}), {a[2]})",
       "clip(x, lo, hi): x limited to [lo, hi]"),
    _b("select", 3, 3, "select", None, None, lambda a: f"({a[1]} if {a[0]} else {a[2]})",
       "select(cond, a, b): a where cond holds, else b (inside kinds only)"),
)}

CONSTANTS: dict[str, float] = {"inf": math.inf, "pi": math.pi}


def get(name: str) -> Builtin:
    return BUILTINS[name]
