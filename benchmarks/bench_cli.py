"""Start-up of the command line (issue 12, item 7): whole processes on a warm cache.

Each command is run as a fresh process (``python -m npgdsl.cli ...``, the same interpreter and
import path as the ``npgc`` script), once to warm the caches (kernel, Numba, parser tables),
then ``--repeat`` times, interleaved with the baseline ``python -c "import lark, pydantic"`` and
with the other commands (round after round, so a drifting machine shifts every command alike).
Printed: each command's median wall time, its ratio to the baseline's median, and the goal.

    .venv/bin/python benchmarks/bench_cli.py [--repeat 7] [--only check,help] [--compare DIR]

``--compare DIR`` also runs every command from another source tree (e.g. an older commit
exported with ``git archive``), interleaved with this one, and prints the ratio new / old.

``check`` of an unchanged circuit is answered from the check cache (``npgdsl.checkcache``);
``check-edited`` checks a copy of ``circuits/`` whose ``cat.circuit`` gains a new comment line
before every run (the check after an edit: the passes run; the imports' trees come from the
tree cache). It has no goal of its own.

Goals (issue 12): ``check circuits/cat.circuit`` <= 0.35 s and <= 1.5x the baseline;
``sim fictive --duration 0.1`` <= 0.8 s (and no dartpy import: tests/test_cli_startup.py);
``sim`` (hindlegs, 12 s) <= 1.5 s; ``--help`` <= 0.3 s.
"""
from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# name -> (argv after the interpreter, goal in s, goal as a ratio to the baseline or None)
BASELINE = ("baseline", ["-c", "import lark, pydantic"], None, None)


def _commands(out: Path) -> list[tuple[str, list[str], float | None, float | None]]:
    cli = ["-m", "npgdsl.cli"]
    shutil.copytree(ROOT / "circuits", out / "circuits")
    _EDITED[:] = [out / "circuits" / "cat.circuit"]
    return [
        ("help", cli + ["--help"], 0.3, None),
        ("check", cli + ["check", str(ROOT / "circuits" / "cat.circuit")], 0.35, 1.5),
        ("check-edited", cli + ["check", str(out / "circuits" / "cat.circuit")], None, None),
        ("fictive", cli + ["sim", "fictive", "--duration", "0.1", "--out", str(out / "fictive")], 0.8, None),
        ("hindlegs", cli + ["sim", "--out", str(out / "hindlegs")], 1.5, None),
    ]


_EDITS = [0]
_EDITED: list[Path] = []  # the copy's cat.circuit


def _prepare(argv: list[str]) -> None:
    """Before a check-edited run: one more comment line in the copy's cat.circuit."""
    if _EDITED and argv[-1] == str(_EDITED[0]):
        target = _EDITED[0]
        _EDITS[0] += 1
        with open(target, "a", encoding="utf-8") as f:
            f.write(f"# edit {_EDITS[0]}\n")


def _run(argv: list[str], env: dict, cwd: Path = ROOT) -> float:
    _prepare(argv)
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, *argv], env=env, cwd=cwd, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(argv)} exited {p.returncode}:\n{p.stderr}")
    return dt


def _env(root: Path, cache: str | None) -> dict:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep))
    if cache:
        env["NPGDSL_CACHE"] = cache
    return env


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7, help="timed rounds (after one warming round)")
    ap.add_argument("--only", default=None, help="comma-separated subset of: help, check, check-edited, fictive, hindlegs")
    ap.add_argument("--compare", type=Path, default=None, help="another source tree, timed interleaved with this one")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_cli_") as tmp:
        trees = [("new", ROOT, _env(ROOT, None))]
        if args.compare is not None:  # its own cache folder: kernels and tables of its own version
            old = args.compare.resolve()
            trees.append(("old", old, _env(old, str(Path(tmp) / "old-cache"))))
        cmds = _commands(Path(tmp))
        if args.only:
            keep = set(args.only.split(","))
            cmds = [c for c in cmds if c[0] in keep]
        cmds = [BASELINE, *cmds]
        jobs = [(tree, root, env, c) for c in cmds for tree, root, env in trees
                if not (tree == "old" and c[0] == "baseline")]
        for tree, root, env, (_, a, _, _) in jobs:  # warm: kernel and Numba caches, parser tables, OS file cache
            _run([x.replace(str(ROOT), str(root)) for x in a], env, root)
        times: dict[tuple, list[float]] = {(j[0], j[3][0]): [] for j in jobs}
        for r in range(args.repeat):
            order = jobs if r % 2 == 0 else jobs[::-1]  # interleaved, alternating order
            for tree, root, env, (name, a, _, _) in order:
                times[(tree, name)].append(_run([x.replace(str(ROOT), str(root)) for x in a], env, root))
    base = statistics.median(times[("new", "baseline")])
    print(f"{'command':<12} {'median s':>9} {'min s':>7} {'x baseline':>11}  goal" + ("   old s  new/old" if args.compare else ""))
    ok = True
    for name, a, goal, ratio_goal in cmds:
        med = statistics.median(times[("new", name)])
        ratio = med / base
        goals = []
        if goal is not None:
            goals.append(f"<= {goal:g} s " + ("ok" if med <= goal else "MISSED"))
            ok &= med <= goal
        if ratio_goal is not None:
            goals.append(f"<= {ratio_goal:g}x " + ("ok" if ratio <= ratio_goal else "MISSED"))
            ok &= ratio <= ratio_goal
        line = f"{name:<12} {med:9.3f} {min(times[('new', name)]):7.3f} {ratio:10.2f}x  {'; '.join(goals)}"
        if ("old", name) in times:
            old_med = statistics.median(times[("old", name)])
            line += f"   {old_med:.3f}  {med / old_med:.2f}"
        print(line)
    print(f"({args.repeat} interleaved rounds; baseline: python -c 'import lark, pydantic')")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
