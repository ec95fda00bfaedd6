"""Where the files the package needs at run time live.

In a source checkout they are the top-level ``grammar/``, ``codegen/`` and
``circuits/`` folders; in an installed wheel they are shipped as
``npgdsl/_data/...`` (see ``pyproject.toml``). One function finds either. The user
cache's folder is found here too (:func:`cache_dir`).
"""
from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path

_PKG = Path(__file__).resolve().parent


@lru_cache(maxsize=None)
def data_dir(name: str) -> Path:
    """The folder ``grammar``, ``codegen`` or ``circuits``."""
    shipped = _PKG / "_data" / name
    if shipped.is_dir():
        return shipped
    source = _PKG.parent / name
    if source.is_dir():
        return source
    raise FileNotFoundError(f"npgdsl data folder {name!r} not found (looked in {shipped} and {source})")


def grammar_path() -> Path:
    return data_dir("grammar") / "npgdsl.lark"


def codegen_dir() -> Path:
    return data_dir("codegen")


def circuits_dir() -> Path:
    return data_dir("circuits")


def cache_dir() -> Path:
    """The user cache: kernels, parser tables, syntax trees, check results (``NPGDSL_CACHE``,
    else ``$XDG_CACHE_HOME/npgdsl``, else ``~/.cache/npgdsl``)."""
    env = os.environ.get("NPGDSL_CACHE")
    if env:
        return Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base).expanduser() / "npgdsl"
