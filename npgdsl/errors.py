"""User-facing errors of the run-time side (``--set``, ``--inputs``, files).

A :class:`UserError` is a mistake of the person running npgdsl, not a bug:
the CLI prints it as ``error[CODE]: message`` (plus the hint) and exits 1,
without a traceback.

Codes raised by the back end:

======  ==================================================================
E090    a bad ``--set NAME=VALUE`` (unknown name, bad number, wrong unit)
E091    a bad ``--inputs`` CSV file (missing ``time`` column, unknown
        signal column, non-monotonic time, a cell that is not a number)
E092    a file that does not exist
E093    a symbol's default cannot be evaluated (cycle, unknown reference,
        bad function); the front end should have caught it
E094    a synapse weight whose sign its target does not accept (e.g. a
        negative weight onto a neuron that has no inhibitory input)
E095    a bad ``--dt`` or ``--duration`` (also: a run whose trace would not fit in memory)
E096    a simulation that diverged (the partial trace is still written)
E098    a kernel cache that cannot be used (``NPGDSL_CACHE`` a file, ``/dev/null``, or a
        read-only folder without the kernel; npgdsl/cache.py)
E099    an output that cannot be written (a read-only folder, under a file, a folder where
        the file goes, ``/dev/null``, a name too long; npgdsl/atomic.py)
======  ==================================================================

Body and scenario files have codes of their own (B0xx, docs/body.md); sweep
and tuning files S0xx (docs/sweeps.md); ``npgc view`` V0xx (docs/view.md).
"""
from __future__ import annotations

from pathlib import Path


class UserError(Exception):
    """An error the user can fix; carries a code, a message and a hint."""

    def __init__(self, code: str, message: str, hint: str | None = None):
        super().__init__(message)
        self.code = code
        self.message = message
        self.hint = hint

    def __str__(self) -> str:
        text = f"error[{self.code}]: {self.message}"
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text

    def __reduce__(self):  # picklable (dask workers, subprocesses)
        return (type(self), (self.code, self.message, self.hint))


def missing_file(path, what: str = "file") -> UserError:
    return UserError("E092", f"{what} not found: {path}", "check the path (relative paths are taken from the current directory)")


def read_text(path, code: str, what: str = "file", encoding: str = "utf-8") -> str:
    """The text of a UTF-8 file, or a UserError with ``code`` that says why it cannot be read
    (a folder, no permission, bytes that are not UTF-8 -- at their line and column)."""
    import os
    import stat

    p = Path(path)
    try:
        st = os.stat(p)
        if not stat.S_ISREG(st.st_mode) and not stat.S_ISDIR(st.st_mode):
            raise UserError(code, f"{path}: not a regular file (a device or a pipe)", f"give the {what}")
        data = p.read_bytes()
    except FileNotFoundError:
        raise UserError("E092", f"{what} not found: {path}", "check the path") from None
    except IsADirectoryError:
        raise UserError(code, f"{path}: is a folder, not a file", f"give the {what}") from None
    except OSError as e:
        raise UserError(code, f"{path}: cannot be read: {e.strerror or e}", "check the path and its permissions") from None
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as e:
        line = data.count(b"\n", 0, e.start) + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise UserError(code, f"{path}:{line}:{col}: not UTF-8 text (byte 0x{data[e.start]:02x})",
                        f"save the {what} as UTF-8") from None
