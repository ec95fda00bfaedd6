"""The base of every immutable record of the checked model (pydantic v2, frozen, no extra
fields, inf and NaN serialised as strings).

The passes build hundreds of thousands of records for a large circuit, every field made by
the pass itself. ``Frozen.builder()`` gives them a constructor without validation:
``build(v1, v2, ...)`` (every field, in declaration order) is the same object as
``cls(f1=v1, f2=v2, ...)`` (equal, same hash, same ``model_dump`` and fields set) in about
half the time; its text is generated once per class. A model read from JSON
(``model_validate_json``) is validated as a whole, as before.
"""
from __future__ import annotations

from typing import Any, Callable

from pydantic import BaseModel, ConfigDict

_SET = object.__setattr__
_NEW = object.__new__


class Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", ser_json_inf_nan="strings", defer_build=True)

    @classmethod
    def builder(cls) -> Callable[..., Any]:
        """A constructor taking every field positionally, in the model's field order, without
        validation: the caller guarantees each value's type. (Its text is made once per class,
        with one argument per field: a fixed signature is twice as fast as ``*values``.)"""
        order = tuple(cls.model_fields)
        if not all(name.isidentifier() and not name.startswith("_") for name in order):
            raise TypeError(f"{cls.__name__}: a field name that cannot be an argument")
        args = ", ".join(order)
        items = ", ".join(f"{name!r}: {name}" for name in order)
        text = (f"def build_{cls.__name__}({args}):\n"
                f"    obj = _NEW(cls)\n"
                f"    _SET(obj, '__dict__', {{{items}}})\n"
                f"    _SET(obj, '__pydantic_fields_set__', set(fields_set))\n"
                f"    _SET(obj, '__pydantic_extra__', None)\n"
                f"    _SET(obj, '__pydantic_private__', None)\n"
                f"    return obj\n")
        scope = {"_NEW": _NEW, "_SET": _SET, "cls": cls, "fields_set": frozenset(order)}
        exec(compile(text, f"<builder of {cls.__name__}>", "exec"), scope)  # noqa: S102 - our own text
        return scope[f"build_{cls.__name__}"]
