"""How `npgc check` scales with circuit size (issue 15): circuits of N neurons, as plain
MotorNeurons at the circuit level and as Interneurons inside modules (10 per module,
modules of modules), checked in-process; prints seconds and seconds per 1,000 neurons.

    .venv/bin/python benchmarks/bench_check_scaling.py [--sizes 1000,10000,100000]

The goal: 100 k neurons in <= 10 s, and time per neuron flat (linear scaling).
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from npgdsl.frontend import check_files

STD = 'import "std/neurons.circuit"\n'


def flat(n: int) -> str:
    body = "".join(f"    m{i} = MotorNeuron()\n" for i in range(n))
    return STD + "circuit C {\n" + body + "}\n"


def modules(n: int) -> str:
    """Interneurons, 10 per module (a chain of synapses inside), 10 modules per group module."""
    leaf = ("module Leaf {\n" + "".join(f"    n{i} = Interneuron(0.1, 1, 10 ms)\n" for i in range(10))
            + "".join(f"    n{i} -> n{i + 1} 0.5\n" for i in range(9)) + "}\n")
    group = "module Group {\n" + "".join(f"    l{i} = Leaf()\n" for i in range(10)) + "}\n"
    groups = max(1, n // 100)
    return STD + leaf + group + "circuit C {\n" + "".join(f"    g{i} = Group()\n" for i in range(groups)) + "}\n"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", default="1000,10000,100000")
    sizes = [int(s) for s in ap.parse_args().sizes.split(",")]
    check_files([str(Path(__file__))])  # imports and the parser built before timing
    with tempfile.TemporaryDirectory() as d:
        for name, make in (("MotorNeurons, flat", flat), ("Interneurons in modules", modules)):
            for n in sizes:
                p = Path(d) / f"{name[:4]}{n}.circuit"
                p.write_text(make(n))
                t0 = time.perf_counter()
                res = check_files([str(p)])
                dt = time.perf_counter() - t0
                assert res.ok, res.diagnostics[:3]
                k = len(res.models[0].neurons)
                print(f"{name:26s} {k:8d} neurons  {dt:8.2f} s  {1000 * dt / k:7.3f} s per 1k")


if __name__ == "__main__":
    main()
