"""Issue 15, sweeps and kill -9: forked workers die with the sweep, the lock goes with its
owner (a held lock whose owner is gone is taken over), and the rerun resumes."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable


def _sweep_file(tmp: Path, n: int, duration: str = "20 s") -> Path:
    p = tmp / "s.yaml"
    p.write_text(f"sweep: killed\ntarget: fictive\nduration: {duration}\nsettle: 0.1 s\nvectorize: false\n"
                 f"parameters:\n  h_to_t1:\n    range: {{start: 1.3, stop: 2.0, num: {n}}}\nmetrics: [period]\n")
    return p


def _env():
    return dict(os.environ, PYTHONPATH=str(ROOT))


def _children(pid: int) -> list[int]:
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            if ppid == pid:
                out.append(int(d.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_kill_9_of_a_sweep_takes_its_workers_and_the_rerun_resumes(tmp_path):
    f = _sweep_file(tmp_path, 60)
    out = tmp_path / "out"
    p = subprocess.Popen([PY, "-m", "npgdsl.cli", "sweep", str(f), "--workers", "2", "--out", str(out)],
                         env=_env(), cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    rows = out / "rows.jsonl"
    deadline = time.time() + 240
    while time.time() < deadline and not (rows.exists() and rows.read_bytes().count(b"\n") >= 2):
        time.sleep(0.2)
        assert p.poll() is None, p.stderr.read()
    workers = _children(p.pid)
    assert workers, "no worker processes"
    p.kill()
    p.wait()
    deadline = time.time() + 20
    while time.time() < deadline and any(_alive(w) for w in workers):
        time.sleep(0.1)
    assert not any(_alive(w) for w in workers), "a worker outlived its sweep"
    done = rows.read_bytes().count(b"\n")
    assert 2 <= done < 60
    r = subprocess.run([PY, "-m", "npgdsl.cli", "sweep", str(f), "--workers", "2", "--out", str(out)],
                       env=_env(), cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "S030" not in r.stderr
    ids = [json.loads(x)["run_id"] for x in rows.read_text().splitlines() if x.strip()]
    assert len(set(ids)) == 60


def test_a_lock_held_for_an_owner_that_is_gone_is_taken_over(tmp_path):
    f = _sweep_file(tmp_path, 2, "0.2 s")
    out = tmp_path / "out"
    out.mkdir()
    dead = int(subprocess.run([PY, "-c", "import os; print(os.getpid())"], capture_output=True, text=True).stdout)
    (out / ".lock").write_text(f"{dead}\n")
    # an orphan that still holds the lock (as a worker of an older npgdsl would after kill -9)
    holder = subprocess.Popen([PY, "-c", "import fcntl, os, sys, time; fd = os.open(sys.argv[1], os.O_RDWR);"
                               " fcntl.flock(fd, fcntl.LOCK_EX); print('held', flush=True); time.sleep(120)",
                               str(out / ".lock")], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        r = subprocess.run([PY, "-m", "npgdsl.cli", "sweep", str(f), "--workers", "1", "--out", str(out)],
                           env=_env(), cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, r.stderr
        # a live owner is respected
        (out / ".lock").unlink()
        (out / ".lock").write_text(f"{holder.pid}\n")
        holder2 = subprocess.Popen([PY, "-c", "import fcntl, os, sys, time; fd = os.open(sys.argv[1], os.O_RDWR);"
                                    " fcntl.flock(fd, fcntl.LOCK_EX); print('held', flush=True); time.sleep(120)",
                                    str(out / ".lock")], stdout=subprocess.PIPE, text=True)
        try:
            assert holder2.stdout.readline().strip() == "held"
            r2 = subprocess.run([PY, "-m", "npgdsl.cli", "sweep", str(f), "--workers", "1", "--out", str(out)],
                                env=_env(), cwd=ROOT, capture_output=True, text=True, timeout=300)
            assert r2.returncode == 1 and "error[S030]" in r2.stderr and f"(process {holder.pid})" in r2.stderr
        finally:
            holder2.kill()
            holder2.wait()
    finally:
        holder.kill()
        holder.wait()


def test_a_forked_child_does_not_hold_the_lock(tmp_path):
    from npgdsl.sweep.store import RunStore

    store = RunStore(tmp_path / "o", "fp", {"kind": "sweep"})
    pid = os.fork()
    if pid == 0:  # the child: its copy of the lock was closed at fork
        try:
            os.fstat(store._lock_fd)
            os._exit(3)
        except OSError:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    store.close()
    assert int((tmp_path / "o" / ".lock").read_text()) == os.getpid()
