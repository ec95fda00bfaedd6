"""The kernel cache: generated modules on disk, imported as real modules.

A kernel is written as ``<cache>/npgk_<hash>.py`` and imported with
``importlib.import_module`` so that Numba's ``cache=True`` can find it again in
the next process (numba-notes.md: a module loaded under a made-up name breaks
the cache). The hash covers everything that shapes the compiled code:

* the generated source text,
* the npgdsl, numba, llvmlite, numpy and Python versions,
* the source of ``npgdsl/body/muscles.py`` and ``loop.py`` (called from ``loop_step``;
  Numba's cache does not see changes in other modules, numba#1833).

The cache directory is ``$NPGDSL_CACHE`` if set, else
``$XDG_CACHE_HOME/npgdsl`` (``~/.cache/npgdsl``). Writers take a lock file and
rename a temporary file into place, so racing processes are safe; an existing
kernel file is never rewritten (its mtime is part of Numba's cache key).
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib
import os
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from . import __version__

__all__ = ["cache_dir", "kernel_hash", "kernel_name", "load_kernel", "Kernel", "warm_up", "body_source_hash"]

PREFIX = "npgk_"


def cache_dir() -> Path:
    env = os.environ.get("NPGDSL_CACHE")
    if env:
        d = Path(env).expanduser()
    else:
        base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
        d = Path(base).expanduser() / "npgdsl"
    return d


BODY_SOURCES = ("muscles.py", "loop.py", "native.py")  # npgdsl/body modules the kernel calls into


def body_source_hash() -> str:
    """sha256 over the npgdsl/body modules in BODY_SOURCES ("absent" for a missing one)."""
    h = hashlib.sha256()
    for name in BODY_SOURCES:
        p = Path(__file__).resolve().parent / "body" / name
        try:
            h.update(p.read_bytes())
        except FileNotFoundError:
            h.update(b"absent")
        h.update(b"\0")
    return h.hexdigest()


def _versions() -> str:
    import llvmlite
    import numba
    import numpy

    return (f"npgdsl={__version__};numba={numba.__version__};llvmlite={llvmlite.__version__};"
            f"numpy={numpy.__version__};python={sys.version_info[0]}.{sys.version_info[1]}")


def kernel_hash(source) -> str:
    """``source``: a KernelSource (npgdsl.codegen) or its text."""
    text = _text(source)
    h = hashlib.sha256()
    for part in (text, _versions(), body_source_hash()):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def _text(source) -> str:
    return source if isinstance(source, str) else source.text


def kernel_name(source) -> str:
    return PREFIX + kernel_hash(source)[:20]


@contextlib.contextmanager
def _locked(path: Path):
    """An exclusive advisory lock on ``path`` (POSIX flock; a no-op elsewhere)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)


@dataclass
class Kernel:
    """A loaded kernel module and where it came from."""

    module: ModuleType
    name: str
    path: Path
    written: bool  # this process wrote the file
    load_seconds: float

    def __getattr__(self, item):  # kernel.step, kernel.run, ...
        return getattr(self.module, item)


def write_kernel(source, directory: Path | None = None) -> tuple[str, Path, bool]:
    """Write the kernel file if it is not there yet; returns (module name, path, written)."""
    text = _text(source)
    directory = Path(directory) if directory is not None else cache_dir()
    directory.mkdir(parents=True, exist_ok=True)
    name = kernel_name(text)
    path = directory / f"{name}.py"
    written = False
    if not path.exists():
        with _locked(directory / f".{name}.lock"):
            if not path.exists():
                fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=directory)
                try:
                    with os.fdopen(fd, "w", encoding="utf-8") as f:
                        f.write(f"# kernel {name}  (hash over source, versions and npgdsl/body/muscles.py, loop.py)\n")
                        f.write(text)
                    os.replace(tmp, path)
                    written = True
                except BaseException:
                    with contextlib.suppress(FileNotFoundError):
                        os.unlink(tmp)
                    raise
    return name, path, written


def kernel_signature():
    """The one signature _kernel is compiled for (what the ABI wrappers pass)."""
    import numba.types as nt

    f1, i1, f2 = nt.float64[::1], nt.int64[::1], nt.float64[:, ::1]
    return (nt.int64, nt.int64, f1, f1, i1, f1, f2, nt.int64, f2, nt.float64)


def warm_up(module: ModuleType) -> None:
    """Compile _kernel for its signature, or load it from Numba's cache."""
    module._kernel.compile(kernel_signature())


def load_kernel(source, directory: Path | None = None, warm: bool = True) -> Kernel:
    """Write (if needed) and import the kernel; with ``warm``, compile it or load it from the cache.

    The first JIT of a kernel happens under the kernel's lock so that a second
    process waiting for it loads the cached machine code instead of compiling.
    """
    t0 = time.perf_counter()
    directory = Path(directory) if directory is not None else cache_dir()
    name, path, written = write_kernel(source, directory)
    d = str(directory.resolve())
    if d not in sys.path:
        sys.path.insert(0, d)
    importlib.invalidate_caches()
    if name in sys.modules:
        module = sys.modules[name]
    else:
        with _locked(directory / f".{name}.lock"):
            module = importlib.import_module(name)
            if warm:
                warm_up(module)
    if warm and not module._kernel.signatures:  # imported elsewhere without warming
        warm_up(module)
    return Kernel(module=module, name=name, path=path, written=written, load_seconds=time.perf_counter() - t0)
