"""Pass bindings: every declared muscle of a leg with motors has its motor neuron (signals
are checked against muscles and feet while elaborating; a body, if given, by its checker)."""
from __future__ import annotations

from typing import Callable, Sequence

from ... import model as M
from ...diagnostics import Diagnostic
from .elaborate import Netlist

BodyChecker = Callable[[M.CheckedModel], Sequence[Diagnostic]]


def bindings(net: Netlist) -> tuple[Diagnostic, ...]:
    """Signals refer to declared muscles and feet (checked while elaborating);
    every declared muscle of a leg with motors has its motor neuron."""
    diags: list[Diagnostic] = []
    acts = {(a.leg, a.muscle) for a in net.actuators}
    legs_with_motors = {a.leg for a in net.actuators}
    for leg in net.legs:
        if leg.path not in legs_with_motors:
            continue
        for m in leg.muscles:
            if (leg.path, m) not in acts:
                diags.append(Diagnostic("E076", f"muscle {m} of {leg.path or leg.module} has no motor neuron",
                                        leg.span, "add it to the motor family"))
    return tuple(diags)
