"""The wheel ships its data: build it, install it alone in a fresh venv, run npgc from elsewhere.

The fresh venv gets npgdsl only from the wheel (``--no-deps``). Its
dependencies resolve through a ``.pth`` line naming the current environment's
site-packages; a ``.pth`` *line* adds a path but does not run that folder's own
``.pth`` files, so the editable install of the source checkout stays invisible.
A missing grammar, template or circuit in the wheel therefore fails here.
(``--system-site-packages`` is not used: it would bring back the editable
install and hide missing data.)
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.wheel


def _run(cmd, **kw):
    kw.setdefault("capture_output", True)
    kw.setdefault("text", True)
    kw.setdefault("timeout", 300)
    return subprocess.run([str(c) for c in cmd], **kw)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wheel")
    dist = tmp / "dist"
    r = _run([sys.executable, "-m", "build", "--wheel", "--no-isolation", "--outdir", dist, REPO], cwd=tmp)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    wheels = list(dist.glob("npgdsl-*.whl"))
    assert len(wheels) == 1
    venv = tmp / "venv"
    r = _run([sys.executable, "-m", "venv", "--without-pip", venv])
    assert r.returncode == 0, r.stderr
    py = venv / "bin" / "python"
    r = _run([sys.executable, "-m", "pip", "--python", py, "install", "--no-deps", "--no-index", wheels[0]])
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    purelib = Path(_run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip())
    ours = Path(sysconfig.get_paths()["purelib"])
    (purelib / "_npgdsl_test_deps.pth").write_text(f"{ours}\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "PYTHONHOME")}
    env["NPGDSL_CACHE"] = str(tmp / "cache")
    work = tmp / "elsewhere"
    work.mkdir()
    return {"wheel": wheels[0], "venv": venv, "py": py, "npgc": venv / "bin" / "npgc", "purelib": purelib,
            "env": env, "cwd": work}


def test_wheel_contains_the_data(installed):
    names = set(zipfile.ZipFile(installed["wheel"]).namelist())
    for required in ("npgdsl/cli.py", "npgdsl/_data/grammar/npgdsl.lark", "npgdsl/_data/codegen/kernel.py.tmpl",
                     "npgdsl/_data/circuits/std/neurons.circuit", "npgdsl/_data/circuits/hindlegs.circuit",
                     "npgdsl/_data/examples/fictive.circuit", "npgdsl/_data/vendor/three/three.module.min.js",
                     "npgdsl/_data/vendor/three/OrbitControls.js", "npgdsl/_data/vendor/three/LICENSE",
                     "npgdsl/viewer/page.html", "npgdsl/viewer/viewer.js"):
        assert required in names, required
    assert not any(n.startswith("tests/") for n in names)


def test_npgdsl_comes_from_the_wheel_only(installed):
    r = _run([installed["py"], "-c", "import npgdsl, sys; print(npgdsl.__file__)"], cwd=installed["cwd"],
             env=installed["env"])
    assert r.returncode == 0, r.stderr
    assert Path(r.stdout.strip()).resolve().is_relative_to(installed["purelib"].resolve())
    assert not Path(r.stdout.strip()).resolve().is_relative_to(REPO)


def test_npgc_info_finds_data_inside_the_wheel(installed):
    r = _run([installed["npgc"], "info", "--json"], cwd=installed["cwd"], env=installed["env"])
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    data = (installed["purelib"] / "npgdsl" / "_data").resolve()
    for key in ("grammar_dir", "codegen_dir", "circuits_dir"):
        assert Path(info[key]).resolve().is_relative_to(data), (key, info[key])
    assert Path(info["grammar_file"]).stat().st_size > 0


def test_npgc_check_from_another_directory(installed):
    data = installed["purelib"] / "npgdsl" / "_data"
    # a user's own file that imports the installed standard library
    mine = installed["cwd"] / "mine.circuit"
    mine.write_text((data / "examples" / "fictive.circuit").read_text())
    for f in (data / "circuits" / "hindlegs.circuit", mine):
        r = _run([installed["npgc"], "check", f], cwd=installed["cwd"], env=installed["env"])
        assert r.returncode == 0, r.stderr
        assert ": ok" in r.stdout
    bad = installed["cwd"] / "bad.circuit"
    bad.write_text('import "std/neurons.circuit"\ncircuit B { x = Interneuron(0.1, 1, 10) }\n')
    r = _run([installed["npgc"], "check", bad], cwd=installed["cwd"], env=installed["env"])
    assert r.returncode == 1
    assert "bad.circuit:2:" in r.stderr and "error[E040]" in r.stderr


def test_npgc_compile_uses_the_shipped_templates(installed):
    data = installed["purelib"] / "npgdsl" / "_data"
    src = installed["cwd"] / "fictive_copy.circuit"
    src.write_text((data / "examples" / "fictive.circuit").read_text())
    out = installed["cwd"] / "build"
    r = _run([installed["npgc"], "compile", "-o", out, src], cwd=installed["cwd"], env=installed["env"])
    assert r.returncode == 0, r.stderr
    kernels = list(out.glob("*/npgk_*.py"))
    assert len(kernels) == 1 and "Generated by npgdsl" in kernels[0].read_text()


def test_npgc_view_inlines_the_shipped_three_js(installed):
    """A trace of the built-in hindlegs scenario, its files recorded as missing: the installed
    npgc finds the scenario, the body and three.js inside the wheel."""
    from npgdsl.body.sim import run_open_loop, write_trace

    r = run_open_loop("hindlegs", {}, duration=0.05)
    r.meta.update(scenario_file="/nonexistent/hindlegs.yaml", body_file="/nonexistent/cat.yaml")
    trace = write_trace(installed["cwd"] / "h.npz", r)
    page = installed["cwd"] / "h.html"
    p = _run([installed["npgc"], "view", trace, "-o", page], cwd=installed["cwd"], env=installed["env"])
    assert p.returncode == 0, p.stderr
    shipped = installed["purelib"] / "npgdsl" / "_data" / "vendor" / "three" / "three.module.min.js"
    import base64

    assert base64.b64encode(shipped.read_bytes()).decode() in page.read_text()
