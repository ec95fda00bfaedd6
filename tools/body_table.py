#!/usr/bin/env python
"""Print the muscle table of docs/deviations.md: each muscle value of circuits/bodies/cat.yaml next
to the value the feasibility studies started us from (tests/fixtures/body/cat_issue3.yaml, the body
as issue 3 left it: [WR] hind, [FF] fore) and the change in %.

    .venv/bin/python tools/body_table.py
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def rows(legs=("LH", "LF")):
    from npgdsl.body.schema import load_body

    new = load_body(ROOT / "circuits/bodies/cat.yaml")
    old = load_body(ROOT / "tests/fixtures/body/cat_issue3.yaml")
    out = []
    for leg in legs:
        for mn, mo in zip(new.legs[leg].muscles, old.legs[leg].muscles):
            items = [("Fmax (N)", mn.fmax, mo.fmax, 1.0), ("L0 (cm)", mn.l0, mo.l0, 100.0),
                     ("x_ref", mn.x_ref, mo.x_ref, 1.0)]
            for sn, so in zip(mn.spans, mo.spans):
                items.append((f"arm {sn.joint.split('.')[1]} (cm)", sn.r, so.r, 100.0))
            for name, a, b, f in items:
                out.append((mn.short, name, b * f, a * f, 100.0 * (a - b) / b if b else float("nan")))
    return out


def main():
    print("| muscle | quantity | study start ([WR] hind / [FF] fore) | ours (tuned) | change |")
    print("|---|---|---|---|---|")
    for m, name, b, a, ch in rows():
        print(f"| {m} | {name} | {b:.4g} | {a:.4g} | {ch:+.1f} % |")


if __name__ == "__main__":
    main()
