"""The front end's public entry points: source files -> :class:`~npgdsl.model.CheckedModel`.

The passes live one per module in :mod:`npgdsl.lang.passes` and run in the order of
:data:`PASSES` (this module is the driver):

    parse      files, their imports and `set` files -> syntax trees      (lang/passes/parse.py)
    resolve    syntax trees -> Program: global tables, kinds resolved    (resolve.py)
    elaborate  Program -> Netlist per circuit: templates instanced, names
               resolved to dotted paths, synergies expanded, symbols made (elaborate.py)
    setfiles   a circuit's `set "FILE"` values become symbol defaults     (setfiles.py)
    signs      each synapse's channel from its weight's final sign        (signs.py)
    units      every dimension check                                      (units.py)
    bindings   motor neurons of every declared muscle (a body, if given)  (bindings.py)
    assemble   Netlist -> CheckedModel                                    (assemble.py)
    lower      CheckedModel -> Layout                                     (npgdsl.lower)
    codegen    Layout -> kernel source                                    (npgdsl.codegen)

``check_files(paths, through=PASS)`` runs them and returns every model, every
diagnostic and each pass's value (``npgc compile --dump PASS``).
"""
from __future__ import annotations

import gc
import math
import os
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Iterable, Sequence

from . import model as M
from . import syntax as S
from .diagnostics import Diagnostic, did_you_mean, display_path  # noqa: F401 - display_path is public here
from .lang.dims import FOOT_QUANTITIES, SIGNAL_QUANTITIES  # noqa: F401 - public here
from .lang.passes.assemble import assemble
from .params import run_parameter_kind
from .lang.passes.bindings import BodyChecker, bindings
from .lang.passes.elaborate import elaborate
from .lang.passes.parse import parse_pass
from .lang.passes.resolve import Program, resolve
from .lang.passes.setfiles import apply_set_files
from .lang.passes.signs import signs
from .lang.passes.values import values
from .lang.passes.units import units

PASSES: tuple[tuple[str, str], ...] = (
    ("parse", "source text, imports and `set` files read -> syntax trees (grammar/npgdsl.lark)"),
    ("resolve", "global tables of kinds, modules, params and parts; kind bodies resolved"),
    ("elaborate", "templates instanced, names resolved to dotted paths, synergies expanded, symbols made"),
    ("setfiles", "a circuit's `set \"FILE\"` overrides applied to its symbols' defaults"),
    ("values", "every symbol's default evaluated: a finite number, no cycle"),
    ("signs", "each synapse's input channel chosen by the sign of its weight's final default"),
    ("units", "dimensions of kind equations, arguments and weights checked"),
    ("bindings", "signals, feet and motor neurons checked against the legs (and a body, if given)"),
    ("assemble", "the checked model (pydantic, JSON schema: npgc schema)"),
    ("lower", "the checked model -> flat arrays and offsets (npgdsl.lower)"),
    ("codegen", "the layout -> kernel source (npgdsl.codegen, templates in codegen/)"),
)
PASS_NAMES = tuple(n for n, _ in PASSES)


@dataclass(frozen=True)
class CheckResult:
    models: tuple[M.CheckedModel, ...]
    diagnostics: tuple[Diagnostic, ...]
    sources: dict[str, str] = field(default_factory=dict)
    # pass name -> its value: the whole program's for parse and resolve, else circuit name -> value
    stages: dict[str, Any] = field(default_factory=dict)
    # every file the parse pass read or looked for ((absolute path, sha256 or None), see
    # lang.passes.parse.Parsed.inputs), or None when a text came from ``sources``
    inputs: tuple[tuple[str, str | None], ...] | None = ()

    @property
    def ok(self) -> bool:
        return not any(d.severity == "error" for d in self.diagnostics)


def _dedupe(diags: Iterable[Diagnostic]) -> tuple[Diagnostic, ...]:
    seen, out = set(), []
    for d in diags:
        key = (d.code, d.message, d.span.path if d.span else None, d.span.line if d.span else None,
               d.span.col if d.span else None)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return tuple(out)


def check_files(paths: Sequence[str], sources: dict[str, str] | None = None,
                body_checker: BodyChecker | None = None, circuit: str | None = None,
                require_circuit: bool = False, through: str = "assemble") -> CheckResult:
    """Run the passes up to ``through`` (default: the front end, ``assemble``; ``codegen``
    runs lower and codegen too) on each of ``paths`` (with its imports).

    Each file named is checked as a program of its own (so two files may both
    declare ``circuit C``); files without a ``circuit`` are checked as
    libraries (their kinds and modules). ``body_checker``, if given, adds the
    diagnostics of binding each model to a body. Never raises for a user's mistake.
    """
    if through not in PASS_NAMES:
        raise ValueError(f"no pass named {through!r}")
    with _no_cycle_collection():
        return _check_files(paths, sources, body_checker, circuit, require_circuit, through)


@contextmanager
def _no_cycle_collection():
    """The passes build millions of small acyclic objects for a large circuit; Python's cycle
    collector would walk all live ones again and again (a 100 k-neuron check spent more than
    half its time there). Reference counting still frees everything; the collector resumes
    (if it was on) when the passes end."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _check_files(paths, sources, body_checker, circuit, require_circuit, through) -> CheckResult:
    models: list[M.CheckedModel] = []
    diags: list[Diagnostic] = []
    srcs: dict[str, str] = {}
    stages: dict[str, Any] = {}
    inputs: list | None = []
    for p in paths:
        r = _check_one(p, sources, body_checker, circuit, require_circuit, through)
        models.extend(r.models)
        diags.extend(r.diagnostics)
        srcs.update(r.sources)
        inputs = None if inputs is None or r.inputs is None else inputs + list(r.inputs)
        for name, value in r.stages.items():
            if name in ("parse", "resolve"):
                stages.setdefault(name, value)
            else:
                stages.setdefault(name, {}).update(value)
    diags = list(_dedupe(diags))
    return CheckResult(tuple(models) if not diags else tuple(), tuple(diags), srcs, stages,
                       tuple(dict.fromkeys(inputs)) if inputs is not None else None)


def _has_error(diags: Iterable[Diagnostic]) -> bool:
    return any(d.severity == "error" for d in diags)


def _check_one(path: str, sources, body_checker, circuit, require_circuit, through: str) -> CheckResult:
    last = PASS_NAMES.index(through)
    parsed, d0 = parse_pass([path], sources)
    srcs = {f.path: f.text for f in parsed.files}
    stages: dict[str, Any] = {"parse": parsed}
    diags = list(d0)
    if _has_error(d0):  # a file that did not parse or load: later passes would only report its echoes
        return CheckResult((), tuple(_dedupe(diags)), srcs, stages, parsed.inputs)
    prog, d1 = resolve(parsed)
    stages["resolve"] = prog
    diags.extend(d1)
    circuits = [c for c in prog.circuits if circuit is None or c == circuit]
    if circuit is not None and not circuits and not d0:
        diags.append(Diagnostic("E052", f"no circuit named '{circuit}' in {path}", None,
                                did_you_mean(circuit, prog.circuits)))
    root = next((f for f in parsed.files if os.path.realpath(f.path) == parsed.roots[0]), None)
    if root is not None and not root.items:
        diags.append(Diagnostic("E052", f"{path} is empty: no circuit, kind or module",
                                M.Span(path=root.path, line=1, col=1), "write `circuit NAME { ... }`"))
    elif require_circuit and not prog.circuits and not d0:
        n_kinds = sum(isinstance(i, S.KindDecl) for i in root.items) if root is not None else 0
        n_mods = sum(isinstance(i, S.ModuleDecl) for i in root.items) if root is not None else 0
        diags.append(Diagnostic("E052", f"no circuit in {path} (a library of {n_kinds} kinds and {n_mods} "
                                        f"modules)", None, "a file to compile or run needs `circuit NAME { ... }`"))
    models = []
    units_diags = list(units(prog, None))
    for name in PASS_NAMES[2:]:
        stages[name] = {}
    for c in circuits:
        # elaborate -> setfiles -> signs: each runs only on an error-free netlist
        net, d2 = elaborate(prog, c)
        stages["elaborate"][c] = net
        if not _has_error(d2):
            net, d = apply_set_files(prog.modules[c], net, parsed.set_files, run_parameter_kind)
            stages["setfiles"][c] = net
            d2 += d
        if not _has_error(d2):
            net, d = values(prog, net)
            stages["values"][c] = net.defaults
            d2 += d
        if not _has_error(d2):
            net, d = signs(prog, net)
            stages["signs"][c] = net
            d2 += d
        diags.extend(d2)
        u = units(prog, net)
        units_diags.extend(u)
        b = bindings(net)
        diags.extend(b)
        if not d2 and not u and not b and not d0 and not d1:
            m = assemble(prog, net)
            stages["assemble"][c] = m
            if body_checker is not None:
                bd = list(body_checker(m))
                diags.extend(bd)
                if bd:
                    continue
            models.append(m)
    diags.extend(units_diags)
    diags = list(_dedupe(diags))
    diags.sort(key=lambda d: (d.span.path if d.span else "", d.span.line if d.span else 0,
                              d.span.col if d.span else 0))
    if not diags and last >= PASS_NAMES.index("lower"):
        from .lower import lower

        for m in models:
            stages["lower"][m.name] = lower(m)
        if last >= PASS_NAMES.index("codegen"):
            from .codegen import generate

            for m in models:
                stages["codegen"][m.name] = generate(stages["lower"][m.name])
    for name in PASS_NAMES[last + 1:]:
        stages.pop(name, None)
    return CheckResult(tuple(models) if not diags else tuple(), tuple(diags), srcs, stages, parsed.inputs)


def _jsonable(x: Any) -> Any:
    import dataclasses

    if isinstance(x, M.Frozen):
        return x.model_dump(mode="json")
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        out = {"node": type(x).__name__}
        for f in dataclasses.fields(x):
            if f.name == "text":
                continue
            out[f.name] = _jsonable(getattr(x, f.name))
        return out
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    return x


def dump_stage(result: CheckResult, stage: str) -> str:
    """The value a front-end pass produced, as JSON (``npgc compile --dump STAGE``)."""
    import json

    if stage == "assemble":
        value: Any = [m.model_dump(mode="json") for m in result.models]
    elif stage == "parse":
        value = [_jsonable(f) for f in result.stages["parse"].files]
    elif stage == "resolve":
        prog: Program = result.stages["resolve"]
        value = {"kinds": _jsonable(prog.kinds), "modules": sorted(prog.modules), "params": sorted(prog.params),
                 "parts": sorted(prog.parts), "circuits": list(prog.circuits)}
    elif stage == "elaborate":
        value = {name: {"neurons": _jsonable(n.neurons), "synapses": _jsonable(n.synapses),
                        "symbols": _jsonable(n.symbols), "signals": _jsonable(n.signals),
                        "legs": _jsonable(n.legs), "actuators": _jsonable(n.actuators)}
                 for name, n in result.stages.get("elaborate", {}).items()}
    elif stage in ("units", "bindings"):
        value = [{"code": d.code, "message": d.message, "at": _jsonable(d.span)} for d in result.diagnostics]
    else:
        raise KeyError(stage)
    return json.dumps(value, indent=1)


__all__ = ["check_files", "CheckResult", "PASSES", "PASS_NAMES", "BodyChecker", "dump_stage",
           "display_path", "SIGNAL_QUANTITIES", "FOOT_QUANTITIES"]
