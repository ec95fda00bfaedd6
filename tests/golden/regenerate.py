"""Regenerates the golden traces of the bodyless runs.

    .venv/bin/python tests/golden/regenerate.py            # all
    .venv/bin/python tests/golden/regenerate.py fictive    # one

Run it only after a change that is meant to change the dynamics, and say why
in the commit. tests/test_golden_traces.py compares fresh runs against these.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]

# name -> (circuit, duration s, dt s, record_every, inputs CSV or None, keys kept (prefixes))
CASES = {
    "fictive": ("examples/fictive.circuit", 3.0, 0.0005, 2, None, ("npg.",)),
    "hindleg_scripted": ("circuits/hindlegs.circuit", 3.5, 0.0005, 2, "tests/golden/inputs/hindleg_scripted.csv",
                         ("LH.npg.", "LH.liftoff.", "LH.swing.window", "LH.touchdown.window", "LH.stance.window",
                          "LH.mn.")),
}


def run(name: str) -> dict[str, np.ndarray]:
    from npgdsl.frontend import check_files
    from npgdsl.run import simulate

    circuit, duration, dt, every, inputs, keep = CASES[name]
    res = check_files([str(ROOT / circuit)])
    if not res.ok:
        raise SystemExit(f"{circuit} does not check")
    tr = simulate(res.models[0], duration, dt, inputs=str(ROOT / inputs) if inputs else None, record_every=every)
    out = {"time": tr.time}
    for k in tr.paths:
        if k.startswith(keep):
            out[k] = tr[k]
    return out


def main(names: list[str]) -> None:
    for name in names or list(CASES):
        data = run(name)
        path = HERE / f"{name}.npz"
        tmp = path.with_suffix(".tmp.npz")
        np.savez_compressed(tmp, **data)
        tmp.replace(path)
        print(f"wrote {path.relative_to(ROOT)} ({len(data) - 1} signals, {len(data['time'])} samples)")


if __name__ == "__main__":
    main(sys.argv[1:])
