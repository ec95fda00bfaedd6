"""The outcome of a clean ``npgc check`` kept in the user cache, so checking files that have
not changed answers at once (as mypy's and ruff's caches do).

One entry per command line (``cache_dir()/check/<key>.marshal``): the key covers the files
named and the options (``--circuit``, ``--signals``), the working directory (diagnostics and
messages show paths relative to it) and every ``NPGDSL_*`` variable but ``NPGDSL_CACHE``
(``NPGDSL_MAX_NEURONS`` changes what is accepted). An entry holds

* the compiler's fingerprint: the size and modification time of every ``.py`` and ``.lark``
  file of the package and of the grammar (the facts Python's own ``.pyc`` check uses), of
  lark's, pydantic's and pydantic-core's ``__init__.py``, and the Python version;
* every input of the parse pass, in order (``lang.passes.parse.Parsed.inputs``): each file
  read (circuits, imports, ``set`` files) with the sha256 of its bytes, and each place an
  import was looked for and no file was (a file created there later would be imported
  instead of the library's);
* the lines the check printed.

It is used only when the fingerprint is the same, every file is re-read and hashes the same,
and every absent path is still absent; then nothing of the front end is imported. Only a
check that found nothing to say (no diagnostic at all, exit 0) is kept; a check with
``--body`` (a body file and its scenarios) is never kept. ``npgc check --no-cache`` runs the
passes whatever the cache holds. Any failure -- no cache folder, a read-only or full disk,
a truncated or foreign entry -- is a miss: the passes run as they would without a cache.
"""
from __future__ import annotations

import hashlib
import importlib.util
import os
import sys
from collections.abc import Sequence
from pathlib import Path

__all__ = ["command_key", "lookup", "store", "fingerprint"]

MAGIC = b"npgdsl-check 1\n"
# the largest input re-hashed on a lookup: the parse pass's own limit (MAX_SOURCE_BYTES)
MAX_INPUT_BYTES = 50_000_000
_PKG = Path(__file__).resolve().parent
_DEPENDENCIES = ("lark", "pydantic", "pydantic_core")


def _stat_tree(root: str, out: list) -> None:
    try:
        entries = sorted(os.scandir(root), key=lambda e: e.name)
    except OSError:
        return
    for e in entries:
        if e.name.startswith(".") or e.name == "__pycache__":
            continue
        try:
            if e.is_dir(follow_symlinks=False):
                _stat_tree(e.path, out)
            elif e.name.endswith((".py", ".lark")):
                st = e.stat()
                out.append((e.path, st.st_size, st.st_mtime_ns))
        except OSError:
            out.append((e.path, -1, -1))


def _package_origin(name: str) -> str | None:
    """The ``__init__.py`` of an installed package, found without importing it (as treecache
    finds lark's)."""
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        return None
    return spec.origin if spec is not None else None


def fingerprint() -> str:
    """What the outcome of a check depends on besides its inputs: the compiler's own files."""
    from .resources import grammar_path

    facts: list = []
    _stat_tree(str(_PKG), facts)
    grammar = str(grammar_path())
    if not grammar.startswith(str(_PKG)):  # a source checkout: grammar/ beside the package
        _stat_tree(os.path.dirname(grammar), facts)
    for name in _DEPENDENCIES:
        origin = _package_origin(name)
        try:
            st = os.stat(origin) if origin else None
            facts.append((name, origin, st.st_size if st else -1, st.st_mtime_ns if st else -1))
        except OSError:
            facts.append((name, origin, -1, -1))
    facts.append((sys.version, sys.implementation.name))
    return hashlib.sha256(repr(facts).encode("utf-8", "surrogatepass")).hexdigest()


def command_key(files: Sequence[str], options: Sequence[str]) -> str:
    """The entry's name for a check of ``files`` with ``options`` from this directory."""
    env = sorted((k, v) for k, v in os.environ.items() if k.startswith("NPGDSL_") and k != "NPGDSL_CACHE")
    try:
        cwd = os.getcwd()
    except OSError:
        cwd = ""
    return hashlib.sha256(repr((MAGIC, cwd, tuple(files), tuple(options), env)).encode(
        "utf-8", "surrogatepass")).hexdigest()[:32]


def _entry(key: str) -> Path:
    from .resources import cache_dir

    return cache_dir() / "check" / f"{key}.marshal"


def _unchanged(path: str, sha: str | None) -> bool:
    if sha is None:
        try:
            return not os.path.isfile(path)
        except (OSError, ValueError):
            return True
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_INPUT_BYTES + 1)
    except OSError:
        return False
    return len(data) <= MAX_INPUT_BYTES and hashlib.sha256(data).hexdigest() == sha


def lookup(key: str) -> str | None:
    """The text a clean check printed, if nothing it depends on has changed since; else None."""
    from .io.sealed import read_sealed

    entry = read_sealed(_entry(key), MAGIC)
    try:
        finger, inputs, output = entry
        if finger != fingerprint() or not isinstance(output, str):
            return None
        return output if all(_unchanged(path, sha) for path, sha in inputs) else None
    except Exception:  # noqa: BLE001 - a missing, stale or foreign entry is a miss
        return None


def store(key: str, inputs, output: str) -> None:
    """Keep the outcome of a clean check (``inputs``: ``CheckResult.inputs``); never fails."""
    if inputs is None:
        return
    from .io.sealed import write_sealed

    write_sealed(_entry(key), MAGIC, (fingerprint(), tuple((str(p), s) for p, s in inputs), str(output)))
