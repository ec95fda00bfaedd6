"""Scenario events in a body run (npgdsl/events.py parses and checks them).

:func:`body_events` resolves a run's events against its world, binding and circuit into a
:class:`BodyEvents`; :func:`npgdsl.body.sim.simulate` runs its compiled stepping (the
native driver, or the Python loop) in segments that end at the events' steps and calls
:meth:`BodyEvents.apply` there, in Python, once per event step: no cost on the other steps.

* impulse J on a body at t: the force J/dt at the body's centre of mass (world frame) during
  the one step from t, so its momentum changes by exactly J (the step integrates the force
  over dt; tests/test_events.py);
* force F on [from, to): the same force held over those steps. DART clears external forces at
  the end of every ``World::step(resetCommand=true)``; while a force event is active the loop
  steps with ``resetCommand = false`` (native.NP_RESET) and the forces are cleared and
  re-added here at each event step (every dof's joint force is set before each step, so the
  joint forces are the same);
* step and ramp: the circuit's P, I and D arrays replaced in the run's buffers (events.ParamEvents);
* cut: the signal's row of the binding's signal table (the run's copy) set to ``Q_CUT``,
  which body_sense writes as 0 (value and rate).
"""
from __future__ import annotations

import bisect
from dataclasses import dataclass

import numpy as np

from ..events import BODY_KINDS, ParamEvents, event_steps, step_of
from . import muscles as MK
from . import native as NT


def body_names(body, legs) -> list[str]:
    """The names an impulse or force event may give: ``trunk`` and each segment of the legs."""
    names = ["trunk"]
    for leg in legs:
        names += [s.name for s in body.legs[leg].segments]
    return names


@dataclass
class _Pulse:
    bn: object
    F: np.ndarray
    k0: int
    k1: int


class BodyEvents:
    def __init__(self, events, bw, binding, compiled=None, overrides=None):
        self.events = list(events)
        dt = bw.dt
        self.dt = dt
        self.pulses: list[_Pulse] = []
        names = body_names(bw.scenario.body, bw.scenario.legs)
        for e in self.events:
            if e.kind in BODY_KINDS:
                if e.body not in names:
                    from ..diagnostics import did_you_mean

                    raise e.error("B062", "body", f"unknown body {e.body!r} in scenario {bw.scenario.name}",
                                  did_you_mean(e.body, names) or "bodies: " + ", ".join(names))
                bn = bw.skel.getBodyNode(e.body)
                k0, k1 = event_steps(e, dt)
                F = np.asarray(e.vector, float) / (dt if e.kind == "impulse" else 1.0)
                self.pulses.append(_Pulse(bn, F, k0, k1))
        sig_names = [s[0] for s in binding.signals]
        needs_circuit = any(e.kind in ("step", "ramp") for e in self.events)
        if needs_circuit and compiled is None:
            e = next(e for e in self.events if e.kind in ("step", "ramp"))
            raise e.error("B063", "param", "a parameter event needs a circuit; this run has none")
        self.params = None
        self.cuts: list[tuple[int, str]] = []
        if compiled is not None:
            self.params = ParamEvents(self.events, compiled, overrides, dt, sig_names)
            self.cuts = self.params.cuts
        else:
            for e in self.events:
                if e.kind == "cut":
                    if e.signal not in sig_names:
                        raise e.error("B064", "signal", f"{e.signal!r} is not a bound signal of this run",
                                      "its signals: " + ", ".join(sig_names) if sig_names else "it reads none")
                    self.cuts.append((step_of(e.t0, dt), e.signal))
        self.slots = {s[0]: s[1] for s in binding.signals}
        acts: set[int] = set()
        for p in self.pulses:
            acts |= {p.k0, p.k1}
        acts |= {k for k, _ in self.cuts}
        if self.params is not None:
            acts |= {k for k, _ in self.params.updates}
        self.steps = sorted(acts)
        self._up = dict(self.params.updates) if self.params is not None else {}
        self.reset = 1

    def next(self, i: int) -> int:
        """The first event step >= i (a huge number when none)."""
        j = bisect.bisect_left(self.steps, i)
        return self.steps[j] if j < len(self.steps) else 1 << 62

    def apply(self, i: int, buf, nat) -> int:
        """Everything that happens at step i, before it runs; returns World::step's resetCommand."""
        if any(p.k0 == i or p.k1 == i for p in self.pulses):
            for bn in {id(p.bn): p.bn for p in self.pulses}.values():
                bn.clearExternalForces()
            active = [p for p in self.pulses if p.k0 <= i < p.k1]
            for p in active:
                p.bn.addExtForce(p.F, p.bn.getLocalCOM(), False, True)
            self.reset = 0 if active else 1
            if nat is not None:
                nat.NP[NT.NP_RESET] = self.reset
        for k, name in self.cuts:
            if k == i:
                BI = buf.view("BI")
                oki, nk = int(BI[MK.H_OKI]), int(BI[MK.H_NK])
                slot = self.slots[name]
                for r in range(nk):
                    if BI[oki + r * MK.KI + MK.KI_SLOT] == slot:
                        BI[oki + r * MK.KI + MK.KI_QTY] = MK.Q_CUT
        if i in self._up:
            P, I, D = self.params.arrays_at(self._up[i])
            buf.view("P")[:] = P
            buf.view("I")[:] = I
            buf.view("D")[:] = D
        return self.reset

    def finish(self, nat) -> None:
        """Leave the world as built (sweeps reuse worlds): no external force, resetCommand 1."""
        for p in self.pulses:
            p.bn.clearExternalForces()
        if nat is not None:
            nat.NP[NT.NP_RESET] = 1
        self.reset = 1

    def describe(self) -> list[dict]:
        return [dict(e.describe(), step=step_of(e.t0, self.dt)) for e in self.events]


def body_events(events, bw, binding, compiled=None, overrides=None) -> BodyEvents | None:
    """The run's events resolved, or None when there are none."""
    if not events:
        return None
    return BodyEvents(events, bw, binding, compiled, overrides)
