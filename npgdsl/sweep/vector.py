"""Many variants of a bodyless circuit in one compiled call: the circuit instanced B times.

A sweep over neural parameters changes only the numbers a kernel reads, never
its structure. :func:`replicate` builds one checked model holding B copies of
a bodyless circuit (every neuron path, symbol and synapse prefixed ``v<b>.``;
the kinds are shared), so the code generator lays the copies out as longer
blocks of the same kinds and one call of the kernel's ``run`` advances all B
variants at once. Variant b's parameter ``name`` is the symbol ``v<b>.name``
of the replicated model; copies are independent (no synapse between them), so
each computes exactly what a single run of the circuit computes.

The replicated kernel is compiled once per (circuit, B) and then comes from
the kernel cache. A batch smaller than B is padded with default variants.
"""
from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["replicate", "Batch", "batch_for", "run_batch", "DEFAULT_BATCH", "SEGMENT"]

DEFAULT_BATCH = 32
SEGMENT = 2000  # steps per run() call (bounds the record buffer)


def _prefix_sexpr(e: Any, pre: str) -> Any:
    if isinstance(e, dict):
        if e.get("op") == "ref" and e.get("role") == "symbol":
            return {**e, "name": pre + e["name"]}
        return {k: _prefix_sexpr(v, pre) for k, v in e.items()}
    if isinstance(e, (list, tuple)):
        return [_prefix_sexpr(v, pre) for v in e]
    return e


def replicate(model, B: int):
    """A CheckedModel with ``B`` independent copies of the bodyless ``model``."""
    from ..model import CheckedModel

    if model.signals or model.actuators or model.legs:
        raise ValueError("only bodyless circuits without signals can be replicated")
    d = model.model_dump()
    neurons, synapses, symbols = [], [], []
    for b in range(B):
        pre = f"v{b}."
        for n in d["neurons"]:
            neurons.append({**n, "path": pre + n["path"], "params": {k: pre + v for k, v in n["params"].items()},
                            "inits": {k: pre + v for k, v in n["inits"].items()}})
        for s in d["synapses"]:
            synapses.append({**s, "pre": pre + s["pre"], "post": pre + s["post"], "weight": pre + s["weight"]})
        for s in d["symbols"]:
            symbols.append({**s, "name": pre + s["name"], "default": _prefix_sexpr(s["default"], pre)})
    d.update(name=f"{model.name}_x{B}", neurons=neurons, synapses=synapses, symbols=symbols)
    return CheckedModel.model_validate(d)


class Batch:
    """The compiled B-fold model of a circuit."""

    def __init__(self, model, B: int):
        from ..run import compile_model

        self.B = int(B)
        self.base = model
        self.comp = compile_model(replicate(model, self.B))

    def run(self, overrides: Sequence[Mapping[str, float]], duration: float, dt: float,
            record: Sequence[str]) -> tuple[np.ndarray, float]:
        """Outputs H[b, r, k] of neurons ``record`` of variant b after k steps (k = 0..n), and the
        seconds spent in the kernel. ``len(overrides) <= B``."""
        from ..run import _steps, signal_table

        if len(overrides) > self.B:
            raise ValueError(f"{len(overrides)} variants for a batch of {self.B}")
        n = _steps(duration, dt)
        lay = self.comp.layout
        ov = {f"v{b}.{k}": float(v) for b, o in enumerate(overrides) for k, v in o.items()}
        values, P, X, I, D = self.comp.arrays(ov, dt)
        sigtab = np.ascontiguousarray(signal_table(lay.signals, None, n, dt))
        kern = self.comp.kernel
        kern.init_outputs(X, P, I, D, np.ascontiguousarray(sigtab[0]))
        nb = len(overrides)
        idx = np.array([[lay.output_index(f"v{b}.{p}") for p in record] for b in range(nb)], dtype=np.int64)
        H = np.empty((nb, len(record), n + 1))
        H[:, :, 0] = X[idx]
        rec = np.empty((min(SEGMENT, max(n, 1)), lay.n_neurons))
        done = 0
        t_kernel = 0.0
        while done < n:
            m = min(SEGMENT, n - done)
            t0 = time.perf_counter()
            rows = kern.run(m, X, P, I, D, sigtab, 1, rec)
            t_kernel += time.perf_counter() - t0
            if rows != m:
                raise RuntimeError(f"kernel wrote {rows} rows for {m} steps")
            H[:, :, done + 1:done + 1 + m] = np.transpose(rec[:m][:, idx], (1, 2, 0))
            done += m
        return H, t_kernel


_BATCHES: dict[tuple, Batch] = {}


def batch_for(comp, B: int = DEFAULT_BATCH) -> Batch:
    key = (comp.kernel.name, int(B))
    b = _BATCHES.get(key)
    if b is None:
        b = _BATCHES[key] = Batch(comp.model, B)
    return b


def run_batch(rt, tasks: Sequence[Mapping[str, Any]], B: int = DEFAULT_BATCH) -> list[dict[str, Any]]:
    """The results of bodyless ``tasks`` (as :meth:`Runtime.run` gives them), in batches of B
    variants with the same (dt, duration)."""
    from .summary import fictive_summary

    batch = batch_for(rt.comp, B)
    out: dict[str, dict] = {}
    groups: dict[tuple, list] = {}
    for t in tasks:
        groups.setdefault((float(t.get("dt") or 0.5e-3), float(t["duration"])), []).append(t)
    for (dt, dur), ts in groups.items():
        for i in range(0, len(ts), batch.B):
            chunk = ts[i:i + batch.B]
            t0 = time.perf_counter()
            H, sim_s = batch.run([dict(t.get("circuit") or {}) for t in chunk], dur, dt, [f"{rt.spec.npg}.extensor.H"])
            per = (time.perf_counter() - t0) / len(chunk)
            for b, t in enumerate(chunk):
                t1 = time.perf_counter()
                s = fictive_summary(H[b, 0], dt, rt.spec.settle)
                r = {"run_id": t["run_id"], "status": "ok", "error": None, "metrics": s.model_dump(),
                     "sim_seconds": sim_s / len(chunk), "pid": os.getpid(), "host": rt.host,
                     "init_seconds": rt.init_seconds}
                if not s.finite:
                    r["status"], r["error"] = "diverged", f"{rt.spec.npg}.extensor.H is not finite"
                r["wall_time"] = per + (time.perf_counter() - t1)
                out[t["run_id"]] = r
    return [out[t["run_id"]] for t in tasks]
