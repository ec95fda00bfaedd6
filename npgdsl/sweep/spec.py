"""Sweep and tuning files: YAML, validated with pydantic, errors located ``file:line:col``.

Codes: S001 not YAML; S010 unknown key; S011 bad value; S012 unknown parameter;
S013 unknown metric; S014 bad bounds; S015 too many runs; S020 bad target. See docs/sweeps.md for
the formats.
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Literal, NamedTuple, Optional, Union

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..errors import UserError
from ..io.yamlsrc import Located, load_located, raise_validation, suggest
from .expr import Expr, ExprError, parse_expr
from .target import TargetInfo, resolve_target

__all__ = ["SweepFile", "TuneFile", "SweepPlan", "TunePlan", "Run", "BatteryEntry", "load_sweep", "load_tune", "run_id",
           "load_set_file", "write_set_file", "DEFAULT_BODY_METRICS"]

Value = Union[float, int, str]

DEFAULT_BODY_METRICS = ["speed_mean", "fell", "diverged", "cycle_period", "cycle_period_cv", "duty_factor",
                        "phase_left_right", "effort", "sim_time"]


class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class RangeSpec(_M):
    start: Value
    stop: Value
    num: int = Field(ge=1)


class RandomSpec(_M):
    low: Value
    high: Value
    log: bool = False


class SweepParam(_M):
    grid: Optional[list[Value]] = None
    range: Optional[RangeSpec] = None
    random: Optional[RandomSpec] = None
    add: Optional[list[Value]] = None    # the target's own value plus each (in the parameter's unit)
    scale: Optional[list[float]] = None  # the target's own value times each

    @model_validator(mode="after")
    def _one(self):
        given = [k for k in ("grid", "range", "random", "add", "scale") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of 'grid', 'range', 'random', 'add' or 'scale'"
                             + (f" (got {', '.join(given)})" if given else ""))
        for k in ("grid", "add", "scale"):
            if getattr(self, k) is not None and not getattr(self, k):
                raise ValueError(f"an empty {k}")
        return self


class _Common(_M):
    doc: str = ""
    target: str
    circuit: Optional[str] = None
    npg: Optional[str] = None
    duration: Optional[Value] = None
    dt: Optional[Value] = None
    settle: Optional[Value] = None
    set: dict[str, Value] = {}
    set_files: list[str] = []


class SweepFile(_Common):
    sweep: str = "sweep"
    # grid: the Cartesian product of the axes; one-at-a-time: one run at the target's own values,
    # then each axis's values with every other parameter left at the target's own
    design: Literal["grid", "one-at-a-time"] = "grid"
    parameters: dict[str, Union[SweepParam, list[Value]]]
    samples: Optional[int] = Field(None, ge=1)
    seed: int = 0
    metrics: Optional[list[str]] = None
    trace: bool = False
    vectorize: bool = True
    events: list[Any] = []  # scenario events added to every run, as a scenario file's `events:` writes them


class TuneParam(_M):
    low: Value
    high: Value
    start: Optional[Value] = None
    log: bool = False


class Term(_M):
    expr: str
    weight: float = Field(1.0, allow_inf_nan=False)
    runs: Optional[list[str]] = None  # the battery runs this term scores (default: every run)


class Objective(_M):
    terms: Optional[list[Term]] = None
    expr: Optional[str] = None
    aggregate: Literal["mean", "max", "sum"] = "mean"
    failed: float = Field(1000.0, allow_inf_nan=False)

    @model_validator(mode="after")
    def _one(self):
        if (self.terms is None) == (self.expr is None):
            raise ValueError("give either 'expr' or 'terms'")
        if self.terms is not None and not self.terms:
            raise ValueError("no terms")
        return self


class BatteryRun(_M):
    name: str
    set: dict[str, Value] = {}
    add: dict[str, Value] = {}
    scale: dict[str, float] = {}
    dt: Optional[Value] = None
    events: list[Any] = []  # scenario events (npgdsl.events), as a scenario file's `events:` writes them
    duration: Optional[Value] = None  # this run's duration (default: the file's)


class TuneFile(_Common):
    tune: str = "tune"
    parameters: dict[str, TuneParam]
    objective: Objective
    battery: list[BatteryRun] = [BatteryRun(name="nominal")]
    population: Optional[int] = Field(None, ge=2)
    generations: int = Field(ge=1)
    seed: int = Field(1, ge=1)
    sigma: float = Field(0.25, gt=0, le=1)


# --------------------------------------------------------------------------
# Plans
# --------------------------------------------------------------------------


def run_id(values: dict[str, float], duration: float, events: tuple = ()) -> str:
    """A stable id of a run: sha256 of its overrides (SI, sorted), duration and events (a run
    without events has the id it had before battery runs could have them)."""
    d = {"values": {k: float(v).hex() for k, v in sorted(values.items())}, "duration": float(duration).hex()}
    if events:
        d["events"] = [e.describe() for e in events]
    canon = json.dumps(d, sort_keys=True)
    return hashlib.sha256(canon.encode()).hexdigest()[:16]


class BatteryEntry(NamedTuple):
    """One run of a tune file's battery, checked: overrides in SI, events parsed."""

    name: str
    set: dict
    add: dict
    scale: dict
    events: tuple = ()  # npgdsl.events.Event
    duration: float | None = None  # None: the file's duration


@dataclass(frozen=True)
class Run:
    index: int
    run_id: str
    params: dict  # the varied parameters (SI)
    values: dict  # every override of the run (fixed + varied), SI


@dataclass
class _PlanBase:
    path: str
    name: str
    info: TargetInfo
    duration: float
    settle: float
    fixed: dict  # name -> SI
    fingerprint: str = ""
    kind: ClassVar[str]  # "sweep" or "tune": the file's name key, the results folder runs/KIND-NAME/

    def manifest(self) -> dict:
        """What the results folder's manifest says of this plan."""
        return {"kind": self.kind, "file": str(Path(self.path).resolve()), "name": self.name,
                "target": self.info.name, "circuit": self.info.circuit_path, **self._manifest()}

    def _manifest(self) -> dict:
        return {}

    def task(self, run: Run, trace: str | None = None, duration: float | None = None) -> dict:
        return self.job(run.run_id, run.values, trace, duration, index=run.index)

    def job(self, run_id: str, values: dict, trace: str | None = None, duration: float | None = None,
            events: tuple = (), **extra) -> dict:
        """What a worker runs: the run with the overrides ``values`` (SI), for the plan's duration
        (or ``duration``), with the scenario events ``events`` (npgdsl.events.Event) added."""
        circ, scen, dt = self.info.split(values)
        job = {"run_id": run_id, **extra, "circuit": circ, "scenario": scen, "dt": dt,
               "duration": self.duration if duration is None else duration, "trace": trace}
        if events:
            job["events"] = tuple(events)
        return job


@dataclass
class SweepPlan(_PlanBase):
    kind: ClassVar[str] = "sweep"
    runs: list[Run] = field(default_factory=list)
    param_names: list[str] = field(default_factory=list)
    metrics: list[str] = field(default_factory=list)
    trace: bool = False
    vectorize: bool = True
    duplicates: int = 0
    design: str = "grid"
    events: tuple = ()  # npgdsl.events.Event, added to every run

    def task(self, run: Run, trace: str | None = None, duration: float | None = None) -> dict:
        return self.job(run.run_id, run.values, trace, duration, events=self.events, index=run.index)

    def _manifest(self) -> dict:
        return {"runs": len(self.runs), "parameters": self.param_names, "metrics": self.metrics,
                "design": self.design}


@dataclass
class TunePlan(_PlanBase):
    kind: ClassVar[str] = "tune"
    names: list[str] = field(default_factory=list)
    low: np.ndarray = None
    high: np.ndarray = None
    log: np.ndarray = None
    x0: np.ndarray = None  # start, normalised to [0, 1]
    terms: list[CheckedTerm] = field(default_factory=list)
    aggregate: str = "mean"
    failed: float = 1000.0
    battery: list[BatteryEntry] = field(default_factory=list)
    population: int | None = None
    generations: int = 1
    seed: int = 1
    sigma: float = 0.25

    def _manifest(self) -> dict:
        return {"parameters": self.names, "battery": [b[0] for b in self.battery]}

    # normalised [0, 1] <-> SI
    def decode(self, u) -> dict[str, float]:
        u = np.clip(np.asarray(u, dtype=float), 0.0, 1.0)
        lo, hi = self.low, self.high
        v = np.where(self.log, np.exp(np.log(np.where(self.log, lo, 1.0)) + u *
                                      (np.log(np.where(self.log, hi, 1.0)) - np.log(np.where(self.log, lo, 1.0)))),
                     lo + u * (hi - lo))
        return {n: float(x) for n, x in zip(self.names, v)}

    def encode(self, values: dict[str, float]) -> np.ndarray:
        v = np.array([values[n] for n in self.names], dtype=float)
        lo, hi = self.low, self.high
        with np.errstate(divide="ignore", invalid="ignore"):
            lin = (v - lo) / (hi - lo)
            lg = (np.log(np.abs(v)) - np.log(np.abs(lo))) / (np.log(np.abs(hi)) - np.log(np.abs(lo)))
        return np.clip(np.where(self.log, lg, lin), 0.0, 1.0)

    def battery_jobs(self, cand: dict[str, float]) -> list[tuple[str, str, dict[str, float], dict]]:
        """(battery name, run id, every override, the worker's job) of each run of one candidate:
        each with its entry's events and duration."""
        out = []
        for (name, vals), entry in zip(self.battery_runs(cand), self.battery):
            dur = self.duration if entry.duration is None else entry.duration
            rid = run_id(vals, dur, entry.events)
            out.append((name, rid, vals, self.job(rid, vals, duration=dur, events=entry.events)))
        return out

    def battery_runs(self, cand: dict[str, float]) -> list[tuple[str, dict[str, float]]]:
        """(battery name, every override) of each perturbed run of one candidate."""
        out = []
        for name, st, add, scale, *_ in self.battery:
            v = {**self.fixed, **cand, **st}
            for k, a in add.items():
                v[k] = self._base(k, v) + a
            for k, s in scale.items():
                v[k] = self._base(k, v) * s
            out.append((name, v))
        return out

    def _base(self, k, v):
        if k in v:
            return v[k]
        d = self.info.params[k].default
        if d is None:
            raise UserError("S011", f"battery: parameter {k} has no default to add to or scale")
        return d

    def value(self, metrics_list: list[tuple[str, dict | None]]) -> tuple[float, list[float]]:
        """The objective of a candidate from its battery results ((status, metrics) pairs, in the
        battery's order): each run scores the terms that apply to it (a term's ``runs``), whose
        expressions may read the candidate's other runs (``runs.NAME.metric``)."""
        from .expr import Missing

        names = [b.name for b in self.battery]
        if len(names) != len(metrics_list):
            raise ValueError(f"{len(metrics_list)} results for a battery of {len(names)} runs")
        by_name = {n: (m if st == "ok" else None) for n, (st, m) in zip(names, metrics_list)}
        vals = []
        for name, (status, m) in zip(names, metrics_list):
            if status != "ok" or m is None:
                vals.append(self.failed)
                continue
            view = _RunView(m, by_name)
            try:
                v = sum(t.weight * t.expr(view) for t in self.terms if t.runs is None or name in t.runs)
            except Missing:
                v = self.failed
            vals.append(v if math.isfinite(v) else self.failed)  # never a NaN or inf objective
        if self.aggregate == "mean":
            agg = float(np.mean(vals))
        elif self.aggregate == "max":
            agg = float(np.max(vals))
        else:
            agg = float(np.sum(vals))
        return agg, vals


class CheckedTerm(NamedTuple):
    """An objective term, checked: its expression, weight and the battery runs it scores (None: all)."""
    expr: Expr
    weight: float
    runs: frozenset | None = None


RUNS_PREFIX = "runs."


class _RunView(Mapping):
    """One run's metrics, plus ``runs.NAME.metric``: the metric of the candidate's run NAME (no
    value when that run failed or lacks it)."""

    def __init__(self, own: dict, runs: dict[str, dict | None]):
        self._own, self._runs = own, runs

    def __getitem__(self, key):
        if key.startswith(RUNS_PREFIX):
            run, metric = split_run_ref(key, self._runs)
            if run is not None:
                m = self._runs[run]
                return None if m is None else m.get(metric)
        return self._own[key]

    def get(self, key, default=None):
        try:
            return self[key]
        except KeyError:
            return default

    def __iter__(self):
        return iter(self._own)

    def __len__(self):
        return len(self._own)


def split_run_ref(name: str, runs) -> tuple[str | None, str]:
    """``runs.NAME.metric`` -> (NAME, metric), NAME the longest battery name that fits; (None, "")
    when none does."""
    rest = name[len(RUNS_PREFIX):]
    for run in sorted(runs, key=len, reverse=True):
        if rest.startswith(run + ".") and len(rest) > len(run) + 1:
            return run, rest[len(run) + 1:]
    return None, ""


# --------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------


def _time(src: Located, kp: tuple, v, what: str) -> float:
    from ..units import TIME, describe_dim, parse_quantity

    if isinstance(v, bool):
        raise src.error("S011", kp, f"{what}: expected a time such as '5 s'")
    if isinstance(v, (int, float)):
        if v != 0:
            raise src.error("S011", kp, f"{what}: {v} needs a unit", f"e.g. {what}: {v} s")
        return 0.0
    try:
        x, d = parse_quantity(str(v))
    except (KeyError, ValueError) as e:
        raise src.error("S011", kp, f"{what}: cannot read {v!r} as a time ({e})")
    if d != TIME:
        raise src.error("S011", kp, f"{what}: {v!r} is {describe_dim(d)}, not a time")
    if not (x >= 0 and math.isfinite(x)):
        raise src.error("S011", kp, f"{what}: must be a non-negative time")
    return x


def _unknown_param(info: TargetInfo, name: str, value=0) -> tuple[str, str | None]:
    """(message, hint) for a name that is not a parameter of the target."""
    msg, hint = f"unknown parameter '{name}' of target '{info.name}'", suggest(name, info.params)
    if name == "duration":
        hint = "the duration is the file's top-level `duration`"
    elif name.startswith("body."):
        if info.scenario is None:
            hint = "body values (body.<key path>) are parameters of body scenarios"
        else:  # the body's own words: unknown key path, or no effect in this scenario
            try:
                info.scenario.with_overrides({name: value}, where="")
            except UserError as e:
                msg, hint = e.message, e.hint
    return msg, hint


def _convert(src: Located, info: TargetInfo, name: str, value, kp: tuple, key_kp: tuple | None = None) -> float:
    if name not in info.params:
        msg, hint = _unknown_param(info, name, value)
        raise src.error("S012", key_kp or kp, msg, hint, key=key_kp is not None)
    try:
        v = info.convert(name, value)
    except UserError as e:
        raise src.error(e.code, kp, e.message, e.hint)
    if not math.isfinite(v):
        raise src.error("S011", kp, f"{name}: {value!r} is not finite")
    return v


def load_set_file(path: str | Path) -> dict[str, Value]:
    """The ``set`` mapping of an overrides file (as ``npgc tune`` writes it)."""
    from ..io.setfile import read_set_file

    return {e.name: e.value for e in read_set_file(path)}


def set_file_args(path: str | Path) -> list[str]:
    """An overrides file as ``--set NAME=VALUE`` strings (for ``npgc sim --set-file``)."""
    from ..io.setfile import read_set_file

    return [f"{e.name}={e.text()}" for e in read_set_file(path)]


def _unit(p) -> str:
    """The SI unit a value of parameter ``p`` is written with ("" for a bare number)."""
    from ..units import MASS, format_dim, is_dimensionless

    if p.unit is not None:
        return p.unit
    if p.dim == MASS:
        return "kg"
    return "" if is_dimensionless(p.dim) else format_dim(p.dim)


def write_set_file(path: Path, values: dict[str, float], info: TargetInfo, header: str) -> Path:
    """Write SI values with their units (reads back through ``--set``, exactly)."""
    from ..io.atomic import atomic_write_text

    lines = [f"# {line}" for line in header.splitlines()]
    lines += [f"target: {json.dumps(info.name)}", "set:"]
    for k, v in values.items():
        unit = _unit(info.params[k])
        unit = " " + unit if unit else ""
        lines.append(f"  {json.dumps(k)}: {json.dumps(repr(float(v)) + unit) if unit else repr(float(v))}")
    atomic_write_text(path, "\n".join(lines) + "\n")
    return path


def _common(src: Located, f: _Common, base: Path, body_settle: float = 2.0):
    try:
        info = resolve_target(f.target, f.circuit, base, f.npg)
    except UserError as e:
        kp = ("npg",) if "NPG" in e.message and f.npg else ("target",)
        raise src.error(e.code, kp, e.message, e.hint)
    duration = _time(src, ("duration",), f.duration, "duration") if f.duration is not None else info.default_duration
    if duration <= 0:
        raise src.error("S011", ("duration",), "duration: must be positive")
    settle = _time(src, ("settle",), f.settle, "settle") if f.settle is not None else (
        body_settle if info.kind == "body" else 1.0)
    if settle >= duration:
        raise src.error("S014", ("settle",), f"settle ({settle:g} s) must be shorter than the duration ({duration:g} s)")
    fixed: dict[str, float] = {}
    from ..io.setfile import read_set_file

    for i, sf in enumerate(f.set_files):
        p = Path(sf) if Path(sf).is_absolute() else base / sf
        if not p.is_file():
            raise src.error("E092", ("set_files", i), f"overrides file not found: {sf}",
                            f"paths are relative to this file's folder ({base})")
        for e in read_set_file(p):  # errors at the entry's place in the overrides file
            if e.name not in info.params:
                raise e.error("S012", *_unknown_param(info, e.name, e.value), key=True)
            try:
                fixed[e.name] = info.convert(e.name, e.value)
            except UserError as x:
                raise e.error_from(x, key=False) from None
    for k, v in f.set.items():
        fixed[k] = _convert(src, info, k, v, ("set", k), ("set", k))
    if f.dt is not None:
        dt = _time(src, ("dt",), f.dt, "dt")
        if dt <= 0:
            raise src.error("S011", ("dt",), "dt: must be positive")
        fixed["dt"] = dt
    return info, duration, settle, fixed


def _fingerprint(kind: str, f: BaseModel, info: TargetInfo, extra: dict) -> str:
    h = hashlib.sha256()
    h.update(kind.encode())
    # a grid sweep's fingerprint is what it was before `design` existed (its folders resume)
    exclude: dict = {"doc": True, **({"design": True} if getattr(f, "design", None) == "grid" else {})}
    runs = getattr(f, "battery", None)
    if runs is not None and all(not b.events and b.duration is None for b in runs):
        # a battery without events and durations has the fingerprint it had before they existed
        exclude["battery"] = {"__all__": {"events", "duration"}}
    if isinstance(f, SweepFile) and not f.events:
        exclude["events"] = True  # likewise a sweep without events
    ob = getattr(f, "objective", None)
    if ob is not None and all(t.runs is None for t in ob.terms or ()):
        exclude["objective"] = {"terms": {"__all__": {"runs"}}}  # and a tune file whose terms score every run
    h.update(f.model_dump_json(exclude=exclude).encode())
    h.update(info.model.model_dump_json(exclude={"span"}).encode())
    if info.scenario is not None:
        h.update(json.dumps(info.scenario.params, sort_keys=True).encode())
        if info.scenario.body.overrides or info.scenario.circuit_sets:  # the scenario's set_files
            h.update(json.dumps({"body": info.scenario.body.overrides,
                                 "circuit": {k: e.text() for k, e in info.scenario.circuit_sets.items()}},
                                sort_keys=True).encode())
    h.update(json.dumps(extra, sort_keys=True, default=str).encode())
    return h.hexdigest()[:20]


def _load(path, cls):
    src = load_located(path, "S001")
    if not isinstance(src.data, dict):
        raise src.error("S011", (), f"a {cls.__name__[:-4].lower()} file is a YAML mapping")
    try:
        f = cls.model_validate(src.data)
    except ValidationError as e:
        raise_validation(src, e, cls, "S010", "S011")
    return src, f


# The most runs a sweep file may ask for (a safety limit, not in the paper; NPGDSL_MAX_SWEEP_RUNS
# changes it): every run is planned in memory before the first one starts.
MAX_SWEEP_RUNS = 100_000
_NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]*")


def max_sweep_runs() -> int:
    env = os.environ.get("NPGDSL_MAX_SWEEP_RUNS")
    try:
        return int(env) if env else MAX_SWEEP_RUNS
    except ValueError:
        raise UserError("S011", f"NPGDSL_MAX_SWEEP_RUNS={env!r} is not a whole number") from None


def _too_many(src: Located, kp: tuple, n: int, what: str) -> UserError:
    lim = max_sweep_runs()
    return src.error("S015", kp, f"{what}: {n:,} runs, more than the limit of {lim:,}",
                     "sweep fewer points (or raise the limit with NPGDSL_MAX_SWEEP_RUNS)")


def _check_name(src: Located, key: str, name: str) -> None:
    """A sweep's or tuning's name names its folder runs/sweep-NAME: one plain file name."""
    if not _NAME_RE.fullmatch(name) or ".." in name or len(name) > 100:
        raise src.error("S011", (key,), f"{key}: {name!r} is not a plain name (its results go to runs/{key}-NAME/)",
                        "use letters, digits, '_', '-', '.' (no '/' and no '..'), at most 100 characters")


def _open(path: Path, cls, key: str):
    """The start of a sweep and of a tune file: read and validated, its name (``sweep:``/``tune:``)
    checked, its target and common keys resolved, at least one parameter given."""
    src, f = _load(path, cls)
    _check_name(src, key, getattr(f, key))
    info, duration, settle, fixed = _common(src, f, path.resolve().parent)
    if not f.parameters:
        raise src.error("S011", ("parameters",), f"no parameters to {key}")
    fingerprint = _fingerprint(key, f, info, {"fixed": fixed, "settle": settle, "duration": duration})
    return src, f, info, duration, settle, fixed, fingerprint


def _check_param(src: Located, info: TargetInfo, name: str, kp: tuple, value=0) -> None:
    """An S012 error at the key ``kp`` when the target has no parameter ``name``."""
    if name not in info.params:
        _convert(src, info, name, value, kp, kp)


def _bounds(src: Located, info: TargetInfo, name: str, kp: tuple, spec) -> tuple[float, float]:
    """A parameter's ``low``/``high`` (at ``kp``) in SI: low below high, positive on a log scale."""
    lo = _convert(src, info, name, spec.low, kp + ("low",))
    hi = _convert(src, info, name, spec.high, kp + ("high",))
    if not lo < hi:
        raise src.error("S014", kp, f"low ({spec.low}) must be below high ({spec.high})")
    if spec.log and lo <= 0:
        raise src.error("S014", kp + ("low",), "log: true needs positive bounds")
    return lo, hi


def _events(src: Located, info: TargetInfo, entries: list, kp: tuple) -> tuple:
    """A sweep's or a battery run's ``events:`` (npgdsl.events), checked now, at each event's place:
    kind, fields, units, times, the body's name (B060-B062), a cut's signal (B064), a step's
    parameter and its value (B063, B061), a body event on a bodyless target (B062)."""
    if not entries:
        return ()
    from ..events import check_circuit_names, parse_event_entries, refuse_body_events
    from ..lang.symbols import symbol_table

    body_names = info.scenario.body_names() if info.scenario is not None else None
    events = tuple(parse_event_entries(src, entries, body_names, prefix=kp))
    if info.kind != "body":
        refuse_body_events(events)
    check_circuit_names(events, info.model.name, symbol_table(info.model), [sg.name for sg in info.model.signals])
    return events


def load_sweep(path: str | Path) -> SweepPlan:
    path = Path(path)
    src, f, info, duration, settle, fixed, fingerprint = _open(path, SweepFile, "sweep")
    axes: list[tuple[str, list[float]]] = []
    randoms: list[tuple[str, float, float, bool]] = []
    for name, ps in f.parameters.items():
        kp = ("parameters", name)
        _check_param(src, info, name, kp)
        if isinstance(ps, list):
            ps = SweepParam(grid=ps)
        if ps.grid is not None:
            vals = [_convert(src, info, name, v, kp + ("grid", i)) for i, v in enumerate(ps.grid)]
            axes.append((name, vals))
        elif ps.add is not None or ps.scale is not None:
            # around the target's own value (the sweep's `set` wins over it)
            base = fixed.get(name, info.params[name].default)  # _check_param: the name exists
            what = "add" if ps.add is not None else "scale"
            if base is None or not math.isfinite(base):
                raise src.error("S014", kp + (what,), f"{name} has no value of its own to {what} to",
                                "give a grid of values")
            if ps.add is not None:
                vals = [base + _convert(src, info, name, v, kp + ("add", i)) for i, v in enumerate(ps.add)]
            else:
                if any(not math.isfinite(float(f)) for f in ps.scale):
                    raise src.error("S011", kp + ("scale",), "a scale factor must be finite")
                if base == 0.0:
                    raise src.error("S014", kp + ("scale",), f"{name} is 0 in the target: scaling it changes nothing",
                                    "give a grid of values, or `add`")
                vals = [base * float(f) for f in ps.scale]
            axes.append((name, vals))
        elif ps.range is not None:
            r = ps.range
            a = _convert(src, info, name, r.start, kp + ("range", "start"))
            b = _convert(src, info, name, r.stop, kp + ("range", "stop"))
            if r.num > max_sweep_runs():
                raise _too_many(src, kp + ("range", "num"), r.num, "num")
            if r.num == 1 and a != b:
                raise src.error("S014", kp + ("range", "num"), "num: 1 point between two different bounds",
                                "use num >= 2, or a grid with one value")
            axes.append((name, [float(x) for x in np.linspace(a, b, r.num)]))
        else:
            lo, hi = _bounds(src, info, name, kp + ("random",), ps.random)
            randoms.append((name, lo, hi, ps.random.log))
    oat = f.design == "one-at-a-time"
    if oat and randoms:
        raise src.error("S011", ("parameters", randoms[0][0]),
                        f"'{randoms[0][0]}' is drawn at random, but a one-at-a-time sweep varies one parameter "
                        "at a time over its own values", "give it a grid or a range, or use `design: grid`")
    total = (1 + sum(len(v) for _, v in axes)) if oat else \
        math.prod(len(v) for _, v in axes) * (f.samples or 1 if randoms else 1)
    if total > max_sweep_runs():
        raise _too_many(src, ("samples",) if randoms and "samples" in src.data and f.samples > max_sweep_runs()
                        else ("parameters",), total, "the sweep")
    if randoms and f.samples is None:
        raise src.error("S011", ("samples",) if "samples" in src.data else ("parameters",),
                        "random parameters need `samples: N` (draws per grid point)")
    if f.samples is not None and not randoms:
        raise src.error("S011", ("samples",), "`samples` goes with random parameters; there are none")
    metrics = list(f.metrics) if f.metrics is not None else (
        list(info.metrics) if info.kind == "fictive" else list(DEFAULT_BODY_METRICS))
    for i, m in enumerate(metrics):
        if m not in info.metrics:
            raise src.error("S013", ("metrics", i), f"unknown metric '{m}' of a {info.kind} run",
                            suggest(m, info.metrics))
    names = [n for n, _ in axes] + [n for n, *_ in randoms]
    clash = set(names) & (set(metrics) | {"run_id", "index", "status", "error", "wall_time", "sim_seconds"})
    if clash:
        raise src.error("S011", ("metrics",), f"{sorted(clash)[0]} is both a parameter and a column name")
    rng = np.random.default_rng(f.seed)
    draws: list[dict[str, float]] = [{}]
    if randoms:
        draws = []
        for _ in range(f.samples):
            d = {}
            for name, lo, hi, lg in randoms:
                u = rng.random()
                d[name] = float(math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if lg else lo + u * (hi - lo))
            draws.append(d)
    runs: list[Run] = []
    seen: set[str] = set()
    dups = 0
    if oat:  # the target's own values first, then one parameter at a time
        points = [{}] + [{n: v} for n, vals in axes for v in vals]
    else:
        points = [{**dict(zip([n for n, _ in axes], combo)), **d}
                  for combo in itertools.product(*[v for _, v in axes]) for d in draws]
    events = _events(src, info, f.events, ("events",))
    for params in points:
        values = {**fixed, **params}
        rid = run_id(values, duration, events)
        if rid in seen:
            dups += 1
            continue
        seen.add(rid)
        runs.append(Run(len(runs), rid, params, values))
    if info.kind == "body" and f.vectorize and "vectorize" in src.data:
        pass  # body runs are never vectorised; the key is accepted for uniformity
    plan = SweepPlan(str(path), f.sweep, info, duration, settle, fixed, runs=runs, param_names=names,
                     metrics=metrics, trace=f.trace, vectorize=f.vectorize and info.kind == "fictive" and not events,
                     duplicates=dups, fingerprint=fingerprint, design=f.design, events=events)
    return plan


def _close(name: str, names) -> str | None:
    """A did-you-mean for ``name`` among ``names``, or None (the caller lists them itself)."""
    h = suggest(name, names)
    return h if h and h.startswith("did you mean") else None


def _expr_error(src: Located, kp: tuple, text: str, e: ExprError) -> UserError:
    line, col = src.marks.get(kp, (1, 1))
    return UserError("S011", f"{src.path}:{line}:{col + e.col - 1}: at '{'.'.join(map(str, kp))}': "
                             f"objective {text!r}: {e}")


def load_tune(path: str | Path) -> TunePlan:
    path = Path(path)
    src, f, info, duration, settle, fixed, fingerprint = _open(path, TuneFile, "tune")
    names, lo, hi, lg, x0v = [], [], [], [], {}
    for name, tp in f.parameters.items():
        kp = ("parameters", name)
        _check_param(src, info, name, kp)
        a, b = _bounds(src, info, name, kp, tp)
        if tp.start is not None:
            s = _convert(src, info, name, tp.start, kp + ("start",))
        else:
            d = fixed.get(name, info.params[name].default)
            s = d if d is not None and a <= d <= b else (math.sqrt(a * b) if tp.log else 0.5 * (a + b))
        if not a <= s <= b:
            raise src.error("S014", kp + ("start",), f"start ({tp.start}) is outside [{tp.low}, {tp.high}]")
        names.append(name)
        lo.append(a)
        hi.append(b)
        lg.append(tp.log)
        x0v[name] = s
    battery = []
    bnames = set()
    for i, br in enumerate(f.battery):
        kp = ("battery", i)
        if br.name in bnames:
            raise src.error("S011", kp + ("name",), f"battery run '{br.name}' given twice")
        bnames.add(br.name)
        st = {k: _convert(src, info, k, v, kp + ("set", k), kp + ("set", k)) for k, v in br.set.items()}
        if br.dt is not None:
            st["dt"] = _time(src, kp + ("dt",), br.dt, "dt")
            if st["dt"] <= 0:
                raise src.error("S011", kp + ("dt",), "dt: must be positive")
        add = {}
        for k, v in br.add.items():
            _check_param(src, info, k, kp + ("add", k), v)
            # an increment: converted like a value of the parameter (same unit)
            add[k] = _convert(src, info, k, v, kp + ("add", k))
        scale = {}
        for k, v in br.scale.items():
            _check_param(src, info, k, kp + ("scale", k), 1)
            if not (math.isfinite(v)):
                raise src.error("S011", kp + ("scale", k), "a scale factor must be finite")
            scale[k] = float(v)
        events = _events(src, info, br.events, kp + ("events",))
        dur = None
        if br.duration is not None:
            dur = _time(src, kp + ("duration",), br.duration, "duration")
            if dur <= settle:
                raise src.error("S014", kp + ("duration",),
                                f"duration ({dur:g} s) must be longer than the settle ({settle:g} s)")
        battery.append(BatteryEntry(br.name, st, add, scale, events, dur))
    bnames_all = [b.name for b in battery]
    terms = []
    ob = f.objective
    items = [(("objective", "expr"), ob.expr, 1.0, None)] if ob.expr is not None else [
        (("objective", "terms", i, "expr"), t.expr, t.weight, t.runs) for i, t in enumerate(ob.terms)]
    for kp, text, w, runs in items:
        try:
            e = parse_expr(text)
        except ExprError as ex:
            raise _expr_error(src, kp, text, ex)
        for n in e.names:
            col = text.find(n) + 1
            if n.startswith(RUNS_PREFIX):
                run, metric = split_run_ref(n, bnames_all)
                if run is None:
                    head = n[len(RUNS_PREFIX):]
                    head = next((b for b in bnames_all if head == b), head.split(".")[0])
                    hint = _close(head, bnames_all)
                    what = (f"'{n}' names the run '{head}' but no metric of it" if head in bnames_all
                            else f"'{n}': no battery run '{head}'")
                    raise _expr_error(src, kp, text, ExprError(
                        what + " (write runs.NAME.metric; the runs are: " + ", ".join(bnames_all) + ")"
                        + (f" ({hint})" if hint else ""), col))
                n = metric
                col += len(RUNS_PREFIX) + len(run) + 1
            if n not in info.metrics:
                raise _expr_error(src, kp, text, ExprError(f"unknown metric '{n}' of a {info.kind} run"
                                                           + (f" ({suggest(n, info.metrics)})" if suggest(n, info.metrics) else ""),
                                                           col))
        if runs is not None:
            rkp = kp[:-1] + ("runs",)
            if not runs:
                raise src.error("S011", rkp, "runs: an empty list (leave it out to score every run)")
            for j, r in enumerate(runs):
                if r not in bnames_all:
                    raise src.error("S011", rkp + (j,), f"runs: no battery run '{r}' (the runs are: "
                                    + ", ".join(bnames_all) + ")", _close(r, bnames_all))
        terms.append(CheckedTerm(e, float(w), None if runs is None else frozenset(runs)))
    plan = TunePlan(str(path), f.tune, info, duration, settle, fixed, names=names, low=np.array(lo),
                    high=np.array(hi), log=np.array(lg, dtype=bool), terms=terms, aggregate=ob.aggregate,
                    failed=ob.failed, battery=battery, population=f.population, generations=f.generations,
                    seed=f.seed, sigma=f.sigma, fingerprint=fingerprint)
    plan.x0 = plan.encode(x0v)
    return plan
