"""Output files are written whole or not at all: a temporary file in the same
folder, then ``os.replace``. The one implementation every writer uses (traces,
summaries, figures, kernels' manifests, sweep rows and tuning state).

It is also where an output that cannot be written is reported (E099: a read-only folder, a
path under a file, a folder where the file should go, ``/dev/null``, a name too long for the
file system), and where the temporary files of a writer that was killed (``kill -9``) are
removed: a temporary is named ``.NAME.PID.XXXXXX.tmp``, and one whose process is gone is
deleted by the next writer of that folder's NAME.
"""
from __future__ import annotations

import contextlib
import errno
import glob
import os
import tempfile
from pathlib import Path
from typing import Iterator

from ..errors import UserError

_STEM = 80  # characters of the output's name kept in its temporary's name (a long name stays valid)


def _file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask  # mkstemp makes 0600; outputs are ordinary files


def output_error(path, e: OSError | None = None, what: str = "output") -> UserError:
    """E099 for an output that cannot be written, saying why in words."""
    path = Path(path)
    code = getattr(e, "errno", None)
    if os.path.isdir(path) and not os.path.islink(path) and code in (errno.EISDIR, None, errno.EEXIST, errno.ENOTEMPTY):
        why = "is a folder"
    elif code == errno.ENAMETOOLONG or len(path.name.encode()) > 255:
        why = f"the name is too long ({len(path.name)} characters; a file name has at most 255 bytes)"
    elif code in (errno.ENOTDIR, errno.EEXIST) or _under_a_file(path):
        why = "a part of the path is a file, not a folder"
    elif code in (errno.EACCES, errno.EPERM, errno.EROFS):
        why = "the folder is read-only" if code == errno.EROFS else "permission denied"
    elif code == errno.ENOSPC:
        why = "no space left on the device"
    else:
        why = (e.strerror if e is not None and e.strerror else str(e)) if e is not None else "cannot be written"
    return UserError("E099", f"cannot write {what} {path}: {why}",
                     "choose another path (--out/-o), in a folder you can write")


def _under_a_file(path: Path) -> bool:
    for p in path.parents:
        if os.path.exists(p):
            return not os.path.isdir(p)
    return False


def _tmp_prefix(path: Path) -> str:
    return f".{path.name[:_STEM]}."


def clean_stale_temporaries(path: str | os.PathLike, suffix: str = ".tmp") -> list[Path]:
    """Remove the temporaries of ``path`` whose writer process is gone; returns them."""
    path = Path(path)
    prefix = _tmp_prefix(path)
    removed = []
    try:
        entries = list(path.parent.glob(f"{glob.escape(prefix)}*{glob.escape(suffix)}"))
    except OSError:
        return removed
    for q in entries:
        pid = q.name[len(prefix):].split(".", 1)[0]
        if not pid.isdigit() or pid_alive(int(pid)):
            continue
        with contextlib.suppress(OSError):
            q.unlink()
            removed.append(q)
    return removed


def pid_alive(pid: int) -> bool:
    """A process of this id runs (ours included); one we may not signal counts as running."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextlib.contextmanager
def file_lock(path: str | os.PathLike) -> Iterator[None]:
    """An exclusive advisory lock on the file ``path`` (POSIX flock), held for the block. A
    no-op where there is no flock, and where the lock file cannot be made (a read-only folder:
    nothing is written there to race over)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    except OSError:
        yield
        return
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # closing the last descriptor releases the lock


def ensure_dir(folder: str | os.PathLike, what: str = "output") -> Path:
    """``folder``, created if missing; E099 when it cannot be (under a file, read-only...)."""
    folder = Path(folder)
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise UserError("E099", f"cannot write the {what} into {folder}: it is a file, not a folder",
                        "choose another path (--out/-o), in a folder you can write")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise output_error(folder, e, what) from None
    if not os.path.isdir(folder):
        raise output_error(folder, None, what)
    return folder


def check_writable(path: str | os.PathLike, what: str = "output") -> Path:
    """Make sure ``path`` can be written before a long job produces it: its folder exists
    (or is made) and takes a file, and ``path`` itself is not a folder. E099 otherwise."""
    path = Path(path)
    if os.path.isdir(path):
        raise output_error(path, None, what)
    if len(path.name.encode()) > 255:
        raise output_error(path, OSError(errno.ENAMETOOLONG, "File name too long"), what)
    ensure_dir(path.parent, what)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f"{_tmp_prefix(path)}{os.getpid()}.", suffix=".tmp", dir=path.parent)
    except OSError as e:
        raise output_error(path, e, what) from None
    os.close(fd)
    os.unlink(tmp)
    return path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, suffix: str = ".tmp", fsync: bool = False) -> Iterator[Path]:
    """Yields a temporary path beside ``path``; on success it replaces ``path``.

    For writers that want a file name (``savefig``, GIF writers). On an
    exception the temporary file is removed and ``path`` is left as it was.
    A path that cannot be written is an E099 UserError.
    """
    path = Path(path)
    ensure_dir(path.parent)
    if os.path.isdir(path):
        raise output_error(path)
    clean_stale_temporaries(path, suffix)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f"{_tmp_prefix(path)}{os.getpid()}.", suffix=suffix, dir=path.parent)
    except OSError as e:
        raise output_error(path, e) from None
    os.close(fd)
    try:
        try:
            yield Path(tmp)
        except OSError as e:  # e.g. the disk filled up while writing
            if e.errno in (errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EFBIG):
                raise output_error(path, e) from None
            raise
        os.chmod(tmp, _file_mode())
        if fsync:
            with open(tmp, "rb") as f:
                os.fsync(f.fileno())
        try:
            os.replace(tmp, path)
        except OSError as e:
            raise output_error(path, e) from None
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def atomic_write_bytes(path: str | os.PathLike, data: bytes, fsync: bool = False) -> Path:
    with atomic_path(path, fsync=fsync) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            if fsync:
                f.flush()
                os.fsync(f.fileno())
    return Path(path)


def atomic_write_text(path: str | os.PathLike, text: str, fsync: bool = False) -> Path:
    return atomic_write_bytes(path, text.encode("utf-8"), fsync=fsync)
