"""A body run's whole state at its end as start values (``npgc sim --save-state FILE``).

The file is an overrides file (``set:``, as ``npgc tune`` writes ``best.yaml``): a scenario's
``set_files:``, ``npgc sim --set-file`` or a sweep's ``set_files`` start a run from it. It
holds, after the run's last step:

* every state of the circuit's neurons (``<path>.<state>.init``: the layout's start values);
* every joint's angle and speed (``<leg>.<joint>``, ``<leg>.<joint>.speed``);
* every muscle's activation (``<leg>.<muscle>.activation``);
* the root: a FreeJoint trunk's height, roll and pitch and its six velocities in the frame of
  its heading (``start_height``, ``start_roll``, ``start_pitch``, ``start_speed``,
  ``start_lateral_speed``, ``start_vertical_speed``, ``start_omega_x/y/z``); the heading becomes
  the start's x axis and the position the origin (flat, level ground: neither changes the
  motion). A support rig's pitch, pitch rate and forward speed (``start_pitch``,
  ``start_omega_y``, ``start_speed``);
* ``solve_feet: 0`` and ``<leg>.foot_still: 0`` (the angles and speeds are the run's own).

Not carried: the circuit's summed inputs (its channels: a start evaluates the outputs with
every channel at 0, docs/internals.md), so a neuron whose output is a function of its inputs
(a relay, a variable gain, the motor neurons) starts from zero input and refills in a step, or
one step per such unit in a chain; the tendon fibres' velocities (their lengths start at
equilibrium at the given activation, as every start does); DART's contact solver state; and the
scenario's events (a ramp or a step in progress restarts from the scenario's values). On the
walking cat the run from a snapshot follows the original to 0.1 deg of roll and pitch and 0.5 mm
of height 50 ms later (tests/test_start_state.py).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..errors import UserError
from . import muscles as MK

__all__ = ["end_state", "write_state", "angle_names"]


def end_state(scenario, layout, result) -> dict[str, float]:
    """The start values (SI) that put a run of ``scenario`` where ``result`` ended. ``layout``
    is the compiled circuit's (``compiled.layout``); ``result`` a ``SimResult`` of
    ``run_circuit`` / ``run_bound``."""
    from .world import build_world

    if result.final_q is None or result.final_x is None:
        raise UserError("E096", "the run left no final state to save")
    if result.status != "ok":
        raise UserError("E096", f"the run stopped ({result.status}): its state is not saved",
                        "save the state of a run that ends normally")
    bw = build_world(scenario)
    q, dq, X, BS = result.final_q, result.final_dq, result.final_x, result.final_bs
    values: dict[str, float] = {}
    for xi, sym in layout.x0_symbols:
        values[sym] = float(X[xi])
    oms = 0  # npgdsl.body.bind: the muscles' states open the body state array
    act = {m.name: float(BS[oms + i * MK.MS + MK.MS_ACT]) for i, m in enumerate(bw.muscles)}
    for leg in scenario.legs:
        spec = scenario.body.legs[leg]
        for j in spec.joints:
            values[j.name] = float(q[bw.dof[j.name]])
            values[j.name + ".speed"] = float(dq[bw.dof[j.name]])
        for m in spec.muscles:
            values[f"{leg}.{m.short}.activation"] = act[f"{leg}.{m.short}"]
        values[f"{leg}.foot_still"] = 0.0
    if bw.root == "free":
        # R = Rz(yaw) Ry(pitch) Rx(roll) (the trace's angles); the start turns the heading to x
        from .sim import _rodrigues  # the trace's rotation of the FreeJoint's rotation vector

        R = _rodrigues(np.asarray(q[0:3], dtype=float)[None, :])[0]
        yaw = math.atan2(R[1, 0], R[0, 0])
        c, s = math.cos(yaw), math.sin(yaw)
        values.update({
            "start_height": float(q[5]), "start_roll": math.atan2(R[2, 1], R[2, 2]),
            "start_pitch": math.atan2(-R[2, 0], math.hypot(R[2, 1], R[2, 2])),
            "start_speed": float(c * dq[3] + s * dq[4]), "start_lateral_speed": float(-s * dq[3] + c * dq[4]),
            "start_vertical_speed": float(dq[5]), "start_omega_x": float(dq[0]),
            "start_omega_y": float(dq[1]), "start_omega_z": float(dq[2])})
    else:
        values.update({"start_pitch": float(q[1]), "start_speed": float(dq[0]), "start_omega_y": float(dq[1])})
    values["solve_feet"] = 0.0
    bad = [k for k, v in values.items() if not math.isfinite(v)]
    if bad:
        raise UserError("E096", f"the run's final state is not finite ({', '.join(bad[:3])}"
                                f"{' ...' if len(bad) > 3 else ''}): not saved")
    return values


def angle_names(scenario) -> set[str]:
    """The start values that are angles (written in rad): the joints' and the trunk's."""
    return {j.name for leg in scenario.legs for j in scenario.body.legs[leg].joints} | \
        {"start_roll", "start_pitch", "start_yaw"}


def write_state(path: str | Path, values: dict[str, float], namespace, header: str = "") -> Path:
    """Write ``values`` (SI) as an overrides file, each with its SI unit (it reads back
    exactly); ``namespace`` (``npgdsl.params.Namespace``) gives the dimensions."""
    angles = angle_names(namespace.scenario) if namespace.scenario is not None else set()
    from ..io.atomic import atomic_write_text
    from ..units import MASS, format_dim, is_dimensionless

    lines = [f"# {line}" for line in header.splitlines()] + ["set:"]
    for k, v in values.items():
        p = namespace.params.get(k)
        if p is None:
            raise UserError("E096", f"the state value '{k}' is no parameter of this run")
        unit = p.unit if p.unit is not None else ("kg" if p.dim == MASS else
                                                  "" if is_dimensionless(p.dim) else format_dim(p.dim))
        if unit == "1/s" and p.origin == "scenario":  # joint and trunk rates, for a reader
            unit = "rad/s"
        elif k in angles:
            unit = "rad"
        v = float(v)
        lines.append(f'  "{k}": "{v!r} {unit}"' if unit else f'  "{k}": {v!r}')
    return atomic_write_text(path, "\n".join(lines) + "\n")
