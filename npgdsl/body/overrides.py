"""Body-file values as run parameters: ``body.<key path in the body file>``.

Every number of a body file can be overridden for one run, like a scenario parameter or a
circuit symbol (``npgc sim --set``, ``--set-file``, sweep and tuning files, a scenario's
``set_files``). The name is the value's key path in the body file, joined with dots, list
items by their index (the same key paths the body file's error messages print)::

    body.leg_types.hind.muscles.IP.fmax=50 N             # both hind legs (LH, RH)
    body.leg_types.hind.muscles.PB.natural_length.fraction=0.8
    body.leg_types.hind.joints.knee.soft.stiffness=0.2 N*m
    body.leg_types.hind.joints.hip.range.0=-95 deg       # range: [lower, upper]
    body.leg_types.fore.segments.hand.mass=0.02 kg
    body.leg_types.hind.muscles.Sol.curves.vmax=3        # a Brown constant of one muscle
    body.activation.rise=8 ms
    body.legs.LH.offset=4 cm

A value of a leg type changes every leg of that type: the body file has no per-leg muscle
values (a per-leg change needs a second leg type in the file). A value is settable as the
file states it: a muscle with ``natural_length: {fraction}`` takes ``natural_length.fraction``
(its L0 is derived from it), not ``l0``. Fields the schema defaults (a joint's ``stiffness``,
a muscle's ``lmax``, the Brown constants of ``curves``) are settable too; optional blocks the
file leaves out (a ``tendon``, a ``soft`` limit) are not.

Overrides are applied to the file's *data* and the whole file is validated again by the same
pydantic schema and resolver as ``load_body``: a value means exactly what the same value
written into the file means, units and ranges are checked by the schema, and derived values
(moment arms of triangle paths, PB's L0, inertias) follow. Errors are ``B054`` with a
did-you-mean (``npgdsl.body.scenario``).
"""
from __future__ import annotations

import copy
import dataclasses
import typing
from dataclasses import dataclass
from typing import Any, Annotated, Mapping, Union

from pydantic import BaseModel, ValidationError

from ..errors import UserError
from ..model import Dim
from ..units import DIMENSIONLESS
from . import muscles as MK
from .schema import SI, BodyFile, BodySpec, Muscle, resolve
from ..io.yamlsrc import Located, _data_path, suggest

__all__ = ["PREFIX", "BodyParam", "body_params", "apply_overrides", "is_body_name", "body_value", "relevance"]

PREFIX = "body."

# key -> the keys the file may give instead (exactly one of each group is stated)
_ALTERNATIVES = {"l0": "natural_length", "natural_length": "l0", "x_ref": "length_ref", "length_ref": "x_ref",
                 "length": "ratio", "ratio": "length"}


# numbers that are structure, not values: a joint's axis (every leg joint turns about +y)
_STRUCTURAL = frozenset({"axis"})


@dataclass(frozen=True)
class BodyParam:
    name: str  # "body.leg_types.hind.muscles.IP.fmax"
    keypath: tuple  # ("leg_types", "hind", "muscles", "IP", "fmax")
    dim: Dim
    what: str  # "a force", "an angle", ...
    value: float  # SI, as the file gives it (or the schema's default)
    stated: bool  # written in the file (False: a default of the schema)

    @property
    def angle(self) -> bool:
        return self.what == "an angle"

    @property
    def unit(self) -> str:
        """The SI unit a value is written with (``best.yaml``): angles in rad, masses in kg."""
        from ..units import MASS, format_dim, is_dimensionless
        from .schema import INERTIA

        if self.angle:
            return "rad"
        if self.dim == MASS:
            return "kg"
        if self.dim == INERTIA:
            return "kg*m^2"
        return "" if is_dimensionless(self.dim) else format_dim(self.dim)


def is_body_name(name: str) -> bool:
    return name.startswith(PREFIX)


# --------------------------------------------------------------------------
# The table of settable values
# --------------------------------------------------------------------------


def _unopt(tp):
    if typing.get_origin(tp) is Union:
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1:
            return args[0]
    return tp


def _qinfo(tp, metadata=()) -> tuple[Dim, str] | None:
    """(dimension, description) of a numeric field type, or None (names, flags, literals)."""
    for m in metadata:
        f = getattr(m, "func", None)
        if f is not None and hasattr(f, "dim"):
            return f.dim, f.what
    tp = _unopt(tp)
    if typing.get_origin(tp) is Annotated:
        base, *meta = typing.get_args(tp)
        return _qinfo(base, meta)
    if typing.get_origin(tp) is Union:
        for a in typing.get_args(tp):
            q = _qinfo(a)
            if q is not None:
                return q
        return None
    if tp is float:
        return DIMENSIONLESS, "a number"
    return None


def _brown_defaults(m: Muscle) -> dict[str, float]:
    fib = dict(MK.SLOW if m.fibre == "slow" else MK.FAST)
    fib.update(MK.PASSIVE)
    return fib


def _walk(cls, inst, data, kp: tuple, stated: bool, out: dict) -> None:
    def leaf(kp_, q, v, st):
        name = PREFIX + ".".join(str(k) for k in kp_)
        out[name] = BodyParam(name, kp_, q[0], q[1], float(v), st)

    for fname, finfo in cls.model_fields.items():
        val = getattr(inst, fname)
        if val is None or isinstance(val, (str, bool)) or fname in _STRUCTURAL:
            continue
        here = stated and isinstance(data, dict) and fname in data
        sub = data.get(fname) if isinstance(data, dict) else None
        ann = _unopt(finfo.annotation)
        fkp = kp + (fname,)
        if isinstance(val, BaseModel):
            _walk(type(val), val, sub, fkp, here, out)
        elif isinstance(val, dict):
            args = typing.get_args(ann)
            vt = args[1] if len(args) == 2 else None
            if cls is Muscle and fname == "curves":
                for k, v in sorted({**_brown_defaults(inst), **val}.items()):
                    leaf(fkp + (k,), (DIMENSIONLESS, "a number"), v, here and isinstance(sub, dict) and k in sub)
                continue
            for k, v in val.items():
                sd = sub.get(k) if isinstance(sub, dict) else None
                st = here and isinstance(sub, dict) and k in sub
                if isinstance(v, BaseModel):
                    _walk(type(v), v, sd, fkp + (k,), st, out)
                elif isinstance(v, float):
                    q = _qinfo(vt)
                    if q is not None:
                        leaf(fkp + (k,), q, v, st)
        elif isinstance(val, tuple):
            args = [a for a in typing.get_args(ann) if a is not Ellipsis]
            for i, v in enumerate(val):
                if isinstance(v, float):
                    q = _qinfo(args[min(i, len(args) - 1)]) if args else None
                    if q is not None:
                        leaf(fkp + (i,), q, v, here)
        elif isinstance(val, float):
            q = _qinfo(finfo.annotation, finfo.metadata)
            if q is not None:
                leaf(fkp, q, val, here)


def body_params(body: BodySpec) -> dict[str, BodyParam]:
    """Every settable value of the body's file: name -> :class:`BodyParam` (values of ``body``)."""
    cached = getattr(body, "_params", None)
    if cached is not None:
        return cached
    bf = body.file
    if bf is None:  # a BodySpec built by hand (tests): validate its file's data again
        bf = BodyFile.model_validate(body.source.data)
    out: dict[str, BodyParam] = {}
    _walk(BodyFile, bf, body.source.data, (), True, out)
    object.__setattr__(body, "_params", out)
    return out


def _get(obj, kp: tuple):
    for k in kp:
        if isinstance(obj, BaseModel):
            obj = getattr(obj, k)
        elif isinstance(obj, dict):
            obj = obj[k]
        else:
            obj = obj[int(k)]
    return obj


def body_value(body: BodySpec, name: str) -> float:
    """The SI value of ``body.<key path>`` in ``body`` (with its overrides)."""
    p = body_params(body.base or body)[name]
    if p.keypath[-2:-1] == ("curves",):
        m = _get(body.file, p.keypath[:-2])
        return float({**_brown_defaults(m), **m.curves}[p.keypath[-1]])
    return float(_get(body.file, p.keypath))


# --------------------------------------------------------------------------
# Which values matter to a scenario
# --------------------------------------------------------------------------

SHADOWED = {("trunk", "mass"): "trunk_mass", ("trunk", "com"): "trunk_com", ("ground", "friction"): "friction"}


def relevance(p: BodyParam, body: BodySpec, legs, root: str, support, scenario_params) -> tuple[str, str] | None:
    """Why ``p`` has no effect in a scenario with these legs, root and parameters, as
    (message, hint), or None when it has one."""
    kp = p.keypath
    bf = body.file
    types = {body.legs[l].type: None for l in legs}
    legs_s = ", ".join(legs)
    if kp[0] == "leg_types" and kp[1] not in types:
        return (f"no leg of type '{kp[1]}' in this scenario (its legs: {legs_s})",
                f"the scenario's leg types: {', '.join(types)}")
    if kp[0] == "legs" and kp[1] not in legs:
        return f"leg '{kp[1]}' is not in this scenario (its legs: {legs_s})", None
    if kp[:2] in SHADOWED and SHADOWED[kp[:2]] in scenario_params:
        sp = SHADOWED[kp[:2]]
        return (f"the scenario sets '{sp}', which replaces {PREFIX}{'.'.join(kp[:2])}",
                f"set the scenario parameter instead: --set {sp}=...")
    if kp[0] == "activation":
        used = any(lt.activation is None and any(m.activation is None for m in lt.muscles.values())
                   for t, lt in bf.leg_types.items() if t in types)
        if not used:
            return ("every muscle of this scenario's legs takes its activation from its leg type or its own "
                    "`activation`", f"e.g. {PREFIX}leg_types.<type>.activation.rise")
    if kp[0] == "leg_types" and kp[2] == "activation":
        lt = bf.leg_types[kp[1]]
        if not any(m.activation is None for m in lt.muscles.values()):
            return f"every muscle of leg type '{kp[1]}' has its own `activation`", None
    if kp[0] == "girdles":
        legs_at = {bf.leg_types[t].girdle for t in types}
        support_at = bf.supports[support].at if root == "support" and support in bf.supports else None
        if kp[1] not in legs_at and kp[1] != support_at:
            return f"girdle '{kp[1]}' carries no leg and no support of this scenario", None
        if kp[1] not in legs_at and kp[2] != "x":
            return (f"girdle '{kp[1]}' carries only the support of this scenario, whose pivot is on the trunk "
                    f"axis at the girdle's x", f"{PREFIX}girdles.{kp[1]}.x")
    return None


# --------------------------------------------------------------------------
# Applying overrides
# --------------------------------------------------------------------------


def _unknown(name: str, table: Mapping[str, BodyParam], body: BodySpec, given: str = "--set") -> UserError:
    parts = name[len(PREFIX):].split(".") if name.startswith(PREFIX) else name.split(".")
    bf = body.file
    hint = None
    # a leg instance instead of its leg type: body.legs.LH.muscles.IP.fmax / body.LH.muscles...
    leg = parts[1] if parts[:1] == ["legs"] and len(parts) > 2 else (parts[0] if parts and parts[0] in bf.legs else None)
    if leg in bf.legs and not (parts[:1] == ["legs"] and len(parts) == 3):
        rest = parts[2:] if parts[:1] == ["legs"] else parts[1:]
        t = bf.legs[leg].type
        same = [l for l, lg in bf.legs.items() if lg.type == t]
        cand = f"{PREFIX}leg_types.{t}.{'.'.join(rest)}"
        hint = (f"muscles, joints and segments belong to leg types: {cand} (changes {', '.join(same)})"
                if cand in table else f"the values of leg {leg} are those of its leg type '{t}': {PREFIX}leg_types.{t}.*")
    if hint is None and len(parts) >= 2:
        # a key the file does not state: `l0` of a muscle given by `natural_length`, the `ratio`
        # of a tendon the muscle does not have
        obj, i = bf, 0
        while i < len(parts) and obj is not None:
            k = parts[i]
            if isinstance(obj, BaseModel) and k in type(obj).model_fields:
                nxt = getattr(obj, k)
            elif isinstance(obj, dict) and k in obj:
                nxt = obj[k]
            else:
                break
            if nxt is None:
                where = ".".join(parts[:i]) or "(top level)"
                alt = _ALTERNATIVES.get(k)
                if alt is not None and getattr(obj, alt, None) is not None:
                    opts = [n for n in table if n.startswith(f"{PREFIX}{'.'.join(parts[:i])}.{alt}")]
                    hint = (f"the body file gives '{alt}' there, not '{k}' (a value is settable as the file "
                            f"states it): {', '.join(opts)}")
                else:
                    hint = f"the body file gives no '{k}' at '{where}'; add it to the body file to vary it"
                break
            obj, i = nxt, i + 1
    if hint is None:
        hint = suggest(name, table) or "`npgc sim SCENARIO --list-params --filter body.` lists them"
    return UserError("B054", f"{given} {name}".strip() + f": unknown body parameter (no such value in {body.path})", hint)


def _put(data: dict, kp: tuple, value, defaults: BodyFile) -> None:
    d = data
    for i, k in enumerate(kp[:-1]):
        nxt = kp[i + 1]
        if isinstance(d, list):
            d = d[int(k)]
            continue
        if k not in d or d[k] is None:
            if isinstance(nxt, int):  # a list the file leaves to its default (e.g. an axis)
                d[k] = [SI(x) for x in _get(defaults, kp[: i + 1])]
            else:
                d[k] = {}
        d = d[k]
    last = kp[-1]
    if isinstance(d, list):
        d[int(last)] = value
    else:
        d[last] = value


def _show(v) -> str:
    return f"{float(v)!r} (SI)" if isinstance(v, SI) else str(v)


def apply_overrides(body: BodySpec, values: Mapping[str, Any], given: str = "--set") -> BodySpec:
    """A new BodySpec: ``body`` with ``values`` (``body.<key path>`` -> a value as the file
    would write it, ``"50 N"``, or an :class:`~npgdsl.body.schema.SI` float) applied on top
    of the overrides ``body`` already has. Raises ``UserError`` B054."""
    base = body.base or body
    table = body_params(base)
    for n in values:
        if n not in table:
            raise _unknown(n, table, base, given)
    merged: dict[str, Any] = {n: SI(v) for n, v in body.overrides.items()}
    merged.update(values)
    if not merged:
        return base
    data = copy.deepcopy(base.source.data)
    for n, v in merged.items():
        _put(data, table[n].keypath, v, base.file)
    try:
        bf = BodyFile.model_validate(data)
    except ValidationError as e:
        err = next((x for x in e.errors()), None)
        kp = _data_path(data, tuple(err["loc"])) if err else ()
        cands = [n for n in values] + [n for n in merged if n not in values]
        name = next((n for n in cands if table[n].keypath[: len(kp)] == kp or kp[: len(table[n].keypath)] == table[n].keypath),
                    cands[0])
        msg = (err or {}).get("msg", "bad value")
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        p = table[name]
        hint = None
        if "expected" in msg or "unit" in msg or "number" in msg:
            hint = f"{name} is {p.what}" + (" (write 'deg' or 'rad')" if p.angle else
                                           (f", e.g. '{float(p.value):.4g} {p.unit}'" if p.unit else ""))
        raise UserError("B054", f"{given} {name}={_show(merged[name])}".strip() + f": {msg}", hint) from None
    src = Located(base.source.path, data, base.source.marks, base.source.key_marks, base.source.files)
    try:
        spec = resolve(bf, src)
    except UserError as e:
        shown = ", ".join(f"{n}={_show(v)}" for n, v in values.items()) or ", ".join(merged)
        msg = e.message.split(": at ", 1)[-1]
        raise UserError("B054", f"{given} {shown}".strip() + f": the body does not accept it: at {msg}", e.hint) from None
    out = dataclasses.replace(spec, base=base)
    return dataclasses.replace(out, overrides={n: body_value(out, n) for n in merged})
