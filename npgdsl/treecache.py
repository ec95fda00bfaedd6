"""Parsed files kept in the user cache, so a file that has not changed is not lexed and
parsed again (the standard library's files, on every check).

One entry per file path (``syntax/<hash of the path and the code>.marshal`` in
``resources.cache_dir()``), overwritten when the file changes: the cache holds one tree per
file ever checked, not one per edit. An entry holds a sha256 of the file's text, the
tree, and a sha256 of the whole payload; it is used only when both match, and it is
written only for a file that parsed without a diagnostic and is at most
``MAX_CACHED_CHARS`` long (a generated 100 k-neuron file would cost more to store than to
parse once). The key covers the grammar and the code that builds trees (``syntax.py``, ``parser.py``,
``units.py``, ``model.py``, ``frozen.py`` and this file), lark's version and the Python version: a change
to any of them makes every entry a miss.

The tree is stored with :mod:`marshal` (plain tuples, strings and numbers; loading runs no
code) in a tagged form that only this module's decoder reads back, into the syntax
classes of ``npgdsl.syntax`` and ``model.Span``, nothing else. Any failure -- no cache
folder, a read-only or full disk, a truncated or foreign file -- is a miss: the file is
parsed as it would be without a cache.
"""
from __future__ import annotations

import dataclasses
import hashlib
import importlib.util
import marshal
import sys
from pathlib import Path
from typing import Any

MAGIC = b"npgdsl-syntax-tree 1\n"
MAX_CACHED_CHARS = 200_000
_CODE = ("syntax.py", "parser.py", "units.py", "model.py", "frozen.py", "treecache.py")

# tags of the encoded form (every tuple of the encoding is tagged; scalars are themselves)
_TUPLE, _LIST, _NODE, _SPAN = 0, 1, 2, 3

_code_key: str | None = None
_classes: dict[str, type] | None = None


class _NotCacheable(Exception):
    pass


def _code() -> str:
    global _code_key
    if _code_key is None:
        from .resources import grammar_path

        h = hashlib.sha256(MAGIC)
        h.update(grammar_path().read_bytes())
        here = Path(__file__).resolve().parent
        for name in _CODE:
            h.update(b"\0" + (here / name).read_bytes())
        h.update(f"{sys.version_info[0]}.{sys.version_info[1]} {marshal.version}".encode())
        lark_init = importlib.util.find_spec("lark").origin  # its version, without importing lark
        h.update(b"\0" + Path(lark_init).read_bytes())
        _code_key = h.hexdigest()
    return _code_key


def _entry(path: str) -> Path:
    from .resources import cache_dir

    key = hashlib.sha256((_code() + "\0" + path).encode("utf-8", "surrogatepass")).hexdigest()[:32]
    return cache_dir() / "syntax" / f"{key}.marshal"


def _syntax_classes() -> dict[str, type]:
    global _classes
    if _classes is None:
        from . import syntax

        _classes = {name: obj for name, obj in vars(syntax).items()
                    if isinstance(obj, type) and dataclasses.is_dataclass(obj) and obj.__module__ == syntax.__name__}
    return _classes


def _encode(o: Any) -> Any:
    t = type(o)
    if t is str or t is float or t is int or t is bool or o is None:
        return o
    if t is tuple:
        return (_TUPLE, tuple(_encode(x) for x in o))
    if t is list:
        return (_LIST, tuple(_encode(x) for x in o))
    from .model import Span

    if t is Span:
        return (_SPAN, o.path, o.line, o.col, o.end_line, o.end_col)
    if dataclasses.is_dataclass(o) and _syntax_classes().get(t.__name__) is t:
        return (_NODE, t.__name__, tuple(_encode(getattr(o, f.name)) for f in dataclasses.fields(o)))
    raise _NotCacheable(t.__name__)  # e.g. a lark Token left in a tree: parse it every time


def _decoder():
    from .model import Span

    classes = _syntax_classes()
    fields = {name: tuple(f.name for f in dataclasses.fields(c)) for name, c in classes.items()}
    span = Span.builder()
    new = object.__new__
    setattr_ = object.__setattr__

    def dec(o: Any) -> Any:
        if type(o) is not tuple:
            return o
        tag = o[0]
        if tag == _NODE:
            cls = classes[o[1]]
            obj = new(cls)
            setattr_(obj, "__dict__", dict(zip(fields[o[1]], [dec(x) for x in o[2]])))
            return obj
        if tag == _SPAN:
            return span(*o[1:])
        if tag == _TUPLE:
            return tuple(dec(x) for x in o[1])
        if tag == _LIST:
            return [dec(x) for x in o[1]]
        raise ValueError(f"tag {tag!r}")

    return dec


def load(text: str, path: str):
    """The tree cached for ``path`` if its text is ``text``, else None."""
    if len(text) > MAX_CACHED_CHARS:
        return None
    from .io.sealed import read_sealed

    entry = read_sealed(_entry(path), MAGIC)
    try:
        text_hash, encoded = entry
        if text_hash != hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest():
            return None
        return _decoder()(encoded)
    except Exception:  # noqa: BLE001 - a missing, stale or foreign entry is a miss
        return None


def store(text: str, path: str, tree) -> None:
    """Keep ``tree`` (the parse of ``text`` at ``path``) for the next process; never fails."""
    if len(text) > MAX_CACHED_CHARS:
        return
    try:
        encoded = _encode(tree)
    except Exception:  # noqa: BLE001 - _NotCacheable, or a tree too deep to encode: parse next time
        return
    from .io.sealed import write_sealed

    write_sealed(_entry(path), MAGIC, (hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest(), encoded))
