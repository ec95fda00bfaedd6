"""Elaborate, step 6: the circuit's ``record`` statements. Each pattern must match some neuron
output or state (E055); ``record every T`` is a positive time; ``record inputs``.

Input: the Program, the circuit's declaration, its neurons, the Tables (for diagnostics).
Output: :class:`Record`.
"""
from __future__ import annotations

import fnmatch
from dataclasses import dataclass

from ... import model as M
from ... import syntax as S
from ...diagnostics import did_you_mean
from ..dims import XD
from .resolve import Program
from .tables import Tables


@dataclass(frozen=True)
class Record:
    patterns: tuple[str, ...] = ()  # the circuit's `record` patterns
    dt: float | None = None  # `record every T`
    inputs: bool = False  # `record inputs`


def record(prog: Program, decl: S.ModuleDecl, neurons: tuple[M.Neuron, ...], tables: Tables) -> Record:
    return Record(_patterns(prog, decl, neurons, tables), _every(decl, tables),
                  any(st.inputs for st in decl.body if isinstance(st, S.MRecord)))


def _every(decl: S.ModuleDecl, tables: Tables) -> float | None:
    every = [st.every for st in decl.body if isinstance(st, S.MRecord) and st.every is not None]
    if not every:
        return None
    e = every[-1]
    if XD(*e.scale_dim) != XD(s=1) or not e.value > 0:
        tables.err("E040", f"record every {e.unit and f'{e.value:g} s' or e.value}: the interval is a positive time",
                   e.span, "e.g. `record every 1 ms`")
        return None
    return e.value


def _patterns(prog: Program, decl: S.ModuleDecl, neurons: tuple[M.Neuron, ...], tables: Tables) -> tuple[str, ...]:
    """The circuit's ``record`` patterns, each matching some neuron output or state (E055)."""
    stmts = [st for st in decl.body if isinstance(st, S.MRecord)]
    if not stmts:
        return ()
    keys = [n.path for n in neurons] + [f"{n.path}.{st.name}" for n in neurons
                                        for st in prog.kinds[n.kind].states]
    paths = {n.path for n in neurons}
    out = []
    for st in stmts:
        for pat, sp in zip(st.patterns, st.spans):
            wild = any(c in pat for c in "*?[")
            if not any(fnmatch.fnmatchcase(k, pat) for k in keys) and not (
                    not wild and any(p == pat or p.startswith(pat + ".") for p in paths)):
                tables.err("E055", f"record \"{pat}\": no neuron output or state of circuit {decl.name} "
                           f"matches it", sp, did_you_mean(pat, keys) or "a state is `<neuron>.<state>`; "
                           "globs: `*` and `?`")
            out.append(pat)
    return tuple(out)
