"""The functions a worker process runs (imported by name in the worker; keep it light)."""
from __future__ import annotations

import os

from typing import Any

from .target import TargetSpec, runtime_for

_SPEC: TargetSpec | None = None


def init(spec: TargetSpec) -> None:
    """ProcessPoolExecutor initializer: build this process's runtime (kernel, and worlds lazily)."""
    global _SPEC
    die_with_parent()
    _SPEC = spec
    runtime_for(spec)


def die_with_parent() -> None:
    """Have the kernel kill this worker when the process that started it dies (Linux
    ``prctl(PR_SET_PDEATHSIG, SIGKILL)``): a ``kill -9`` of ``npgc sweep`` leaves no worker
    running on. Elsewhere the pool's own pipes end the workers when they next read them."""
    import ctypes
    import ctypes.util
    import signal
    import sys

    if not sys.platform.startswith("linux"):
        return
    parent = os.getppid()
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # pragma: no cover - no libc prctl
        return
    if os.getppid() != parent or parent == 1:  # the parent died before the signal was armed
        os._exit(1)


def run_job(job: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One job (one or more tasks) on the process's runtime."""
    return runtime_for(_SPEC).run_many(job)


def dask_job(spec: TargetSpec, job: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The same on a Dask worker: the runtime is built on the first job and kept by the process."""
    return runtime_for(spec).run_many(job)


def ping(spec: TargetSpec) -> float:
    """Build the runtime (for warm-up); returns its build time."""
    return runtime_for(spec).init_seconds
