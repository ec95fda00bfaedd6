"""npgc check / compile / graph / schema / passes / info / --help, run in-process and as the real script."""
from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from npgdsl import __version__
from npgdsl.cli import main

RING = """\
# A harmonic oscillator written as a user kind, and a leaky follower.
kind Rotor(omega: frequency) {
    state x = 1, y = 0
    d(x)/dt = -omega * y
    d(y)/dt = omega * x
    output x
}
kind Leaky(tau: time) {
    input net
    state v = 0
    d(v)/dt = (net - v) / tau
    output v
}
param speed = 6.2832 Hz
circuit Ring {
    a = Rotor(speed)
    b = Leaky(20 ms)
    a -> b 1.0
}
"""

# two mistakes, at known places: a unitless time (line 17, col 15) and an unknown kind (line 18, col 9)
BROKEN = RING.replace("b = Leaky(20 ms)", "b = Leaky(20)\n    c = Lekay(1 ms)")

COMMANDS = ["check", "fmt", "compile", "sim", "graph", "schema", "passes", "analyze", "plot", "info"]


@pytest.fixture
def ring(tmp_path) -> Path:
    p = tmp_path / "ring.circuit"
    p.write_text(RING)
    return p


def run(capsys, *argv):
    code = main(list(map(str, argv)))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


@pytest.mark.parametrize("cmd", COMMANDS)
def test_every_command_has_help(capsys, cmd):
    code, out, err = run(capsys, cmd, "--help")
    assert code == 0
    assert "Usage" in out and cmd in out


def test_top_level_help_lists_commands(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0
    for cmd in COMMANDS:
        assert cmd in out


def test_version(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"npgc {__version__}"


def test_bad_usage_is_exit_1_not_2(capsys):
    code, _, err = run(capsys, "sim", "--no-such-option")
    assert code == 1
    assert "No such option" in err


def test_check_valid(capsys, ring):
    code, out, err = run(capsys, "check", ring)
    assert code == 0, err
    assert "Ring: ok" in out and err == ""


def test_check_reports_every_error_with_place_and_caret(capsys, tmp_path):
    p = tmp_path / "broken.circuit"
    p.write_text(BROKEN)
    code, out, err = run(capsys, "check", p)
    assert code == 1
    heads = [l for l in err.splitlines() if re.match(r"^\S+:\d+:\d+: error\[E\d{3}\]: ", l)]
    assert len(heads) == 2, err
    assert heads[0].startswith(f"{p}:17:15: error[E040]: ")
    assert heads[1].startswith(f"{p}:18:9: error[E011]: ")
    lines = err.splitlines()
    i = lines.index(heads[1])
    assert "c = Lekay(1 ms)" in lines[i + 1]
    caret = lines[i + 2]
    # the caret sits under the 'L' of Lekay
    assert caret.index("^") == lines[i + 1].index("Lekay")
    assert "did you mean" in err
    assert "Traceback" not in err


def test_check_missing_file(capsys, tmp_path):
    code, _, err = run(capsys, "check", tmp_path / "nope.circuit")
    assert code == 1
    assert "error[E092]" in err and "Traceback" not in err


def test_real_script_exit_codes(tmp_path, ring):
    exe = Path(sys.executable).with_name("npgc")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "npgdsl.cli"]
    ok = subprocess.run(cmd + ["check", str(ring)], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert ok.returncode == 0, ok.stderr
    bad = tmp_path / "broken.circuit"
    bad.write_text(BROKEN)
    r = subprocess.run(cmd + ["check", str(bad)], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert r.returncode == 1
    assert re.search(r"broken\.circuit:17:15: error\[E040\]", r.stderr)


def test_internal_error_is_exit_2_without_traceback(capsys, monkeypatch):
    import npgdsl.cli as cli

    def boom():
        raise RuntimeError("synthetic failure")

    monkeypatch.setattr(cli, "_info", boom)
    code, _, err = run(capsys, "info")
    assert code == 2
    assert "internal error" in err and "synthetic failure" in err
    assert "Traceback" not in err
    monkeypatch.setenv("NPGDSL_DEBUG", "1")
    code, _, err = run(capsys, "info")
    assert code == 2 and "Traceback" in err


def test_info_json_points_at_data(capsys):
    code, out, _ = run(capsys, "info", "--json")
    assert code == 0
    info = json.loads(out)
    assert info["npgdsl"] == __version__
    for name in ("grammar_dir", "codegen_dir", "circuits_dir"):
        assert Path(info[name]).is_dir()
    assert Path(info["grammar_file"]).stat().st_size > 0


def test_schema_is_json_schema_of_checked_model(capsys):
    code, out, _ = run(capsys, "schema")
    assert code == 0
    s = json.loads(out)
    assert s["title"] == "CheckedModel"
    assert {"neurons", "synapses", "symbols"} <= set(s["properties"])


def test_passes_in_order(capsys):
    code, out, _ = run(capsys, "passes")
    assert code == 0
    names = [l.split()[0] for l in out.splitlines()[1:] if l.strip() and not l.startswith(" " * 5)]
    assert names[:3] == ["parse", "resolve", "elaborate"]
    assert "lower" in names and "codegen" in names


def test_compile_writes_model_kernel_manifest(capsys, tmp_path, ring):
    from npgdsl.model import CheckedModel

    dest = tmp_path / "build"
    code, out, err = run(capsys, "compile", ring, "-o", dest, "--dump", "lower", "--dump", "parse")
    assert code == 0, err
    d = dest / "Ring"
    manifest = json.loads((d / "manifest.json").read_text())
    model_text = (d / "model.json").read_text()
    assert hashlib.sha256(model_text.encode()).hexdigest() == manifest["model_sha256"]
    m = CheckedModel.model_validate_json(model_text)
    assert m.name == "Ring" and len(m.neurons) == 2
    kernel = d / manifest["kernel"]
    assert kernel.name.startswith("npgk_") and "def step" in kernel.read_text()
    assert manifest["kernel_source_sha256"] == hashlib.sha256(kernel.read_bytes()).hexdigest()
    assert manifest["versions"]["numba"]
    assert any(s["path"].endswith("ring.circuit") for s in manifest["sources"])
    assert (d / "pass_lower.json").exists() and (d / "pass_parse.json").exists()
    # whole files only: no temporary names left behind
    assert not [p for p in d.iterdir() if p.name.startswith(".")]


def test_compile_unknown_pass(capsys, tmp_path, ring):
    code, _, err = run(capsys, "compile", ring, "-o", tmp_path, "--dump", "lowr")
    assert code == 1
    assert "error[E089]" in err and "lower" in err


def test_compile_without_files_compiles_project_circuits(capsys, tmp_path, monkeypatch):
    import npgdsl.cli as cli

    seen = []
    monkeypatch.setattr(cli, "_check_result", lambda paths, **kw: seen.extend(paths) or (_ for _ in ()).throw(
        cli.typer.Exit(0)))
    code, _, _ = run(capsys, "compile", "-o", tmp_path)
    assert code == 0
    names = {Path(p).name for p in seen}
    assert "hindlegs.circuit" in names
    assert not any("/std/" in p for p in seen)


def test_graph_dot(capsys, tmp_path, ring):
    code, out, _ = run(capsys, "graph", ring)
    assert code == 0
    assert out.startswith('digraph "Ring"')
    assert '"a" -> "b"' in out
    target = tmp_path / "g.dot"
    code, _, err = run(capsys, "graph", ring, "-o", target)
    assert code == 0
    assert target.read_text() == out
    from npgdsl.dot import have_dot

    if have_dot():
        assert target.with_suffix(".svg").read_text().lstrip().startswith("<?xml")
    else:
        assert "not installed" in err


def test_graph_of_the_hind_leg_circuit(capsys):
    from npgdsl.resources import circuits_dir

    code, out, err = run(capsys, "graph", circuits_dir() / "hindlegs.circuit")
    assert code == 0, err
    assert 'subgraph "cluster_LH.npg.extensor"' in out
    assert "arrowhead=tee" in out  # inhibitory synapses
    assert '"muscle:LH.Sol"' in out
