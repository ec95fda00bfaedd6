"""The coupling loop without Python (npgdsl/body/native.py): DART's own functions called from
compiled code give bit for bit the Python loop's runs, and every address is checked first."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import npgdsl.body.sim as S
from npgdsl.body import native as NT
from npgdsl.body.bind import body_checker
from npgdsl.body.scenario import load_scenario
from npgdsl.body.sim import run_open_loop
from npgdsl.body.world import build_world
from npgdsl.frontend import check_files

ROOT = Path(__file__).resolve().parents[1]
HIND = "hindlegs"


def _same(a, b):
    """The same run: the motion and everything else bit for bit; the foot forces (the native
    loop's from the feet's impulses, the Python loop's from DART's contact list) to 1e-9 N."""
    assert a.status == b.status and a.steps == b.steps and a.message == b.message
    assert a.trace.keys() == b.trace.keys()
    for k in a.trace:
        if k.endswith(".grf"):
            assert np.allclose(a.trace[k], b.trace[k], rtol=1e-12, atol=1e-9, equal_nan=True), k
        else:
            assert np.array_equal(a.trace[k], b.trace[k], equal_nan=True), k


def _both(monkeypatch, run):
    monkeypatch.setattr(S, "NATIVE_LOOP", True)
    nat = run()
    monkeypatch.setattr(S, "NATIVE_LOOP", False)
    py = run()
    assert nat.meta["loop"] == "native" and py.meta["loop"] == "python"
    return nat, py


def _feet(bw):
    return [bn for _, bn in bw.feet]


def test_binds_the_pinned_dartpy_and_reads_the_same_state():
    bw = build_world(load_scenario(HIND))
    assert NT.why_not(bw.world, bw.skel, _feet(bw)) is None
    nat = NT.bind_native(bw.world, bw.skel, _feet(bw))
    nd, nf = bw.skel.getNumDofs(), 2
    assert nat.nd == nd and nat.nf == nf and len(nat.NP) == NT.NP_DOF0 + nd + nf
    assert np.all(nat.NP[NT.NP_DOF0:] != 0)
    # the checks read back each dof's and foot's index, and the positions, through the addresses
    lib = NT._library()[0]
    chk = np.zeros(3 * nd + nf + 1)
    NT._probe(nat.NP, NT._addr(lib, NT.SYMBOLS["dofidx"]), NT._addr(lib, NT.SYMBOLS["bodyidx"]),
              NT._addr(lib, NT.SYMBOLS["ndofs"]), chk)
    assert np.array_equal(chk[:nd], np.arange(nd)) and chk[-1] == nd
    assert np.array_equal(chk[nd:2 * nd], bw.skel.getPositions())
    assert list(chk[3 * nd:3 * nd + nf]) == [bn.getIndexInSkeleton() for bn in _feet(bw)]


def test_addresses_that_cannot_be_confirmed_are_refused():
    bw = build_world(load_scenario(HIND))
    lib = NT._library()[0]
    world_vt = (NT._addr(lib, NT.VTABLES["World"][0]), NT.VTABLES["World"][1])
    skel_vt = (NT._addr(lib, NT.VTABLES["Skeleton"][0]), NT.VTABLES["Skeleton"][1])
    assert NT.cpp_address(bw.world, world_vt) is not None
    assert NT.cpp_address(bw.skel, skel_vt) is not None
    assert NT.cpp_address(bw.skel, world_vt) is None  # a Skeleton is not a World
    assert NT.cpp_address(bw.world, skel_vt) is None
    body_vt = (NT._addr(lib, NT.VTABLES["BodyNode"][0]), NT.VTABLES["BodyNode"][1])
    assert NT.cpp_address(_feet(bw)[0], body_vt) is not None
    assert NT.cpp_address(bw.skel, body_vt) is None  # a Skeleton is not a BodyNode
    assert NT.cpp_address(1.5) is None  # too small to be a pybind11 instance
    assert NT.cpp_address(np.zeros(3), world_vt) is None  # a numpy array: no such vtable
    assert not NT._readable(0, NT._maps()) and not NT._readable(12345, NT._maps())
    # the world and skeleton must belong together
    other = build_world(load_scenario("forelegs"))
    assert NT.why_not(bw.world, 42) == "not a dartpy World and Skeleton"
    assert NT.why_not(bw.world, other.skel) == "the skeleton is not in this world"
    assert "foot 0" in NT.why_not(bw.world, bw.skel, _feet(other))  # another skeleton's feet


def test_refused_on_another_dartpy(monkeypatch):
    bw = build_world(load_scenario(HIND))
    monkeypatch.setattr(NT, "DARTPY_VERSION", "0.0.0")
    assert "not 0.0.0" in NT.why_not(bw.world, bw.skel)
    r = run_open_loop(HIND, {"*.VL": 0.3}, duration=0.01)
    assert r.status == "ok" and r.meta["loop"] == "python"  # falls back to the Python loop


@pytest.mark.parametrize("scenario,circuit,T", [("hindlegs", "hindlegs.circuit", 1.0),
                                                ("forelegs", "forelegs.circuit", 0.6)])
def test_walks_are_bit_for_bit_the_python_loop_s(scenario, circuit, T, monkeypatch):
    sc = load_scenario(scenario)
    model = check_files([str(ROOT / "circuits" / circuit)], body_checker=body_checker(sc.body, sc.legs)).models[0]
    _, comp = S.run_circuit(model, sc, duration=0.002)
    nat, py = _both(monkeypatch, lambda: S.run_circuit(model, sc, duration=T, compiled=comp)[0])
    assert nat.status == "ok"
    _same(nat, py)


def test_hard_limit_rearming_and_the_open_loop_are_the_same(monkeypatch):
    """A wide arming margin makes the limits toggle often: each toggle leaves the compiled loop
    for Python and comes back; the run is the Python loop's."""
    monkeypatch.setattr(S, "ARM_MARGIN", 0.6)
    run = lambda: run_open_loop(HIND, {"*.Sol": 0.3, "LH.IP": 0.6, "RH.TA": 0.5}, duration=0.6)  # noqa: E731
    nat, py = _both(monkeypatch, run)
    assert nat.meta["limit_rearms"] > 0 and nat.meta["limit_rearms"] == py.meta["limit_rearms"]
    _same(nat, py)


def test_divergence_in_the_compiled_loop_keeps_the_message_and_partial_trace(monkeypatch):
    run = lambda: run_open_loop(HIND, {"RH.IP": 1.0}, sets=["max_joint_speed=10rad/s"], duration=1.0)  # noqa: E731
    nat, py = _both(monkeypatch, run)
    assert nat.status == "diverged" and "max_joint_speed" in nat.message
    _same(nat, py)
    nan = lambda: run_open_loop(HIND, {"LH.Sol": float("nan")}, duration=0.2)  # noqa: E731
    nat, py = _both(monkeypatch, nan)
    assert nat.status == "diverged" and "not finite" in nat.message
    _same(nat, py)


def test_progress_and_timing_in_the_compiled_loop():
    from npgdsl.body.bind import bind

    seen = []
    bw = build_world(load_scenario(HIND))
    r = S.simulate(bw, bind(bw), None, np.full(14, 0.1), duration=0.3, progress=lambda t, T: seen.append(t))
    assert r.meta["loop"] == "native"
    assert seen[0] == 0.0 and seen[-1] == pytest.approx(0.3) and len(seen) >= 6
    assert np.all(np.diff(seen) > 0)
    bw = build_world(load_scenario(HIND))
    t = S.simulate(bw, bind(bw), None, np.full(14, 0.1), duration=0.2, timing=True)
    assert t.meta["loop"] == "native" and 0 < t.meta["world_step_s"] < t.wall


def test_plain_step_functions_use_the_python_loop():
    r = run_open_loop("free", {}, sets=["activation_init=0"], duration=0.01)
    assert r.meta["loop"] == "native"  # every scenario's legs are chains about y
    bw = build_world(load_scenario(HIND))
    from npgdsl.body.bind import bind

    calls = []

    def spy(*a):
        calls.append(a[0])
        return S.open_loop_kernel().loop_step(*a)

    r = S.simulate(bw, bind(bw), spy, np.zeros(14), duration=0.01)
    assert r.meta["loop"] == "python" and calls == list(range(20))


def test_feet_of_a_twin_world_are_refused():
    """Two worlds of one scenario have skeletons of the same name and feet of the same index:
    the feet must still be this skeleton's own objects."""
    a = build_world(load_scenario(HIND))
    b = build_world(load_scenario(HIND))
    assert NT.why_not(a.world, a.skel, _feet(a)) is None
    assert "not this skeleton's" in NT.why_not(a.world, a.skel, _feet(b))


class _Skel:
    """A skeleton whose dofs come from elsewhere (everything else is the real one's)."""

    def __init__(self, skel, dof):
        self._skel, self._dof = skel, dof

    def __getattr__(self, name):
        return getattr(self._skel, name)

    def getDof(self, k):
        return self._dof(k)


def test_dofs_are_checked_before_anything_is_called_through_them():
    """DegreeOfFreedom has no vtable in dartpy 6.20.0: a dof's address is used only when the
    object is dartpy's DegreeOfFreedom, belongs to this skeleton at its index, and lies in a
    writable data mapping."""
    a = build_world(load_scenario(HIND))
    b = build_world(load_scenario(HIND))
    lib = NT._library()[0]
    skel_vt = (NT._addr(lib, NT.VTABLES["Skeleton"][0]), NT.VTABLES["Skeleton"][1])
    maps = NT._maps()
    ps = NT.cpp_address(a.skel, skel_vt, maps)
    NP = np.zeros(NT.NP_DOF0 + a.skel.getNumDofs(), dtype=np.int64)
    assert NT._check_dofs(a.skel, ps, skel_vt, maps, NP) is None and np.all(NP[NT.NP_DOF0:] != 0)
    not_a_dof = _Skel(a.skel, lambda k: a.skel.getBodyNode(0))
    assert "not dartpy's DegreeOfFreedom" in NT._check_dofs(not_a_dof, ps, skel_vt, maps, NP)
    twin = _Skel(a.skel, lambda k: b.skel.getDof(k))  # the same index in a twin skeleton
    assert "does not belong to this skeleton" in NT._check_dofs(twin, ps, skel_vt, maps, NP)
    shifted = _Skel(a.skel, lambda k: a.skel.getDof((k + 1) % a.skel.getNumDofs()))
    assert "at index" in NT._check_dofs(shifted, ps, skel_vt, maps, NP)
    # data, never code: the module's own text segment is readable but not writable
    code = NT._addr(lib, NT.SYMBOLS["step"])
    assert NT._readable(code, NT._maps()) and not NT._readable(code, NT._maps(writable=True))


def test_a_fallback_to_the_python_loop_says_why(monkeypatch, tmp_path, capsys):
    """Run metadata and the CLI name the reason the compiled loop did not run."""
    from npgdsl.cli import main

    monkeypatch.setattr(NT, "DARTPY_VERSION", "0.0.0")
    r = run_open_loop(HIND, {"*.VL": 0.3}, duration=0.01)
    assert r.meta["loop"] == "python" and "dartpy 6.20.0, not 0.0.0" in r.meta["loop_fallback"]
    assert main(["sim", "hindlegs", "-t", "0.02", "--out", str(tmp_path)]) == 0
    assert "warning: the body loop ran in Python" in capsys.readouterr().err
    monkeypatch.setattr(NT, "DARTPY_VERSION", "6.20.0")
    r = run_open_loop(HIND, {"*.VL": 0.3}, duration=0.01)
    assert r.meta["loop"] == "native" and "loop_fallback" not in r.meta


def test_the_abi_facts_match_the_installed_dartpy():
    """tools/dartpy_abi.py regenerates native.py's mangled names and vtable facts from the
    module's symbol table; for the pinned dartpy they are the ones native.py holds."""
    import importlib.util
    import shutil

    import dartpy

    if shutil.which("nm") is None:
        pytest.skip("binutils' nm is not installed")
    spec = importlib.util.spec_from_file_location("dartpy_abi", Path(__file__).resolve().parents[1] / "tools" /
                                                  "dartpy_abi.py")
    abi = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(abi)
    funcs, vtables, problems = abi.read_abi(dartpy.__file__)
    assert not problems
    assert funcs == NT.SYMBOLS
    assert {k: v for k, v in vtables.items() if k in NT.VTABLES} == NT.VTABLES


_OPEN_CHILD = r"""
import json
import npgdsl.body.sim as S
r = S.run_open_loop("hindlegs", {"*.VL": 0.3}, duration=0.02)
k = S.open_loop_kernel()
out = {"loop": r.meta["loop"], "file": k.__file__}
for n in ("loop_step", "native_steps"):
    st = getattr(k, n).stats
    out[n] = [sum(st.cache_hits.values()), sum(st.cache_misses.values())]
print(json.dumps(out))
"""


def test_the_open_loop_is_the_generated_loop_without_the_controller_and_is_cached(tmp_path):
    """The coupling loop is written once (the kernel template): the open loop's kernel is the
    template rendered for no circuit, differing from a circuit's kernel in the controller's
    call only; it lives in the kernel cache, so a second process loads its compiled loop from
    Numba's disk cache (hits, no misses) instead of compiling it."""
    import json
    import os
    import subprocess
    import sys

    from npgdsl.codegen import generate, open_loop_source
    from npgdsl.lower import lower

    model = check_files([str(ROOT / "circuits" / "hindlegs.circuit")],
                        body_checker=body_checker(str(ROOT / "circuits" / "bodies" / "cat.yaml"))).models[0]

    def loop_lines(text):  # coupled_step, loop_step and native_steps
        return text[text.index("def coupled_step("):].splitlines()

    circ, open_ = loop_lines(generate(lower(model)).text), loop_lines(open_loop_source().text)
    assert len(circ) == len(open_)
    diff = [(a, b) for a, b in zip(circ, open_) if a != b]
    assert len(diff) == 2  # coupled_step's and loop_step's call of the controller, commented out
    for a, b in diff:
        assert a.strip().startswith("_kernel(0, 1, X, P, I, D, sig.reshape(") and b.strip().startswith("# ")
    env = dict(os.environ, NPGDSL_CACHE=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    runs = [json.loads(subprocess.run([sys.executable, "-c", _OPEN_CHILD], env=env, capture_output=True, text=True,
                                      check=True, timeout=300).stdout.strip().splitlines()[-1]) for _ in range(2)]
    assert runs[0]["loop"] == runs[1]["loop"] == "native"
    assert runs[0]["file"] == runs[1]["file"] and runs[0]["file"].startswith(str(tmp_path / "cache"))
    assert runs[0]["loop_step"][1] == runs[0]["native_steps"][1] == 1  # compiled in the first process
    assert runs[1]["loop_step"] == runs[1]["native_steps"] == [1, 0]  # loaded, not compiled, in the second
