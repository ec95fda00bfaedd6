"""Scenario files: which legs, which root (a support rig or a FreeJoint), the start state and
the run's named parameters. Every knob is a named parameter that ``--set NAME=VALUE``
overrides (docs/body.md lists them), and so is every number of the body file, as
``body.<key path>`` (:mod:`npgdsl.body.overrides`). A scenario file may import overrides files
(``set_files:``, as ``npgc tune`` writes ``best.yaml``): their scenario and body values are
applied when the file is loaded, their circuit symbols are kept for the circuit that runs
(:meth:`Scenario.circuit_overrides`). Codes: B050 (bad file), B051 (unknown key),
B052 (bad value), B053 (unknown name), B054 (bad --set).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal, Optional

from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import UserError
from ..model import Dim
from ..params import LEG_PARAM_RE, PARAMS, outside_domain  # the run's parameter names (shared with the language)
from ..resources import circuits_dir
from ..units import DIMENSIONLESS, LENGTH, describe_dim, parse_quantity
from .overrides import BodyParam, apply_overrides, body_params, body_value, is_body_name, relevance
from .catalog import scenario_dir
from .schema import ANGULAR_SPEED, SI, BodySpec, load_body
from ..io.yamlsrc import Located, load_located, raise_validation, suggest

ANGLE = DIMENSIONLESS




class _M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class StartLeg(_M):
    solve: Optional[str] = None  # the joint adjusted so that the foot's lowest point is at foot_height
    foot_still: bool = False  # set the leg's joint speeds so that the toe starts at rest (stance leg)


class ExtendingFile(_M):
    """A scenario file that starts from another scenario (``extends:``) and changes only its
    name, doc, parameters, circuit, overrides files and events (docs/scenarios.md)."""

    scenario: str
    extends: str  # a scenario name, or a .yaml path relative to this file
    doc: str = ""
    parameters: dict[str, object] = {}
    circuit: Optional[str] = None
    set_files: list[str] = []
    events: list[object] = []


class ScenarioFile(_M):
    scenario: str
    doc: str = ""
    body: str  # relative to circuits/ (or to this file)
    legs: list[str]
    root: Literal["support", "free"]
    support: Optional[str] = None  # a named support of the body (root: support)
    start: dict[str, StartLeg] = {}
    parameters: dict[str, object]
    circuit: Optional[str] = None  # the circuit `npgc sim` runs (relative to this file or to circuits/)
    set_files: list[str] = []  # overrides files (relative to this file), applied over `parameters`
    events: list[object] = []  # scenario events (npgdsl/events.py, docs/scenarios.md)


@dataclass
class Scenario:
    name: str
    doc: str
    path: str
    body: BodySpec
    legs: tuple[str, ...]
    root: str
    support: Optional[str]
    start: dict
    params: dict = field(default_factory=dict)  # name -> SI float
    param_dims: dict = field(default_factory=dict)
    source: Optional[Located] = None
    circuit: Optional[str] = None  # the file's `circuit:` (absolute path), else None (the default)
    set_files: tuple = ()  # the overrides files the file imports (absolute paths)
    circuit_sets: dict = field(default_factory=dict)  # name -> SetEntry: their circuit symbols
    events: tuple = ()  # npgdsl.events.Event, from the file's `events:` (and --event)

    def with_events(self, events) -> "Scenario":
        """A copy with more events (``npgc sim --event``), checked against this body's names."""
        return dataclasses.replace(self, events=tuple(self.events) + tuple(events)) if events else self

    def body_names(self) -> list[str]:
        from .events import body_names

        return body_names(self.body, self.legs)

    def param_dim(self, name: str):
        """The dimension of scenario parameter ``name`` (per-leg names included), or None."""
        return self.param_dims.get(name) or _param_dim(name, self.body, self.legs)

    def value(self, name: str) -> float:
        """The SI value of a scenario parameter or a body value ``body.<key path>``."""
        return body_value(self.body, name) if is_body_name(name) else float(self.params[name])

    def with_overrides(self, sets: dict[str, str] | list[str] | None, where: str = "--set",
                       check_domains: bool = True) -> "Scenario":
        """A copy with ``--set NAME=VALUE`` overrides applied (dimension-checked): scenario
        parameters, and body values ``body.<key path>`` (a new BodySpec). Messages begin with
        ``where``."""
        if not sets:
            return self
        if isinstance(sets, (list, tuple)):
            d = {}
            for s in sets:
                if "=" not in s:
                    raise UserError("B054", f"--set {s!r}: expected NAME=VALUE", "e.g. --set support_height=0.24m")
                k, v = s.split("=", 1)
                d[k.strip()] = v.strip()
            sets = d
        params = dict(self.params)
        dims = dict(self.param_dims)
        body_sets = {}
        for k, v in sets.items():
            if is_body_name(k):
                body_sets[k] = v
                continue
            dim = dims.get(k) or _param_dim(k, self.body, self.legs)
            if dim is None:
                names = set(params) | set(known_names(self.body, self.legs))
                raise UserError("B054", f"{where} {k}".strip() + f": unknown scenario parameter of '{self.name}'",
                                suggest(k, names))
            v = _convert(v, dim, f"{where} {k}".strip())
            params[k] = _in_domain(k, v, f"{where} {k}".strip()) if check_domains else v
            dims[k] = dim
        body = self._body_with(body_sets, where) if body_sets else self.body
        return dataclasses.replace(self, body=body, params=params, param_dims=dims)

    def with_values(self, values) -> "Scenario":
        """A copy with SI values (name -> float, as sweeps and tuning runs send them) of scenario
        parameters and body values."""
        if not values:
            return self
        params = dict(self.params)
        body = {}
        for k, v in values.items():
            if is_body_name(k):
                body[k] = SI(v)
            else:
                params[k] = _in_domain(k, float(v), k)
        sc = dataclasses.replace(self, params=params)
        return dataclasses.replace(sc, body=sc._body_with(body)) if body else sc

    def _body_with(self, values, where: str = "--set") -> BodySpec:
        base = self.body.base or self.body
        table = body_params(base)
        for k in values:
            p = table.get(k)
            if p is None:
                continue  # apply_overrides names it, with a did-you-mean
            why = relevance(p, base, self.legs, self.root, self.support, self.params)
            if why is not None:
                raise UserError("B054", f"{where} {k}".strip() + f": no effect in scenario '{self.name}': {why[0]}",
                                why[1])
        return apply_overrides(self.body, values, where)

    def body_parameters(self) -> list[BodyParam]:
        """The body values that matter to this scenario, with their current values (SI)."""
        base = self.body.base or self.body
        out = []
        for p in body_params(base).values():
            if relevance(p, base, self.legs, self.root, self.support, self.params) is None:
                out.append(dataclasses.replace(p, value=body_value(self.body, p.name)))
        return out

    def circuit_overrides(self, model) -> dict[str, float]:
        """The circuit symbols of the scenario's ``set_files`` as SI values for ``model`` (a
        CheckedModel), checked: an unknown name or a bad unit is an error at its entry."""
        if not self.circuit_sets:
            return {}
        from ..lang.symbols import parse_override, symbol_table

        table = symbol_table(model)
        out = {}
        for name, e in self.circuit_sets.items():
            if name not in table:
                names = list(table) + list(self.params) + list(PARAMS) + [p.name for p in self.body_parameters()]
                raise e.error("B053", f"'{name}' is not a parameter of scenario '{self.name}', of its body, "
                                      f"or of circuit '{model.name}'",
                              suggest(name, names) or f"`npgc sim {self.name} --list-params` lists them", key=True)
            try:
                _, v = parse_override(table, f"{name}={e.text()}")
            except UserError as x:
                raise e.error_from(x, "B052", key=False) from None
            out[name] = v
        return out


def _file_params(given, params: dict, dims: dict, body, legs, src, names) -> tuple[dict, dict]:
    """A scenario file's ``parameters:`` over ``params``: each known (B051), in its unit and
    domain (B052), at its place in the file."""
    for k, v in given.items():
        dim = _param_dim(k, body, legs)
        if dim is None:
            raise src.error("B051", ("parameters", k), f"unknown scenario parameter '{k}'", suggest(k, names), key=True)
        try:
            params[k] = _in_domain(k, _convert(v, dim, k), k)
        except UserError as e:
            raise src.error("B052", ("parameters", k), e.message.split(": ", 1)[-1])
        dims[k] = dim
    return params, dims


def _in_domain(name: str, value: float, where: str) -> float:
    why = outside_domain(name, value)
    if why is not None:
        raise UserError("B054", f"{where}: {why}")
    return value


def _convert(v, dim: Dim, where: str) -> float:
    if isinstance(v, bool):
        raise UserError("B054", f"{where}: expected a number, got {v!r}")
    if isinstance(v, (int, float)):
        if dim != DIMENSIONLESS and v != 0:
            raise UserError("B054", f"{where}: {v} needs a unit ({describe_dim(dim)})")
        return float(v)
    try:
        value, d = parse_quantity(str(v))
    except (KeyError, ValueError) as e:
        raise UserError("B054", f"{where}: cannot read {v!r} as a quantity ({e})")
    if d != dim:
        raise UserError("B054", f"{where}: expected {describe_dim(dim)}, got {v!r}, which is {describe_dim(d)}")
    return value


def _circuit_file(name: str, p: Path, src) -> str:
    """A scenario file's ``circuit:``: beside the scenario file, then in circuits/ (B053)."""
    for base in (p.parent, circuits_dir()):
        if (base / name).is_file():
            return str((base / name).resolve())
    raise src.error("B053", ("circuit",), f"circuit file not found: {name}",
                    f"paths are taken from the scenario file's folder ({p.parent}), then from circuits/")


def list_scenarios() -> list[tuple[str, str]]:
    out = []
    for p in sorted(scenario_dir().glob("*.yaml")):
        try:
            out.append((p.stem, load_scenario(p.stem).doc))
        except UserError as e:
            out.append((p.stem, f"(invalid: {e.message})"))
    return out


def load_scenario(name_or_path: str | Path, sets=None, _depth: int = 0) -> Scenario:
    p = Path(name_or_path)
    if not p.suffix:
        cand = scenario_dir() / f"{name_or_path}.yaml"
        if not cand.exists():
            raise UserError("B053", f"unknown scenario '{name_or_path}'",
                            suggest(str(name_or_path), [q.stem for q in scenario_dir().glob('*.yaml')]))
        p = cand
    src = load_located(p, "B050")
    if isinstance(src.data, dict) and "extends" in src.data:
        return _load_extending(src, p, _depth).with_overrides(sets)
    try:
        sf = ScenarioFile.model_validate(src.data)
    except ValidationError as e:
        raise_validation(src, e, ScenarioFile, "B051", "B052")
    bpath = Path(sf.body)
    if not bpath.is_absolute():
        for base in (circuits_dir(), p.parent):
            if (base / bpath).exists():
                bpath = base / bpath
                break
        else:
            raise src.error("B053", ("body",), f"body file not found: {sf.body}")
    body = load_body(bpath)
    for i, leg in enumerate(sf.legs):
        if leg not in body.legs:
            raise src.error("B053", ("legs", i), f"unknown leg '{leg}' (the body has {', '.join(body.legs)})",
                            suggest(leg, body.legs))
    if sf.root == "support":
        if sf.support is None:
            raise src.error("B052", ("support",), "root 'support' needs a named support", suggest("", body.supports))
        if sf.support not in body.supports:
            raise src.error("B053", ("support",), f"unknown support '{sf.support}'", suggest(sf.support, body.supports))
    for leg, st in sf.start.items():
        if leg not in sf.legs:
            raise src.error("B053", ("start", leg), f"unknown leg '{leg}'", suggest(leg, sf.legs), key=True)
        if st.solve is not None and st.solve not in [j.short for j in body.legs[leg].joints]:
            raise src.error("B053", ("start", leg, "solve"), f"unknown joint '{st.solve}'",
                            suggest(st.solve, [j.short for j in body.legs[leg].joints]))
    names = known_names(body, sf.legs)
    params, dims = _file_params(sf.parameters, {}, {}, body, sf.legs, src, names)
    for req in ("dt", "duration", "record_dt"):
        if req not in params:
            raise src.error("B052", ("parameters",), f"missing parameter '{req}'")
    circuit = _circuit_file(sf.circuit, p, src) if sf.circuit is not None else None
    sc = Scenario(sf.scenario, sf.doc, str(p), body, tuple(sf.legs), sf.root, sf.support, dict(sf.start),
                  params, dims, src, circuit)
    if sf.events:
        from ..events import parse_event_entries

        sc = dataclasses.replace(sc, events=tuple(parse_event_entries(src, sf.events, sc.body_names())))
    if sf.set_files:
        sc = _apply_set_files(sc, src, p, sf.set_files)
    return sc.with_overrides(sets)


def _apply_set_files(sc: Scenario, src: Located, p: Path, files: list[str]) -> Scenario:
    """Apply the overrides files of a scenario file, in order (a later file wins): scenario
    parameters and body values now, circuit symbols kept for the circuit (checked then)."""
    from ..io.setfile import read_set_file

    paths, circ = [], {}
    for i, f in enumerate(files):
        fp = Path(f) if Path(f).is_absolute() else p.parent / f
        if not fp.is_file():
            raise src.error("B050", ("set_files", i), f"overrides file not found: {f}",
                            f"paths are relative to the scenario file's folder ({p.parent})")
        paths.append(str(fp.resolve()))
        for e in read_set_file(fp, "B050", "B052"):
            if is_body_name(e.name) or _param_dim(e.name, sc.body, sc.legs) is not None:
                try:
                    sc = sc.with_overrides({e.name: e.value})
                except UserError as x:
                    unknown = "unknown body parameter" in x.message
                    raise e.error_from(x, "B053" if unknown else "B052") from None
                circ.pop(e.name, None)
            else:
                circ[e.name] = e
    return dataclasses.replace(sc, set_files=tuple(paths), circuit_sets=circ)


def known_names(body: BodySpec, legs) -> list[str]:
    """Every scenario parameter name of a body with these legs (for did-you-mean): the run
    parameters, and per leg its start angles and speeds, foot height, foot_still and each
    muscle's start activation."""
    out = list(PARAMS)
    for leg in legs:
        L = body.legs[leg]
        out += [f"{leg}.{j.short}" for j in L.joints] + [f"{leg}.{j.short}.speed" for j in L.joints]
        out += [f"{leg}.foot_height", f"{leg}.foot_still"] + [f"{leg}.{m.short}.activation" for m in L.muscles]
    return out


def _param_dim(k: str, body: BodySpec, legs) -> Dim | None:
    if k in PARAMS:
        return PARAMS[k][0]
    m = LEG_PARAM_RE.match(k)
    if m and m.group("leg") in legs:
        leg = body.legs[m.group("leg")]
        j = m.group("joint")
        if j == "foot_height" and m.group("what") is None:
            return LENGTH
        if j == "foot_still" and m.group("what") is None:
            return DIMENSIONLESS
        if m.group("what") == "activation":
            return DIMENSIONLESS if j in [x.short for x in leg.muscles] else None
        if j in [x.short for x in leg.joints]:
            return ANGULAR_SPEED if m.group("what") == "speed" else ANGLE
    return None


def _load_extending(src: Located, p: Path, depth: int) -> Scenario:
    """A scenario file with ``extends: BASE``: the base scenario (loaded and checked on its own),
    then this file's parameters (over the base's), circuit, ``set_files`` (after the base's) and
    events (after the base's)."""
    try:
        ef = ExtendingFile.model_validate(src.data)
    except ValidationError as e:
        raise_validation(src, e, ExtendingFile, "B051", "B052")
    if depth > 8:
        raise src.error("B052", ("extends",), "scenario files extend each other in a loop (or too deep)")
    ref = ef.extends
    if Path(ref).suffix:
        bp = Path(ref) if Path(ref).is_absolute() else p.parent / ref
        if not bp.is_file():
            raise src.error("B053", ("extends",), f"scenario file not found: {ref}",
                            f"paths are taken from the scenario file's folder ({p.parent})")
        base = load_scenario(bp, _depth=depth + 1)
    else:
        if not (scenario_dir() / f"{ref}.yaml").is_file():
            raise src.error("B053", ("extends",), f"unknown scenario '{ref}'",
                            suggest(ref, [q.stem for q in scenario_dir().glob('*.yaml')]))
        base = load_scenario(ref, _depth=depth + 1)
    params, dims = _file_params(ef.parameters, dict(base.params), dict(base.param_dims), base.body, base.legs, src,
                                list(base.params) + list(PARAMS))
    circuit = base.circuit
    if circuit is None and (circuits_dir() / f"{base.name}.circuit").is_file():
        circuit = str((circuits_dir() / f"{base.name}.circuit").resolve())  # the base's default circuit
    if ef.circuit is not None:
        circuit = _circuit_file(ef.circuit, p, src)
    sc = dataclasses.replace(base, name=ef.scenario, doc=ef.doc or base.doc, path=str(p), params=params,
                             param_dims=dims, source=src, circuit=circuit)
    if ef.set_files:
        new = _apply_set_files(sc, src, p, ef.set_files)
        sc = dataclasses.replace(new, set_files=tuple(base.set_files) + new.set_files,
                                 circuit_sets={**base.circuit_sets, **new.circuit_sets})
    if ef.events:
        from ..events import parse_event_entries

        sc = dataclasses.replace(sc, events=tuple(base.events) +
                                 tuple(parse_event_entries(src, ef.events, sc.body_names())))
    return sc
