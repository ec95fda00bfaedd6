"""The names of the parameter namespace that are not circuit symbols: a run's scenario
parameters, per-leg start values and body values (``body.<key path>``).

A name given to ``--set``, a scenario's or circuit's ``set`` file or a sweep is one of
* a circuit symbol (``npgdsl.symbols``: every ``param``, neuron parameter and weight);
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
    "trunk_mass": (MASS, "trunk mass (a half body carries its share)"),
    "trunk_com": (LENGTH, "forward offset of the trunk COM from the box centre"),
    "friction": (DIMENSIONLESS, "friction coefficient of feet and ground"),
    "fmax_scale": (DIMENSIONLESS, "factor on every muscle's maximal force"),
    "max_joint_speed": (ANGULAR_SPEED, "divergence bound on |dq| of the leg joints"),
    "activation_init": (DIMENSIONLESS, "initial activation of every muscle"),
    "solve_feet": (DIMENSIONLESS, "1: adjust each leg's 'solve' joint to put its foot at <leg>.foot_height; 0: angles as given"),
}
LEG_PARAM_RE = re.compile(r"^(?P<leg>[A-Za-z0-9_]+)\.(?P<joint>[A-Za-z0-9_]+)(?:\.(?P<what>speed))?$")


def run_parameter_kind(name: str, legs: Iterable[str]) -> str | None:
    """What a name that is no circuit symbol is, if it is a scenario or body parameter."""
    if name.startswith(BODY_PREFIX):
        return "a body value"
    if name in PARAMS:
        return "a scenario parameter"
    m = LEG_PARAM_RE.match(name)
    if m and m.group("leg") in set(legs):
        return "a scenario parameter (a start angle or speed)"
    return None
