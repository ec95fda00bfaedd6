"""Scenario events: things that happen to a run at given times (docs/scenarios.md).

Five kinds, written the same way in a scenario file's ``events:`` list and in ``npgc sim
--event`` options:

========  =====================================  =================================================
kind      fields                                 what happens
========  =====================================  =================================================
impulse   ``body`` (default trunk), ``t``, ``J``  the body's momentum changes by J (N*s, world
                                                 frame, at its centre of mass): a force J/dt
                                                 during the one physics step starting at ``t``
force     ``body``, ``from``, ``to``, ``F``       a constant force F (N, world frame, at the
                                                 centre of mass) during ``[from, to)``
step      ``param``, ``t``, ``value``             circuit parameter ``param`` becomes ``value``
ramp      ``param``, ``from``, ``to``, ``value``, ``param`` goes linearly from ``start``
          ``start``, ``every`` (optional)        (default: its value at ``from``) to ``value``,
                                                 updated every ``every`` (default 5 ms)
cut       ``signal``, ``t``                       sensory signal ``signal`` reads 0 (value and
                                                 rate) from ``t`` on
========  =====================================  =================================================

A scenario file::

    events:
      - {event: impulse, body: trunk, t: 5 s, J: "0, 0.5, 0 N*s"}
      - {event: ramp, param: ip_drive, from: 3 s, to: 6 s, value: 1.5}
      - {event: cut, signal: LH.contact, t: 4 s}

and the same on the command line (``KEY=VALUE`` words after the kind; a value runs to the
next ``KEY=``)::

    npgc sim hindlegs --event 'impulse body=trunk t=5s J=0,0.5,0 N*s'

Times are rounded to the physics step (``t/dt``, to the nearest step); an event at step k
acts from the start of step k. Vectors are three numbers separated by commas, with one unit
after the last (or a unit on each). Parameter values are written as ``--set`` writes them.

This module parses and checks what it can without the run (kind, fields, units, times, the
body's names); the parameter and signal names are checked by the run against its circuit,
and a mistake is reported at the event's place all the same (:meth:`Event.error`).
Codes: B060 a bad event (unknown kind, missing or unknown field, syntax), B061 a bad value
(unit, number, time order), B062 an unknown body, or a body event in a bodyless run, B063 an
unknown circuit parameter, B064 an unknown signal.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

from .errors import UserError
from .units import FORCE, TIME, Dim, describe_dim, parse_quantity

__all__ = ["Event", "EventError", "parse_event_text", "parse_event_entries", "KINDS", "IMPULSE",
           "param_schedule", "event_steps"]

IMPULSE = Dim(m=1, kg=1, s=-1)  # N*s

# kind -> (required fields, optional fields)
KINDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "impulse": (("t", "J"), ("body",)),
    "force": (("from", "to", "F"), ("body",)),
    "step": (("param", "t", "value"), ()),
    "ramp": (("param", "from", "to", "value"), ("start", "every")),
    "cut": (("signal", "t"), ()),
}
BODY_KINDS = ("impulse", "force")
RAMP_EVERY = 5e-3  # not in the paper: s between a ramp's updates (the `every` field overrides it)
PARAM_KINDS = ("step", "ramp")


class EventError(UserError):
    pass


@dataclass(frozen=True)
class Where:
    """The place of an event: a scenario file's entry (``places``: field -> file:line:col) or
    the text of an ``--event`` option (``text``, ``cols``: field -> column of its value)."""

    label: str  # "circuits/scenarios/x.yaml:12:5" or "--event"
    places: tuple = ()  # ((field, "file:line:col"), ...)
    text: str | None = None
    cols: tuple = ()  # ((field, column), ...)

    def error(self, code: str, key: str | None, message: str, hint: str | None = None) -> UserError:
        if self.text is None:
            where = dict(self.places).get(key, self.label) if key else self.label
            at = f" at '{key}':" if key else ""
            return EventError(code, f"{where}: event{at} {message}", hint)
        col = dict(self.cols).get(key, 0) if key else 0
        caret = f"\n    {self.text}\n    {' ' * col}^"
        at = f" at '{key}':" if key else ""
        return EventError(code, f"--event {self.text!r}:{at} {message}{caret}", hint)


@dataclass(frozen=True)
class Event:
    """One checked event, values in SI. ``t0``/``t1``: the times (``t1 == t0`` for instants)."""

    kind: str
    t0: float
    t1: float
    body: str | None = None
    vector: tuple[float, float, float] | None = None  # J (impulse) or F (force), world frame
    param: str | None = None
    value: str | None = None  # the text, converted by the run against the circuit's symbols
    start: str | None = None
    every: float | None = None  # ramp: s between updates (default RAMP_EVERY)
    signal: str | None = None
    where: Where = field(default_factory=lambda: Where("event"))

    def error(self, code: str, key: str | None, message: str, hint: str | None = None) -> UserError:
        return self.where.error(code, key, message, hint)

    def describe(self) -> dict[str, Any]:
        """The event as recorded in a trace's metadata."""
        d: dict[str, Any] = {"event": self.kind}
        if self.kind in ("impulse", "step", "cut"):
            d["t"] = self.t0
        else:
            d["from"], d["to"] = self.t0, self.t1
        for k in ("body", "param", "signal", "value", "start", "every"):
            v = getattr(self, k)
            if v is not None:
                d[k] = v
        if self.vector is not None:
            d["J" if self.kind == "impulse" else "F"] = list(self.vector)
        return d


# --------------------------------------------------------------------------
# Values
# --------------------------------------------------------------------------


def _quantity(text: Any, dim: Dim, what: str) -> float:
    if isinstance(text, bool):
        raise ValueError(f"expected {what}, got {text!r}")
    if isinstance(text, (int, float)):
        if dim != Dim() and text != 0:
            raise ValueError(f"{text} needs a unit ({describe_dim(dim)})")
        return float(text)
    try:
        v, d = parse_quantity(str(text).strip())
    except (KeyError, ValueError) as e:
        raise ValueError(f"cannot read {text!r} as {what} ({e})") from None
    if d != dim and not (d == Dim() and v == 0):
        raise ValueError(f"expected {describe_dim(dim)}, got {text!r}, which is {describe_dim(d)}")
    if not math.isfinite(v):
        raise ValueError(f"{text!r} is not finite")
    return v


_UNIT_TAIL = re.compile(r"^\s*([-+0-9.eE]+)\s*(.*?)\s*$")


def _vector(text: Any, dim: Dim, what: str) -> tuple[float, float, float]:
    """Three components: ``"0, 0.5, 0 N*s"`` (one unit after the last applies to all), a unit
    on each (``"0 N*s, 0.5 N*s, 0 N*s"``), or a YAML list of three such values."""
    parts = [str(p) for p in text] if isinstance(text, (list, tuple)) else str(text).split(",")
    if len(parts) != 3:
        raise ValueError(f"{what} needs three components x, y, z (world frame), got {len(parts)}: {text!r}")
    m = _UNIT_TAIL.match(parts[-1])
    unit = m.group(2) if m else ""
    out = []
    for p in parts:
        p = p.strip()
        mm = _UNIT_TAIL.match(p)
        if mm and not mm.group(2) and unit:
            p = f"{mm.group(1)} {unit}"
        out.append(_quantity(p if p else "nan", dim, what))
    return out[0], out[1], out[2]


# --------------------------------------------------------------------------
# Parsing
# --------------------------------------------------------------------------


def _build(fields: Mapping[str, Any], where: Where, body_names: Sequence[str] | None) -> Event:
    kind = fields.get("event")
    if kind is None:
        raise where.error("B060", None, "no event kind", "start with the kind: " + ", ".join(KINDS))
    kind = str(kind).strip()
    if kind not in KINDS:
        from .diagnostics import did_you_mean

        raise where.error("B060", "event", f"unknown event kind {kind!r}",
                          did_you_mean(kind, list(KINDS)) or "kinds: " + ", ".join(KINDS))
    req, opt = KINDS[kind]
    for k in fields:
        if k != "event" and k not in req and k not in opt:
            from .diagnostics import did_you_mean

            raise where.error("B060", k, f"unknown field {k!r} of a {kind} event",
                              did_you_mean(k, list(req + opt)) or f"a {kind} event has: " + ", ".join(req + opt))
    for k in req:
        if k not in fields or fields[k] is None or str(fields[k]).strip() == "":
            raise where.error("B060", None, f"a {kind} event needs {k!r}", "its fields: " + ", ".join(req + opt))

    def q(k, dim, what):
        try:
            return _quantity(fields[k], dim, what)
        except ValueError as e:
            raise where.error("B061", k, str(e)) from None

    if "t" in req:
        t0 = t1 = q("t", TIME, "a time")
    else:
        t0, t1 = q("from", TIME, "a time"), q("to", TIME, "a time")
        if not t1 > t0:
            raise where.error("B061", "to", f"'to' ({t1:g} s) must be after 'from' ({t0:g} s)")
    if t0 < 0:
        raise where.error("B061", "t" if "t" in req else "from", f"a time before the start ({t0:g} s)")
    ev: dict[str, Any] = {"kind": kind, "t0": t0, "t1": t1, "where": where}
    if kind in BODY_KINDS:
        body = str(fields.get("body", "trunk")).strip()
        if body_names is not None and body not in body_names:
            from .diagnostics import did_you_mean

            raise where.error("B062", "body", f"unknown body {body!r}",
                              did_you_mean(body, list(body_names)) or "bodies: " + ", ".join(body_names))
        key = "J" if kind == "impulse" else "F"
        try:
            ev["vector"] = _vector(fields[key], IMPULSE if kind == "impulse" else FORCE,
                                   "an impulse (N*s)" if kind == "impulse" else "a force (N)")
        except ValueError as e:
            raise where.error("B061", key, str(e)) from None
        ev["body"] = body
    elif kind in PARAM_KINDS:
        ev["param"] = str(fields["param"]).strip()
        ev["value"] = str(fields["value"]).strip()
        if fields.get("start") is not None:
            ev["start"] = str(fields["start"]).strip()
        if fields.get("every") is not None:
            ev["every"] = q("every", TIME, "a time")
            if not ev["every"] > 0:
                raise where.error("B061", "every", "a ramp's update interval must be positive")
    else:
        ev["signal"] = str(fields["signal"]).strip()
    return Event(**ev)


_WORD = re.compile(r"(?:^|\s)([A-Za-z_]\w*)=")


def parse_event_text(text: str, body_names: Sequence[str] | None = None) -> Event:
    """One ``--event`` option: ``KIND KEY=VALUE ...`` (a value runs to the next ``KEY=``)."""
    s = text.rstrip()
    m = re.match(r"\s*(\S+)", s)
    if not m:
        raise Where("--event", text=text).error("B060", None, "empty event", "e.g. --event 'impulse t=5s J=0,0.5,0 N*s'")
    fields: dict[str, Any] = {"event": m.group(1)}
    cols = [("event", m.start(1))]
    rest_at = m.end(1)
    keys = list(_WORD.finditer(s, rest_at))
    where0 = Where("--event", text=text, cols=tuple(cols))
    if keys and s[rest_at:keys[0].start(1)].strip():
        junk = s[rest_at:keys[0].start(1)].strip()
        raise Where("--event", text=text, cols=((None, rest_at + 1),)).error(
            "B060", None, f"{junk!r} is not KEY=VALUE", "write the fields as KEY=VALUE, e.g. t=5s")
    if not keys and s[rest_at:].strip():
        raise where0.error("B060", None, f"{s[rest_at:].strip()!r} is not KEY=VALUE",
                           "write the fields as KEY=VALUE, e.g. t=5s")
    for n, k in enumerate(keys):
        end = keys[n + 1].start(1) if n + 1 < len(keys) else len(s)
        name = k.group(1)
        if name in fields:
            raise Where("--event", text=text, cols=((name, k.start(1)),)).error(
                "B060", name, f"field {name!r} given twice")
        fields[name] = s[k.end():end].strip()
        cols.append((name, k.end()))
    return _build(fields, Where("--event", text=text, cols=tuple(cols)), body_names)


def parse_event_entries(src, entries: Iterable[Any], body_names: Sequence[str] | None = None,
                        prefix: tuple = ("events",)) -> list[Event]:
    """The ``events:`` list of a YAML file loaded with locations (``src``: yamlsrc.Located)."""
    out = []
    for i, e in enumerate(entries):
        kp = prefix + (i,)
        if not isinstance(e, Mapping):
            raise UserError("B060", f"{src.where(kp)}: at '{'.'.join(map(str, kp))}': an event is a mapping "
                                    f"such as {{event: impulse, t: 5 s, J: \"0, 0.5, 0 N*s\"}}")
        places = tuple((k, src.where(kp + (k,))) for k in e)
        where = Where(src.where(kp), places=places)
        out.append(_build(dict(e), where, body_names))
    return out


# --------------------------------------------------------------------------
# Schedules (shared by body and bodyless runs)
# --------------------------------------------------------------------------


def step_of(t: float, dt: float) -> int:
    return int(round(t / dt))


def event_steps(ev: Event, dt: float) -> tuple[int, int]:
    """(first step, end step) of an event: an instant is [k, k + 1), an interval [k0, k1)."""
    k0 = step_of(ev.t0, dt)
    if ev.kind in ("impulse", "step", "cut"):
        return k0, k0 + 1
    return k0, max(k0 + 1, step_of(ev.t1, dt))


def param_schedule(ev: Event, dt: float, v_start: float, v_end: float) -> list[tuple[int, float]]:
    """(step, value) updates of a step or ramp event: a step sets its value at its step; a ramp
    is applied every ``every`` seconds (default ``RAMP_EVERY``, rounded to steps) from ``from``
    to ``to`` (the value at each update's time, exactly ``value`` at ``to``) and holds between
    updates."""
    k0 = step_of(ev.t0, dt)
    if ev.kind == "step":
        return [(k0, v_end)]
    k1 = step_of(ev.t1, dt)
    out = []
    k = k0
    every = max(1, int(round((ev.every or RAMP_EVERY) / dt)))
    while k < k1:
        f = (k * dt - ev.t0) / (ev.t1 - ev.t0)
        out.append((k, v_start + (v_end - v_start) * min(max(f, 0.0), 1.0)))
        k += every
    out.append((k1, v_end))
    return out


def refuse_body_events(events: Sequence[Event]) -> None:
    """B062 for an impulse or force in a run without a body (a bodyless run, a fictive target)."""
    for e in events:
        if e.kind in BODY_KINDS:
            raise e.error("B062", "body", f"a {e.kind} event needs a body; this run has none",
                          "run a body scenario (npgc sim hindlegs ...), or drop the event")


def check_circuit_names(events: Sequence[Event], model_name: str, table: Mapping[str, Any],
                        signals: Sequence[str]) -> None:
    """The names an event gives the circuit, checked at the event's place: a cut's signal (B064), a
    step's or ramp's parameter (B063) and its ``value`` and ``start`` (B061). ``table``: the
    circuit's symbol table (lang.symbols.symbol_table). Shared by the runs (ParamEvents) and by
    the sweep and tune files, which check their events when they load."""
    from .diagnostics import did_you_mean
    from .lang.symbols import parse_override

    for e in events:
        if e.kind == "cut" and e.signal not in signals:
            raise e.error("B064", "signal", f"{e.signal!r} is not a signal of circuit {model_name}",
                          did_you_mean(e.signal, list(signals)) or
                          ("its signals: " + ", ".join(signals[:12]) + (" ..." if len(signals) > 12 else "")
                           if signals else "this circuit reads no signals"))
        if e.kind not in PARAM_KINDS:
            continue
        if e.param not in table:
            raise e.error("B063", "param", f"{e.param!r} is not a parameter of circuit {model_name}",
                          did_you_mean(e.param, list(table)) or "`npgc sim ... --list-params` lists them")
        for key, text in (("value", e.value), ("start", e.start)):
            if text is not None:
                try:
                    parse_override(table, f"{e.param}={text}")
                except UserError as x:
                    raise e.error("B061", key, x.message.split(": ", 1)[-1], x.hint) from None


class ParamEvents:
    """The step, ramp and cut events of a run, resolved against its compiled circuit.

    ``updates``: sorted (step, [(name, SI value), ...]) (a ramp every ``RAMP_EVERY``); :meth:`arrays_at` gives the P, I and D
    arrays for the parameter values in effect after an update. Parameters whose P entries are
    affine in them over the values the updates take (a drive, a level, a weight that keeps its
    sign: checked at three values) are updated from per-parameter slopes and ``kernel.prepare``
    (microseconds), after an exact first update where the value before it is off that line (a
    weight ramped in from 0, whose channel changes at 0); any other is evaluated exactly, the
    symbols it reaches only (``reevaluate_symbols``) and their slots of P and I (``update_params``):
    about 0.3 ms per update on the whole cat, where a whole ``Compiled.arrays`` takes 8–13 ms.
    ``cuts``: (step, signal name) of the cut events."""

    def __init__(self, events: Sequence[Event], compiled, overrides: Mapping[str, float] | None, dt: float,
                 signals: Sequence[str]):
        from .lang.symbols import parse_override, symbol_table

        self.comp = compiled
        self.dt = dt
        self.overrides = dict(overrides or {})
        table = symbol_table(compiled.model)
        check_circuit_names(events, compiled.model.name, table, signals)
        evs = sorted([e for e in events if e.kind in PARAM_KINDS], key=lambda e: e.t0)
        self.cuts: list[tuple[int, str]] = [(step_of(e.t0, dt), e.signal) for e in events if e.kind == "cut"]
        values0, P0, _, I0, D0 = compiled.arrays(self.overrides, dt)
        self.base = {k: float(v) for k, v in values0.items()}
        self.P0, self.I0 = P0, I0

        def conv(e: Event, text: str, key: str) -> tuple[str, float]:  # checked by check_circuit_names
            return parse_override(table, f"{e.param}={text}")

        timeline: dict[str, list[tuple[int, float]]] = {}
        ups: dict[int, list[tuple[str, float]]] = {}

        def value_before(name: str, k: int) -> float:
            v = self.base[name]
            for kk, vv in timeline.get(name, []):
                if kk <= k:
                    v = vv
            return v

        self.names: list[str] = []
        for e in evs:
            name, v_end = conv(e, e.value, "value")
            k0 = step_of(e.t0, dt)
            v_start = conv(e, e.start, "start")[1] if e.start is not None else value_before(name, k0)
            for k, v in param_schedule(e, dt, v_start, v_end):
                ups.setdefault(k, []).append((name, v))
                timeline.setdefault(name, []).append((k, v))
            if name not in self.names:
                self.names.append(name)
        self.updates = sorted(ups.items())
        self.cur = dict(self.base)
        # slopes of P in each parameter, where P is affine in it and I does not change
        self.slopes: dict[str, Any] = {}
        import numpy as np

        touched = np.zeros(P0.shape, dtype=int)
        # a parameter whose value before its first update is off the line the updates lie on (a
        # weight ramped in from 0 changes its channel at 0): its first update is evaluated exactly,
        # and the slopes hold from there
        self.refresh: set[str] = set()
        for name in self.names:
            vals = [v for _, v in timeline[name]]  # the values the run's updates take
            lo, hi = min(vals), max(vals)
            if hi == lo:
                lo, hi = min(lo, self.base[name]), max(hi, self.base[name])
            if hi == lo:
                hi = lo + 1.0
            Pa = compiled.arrays({**self.overrides, name: lo}, dt)[1:4:2]
            Pb = compiled.arrays({**self.overrides, name: hi}, dt)[1:4:2]
            Pm = compiled.arrays({**self.overrides, name: 0.5 * (lo + hi)}, dt)[1:4:2]
            same = (Pa[0] == Pb[0]) & (Pa[0] == Pm[0])  # entries it does not touch (inf included)
            fin = np.isfinite(Pa[0]) & np.isfinite(Pb[0]) & np.isfinite(Pm[0])
            S = np.where(same, 0.0, (np.where(fin, Pb[0], 0.0) - np.where(fin, Pa[0], 0.0)) / (hi - lo))
            affine = (bool(np.all(same | fin)) and np.array_equal(Pa[1], Pb[1]) and np.array_equal(Pa[1], Pm[1])
                      and np.allclose(Pm[0][fin], 0.5 * (Pa[0][fin] + Pb[0][fin]), rtol=1e-12, atol=1e-300))
            if affine:
                c = Pa[0] - S * lo
                self.slopes[name] = (S, c)
                touched += (S != 0)
                pred = np.where(same, Pa[0], c + S * self.base[name])  # the line at the value before
                on_line = np.array_equal(Pa[1], I0) and np.allclose(pred, P0, rtol=1e-12, atol=1e-300, equal_nan=True)
                if not on_line:
                    self.refresh.add(name)
        if np.any(touched > 1):  # two parameters in one entry: no superposition
            self.slopes = {}
            self.refresh = set()
        self.exact = [n for n in self.names if n not in self.slopes]
        self._values: dict[str, float] | None = None  # the symbols at the last exact update
        self._at: dict[str, float] = {}  # the event parameters' values then

    def _exact_arrays(self):
        """The arrays for the current values, evaluated exactly: the symbols that the values
        changed since the last exact update reach are evaluated again (``reevaluate_symbols``:
        the same floats as a whole evaluation) and their P and I slots refilled in place
        (``update_params``); the first time, the whole arrays are filled from the symbols."""
        import numpy as np

        from .lang.symbols import SymbolGraph, reevaluate_symbols
        from .lower import update_params

        changed = [n for n in self.names if self._at.get(n) != self.cur[n]]
        ov = {**self.overrides, **{n: self.cur[n] for n in self.names}}
        if self._values is None:
            self._graph = SymbolGraph(self.comp.model)
            self._values = reevaluate_symbols(self.comp.model, self.base, ov, changed, self._graph)
            _, self._Px, _, self._Ix, D = self.comp.arrays_of(self._values, self.dt)
        else:
            self._values = reevaluate_symbols(self.comp.model, self._values, ov, changed, self._graph)
            update_params(self.comp.layout, self._Px, self._Ix, self._values, changed + self._graph.reached(changed))
            D = np.zeros(self.comp.layout.n_d)
            self.comp.kernel.prepare(self._Px, self.dt, D)
        self._at = {n: self.cur[n] for n in self.names}
        return self._Px.copy(), self._Ix.copy(), D

    def arrays_at(self, k_updates: Sequence[tuple[str, float]]):
        """Apply the (name, value) updates of one step; the new (P, I, D)."""
        import numpy as np

        for name, v in k_updates:
            self.cur[name] = v
        if self.exact:
            return self._exact_arrays()
        if not hasattr(self, "_P"):
            self._P = self.P0.copy()
            self._I = self.I0
            self._D = np.zeros(self.comp.layout.n_d)
            self._nz = {n: np.flatnonzero(self.slopes[n][0]) for n in self.names}
            k_updates = [(n, self.cur[n]) for n in self.names]
        first = self.refresh & {name for name, _ in k_updates}
        if first:  # off the line until now: this update exactly, the slopes from here on
            self.refresh -= first
            P, I, D = self._exact_arrays()
            self._P[:] = P
            self._I = I
            return self._P, self._I, D
        P = self._P
        for name, _ in k_updates:
            S, c = self.slopes[name]
            nz = self._nz[name]
            P[nz] = c[nz] + S[nz] * self.cur[name]
        self.comp.kernel.prepare(P, self.dt, self._D)
        return P, self._I, self._D
