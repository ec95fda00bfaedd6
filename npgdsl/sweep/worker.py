"""The functions a worker process runs (imported by name in the worker; keep it light)."""
from __future__ import annotations

from typing import Any

from .target import TargetSpec, runtime_for

_SPEC: TargetSpec | None = None


def init(spec: TargetSpec) -> None:
    """ProcessPoolExecutor initializer: build this process's runtime (kernel, and worlds lazily)."""
    global _SPEC
    _SPEC = spec
    runtime_for(spec)


def run_job(job: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One job (one or more tasks) on the process's runtime."""
    return runtime_for(_SPEC).run_many(job)


def dask_job(spec: TargetSpec, job: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The same on a Dask worker: the runtime is built on the first job and kept by the process."""
    return runtime_for(spec).run_many(job)


def ping(spec: TargetSpec) -> float:
    """Build the runtime (for warm-up); returns its build time."""
    return runtime_for(spec).init_seconds
