"""The LALR parser of ``grammar/npgdsl.lark``, built once and kept in the user cache.

Building the parser (reading the grammar, computing the LALR tables) costs about as much as
checking a whole circuit, so the tables are stored in the cache folder (``resources.cache_dir()``)
as ``lark_<key>.marshal``, where the key is a hash over the grammar text, the parser options
and the lark and Python versions. The file holds lark's own serialisation of the parser
(``Lark.memo_serialize``: plain dicts, lists and strings, the data lark's standalone
generator embeds), written with :mod:`marshal` -- not pickle: loading it runs no code -- and
a sha256 of that payload, so a truncated or altered file is noticed and rebuilt.

Any failure (no cache folder, a read-only or full disk, a corrupt file) only costs the build:
the parser is then built from the grammar as before (an installed wheel in a read-only
location works the same way).
"""
from __future__ import annotations

import hashlib
import marshal
import sys
from pathlib import Path

MAGIC = b"npgdsl-lark-parser 1\n"


def _key(grammar: str, options: dict) -> str:
    import lark

    h = hashlib.sha256()
    for part in (grammar, repr(sorted(options.items())), lark.__version__, f"{sys.version_info[0]}.{sys.version_info[1]}",
                 str(marshal.version)):
        h.update(part.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()[:24]


def cache_file(grammar: str, options: dict) -> Path:
    from .resources import cache_dir

    return cache_dir() / f"lark_{_key(grammar, options)}.marshal"


def _read(path: Path):
    from lark import Lark

    from .io.sealed import read_sealed

    data = read_sealed(path, MAGIC)
    if data is None:
        return None
    try:
        return Lark.__new__(Lark)._load(data)
    except Exception:  # noqa: BLE001 - a stale or foreign file: rebuild
        return None


def _write(path: Path, parser) -> None:
    """Keep the parser's tables; a read-only or unusable cache: the next process builds it again."""
    from lark.grammar import Rule
    from lark.lexer import TerminalDef

    from .io.sealed import write_sealed

    data, memo = parser.memo_serialize([TerminalDef, Rule])
    write_sealed(path, MAGIC, {"data": data, "memo": memo})


def cached_parser(grammar: str, **options):
    """``Lark(grammar, **options)`` (LALR), from the cache when it holds this grammar's tables."""
    from lark import Lark

    try:
        path = cache_file(grammar, options)
    except Exception:  # noqa: BLE001 - no usable cache location
        path = None
    if path is not None:
        p = _read(path)
        if p is not None:
            return p
    p = Lark(grammar, **options)
    if path is not None:
        _write(path, p)
    return p
