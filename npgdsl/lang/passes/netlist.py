"""The elaborate pass's output, read by every later pass: the :class:`Netlist` of one circuit,
its synapses as :class:`Wire` (channels chosen by the signs pass) and the dimension
:class:`Obligation` s the units pass checks."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

from ... import model as M
from ..dims import XD


class Obligation(NamedTuple):
    """A dimension the units pass must check: ``actual`` must equal ``expected`` (a named
    tuple: a large circuit makes one per argument)."""

    expected: XD
    actual: Any  # XD | ZERO_DIM | BOOL
    span: M.Span
    what: str  # e.g. "argument 'tau' of Interneuron"
    signal_env: tuple[tuple[str, str], ...] = ()  # kind signal slot -> model signal name
    code: str = "E040"


@dataclass(frozen=True)
class Wire:
    """A synapse before the signs pass: which channel of ``post`` takes it depends on the
    sign of its weight, known only once a circuit's `set` files have been applied."""

    pre: str
    post: str
    post_kind: str
    channel: str | None  # the input the source names (`-> H.excitatory`), if any
    weight: str  # symbol name
    span: M.Span


@dataclass(frozen=True)
class Netlist:
    circuit: str
    span: M.Span
    neurons: tuple[M.Neuron, ...]
    wires: tuple[Wire, ...]  # the synapses, channels not yet chosen (pass signs)
    symbols: tuple[M.Symbol, ...]
    signals: tuple[M.Signal, ...]
    legs: tuple[M.Leg, ...]
    actuators: tuple[M.Actuator, ...]
    obligations: tuple[Obligation, ...]
    extra_sources: tuple[M.SourceFile, ...] = ()  # overrides files of `set "FILE"`
    synapses: tuple[M.Synapse, ...] = ()  # filled by the signs pass
    defaults: dict | None = None  # symbol -> SI value of its default (the values pass)
    record: tuple[str, ...] = ()  # the circuit's `record` patterns
    record_dt: float | None = None  # `record every T`
    record_inputs: bool = False  # `record inputs`
