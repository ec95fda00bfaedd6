"""`npgc check` of unchanged files is answered from the user cache (npgdsl/checkcache.py):
the same lines, without the front end; any change to what the check read, or to where an
import was looked for first, runs the passes again."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from npgdsl import checkcache
from npgdsl.resources import data_dir

ROOT = Path(__file__).resolve().parents[1]
FICTIVE = (data_dir("examples") / "fictive.circuit").read_text()
INIT = "    init npg.extensor.H.xp = 2      # start in the extensor phase\n"


def _check(tmp_path, *args, cwd=None):
    """(exit code, stdout, stderr, whether the front end was imported) of a real npgc check."""
    env = dict(os.environ, NPGDSL_CACHE=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-X", "importtime", "-m", "npgdsl.cli", "check", *map(str, args)],
                       cwd=cwd or tmp_path, env=env, capture_output=True, text=True, timeout=120)
    imported = "npgdsl.frontend" in p.stderr
    err = "\n".join(line for line in p.stderr.splitlines() if not line.startswith("import time:"))
    return p.returncode, p.stdout, err, imported


@pytest.fixture()
def circuit(tmp_path):
    p = tmp_path / "fict.circuit"
    p.write_text(FICTIVE)
    return p


def test_a_second_check_of_unchanged_files_is_the_same_answer_without_the_front_end(tmp_path, circuit):
    rc1, out1, err1, front1 = _check(tmp_path, circuit)
    assert rc1 == 0 and front1 and "ok (" in out1, err1
    assert list((tmp_path / "cache" / "check").glob("*.marshal"))
    rc2, out2, err2, front2 = _check(tmp_path, circuit)
    assert (rc2, out2, err2) == (rc1, out1, err1)
    assert not front2  # answered from the cache
    assert "pydantic " not in err2 and "lark " not in err2  # nor pydantic, nor lark (cli_text.py)
    # --no-cache runs the passes, and says the same
    rc3, out3, _, front3 = _check(tmp_path, circuit, "--no-cache")
    assert (rc3, out3) == (rc1, out1) and front3


def test_an_edit_of_the_file_or_of_an_import_runs_the_passes_again(tmp_path, circuit):
    assert _check(tmp_path, circuit)[0] == 0
    circuit.write_text(FICTIVE.replace(INIT, INIT + "    extra = Tonic(1)\n"))
    rc, out, err, front = _check(tmp_path, circuit)
    assert rc == 0 and front, err
    n = int(out.split("(")[1].split()[0])
    assert n == int(_check(tmp_path, circuit, "--no-cache")[1].split("(")[1].split()[0])
    # an imported file of the project (not the library's) edited into an error: exit 1, located
    lib = tmp_path / "mine.circuit"
    lib.write_text("kind Mine(tau: time) {\n    input x\n    state u = 0\n    d(u)/dt = (x - u) / tau\n    output u\n}\n")
    circuit.write_text('import "mine.circuit"\n' + FICTIVE)
    assert _check(tmp_path, circuit)[0] == 0
    assert not _check(tmp_path, circuit)[3]
    lib.write_text(lib.read_text().replace("(x - u) / tau", "(x - u) / tau + nope"))
    rc, out, err, front = _check(tmp_path, circuit)
    assert rc == 1 and front and "mine.circuit:4:" in err and "nope" in err


def test_a_file_created_where_an_import_is_looked_for_first_is_seen(tmp_path, circuit):
    """`import "std/neurons.circuit"` is looked for beside the importing file first, then in
    the library: a file created there later is imported instead (and here it is broken)."""
    assert _check(tmp_path, circuit)[0] == 0
    assert not _check(tmp_path, circuit)[3]
    (tmp_path / "std").mkdir()
    (tmp_path / "std" / "neurons.circuit").write_text("kind Broken( {\n")
    rc, _, err, front = _check(tmp_path, circuit)
    assert rc == 1 and front and "neurons.circuit:1:" in err, err


def test_a_set_file_edited_runs_the_passes_again(tmp_path, circuit):
    circuit.write_text(FICTIVE.replace(INIT, INIT + '    set "best.yaml"\n'))
    best = tmp_path / "best.yaml"
    best.write_text('set:\n  h_to_t1: 2.0\n')
    assert _check(tmp_path, circuit)[0] == 0
    assert not _check(tmp_path, circuit)[3]
    best.write_text('set:\n  no_such_value: 2.0\n')
    rc, _, err, front = _check(tmp_path, circuit)
    assert rc == 1 and front and "no_such_value" in err, err


def test_options_the_directory_and_npgdsl_variables_are_part_of_the_key(tmp_path, circuit):
    rc, plain, _, _ = _check(tmp_path, circuit)
    rc2, signals, _, front = _check(tmp_path, circuit, "--signals")
    assert rc == rc2 == 0 and front and signals == plain  # another command: another entry (no signals here)
    a = checkcache.command_key([str(circuit)], ("x",))
    assert a != checkcache.command_key([str(circuit)], ("y",))
    os.environ["NPGDSL_MAX_NEURONS"] = "5"
    try:
        assert checkcache.command_key([str(circuit)], ("x",)) != a
    finally:
        del os.environ["NPGDSL_MAX_NEURONS"]
    # the same relative path from another folder is another entry (paths are shown relative)
    sub = tmp_path / "sub"
    sub.mkdir()
    rc3, out3, _, front3 = _check(tmp_path, "../fict.circuit", cwd=sub)
    assert rc3 == 0 and front3


def test_errors_body_checks_and_buffers_are_not_kept(tmp_path, circuit):
    circuit.write_text(FICTIVE.replace(INIT, INIT + "    x = Nope()\n"))
    assert _check(tmp_path, circuit)[0] == 1
    assert _check(tmp_path, circuit)[3]  # an error is checked again every time
    assert not (tmp_path / "cache" / "check").exists() or not list((tmp_path / "cache" / "check").glob("*"))
    from npgdsl.frontend import check_files

    assert check_files(["x.circuit"], sources={"x.circuit": FICTIVE}).inputs is None  # an editor's buffer


def test_a_changed_compiler_or_a_damaged_entry_is_a_miss(tmp_path, monkeypatch, circuit):
    monkeypatch.setenv("NPGDSL_CACHE", str(tmp_path / "cache"))
    from npgdsl.frontend import check_files

    res = check_files([str(circuit)])
    assert res.ok and res.inputs
    paths = [p for p, _ in res.inputs]
    assert str(circuit) in paths and any(p.endswith("npg.circuit") for p, _ in res.inputs)
    assert any(sha is None for _, sha in res.inputs)  # std/... was looked for beside the file first
    key = checkcache.command_key([str(circuit)], ())
    checkcache.store(key, res.inputs, "said\n")
    assert checkcache.lookup(key) == "said\n"
    monkeypatch.setattr(checkcache, "fingerprint", lambda: "another compiler")
    assert checkcache.lookup(key) is None
    monkeypatch.undo()
    monkeypatch.setenv("NPGDSL_CACHE", str(tmp_path / "cache"))
    entry = next((tmp_path / "cache" / "check").glob("*.marshal"))
    entry.write_bytes(entry.read_bytes()[:-3])
    assert checkcache.lookup(key) is None
    entry.write_bytes(b"not an entry")
    assert checkcache.lookup(key) is None
    checkcache.store(key, None, "x")  # nothing to key it by: not kept
    assert checkcache.lookup(key) is None


def test_the_fingerprint_follows_the_package_files(tmp_path, monkeypatch):
    a = checkcache.fingerprint()
    assert a == checkcache.fingerprint()
    fake = tmp_path / "pkg"
    (fake / "sub").mkdir(parents=True)
    (fake / "sub" / "m.py").write_text("x = 1\n")
    monkeypatch.setattr(checkcache, "_PKG", fake)
    b = checkcache.fingerprint()
    (fake / "sub" / "m.py").write_text("x = 22\n")
    assert checkcache.fingerprint() != b != a
