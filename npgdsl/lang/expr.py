"""The one expression tree's operations: walk, evaluate, print.

The tree is :data:`npgdsl.model.Expr` (``Num``, ``Ref``, ``Unary``, ``Binary``,
``Call``); kind equations and symbol defaults are both written in it (a symbol
default's references have the role ``symbol``). Every function call is looked up
in :mod:`npgdsl.lang.builtins`.

* :func:`refs` yields every ``Ref`` of a tree;
* :func:`evaluate` computes a tree's value, ``ieee`` (the kernel's behaviour) or
  ``strict`` (an :class:`~npgdsl.lang.builtins.EvalError` on anything that is not
  a finite real number);
* :func:`render` prints a tree for a target: ``source`` (the language's own
  syntax, for comments and messages) or ``numba`` (the kernel's Python).
"""
from __future__ import annotations

import math
from collections.abc import Callable, Iterator

from ..model import Binary, Call, Expr, Num, Ref, Unary
from .builtins import BUILTINS, EvalError, checked, ieee_div, ieee_pow, strict_div, strict_pow

__all__ = ["refs", "evaluate", "render", "EvalError"]


def refs(e: Expr) -> Iterator[Ref]:
    """Every Ref of ``e``, left to right (iteratively: no recursion limit)."""
    stack = [e]
    while stack:
        x = stack.pop()
        if isinstance(x, Ref):
            yield x
        elif isinstance(x, Unary):
            stack.append(x.arg)
        elif isinstance(x, Binary):
            stack.append(x.right)
            stack.append(x.left)
        elif isinstance(x, Call):
            stack.extend(reversed(x.args))


# --------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------

_CMP: dict[str, Callable[[float, float], bool]] = {
    "<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b,
    ">=": lambda a, b: a >= b, "==": lambda a, b: a == b, "!=": lambda a, b: a != b,
}


def evaluate(e: Expr, lookup: Callable[[Ref], float], mode: str = "ieee") -> float:
    """The value of ``e``; ``lookup(ref)`` gives each Ref's value.

    ``mode`` ``ieee``: IEEE results (inf, nan) as the kernel computes them;
    ``strict``: :class:`EvalError` for a division by zero, a function outside its
    domain, an overflow, or any result that is not finite.
    """
    strict = mode == "strict"
    return _ev(e, lookup, strict, strict_div if strict else ieee_div, strict_pow if strict else ieee_pow)


def _ev(x: Expr, lookup: Callable[[Ref], float], strict: bool, div, pw):
    """One node of :func:`evaluate`. A module-level function, not a recursive closure: a closure
    that calls itself is a reference cycle, and parameter events evaluate symbols inside the body
    loop, where the garbage collector is off (each evaluation of the whole cat's symbols left
    1.5 MB of such cycles behind)."""
    if isinstance(x, Num):
        if strict and x.value != x.value:
            raise EvalError("a value that could not be determined (NaN)")
        return x.value
    if isinstance(x, Ref):
        return lookup(x)
    if isinstance(x, Binary):
        op = x.op
        if op == "and":
            return bool(_ev(x.left, lookup, strict, div, pw)) and bool(_ev(x.right, lookup, strict, div, pw))
        if op == "or":
            return bool(_ev(x.left, lookup, strict, div, pw)) or bool(_ev(x.right, lookup, strict, div, pw))
        a = _ev(x.left, lookup, strict, div, pw)
        b = _ev(x.right, lookup, strict, div, pw)
        if op == "+":
            v = a + b
        elif op == "-":
            v = a - b
        elif op == "*":
            v = a * b
        elif op == "/":
            return div(a, b)
        elif op == "^":
            return pw(a, b)
        else:
            return _CMP[op](a, b)
        return checked(v, f"{a!r} {op} {b!r}", a, b) if strict else v
    if isinstance(x, Unary):
        v = _ev(x.arg, lookup, strict, div, pw)
        return -v if x.op == "neg" else (not v)
    if isinstance(x, Call):
        b = BUILTINS[x.fn]
        if x.fn == "select":
            c, a1, a2 = x.args
            return _ev(a1, lookup, strict, div, pw) if _ev(c, lookup, strict, div, pw) else _ev(a2, lookup, strict, div, pw)
        args = [_ev(a, lookup, strict, div, pw) for a in x.args]
        if not b.arity_ok(len(args)):
            raise EvalError(f"{x.fn}() takes {b.arity_text}, got {len(args)}")
        return (b.strict if strict else b.ieee)(*args)
    raise TypeError(f"not an expression: {x!r}")  # pragma: no cover


# --------------------------------------------------------------------------
# Printing
# --------------------------------------------------------------------------

# precedence, loosest first (Python's, which the language follows)
_PREC = {"or": 1, "and": 2, "not": 3, "<": 4, "<=": 4, ">": 4, ">=": 4, "==": 4, "!=": 4,
         "+": 5, "-": 5, "*": 6, "/": 6, "neg": 7, "^": 8}
_ATOM = 9
_COMPARE = {"<", "<=", ">", ">=", "==", "!="}


def _num_source(v: float) -> str:
    if math.isfinite(v) and v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def _num_numba(v: float) -> str:
    if math.isnan(v):
        return "math.nan"
    if math.isinf(v):
        return "math.inf" if v > 0 else "-math.inf"
    return repr(float(v))


def _name_source(r: Ref) -> str:
    return f"d({r.name})/dt" if r.role == "signal_rate" else r.name


def render(e: Expr, target: str = "source", name: Callable[[Ref], str] | None = None) -> str:
    """``e`` as text for ``target`` (``source`` or ``numba``); ``name(ref)`` gives each
    Ref's text (default: its name in the language)."""
    numba = target == "numba"
    num = _num_numba if numba else _num_source
    name = name or _name_source

    def r(x: Expr) -> tuple[str, int]:
        if isinstance(x, Num):
            t = num(x.value)
            return t, (_PREC["neg"] if t.startswith("-") else _ATOM)
        if isinstance(x, Ref):
            return name(x), _ATOM
        if isinstance(x, Unary):
            p = _PREC[x.op]
            a, ap = r(x.arg)
            if ap < p or (x.op == "neg" and a.startswith("-")):
                a = f"({a})"
            return (f"-{a}" if x.op == "neg" else f"not {a}"), p
        if isinstance(x, Binary):
            if x.op == "^" and numba:
                return f"math.pow({r(x.left)[0]}, {r(x.right)[0]})", _ATOM
            p = _PREC[x.op]
            a, ap = r(x.left)
            b, bp = r(x.right)
            # left-associative evaluation: a parenthesis on the left only when looser
            # (or a comparison, which Python would chain, or a power, which is right-
            # associative); always on the right when not tighter, so that the float
            # operations keep the tree's order
            if ap < p or (ap == p and (x.op in _COMPARE or x.op == "^")):
                a = f"({a})"
            if bp <= p:
                b = f"({b})"
            return f"{a} {x.op} {b}", p
        if isinstance(x, Call):
            args = [r(a)[0] for a in x.args]
            if numba:
                b = BUILTINS.get(x.fn)
                if b is None:
                    raise ValueError(f"unknown function {x.fn!r}")
                if not b.arity_ok(len(args)) and not (x.fn in ("min", "max") and len(args) == 1):
                    raise ValueError(f"{x.fn} takes {b.arity_text}")
                return b.numba(args), _ATOM
            return f"{x.fn}({', '.join(args)})", _ATOM
        raise TypeError(f"not an expression: {x!r}")  # pragma: no cover

    return r(e)[0]
