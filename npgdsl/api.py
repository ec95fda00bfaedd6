"""The Python API: check and compile a circuit once, run it many times (docs/api.md).

A thin facade over the pipeline's own functions, nothing of its own:

* :func:`check` -- :func:`npgdsl.frontend.check_files`, raising :class:`CircuitError`
  (every diagnostic, rendered as ``npgc check`` prints them) instead of returning them;
* :func:`compile` -- :func:`check`, then :func:`npgdsl.run.compile_model` (lower, generate,
  load the kernel from the cache);
* :meth:`Circuit.run` -- :func:`npgdsl.run.simulate`, a run without a body;
* :meth:`Circuit.run_body` -- :func:`npgdsl.body.sim.run_circuit`, a run in a body scenario,
  with the scenario's own circuit overrides (its ``set_files``) applied as ``npgc sim`` does.

``set`` everywhere takes a mapping name -> SI value or ``--set`` strings
(``"npg.extensor.T1.tau=150ms"``), checked against the circuit's symbols.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from .errors import UserError
from .model import CheckedModel
from .run import DEFAULT_DT, Compiled, ScriptedInputs, _overrides, compile_model, simulate
from .lang.symbols import evaluate_symbols
from .io.trace import Trace

__all__ = ["CircuitError", "Circuit", "check", "compile"]

SetArg = Mapping[str, float] | Sequence[str] | str | None


class CircuitError(UserError):
    """A circuit file with errors. ``diagnostics`` holds them all; ``str()`` renders them
    (``file:line:col``, the source line, a caret and the suggestion)."""

    def __init__(self, diagnostics, sources: Mapping[str, str] | None = None):
        from .diagnostics import render

        self.diagnostics = tuple(diagnostics)
        text = "\n".join(render(d, sources) for d in self.diagnostics)
        super().__init__(self.diagnostics[0].code if self.diagnostics else "E052", text)

    def __str__(self) -> str:
        return self.message

    def __reduce__(self):
        return (type(self), (self.diagnostics,))


def check(path: str | Path, circuit: str | None = None) -> CheckedModel:
    """The checked model of the circuit file ``path`` (with its imports): its one circuit,
    or the one named ``circuit``. Raises :class:`CircuitError` on any error."""
    from .frontend import check_files

    res = check_files([str(path)], circuit=circuit, require_circuit=True)
    if not res.ok:
        raise CircuitError([d for d in res.diagnostics if d.severity == "error"], res.sources)
    if len(res.models) != 1:
        names = ", ".join(m.name for m in res.models)
        raise UserError("E052", f"{path} defines {len(res.models)} circuits ({names})",
                        "choose one with circuit=NAME")
    return res.models[0]


def compile(source: str | Path | CheckedModel, circuit: str | None = None) -> "Circuit":  # noqa: A001
    """Check (unless ``source`` is already a checked model) and compile a circuit."""
    model = source if isinstance(source, CheckedModel) else check(source, circuit)
    return Circuit(compile_model(model))


@dataclass
class Circuit:
    """A compiled circuit: its checked model, memory layout and loaded kernel. Every run
    reuses the kernel; only the parameter arrays are filled again."""

    compiled: Compiled

    @property
    def model(self) -> CheckedModel:
        return self.compiled.model

    @property
    def name(self) -> str:
        return self.model.name

    @property
    def neurons(self) -> list[str]:
        """The neuron paths (the outputs a run records)."""
        return list(self.compiled.layout.neurons)

    @property
    def signals(self) -> list[str]:
        """The body signals the circuit reads (the columns of an ``inputs`` CSV)."""
        return list(self.compiled.layout.signals)

    def params(self, set: SetArg = None) -> dict[str, float]:  # noqa: A002
        """Every symbol's SI value, with ``set`` applied (defaults that refer to an
        overridden symbol follow it)."""
        return evaluate_symbols(self.model, _overrides(self.model, set))

    def run(self, duration: float, dt: float = DEFAULT_DT, set: SetArg = None,  # noqa: A002
            inputs: str | Path | ScriptedInputs | None = None, record_every: int = 1) -> Trace:
        """A run without a body for ``duration`` s (signals 0, or scripted by ``inputs``)."""
        return simulate(self.compiled, duration, dt, set, inputs=inputs, record_every=record_every)

    def run_body(self, scenario="hindlegs", duration: float | None = None, set: SetArg = None,  # noqa: A002
                 scenario_set: Mapping[str, str] | Sequence[str] | None = None, neurons=None):
        """A closed-loop run in a body scenario (a name or a scenario file, or a loaded
        :class:`~npgdsl.body.scenario.Scenario`); returns :class:`~npgdsl.body.sim.SimResult`.

        ``set`` overrides circuit symbols (after the scenario's own ``set_files``);
        ``scenario_set`` the scenario's and body's parameters (``"support_damping=2 N*s/m"``);
        ``neurons``: the neuron paths (prefixes) recorded, None for all.
        """
        from .body.scenario import load_scenario
        from .body.sim import run_circuit

        sc = load_scenario(scenario) if isinstance(scenario, (str, Path)) else scenario
        overrides = {**sc.circuit_overrides(self.model), **_overrides(self.model, set)}
        res, _ = run_circuit(self.model, sc, sets=scenario_set, overrides=overrides, compiled=self.compiled,
                             duration=duration, neurons=neurons)
        return res
