"""The kernel cache: file naming by hash, warm start without JIT, racing processes.

The subprocess checks use Numba's own dispatcher statistics: a warm process
has cache hits for the kernel's signature and no cache misses (no compilation).
"""
import hashlib
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402
from npgdsl import cache  # noqa: E402
from npgdsl.codegen import generate  # noqa: E402
from npgdsl.lower import lower  # noqa: E402
from npgdsl.model import Num  # noqa: E402
from npgdsl.run import simulate  # noqa: E402

PY = sys.executable

_CHILD = r"""
import hashlib, json, sys, time
import numpy as np
t0 = time.perf_counter()
from npgdsl.cache import load_kernel
src = open(sys.argv[1]).read()
k = load_kernel(src)
ready = time.perf_counter() - t0
st = k.module._kernel.stats
out = {"hits": sum(st.cache_hits.values()), "misses": sum(st.cache_misses.values()),
       "written": k.written, "name": k.name, "ready": ready}
if len(sys.argv) > 2:  # also run: P, X0, I from the parent, 400 steps, digest of the outputs
    z = np.load(sys.argv[2])
    P, X, I = z["P"], z["X"].copy(), z["I"]
    D = np.zeros(int(z["nd"]))
    k.prepare(P, 0.5e-3, D)
    one = np.zeros((1, int(z["nsig2"])))
    k.init_outputs(X, P, I, D, one[0])
    rec = np.empty((400, int(z["nn"])))
    k.run(400, X, P, I, D, one, 1, rec)
    out["digest"] = hashlib.sha256(rec.tobytes()).hexdigest()
print(json.dumps(out))
"""


def _child(src_file, env_cache, arrays=None):
    env = dict(os.environ, NPGDSL_CACHE=str(env_cache))
    args = [PY, "-c", _CHILD, str(src_file)] + ([str(arrays)] if arrays else [])
    return subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _result(p):
    out, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    return json.loads(out.strip().splitlines()[-1])


def _tiny(name: str):
    b = km.Builder(name, km.STD_KINDS)
    b.neuron("ti", "Tonic", {"level": 1.0})
    b.neuron("a", "Interneuron", {"theta": 0.1, "gain": 1.0, "tau": 0.01})
    b.synapse("ti", "a", 1.5)
    return b.build()


def test_second_process_loads_the_kernel_without_compiling(tmp_path):
    model = km.fictive_model()
    comp = km.compiled(model, key="handmade-fictive")
    assert comp.kernel.path.parent == Path(os.environ["NPGDSL_CACHE"])
    assert comp.kernel.path.name == f"{cache.kernel_name(comp.source)}.py"
    src = tmp_path / "kernel_source.py"
    src.write_text(comp.source.text)
    values, P, X, I, D = comp.arrays()
    arr = tmp_path / "arrays.npz"
    np.savez(arr, P=P, X=X, I=I, nd=comp.layout.n_d, nsig2=2 * comp.layout.n_signals, nn=comp.layout.n_neurons)
    r = _result(_child(src, os.environ["NPGDSL_CACHE"], arr))
    assert r["misses"] == 0 and r["hits"] >= 1, r  # loaded from Numba's cache: no JIT
    assert r["written"] is False and r["name"] == comp.kernel.name
    # determinism across processes: the child's run equals this process's, bit for bit
    k = comp.kernel
    k.init_outputs(X, P, I, D, np.zeros(2 * comp.layout.n_signals))
    rec = np.empty((400, comp.layout.n_neurons))
    k.run(400, X, P, I, D, np.zeros((1, 2 * comp.layout.n_signals)), 1, rec)
    assert r["digest"] == hashlib.sha256(rec.tobytes()).hexdigest()


def test_racing_processes_compile_once(tmp_path):
    d = tmp_path / "cache"
    src = tmp_path / "kernel_source.py"
    src.write_text(generate(lower(_tiny(f"Race{time.time_ns()}"))).text)
    procs = [_child(src, d), _child(src, d)]
    results = [_result(p) for p in procs]
    assert sorted(r["misses"] > 0 for r in results) == [False, True], results  # one JIT, one cache load
    assert sum(r["written"] for r in results) == 1
    assert [p.name for p in d.iterdir() if p.suffix == ".py"] == [f"{results[0]['name']}.py"]
    assert not [p for p in d.iterdir() if p.name.endswith(".tmp")]


def test_parameters_and_defaults_do_not_change_the_kernel_but_structure_does(monkeypatch):
    model = km.fictive_model()
    base = cache.kernel_name(generate(lower(model)))
    # a different default of every symbol: same kernel (numbers are array data)
    syms = tuple(s.model_copy(update={"default": Num(value=0.5)}) for s in model.symbols)
    assert cache.kernel_name(generate(lower(model.model_copy(update={"symbols": syms})))) == base
    # overrides do not even reach code generation; the run differs, the kernel file does not
    comp = km.compiled(model, key="handmade-fictive")
    a = simulate(comp, 0.05, 0.5e-3, overrides={"h_to_t1": 2.5})
    assert comp.kernel.name == base and a.meta["kernel"] == base
    # one synapse less: another kernel
    fewer = model.model_copy(update={"synapses": model.synapses[:-1]})
    assert cache.kernel_name(generate(lower(fewer))) != base
    # the body's muscles source is part of the hash (numba cannot see it)
    monkeypatch.setattr(cache, "body_source_hash", lambda: "something else")
    assert cache.kernel_name(generate(lower(model))) != base


def test_cache_dir_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("NPGDSL_CACHE", str(tmp_path / "x"))
    assert cache.cache_dir() == tmp_path / "x"
    monkeypatch.delenv("NPGDSL_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_dir() == tmp_path / "xdg" / "npgdsl"
    monkeypatch.delenv("XDG_CACHE_HOME")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert cache.cache_dir() == tmp_path / "home" / ".cache" / "npgdsl"


def test_the_kernel_source_is_readable_and_loops_over_arrays():
    model = km.legs_model(("LH", "RH"))
    layout = lower(model)
    text = generate(layout).text
    compile(text, "kernel", "exec")
    for i, (p, k) in enumerate(zip(layout.neurons, layout.neuron_kinds)):
        assert f"#   {i:5d}  {k:<16s} {p}\n" in text  # the header's neuron table
    assert "# d(xp)/dt = (exc - xp) / tau  [exponential Euler" in text
    assert "std/neurons.circuit:8" in text
    # one synapse loop, whatever the number of synapses: nothing is unrolled
    assert text.count("+= X[I[k]]") == 1
    bigger = generate(lower(km.legs_model(("LH", "RH", "LF", "RF")))).text
    code = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    code4 = [ln for ln in bigger.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    assert len(code4) == len(code)
    # no number of the model is a literal: change every weight, same text
    assert "2.71" not in "\n".join(code)
