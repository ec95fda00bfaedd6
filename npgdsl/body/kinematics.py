"""Where the legs are: the sagittal-plane positions of every joint and toe,
computed from a trace's trunk pose and joint angles (after the run, so the
per-step loop pays nothing for them).

Keys added: ``<leg>.<joint>.x`` / ``.z`` for each joint (hip, knee, ankle;
shoulder, elbow, wrist) and ``<leg>.toe.x`` / ``.z`` for the distal end of
the last segment, in metres, world frame (x forward, z up). The stick
figures of ``npgc plot`` draw them.

Conventions (docs/body.md): every leg joint turns about +y, so rotating a
vector (x, z) by an angle a gives (x cos a + z sin a, -x sin a + z cos a); a
segment hangs along its own -z, so a positive angle moves its distal end
backward; trunk pitch is the same rotation applied to the trunk.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np


def _rot(x, z, a):
    c, s = np.cos(a), np.sin(a)
    return x * c + z * s, -x * s + z * c


def _chain(trace: Mapping[str, np.ndarray], leg, phi0):
    """The steps along one leg in the trunk's frame: (point name, dx, oy, dz) from the previous
    point to each joint and then the toe (every joint about the parent's y), or None when the
    trace lacks one of its angles."""
    phi = phi0
    steps = []
    for jt in leg.joints:
        key = f"{leg.name}.{jt.short}.angle"
        if key not in trace:
            return None
        ox, oy, oz = jt.offset
        dx, dz = _rot(ox, oz, phi)
        steps.append((jt.short, dx, oy, dz))
        phi = phi + np.asarray(trace[key], dtype=float)
    if leg.segments:
        dx, dz = _rot(0.0, -leg.segments[-1].length, phi)
        steps.append(("toe", dx, 0.0, dz))
    return steps


def stick_points(trace: Mapping[str, np.ndarray], legs: Sequence) -> dict[str, np.ndarray]:
    """Joint and toe positions of each leg (``LegSpec``) over a trace."""
    out: dict[str, np.ndarray] = {}
    if not {"trunk.x", "trunk.z", "trunk.pitch"} <= set(trace.keys()):
        return out
    xo = np.asarray(trace["trunk.x"], dtype=float)
    zo = np.asarray(trace["trunk.z"], dtype=float)
    pitch = np.asarray(trace["trunk.pitch"], dtype=float)
    for leg in legs:
        px, pz = xo, zo
        for name, dx, _, dz in _chain(trace, leg, pitch.copy()) or ():
            px, pz = px + dx, pz + dz
            out[f"{leg.name}.{name}.x"] = px
            out[f"{leg.name}.{name}.z"] = pz
    return out


def lateral_points(trace: Mapping[str, np.ndarray], legs: Sequence, rot: np.ndarray,
                   trunk_y: np.ndarray) -> dict[str, np.ndarray]:
    """The world y (m, to the left) of every joint and toe of each leg, for a free trunk whose
    rotation matrices ``rot`` (N x 3 x 3) and lateral position ``trunk_y`` are known: keys
    ``<leg>.<joint>.y`` and ``<leg>.toe.y``, the top and front views of the stick animation.
    The chain is the one of :func:`stick_points`, in the trunk's frame, then turned into the
    world by the trunk's full rotation."""
    out: dict[str, np.ndarray] = {}
    n = len(trunk_y)
    for leg in legs:
        p = np.zeros((n, 3))
        for name, dx, oy, dz in _chain(trace, leg, np.zeros(n)) or ():
            p = p + np.stack([dx, np.full(n, oy), dz], axis=1)
            out[f"{leg.name}.{name}.y"] = trunk_y + np.einsum("nj,nj->n", rot[:, 1, :], p)
    return out
