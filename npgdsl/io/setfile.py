"""Overrides files: a YAML mapping with a ``set:`` mapping of ``NAME: VALUE`` (as ``npgc tune``
writes ``best.yaml``), read with the place of every entry.

They are read by ``npgc sim --set-file``, by the ``set_files:`` of sweep, tuning and scenario
files, and by a circuit's ``set "FILE"`` statement; each reader decides what a name means (a
circuit symbol, a scenario parameter, a body value) and reports a bad entry at the entry's
``file:line:col``, with the caller's code.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .yamlsrc import Located, load_located
from ..errors import UserError

__all__ = ["SetEntry", "read_set_file"]


@dataclass(frozen=True)
class SetEntry:
    name: str
    value: Any  # a number, or a string such as "120 ms", as written
    src: Located = None  # the file it comes from

    @property
    def path(self) -> str:
        return self.src.path if self.src is not None else "?"

    def where(self, key: bool = False) -> str:
        return self.src.where(("set", self.name), key=key) if self.src is not None else "?"

    def error(self, code: str, message: str, hint: str | None = None, key: bool = False) -> UserError:
        """A UserError at this entry (its key with ``key=True``, else its value)."""
        if self.src is None:
            return UserError(code, message, hint)
        return self.src.error(code, ("set", self.name), message, hint, key=key)

    def error_from(self, x: UserError, code: str | None = None, key: bool | None = None) -> UserError:
        """``x`` (an error about ``--set NAME=VALUE``) at this entry: the message without the
        ``--set NAME:`` it started with (the place names the entry)."""
        msg = x.message
        if msg.startswith("--set "):
            msg = msg[len("--set "):]
        for lead in (f"{self.name}={self.text()}: ", f"{self.name}={self.value}: ", f"{self.name}: "):
            if msg.startswith(lead):
                msg = msg[len(lead):]
                break
        if key is None:
            key = any(w in msg for w in ("unknown", "neither a parameter", "no parameter named", "not a parameter"))
        return self.error(code or x.code, msg, x.hint, key=key)

    def text(self) -> str:
        """The value as a ``--set`` value."""
        return repr(float(self.value)) if isinstance(self.value, (int, float)) else str(self.value).strip()


def read_set_file(path: str | Path, code_file: str = "S001", code_value: str = "S011") -> list[SetEntry]:
    """The entries of an overrides file, in order. ``code_file`` for a file that is not YAML or
    has no ``set:`` mapping, ``code_value`` for an entry that is not a number or a quantity."""
    p = Path(path)
    if not p.exists():
        raise UserError("E092", f"overrides file not found: {path}", "check the path")
    src = load_located(p, code_file)
    d = src.data
    if not isinstance(d, dict) or not isinstance(d.get("set"), dict):
        raise src.error(code_file, ("set",) if isinstance(d, dict) and "set" in d else (),
                        "an overrides file is a mapping with a `set:` mapping of NAME: VALUE",
                        'e.g.\nset:\n  "npg.extensor.T1.tau": "0.2 s"')
    out = []
    for k, v in d["set"].items():
        if isinstance(v, bool) or not isinstance(v, (int, float, str)):
            raise src.error(code_value, ("set", k), f"{k}: expected a number or a quantity such as '120 ms'")
        out.append(SetEntry(str(k), v, src))
    return out
