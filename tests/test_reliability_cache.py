"""Issue 15, the kernel cache: not on sys.path, kernels checked against their hash, corrupt
entries rebuilt, read-only / file / /dev/null caches (issue 12: keyed by content).

Each case runs a fresh process on a copy of one warmed cache folder (copies keep the files'
mtimes, which Numba's index checks), so only the cases that must compile do.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402
from npgdsl import cache  # noqa: E402
from npgdsl.codegen import generate  # noqa: E402
from npgdsl.lower import lower  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PY = sys.executable

_CHILD = r"""
import json, sys
from npgdsl.cache import load_kernel, cache_dir
src = open(sys.argv[1]).read()
k = load_kernel(src)
st = k.module._kernel.stats
out = {"hits": sum(st.cache_hits.values()), "misses": sum(st.cache_misses.values()), "name": k.name,
       "written": k.written, "on_path": any(str(cache_dir()) in p or p == str(cache_dir().resolve()) for p in sys.path)}
import matplotlib  # a matplotlib.py in the cache must not be the one imported
out["matplotlib"] = matplotlib.__file__
print(json.dumps(out))
"""


def _env(cache_path) -> dict:
    return dict(os.environ, NPGDSL_CACHE=str(cache_path), PYTHONPATH=str(ROOT))


def _child(src: Path, cache_path, wrap=()):
    p = subprocess.run([*wrap, PY, "-c", _CHILD, str(src)], env=_env(cache_path), capture_output=True, text=True,
                       timeout=300)
    return p


def _ok(p) -> dict:
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


def read_only(path: Path) -> tuple[str, ...]:
    """A command prefix that runs the command with ``path`` mounted read-only (root: a private
    mount namespace; otherwise the folder is made read-only with chmod)."""
    if os.geteuid() == 0:
        if shutil.which("unshare") is None:
            pytest.skip("needs unshare(1) to make a read-only folder as root")
        script = f'mount --bind "{path}" "{path}" && mount -o remount,bind,ro "{path}" && exec "$@"'
        probe = subprocess.run(["unshare", "-m", "sh", "-c", script, "sh", "true"], capture_output=True)
        if probe.returncode != 0:
            pytest.skip("cannot make a read-only mount here")
        return ("unshare", "-m", "sh", "-c", script, "sh")
    for q in [path, *path.rglob("*")]:
        if q.is_dir():
            q.chmod(0o555)
    return ()


@pytest.fixture(scope="module")
def warm(tmp_path_factory):
    """(kernel source file, a cache folder holding the compiled kernel)."""
    d = tmp_path_factory.mktemp("warm")
    src = d / "kernel_source.py"
    src.write_text(generate(lower(km.fictive_model())).text)
    c = d / "cache"
    r = _ok(_child(src, c))
    assert r["written"] and r["misses"] == 1
    return src, c, r["name"]


def _copy(warm, tmp_path) -> Path:
    c = tmp_path / "cache"
    shutil.copytree(warm[1], c, copy_function=shutil.copy2)
    return c


def test_a_warm_copy_hits_and_the_cache_is_not_on_sys_path(warm, tmp_path):
    c = _copy(warm, tmp_path)
    marker = tmp_path / "ran"
    (c / "matplotlib.py").write_text(f"open({str(marker)!r}, 'w').write('ran')\n")
    (c / "npgk_0000000000000000000a.py").write_text(f"open({str(marker)!r}, 'w').write('ran')\n")
    r = _ok(_child(warm[0], c))
    assert r["hits"] == 1 and r["misses"] == 0 and not r["written"], r
    assert r["on_path"] is False
    assert not marker.exists() and "site-packages" in r["matplotlib"]
    # a module that only looks like a kernel is not imported from the cache either
    p = subprocess.run([PY, "-c", "import npgdsl.cache as c, sys; c._install_finder(c.cache_dir());\n"
                        "try:\n import npgk_0000000000000000000a\nexcept ImportError: print('refused')"],
                       env=_env(c), capture_output=True, text=True)
    assert p.stdout.strip() == "refused" and not marker.exists(), p.stderr


@pytest.mark.parametrize("damage", ["truncated", "garbage", "edited"])
def test_a_kernel_file_that_does_not_match_its_hash_is_replaced(warm, tmp_path, damage):
    c = _copy(warm, tmp_path)
    f = c / f"{warm[2]}.py"
    good = f.read_bytes()
    if damage == "truncated":  # half-written
        f.write_bytes(good[: len(good) // 2])
    elif damage == "garbage":
        f.write_bytes(os.urandom(4000))
    else:  # tampered: runs at import if it is used
        f.write_bytes(good + f"\nopen({str(tmp_path / 'ran')!r}, 'w')\n".encode())
    dead = int(subprocess.run([PY, "-c", "import os; print(os.getpid())"], capture_output=True, text=True).stdout)
    left = c / f".{f.name}.{dead}.a1b2c3.tmp"  # what a writer killed with -9 leaves
    left.write_bytes(good[:100])
    r = _ok(_child(warm[0], c))
    assert r["written"] and r["name"] == warm[2]
    assert f.read_bytes() == good and not (tmp_path / "ran").exists()
    assert not left.exists()


@pytest.mark.parametrize("which,damage", [("nbi", "garbage"), ("nbi", "truncated"), ("nbc", "garbage"),
                                          ("nbc", "truncated")])
def test_corrupt_numba_files_are_rebuilt(warm, tmp_path, which, damage):
    c = _copy(warm, tmp_path)
    files = sorted((c / "__pycache__").glob(f"{warm[2]}.*.{which}"))
    assert files
    for f in files:
        data = f.read_bytes()
        f.write_bytes(os.urandom(300) if damage == "garbage" else data[: len(data) // 3])
    r = _ok(_child(warm[0], c))
    assert r["misses"] == 1, r  # compiled again
    r2 = _ok(_child(warm[0], c))
    assert r2["hits"] == 1 and r2["misses"] == 0, r2  # and cached again


def test_a_read_only_complete_cache_still_serves_hits(warm, tmp_path):
    c = _copy(warm, tmp_path)
    r = _ok(_child(warm[0], c, read_only(c)))
    assert r["hits"] == 1 and r["misses"] == 0 and not r["written"], r


def _sim(cache_path, out: Path, wrap=()):
    return subprocess.run([*wrap, PY, "-m", "npgdsl.cli", "sim", "fictive", "--duration", "0.01", "--out", str(out)],
                          env=_env(cache_path), capture_output=True, text=True, timeout=300)


def test_unusable_caches_are_a_clear_error(tmp_path):
    f = tmp_path / "a_file"
    f.write_text("x")
    empty = tmp_path / "empty"
    empty.mkdir()
    for c, wrap, what in [(f, (), "is not a folder"), ("/dev/null", (), "is not a folder"),
                          (f / "sub", (), "cannot be created"), (empty, read_only(empty), "has no kernel")]:
        p = _sim(c, tmp_path / "run.npz", wrap)
        assert p.returncode == 1, (c, p.stderr)
        assert f"error[E098]: kernel cache {c}" in p.stderr and what in p.stderr, p.stderr
        assert "Traceback" not in p.stderr


def test_the_same_circuit_by_two_paths_or_copied_is_one_kernel(tmp_path):
    from npgdsl.frontend import check_files

    src = ROOT / "examples" / "fictive.circuit"
    copy = tmp_path / "fictive.circuit"
    copy.write_text(src.read_text())
    (tmp_path / "link.circuit").symlink_to(src)
    names = set()
    texts = set()
    for p in [str(src), os.path.relpath(src), str(copy), str(tmp_path / "link.circuit")]:
        res = check_files([p])
        assert res.ok
        t = generate(lower(res.models[0])).text
        texts.add(t)
        names.add(cache.kernel_name(t))
    assert len(texts) > 1  # the comments name the files...
    assert len(names) == 1  # ...the code is the same: one kernel
