"""The runner of tools/acceptance.py: run a walking experiment through the product path
(``npgdsl.body.sim.run_circuit``) with a *candidate* (changes to the body file, the scenario's
parameters and the circuit's ``param``s) under a *perturbation* (one condition of the
robustness battery). The gait is judged by ``npgdsl.analysis.walks`` (the analysis lives in
npgdsl; tuning is ``npgc tune`` with the ``walks`` metrics, docs/sweeps.md).

A candidate is a flat dict of named values:

    "body:<dotted key path in the body YAML>"   a string with a unit ("44 N", "1.5 cm") or None
                                                 (None deletes the key; used to swap keys such as
                                                 PB's ``natural_length`` for ``l0``)
    "scn:<scenario parameter>"                   SI float (support_height, LH.hip, ...)
    "circ:<circuit param>"                       SI float (ip_drive, moss_gate, ...)

The body is rebuilt from the YAML data with the changes applied and validated by the same
pydantic schema and resolver as ``load_body``, so a candidate means exactly what the same
values written into ``circuits/bodies/cat.yaml`` mean.

A perturbation is a dict ``{param: (op, value)}`` on scenario parameters, ``op`` one of
``set``, ``add``, ``mul``. ``BATTERY`` lists the standard conditions.
"""
from __future__ import annotations

import copy
import dataclasses
import math
from pathlib import Path
from typing import Any, Mapping


ROOT = Path(__file__).resolve().parents[1]
CIRCUITS = {"hindlegs": "circuits/hindlegs.circuit", "forelegs": "circuits/forelegs.circuit",
            "cat": "circuits/cat_walk.circuit"}
LEGS = {"hindlegs": ("LH", "RH"), "forelegs": ("LF", "RF"), "cat": ("LH", "RH", "LF", "RF")}
JOINTS = {"hindlegs": ("hip", "knee", "ankle"), "forelegs": ("shoulder", "elbow", "wrist")}
LEG_TYPE = {"hindlegs": "hind", "forelegs": "fore"}
NEURON_PREFIXES = ("LH.npg.", "RH.npg.", "LF.npg.", "RF.npg.")

# A support moved by dh starts with the trunk pitched so that the legs' girdle starts at the
# same height (girdle 0.28 m from the pivot; hind: + pitch = front lower, so a higher front
# support needs a more negative pitch; fore: the pivot is at the rear, the opposite sign);
# without it a raised support leaves the stance foot of the start posture in the air.
PIVOT_TO_GIRDLE = 0.28


def support_shift(exp: str, dh: float) -> dict[str, tuple[str, float]]:
    """Support moved by ``dh``; the trunk starts pitched so that the girdle starts at the same
    height, and the girdle joints of both legs turned back by the same angle, so that the legs
    start in the same posture in the world frame (their start angles are relative to the trunk)."""
    sign = -1.0 if exp == "hindlegs" else 1.0
    dp = sign * math.asin(dh / PIVOT_TO_GIRDLE)
    j0 = JOINTS[exp][0]
    out = {"support_height": ("add", dh), "start_pitch": ("add", dp)}
    for leg in LEGS[exp]:
        out[f"{leg}.{j0}"] = ("add", -dp)
    return out


# The robustness battery: name -> perturbation. "dt/2" is also the convergence check.
BATTERY: dict[str, dict[str, tuple[str, float]]] = {
    "nominal": {},
    "dt/2": {"dt": ("mul", 0.5)},
    "support+1cm": support_shift("hindlegs", 0.01),
    "support-1cm": support_shift("hindlegs", -0.01),
    "fmax*0.9": {"fmax_scale": ("set", 0.9)},
    "fmax*1.1": {"fmax_scale": ("set", 1.1)},
    "v0=0.3": {"start_speed": ("set", 0.3)},
    "v0=0.8": {"start_speed": ("set", 0.8)},
    "damping*0.75": {"support_damping": ("mul", 0.75)},
    "damping*1.33": {"support_damping": ("mul", 1.33)},
    "pitch-1.5deg": {"start_pitch": ("add", math.radians(-1.5))},
    "stance hip-4deg": {"LH.hip": ("add", math.radians(-4))},
    "stance hip+4deg": {"LH.hip": ("add", math.radians(4))},
    "v0=0.6": {"start_speed": ("set", 0.6)},
}
FORE_BATTERY: dict[str, dict[str, tuple[str, float]]] = {
    k: v for k, v in BATTERY.items() if not k.startswith(("damping", "pitch", "stance"))}
FORE_BATTERY.update({"support+1cm": support_shift("forelegs", 0.01), "support-1cm": support_shift("forelegs", -0.01),
                     "push*0.5": {"push": ("mul", 0.5)}, "push*1.5": {"push": ("mul", 1.5)}})


def battery_for(scenario: str) -> dict:
    return BATTERY if scenario == "hindlegs" else FORE_BATTERY


# --------------------------------------------------------------------------
# Building and running
# --------------------------------------------------------------------------


def _set_path(d: dict, path: str, value):
    keys = path.split(".")
    for k in keys[:-1]:
        d = d.setdefault(k, {})
    if value is None:
        d.pop(keys[-1], None)
    else:
        d[keys[-1]] = copy.deepcopy(value)


class Runner:
    """Compiles the experiment's circuit once and runs candidates under perturbations.

    One per process (tools/acceptance.py's workers each build one)."""

    def __init__(self, scenario: str, scenario_path: str | None = None):
        from npgdsl.body.bind import body_checker
        from npgdsl.body.scenario import load_scenario
        from npgdsl.io.yamlsrc import load_located
        from npgdsl.frontend import check_files
        from npgdsl.run import compile_model

        self.name = scenario
        self.base = load_scenario(scenario_path or scenario)
        self.body_src = load_located(self.base.body.path, "B001")
        res = check_files([str(ROOT / CIRCUITS[scenario])], body_checker=body_checker(self.base.body, self.base.legs))
        if not res.ok:
            raise SystemExit(f"{CIRCUITS[scenario]} does not check")
        self.model = res.models[0]
        self.compiled = compile_model(self.model)

    def body(self, cand: Mapping[str, Any]):
        from npgdsl.body.schema import BodyFile, resolve

        changes = {k[5:]: v for k, v in cand.items() if k.startswith("body:")}
        if not changes:
            return self.base.body
        data = copy.deepcopy(self.body_src.data)
        for path, v in changes.items():
            _set_path(data, path, v)
        return resolve(BodyFile.model_validate(data), self.body_src)

    def scenario(self, cand: Mapping[str, Any], perturb: Mapping[str, tuple[str, float]] | None = None):
        params = dict(self.base.params)
        params.update({k[4:]: float(v) for k, v in cand.items() if k.startswith("scn:")})
        for k, (op, v) in (perturb or {}).items():
            if op == "set":
                params[k] = v
            elif op == "add":
                params[k] = params.get(k, 0.0) + v
            elif op == "mul":
                params[k] = params.get(k, 0.0) * v
            else:
                raise ValueError(op)
        return dataclasses.replace(self.base, body=self.body(cand), params=params)

    def run(self, cand: Mapping[str, Any], perturb=None, duration: float = 12.0, neurons=NEURON_PREFIXES,
            events=()):
        """(SimResult, scenario) of one run (``events``: npgdsl.events.Event, e.g. a push). The
        circuit values of the scenario's ``set_files`` apply, the candidate's ``circ:`` over them."""
        from npgdsl.body.sim import run_circuit

        sc = self.scenario(cand, perturb)
        circ = {**sc.circuit_overrides(self.model), **{k[5:]: float(v) for k, v in cand.items() if k.startswith("circ:")}}
        res, _ = run_circuit(self.model, sc, None, circ or None, compiled=self.compiled, duration=duration,
                             neurons=neurons, events=events)
        return res, sc

    def mass(self) -> float:
        """The whole body's mass (kg), as DART has it."""
        from npgdsl.body.world import build_world

        return float(build_world(self.base).skel.getMass())


class Verdicts:
    """A report's markdown lines and its verdict: ``row`` adds a measure with pass/FAIL, and
    ``ok`` stays True while every row passes."""

    def __init__(self, lines: list[str]):
        self.lines = lines
        self.ok = True

    def row(self, name, val, target, good) -> None:
        self.ok &= bool(good)
        self.lines.append(f"| {name} | {val} | {target} | {'pass' if good else '**FAIL**'} |")


def fmt(v, f=".3f", each=".0f") -> str:
    """A table cell: '-' for None, yes/no, ``a .. b`` for a range (each end in ``each``)."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (tuple, list)):
        return " .. ".join(fmt(x, each) for x in v)
    return f"{v:{f}}"


# --------------------------------------------------------------------------
# Judging a gait: npgdsl.analysis.walks (one place)
# --------------------------------------------------------------------------


def judge(res, sc, experiment: str, settle: float = 2.0) -> dict:
    """Gait metrics of one run plus the battery verdict ``walks`` (npgdsl.analysis.walks.judge)."""
    from npgdsl.analysis.walks import judge as _judge

    return _judge(res.trace, res.status, sc.body, LEGS[experiment], settle, t_end=res.t_end)


def joint_timing(trace, experiment: str, settle: float = 2.0) -> dict:
    from npgdsl.analysis.walks import joint_timing as _jt

    return _jt(trace, LEGS[experiment], settle)


def timing_ok(tm: dict, experiment: str) -> dict:
    from npgdsl.analysis.walks import timing_ok as _ok

    return _ok(tm, LEGS[experiment])
