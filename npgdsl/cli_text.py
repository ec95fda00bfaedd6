"""Command-line values that are text (or flags), handed to the commands without pydantic.

typer 0.29 (pinned: ``pyproject.toml``) turns every value click parsed into the annotated
type through a pydantic ``TypeAdapter``, built on the parameter's first use. For a value
annotated ``str``, ``Optional[str]`` or ``list[str]``, a flag's ``bool``, or a number left at
its default, there is nothing to turn: click gives text, the flag's bool or the default
already, and the adapter only checks that it is (and makes a list of a tuple). Building
the first adapter imports pydantic's schema machinery: 0.1-0.15 s of every ``npgc check``,
more than the check of an unchanged circuit itself (``npgdsl.checkcache``).

:func:`install` makes typer hand such values over as they are (a list for ``list[str]``),
and leaves every other value and annotation (numbers, paths, choices, files) to typer's own
adapters.
It wraps ``typer.core.build_runtime_param``, a name of typer's internals: it does so only on
the typer version it was written for (``TYPER_VERSION``) and only if those names are there;
on any other version typer runs as it is (slower to start, the same values).
``tests/test_cli_text.py`` checks that it is installed on the pinned version and that the
commands receive the same values as through typer's adapters.
"""
from __future__ import annotations

import typing
from dataclasses import dataclass
from typing import Any

__all__ = ["install", "installed", "TYPER_VERSION"]

TYPER_VERSION = "0.29.3"
_SCALARS = {t.__name__: t for t in (str, bool, int, float)}
_installed = False


def _text_kind(annotation: Any) -> str | None:
    """'str', 'bool', 'int' or 'float' for that type (or Optional of it), 'list' for list[str]
    (or Optional of it), else None."""
    if annotation in _SCALARS.values():
        return annotation.__name__
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is list and args == (str,):
        return "list"
    if origin is typing.Union and len(args) == 2 and type(None) in args:
        other = args[0] if args[1] is type(None) else args[1]
        return _text_kind(other)
    return None


def install() -> bool:
    """Hand text values to the commands without an adapter; True if installed."""
    global _installed
    if _installed:
        return True
    try:
        import typer
        import typer.core as core
        from typer._coercion import RuntimeParam
        from typer._coercion import resolve_type_descriptor as resolve
    except ImportError:
        return False
    original = getattr(core, "build_runtime_param", None)
    if typer.__version__ != TYPER_VERSION or original is None or not hasattr(core._TyperParameter, "get_runtime_param"):
        return False

    @dataclass(frozen=True)
    class TextRuntimeParam(RuntimeParam):
        """A value that click gave as the annotation's type already (text, a tuple of texts,
        a flag's bool, a number's default within its bounds) is passed on as it is (a tuple
        of texts as a list); any other (a number typed on the command line) goes through
        typer's own coercion, built only then."""

        kind: str = "str"

        def _coerce_value(self, value: Any, param: Any, ctx: Any) -> Any:
            kind = self.kind
            if kind == "list":
                if isinstance(value, (list, tuple)) and all(type(v) is str for v in value):
                    return list(value)
            elif type(value) is _SCALARS.get(kind):
                if kind in ("str", "bool"):
                    return value
                lo, hi = self.parameter_info.min, self.parameter_info.max  # a number: its default
                if (lo is None or value >= lo) and (hi is None or value <= hi):
                    return value
            typer_own = original(resolve(self.annotation, self.parameter_info))
            return typer_own._coerce_value(value, param=param, ctx=ctx)

    def build_runtime_param(descriptor):
        kind = _text_kind(descriptor.annotation) if descriptor.file_annotation is None else None
        if kind is None:
            return original(descriptor)
        return TextRuntimeParam(parameter_info=descriptor.parameter_info, annotation=descriptor.annotation,
                                kind=kind)

    build_runtime_param.__wrapped__ = original
    core.build_runtime_param = build_runtime_param
    _installed = True
    return True


def installed() -> bool:
    return _installed
