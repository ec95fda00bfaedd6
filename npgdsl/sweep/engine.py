"""Where runs execute: local worker processes, or a Dask distributed cluster.

Both engines take *jobs* (lists of tasks: plain dicts of parameters, never
worlds) and yield each job's results as it finishes, in completion order; the
caller puts them in order. A failed run is a result with its error, and a
worker process that dies does not stop the sweep:

* :class:`LocalEngine` -- a ``ProcessPoolExecutor``. Where ``fork`` exists (Linux)
  and the parent runs no other thread, its workers are forked from the parent
  right when the engine is made, before any other thread of the parent starts (ProcessPoolExecutor launches every
  fork worker before its own manager thread), so each inherits the runtime the
  parent built in ``warm_up`` (kernel loaded, Numba initialised, a DART world):
  a worker is ready in milliseconds instead of about a second of imports and
  loading. Elsewhere, and for a pool rebuilt after a crash, ``forkserver`` (else
  ``spawn``) with ``npgdsl.sweep.worker`` preloaded; the initializer then builds
  the runtime once. When a worker dies (a hard crash of the physics engine), the
  pool is rebuilt and the unfinished jobs are retried one task at a time; a task
  that was in flight in two crashes is recorded as ``crashed``.
* :class:`DaskEngine` -- ``distributed.Client`` on ``ADDRESS``, or a
  ``LocalCluster`` (``processes=True``, one thread per worker) for ``local``.
  The target spec is scattered to every worker once; each worker process builds
  its runtime on its first job.
"""
from __future__ import annotations

import logging
import multiprocessing as mp
import os
import threading
from collections.abc import Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool

from ..errors import UserError
from . import worker
from .target import TargetSpec

__all__ = ["LocalEngine", "DaskEngine", "make_engine"]

MAX_CRASHES = 2

# one thread per worker process: the parallelism is the processes' (BLAS threads inside
# set_start's least squares, or Numba's, would oversubscribe the cores)
_SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                  "NUMBA_NUM_THREADS": "1"}


def _single_thread_env() -> None:
    for k, v in _SINGLE_THREAD.items():
        os.environ.setdefault(k, v)


def _error_results(job: list[dict], status: str, message: str) -> list[dict]:
    return [{"run_id": t["run_id"], "status": status, "error": message, "metrics": {}, "wall_time": None,
             "sim_seconds": None, "pid": None, "host": None} for t in job]


class LocalEngine:
    def __init__(self, spec: TargetSpec, workers: int, method: str | None = None):
        self.spec = spec
        self.workers = max(1, int(workers))
        _single_thread_env()  # inherited by the fork server and the workers it forks
        methods = mp.get_all_start_methods()
        # fork only from a process with no other thread (a notebook's kernel has several: forking
        # there can deadlock a child on a lock some thread held)
        can_fork = "fork" in methods and threading.active_count() == 1
        self.method = method or ("fork" if can_fork else self._fresh_method())
        self.pool = self._pool(self.method)
        if self.method == "fork":
            # fork every worker now, while the parent has no thread of its own running (the
            # progress bar's starts later); the pool would fork them at the first submit
            for f in [self.pool.submit(worker.ping, spec) for _ in range(self.workers)]:
                f.result()
        self.description = f"{self.workers} local worker process{'es' if self.workers != 1 else ''} ({self.method})"

    @staticmethod
    def _fresh_method() -> str:
        return "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"

    def _pool(self, method: str) -> ProcessPoolExecutor:
        ctx = mp.get_context(method)
        if method == "forkserver":
            ctx.set_forkserver_preload(["npgdsl.sweep.worker"])
        return ProcessPoolExecutor(max_workers=self.workers, mp_context=ctx, initializer=worker.init,
                                   initargs=(self.spec,))

    def run(self, jobs: list[list[dict]]) -> Iterator[list[dict]]:
        queue = [(job, 0) for job in jobs]
        while queue:
            futs = {self.pool.submit(worker.run_job, job): (job, n) for job, n in queue}
            queue = []
            broken = False
            pending = set(futs)
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    job, n = futs[f]
                    try:
                        yield f.result()
                    except BrokenProcessPool:
                        broken = True
                        queue.append((job, n + 1))
                    except Exception as e:  # noqa: BLE001 - e.g. a result that cannot be unpickled
                        yield _error_results(job, "error", f"{type(e).__name__}: {e}")
                if broken:
                    for f in pending:
                        job, n = futs[f]
                        if f.done() and f.exception() is None:
                            yield f.result()
                        else:
                            queue.append((job, n + 1))
                    pending = set()
            if broken:
                self.pool.shutdown(wait=False, cancel_futures=True)
                self.pool = self._pool(self._fresh_method())  # no fork: the parent has threads now
                retry = []
                for job, n in queue:
                    if n >= MAX_CRASHES and len(job) == 1:
                        yield _error_results(job, "crashed", "the worker process died while running it "
                                                             f"({n} times)")
                    else:
                        retry += [([t], n) for t in job]  # isolate the culprit
                queue = retry

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


class DaskEngine:
    def __init__(self, spec: TargetSpec, address: str, workers: int):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            raise UserError("S040", "--scheduler needs dask.distributed",
                            "pip install 'npgdsl[sweep]' (dask, distributed)") from None
        self.cluster = None
        if address == "local":
            _single_thread_env()
            self.cluster = LocalCluster(n_workers=max(1, int(workers)), threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
            self.description = f"a Dask LocalCluster of {max(1, int(workers))} worker processes"
        else:
            try:
                self.client = Client(address, timeout="20s")
            except (OSError, TimeoutError) as e:
                raise UserError("S040", f"cannot reach the Dask scheduler at {address}: {e}",
                                "start one with `dask scheduler`, and workers with `dask worker ADDRESS`") from None
            n = len(self.client.scheduler_info().get("workers", {}))
            self.description = f"the Dask cluster at {address} ({n} workers)"
        self.spec_future = self.client.scatter(spec, broadcast=True, hash=False)

    def run(self, jobs: list[list[dict]]) -> Iterator[list[dict]]:
        from distributed import as_completed

        flist, by_key = [], {}
        for job in jobs:
            f = self.client.submit(worker.dask_job, self.spec_future, job, pure=False)
            flist.append(f)
            by_key[f.key] = job
        for f in as_completed(flist):
            job = by_key[f.key]
            try:
                yield f.result()
            except Exception as e:  # noqa: BLE001 - KilledWorker and friends: the runs' rows carry it
                yield _error_results(job, "crashed", f"{type(e).__name__}: {e}")
            f.release()

    def close(self) -> None:
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()


def make_engine(spec: TargetSpec, workers: int | None, scheduler: str | None):
    n = workers if workers else (os.cpu_count() or 1)
    if scheduler:
        return DaskEngine(spec, scheduler, n)
    return LocalEngine(spec, n)
