"""The names of the parameter namespace that are not circuit symbols: a run's scenario
parameters, per-leg start values and body values (``body.<key path>``).

A name given to ``--set``, a scenario's or circuit's ``set`` file or a sweep is one of
* a circuit symbol (``npgdsl.lang.symbols``: every ``param``, neuron parameter and weight);
* a scenario parameter (:data:`PARAMS`), or a per-leg start value (:data:`LEG_PARAM_RE`);
* a body value (``body.`` + the key path of the body file).

This module is the table of the last two kinds that the language, the body and the CLI
share; it imports nothing of the project but the units.
"""
from __future__ import annotations

import re
from collections.abc import Iterable

from .model import Dim
from .units import ANGULAR_SPEED, DIMENSIONLESS, FORCE, LENGTH, LIN_DAMPING, MASS, SPEED, TIME

__all__ = ["PARAMS", "LEG_PARAM_RE", "BODY_PREFIX", "run_parameter_kind"]

ANGLE = DIMENSIONLESS
BODY_PREFIX = "body."

# name -> (dimension, description). Per-leg names are patterns (see _leg_param).
PARAMS: dict[str, tuple[Dim, str]] = {
    "dt": (TIME, "physics (and controller) time step"),
    "duration": (TIME, "simulated time"),
    "record_dt": (TIME, "trace sampling interval (a multiple of dt)"),
    "support_height": (LENGTH, "height of the support pivot above the ground"),
    "support_damping": (LIN_DAMPING, "implicit viscous damping on the support's forward progression"),
    "push": (FORCE, "constant forward force on the support slider"),
    "start_speed": (SPEED, "initial forward speed"),
    "start_pitch": (ANGLE, "initial trunk pitch (+ = front end lower)"),
    "start_height": (LENGTH, "free: initial height of the trunk centre (0 = stand on the lowest foot)"),
    "start_roll": (ANGLE, "free: initial trunk roll (+ = left side up)"),
    "start_yaw": (ANGLE, "free: initial heading (+ = turned left); the start speeds are along and across it"),
    "start_lateral_speed": (SPEED, "free: initial speed across the heading (+ = to the left)"),
    "start_vertical_speed": (SPEED, "free: initial vertical speed (+ = up)"),
    "start_omega_x": (ANGULAR_SPEED, "free: initial angular velocity of the trunk about its own x axis (roll)"),
    "start_omega_y": (ANGULAR_SPEED, "initial angular velocity of the trunk about its own y axis (pitch; a support rig: its pitch joint's speed)"),
    "start_omega_z": (ANGULAR_SPEED, "free: initial angular velocity of the trunk about its own z axis (yaw)"),
    "trunk_mass": (MASS, "trunk mass (a half body carries its share)"),
    "trunk_com": (LENGTH, "forward offset of the trunk COM from the box centre"),
    "friction": (DIMENSIONLESS, "friction coefficient of feet and ground"),
    "fmax_scale": (DIMENSIONLESS, "factor on every muscle's maximal force"),
    "max_joint_speed": (ANGULAR_SPEED, "divergence bound on |dq| of the leg joints"),
    "stop_height": (LENGTH, "the run ends once a girdle's joint line is below this height (0: never; a fallen body)"),
    "stop_tilt": (ANGLE, "the run ends once the trunk's |roll| or |pitch| is above this angle (0: never; a body on its side)"),
    "activation_init": (DIMENSIONLESS, "initial activation of every muscle"),
    "solve_feet": (DIMENSIONLESS, "1: adjust each leg's 'solve' joint to put its foot at <leg>.foot_height; 0: angles as given"),
}
# the values a scenario parameter may take (op, bound in SI); a value outside is B052/B054
DOMAINS: dict[str, tuple[tuple[str, float], ...]] = {
    "dt": ((">", 0.0), ("<=", 0.01)),  # 10 ms: coarser steps leave the muscles and contacts unresolved
    "duration": ((">", 0.0),),
    "record_dt": ((">", 0.0),),
    "support_height": ((">", 0.0),),
    "support_damping": ((">=", 0.0),),
    "trunk_mass": ((">", 0.0),),
    "friction": ((">=", 0.0),),
    "fmax_scale": ((">=", 0.0),),
    "max_joint_speed": ((">", 0.0),),
    "stop_height": ((">=", 0.0),),
    "stop_tilt": ((">=", 0.0),),
    "activation_init": ((">=", 0.0), ("<=", 1.0)),
    "*.activation": ((">=", 0.0), ("<=", 1.0)),
    "*.foot_still": ((">=", 0.0), ("<=", 1.0)),
}
_HOLDS = {"<": lambda v, b: v < b, "<=": lambda v, b: v <= b, ">": lambda v, b: v > b, ">=": lambda v, b: v >= b}


def outside_domain(name: str, value: float) -> str | None:
    """Why ``value`` is not a value scenario parameter ``name`` may take, or None."""
    import math

    if not math.isfinite(value):
        return f"{value!r} is not a finite number"
    for op, bound in DOMAINS.get(name, DOMAINS.get("*." + name.rsplit(".", 1)[-1], ())):
        if not _HOLDS[op](value, bound):
            return f"must be {op} {bound:g} (SI), got {value:g}"
    return None


LEG_PARAM_RE = re.compile(r"^(?P<leg>[A-Za-z0-9_]+)\.(?P<joint>[A-Za-z0-9_]+)(?:\.(?P<what>speed|activation))?$")


def run_parameter_kind(name: str, legs: Iterable[str]) -> str | None:
    """What a name that is no circuit symbol is, if it is a scenario or body parameter."""
    if name.startswith(BODY_PREFIX):
        return "a body value"
    if name in PARAMS:
        return "a scenario parameter"
    m = LEG_PARAM_RE.match(name)
    if m and m.group("leg") in set(legs):
        return "a scenario parameter (a start angle, speed or muscle activation)"
    return None


# --------------------------------------------------------------------------
# The namespace of one target: every name `--set`, `--list-params`, a scenario's or circuit's
# `set` file, a sweep and a tuning run may set, with its dimension and current value.
# --------------------------------------------------------------------------

import fnmatch  # noqa: E402
from dataclasses import dataclass, field  # noqa: E402
from typing import Any  # noqa: E402

ORIGINS = ("circuit", "scenario", "body", "run")


@dataclass(frozen=True)
class Param:
    name: str
    origin: str  # "circuit" | "scenario" | "body" | "run"
    dim: Dim
    default: float | None  # SI: the value before this run's overrides
    doc: str = ""
    unit: str | None = None  # the SI unit a value is written with (None: from dim)
    symbol_origin: str = ""  # circuit symbols: param, module_param, neuron_param, weight, init


@dataclass
class Values:
    """SI values by origin, as one run takes them (later assignments win)."""

    circuit: dict[str, float] = field(default_factory=dict)
    scenario: dict[str, float] = field(default_factory=dict)  # scenario parameters and body values
    run: dict[str, float] = field(default_factory=dict)  # dt of a run without a body
    texts: dict[str, str] = field(default_factory=dict)  # name -> what the user wrote

    def all(self) -> dict[str, float]:
        return {**self.circuit, **self.scenario, **self.run}


class Namespace:
    """The parameters of a target: its circuit's symbols, its scenario's parameters and body
    values (a body scenario), and the run's own (``dt`` without a body). One typed table for
    ``npgc sim``, ``--list-params``, sweeps, tuning and the scenario files.

    ``model`` is a CheckedModel, ``scenario`` a ``npgdsl.body.scenario.Scenario`` (used
    through its methods; this module imports nothing of the body)."""

    def __init__(self, model=None, scenario=None, run_dt: float | None = None):
        from .lang.symbols import evaluate_symbols, symbol_table

        self.model, self.scenario = model, scenario
        self.params: dict[str, Param] = {}
        self._symbols = symbol_table(model) if model is not None else {}
        self.base_circuit: dict[str, float] = (scenario.circuit_overrides(model)
                                               if scenario is not None and model is not None else {})
        if model is not None:
            values = evaluate_symbols(model, self.base_circuit)
            for s in model.symbols:
                self.params[s.name] = Param(s.name, "circuit", s.dim, values.get(s.name),
                                            (s.doc or "").strip(), None, s.origin)
        if scenario is not None:
            names = set(scenario.params) | set(PARAMS)
            for leg in scenario.legs:
                for j in scenario.body.legs[leg].joints:
                    names |= {f"{leg}.{j.short}", f"{leg}.{j.short}.speed"}
                names |= {f"{leg}.foot_height", f"{leg}.foot_still"}
                names |= {f"{leg}.{m.short}.activation" for m in scenario.body.legs[leg].muscles}
            for n in sorted(names):
                if n in self.params:
                    continue
                dim = scenario.param_dim(n)
                if dim is None:
                    continue
                doc = PARAMS[n][1] if n in PARAMS else ""
                self.params[n] = Param(n, "scenario", dim, scenario.params.get(n), doc)
            for bp in scenario.body_parameters():
                self.params[bp.name] = Param(bp.name, "body", bp.dim, bp.value,
                                             bp.what + ("" if bp.stated else ", default"), bp.unit)
        elif run_dt is not None:
            from .units import TIME as _TIME

            self.params["dt"] = Param("dt", "run", _TIME, run_dt, "time step of the run without a body")

    # ---------------------------------------------------------------- names
    def __contains__(self, name: str) -> bool:
        return name in self.params

    def __getitem__(self, name: str) -> Param:
        return self.params[name]

    def __iter__(self):
        return iter(self.params)

    def names(self, pattern: str, where: str = "--set") -> list[str]:
        """The names ``pattern`` stands for: itself, or every name a glob (``*.tau_a``) matches.
        An unknown name or a glob that matches nothing is E090 with a suggestion."""
        from .diagnostics import did_you_mean
        from .errors import UserError

        if pattern in self.params:
            return [pattern]
        if any(c in pattern for c in "*?["):
            hits = [n for n in self.params if fnmatch.fnmatchcase(n, pattern)]
            if hits:
                return hits
            raise UserError("E090", f"{where} {pattern}: the pattern matches no parameter of {self.what()}",
                            f"`npgc sim ... --list-params --filter '{pattern}'` lists what it would match")
        if pattern.startswith(BODY_PREFIX) and self.scenario is not None:
            self.scenario.with_overrides({pattern: 0}, where=where)  # the body's own words (B054)
        raise UserError("E090", f"{where} {pattern}: neither a parameter of {self.what()}",
                        did_you_mean(pattern, self.params) or "`npgc sim TARGET --list-params` lists them")

    def what(self) -> str:
        parts = []
        if self.model is not None:
            parts.append(f"circuit {self.model.name}")
        if self.scenario is not None:
            parts.append(f"scenario {self.scenario.name}")
        return " nor of ".join(parts) or "this target"

    # ---------------------------------------------------------------- values
    def convert(self, name: str, value: Any, where: str = "--set") -> float:
        """``value`` (a number, or text such as ``"120 ms"``) as the SI float of parameter ``name``;
        a UserError whose message begins with ``where`` (``--set``, a file's entry, ...)."""
        from .errors import UserError
        from .lang.symbols import parse_value

        p = self.params.get(name)
        if p is None:
            self.names(name, where)  # raises, with a suggestion
        if p.origin == "circuit":
            return parse_value(self._symbols[name], value, where, p.default)
        if p.origin in ("scenario", "body"):
            # a value, or a battery's difference: its domain is judged where it is applied (with_values)
            return self.scenario.with_overrides({name: value}, where=where, check_domains=False).value(name)
        from .units import describe_dim, parse_quantity

        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise UserError("E090", f"{where} {name}: expected a quantity such as '0.25 ms', got {value!r}")
        text = repr(float(value)) if isinstance(value, (int, float)) else value.strip()
        try:
            v, d = parse_quantity(text)
        except (KeyError, ValueError):
            raise UserError("E090", f"{where} {name}: cannot read {text!r} as a quantity") from None
        if d != p.dim:
            raise UserError("E090", f"{where} {name}: {text!r} is {describe_dim(d)}, but {name} is "
                                    f"{describe_dim(p.dim)}", f"e.g. {name}: 0.25 ms")
        return v

    def assign(self, items, where: str = "--set") -> Values:
        """``items``: ``(name or glob, value)`` pairs, or ``"NAME=VALUE"`` strings, in order (a later
        one wins): each checked and converted once, sorted by origin."""
        from .errors import UserError

        out = Values()
        for item in items:
            if isinstance(item, str):
                if "=" not in item:
                    raise UserError("E090", f"bad {where} {item!r}: expected NAME=VALUE", "e.g. --set fb_tau=10ms")
                name, _, value = item.partition("=")
                name, value = name.strip(), value.strip()
            else:
                name, value = item
            for n in self.names(name, where):
                v = self.convert(n, value, where)
                getattr(out, self.params[n].origin if self.params[n].origin != "body" else "scenario")[n] = v
                out.texts[n] = value if isinstance(value, str) else repr(value)
        return out

    def split(self, values) -> Values:
        """SI values (name -> float, as sweeps and tuning runs send them) sorted by origin."""
        out = Values()
        for k, v in values.items():
            o = self.params[k].origin
            getattr(out, "scenario" if o == "body" else o)[k] = float(v)
        return out

    def rows(self, given: Values | None = None, pattern: str | None = None) -> list[dict]:
        """The table of ``--list-params``: every parameter (those matching ``pattern``, a glob or a
        substring) with its value after ``given`` (the run's --set) and its unit."""
        from .units import format_dim

        given = given or Values()
        now = dict(self._after(given))
        rows = []
        order = {"scenario": 0, "body": 1, "run": 2, "circuit": 3}
        for p in sorted(self.params.values(), key=lambda p: order[p.origin]):  # stable within an origin
            if p.origin == "scenario" and p.default is None and p.name not in given.texts:
                continue  # a per-leg start value the scenario leaves to the body's pose
            if pattern and not (fnmatch.fnmatchcase(p.name, pattern) if any(c in pattern for c in "*?[")
                                else pattern in p.name):
                continue
            rows.append({"name": p.name, "value": now.get(p.name, p.default),
                         "unit": p.unit if p.unit is not None else format_dim(p.dim),
                         "origin": p.symbol_origin or p.origin, "doc": (p.doc.splitlines() or [""])[0],
                         "set": p.name in given.texts})
        return rows

    def _after(self, given: Values) -> dict[str, float]:
        out = dict(given.scenario) | dict(given.run)
        if given.circuit and self.model is not None:
            from .lang.symbols import evaluate_symbols

            out.update(evaluate_symbols(self.model, {**self.base_circuit, **given.circuit}))
        return out
