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
E095    a bad ``--dt`` or ``--duration``
E096    a simulation that diverged (the partial trace is still written)
======  ==================================================================

Body and scenario files have codes of their own (B0xx, docs/body.md); sweep
and tuning files S0xx (docs/sweeps.md); ``npgc view`` V0xx (docs/view.md).
"""
from __future__ import annotations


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
