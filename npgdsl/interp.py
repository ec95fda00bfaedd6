"""An independent plain-Python interpreter of a CheckedModel: the kernel's oracle.

It walks the kinds' Expr trees with Python floats, one neuron at a time, and
follows the step semantics of docs/internals.md literally. It shares nothing
with lowering or code generation: no layout, no offsets, no generated text,
only the checked model (and the symbol values of :mod:`npgdsl.lang.symbols`).

Floating-point behaviour is IEEE like the kernel's (Numba with
``error_model="numpy"``): x/0 is ±inf or nan, exp overflows to inf, log and
sqrt of a negative number are nan, where Python would raise (the ``ieee`` forms
of :mod:`npgdsl.lang.builtins`).
"""
from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from .lang.builtins import BUILTINS, ieee_div as _div
from .lang.expr import evaluate as _evaluate
from .model import CheckedModel, Expr, KindDef

__all__ = ["Interpreter", "interpret"]

_exp = BUILTINS["exp"].ieee


def evaluate(e: Expr, env: Mapping) -> float:
    """Evaluate an expression tree (IEEE, as the kernel); ``env[(role, name)]`` gives each Ref's value."""
    return _evaluate(e, lambda r: env[(r.role, r.name)], "ieee")


class _Unit:
    """One neuron: its kind, parameter values, states, channels and signal bindings."""

    __slots__ = ("path", "kind", "params", "states", "channels", "signals", "E", "F", "u")

    def __init__(self, path: str, kind: KindDef, params: dict, states: dict, signals: dict):
        self.path = path
        self.kind = kind
        self.params = params
        self.states = states
        self.channels = {i.name: 0.0 for i in kind.inputs}
        self.signals = signals  # slot -> model signal name
        self.E: dict[str, float] = {}
        self.F: dict[str, float] = {}
        self.u = 0.0

    def env(self, sig: Mapping[str, tuple[float, float]], channels_zero: bool = False) -> dict:
        env = {}
        for k, v in self.params.items():
            env[("param", k)] = v
        for k, v in self.states.items():
            env[("state", k)] = v
        for k, v in self.channels.items():
            env[("input", k)] = 0.0 if channels_zero else v
        for slot, name in self.signals.items():
            value, rate = sig.get(name, (0.0, 0.0))
            env[("signal", slot)] = value
            env[("signal_rate", slot)] = rate
        return env


class Interpreter:
    """Steps a checked model in plain Python. ``values``: evaluated symbols (SI)."""

    def __init__(self, model: CheckedModel, values: Mapping[str, float], dt: float):
        self.model = model
        self.dt = float(dt)
        self.units: list[_Unit] = []
        self.by_path: dict[str, _Unit] = {}
        for n in model.neurons:
            kd = model.kinds[n.kind]
            slots = {sg.name for sg in kd.signals}  # a signal slot is not a number
            params = {p.name: float(values[n.params[p.name]]) for p in kd.params if p.name not in slots}
            states = {s.name: float(values[n.inits[s.name]]) for s in kd.states}
            unit = _Unit(n.path, kd, params, states, {b.slot: b.signal for b in n.signals})
            self.units.append(unit)
            self.by_path[n.path] = unit
        self.synapses = []
        for s in model.synapses:
            w = float(values[s.weight])
            channel = s.channel(w)
            if channel is None:
                raise ValueError(f"synapse {s.pre} -> {s.post}: weight {w} not accepted")
            post = self.by_path[s.post]
            mode = {i.name: i.mode for i in post.kind.inputs}[channel]
            self.synapses.append((self.by_path[s.pre], post, channel, w, mode == "inhibitory"))
        # E = exp(b*dt), once per run, for the ODEs whose b is parametric
        for unit in self.units:
            env = {("param", k): v for k, v in unit.params.items()}
            for ode in unit.kind.odes:
                if ode.affine is not None and ode.affine.b_is_parametric:
                    b = evaluate(ode.affine.b, env)
                    E = _exp(b * self.dt)
                    unit.E[ode.state] = E
                    unit.F[ode.state] = self.dt if b == 0.0 else _div(E - 1.0, b)

    def init_outputs(self, sig: Mapping[str, tuple[float, float]]) -> None:
        """u(0): outputs of the initial states with all channels 0 and the signals at time 0."""
        for unit in self.units:
            unit.u = evaluate(unit.kind.output, unit.env(sig, channels_zero=True))

    def outputs(self) -> dict[str, float]:
        return {u.path: u.u for u in self.units}

    def step(self, sig: Mapping[str, tuple[float, float]]) -> None:
        dt = self.dt
        # 1. channels from the outputs at time t
        for unit in self.units:
            for k in unit.channels:
                unit.channels[k] = 0.0
        for pre, post, channel, w, inhibitory in self.synapses:
            if inhibitory:
                post.channels[channel] += pre.u * abs(w)
            else:
                post.channels[channel] += pre.u * w
        for unit in self.units:
            kd = unit.kind
            env = unit.env(sig)  # 2. signals at time t
            # 3. ODEs, every right-hand side on the states at time t
            new = {}
            if self.model.integrator == "rk4" and kd.odes:
                new = _rk4(kd, unit.states, env, dt)
            for ode in (kd.odes if self.model.integrator != "rk4" else ()):
                x = unit.states[ode.state]
                aff = ode.affine
                if aff is None:
                    new[ode.state] = x + dt * evaluate(ode.rhs, env)
                elif aff.b_is_parametric:
                    a = evaluate(aff.a, env)
                    new[ode.state] = x * unit.E[ode.state] + a * unit.F[ode.state]
                else:
                    a = evaluate(aff.a, env)
                    b = evaluate(aff.b, env)
                    if b == 0.0:
                        new[ode.state] = x + a * dt
                    else:
                        E = _exp(b * dt)
                        new[ode.state] = x * E + _div(a * (E - 1.0), b)
            for k, v in new.items():
                unit.states[k] = v
                env[("state", k)] = v
            # 4. clamps in declaration order
            for c in kd.clamps:
                bound = evaluate(c.bound, env)
                x = unit.states[c.state]
                x = min(x, bound) if c.op == "<=" else max(x, bound)
                unit.states[c.state] = x
                env[("state", c.state)] = x
            # 5. resets in declaration order, assignments in order
            for r in kd.resets:
                if evaluate(r.cond, env):
                    for s, e in r.assigns:
                        v = evaluate(e, env)
                        unit.states[s] = v
                        env[("state", s)] = v
            # 6. the output from the new states and this step's channels and signals
            unit.u = evaluate(kd.output, env)


def _rk4(kd: KindDef, states: Mapping[str, float], env: dict, dt: float) -> dict[str, float]:
    """Classical fourth-order Runge-Kutta of one neuron's ODEs, inputs and signals held."""
    def f(xs: Mapping[str, float]) -> dict[str, float]:
        e = dict(env)
        e.update({("state", k): v for k, v in xs.items()})
        return {o.state: evaluate(o.rhs, e) for o in kd.odes}

    x0 = {o.state: states[o.state] for o in kd.odes}
    full = dict(states)
    k1 = f({**full, **x0})
    k2 = f({**full, **{s: x0[s] + 0.5 * dt * k1[s] for s in x0}})
    k3 = f({**full, **{s: x0[s] + 0.5 * dt * k2[s] for s in x0}})
    k4 = f({**full, **{s: x0[s] + 1.0 * dt * k3[s] for s in x0}})
    return {s: x0[s] + dt / 6.0 * (k1[s] + 2.0 * k2[s] + 2.0 * k3[s] + k4[s]) for s in x0}


SignalSource = Callable[[int], Mapping[str, tuple[float, float]]]


def interpret(model: CheckedModel, values: Mapping[str, float], dt: float, n_steps: int,
              signals: SignalSource | np.ndarray | None = None) -> dict[str, np.ndarray]:
    """Run ``n_steps``; returns path -> outputs u at steps 0..n_steps (n_steps + 1 values).

    ``signals``: a function of the step index giving ``{signal name: (value, rate)}``,
    or an array of rows like the kernel's ``sigtab`` (value, rate per signal in
    ``model.signals`` order; one row per step, or one row for all steps).
    """
    names = [s.name for s in model.signals]
    if signals is None:
        def signals(k):
            return {}
    elif isinstance(signals, np.ndarray):
        tab = signals

        def signals(k, tab=tab):
            row = tab[0] if tab.shape[0] == 1 else tab[k]
            return {nm: (float(row[2 * j]), float(row[2 * j + 1])) for j, nm in enumerate(names)}
    it = Interpreter(model, values, dt)
    out = {u.path: np.empty(n_steps + 1) for u in it.units}
    it.init_outputs(signals(0))
    for u in it.units:
        out[u.path][0] = u.u
    for k in range(n_steps):
        it.step(signals(k))
        for u in it.units:
            out[u.path][k + 1] = u.u
    return out
