"""Issue 15, outputs: a trace, summary, compiled folder, graph or sweep folder that cannot be
written is E099 before any work (read-only folder, under a file, a folder where the file goes,
/dev/null, a name too long); a writer killed with -9 leaves temporaries that the next writer
removes; the summary names its trace's sha256; a trace that cannot fit in memory is refused
before the run (E095)."""
from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_reliability_cache import read_only  # noqa: E402

from npgdsl.cli import main  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable
LONG = "a" * 300


def _cases(tmp: Path):
    f = tmp / "a_file"
    f.write_text("x")
    (tmp / "folder.npz").mkdir()
    (tmp / "folder.dot").mkdir()
    fict = ["sim", "fictive", "--duration", "0.01", "--out"]
    return [
        (fict + [str(f / "x.npz")], f"cannot write the trace into {f}: it is a file, not a folder"),
        (fict + [str(tmp / "folder.npz")], f"cannot write trace {tmp / 'folder.npz'}: is a folder"),
        (fict + ["/dev/null"], "cannot write the trace into /dev/null: it is a file, not a folder"),
        (fict + [str(tmp / f"{LONG}.npz")], "the name is too long (304 characters"),
        (fict + [str(tmp / LONG)], "the name is too long"),
        (["compile", "examples/fictive.circuit", "-o", str(f)], f"{f}/Fictive: a part of the path is a file"),
        (["compile", "examples/fictive.circuit", "-o", "/dev/null"], "/dev/null/Fictive: a part of the path is a file"),
        (["graph", "examples/fictive.circuit", "-o", str(tmp / "folder.dot")], "is a folder"),
        (["graph", "examples/fictive.circuit", "-o", str(f / "g.dot")], "is a file, not a folder"),
        (["sweep", "examples/sweeps/fictive_sweep.yaml", "--out", str(f / "sub")], "is a file, not a folder"),
    ]


def test_outputs_that_cannot_be_written_exit_1(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    for argv, words in _cases(tmp_path):
        rc = main(argv)
        err = capsys.readouterr().err
        assert rc == 1, (argv, err)
        assert "error[E099]" in err and words in err, (argv, err)
        assert "internal error" not in err


def test_an_output_in_a_read_only_folder_exits_1_before_the_run(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    wrap = read_only(ro)
    for argv in (["sim", "fictive", "--duration", "0.01", "--out", str(ro / "x.npz")],
                 ["compile", "examples/fictive.circuit", "-o", str(ro / "build")],
                 ["graph", "examples/fictive.circuit", "-o", str(ro / "g.dot")],
                 ["sweep", "examples/sweeps/fictive_sweep.yaml", "--out", str(ro / "sw")]):
        p = subprocess.run([*wrap, PY, "-m", "npgdsl.cli", *argv], cwd=ROOT, capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=300)
        assert p.returncode == 1, (argv, p.stderr)
        assert "error[E099]" in p.stderr and str(ro) in p.stderr, p.stderr
        assert "read-only" in p.stderr or "permission denied" in p.stderr, p.stderr


def test_stale_temporaries_are_removed_and_the_summary_names_the_trace(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "runs"
    out.mkdir()
    dead = subprocess.run([PY, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    dead_pid = int(dead.stdout)
    stale = [out / f".fictive.npz.{dead_pid}.k3j2h1.tmp", out / f".fictive.summary.json.{dead_pid}.x1.tmp"]
    live = out / f".fictive.npz.{os.getppid()}.zz9.tmp"  # a writer that is still running
    for p in [*stale, live]:
        p.write_bytes(b"PK\x03\x04 half a trace")
    assert main(["sim", "fictive", "--duration", "0.2", "--out", str(out), "--json"]) == 0
    rec = json.loads(capsys.readouterr().out)
    assert not any(p.exists() for p in stale) and live.exists()
    trace = Path(rec["trace"])
    assert rec["trace_sha256"] == hashlib.sha256(trace.read_bytes()).hexdigest()
    summary = json.loads((out / "fictive.summary.json").read_text())
    assert summary["trace_sha256"] == rec["trace_sha256"]


def test_a_trace_that_cannot_fit_in_memory_is_refused_before_the_run(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("NPGDSL_MAX_TRACE_BYTES", str(8e9))
    assert main(["sim", "fictive", "--duration", "1e6", "--out", "/tmp/never-written.npz"]) == 1
    err = capsys.readouterr().err
    assert "error[E095]: the trace would need about" in err and "more than the 8 GB available" in err, err
    assert not Path("/tmp/never-written.npz").exists()


def test_an_hour_of_hindlegs_at_half_a_millisecond_is_refused_before_it_runs(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT), NPGDSL_MAX_TRACE_BYTES=str(16e9))
    p = subprocess.run([PY, "-m", "npgdsl.cli", "sim", "hindlegs", "--duration", "3600", "--set", "record_dt=0.5ms",
                        "--out", str(tmp_path / "h.npz")], cwd=ROOT, capture_output=True, text=True, env=env,
                       timeout=300)
    assert p.returncode == 1, p.stderr
    assert "error[E095]" in p.stderr and "7,200,001 rows" in p.stderr, p.stderr
    assert not list(tmp_path.iterdir())
