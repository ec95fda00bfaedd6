"""The scenario files shipped in ``circuits/scenarios/``, by name, without loading them.

Kept apart from ``scenario`` (which imports the body schema, the muscle kernels and so Numba)
so that the command line can tell a scenario's name from a file name cheaply, and import the
body only for a body run.
"""
from __future__ import annotations

from pathlib import Path

from ..resources import circuits_dir


def scenario_dir() -> Path:
    return circuits_dir() / "scenarios"


def scenario_names() -> list[str]:
    """The names of the scenario files (``hindlegs`` for ``scenarios/hindlegs.yaml``)."""
    return sorted(p.stem for p in scenario_dir().glob("*.yaml"))
