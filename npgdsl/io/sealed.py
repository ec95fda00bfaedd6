"""Sealed cache entries: plain data written with :mod:`marshal` (loading runs no code) behind
a magic line and the sha256 of the payload, so that a truncated, altered or foreign file is
noticed. The parser tables, the syntax trees and the clean checks of the user cache are such
entries (``parsecache``, ``treecache``, ``checkcache``).

Reading never raises (any failure is None: the caller computes the value as it would without
a cache); writing never raises either (a read-only, full or unusable cache folder only means
the value is computed again next time).
"""
from __future__ import annotations

import hashlib
import marshal
from pathlib import Path
from typing import Any

__all__ = ["read_sealed", "write_sealed"]


def read_sealed(path: Path, magic: bytes) -> Any | None:
    """The value sealed in ``path`` under ``magic``, or None (missing, damaged, foreign)."""
    try:
        blob = Path(path).read_bytes()
        if not blob.startswith(magic):
            return None
        digest, _, payload = blob[len(magic):].partition(b"\n")
        if hashlib.sha256(payload).hexdigest().encode() != digest:
            return None
        return marshal.loads(payload)
    except Exception:  # noqa: BLE001 - unreadable or not marshal data: a miss
        return None


def write_sealed(path: Path, magic: bytes, value: Any) -> bool:
    """Seal ``value`` (marshal-able plain data) into ``path`` atomically; False if it could not."""
    try:
        payload = marshal.dumps(value)
        from .atomic import atomic_write_bytes

        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, magic + hashlib.sha256(payload).hexdigest().encode() + b"\n" + payload)
        return True
    except Exception:  # noqa: BLE001 - a read-only, full or unusable cache folder
        return False
