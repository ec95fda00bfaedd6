"""Writing a trace (``npgdsl.io.trace.write_npz``): ISA-L's deflate against zlib's.

A 12 s ``hindlegs`` trace (made first with ``npgc sim``, the product path) is written again
and again, rounds interleaved: with the deflater the package uses (isal, level 1) and with
zlib at its fastest (level 1, run-length strategy), the previous choice. Printed: the median
time of each, their ratio, and the files' sizes; both files read back equal.

    .venv/bin/python benchmarks/bench_trace_write.py [--rounds 7]
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    args = ap.parse_args()
    from npgdsl.io import trace as tr

    if tr._isal is None:
        raise SystemExit("isal is not installed: nothing to compare")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        subprocess.run([sys.executable, "-m", "npgdsl.cli", "sim", "hindlegs", "--out", str(tmp / "run")],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        trace = tr.read_npz(tmp / "run" / "hindlegs.npz")
        isal = tr._isal
        times: dict[str, list[float]] = {"isal": [], "zlib": []}
        for _ in range(args.rounds):
            for name in times:
                tr._isal = isal if name == "isal" else None
                t0 = time.perf_counter()
                tr.write_npz(tmp / f"{name}.npz", trace)
                times[name].append(time.perf_counter() - t0)
        tr._isal = isal
        mb = trace.time.nbytes * (len(trace.outputs) + 1) / 1e6
        print(f"trace: {len(trace.outputs) + 1} arrays, {mb:.1f} MB of samples; {args.rounds} interleaved rounds")
        for name, ts in times.items():
            size = (tmp / f"{name}.npz").stat().st_size / 1e6
            print(f"  {name:5s} median {statistics.median(ts) * 1000:7.1f} ms   file {size:6.2f} MB")
            back = tr.read_npz(tmp / f"{name}.npz")
            assert all(np.array_equal(back[k], trace[k]) for k in trace.keys())
        print(f"  isal / zlib: {statistics.median(times['isal']) / statistics.median(times['zlib']):.2f}")


if __name__ == "__main__":
    main()
