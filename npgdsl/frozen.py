"""The base of every immutable record of the checked model (pydantic v2, frozen, no extra
fields, inf and NaN serialised as strings)."""
from __future__ import annotations

from pydantic import BaseModel, ConfigDict


class Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", ser_json_inf_nan="strings")
