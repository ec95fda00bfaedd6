"""The front end on the reference circuits and on hand-written snippets."""
from __future__ import annotations

import json
import os
import math
from pathlib import Path

import pytest

from npgdsl import model as M
from npgdsl.diagnostics import render
from npgdsl.frontend import PASSES, check_files
from npgdsl.resources import circuits_dir

CIRCUITS = circuits_dir()

ROOT = Path(__file__).resolve().parents[1]


def check_text(tmp_path, text: str, name: str = "t.circuit"):
    p = tmp_path / name
    p.write_text(text)
    return check_files([str(p)])


def model_of(tmp_path, text):
    res = check_text(tmp_path, text)
    assert res.ok, "\n".join(render(d, res.sources) for d in res.diagnostics)
    return res.models[0]


@pytest.mark.parametrize("rel,name,legs", [
    ("circuits/hindlegs.circuit", "HindLegs", ["LH", "RH"]),
    ("circuits/forelegs.circuit", "ForeLegs", ["LF", "RF"]),
    ("circuits/cat.circuit", "Cat", ["LH", "RH", "LF", "RF"]),
    ("examples/fictive.circuit", "Fictive", []),
])
def test_reference_circuits_check(rel, name, legs):
    res = check_files([str(ROOT / rel)])
    assert res.ok, "\n".join(render(d, res.sources) for d in res.diagnostics)
    (m,) = res.models
    assert m.name == name
    assert [l.path for l in m.legs] == legs


def test_hindleg_encodes_tables_row_by_row():
    m = check_files([str(ROOT / "circuits/hindlegs.circuit")]).models[0]
    sym = {s.name: s for s in m.symbols}
    val = lambda n: sym[n].default.value if isinstance(sym[n].default, M.Num) else sym[sym[n].default.name].default.value  # noqa: E731
    # Table 1: T1's tau differs between the modules (through the template parameter)
    assert math.isclose(val("LH.npg.extensor.T1.tau"), 0.100)
    assert math.isclose(val("LH.npg.flexor.T1.tau"), 0.050)
    # Table 2: PF -> T1 is 1.5 (E) and 2.0 (F); cross-module references resolved
    assert math.isclose(val("LH.npg.extensor.PF->LH.npg.extensor.T1"), 1.5)
    assert math.isclose(val("LH.npg.flexor.PF->LH.npg.flexor.T1"), 2.0)
    assert math.isclose(val("LH.npg.extensor.Q->LH.npg.flexor.H"), -5.0)
    # Table 3: NF_E reads the soleus force with a 5 N threshold and K_p in 1/N
    assert sym["LH.npg.extensor.NF.s_off"].dim == M.Dim(m=1, kg=1, s=-2)
    assert sym["LH.npg.extensor.NF.K_p"].dim == M.Dim(m=-1, kg=-1, s=2)
    # Table 4: swing drives IP and TA at 0.5; Table 5: stance x_IP -> VL at 0.6
    assert math.isclose(val("LH.ti->LH.swing.IM_IP.drive"), 0.5)
    # (the stance rows are in two synergies with one window: the hip extensor's on the PFCM, docs/speed.md)
    stance_rows = [n for n in m.neurons if n.path.startswith(("LH.stance.fb", "LH.propulsion.fb"))
                   and n.path.endswith(".SN")]
    assert len(stance_rows) == 8
    # Fig. 5: liftoff closes 50 ms after flexor onset; swing opens 10 ms after
    assert math.isclose(val("LH.liftoff.window.t_end"), 0.050)
    assert math.isclose(val("LH.swing.window.t_start"), 0.010)
    assert math.isinf(val("LH.swing.window.t_end"))
    # one motor neuron per muscle, per leg
    assert sorted(a.muscle for a in m.actuators if a.leg == "LH") == sorted(["IP", "AB", "PB", "VL", "Gas", "Sol", "TA"])
    sigs = {s.name for s in m.signals}
    assert {"LH.IP.length", "LH.Sol.force", "LH.foot.contact", "RH.AB.length"} <= sigs


def test_the_sign_of_a_weight_picks_the_channel(tmp_path):
    m = model_of(tmp_path, 'import "std/neurons.circuit"\ncircuit C {\n a = Interneuron(0.1, 1, 10 ms)\n'
                 ' b = Interneuron(0.1, 1, 10 ms)\n m = MotorNeuron()\n a -> b 2\n b -> a -3\n a -> m -1\n}\n')
    syn = {(s.pre, s.post): s for s in m.synapses}
    assert (syn[("a", "b")].channel_pos, syn[("a", "b")].channel_neg) == ("exc", "inh")
    assert (syn[("a", "m")].channel_pos, syn[("a", "m")].channel_neg) == ("net", "net")


def test_several_errors_are_reported_in_one_run(tmp_path):
    res = check_text(tmp_path, 'import "std/neurons.circuit"\ncircuit C {\n a = Interneuron(0.1, 1, 10)\n'
                     ' b = Interneuon(0.1, 1, 10 ms)\n a -> c 1\n}\n')
    codes = sorted(d.code for d in res.diagnostics)
    assert codes == ["E010", "E011", "E040"], codes
    by = {d.code: d for d in res.diagnostics}
    assert by["E011"].hint == "did you mean 'Interneuron'?"
    assert "write it with a unit" in by["E040"].hint


def test_render_shows_the_line_and_a_caret(tmp_path):
    res = check_text(tmp_path, 'import "std/neurons.circuit"\ncircuit C {\n    x = Tonik(1)\n}\n')
    (d,) = res.diagnostics
    text = render(d, res.sources)
    lines = text.splitlines()
    assert lines[0].endswith("3:9: error[E011]: unknown kind or module 'Tonik'")
    assert lines[1].rstrip().endswith("x = Tonik(1)")
    assert lines[2].index("^") == lines[1].index("Tonik") and lines[2].count("^") == len("Tonik")
    assert lines[3] == "help: did you mean 'Tonic'?"


def test_dimension_variables_follow_the_bound_signal(tmp_path):
    base = ('import "std/neurons.circuit"\nmodule L {\n muscles Sol\n'
            ' s = Sensory(force(Sol), %s, %s, 0, 5 ms)\n}\ncircuit C { l = L() }\n')
    assert check_text(tmp_path, base % ("5 N", "1/N")).ok
    res = check_text(tmp_path, base % ("5", "1/N"))
    assert [d.code for d in res.diagnostics] == ["E040"]
    assert "a force (N)" in res.diagnostics[0].message
    res = check_text(tmp_path, base % ("5 N", "1"))
    assert [d.code for d in res.diagnostics] == ["E040"] and "1/N" in res.diagnostics[0].message


def test_user_kind_without_touching_python(tmp_path):
    res = check_files([str(ROOT / "examples/hopf.circuit")])
    assert res.ok, "\n".join(render(d, res.sources) for d in res.diagnostics)
    kinds = res.models[0].kinds
    assert {"Hopf", "Matsuoka"} <= set(kinds)
    hopf = {o.state: o for o in kinds["Hopf"].odes}
    assert hopf["x"].affine is None  # nonlinear: forward Euler
    mats = {o.state: o for o in kinds["Matsuoka"].odes}
    assert mats["x"].affine is not None and mats["v"].affine is not None


def test_affine_form_found_for_leaky_integrators():
    m = check_files([str(ROOT / "circuits/hindlegs.circuit")]).models[0]
    ode = {o.state: o for o in m.kinds["Interneuron"].odes}
    assert ode["xp"].affine is not None and ode["xp"].affine.b_is_parametric
    win = {o.state: o for o in m.kinds["SynergyWindow"].odes}
    assert win["t"].affine is not None and isinstance(win["t"].affine.b, M.Num) and win["t"].affine.b.value == 0


def test_checked_model_round_trips_through_json():
    m = check_files([str(ROOT / "circuits/forelegs.circuit")]).models[0]
    again = M.CheckedModel.model_validate_json(m.model_dump_json())
    assert again == m
    schema = M.CheckedModel.model_json_schema()
    assert schema["title"] == "CheckedModel" and "neurons" in schema["properties"]
    json.dumps(schema)


def test_passes_are_named_in_order():
    names = [p for p, _ in PASSES]
    assert names == ["parse", "resolve", "elaborate", "setfiles", "values", "signs", "units", "bindings", "assemble",
                     "lower", "codegen"]


@pytest.mark.parametrize("name", ["parse", "resolve", "elaborate", "setfiles", "values", "signs", "assemble", "lower",
                                  "codegen"])
def test_the_driver_keeps_every_pass_value(name):
    """PASSES is the real driver: check_files(through=...) runs up to a pass and keeps its value."""
    from npgdsl.codegen import KernelSource
    from npgdsl.lower import Layout

    path = str(CIRCUITS / "hindlegs.circuit")
    res = check_files([path], through=name)
    assert res.ok
    v = res.stages[name]
    if name not in ("parse", "resolve"):
        v = v["HindLegs"]
    want = {"lower": Layout, "codegen": KernelSource, "assemble": M.CheckedModel}.get(name)
    if want is not None:
        assert isinstance(v, want)
    later = [n for n, _ in PASSES][[n for n, _ in PASSES].index(name) + 1:]
    assert not any(res.stages.get(n) for n in later if n not in ("units", "bindings"))


def test_missing_file_is_a_diagnostic_not_an_exception(tmp_path):
    res = check_files([str(tmp_path / "nope.circuit")])
    assert [d.code for d in res.diagnostics] == ["E092"]


def test_imports_resolve_beside_the_file_then_in_the_library(tmp_path):
    (tmp_path / "mine.circuit").write_text('import "std/neurons.circuit"\nkind Mine() { output 1 }\n')
    m = model_of(tmp_path, 'import "mine.circuit"\ncircuit C { x = Mine()  t = Tonic(1) }\n')
    assert {n.kind for n in m.neurons} == {"Mine", "Tonic"}


def test_several_files_are_checked_each_on_its_own(tmp_path):
    a = tmp_path / "a.circuit"
    b = tmp_path / "b.circuit"
    a.write_text('import "std/neurons.circuit"\ncircuit C { t = Tonic(1) }\n')
    b.write_text('import "std/neurons.circuit"\ncircuit C { t = Tonic(2) }\n')
    res = check_files([str(a), str(b)])
    assert res.ok and [m.name for m in res.models] == ["C", "C"]


def test_the_library_is_loaded_once_whatever_the_path(tmp_path):
    (tmp_path / "std").mkdir()
    res = check_files([str(ROOT / "circuits/cat.circuit")])
    assert res.ok
    paths = [s.path for s in res.models[0].sources]
    assert len(paths) == len({os.path.realpath(p) for p in paths})
