"""Results on disk: one JSON line per finished run, appended and fsynced as it finishes.

``DIR/manifest.json``  what the rows belong to (the file's fingerprint; a rerun with a
                       different file into the same DIR is refused)
``DIR/rows.jsonl``     one line per finished run, in completion order, appended with
                       one ``write`` and an ``fsync`` per batch of finished runs
``DIR/results.parquet``, ``DIR/results.csv``  the consolidated table (one row per run,
                       in the plan's order), rewritten atomically when a sweep ends

Killed at any moment (``kill -9`` included), the file holds every row that was
written whole; a torn last line (a crash inside ``write``) is cut off when the
store is opened again. Runs whose id is already in the file are not run again,
and a row is never appended twice (duplicates, if any, are dropped on
reading), so a finished sweep holds every run exactly once.
"""
from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from ..errors import UserError
from ..io.atomic import atomic_write_bytes, ensure_dir, file_lock, output_error, pid_alive

__all__ = ["RunStore", "clean"]


def clean(v: Any) -> Any:
    """JSON-safe scalars: non-finite floats and numpy scalars to plain values / None."""
    if isinstance(v, dict):
        return {k: clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [clean(x) for x in v]
    if hasattr(v, "item") and not isinstance(v, (str, bytes)):
        try:
            v = v.item()
        except (ValueError, TypeError):
            return None
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v


def _atomic_write(path: Path, data: bytes) -> None:
    atomic_write_bytes(path, data, fsync=True)


def _column(col):
    """A metric column with one type: bool (nullable), float (None -> NaN), or as given."""
    import pandas as pd

    vals = [v for v in col if v is not None]
    if vals and all(isinstance(v, bool) for v in vals):
        return col.astype("boolean")
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals):
        return pd.to_numeric(col, errors="coerce").astype(float)
    return col


def _owner(path: Path) -> int | None:
    try:
        text = path.read_text().strip()
    except OSError:
        return None
    return int(text) if text.isdigit() else None


_CHILD_CLOSE: set[int] = set()


def _close_in_children(fd: int) -> None:
    """Close ``fd`` in every process forked from this one (a forked worker must not hold the
    sweep's lock: only closing its copy, never unlocking, which would unlock the parent's)."""
    if not _CHILD_CLOSE:
        os.register_at_fork(after_in_child=_close_inherited)
    _CHILD_CLOSE.add(fd)


def _close_inherited() -> None:
    for fd in list(_CHILD_CLOSE):
        with contextlib.suppress(OSError):
            os.close(fd)
    _CHILD_CLOSE.clear()


class RunStore:
    def __init__(self, directory: str | Path, fingerprint: str, manifest: dict):
        self.dir = ensure_dir(directory, "sweep folder")
        self._lock_fd = self._lock()
        man = self.dir / "manifest.json"
        if man.exists():
            try:
                old = json.loads(man.read_text())
            except (OSError, json.JSONDecodeError):
                old = {}
            if old.get("fingerprint") != fingerprint:
                self.close()
                raise UserError("S031", f"{self.dir} holds the results of a different {manifest.get('kind', 'run')} "
                                        f"(file or circuit changed: fingerprint {old.get('fingerprint')} != {fingerprint})",
                                "give another --out DIR, or delete the folder to start over")
        else:
            _atomic_write(man, (json.dumps({**manifest, "fingerprint": fingerprint}, indent=2, default=str) + "\n").encode())
        for p in self.dir.glob(".*.tmp"):
            p.unlink(missing_ok=True)
        self.rows_path = self.dir / "rows.jsonl"
        self.rows: dict[str, dict] = {}
        self._read()
        self._fh = open(self.rows_path, "ab")

    def _lock(self):
        """An exclusive flock on DIR/.lock, which holds the owner's pid. Forked children do
        not keep it (their copy is closed at fork), so it goes with its owner; a lock that is
        still held while the pid in it is gone (workers of an older npgdsl that outlived a
        kill -9) is taken over: a fresh lock file is renamed over it."""
        try:
            import fcntl
        except ImportError:  # pragma: no cover
            return None
        path = self.dir / ".lock"
        fd = self._try_lock(fcntl, path)
        if fd is None:
            with file_lock(self.dir / ".lock.takeover"):
                fd = self._try_lock(fcntl, path)
                if fd is None:
                    owner = _owner(path)
                    if owner is None or pid_alive(owner):
                        raise UserError("S030", f"another npgc sweep/tune is writing {self.dir}"
                                        + (f" (process {owner})" if owner else ""),
                                        "wait for it, or give another --out DIR") from None
                    fd = self._take_over(fcntl, path)
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        _close_in_children(fd)
        return fd

    @staticmethod
    def _try_lock(fcntl, path: Path):
        try:
            fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        except OSError as e:
            raise output_error(path, e, "sweep folder") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            return None
        return fd

    @staticmethod
    def _take_over(fcntl, path: Path):
        tmp = path.with_name(f".lock.{os.getpid()}.new")
        fd = os.open(tmp, os.O_RDWR | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC, 0o644)
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.replace(tmp, path)
        return fd

    def _read(self) -> None:
        if not self.rows_path.exists():
            return
        data = self.rows_path.read_bytes()
        cut = data.rfind(b"\n") + 1
        if cut != len(data):  # a torn last line
            with open(self.rows_path, "r+b") as f:
                f.truncate(cut)
                f.flush()
                os.fsync(f.fileno())
            data = data[:cut]
        for line in data.splitlines():
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue
            self.rows.setdefault(row["run_id"], row)

    def __contains__(self, rid: str) -> bool:
        return rid in self.rows

    def append(self, rows: Iterable[dict]) -> None:
        buf = []
        for r in rows:
            if r["run_id"] in self.rows:
                continue
            r = clean(r)
            self.rows[r["run_id"]] = r
            buf.append(json.dumps(r, allow_nan=False, sort_keys=True) + "\n")
        if buf:
            self._fh.write("".join(buf).encode())
            self._fh.flush()
            os.fsync(self._fh.fileno())

    def table(self, order: Sequence[str], params: Sequence[str], metrics: Sequence[str], extra: Sequence[str] = ()):
        """The rows of the runs ``order`` (run ids) as a DataFrame, one row per run, in that order."""
        import pandas as pd

        recs = []
        for rid in order:
            r = self.rows.get(rid)
            if r is None:
                continue
            rec = {"run_id": rid, "index": r.get("index")}
            for p in params:
                rec[p] = (r.get("params") or {}).get(p)
            for m in metrics:
                rec[m] = (r.get("metrics") or {}).get(m)
            for k in ("status", "error", "wall_time", "sim_seconds", *extra):
                rec[k] = r.get(k)
            recs.append(rec)
        cols = ["run_id", "index", *params, *metrics, "status", "error", "wall_time", "sim_seconds", *extra]
        df = pd.DataFrame.from_records(recs, columns=cols)
        for m in metrics:
            df[m] = _column(df[m])
        return df

    def consolidate(self, df) -> tuple[Path, Path]:
        import io

        pq = self.dir / "results.parquet"
        csv = self.dir / "results.csv"
        buf = io.BytesIO()
        df.to_parquet(buf, index=False)
        _atomic_write(pq, buf.getvalue())
        _atomic_write(csv, df.to_csv(index=False).encode())
        return pq, csv

    def close(self) -> None:
        fh = getattr(self, "_fh", None)
        if fh is not None and not fh.closed:
            fh.close()
        if self._lock_fd is not None:
            _CHILD_CLOSE.discard(self._lock_fd)  # the number may be reused by another file
            try:
                os.close(self._lock_fd)
            except OSError:
                pass
            self._lock_fd = None

    def __enter__(self):
        return self

    def __exit__(self, *a):
        self.close()
        return False
