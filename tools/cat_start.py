#!/usr/bin/env python
"""The whole cat's start states (issue 10): from the project's own walking half bodies, or from
the whole cat's own walk.

    PYTHONPATH=. .venv/bin/python tools/cat_start.py                # cat_rigs' start: a = 0.35, off = 0.5
    PYTHONPATH=. .venv/bin/python tools/cat_start.py --a 0.1 --off 0.25 --out /tmp/ls.yaml
    PYTHONPATH=. .venv/bin/python tools/cat_start.py --walk         # cat's start: cat_rigs' walk at a moment

``--walk`` runs ``cat_rigs`` (the cat started from the rigs, below), stops it at phase ``--a`` of
LH's first cycle after ``--settle`` s (10) and writes its whole state to
``circuits/tuning/cat_start.yaml`` (``npgdsl.body.snapshot``, what ``npgc sim --save-state``
writes), which the ``cat`` scenario reads. Without ``--walk``:

Runs ``hindlegs`` and ``forelegs`` (their scenario files and circuits, through the product path
``run_circuit``), finds LH's and LF's flexor onsets (lift-off: ``<leg>.npg.flexor.H`` crossing
0.5) after ``--settle`` seconds, and stops each rig at a chosen phase: the hind rig at phase
``a`` of LH's cycle, the fore rig with LF lagging LH by ``off`` of a cycle (off = 0.25 is a
lateral-sequence phasing, 0.5 a diagonal one; quadruped-feasibility.md "Start state"). It
writes an overrides file (``set:``, as ``npgc tune`` writes them) that the ``cat_rigs``
scenario reads through ``set_files:`` (``circuits/tuning/cat_rig_start.yaml``):

* every state of the four leg controllers' neurons at that moment (``<neuron>.<state>.init``),
* every sagittal joint angle and speed of the four legs (``<leg>.<joint>``, ``.speed``),
* the trunk: ``start_height`` and ``start_pitch`` putting the hips and the shoulders at their
  rigs' heights, ``start_speed`` the mean of the rigs' speeds, and the girdles' frame pitch
  (``body.girdles.<g>.pitch``) so that each leg sees the trunk-relative angles it had in its
  rig, at its rig's pitch;
* ``solve_feet: 0`` (the angles are the rigs' own; the trunk height is what places the feet).

The cat's abduction joints start at 0 and its coordination and roll neurons at rest.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from npgdsl.body.bind import body_checker  # noqa: E402
from npgdsl.body.scenario import load_scenario  # noqa: E402
from npgdsl.body.sim import run_circuit  # noqa: E402
from npgdsl.frontend import check_files  # noqa: E402
from npgdsl.errors import UserError  # noqa: E402

STILL_LOAD = 0.5  # N: a paw carrying more than this at the snapshot starts at rest (stance)
RIGS = {"hind": ("hindlegs", "circuits/hindlegs.circuit", "LH", ("LH", "RH")),
        "fore": ("forelegs", "circuits/forelegs.circuit", "LF", ("LF", "RF"))}


def _rig(which: str):
    name, circ, _, _ = RIGS[which]
    sc = load_scenario(name)
    r = check_files([str(ROOT / circ)], body_checker=body_checker(sc.body, sc.legs))
    if not r.ok:
        raise UserError("E052", f"{circ} does not check")
    return sc, r.models[0]


def _onsets(trace, leg: str, t0: float) -> np.ndarray:
    t = trace["time"]
    h = trace[f"{leg}.npg.flexor.H"]
    up = np.where((h[1:] >= 0.5) & (h[:-1] < 0.5))[0] + 1
    return t[up][t[up] >= t0]


def snapshot(which: str, phase: float, settle: float, span: float):
    """Run the rig, pick the moment at ``phase`` (0-1) of its reference leg's cycle after
    ``settle`` s, and return (state dict, trunk dict) at that moment."""
    sc, model = _rig(which)
    name, _, ref, legs = RIGS[which]
    dt = sc.params["dt"]
    probe, comp = run_circuit(model, sc, duration=settle + span, neurons=(f"{ref}.npg.flexor.H",))
    on = _onsets(probe.trace, ref, settle)
    if len(on) < 3:
        raise UserError("B055", f"{name}: fewer than 3 lift-offs of {ref} after {settle} s; it does not walk")
    period = float(np.median(np.diff(on)))
    t_snap = float(on[0] + (phase % 1.0) * period)
    n = int(round(t_snap / dt))
    out, comp = run_circuit(model, sc, sets=[f"record_dt={dt}s"], compiled=comp, duration=n * dt, neurons=())
    tr = out.trace
    X = out.final_x
    sets = {}
    for xi, sym in comp.layout.x0_symbols:
        if sym.split(".", 1)[0] in legs:
            sets[sym] = float(X[xi])
    for leg in legs:
        for j in sc.body.legs[leg].joints:
            sets[j.name] = float(tr[f"{j.name}.angle"][-1])
            sets[j.name + ".speed"] = float(tr[f"{j.name}.speed"][-1])
    g = sc.body.legs[legs[0]].girdle
    trunk = {"girdle_z": float(tr[f"{g}.z"][-1]), "pitch": float(tr["trunk.pitch"][-1]),
             "vx": float(np.mean(probe.trace["trunk.vx"][probe.trace["time"] >= settle])),
             "period": period, "t": n * dt,
             "contact": {leg: bool(tr[f"{leg}.contact"][-1]) for leg in legs},
             "grf": {leg: float(tr[f"{leg}.grf"][-1]) for leg in legs}}
    return sets, trunk


def walk_snapshot(scenario: str, phase: float, settle: float, out: str) -> dict:
    """The whole cat's own walk as a start state: run ``scenario`` (the cat started from the
    rigs), stop it at phase ``phase`` of LH's first full cycle after ``settle`` s (from lift-off,
    ``LH.npg.flexor.H`` crossing 0.5), and write its whole state: every neuron's, every joint
    angle and speed (the abduction joints too), every muscle's activation, the trunk's height,
    roll, pitch and its six velocities in the frame of its heading (the heading itself is the
    start's x axis: the ground is flat and level, so a turn about the vertical and a shift
    along the ground change nothing). The toes are not held still: the joint speeds are the
    walk's own. The state is ``npgdsl.body.snapshot``'s (``npgc sim --save-state``); this
    command chooses the moment."""
    from npgdsl.body.snapshot import end_state, write_state
    from npgdsl.params import Namespace

    sc = load_scenario(scenario)
    circ = sc.circuit
    r = check_files([circ], body_checker=body_checker(sc.body, sc.legs))
    if not r.ok:
        raise UserError("E052", f"{circ} does not check")
    model = r.models[0]
    dt = sc.params["dt"]
    over = sc.circuit_overrides(model)
    probe, comp = run_circuit(model, sc, overrides=over, duration=settle + 3.0, neurons=("LH.npg.flexor.H",))
    on = _onsets(probe.trace, "LH", settle)
    if len(on) < 3:
        raise UserError("B055", f"{scenario}: fewer than 3 lift-offs of LH after {settle} s; it does not walk")
    period = float(np.median(np.diff(on)))
    n = int(round((on[0] + (phase % 1.0) * period) / dt))
    res, comp = run_circuit(model, sc, sets=[f"record_dt={dt}s"], overrides=over, compiled=comp,
                            duration=n * dt, neurons=())
    values = end_state(sc, comp.layout, res)  # the whole state after the last step (npgc sim --save-state)
    roll, pitch = values["start_roll"], values["start_pitch"]
    contacts = "".join(leg if res.trace[f"{leg}.contact"][-1] > 0.5 else "." * len(leg) for leg in sc.legs)
    head = (f"The whole cat's start state (issue 10): its own walk, written by tools/cat_start.py "
            f"--walk --a {phase} --settle {settle} --scenario {scenario}:\n"
            f"{scenario} stopped at {n * dt:.4f} s (LH period {period:.3f} s; roll {math.degrees(roll):+.2f} deg, "
            f"pitch {math.degrees(pitch):+.2f} deg, speed {values['start_speed']:.3f} m/s; paws down: {contacts}).\n"
            "Regenerate with the same command.")
    write_state(out, values, Namespace(model, sc), head)
    return {"t": n * dt, "period": period, "roll": roll, "pitch": pitch, "speed": values["start_speed"],
            "contacts": contacts}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--a", type=float, default=0.35, help="phase of LH's cycle (from lift-off) at the start")
    ap.add_argument("--off", type=float, default=0.5, help="LF's lag behind LH, in cycles")
    ap.add_argument("--settle", type=float, default=None,
                    help="seconds of walking before the snapshot (default: 4 for the rigs, 10 with --walk)")
    ap.add_argument("--body", default="bodies/cat_roll.yaml", help="the whole cat's body file (in circuits/)")
    ap.add_argument("--out", default=None, help="default: circuits/tuning/cat_rig_start.yaml, with --walk "
                                                 "circuits/tuning/cat_start.yaml")
    ap.add_argument("--still", choices=("block", "contact"), default="block",
                    help="rigs: which toes start at rest: the scenario's start: block (the committed file), or "
                         "the legs whose paw is loaded in its rig at the snapshot (writes <leg>.foot_still)")
    ap.add_argument("--walk", action="store_true",
                    help="snapshot the whole cat's own walk (--scenario, started from the rigs) instead of the rigs")
    ap.add_argument("--scenario", default="cat_rigs", help="with --walk: the scenario whose walk is snapshot")
    a = ap.parse_args(argv)
    if a.settle is None:
        a.settle = 10.0 if a.walk else 4.0
    if a.out is None:
        a.out = str(ROOT / "circuits/tuning" / ("cat_start.yaml" if a.walk else "cat_rig_start.yaml"))
    if a.walk:
        w = walk_snapshot(a.scenario, a.a, a.settle, a.out)
        print(f"wrote {a.out}: {a.scenario} at {w['t']:.4f} s, roll {math.degrees(w['roll']):+.2f} deg, pitch "
              f"{math.degrees(w['pitch']):+.2f} deg, speed {w['speed']:.3f} m/s, paws down {w['contacts']}")
        return 0
    hs, ht = snapshot("hind", a.a, a.settle, 3.0)
    fs, ft = snapshot("fore", a.a - a.off, a.settle, 3.0)
    from npgdsl.body.schema import load_body

    body = load_body(ROOT / "circuits" / a.body)
    gh, gf = body.girdles["hip"], body.girdles["shoulder"]
    # the trunk's pitch p and centre height h that put both girdle joint lines at their rigs'
    # heights: z_g = h - sin(p) x_g + cos(p) z_g0 (pitch + = front lower)
    # the cat's sagittal hip and shoulder axes hang below its abduction axes (the girdle joint
    # lines) by the link segments between them: the girdles go that much higher
    def link(leg):
        L = body.legs[leg]
        j0 = L.joints[0]
        if abs(j0.axis[1]) == 1.0:
            return 0.0
        return next(s.length for s in L.segments if s.name == j0.child)

    zh, zf = ht["girdle_z"] + link("LH"), ft["girdle_z"] + link("LF")
    p = 0.0
    for _ in range(50):
        p = math.asin(max(-1.0, min(1.0, ((zh - math.cos(p) * gh.z) - (zf - math.cos(p) * gf.z)) / (gf.x - gh.x))))
    h = zh + math.sin(p) * gh.x - math.cos(p) * gh.z
    sets = {}
    sets.update(hs)
    sets.update(fs)
    sets["start_pitch"] = p
    sets["start_height"] = h
    sets["start_speed"] = 0.5 * (ht["vx"] + ft["vx"])
    sets["solve_feet"] = 0.0
    # the toes held at rest at the start: the legs whose paw carries load in its rig at the
    # snapshot (the others swing, or graze the ground at zero force while lifting off)
    for tr in (ht, ft) if a.still == "contact" else ():
        for leg, c in tr["contact"].items():
            sets[f"{leg}.foot_still"] = float(c and tr["grf"][leg] > STILL_LOAD)
    sets["body.girdles.hip.pitch"] = ht["pitch"] - p
    sets["body.girdles.shoulder.pitch"] = ft["pitch"] - p
    units = {"start_pitch": "rad", "start_height": "m", "start_speed": "m/s"}
    lines = [
        "# The whole cat's start state (issue 10), written by tools/cat_start.py "
        f"--a {a.a} --off {a.off} --settle {a.settle}" + (" --still contact" if a.still == "contact" else "") + ":",
        f"# hindlegs stopped at {ht['t']:.4f} s (LH period {ht['period']:.3f} s), forelegs at {ft['t']:.4f} s "
        f"(LF period {ft['period']:.3f} s). Regenerate with the same command.",
        "set:",
    ]
    for k, v in sets.items():
        if k.startswith("body.girdles."):
            lines.append(f'  "{k}": "{v!r} rad"')
        elif k in units:
            lines.append(f'  "{k}": "{v!r} {units[k]}"')
        elif k.endswith(".speed") and k.count(".") == 2:
            lines.append(f'  "{k}": "{v!r} rad/s"')
        elif k.count(".") == 1 and not k.endswith(".foot_still"):
            lines.append(f'  "{k}": "{v!r} rad"')
        else:
            unit = " s" if k.endswith(".t.init") else ""
            lines.append(f'  "{k}": {v!r}' if not unit else f'  "{k}": "{v!r}{unit}"')
    Path(a.out).write_text("\n".join(lines) + "\n")
    print(f"wrote {a.out}: pitch {math.degrees(p):+.2f} deg, height {h:.4f} m, speed {sets['start_speed']:.3f} m/s, "
          f"girdle pitch hip {math.degrees(sets['body.girdles.hip.pitch']):+.2f} deg, shoulder "
          f"{math.degrees(sets['body.girdles.shoulder.pitch']):+.2f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
