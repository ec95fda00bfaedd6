"""Issue 12, start-up of the simulation commands: a warm process loads the kernels' machine
code without Numba's target refresh (npgdsl.cache._install_light_load), bit for bit the code
a cold process compiled; the npgc process pauses and freezes its cycle collector
(npgdsl/process.py) and nothing else does."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable

_PROBE = r"""
import json, sys
from npgdsl.cli import main
rc = main(sys.argv[1:])
from numba.core.registry import cpu_target
ctx = cpu_target.target_context
print("\nPROBE " + json.dumps({"rc": rc, "registries": len(ctx._registries)}))
"""


def _run(tmp_path, *argv):
    env = dict(os.environ, NPGDSL_CACHE=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    p = subprocess.run([PY, "-c", _PROBE, *argv], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    line = [x for x in p.stdout.splitlines() if x.startswith("PROBE ")]
    assert line, p.stderr
    return json.loads(line[-1][6:])


def _arrays(path):
    with np.load(path) as z:
        return {k: z[k] for k in z.files if k != "__meta__"}


@pytest.mark.parametrize("argv", [("fictive", "--duration", "0.3"), ("hindlegs", "--duration", "0.4")],
                         ids=["fictive", "hindlegs"])
def test_a_warm_process_loads_the_cached_code_without_the_refresh_and_runs_the_same(tmp_path, argv):
    cold = _run(tmp_path, "sim", *argv, "--out", str(tmp_path / "cold.npz"))
    warm = _run(tmp_path, "sim", *argv, "--out", str(tmp_path / "warm.npz"))
    assert cold["rc"] == warm["rc"] == 0
    assert cold["registries"] > 0  # compiling refreshed the target context
    assert warm["registries"] == 0  # loading did not
    a, b = _arrays(tmp_path / "cold.npz"), _arrays(tmp_path / "warm.npz")
    assert a.keys() == b.keys() and len(a) > 2
    for k in a:
        assert a[k].tobytes() == b[k].tobytes(), k


_TWO = r"""
import hashlib, json, sys
sys.path.insert(0, "tests")
import kernel_models as km
from npgdsl.run import simulate

b = km.Builder("Other", km.STD_KINDS)
b.neuron("ti", "Tonic", {"level": 1.0})
b.neuron("x", "Interneuron", {"theta": 0.1, "gain": 1.0, "tau": 0.01})
b.synapse("ti", "x", 1.5)
out = []
for model in (km.fictive_model(), b.build()):
    t = simulate(model, 0.2, 0.5e-3)
    digest = hashlib.sha256(b"".join(t[k].tobytes() for k in t.keys())).hexdigest()
    out.append({"kernel": t.meta["kernel"], "digest": digest})
from numba.core.registry import cpu_target
print(json.dumps({"runs": out, "registries": len(cpu_target.target_context._registries)}))
"""


def test_a_miss_after_a_light_load_still_compiles_the_same_code(tmp_path):
    """A process that loaded one kernel without the refresh, then compiles another (a miss):
    the compiler refreshes the context itself, and both run as in a cold process."""
    env = dict(os.environ, NPGDSL_CACHE=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))

    def child():
        p = subprocess.run([PY, "-c", _TWO], cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, p.stderr
        return json.loads(p.stdout.strip().splitlines()[-1])

    cold = child()
    second = cold["runs"][1]["kernel"]
    for f in [*(tmp_path / "cache").glob(f"{second}.py"), *(tmp_path / "cache" / "__pycache__").glob(f"{second}.*")]:
        f.unlink()
    warm = child()
    assert [r["kernel"] for r in warm["runs"]] == [r["kernel"] for r in cold["runs"]]
    assert [r["digest"] for r in warm["runs"]] == [r["digest"] for r in cold["runs"]]
    assert warm["registries"] > 0  # the miss compiled, after a refresh
    assert (tmp_path / "cache" / f"{second}.py").is_file()


_GC_CHILD = r"""
import atexit, gc, sys
from npgdsl.cli import main
atexit.register(lambda: print("\nGC", gc.isenabled(), gc.get_freeze_count() > 0, flush=True))
rc = main(sys.argv[1:])
print("RETURNED", rc)
sys.exit(rc)
"""


@pytest.mark.parametrize("command, paused, at_once, rc", [(["check", "examples/fictive.circuit"], True, True, 0),
                                                          (["check", "no/such.circuit"], True, True, 1),
                                                          (["--version"], False, True, 0),
                                                          (["view", "--help"], False, False, 0)])
def test_only_the_npgc_process_pauses_and_freezes_its_collector_and_ends_at_once(tmp_path, command, paused,
                                                                                 at_once, rc):
    """npgdsl/process.py: in the npgc process (here a script called npgc) sim and check run
    with the collector paused; every command freezes it; a command that is not long-running
    runs the atexit handlers and ends with its exit code and its output flushed, without
    returning from main; elsewhere (python -c, a test, a program) main returns and the
    collector is left alone."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    script = tmp_path / "npgc"  # the console script's name: this process is npgc
    script.write_text(_GC_CHILD)
    for argv, entry in (([PY, str(script)], True), ([PY, "-c", _GC_CHILD], False)):
        p = subprocess.run(argv + command, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
        assert p.returncode == rc, p.stderr
        if rc == 0 and command[0] == "check":
            assert "ok" in p.stdout.lower() or "Fictive" in p.stdout, p.stdout
        if rc == 1:
            assert "error" in p.stderr, p.stderr
        line = [x for x in p.stdout.splitlines() if x.startswith("GC ")]
        assert line, (p.stdout, p.stderr)
        _, enabled, frozen, = line[-1].split()
        assert enabled == str(not (entry and paused)) and frozen == str(entry), (argv, command, line)
        assert ("RETURNED" in p.stdout) == (not (entry and at_once)), p.stdout


@pytest.mark.parametrize("deflater", ["isal", "zlib"])
def test_a_trace_deflated_by_isal_or_by_zlib_reads_back_the_same(tmp_path, monkeypatch, deflater):
    """io.trace._savez: ISA-L deflates the members (zlib without isal); numpy.load reads
    either file, every array equal to the one written, and the members are compressed."""
    import zipfile

    from npgdsl.io import trace as tr

    assert tr._isal is not None  # a dependency (pyproject.toml)
    if deflater == "zlib":
        monkeypatch.setattr(tr, "_isal", None)
    rng = np.random.default_rng(3)
    n = 6000
    t = np.arange(n) * 1e-3
    outputs = {f"N{i}.u": np.cumsum(rng.normal(size=n)) * (i % 5) for i in range(60)}
    outputs["empty.u"] = np.zeros(n)
    trace = tr.Trace(time=t, outputs=outputs, meta={"circuit": "x", "dt": 1e-3})
    path = tr.write_npz(tmp_path / "t.npz", trace)
    with zipfile.ZipFile(path) as zf:
        empty = zf.getinfo("empty.u.npy")
        assert empty.compress_type == zipfile.ZIP_DEFLATED and empty.compress_size < empty.file_size / 20
        assert zf.testzip() is None  # every member's CRC
    back = tr.read_npz(path)
    assert back.meta == trace.meta and np.array_equal(back.time, t)
    assert all(np.array_equal(back[k], v) for k, v in outputs.items())


@pytest.mark.parametrize("target", ["fictive", "hindlegs"])
def test_on_a_terminal_the_progress_display_and_the_end_work(tmp_path, target):
    """On a terminal a run shows rich's progress display (a body run's bar, a bodyless run's
    spinner) on stderr: rich gets the Console itself (cli._Console.real), and the npgc
    process ends with the summary printed and exit code 0."""
    import pty

    master, slave = pty.openpty()
    env = dict(os.environ, PYTHONPATH=str(ROOT), COLUMNS="100")
    p = subprocess.Popen([PY, "-m", "npgdsl.cli", "sim", target, "--duration", "0.2", "--out", str(tmp_path / "t.npz")],
                         cwd=ROOT, env=env, stdin=slave, stdout=slave, stderr=slave, close_fds=True)
    os.close(slave)
    chunks = []
    while True:
        try:
            b = os.read(master, 1 << 16)
        except OSError:  # EIO: the other side is closed
            break
        if not b:
            break
        chunks.append(b)
    os.close(master)
    rc = p.wait(timeout=600)
    text = b"".join(chunks).decode("utf-8", "replace")
    assert rc == 0, text
    assert "Traceback" not in text and "TypeError" not in text, text
    assert "summary" in text and (tmp_path / "t.summary.json").is_file()
