"""What the elaborate pass's steps add to, passed to each of them explicitly: the symbol
table, the dimension obligations, the body signals named so far, the diagnostics."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ... import model as M
from ...diagnostics import Diagnostic
from ...units import DIMENSIONLESS
from ..dims import ONE, XD
from .netlist import Obligation

# a symbol record without validation: add_symbol builds every field itself (a large circuit
# has hundreds of thousands of symbols)
_SYMBOL = M.Symbol.builder()


@dataclass
class Tables:
    """The accumulators of one circuit's elaboration (they become the Netlist's symbols,
    obligations and signals). A symbol's place is its first insertion: the order of symbols
    is the order of the source."""

    diags: list[Diagnostic] = field(default_factory=list)
    symbols: dict[str, M.Symbol | None] = field(default_factory=dict)  # None: a placeholder (neurons.py)
    obligations: list[Obligation] = field(default_factory=list)
    signals: dict[str, M.Signal] = field(default_factory=dict)

    def err(self, code, msg, span, hint=None, notes=()) -> None:
        self.diags.append(Diagnostic(code, msg, span, hint, tuple(notes)))

    def add_symbol(self, name: str, dim: XD | None, default: M.Expr, origin: str, span: M.Span,
                   doc: str = "") -> None:
        d = (dim or ONE).base() if isinstance(dim, XD) else DIMENSIONLESS
        self.symbols[name] = _SYMBOL(name, d, default, origin, span, doc)

    def signal_dim(self, signal_name: str) -> Any:
        return self.signals[signal_name].dim
