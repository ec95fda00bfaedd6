"""Traces: the outputs of a run, and their NPZ files.

An NPZ trace holds ``time`` (s), one array per neuron output keyed by the
neuron's dotted path (``LH.npg.extensor.H``), and ``__meta__``, a JSON string
(circuit, dt, overrides, versions, ...). Plain ``numpy.load`` reads it (no
pickles). Files are written to a temporary file in the same directory and
renamed into place, so a reader never sees half a trace.
"""
from __future__ import annotations

import json
import os
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .atomic import atomic_path

from ..errors import UserError, missing_file

__all__ = ["Trace", "write_npz", "read_npz", "META_KEY"]

META_KEY = "__meta__"


@dataclass
class Trace:
    time: np.ndarray
    outputs: dict[str, np.ndarray]  # dotted neuron path -> u at each time
    meta: dict = field(default_factory=dict)

    def __getitem__(self, path: str) -> np.ndarray:
        if path == "time":
            return self.time
        return self.outputs[path]

    def __contains__(self, path: str) -> bool:
        return path == "time" or path in self.outputs

    def keys(self):
        return ["time", *self.outputs]

    @property
    def paths(self) -> list[str]:
        return list(self.outputs)

    @property
    def arrays(self) -> dict[str, np.ndarray]:
        """``time`` and every output, as in the NPZ file."""
        return {"time": self.time, **self.outputs}

    def as_dict(self) -> dict[str, np.ndarray]:
        return self.arrays

    def summary(self) -> dict:
        """A JSON-able summary: per neuron min / max / mean / final output."""
        out = {}
        for p, a in self.outputs.items():
            out[p] = {"min": float(np.min(a)), "max": float(np.max(a)), "mean": float(np.mean(a)), "final": float(a[-1])}
        return {"circuit": self.meta.get("circuit"), "steps": int(self.meta.get("n_steps", len(self.time) - 1)),
                "duration": float(self.time[-1] - self.time[0]) if len(self.time) else 0.0,
                "dt": self.meta.get("dt"), "neurons": out}


def write_npz(path: str | os.PathLike, trace: Trace, meta: Mapping | None = None, *, compress: bool = True) -> Path:
    """Write ``trace`` atomically (temp file in the same directory + os.replace).

    ``write_npz(trace, path)`` is accepted too. A mapping of arrays (with
    ``time``) may stand in for a Trace; ``meta`` then gives its metadata (for a
    Trace it is merged over ``trace.meta``).
    """
    if isinstance(path, (Trace, Mapping)) and not isinstance(trace, (Trace, Mapping)):
        path, trace = trace, path
    if not isinstance(trace, Trace):
        d = dict(trace)
        m = d.pop(META_KEY, {})
        trace = Trace(time=np.asarray(d.pop("time")), outputs=d, meta=dict(m) if isinstance(m, Mapping) else {})
    if meta:
        trace = Trace(time=trace.time, outputs=trace.outputs, meta={**trace.meta, **dict(meta)})
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    arrays = {"time": np.asarray(trace.time, dtype=np.float64)}
    for k, v in trace.outputs.items():
        if k in ("time", META_KEY):
            raise ValueError(f"a neuron may not be called {k!r} in a trace")
        arrays[k] = np.asarray(v, dtype=np.float64)
    arrays[META_KEY] = np.array(json.dumps(trace.meta, sort_keys=True, default=str))
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            _savez(f, arrays, compress)
    return path


# Members are deflated by ISA-L's igzip (the ``isal`` package, a dependency) at its level 1:
# writing a 12 s hindlegs trace (258 arrays, 25 MB of samples) takes 77 ms against 227 ms with
# zlib at its fastest (level 1, run-length strategy; one core), 0.34 of the time, into a file 7 %
# smaller (11.7 MB against 12.6; benchmarks/bench_trace_write.py). Without isal (a platform it
# has no wheel for) zlib writes it as before. Any deflate stream is read by numpy.load alike.
ZIP_LEVEL = 1  # isal's level (0-3); zlib's when it deflates (not in the paper)
ZIP_STRATEGY = zlib.Z_RLE  # zlib's strategy when it deflates: float64 samples repeat in runs

try:
    from isal import isal_zlib as _isal
except ImportError:  # pragma: no cover - isal is a dependency; zlib stands in without it
    _isal = None


def _compressor():
    """A raw deflate compressor (zipfile's: no header, 15-bit window)."""
    if _isal is not None:
        return _isal.compressobj(ZIP_LEVEL, _isal.DEFLATED, -15)
    return zlib.compressobj(ZIP_LEVEL, zlib.DEFLATED, -15, 8, ZIP_STRATEGY)


def _savez(f, arrays: dict, compress: bool) -> None:
    """``numpy.savez_compressed`` (or ``savez``) with :func:`_compressor`: the same NPZ
    format, read by ``numpy.load``."""
    import zipfile

    mode = zipfile.ZIP_DEFLATED if compress else zipfile.ZIP_STORED
    with zipfile.ZipFile(f, mode="w", compression=mode, compresslevel=ZIP_LEVEL if compress else None) as zf:
        for key, val in arrays.items():
            with zf.open(key + ".npy", "w", force_zip64=True) as fid:  # numpy forces zip64 (gh-10776)
                if compress and hasattr(fid, "_compressor"):  # else zipfile deflates it itself
                    fid._compressor = _compressor()  # zipfile still counts the bytes and their CRC
                np.lib.format.write_array(fid, np.asanyarray(val), allow_pickle=False)


# A trace's record is held about three times over before it is on disk: the recording
# array, the trace's own columns, the file being compressed (a safety factor, not in the paper).
TRACE_MEMORY_FACTOR = 3


def available_memory() -> int | None:
    """Bytes of memory available now (``NPGDSL_MAX_TRACE_BYTES`` overrides; None if unknown)."""
    env = os.environ.get("NPGDSL_MAX_TRACE_BYTES")
    if env:
        try:
            return int(float(env))
        except ValueError:
            pass
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_trace_fits(rows: int, columns: int, hint: str) -> None:
    """Refuse, before it starts, a run whose trace (rows x columns float64) would not fit in
    memory (E095), instead of simulating until a MemoryError loses everything."""
    need = int(rows) * int(columns) * 8 * TRACE_MEMORY_FACTOR
    have = available_memory()
    if have is not None and need > have:
        raise UserError("E095", f"the trace would need about {_gb(need)} of memory ({_count(rows)} rows x "
                                f"{int(columns):,} columns, held {TRACE_MEMORY_FACTOR} times), more than the "
                                f"{_gb(have)} available", hint)


def _gb(n: int) -> str:
    return f"{n / 1e9:.3g} GB" if n >= 1e8 else f"{n / 1e6:.0f} MB"


def _count(n: int) -> str:
    return f"{int(n):,}" if n < 1e15 else f"{float(n):.3g}"


def file_sha256(path: str | os.PathLike) -> str:
    """The sha256 of a file (a trace's, named in its summary: the two belong together)."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_npz(path: str | os.PathLike) -> Trace:
    path = Path(path)
    if not path.exists():
        raise missing_file(path, "trace")
    with np.load(path, allow_pickle=False) as z:
        meta = json.loads(str(z[META_KEY])) if META_KEY in z.files else {}
        outputs = {k: z[k] for k in z.files if k not in ("time", META_KEY)}
        return Trace(time=z["time"], outputs=outputs, meta=meta)
