"""Golden traces: compare a run against a stored one, with tolerances, and
report the first divergence (signal, time, value against expected).

Used by the golden tests of the bodyless runs (tests/test_golden_traces.py)
and of the walking experiments. Cross-CPU robustness: traces are compared
with an absolute + relative tolerance over a window where they are stable,
and a time shift of a few steps in a threshold crossing is absorbed by
``shift_steps`` (each sample may match the expected trace within that many
samples on either side), so a last-bit difference in ``exp`` on another CPU
that moves a phase transition by one step does not fail the test, while a
real change in the dynamics does.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Mapping

import numpy as np


@dataclass(frozen=True)
class Divergence:
    key: str
    time: float
    actual: float
    expected: float
    tolerance: float

    def __str__(self) -> str:
        return (f"first divergence: {self.key} at t = {self.time:.6g} s: {self.actual:.9g} "
                f"against expected {self.expected:.9g} (|diff| {abs(self.actual - self.expected):.3g} "
                f"> tolerance {self.tolerance:.3g})")


@dataclass(frozen=True)
class GoldenReport:
    ok: bool
    compared: tuple[str, ...]
    missing: tuple[str, ...] = ()
    extra: tuple[str, ...] = ()
    first: Divergence | None = None
    n_bad_keys: int = 0
    notes: tuple[str, ...] = field(default_factory=tuple)

    def __str__(self) -> str:
        if self.ok:
            return f"golden trace matches ({len(self.compared)} signals)"
        lines = []
        if self.missing:
            lines.append(f"missing from the run: {', '.join(self.missing[:10])}" +
                         (f" (+{len(self.missing) - 10} more)" if len(self.missing) > 10 else ""))
        if self.first is not None:
            lines.append(str(self.first))
            lines.append(f"{self.n_bad_keys} of {len(self.compared)} signals diverge")
        lines.extend(self.notes)
        return "\n".join(lines)


def _shift_band(x: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Running min and max of x over a window of +-k samples."""
    if k <= 0:
        return x, x
    n = len(x)
    lo = x.copy()
    hi = x.copy()
    for s in range(1, k + 1):
        lo[s:] = np.minimum(lo[s:], x[:-s]) if s < n else lo[s:]
        lo[:-s] = np.minimum(lo[:-s], x[s:]) if s < n else lo[:-s]
        hi[s:] = np.maximum(hi[s:], x[:-s]) if s < n else hi[s:]
        hi[:-s] = np.maximum(hi[:-s], x[s:]) if s < n else hi[:-s]
    return lo, hi


def compare(actual: Mapping[str, np.ndarray], expected: Mapping[str, np.ndarray], *,
            rtol: float = 1e-6, atol: float = 1e-9, keys: Iterable[str] | None = None,
            window: tuple[float, float] | None = None, shift_steps: int = 0,
            time_key: str = "time") -> GoldenReport:
    """Compare two traces (mappings of key -> array, with a shared ``time``)."""
    t_exp = np.asarray(expected[time_key], dtype=float)
    t_act = np.asarray(actual[time_key], dtype=float)
    notes = []
    if len(t_act) != len(t_exp) or not np.allclose(t_act, t_exp, rtol=0, atol=1e-12):
        n = min(len(t_act), len(t_exp))
        if n == 0 or not np.allclose(t_act[:n], t_exp[:n], rtol=0, atol=1e-12):
            return GoldenReport(False, (), notes=("the time axes differ (different dt, duration or recording)",))
        notes.append(f"the run has {len(t_act)} samples, the golden trace {len(t_exp)}: compared the first {n}")
        t_exp = t_exp[:n]
    n = len(t_exp)
    mask = np.ones(n, dtype=bool)
    if window is not None:
        mask = (t_exp >= window[0]) & (t_exp <= window[1])
    want = [k for k in (keys if keys is not None else expected.keys()) if k != time_key]
    missing = tuple(k for k in want if k not in actual)
    extra = tuple(k for k in actual.keys() if k != time_key and k not in expected)
    first: Divergence | None = None
    bad = 0
    compared = []
    for k in want:
        if k not in actual:
            continue
        e = np.asarray(expected[k], dtype=float)[:n]
        a = np.asarray(actual[k], dtype=float)[:n]
        compared.append(k)
        tol = atol + rtol * np.abs(e)
        lo, hi = _shift_band(e, shift_steps)
        err = np.maximum(lo - tol - a, a - (hi + tol))
        nan_mismatch = np.isnan(a) != np.isnan(e)
        badmask = ((err > 0) | nan_mismatch) & mask
        badmask &= ~(np.isnan(a) & np.isnan(e))
        if badmask.any():
            bad += 1
            i = int(np.argmax(badmask))
            d = Divergence(k, float(t_exp[i]), float(a[i]), float(e[i]), float(tol[i]))
            if first is None or d.time < first.time or (d.time == first.time and k < first.key):
                first = d
    ok = first is None and not missing
    return GoldenReport(ok, tuple(compared), missing, extra, first, bad, tuple(notes))
