"""The base of every immutable record of the checked model (pydantic v2, frozen, no extra
fields, inf and NaN serialised as strings).

The passes build hundreds of thousands of records for a large circuit, every field made by
the pass itself. ``Frozen.builder()`` gives them a constructor without validation:
``build(v1, v2, ...)`` (every field, in declaration order) is the same object as
``cls(f1=v1, f2=v2, ...)`` (equal, same hash,
same ``model_dump`` and fields set) in about half the time. A model read from JSON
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
        validation: the caller guarantees each value's type."""
        order = tuple(cls.model_fields)
        fields_set = frozenset(order)
        n = len(order)

        def build(*values: Any):
            if len(values) != n:
                raise TypeError(f"{cls.__name__}: {n} fields {order}, got {len(values)} values")
            obj = _NEW(cls)
            _SET(obj, "__dict__", dict(zip(order, values)))
            _SET(obj, "__pydantic_fields_set__", set(fields_set))
            _SET(obj, "__pydantic_extra__", None)
            _SET(obj, "__pydantic_private__", None)
            return obj

        build.__qualname__ = build.__name__ = f"build_{cls.__name__}"
        return build
