"""Frozen.builder(): a record built without validation is the record validation builds
(equal, same hash, same JSON, same fields set, immutable), for every model class, and the
front end's symbols round-trip through the model's JSON."""
from __future__ import annotations

import pytest
from pydantic import ValidationError

from npgdsl import model as M
from npgdsl.frontend import check_files
from npgdsl.units import Dim


def test_a_built_symbol_is_the_validated_one():
    span = M.Span(path="a.circuit", line=3, col=5, end_line=3, end_col=9)
    default = M.Binary(op="*", left=M.Num(value=2.0), right=M.Ref(name="x.tau", role="symbol"))
    fields = dict(name="x.gain", dim=Dim(m=0, kg=0, s=-1), default=default, origin="neuron_param",
                  span=span, doc="the gain")
    built = M.Symbol.builder()(*fields.values())
    valid = M.Symbol(**fields)
    assert built == valid and hash(built) == hash(valid)
    assert built.model_dump_json() == valid.model_dump_json()
    assert built.model_fields_set == valid.model_fields_set
    assert list(built.__dict__) == list(valid.__dict__)
    with pytest.raises(ValidationError):
        built.name = "y"  # frozen like any record


def test_the_builder_takes_every_field_in_order():
    build = M.Span.builder()
    with pytest.raises(TypeError, match="missing 2 required positional arguments"):
        build("a.circuit", 1, 2)
    s = build("a.circuit", 1, 2, None, None)
    assert s == M.Span(path="a.circuit", line=1, col=2)


def test_the_checked_model_of_the_cat_survives_its_json():
    res = check_files(["circuits/cat.circuit"])
    assert res.ok
    m = res.models[0]
    back = M.CheckedModel.model_validate_json(m.model_dump_json())  # validates every built record
    assert back == m
