"""Pass values: every symbol's default evaluated at check time (after the set files).

A default that is not a finite number (``1 / 0``, ``log(-1)``, ``sqrt(-1)``,
``exp(1e6)``, ``10^400``, ``(-8)^0.5``, ``0^-1``, ``inf - inf``) is E047 at its
symbol; defaults that refer to each other in a cycle (``param p = p``,
``p = q; q = p``, ``kind K(a = b, b = a)``) are E048. A symbol that depends on
one already reported is not reported again. The values (SI floats) are kept on
the netlist for the signs pass; ``--set`` may still change them at run time.
"""
from __future__ import annotations

import dataclasses
import math

from ... import model as M
from ...diagnostics import Diagnostic
from ..builtins import EvalError
from ..expr import evaluate, refs
from ..domains import describe_bound, violations
from .elaborate import Netlist
from .resolve import Program

__all__ = ["values"]


def values(prog: Program, net: Netlist) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    table = {s.name: s for s in net.symbols}
    done: dict[str, float] = {}
    failed: set[str] = set()
    diags: list[Diagnostic] = []
    for root, sym in table.items():
        if root in done or root in failed:
            continue
        d = sym.default
        if type(d) is M.Num and math.isfinite(d.value):  # most defaults: a number, no references
            done[root] = float(d.value)
            continue
        # iterative depth-first walk over the references (long chains need no recursion)
        stack: list[tuple[str, bool]] = [(root, False)]
        on_path: list[str] = []
        in_path: set[str] = set()
        while stack:
            name, expanded = stack.pop()
            if expanded:
                on_path.pop()
                in_path.discard(name)
                sym = table[name]
                deps = [r.name for r in refs(sym.default)]
                if any(d in failed or d not in table for d in deps):
                    failed.add(name)
                    continue
                try:
                    done[name] = float(evaluate(sym.default, lambda r: done[r.name], mode="strict"))
                except EvalError as e:
                    failed.add(name)
                    diags.append(Diagnostic("E047", f"{_what(sym)}: {e}", sym.span,
                                            "give it a value that is a finite number"))
                continue
            if name in done or name in failed:
                continue
            if name in in_path:
                continue  # reported below when its cycle closes
            stack.append((name, True))
            on_path.append(name)
            in_path.add(name)
            for d in reversed([r.name for r in refs(table[name].default)]):
                if d in in_path:
                    cycle = on_path[on_path.index(d):] + [d]
                    for c in cycle:
                        failed.add(c)
                    first = table[d]
                    diags.append(Diagnostic("E048", "these defaults refer to each other: " + " -> ".join(cycle),
                                            first.span, "give one of them a number"))
                elif d in table and d not in done and d not in failed:
                    stack.append((d, False))
        # symbols of a cycle are failed; drop partial results of those still pending
    done = {k: v for k, v in done.items() if k not in failed}
    table_spans = {s.name: s.span for s in net.symbols}
    for n, p, sym, v, op, bound in violations(prog.kinds, net.neurons, done):
        diags.append(Diagnostic("E049", f"parameter {p.name} of {n.path} ({n.kind}) {describe_bound(p, op, bound, v)}",
                                table_spans.get(sym, n.span), f"kind {n.kind} declares {p.name} {op} {bound:g} (SI)"))
    return dataclasses.replace(net, defaults=done), tuple(diags)


def _what(sym: M.Symbol) -> str:
    return {"param": f"param {sym.name}", "module_param": f"parameter {sym.name}",
            "neuron_param": f"parameter {sym.name}", "weight": f"the weight of {sym.name}",
            "init": f"the initial value {sym.name}"}.get(sym.origin, sym.name)


def value_or_nan(net: Netlist, name: str) -> float:
    v = (net.defaults or {}).get(name)
    return math.nan if v is None else v
