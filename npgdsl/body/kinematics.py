"""Where the legs are: the sagittal-plane positions of every joint and toe,
computed from a trace's trunk pose and joint angles (after the run, so the
per-step loop pays nothing for them).

Keys added: ``<leg>.<joint>.x`` / ``.z`` for each joint (hip, knee, ankle;
shoulder, elbow, wrist) and ``<leg>.toe.x`` / ``.z`` for the distal end of
the last segment, in metres, world frame (x forward, z up). The stick
figures of ``npgc plot`` draw them.

Conventions (docs/body.md): a sagittal leg joint turns about +y, so rotating a
vector (x, z) by an angle a gives (x cos a + z sin a, -x sin a + z cos a); a
segment hangs along its own -z, so a positive angle moves its distal end
backward; trunk pitch is the same rotation applied to the trunk. A leg with a
joint about another axis or in a pitched girdle frame (the whole cat's
abduction joints, ``circuits/bodies/cat_roll.yaml``) is a 3D chain as DART
builds it (each child frame = parent frame, girdle pitch about y, then the
rotation about the joint's axis), turned into the world by the trunk's full
rotation where the trace has it (``trunk.qw`` .. ``trunk.qz``); sagittal legs
keep the planar sums of angles, so their numbers are unchanged.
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


def _planar(leg) -> bool:
    """Every joint about +y, in an unpitched frame: the planar chain of :func:`_chain`."""
    return all(tuple(jt.axis) == (0.0, 1.0, 0.0) and not jt.pitch for jt in leg.joints)


def _rotations(axis, a):
    """The rotations by the angles ``a`` (n) about the unit ``axis``: n x 3 x 3 (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    c, s = np.cos(a)[:, None, None], np.sin(a)[:, None, None]
    return c * np.eye(3) + s * K + (1.0 - c) * np.outer(k, k)


def _chain3(trace: Mapping[str, np.ndarray], leg, n: int):
    """The points along one leg in the trunk's frame, as DART builds the chain: (point name,
    n x 3 position) for each joint and then the toe, or None when the trace lacks one of its
    angles."""
    R = np.tile(np.eye(3), (n, 1, 1))
    p = np.zeros((n, 3))
    out = []
    for jt in leg.joints:
        key = f"{leg.name}.{jt.short}.angle"
        if key not in trace:
            return None
        p = p + R @ np.asarray(jt.offset, dtype=float)
        out.append((jt.short, p))
        if jt.pitch:
            c, s = np.cos(jt.pitch), np.sin(jt.pitch)
            R = R @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
        R = R @ _rotations(jt.axis, np.asarray(trace[key], dtype=float))
    foot = foot_segment(leg)
    if foot is not None:
        out.append(("toe", p + R @ np.array([0.0, 0.0, -foot.length])))
    return out


def foot_segment(leg):
    """The segment the leg's last joint moves (the foot), whose far end is the toe: found by
    name (a body file may list a girdle link after the foot), else the last segment."""
    if not leg.segments:
        return None
    last = leg.joints[-1].child if leg.joints else None
    return next((sg for sg in leg.segments if sg.name == last), leg.segments[-1])


def leg_segments(leg) -> list:
    """The segments in the order of the chain: the one each joint moves, joint by joint."""
    by_name = {sg.name: sg for sg in leg.segments}
    chain = [by_name[jt.child] for jt in leg.joints if jt.child in by_name]
    return chain if len(chain) == len(leg.segments) else list(leg.segments)


def leg_points_3d(trace: Mapping[str, np.ndarray], leg, n: int):
    """Every joint and the toe of ``leg`` in the trunk's frame, in 3D as DART builds the chain
    (any joint axis, pitched joint frames): [(point name, n x 3)], or None when the trace
    lacks one of the leg's angles. What ``npgc view`` draws for a leg that is not planar."""
    return _chain3(trace, leg, n)


def is_planar(leg) -> bool:
    """Every joint of ``leg`` about +y in an unpitched frame: a leg of the sagittal plane."""
    return _planar(leg)


def trunk_rotations(trace: Mapping[str, np.ndarray]) -> np.ndarray:
    """The trunk's rotation (n x 3 x 3, trunk frame -> world) from the trace: the unit
    quaternion ``trunk.qw`` .. ``trunk.qz`` of a free root, else the pitch about y."""
    if {"trunk.qw", "trunk.qx", "trunk.qy", "trunk.qz"} <= set(trace.keys()):
        w, x, y, z = (np.asarray(trace[f"trunk.q{c}"], dtype=float) for c in "wxyz")
        return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                         np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                         np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], 1)
    p = np.asarray(trace["trunk.pitch"], dtype=float)
    c, s, o, i = np.cos(p), np.sin(p), np.zeros_like(p), np.ones_like(p)
    return np.stack([np.stack([c, o, s], -1), np.stack([o, i, o], -1), np.stack([-s, o, c], -1)], 1)


def stick_points(trace: Mapping[str, np.ndarray], legs: Sequence) -> dict[str, np.ndarray]:
    """Joint and toe positions of each leg (``LegSpec``) over a trace."""
    out: dict[str, np.ndarray] = {}
    if not {"trunk.x", "trunk.z", "trunk.pitch"} <= set(trace.keys()):
        return out
    xo = np.asarray(trace["trunk.x"], dtype=float)
    zo = np.asarray(trace["trunk.z"], dtype=float)
    pitch = np.asarray(trace["trunk.pitch"], dtype=float)
    rot = None
    for leg in legs:
        if not _planar(leg):  # a 3D chain, turned by the trunk's rotation
            rot = trunk_rotations(trace) if rot is None else rot
            for name, p in _chain3(trace, leg, len(xo)) or ():
                w = np.einsum("nij,nj->ni", rot, p)
                out[f"{leg.name}.{name}.x"] = xo + w[:, 0]
                out[f"{leg.name}.{name}.z"] = zo + w[:, 2]
            continue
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
        if not _planar(leg):
            for name, p in _chain3(trace, leg, n) or ():
                out[f"{leg.name}.{name}.y"] = trunk_y + np.einsum("nj,nj->n", rot[:, 1, :], p)
            continue
        p = np.zeros((n, 3))
        for name, dx, oy, dz in _chain(trace, leg, np.zeros(n)) or ():
            p = p + np.stack([dx, np.full(n, oy), dz], axis=1)
            out[f"{leg.name}.{name}.y"] = trunk_y + np.einsum("nj,nj->n", rot[:, 1, :], p)
    return out
