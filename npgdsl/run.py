"""Bodyless runs: fictive (signals 0) or scripted from a CSV, one kernel call per run.

    simulate(model, duration, dt, overrides, inputs=None) -> Trace

``inputs`` is a CSV path (a ``time`` column in seconds and one column per
signal name; signals not in the file are 0) or already-read
:class:`ScriptedInputs`. Between rows a signal is interpolated linearly and its
rate is the slope of the current segment ``[t_i, t_i+1)``; before the first row
and from the last row on it holds its value with rate 0. Step k (from
``t = k*dt``) sees the signals at ``t``.
"""
from __future__ import annotations

import csv
import difflib
import math
import time as _time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import __version__
from .cache import Kernel, load_kernel
from .codegen import KernelSource, generate
from .errors import UserError, missing_file, read_text
from .lower import Layout, fill_params, lower
from .model import CheckedModel
from .lang.symbols import Overrides, evaluate_symbols
from .io.trace import Trace, check_trace_fits

__all__ = ["Compiled", "compile_model", "ScriptedInputs", "read_inputs", "signal_table", "simulate"]


@dataclass
class Compiled:
    """A checked model with its layout and loaded kernel."""

    model: CheckedModel
    layout: Layout
    source: KernelSource
    kernel: Kernel
    lower_generate_seconds: float

    def arrays(self, overrides: Mapping[str, float] | Sequence[str] | None = None, dt: float = 0.5e-3):
        """(values, P, X0, I, D) for one run; D is prepared for ``dt``.

        ``overrides``: name -> SI value, or ``--set`` strings (``"NAME=VALUE"``).
        """
        return self.arrays_of(evaluate_symbols(self.model, _overrides(self.model, overrides)), dt)

    def arrays_of(self, values: Mapping[str, float], dt: float = 0.5e-3):
        """(values, P, X0, I, D) from evaluated symbols (:meth:`arrays` without the evaluation;
        a parameter event's exact update evaluates only what changed, ``reevaluate_symbols``)."""
        P, X, I = fill_params(self.layout, values)
        D = np.zeros(self.layout.n_d)
        self.kernel.prepare(P, float(dt), D)
        return values, P, X, I, D


def compile_model(model: CheckedModel, warm: bool = True) -> Compiled:
    t0 = _time.perf_counter()
    layout = lower(model)
    source = generate(layout)
    t1 = _time.perf_counter()
    kernel = load_kernel(source, warm=warm)
    return Compiled(model=model, layout=layout, source=source, kernel=kernel, lower_generate_seconds=t1 - t0)


# --------------------------------------------------------------------------
# Scripted inputs
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class ScriptedInputs:
    time: np.ndarray  # strictly increasing, s
    columns: dict[str, np.ndarray]  # signal name -> values at ``time``
    path: str = ""


def _csv_error(path, line, msg, hint=None) -> UserError:
    where = f"{path}:{line}: " if line else f"{path}: "
    return UserError("E091", where + msg, hint)


def read_inputs(path: str | Path, signals: Sequence[str]) -> ScriptedInputs:
    """Read and check a CSV of scripted signals against the model's signal names."""
    path = Path(path)
    if not path.exists():
        raise missing_file(path, "inputs file")
    text = read_text(path, "E091", "inputs file (CSV)", encoding="utf-8-sig")
    rows = [(i + 1, r) for i, r in enumerate(csv.reader(text.splitlines()))]
    rows = [(n, [c.strip() for c in r]) for n, r in rows if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    if not rows:
        raise _csv_error(path, 0, "the file is empty", "the first line names the columns: time,<signal>,...")
    hline, header = rows[0]
    if "time" not in header:
        close = difflib.get_close_matches("time", header, n=1)
        raise _csv_error(path, hline, "no `time` column in the header",
                         f"did you mean {close[0]!r}? the column must be called `time` (seconds)" if close
                         else "the first line names the columns: time,<signal>,... (time in seconds)")
    seen = set()
    for c in header:
        if c in seen:
            raise _csv_error(path, hline, f"column {c!r} appears twice")
        seen.add(c)
        if c != "time" and c not in signals:
            close = difflib.get_close_matches(c, list(signals), n=3, cutoff=0.6)
            hint = ("did you mean " + " or ".join(repr(x) for x in close) + "?") if close else (
                "the circuit's signals are: " + ", ".join(signals[:12]) + (" ..." if len(signals) > 12 else "")
                if signals else "this circuit reads no signals")
            raise _csv_error(path, hline, f"unknown signal column {c!r}", hint)
    data = []
    for line, r in rows[1:]:
        if len(r) != len(header):
            raise _csv_error(path, line, f"{len(r)} cells, but the header has {len(header)} columns")
        vals = []
        for c, cell in zip(header, r):
            try:
                v = float(cell)
            except ValueError:
                raise _csv_error(path, line, f"column {c!r}: {cell!r} is not a number") from None
            if not math.isfinite(v):
                raise _csv_error(path, line, f"column {c!r}: {cell!r} is not a finite number")
            vals.append(v)
        data.append((line, vals))
    if not data:
        raise _csv_error(path, hline, "no data rows after the header")
    ti = header.index("time")
    prev = None
    for line, vals in data:
        if prev is not None and not vals[ti] > prev:
            raise _csv_error(path, line, f"time {vals[ti]:g} does not increase (previous row: {prev:g})",
                             "rows must be in strictly increasing time")
        prev = vals[ti]
    arr = np.array([v for _, v in data], dtype=np.float64)
    cols = {c: arr[:, j].copy() for j, c in enumerate(header) if c != "time"}
    return ScriptedInputs(time=arr[:, ti].copy(), columns=cols, path=str(path))


def signal_table(signals: Sequence[str], inputs: ScriptedInputs | None, n: int, dt: float) -> np.ndarray:
    """The kernel's ``sigtab``: n rows of (value, rate) per signal, or one row of zeros."""
    ns = len(signals)
    if inputs is None or not inputs.columns:
        return np.zeros((1, 2 * ns))
    tab = np.zeros((n, 2 * ns))
    tk = np.arange(n, dtype=np.float64) * dt
    T = inputs.time
    seg = np.searchsorted(T, tk, side="right") - 1  # t_i <= t < t_i+1
    inside = (seg >= 0) & (seg < len(T) - 1)
    segc = np.clip(seg, 0, max(len(T) - 2, 0))
    for k, name in enumerate(signals):
        col = inputs.columns.get(name)
        if col is None:
            continue
        if len(T) == 1:
            tab[:, 2 * k] = col[0]
            continue
        slope = (col[segc + 1] - col[segc]) / (T[segc + 1] - T[segc])
        value = col[segc] + slope * (tk - T[segc])
        tab[:, 2 * k] = np.where(inside, value, np.where(seg < 0, col[0], col[-1]))
        tab[:, 2 * k + 1] = np.where(inside, slope, 0.0)
    return tab


# --------------------------------------------------------------------------
# simulate
# --------------------------------------------------------------------------


def _steps(duration: float, dt: float) -> int:
    if not (dt > 0 and math.isfinite(dt)):
        raise UserError("E095", f"--dt must be a positive time, got {dt!r}")
    if not (duration > 0 and math.isfinite(duration)):
        raise UserError("E095", f"--duration must be a positive time, got {duration!r}")
    n = int(round(duration / dt))
    return n


DEFAULT_DT = 0.5e-3


def _overrides(model: CheckedModel, overrides) -> Mapping[str, float]:
    """Overrides as name -> SI value; a sequence of ``NAME=VALUE`` strings is parsed (--set)."""
    if overrides is None:
        return {}
    if isinstance(overrides, Mapping):
        return overrides
    if isinstance(overrides, str):
        overrides = [overrides]
    return Overrides.parse(model, list(overrides))


def simulate(model: CheckedModel | Compiled, duration: float, dt: float | None = DEFAULT_DT,
             overrides: Mapping[str, float] | Sequence[str] | None = None,
             inputs: str | Path | ScriptedInputs | None = None, record_every: int | None = None,
             events=(), record: Sequence[str] | None = None, record_inputs: bool = False) -> Trace:
    """Run the model without a body for ``duration`` seconds; returns the trace of every output.

    ``overrides``: name -> SI value, or ``--set`` strings (``"NAME=VALUE"``).
    ``dt`` None means the default step, 0.5 ms. ``events``: parameter steps and ramps and
    signal cuts (:mod:`npgdsl.events`); the kernel runs in segments that end at their steps.
    ``record``: globs of neuron outputs and states (``Layout.record_index``; default every
    output); ``record_inputs``: the scripted signals too (keys: the signal names).
    """
    comp = model if isinstance(model, Compiled) else compile_model(model)
    layout = comp.layout
    dt = DEFAULT_DT if dt is None else float(dt)
    overrides = _overrides(comp.model, overrides)
    n = _steps(duration, dt)
    if isinstance(inputs, (str, Path)):
        inputs = read_inputs(inputs, layout.signals)
    values, P, X, I, D = comp.arrays(overrides, dt)
    sigtab = signal_table(layout.signals, inputs, n, dt)
    warnings = []
    if inputs is not None and len(inputs.time) and inputs.time[-1] < n * dt:
        warnings.append(f"--inputs {getattr(inputs, 'path', '') or 'CSV'} ends at t = {inputs.time[-1]:g} s, before "
                        f"the run's {n * dt:g} s: its last row is held from there on")
    k = comp.kernel
    k.init_outputs(X, P, I, D, np.ascontiguousarray(sigtab[0]))
    if record_every is None:  # the circuit's `record every T`, else every step
        record_every = record_every_of(comp.model.record_dt, dt) if comp.model.record_dt else 1
    record_inputs = record_inputs or comp.model.record_inputs
    every = max(1, int(record_every))
    check_trace_fits(n // every + 1, layout.n_neurons, "shorten --duration, or record less often")
    rec = np.empty((n // every + 1, layout.n_neurons))
    rec[0] = X[: layout.n_neurons]
    t0 = _time.perf_counter()
    chosen = _chosen(layout, record or comp.model.record)
    states = {key: i for key, i in chosen.items() if i >= layout.n_neurons}
    if states and events:
        raise UserError("E090", "--record of states goes with runs without events", "record outputs only, or drop --event")
    srec = np.empty((n // every + 1, len(states)))
    srec[0] = X[list(states.values())] if states else 0.0
    if events:
        rows, sigtab, applied = _run_with_events(comp, events, overrides, n, dt, every, X, P, I, D, sigtab, rec)
    elif states:  # the kernel records outputs: states are read between calls of `every` steps
        rows, sidx = 0, np.array(list(states.values()), dtype=np.int64)
        for r in range(n // every):
            tab = sigtab if sigtab.shape[0] == 1 else sigtab[r * every:(r + 1) * every]
            rows += k.run(every, X, P, I, D, tab, every, rec[r + 1:r + 2])
            srec[r + 1] = X[sidx]
        if n % every:  # the last steps, after the last recorded row
            tab = sigtab if sigtab.shape[0] == 1 else sigtab[n - n % every:n]
            k.run(n % every, X, P, I, D, tab, every, rec[:0])
    else:
        rows = k.run(n, X, P, I, D, sigtab, every, rec[1:])
    wall = _time.perf_counter() - t0
    status, message, rows = _first_non_finite(rec, rows, layout.neurons, every * dt)
    times = np.arange(rows + 1, dtype=np.float64) * (every * dt)
    outputs = {p: rec[: rows + 1, i].copy() for p, i in chosen.items() if i < layout.n_neurons}
    outputs.update({key: srec[: rows + 1, j].copy() for j, key in enumerate(states)})
    if record_inputs and inputs is not None:
        steps = np.minimum(np.arange(rows + 1) * every, sigtab.shape[0] - 1) if sigtab.shape[0] > 1 else None
        for j, name in enumerate(layout.signals):
            if name in inputs.columns:
                outputs[name] = (sigtab[steps, 2 * j] if steps is not None else np.full(rows + 1, sigtab[0, 2 * j]))
    meta = {
        "circuit": layout.model_name, "dt": dt, "duration": n * dt, "n_steps": n, "record_every": every,
        "kernel": comp.kernel.name, "overrides": {k_: float(v) for k_, v in (overrides or {}).items()},
        "inputs": getattr(inputs, "path", None) if inputs is not None else None,
        "npgdsl": __version__, "run_seconds": wall,
        "sources": [{"path": p, "sha256": h} for p, h in layout.sources],
        "status": status,
    }
    if message:
        meta["message"] = message
    if warnings:
        meta["warnings"] = warnings
    if events:
        meta["events"] = applied
    return Trace(time=times, outputs=outputs, meta=meta)


def record_every_of(record_dt: float, dt: float) -> int:
    """Steps between recorded rows for an interval ``record_dt`` (a positive multiple of ``dt``, E095)."""
    k = round(record_dt / dt)
    if k < 1 or abs(k * dt - record_dt) > 1e-9 * max(record_dt, dt):
        raise UserError("E095", f"a recording interval of {record_dt:g} s is not a positive multiple of the step "
                                f"{dt:g} s", f"e.g. {max(1, k) * dt:g} s")
    return k


def _chosen(layout, record: Sequence[str] | None) -> dict[str, int]:
    """Trace key -> index into X of what a run records (every output when ``record`` is None)."""
    if not record:
        return {p: j for j, p in enumerate(layout.neurons)}
    try:
        return layout.record_index(record)
    except KeyError as e:
        from .diagnostics import did_you_mean

        raise UserError("E090", f"--record {e.args[0]}: no neuron output or state matches it",
                        did_you_mean(e.args[0], layout.neurons) or "`npgc sim ... --list-params` names the neurons") from None


def _first_non_finite(rec: np.ndarray, rows: int, names, row_dt: float) -> tuple[str, str | None, int]:
    """("ok", None, rows), or ("diverged", what, the rows up to and including the first
    with a non-finite output): a run never reports NaN or inf as success."""
    bad = ~np.isfinite(rec[: rows + 1]).all(axis=1)
    if not bad.any():
        return "ok", None, rows
    r = int(np.argmax(bad))
    j = int(np.argmax(~np.isfinite(rec[r])))
    return ("diverged", f"the output of {names[j]} is {float(rec[r, j])!r} at t = {r * row_dt:.6g} s "
            f"(the trace stops there)", r)


def _run_with_events(comp: Compiled, events, overrides, n: int, dt: float, every: int, X, P, I, D, sigtab, rec):
    """The kernel's ``run`` in segments that end at the events' steps (npgdsl.events): at each,
    the new P, I, D of the parameter updates, or a cut signal's columns of ``sigtab`` zeroed
    from there on. Records every step, then keeps every ``every``-th row."""
    from .events import ParamEvents, refuse_body_events, step_of

    refuse_body_events(events)
    pe = ParamEvents(events, comp, overrides, dt, comp.layout.signals)
    sigtab = np.array(sigtab, copy=True)
    for k, name in pe.cuts:
        if sigtab.shape[0] > 1 and k < sigtab.shape[0]:
            j = comp.layout.signals.index(name)
            sigtab[k:, 2 * j:2 * j + 2] = 0.0
    bounds = sorted({k for k, _ in pe.updates if 0 < k < n} | {k for k, _ in pe.cuts if 0 < k < n} | {n})
    pending = dict(pe.updates)
    full = np.empty((n + 1, rec.shape[1]))
    full[0] = rec[0]
    if 0 in pending:
        P[:], I[:], D[:] = pe.arrays_at(pending.pop(0))
        # u(0) was computed with the old values; the first step uses the new ones
    i = 0
    for b in bounds:
        if b > i:
            tab = sigtab if sigtab.shape[0] == 1 else sigtab[i:b]
            comp.kernel.run(b - i, X, P, I, D, tab, 1, full[i + 1:b + 1])
            i = b
        if b in pending:
            P[:], I[:], D[:] = pe.arrays_at(pending.pop(b))
    sel = full[every::every] if every > 1 else full[1:]
    rows = min(len(sel), rec.shape[0] - 1)
    rec[1:rows + 1] = sel[:rows]
    applied = [dict(e.describe(), step=step_of(e.t0, dt)) for e in events]
    return rows, sigtab, applied
