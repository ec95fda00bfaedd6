"""Fuzzing of the three ways in (issue 15): circuit text, YAML files (overrides, scenarios,
sweeps) and command lines. Every input must end in a located diagnostic or success: never a
traceback, never exit 2 (an internal error).

    .venv/bin/python tools/fuzz.py                 # 2,000 examples of each (a few minutes)
    .venv/bin/python tools/fuzz.py --examples 200 --only yaml,cli

tests/test_fuzz_inputs.py runs the same properties at a size that fits CI.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import sys
import tempfile
import time
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[1]

YAML_TOKENS = ["set:", "parameters:", "scenario:", "sweep:", "target:", "  ", "\n", "- ", "&a ", "*a", "[", "]", "{",
               "}", ": ", "dt", "duration", "friction", "0.5 ms", "-1", "1e400", ".nan", "!!python/object", "'x'",
               "moss_gate", "h_to_t1", "body.leg_types.hind.muscles.IP.fmax", "60 N", "grid:", "num: 1000000000",
               "\t", "\xe9", "|", ">", "? ", "---", "...", "%YAML 1.1"]
CLI_WORDS = ["sim", "check", "compile", "graph", "analyze", "plot", "fmt", "export", "passes", "schema", "--set",
             "--set-file", "--duration", "--dt", "--out", "-o", "--json", "--list-params", "--filter", "--record",
             "--record-dt", "--integrator", "--circuit", "--event", "--signals", "--inputs", "--dump", "fictive",
             "hindlegs", "0", "-1", "1e300", "nan", "inf", "x=1", "moss_gate=1", "dt=0ms", "*.tau=1ms", "units",
             "/dev/null", "/", "rk4", "impulse body=trunk t=1s J=0,1,0 N*s", "examples/fictive.circuit",
             "tests/fixtures/invalid/E011_unknown_kind.circuit", "circuits/std/neurons.circuit"]


def yaml_text():
    return st.lists(st.sampled_from(YAML_TOKENS), max_size=30).map("".join)


def cli_argv():
    return st.lists(st.sampled_from(CLI_WORDS), min_size=1, max_size=7)


def check_yaml(text: str, tmp: Path) -> None:
    """As an overrides file of `npgc sim --set-file`, of a circuit's `set`, and as a scenario file."""
    from npgdsl.cli import main

    y = tmp / "f.yaml"
    y.write_text(text, encoding="utf-8", errors="surrogateescape")
    for argv in (["sim", "fictive", "-t", "0.01", "--set-file", str(y), "--out", str(tmp / "o")],
                 ["sim", str(y), "-t", "0.01", "--out", str(tmp / "o")],
                 ["sweep", str(y), "--out", str(tmp / "sw")]):
        code = _quiet(main, argv)
        assert code in (0, 1), (argv, text, code)


def check_cli(argv: list[str], tmp: Path) -> None:
    from npgdsl.cli import main

    if argv[0] == "sim":  # short runs, written in the scratch folder
        argv = argv + ["--duration", "0.02", "--out", str(tmp / "o")]
    code = _quiet(main, argv)
    assert code in (0, 1), (argv, code)


def _quiet(fn, argv) -> int:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = fn(argv)
        except SystemExit as e:
            code = e.code if isinstance(e.code, int) else 1
    assert "Traceback" not in err.getvalue() and "internal error" not in err.getvalue(), (argv, err.getvalue()[-800:])
    return code


def _target(kind: str):
    """(what hypothesis draws, the check of one drawn input in a scratch folder) of a kind of fuzzing."""
    if kind == "yaml":
        return yaml_text(), check_yaml
    if kind == "cli":
        return cli_argv(), check_cli
    sys.path.insert(0, str(ROOT / "tests"))
    from test_frontend_fuzz import TOKENS, _check

    return (st.lists(st.sampled_from(TOKENS), max_size=60),
            lambda toks, tmp: _check('import "std/neurons.circuit"\n' + " ".join(toks), tmp))


def run(kind: str, examples: int) -> int:
    cfg = settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck), database=None)
    strategy, check = _target(kind)
    count = {"n": 0}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)

        @cfg
        @given(strategy)
        def prop(x):
            count["n"] += 1
            check(x, tmp)

        prop()
    return count["n"]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=int, default=2000)
    ap.add_argument("--only", default="circuit,yaml,cli")
    a = ap.parse_args()
    import os

    os.chdir(ROOT)
    for kind in a.only.split(","):
        t0 = time.perf_counter()
        n = run(kind, a.examples)
        print(f"{kind}: {n} inputs, no internal error ({time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
