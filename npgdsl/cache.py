"""The kernel cache: generated modules on disk, imported as real modules.

A kernel is written as ``<cache>/npgk_<hash>.py`` and imported by that name so that Numba's
``cache=True`` finds its machine code again in the next process (numba-notes.md: a module
loaded under a made-up name breaks the cache). The cache folder is never put on ``sys.path``:
a finder on ``sys.meta_path`` answers only for names ``npgk_`` + 20 hex digits, so a
``matplotlib.py`` left in the cache is never imported. The hash covers everything that shapes
the compiled code:

* the generated source text without its comments (which name the circuit files and lines the
  code came from: the same circuit reached by another path, or a copy of it, is one kernel),
* the npgdsl, numba, llvmlite, numpy and Python versions,
* the source of ``npgdsl/body/muscles.py``, ``loop.py`` and ``native.py`` (called from
  ``loop_step``; Numba's cache does not see changes in other modules, numba#1833).

Before a kernel file is imported it is checked against the hash in its name; a file that
does not match (truncated, edited, half-written by a disk that filled up) is replaced, and so
are Numba's index and data files (``__pycache__/npgk_*.nbi``, ``.nbc``) when they cannot be
loaded. A read-only cache that holds the kernel still serves it; a cache that cannot hold it
(a file, ``/dev/null``, a read-only folder without the kernel) is an error E098.

The cache directory is ``$NPGDSL_CACHE`` if set, else ``$XDG_CACHE_HOME/npgdsl``
(``~/.cache/npgdsl``). Writers take a lock file and rename a temporary file into place, so
racing processes are safe; a valid kernel file is never rewritten (Numba's index holds the
source file's stamp).
"""
from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib
import importlib.abc
import importlib.util
import os
import re
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from . import __version__
from .resources import cache_dir
from .io.atomic import clean_stale_temporaries, file_lock
from .errors import UserError

__all__ = ["cache_dir", "kernel_hash", "kernel_name", "load_kernel", "Kernel", "warm_up", "body_source_hash"]

PREFIX = "npgk_"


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


@functools.lru_cache(maxsize=16)
def content_key(text: str) -> str:
    """The kernel text as the cache keys it: its Python tokens without the comments. The
    comments name the circuit files and lines the code came from, which differ for the same
    circuit reached by another path or copied elsewhere; they do not change the code."""
    import io
    import tokenize

    try:
        toks = tokenize.generate_tokens(io.StringIO(text).readline)
        return "\x1f".join(t.string for t in toks if t.type not in (tokenize.COMMENT, tokenize.NL))
    except (tokenize.TokenError, SyntaxError, IndentationError):  # not Python: the text itself
        return text


def kernel_hash(source) -> str:
    """``source``: a KernelSource (npgdsl.codegen) or its text."""
    text = content_key(_text(source))
    h = hashlib.sha256()
    for part in (text, _versions(), body_source_hash()):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def _text(source) -> str:
    return source if isinstance(source, str) else source.text


def kernel_name(source) -> str:
    return PREFIX + kernel_hash(source)[:20]


HEADER = "# kernel {name}  (hash over source, versions and npgdsl/body/muscles.py, loop.py, native.py)\n"
_NAME_RE = re.compile(r"npgk_[0-9a-f]{20}")


def _cache_error(directory: Path, what: str, hint: str | None = None) -> UserError:
    return UserError("E098", f"kernel cache {directory}: {what}",
                     hint or "point NPGDSL_CACHE at a folder you can write (or unset it for ~/.cache/npgdsl)")


def _usable_dir(directory: Path) -> Path:
    """``directory``, created if missing; E098 if it is a file, a device or cannot be made."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise _cache_error(directory, "is not a folder") from None
    except OSError as e:
        if not directory.is_dir():
            raise _cache_error(directory, f"cannot be created ({e.strerror or e})") from None
    if not directory.is_dir():
        raise _cache_error(directory, "is not a folder")
    return directory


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


def _verified(path: Path, name: str, expected: str | None = None) -> bool:
    """The file is a kernel whose text hashes to ``name`` (the first line is the header);
    ``expected``, the text this process would write, is accepted without hashing."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return False
    if expected is not None and text == expected:
        return True
    head, sep, body = text.partition("\n")
    return bool(sep) and head.startswith(f"# kernel {name} ") and kernel_name(body) == name


def _numba_files(directory: Path, name: str) -> list[Path]:
    return sorted((directory / "__pycache__").glob(f"{name}.*.nb[ic]"))


def _remove(paths) -> None:
    for q in paths:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(q)


def write_kernel(source, directory: Path | None = None) -> tuple[str, Path, bool]:
    """Write the kernel file unless a valid one is there; returns (module name, path, written).

    A file of that name that does not match its hash is replaced (with Numba's files for it)."""
    text = _text(source)
    directory = _usable_dir(Path(directory) if directory is not None else cache_dir())
    name = kernel_name(text)
    path = directory / f"{name}.py"
    written = False
    expected = HEADER.format(name=name) + text
    if path.exists() and _verified(path, name, expected):
        return name, path, False
    with file_lock(directory / f".{name}.lock"):
        if path.exists() and _verified(path, name, expected):
            return name, path, False
        clean_stale_temporaries(path)  # of a writer killed while writing this kernel
        try:
            fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp", dir=directory)
        except OSError as e:
            what = "does not hold a valid " if path.exists() else "has no "
            raise _cache_error(directory, f"{what}kernel {name} and cannot be written ({e.strerror or e})") from None
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(expected)
            _remove(_numba_files(directory, name))  # machine code of a file that was not this one
            os.replace(tmp, path)
            written = True
        except OSError as e:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            raise _cache_error(directory, f"kernel {name} cannot be written ({e.strerror or e})") from None
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            raise
    return name, path, written


class _KernelFinder(importlib.abc.MetaPathFinder):
    """Finds ``npgk_<20 hex>`` top-level modules in the kernel cache folders, and nothing
    else: the cache is never on ``sys.path``. Only a file that matches its name's hash is
    imported (a forked or spawned worker imports kernels by name, e.g. when unpickling)."""

    dirs: list[Path] = []

    def find_spec(self, fullname, path=None, target=None):
        if path is not None or not _NAME_RE.fullmatch(fullname):
            return None
        try:
            dirs = [*self.dirs, cache_dir()]
        except Exception:  # noqa: BLE001
            dirs = list(self.dirs)
        for d in dirs:
            f = d / f"{fullname}.py"
            if f.is_file() and _verified(f, fullname):
                return importlib.util.spec_from_file_location(fullname, f)
        return None


_FINDER = _KernelFinder()


def _install_locator() -> None:
    """Numba looks for a kernel's machine code beside it even when that folder is read-only
    (its own in-tree locator insists on a writable one and would fall back to compiling)."""
    from numba.core import caching

    if any(getattr(c, "_npgdsl", False) for c in caching.CacheImpl._locator_classes):
        return

    class KernelCacheLocator(caching.InTreeCacheLocator):
        _npgdsl = True

        def ensure_cache_path(self):
            path = self.get_cache_path()
            if os.path.isdir(path) and os.access(path, os.R_OK | os.X_OK) and not os.access(path, os.W_OK):
                return  # read-only: serve hits; a miss compiles and is not saved (warm_up)
            super().ensure_cache_path()

        @classmethod
        def from_function(cls, py_func, py_file):
            p = Path(py_file)
            if not _NAME_RE.fullmatch(p.stem) or p.parent.resolve() not in _KernelFinder.dirs:
                return None
            return super().from_function(py_func, py_file)

    caching.CacheImpl._locator_classes.insert(0, KernelCacheLocator)
    _install_light_load(caching)


def _ours(cache) -> bool:
    """A Numba cache of a kernel (in the kernel cache) or of an npgdsl module."""
    try:
        f = Path(cache._impl.locator._py_file).resolve()
    except (AttributeError, OSError, TypeError):
        return False
    return (_NAME_RE.fullmatch(f.stem) is not None and f.parent in _KernelFinder.dirs) or \
        f.is_relative_to(Path(__file__).resolve().parent)


def _install_light_load(caching) -> None:
    """Load cached machine code of npgdsl's functions without Numba's full target refresh.

    Numba's ``Cache.load_overload`` first refreshes the target context: it imports and
    installs every typing and lowering registry (about 0.15-0.3 s per process), which only
    compiling needs (the compiler refreshes again before it compiles, so a miss is
    unaffected). Loading machine code needs what the code links against: the C helpers,
    math functions and exception objects (installed when the context is made), the NRT
    (``rtsys.initialize``) and the hash secret (``numba.cpython.hashing``); both done here
    before the load. Functions that are not npgdsl's keep Numba's own load."""
    cls = caching.Cache
    if getattr(cls.load_overload, "_npgdsl", False):
        return
    full = cls.load_overload
    if not all(hasattr(cls, a) for a in ("_load_overload", "_guard_against_spurious_io_errors")):
        return  # another Numba: its own load

    def load_overload(self, sig, target_context):
        if not _ours(self):
            return full(self, sig, target_context)
        from numba.core.runtime import rtsys

        importlib.import_module("numba.cpython.hashing")  # its import defines the hash secret's symbols
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)

    load_overload._npgdsl = True
    cls.load_overload = load_overload


def _install_finder(directory: Path) -> None:
    if _FINDER not in sys.meta_path:
        sys.meta_path.append(_FINDER)
    d = directory.resolve()
    if d not in _KernelFinder.dirs:
        _KernelFinder.dirs.insert(0, d)


def kernel_signature():
    """The one signature _kernel is compiled for (what the ABI wrappers pass)."""
    import numba.types as nt

    f1, i1, f2 = nt.float64[::1], nt.int64[::1], nt.float64[:, ::1]
    return (nt.int64, nt.int64, f1, f1, i1, f1, f2, nt.int64, f2, nt.float64)


def warm_up(module: ModuleType) -> None:
    """Compile _kernel for its signature, or load it from Numba's cache.

    Numba's index and data files of a kernel that cannot be loaded (truncated, garbage) are
    removed and the kernel compiled again."""
    try:
        module._kernel.compile(kernel_signature())
    except OSError:  # compiled, but Numba's cache is read-only: nothing saved
        if not module._kernel.signatures:
            raise
    except Exception:  # noqa: BLE001 - Numba raises what pickle or its loader raised
        if not getattr(module, "__file__", None):
            raise
        bad = _numba_files(Path(module.__file__).parent, module.__name__)
        if not bad:
            raise
        try:
            _remove(bad)
        except OSError:  # a read-only cache: compile in memory, without Numba's cache
            from numba.core.caching import NullCache

            module._kernel._cache = NullCache()
        module._kernel.compile(kernel_signature())


def load_kernel(source, directory: Path | None = None, warm: bool = True) -> Kernel:
    """Write (if needed) and import the kernel; with ``warm``, compile it or load it from the cache.

    The first JIT of a kernel happens under the kernel's lock so that a second
    process waiting for it loads the cached machine code instead of compiling.
    """
    t0 = time.perf_counter()
    directory = Path(directory) if directory is not None else cache_dir()
    name, path, written = write_kernel(source, directory)
    _install_finder(path.parent)
    _install_locator()
    if name in sys.modules:
        module = sys.modules[name]
    else:
        with file_lock(path.parent / f".{name}.lock"):
            spec = importlib.util.spec_from_file_location(name, path)
            module = importlib.util.module_from_spec(spec)
            sys.modules[name] = module
            try:
                spec.loader.exec_module(module)
            except BaseException:
                sys.modules.pop(name, None)
                raise
            if warm:
                warm_up(module)
    if warm and not module._kernel.signatures:  # imported elsewhere without warming
        warm_up(module)
    return Kernel(module=module, name=name, path=path, written=written, load_seconds=time.perf_counter() - t0)
