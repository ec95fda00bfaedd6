"""A small, safe expression language for objectives: no ``eval``.

An objective term is an arithmetic expression over metric names::

    abs(speed_mean - 0.6) + 2 * fell
    max(0, cycle_period_cv - 0.05) ** 2
    (period - 0.5) ** 2 if oscillating else 10

Grammar (a subset of Python's expression syntax, parsed with :mod:`ast` and
interpreted node by node; anything else is rejected): numbers; metric names,
dotted (``legs.LH.cycle_period``); ``+ - * / ** %``; unary ``-``, ``+``,
``not``; comparisons ``< <= > >= == !=`` (chains allowed; true is 1, false 0);
``and``, ``or``; ``a if cond else b``; the functions ``abs min max sqrt exp
log clip(x, lo, hi)``; and ``default(x, d)``: ``x``, or ``d`` where ``x`` has no
value. A boolean metric counts as 0 or 1. When a metric the expression needs is
missing (``None`` or NaN) outside a ``default``, evaluation raises
:class:`Missing` and the caller scores the run as failed.
"""
from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

from ..lang.builtins import BUILTINS, EvalError

__all__ = ["Expr", "ExprError", "Missing", "parse_expr", "FUNCTIONS"]


class ExprError(ValueError):
    """A bad expression; ``col`` is the 1-based column inside the expression text."""

    def __init__(self, message: str, col: int = 1):
        super().__init__(message)
        self.col = col


class Missing(ArithmeticError):
    """A metric the expression needs has no value in this run."""


# the language's own built-in functions (npgdsl.lang.builtins), strict: a math error is Missing
FUNCTIONS: dict[str, tuple[int | None, Callable]] = {
    name: (b.min_args if b.max_args == b.min_args else None, b.strict)
    for name, b in BUILTINS.items() if name in ("abs", "sqrt", "exp", "log", "min", "max", "clip")
}

_BIN = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
        ast.Div: lambda a, b: a / b, ast.Pow: lambda a, b: a ** b, ast.Mod: lambda a, b: a % b}
_CMP = {ast.Lt: lambda a, b: a < b, ast.LtE: lambda a, b: a <= b, ast.Gt: lambda a, b: a > b,
        ast.GtE: lambda a, b: a >= b, ast.Eq: lambda a, b: a == b, ast.NotEq: lambda a, b: a != b}


def _dotted(node) -> str | None:
    parts = []
    while isinstance(node, ast.Attribute):
        parts.append(node.attr)
        node = node.value
    if isinstance(node, ast.Name):
        parts.append(node.id)
        return ".".join(reversed(parts))
    return None


@dataclass(frozen=True)
class Expr:
    text: str
    names: tuple[str, ...]  # metric names used, in order of first use
    _fn: Callable[[Mapping[str, object]], float]

    def __call__(self, metrics: Mapping[str, object]) -> float:
        try:
            v = float(self._fn(metrics))
        except ZeroDivisionError:
            raise Missing(f"division by zero in {self.text!r}") from None
        except (ValueError, OverflowError, EvalError) as e:
            raise Missing(f"{self.text!r}: {e}") from None
        if not math.isfinite(v):
            raise Missing(f"{self.text!r} is not finite")
        return v


def parse_expr(text: str) -> Expr:
    if not isinstance(text, str) or not text.strip():
        raise ExprError("an empty expression")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as e:
        raise ExprError(f"not an expression: {e.msg}", e.offset or 1) from None
    names: list[str] = []

    def col(node) -> int:
        return getattr(node, "col_offset", 0) + 1

    def build(node) -> Callable:
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ExprError(f"only numbers are allowed as constants, not {v!r}", col(node))
            fv = float(v)
            return lambda m: fv
        if isinstance(node, (ast.Name, ast.Attribute)):
            name = _dotted(node)
            if name is None:
                raise ExprError("only metric names may be dotted", col(node))
            if name in FUNCTIONS:
                raise ExprError(f"{name} is a function: call it, e.g. {name}(x)", col(node))
            if name not in names:
                names.append(name)

            def get(m, name=name):
                v = m.get(name)
                if v is None or (isinstance(v, float) and math.isnan(v)):
                    raise Missing(f"metric {name} has no value")
                return float(v)
            return get
        if isinstance(node, ast.UnaryOp):
            a = build(node.operand)
            if isinstance(node.op, ast.USub):
                return lambda m: -a(m)
            if isinstance(node.op, ast.UAdd):
                return a
            if isinstance(node.op, ast.Not):
                return lambda m: float(not a(m))
        if isinstance(node, ast.BinOp) and type(node.op) in _BIN:
            f, a, b = _BIN[type(node.op)], build(node.left), build(node.right)
            return lambda m: f(a(m), b(m))
        if isinstance(node, ast.BoolOp):
            parts = [build(v) for v in node.values]
            if isinstance(node.op, ast.And):
                return lambda m: float(all(p(m) for p in parts))
            return lambda m: float(any(p(m) for p in parts))
        if isinstance(node, ast.Compare) and all(type(o) in _CMP for o in node.ops):
            first = build(node.left)
            rest = [(_CMP[type(o)], build(c)) for o, c in zip(node.ops, node.comparators)]

            def cmp(m):
                x = first(m)
                for f, c in rest:
                    y = c(m)
                    if not f(x, y):
                        return 0.0
                    x = y
                return 1.0
            return cmp
        if isinstance(node, ast.IfExp):
            c, a, b = build(node.test), build(node.body), build(node.orelse)
            return lambda m: a(m) if c(m) else b(m)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "default":
            # default(x, d): x, or d where x has no value (a missing metric, a math error)
            if node.keywords:
                raise ExprError("functions take no keyword arguments", col(node))
            if len(node.args) != 2:
                raise ExprError(f"default takes 2 arguments, got {len(node.args)}", col(node))
            a, b = build(node.args[0]), build(node.args[1])

            def dflt(m):
                try:
                    v = float(a(m))
                except (Missing, ZeroDivisionError, ValueError, OverflowError, EvalError):
                    return b(m)
                return v if math.isfinite(v) else b(m)
            return dflt
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                fname = _dotted(node.func) or "this"
                raise ExprError(f"unknown function {fname!r}; the functions are: " + ", ".join([*FUNCTIONS, "default"]),
                                col(node))
            if node.keywords:
                raise ExprError("functions take no keyword arguments", col(node))
            arity, fn = FUNCTIONS[node.func.id]
            if (arity is not None and len(node.args) != arity) or (arity is None and len(node.args) < 2):
                want = f"{arity}" if arity is not None else "at least 2"
                raise ExprError(f"{node.func.id} takes {want} arguments, got {len(node.args)}", col(node))
            args = [build(a) for a in node.args]
            return lambda m: fn(*(a(m) for a in args))
        raise ExprError(f"{type(node).__name__} is not allowed in an objective", col(node))

    fn = build(tree.body)
    return Expr(text=text, names=tuple(names), _fn=fn)
