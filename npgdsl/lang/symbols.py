"""Symbols: evaluate the overridable scalars of a checked model to SI floats.

Every number of a model that a user may change is a :class:`~npgdsl.model.Symbol`
whose default is an expression over other symbols (an ``Expr``). Evaluation

* takes the overrides (``--set``) first: an overridden symbol's default is not
  evaluated at all, and everything that depends on it sees the new value;
* evaluates the remaining defaults in dependency (topological) order;
* reports a cycle or an unknown reference as :class:`~npgdsl.errors.UserError`
  ``E093`` (the front end normally rejects those first).

:class:`Overrides` parses ``NAME=VALUE`` strings against a model: the name must
exist (with a did-you-mean) and the value's unit must have the symbol's
dimension.
"""
from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Iterator, Mapping

from ..errors import UserError
from ..model import CheckedModel, Dim, Expr, Symbol
from ..units import QUANTITY_RE, describe_dim, format_dim, is_dimensionless, parse_quantity, unit_for_value
from .domains import describe_bound, violations
from .expr import EvalError, evaluate, refs

__all__ = ["evaluate_symbols", "reevaluate_symbols", "SymbolGraph", "Overrides", "parse_override", "symbol_table",
           "sexpr_refs"]


# --------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------


def sexpr_refs(e: Expr) -> Iterator[str]:
    """The symbol names a symbol default refers to."""
    for r in refs(e):
        yield r.name


def _eval(e: Expr, env: Mapping[str, float], owner: str) -> float:
    try:
        return float(evaluate(e, lambda r: env[r.name], mode="strict"))
    except EvalError as exc:
        raise UserError("E093", f"symbol {owner}: {exc} in its default") from None


def symbol_table(model: CheckedModel) -> dict[str, Symbol]:
    return {s.name: s for s in model.symbols}


def _visit(name: str, path: list[str], table: Mapping[str, Symbol], values: dict[str, float],
           state: dict[str, int]) -> None:
    """Evaluate symbol ``name`` into ``values``, its references first. A module-level function,
    not a closure: a recursive closure is a reference cycle, and a run's parameter events call
    this inside the body loop, where the garbage collector is off (docs/internals.md)."""
    if name in values:
        return
    mark = state.get(name)
    if mark == 1:
        cycle = path[path.index(name):] + [name]
        raise UserError("E093", "symbol defaults form a cycle: " + " -> ".join(cycle),
                        "override one of them with --set, or fix the circuit")
    state[name] = 1
    sym = table[name]
    # iterative over the refs, recursive over depth (defaults are shallow)
    for ref in sexpr_refs(sym.default):
        if ref not in table:
            raise UserError("E093", f"symbol {name}: its default refers to unknown symbol {ref!r}")
        _visit(ref, path + [name], table, values, state)
    values[name] = _eval(sym.default, values, name)
    state[name] = 2


def evaluate_symbols(model: CheckedModel, overrides: Mapping[str, float] | None = None) -> dict[str, float]:
    """All symbols of ``model`` as SI floats, with ``overrides`` (name -> SI value) applied.

    The result is ordered like ``model.symbols``.
    """
    table = symbol_table(model)
    overrides = dict(overrides or {})
    for name in overrides:
        if name not in table:
            raise _unknown(name, table)
    values = _evaluate_all(model, table, {n: float(v) for n, v in overrides.items()})
    if overrides:
        _check_domains(model, values, overrides)
    return {s.name: values[s.name] for s in model.symbols}


def _evaluate_all(model: CheckedModel, table: Mapping[str, Symbol], values: dict[str, float]) -> dict[str, float]:
    """Every symbol into ``values`` (which holds the overrides), each after the symbols its default
    refers to: the insertion order is a topological order (SymbolGraph reads it)."""
    state: dict[str, int] = {}  # 1 = on the stack, 2 = done
    for sym in model.symbols:
        _visit(sym.name, [], table, values, state)
    return values


def _check_domains(model: CheckedModel, values: Mapping[str, float], overrides: Mapping[str, float]) -> None:
    """E090 when an overridden value puts a kind's parameter outside its declared domain."""
    bad = next(violations(model.kinds, model.neurons, values), None)
    if bad is not None:
        n, p, sym, v, op, bound = bad
        given = f"--set {sym}" if sym in overrides else "--set " + ", ".join(sorted(overrides))
        raise UserError("E090", f"{given}: parameter {p.name} of {n.path} ({n.kind}) {describe_bound(p, op, bound, v)}",
                        f"kind {n.kind} declares {p.name} {op} {bound:g} (SI)")


class SymbolGraph:
    """Who depends on whom among a model's symbols: for re-evaluating only what a changed
    override reaches (:func:`reevaluate_symbols`). ``rank`` numbers the symbols in the
    evaluation's own order, every symbol after the symbols its default refers to."""

    def __init__(self, model: CheckedModel):
        self.table = symbol_table(model)
        self.users: dict[str, list[str]] = {n: [] for n in self.table}
        for sym in model.symbols:
            for ref in dict.fromkeys(sexpr_refs(sym.default)):
                if ref in self.users:
                    self.users[ref].append(sym.name)
        order = _evaluate_all(model, self.table, {})  # the evaluation's own order: references first
        self.rank = {n: i for i, n in enumerate(order)}
        self._reach: dict[frozenset, list[str]] = {}

    def reached(self, names: Iterable[str]) -> list[str]:
        """Every symbol whose default depends on ``names`` (transitively), in topological order."""
        key = frozenset(names)
        got = self._reach.get(key)
        if got is None:
            seen: set[str] = set()
            todo = [u for n in key for u in self.users.get(n, ())]
            while todo:
                n = todo.pop()
                if n not in seen:
                    seen.add(n)
                    todo.extend(self.users[n])
            got = self._reach[key] = sorted(seen, key=self.rank.__getitem__)
        return got


def reevaluate_symbols(model: CheckedModel, values: Mapping[str, float], overrides: Mapping[str, float],
                       changed: Iterable[str], graph: SymbolGraph | None = None) -> dict[str, float]:
    """:func:`evaluate_symbols` (``model``, ``overrides``) from ``values``, an evaluation with the
    same overrides but for the symbols in ``changed``: only those and the symbols that depend on
    them are evaluated again, the rest is taken from ``values`` (the same floats, as each symbol
    is a function of its references alone). A parameter event's exact update: about 0.3 ms on
    the whole cat, where a whole evaluation takes 7 ms."""
    graph = graph or SymbolGraph(model)
    changed = list(changed)
    for name in changed:
        if name not in graph.table:
            raise _unknown(name, graph.table)
    new = dict(values)
    for name in changed:
        new[name] = float(overrides[name]) if name in overrides else _eval(graph.table[name].default, new, name)
    for name in graph.reached(changed):
        if name not in overrides:
            new[name] = _eval(graph.table[name].default, new, name)
    if overrides:
        _check_domains(model, new, overrides)
    return new


# --------------------------------------------------------------------------
# --set NAME=VALUE
# --------------------------------------------------------------------------


def _unknown(name: str, table: Mapping[str, Symbol], where: str = "--set") -> UserError:
    close = difflib.get_close_matches(name, list(table), n=3, cutoff=0.6)
    if close:
        hint = "did you mean " + " or ".join(repr(c) for c in close) + "?"
    else:
        hint = "`npgc sim --list-params` (or the compiled model's JSON) lists the symbols"
    return UserError("E090", f"{where}: no parameter named {name!r}", hint)


def _example(dim: Dim) -> str:
    ex = {"s": "120ms", "N": "5N", "1/N": "0.01/N", "m": "2cm", "m/s": "0.1m/s"}
    return ex.get(format_dim(dim), f"1 {format_dim(dim)}")


def _eg(where: str, name: str, value: str) -> str:
    """An example of writing ``name`` = ``value`` where the user wrote it."""
    return f"--set {name}={value}" if where.startswith("--set") else f"{name}: {value}"  # a file entry


def _unit_hint(where: str, name: str, value: str, dim: Dim, current: float | None) -> str:
    """Give the unit: the one the current value reads best in (``500 ms`` for a time of 0.25 s)."""
    if current is not None:
        best = unit_for_value(current, dim)
        if best is not None:
            unit, now = best
            return f"give the unit, e.g. {_eg(where, name, value + unit)} (it is now {now:g} {unit})"
    text = format_dim(dim)
    return f"give the unit, e.g. {_eg(where, name, value + (text if text in ('s', 'N', 'm') else ' ' + text))}"


def parse_value(sym: Symbol, value, where: str = "--set", current: float | None = None) -> float:
    """The SI value of ``value`` (a number, or text such as ``"120 ms"``) for symbol ``sym``,
    checking its unit; messages begin with ``where`` (``--set``, a file's entry, ...)."""
    name = sym.name
    lead = f"{where} {name}" if where else name  # how a message names what was given
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UserError("E090", f"{lead}: expected a number or a quantity such as '120 ms', got {value!r}")
    value = repr(float(value)) if isinstance(value, (int, float)) else value.strip()
    m = QUANTITY_RE.match(value)
    if not value or not m:
        raise UserError("E090", f"{lead}: {value!r} is not a number with an optional unit",
                        f"{name} is {describe_dim(sym.dim)}; e.g. "
                        f"{_eg(where, name, _example(sym.dim) if not is_dimensionless(sym.dim) else '0.5')}")
    try:
        si, dim = parse_quantity(value)
    except KeyError as exc:
        raise UserError("E090", f"{lead}: unknown unit {exc.args[0]!r} in {value!r}",
                        f"{name} is {describe_dim(sym.dim)}") from None
    except ValueError:
        raise UserError("E090", f"{lead}: bad unit in {value!r}", f"{name} is {describe_dim(sym.dim)}") from None
    has_unit = bool(m.group("unit"))
    if not has_unit:
        if not is_dimensionless(sym.dim) and si != 0.0:
            raise UserError("E090", f"{lead}={value}: a bare number, but {name} is {describe_dim(sym.dim)}",
                            _unit_hint(where, name, value, sym.dim, current))
    elif dim != sym.dim:
        raise UserError("E090", f"{lead}={value}: {describe_dim(dim)} given, but {name} is "
                                f"{describe_dim(sym.dim)}",
                        f"e.g. {_eg(where, name, _example(sym.dim) if not is_dimensionless(sym.dim) else '0.5')}")
    if not math.isfinite(si) and not (math.isinf(si) and current == si):  # an unbounded window may stay so
        raise UserError("E090", f"{lead}={value}: {si!r} is not a finite number",
                        f"{name} is now {current!r}" if current is not None else None)
    return float(si)


def parse_override(model: CheckedModel | Mapping[str, Symbol], text: str,
                   current: Mapping[str, float] | None = None, where: str = "--set") -> tuple[str, float]:
    """Parse one ``NAME=VALUE`` into (symbol name, SI value), checking name and unit.
    ``current`` (name -> SI value), when given, lets a message suggest the unit in use."""
    table = model if isinstance(model, Mapping) else symbol_table(model)
    if "=" not in text:
        raise UserError("E090", f"{where} {text!r}: expected NAME=VALUE", "e.g. --set LH.npg.extensor.T1.tau=120ms")
    name, _, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not name:
        raise UserError("E090", f"{where} {text!r}: the name is empty", "e.g. --set moss_gate=-2")
    if name not in table:
        raise _unknown(name, table, where)
    return name, parse_value(table[name], value, where, current.get(name) if current is not None else None)


class Overrides(Mapping[str, float]):
    """A checked set of symbol overrides: name -> SI value (later ``--set`` wins)."""

    def __init__(self, values: Mapping[str, float] | None = None, texts: Mapping[str, str] | None = None):
        self._values = dict(values or {})
        self.texts = dict(texts or {})  # name -> the text the user wrote

    @classmethod
    def parse(cls, model: CheckedModel, items: Iterable[str]) -> "Overrides":
        table = symbol_table(model)
        values: dict[str, float] = {}
        texts: dict[str, str] = {}
        current: dict[str, float] | None = None
        for text in items:
            try:
                name, value = parse_override(table, text)
            except UserError:
                if current is None:
                    try:
                        current = evaluate_symbols(model)
                    except UserError:
                        current = {}
                name, value = parse_override(table, text, current)  # raises again, with the unit in use
            if not math.isfinite(value):
                if current is None:
                    current = evaluate_symbols(model)
                if not (math.isinf(value) and current.get(name) == value):  # an unbounded window may stay so
                    raise UserError("E090", f"--set {text}: {value!r} is not a finite number",
                                    f"{name} is now {current.get(name)!r}")
            values[name] = value
            texts[name] = text.partition("=")[2].strip()
        return cls(values, texts)

    def __getitem__(self, key: str) -> float:
        return self._values[key]

    def __iter__(self):
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        return f"Overrides({self._values!r})"
