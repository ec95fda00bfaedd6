"""npgc export --lems: the exported file runs in pylems as it stands and agrees with npgdsl.

Each circuit is exported, simulated with pylems (``lems.run.run(FILE, nogui=True)``, in a
temporary working directory, where pylems writes the OutputFile) and compared, column by
column, with npgdsl's own run of the same circuit at the same dt (``npgdsl.run.simulate``,
the kernel of ``npgc sim``; the small circuits of the rule tests against its plain-Python
oracle ``npgdsl.interp``, which needs no JIT).

Tolerances, and why. The two runs differ in two known ways, both O(dt):
pylems advances every state with forward Euler (npgdsl: exponential Euler for affine
ODEs), and pylems steps one component after another, so the outputs a neuron's ODE
reads are those of the previous step (npgdsl: synchronous, docs/internals.md). So

* where neither applies, the runs are the same arithmetic: the Hopf oscillator of
  examples/hopf.circuit (not affine: forward Euler in both; its drive is constant)
  agrees to 1e-12;
* elsewhere the largest difference of any output over the run, at dt = 0.1 ms, is
  bounded (measured: fictive 0.040 over 1 s, Matsuoka 0.032 over 2 s, outputs between
  0 and 1; the bound is about 1.5x the measurement), the periods agree within 1-2 %,
  and the difference shrinks with dt (fictive: 0.19 at 0.5 ms, 4.8x the 0.1 ms one);
* a chain of units without states (no ODE) gives npgdsl's outputs exactly.
"""
from __future__ import annotations

import contextlib
import io
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

lems_run = pytest.importorskip("lems.run", reason="PyLEMS (the test extra) is not installed")

from npgdsl.cli import main  # noqa: E402
from npgdsl.diagnostics import CODES  # noqa: E402
from npgdsl.export.lems import LemsExportError, export_lems, write_lems  # noqa: E402
from npgdsl.frontend import check_files  # noqa: E402
from npgdsl.interp import interpret  # noqa: E402
from npgdsl.run import simulate  # noqa: E402
from npgdsl.lang.symbols import evaluate_symbols  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
FICTIVE = ROOT / "examples/fictive.circuit"
HOPF = ROOT / "examples/hopf.circuit"
MATSUOKA = ROOT / "examples/matsuoka.circuit"


def _model(path):
    res = check_files([str(path)])
    assert res.ok and len(res.models) == 1, [d.message for d in res.diagnostics]
    return res.models[0]


def _pylems(xml: Path, export) -> dict[str, np.ndarray]:
    """Run the file with pylems in its folder; its OutputFile as path -> column (and "time")."""
    with contextlib.chdir(xml.parent), contextlib.redirect_stdout(io.StringIO()):
        lems_run.run(str(xml), nogui=True)
    data = np.loadtxt(xml.parent / export.data_file)
    out = {"time": data[:, 0]}
    for j, (path, _id) in enumerate(export.columns):
        out[path] = data[:, j + 1]
    return out


def _both(tmp_path, path, duration, dt, sets=(), oracle=False):
    """pylems's run of the exported file and npgdsl's (the kernel of `npgc sim`; for the small
    circuits of the rule tests its plain-Python oracle, npgdsl.interp, which needs no JIT)."""
    model = _model(path)
    xml = tmp_path / f"{path.stem}.xml"
    exp = write_lems(xml, model, list(sets), duration, dt)
    got = _pylems(xml, exp)
    if oracle:
        steps = int(round(duration / dt))
        outputs = interpret(model, evaluate_symbols(model), dt, steps)
        time = np.arange(steps + 1) * dt
    else:
        ref = simulate(model, duration, dt, list(sets))
        outputs, time = ref.outputs, ref.time
    n = len(time)
    assert len(got["time"]) >= n - 1
    n = min(n, len(got["time"]))
    np.testing.assert_allclose(got["time"][:n], time[:n], atol=1e-9)
    return model, exp, {p: v[:n] for p, v in got.items()}, {p: v[:n] for p, v in outputs.items()}


def _max_diff(got, ref):
    return max(float(np.max(np.abs(got[p] - ref[p]))) for p in ref)


def _period(t, u, level=0.5):
    """Mean interval between upward crossings of ``level`` (linear interpolation)."""
    i = np.nonzero((u[:-1] < level) & (u[1:] >= level))[0]
    tc = t[i] + (level - u[i]) / (u[i + 1] - u[i]) * (t[i + 1] - t[i])
    assert len(tc) >= 2, "fewer than two cycles"
    return float(np.mean(np.diff(tc)))


# --------------------------------------------------------------------------
# Agreement with npgdsl
# --------------------------------------------------------------------------


def test_fictive_npg_agrees_and_converges(tmp_path):
    model, exp, got, ref = _both(tmp_path, FICTIVE, 1.0, 1e-4)
    assert [p for p, _ in exp.columns] == [n.path for n in model.neurons]  # every neuron output recorded
    err = _max_diff(got, ref)
    assert err < 0.06, err
    t = np.arange(len(ref["ti"])) * 1e-4
    for leader in ("npg.extensor.H", "npg.flexor.H"):
        p_lems, p_npg = _period(t, got[leader]), _period(t, ref[leader])
        assert abs(p_lems - p_npg) / p_npg < 0.005, (leader, p_lems, p_npg)
    # the difference is the O(dt) of the two schemes: 5x the step, about 5x the difference
    coarse = tmp_path / "coarse"
    coarse.mkdir()
    _, _, got5, ref5 = _both(coarse, FICTIVE, 1.0, 5e-4)
    assert _max_diff(got5, ref5) > 3 * err


def test_hopf_example_agrees(tmp_path):
    _, _, got, ref = _both(tmp_path, HOPF, 1.0, 2e-4)
    # forward Euler in both, constant drive: the same arithmetic
    np.testing.assert_allclose(got["hopf"], ref["hopf"], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(got["tonic"], ref["tonic"])
    assert max(float(np.max(np.abs(got[p] - ref[p]))) for p in ("e", "f")) < 0.05


def test_matsuoka_half_centre_agrees(tmp_path):
    _, _, got, ref = _both(tmp_path, MATSUOKA, 2.0, 1e-4)
    err = _max_diff(got, ref)
    assert err < 0.05, err
    t = np.arange(len(ref["e"])) * 1e-4
    for p in ("e", "f"):
        assert got[p].max() > 0.5 and ref[p].max() > 0.5  # both oscillate
        p_lems, p_npg = _period(t, got[p], 0.3), _period(t, ref[p], 0.3)
        assert abs(p_lems - p_npg) / p_npg < 0.005, (p, p_lems, p_npg)
    # anti-phase: one half-centre silent while the other is active
    assert float(np.mean((got["e"] > 0.05) & (got["f"] > 0.05))) < 0.1


def test_a_chain_of_units_without_states_is_exact(tmp_path):
    # u(0) with the channels 0, then one step of delay per unit along the chain, as npgdsl
    c = _write(tmp_path, """\
import "std/neurons.circuit"
circuit M {
    ti = Tonic(1)
    a = MotorNeuron()
    b = VariableGain()
    ti -> a 2.0
    a -> b.signal 0.5
    ti -> b.gain 3.0
}
""")
    _, _, got, ref = _both(tmp_path, c, 0.005, 1e-3, oracle=True)
    for p in ("ti", "a", "b"):
        np.testing.assert_array_equal(got[p], ref[p])
    assert list(ref["b"][:3]) == [0.0, 0.0, 3.0]


# --------------------------------------------------------------------------
# What the file says
# --------------------------------------------------------------------------


def test_structure_kinds_dynamics_units_simulation():
    model = _model(FICTIVE)
    exp = export_lems(model, evaluate_symbols(model), 0.25, 2e-4, data_file="f.dat")
    root = ET.fromstring(exp.text)
    cts = {c.get("name"): c for c in root.iter("ComponentType")}
    assert set(exp.component_types) == {"Tonic", "Interneuron", "Silent"}
    inter = cts["Interneuron"].find("Dynamics")
    assert [s.get("name") for s in inter.iter("StateVariable")] == ["xp", "xm"]
    assert [d.get("variable") for d in inter.iter("TimeDerivative")] == ["xp", "xm"]
    # the clamp and the reset, in order
    tests = [o.get("test") for o in inter.iter("OnCondition")]
    assert tests == ["(xm .gt. 1.0)", "(xm .ge. 1.0)"]
    # channel sums and the output
    dvs = {d.get("name"): d for d in inter.iter("DerivedVariable")}
    assert dvs["exc"].get("reduce") == "add" and dvs["inh"].get("reduce") == "add"
    assert inter.find("ConditionalDerivedVariable[@name='u']") is not None
    # units carried: a time parameter in seconds
    assert {d.get("name") for d in root.iter("Dimension")} >= {"time"}
    h = root.find(".//Interneuron[@id='npg__extensor__T1']")
    assert h.get("tau") == "0.1s" and h.get("theta") == "1.0"
    sim = root.find("Simulation")
    assert (sim.get("length"), sim.get("step")) == ("0.25s", "0.0002s")
    cols = [c.get("quantity") for c in sim.iter("OutputColumn")]
    assert len(cols) == len(model.neurons) and cols[0] == "ti/u"
    # an inhibitory synapse carries |w| (the sign picked the channel)
    q = root.find(".//Interneuron[@id='npg__flexor__H']/npgdslInput_from_npg__extensor__Q")
    assert (q.get("w"), q.get("channel")) == ("5.0", "1")


# --------------------------------------------------------------------------
# The command
# --------------------------------------------------------------------------


def test_cli_exports_a_scenario_with_set_and_pylems_runs_it(tmp_path, capsys):
    out = tmp_path / "fictive.xml"
    assert main(["export", "--lems", str(out), "fictive", "--duration", "0.05", "--dt", "0.0005",
                 "--set", "h_to_t1=2"]) == 0
    assert "wrote" in capsys.readouterr().out
    root = ET.parse(out).getroot()
    w = root.find(".//Interneuron[@id='npg__extensor__T1']/npgdslInput_from_npg__extensor__H")
    assert w.get("w") == "2.0"
    with contextlib.chdir(tmp_path), contextlib.redirect_stdout(io.StringIO()):
        lems_run.run(str(out), nogui=True)
    data = np.loadtxt(tmp_path / "fictive.dat")
    assert data.shape[1] == 1 + 15 and len(data) >= 100


def _write(tmp_path, text, name="c.circuit"):
    p = tmp_path / name
    p.write_text(text)
    return p


def _export_fails(tmp_path, circuit: Path, code: str, capsys, line: int | None = None):
    out = tmp_path / "out.xml"
    out.write_text("untouched")
    assert main(["export", "--lems", str(out), str(circuit)]) == 1
    err = capsys.readouterr().err
    assert f"error[{code}]" in err, err
    if line is not None:
        assert f"{circuit}:{line}:" in err and "^" in err, err
    assert out.read_text() == "untouched"  # no half-written file
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".out.xml")] == []
    return err


def test_codes_are_in_the_table():
    for code in ("E100", "E101", "E102"):
        assert code in CODES


def test_e100_a_signal(tmp_path, capsys):
    err = _export_fails(tmp_path, ROOT / "circuits/hindlegs.circuit", "E100", capsys)
    assert "signal" in err
    # a body scenario by name
    assert main(["export", "--lems", str(tmp_path / "h.xml"), "hindlegs"]) == 1
    assert "error[E100]" in capsys.readouterr().err
    assert not (tmp_path / "h.xml").exists()


def test_the_api_raises_a_located_error_and_writes_nothing(tmp_path):
    model = _model(ROOT / "circuits/hindlegs.circuit")
    with pytest.raises(LemsExportError) as ei:
        write_lems(tmp_path / "h.xml", model, None, 0.1, 1e-3)
    e = ei.value
    assert e.code == "E100" and e.span is not None and e.span.path.endswith("hindlegs.circuit")
    assert e.render().startswith(f"{e.span.path}:{e.span.line}:{e.span.col}: error[E100]")
    assert list(tmp_path.iterdir()) == []


KIND = """\
import "std/neurons.circuit"
kind K(a, tau: time) {{
    input net
    state x = 0, y = 0
    d(x)/dt = (net - x) / tau
{rules}
    output {output}
}}
circuit C {{
    d = Tonic(2)
    k = K(1, 10 ms)
    d -> k 1.0
}}
"""


def test_e101_min_of_a_state_in_a_reset(tmp_path, capsys):
    c = _write(tmp_path, KIND.format(rules="    when x >= 1 { y = min(x, a) }", output="x"))
    err = _export_fails(tmp_path, c, "E101", capsys, line=6)
    assert "min/max/clip/select" in err


def test_e101_an_infinite_number(tmp_path, capsys):
    c = _write(tmp_path, KIND.format(rules="    clamp x <= inf", output="x"))
    _export_fails(tmp_path, c, "E101", capsys, line=6)


def test_e102_a_reset_reading_what_an_earlier_reset_wrote(tmp_path, capsys):
    rules = "    when x >= 1 { y = 1 }\n    when y >= 0.5 { x = 0 }"
    c = _write(tmp_path, KIND.format(rules=rules, output="x"))
    err = _export_fails(tmp_path, c, "E102", capsys, line=6)
    assert "'y'" in err and ":6:" in err  # names the state and the earlier rule


def test_e102_a_clamp_then_a_different_threshold(tmp_path, capsys):
    # clamp x <= 1 then `when x > 1`: pylems would test the value before the clamp
    c = _write(tmp_path, KIND.format(rules="    clamp x <= 1\n    when x > 1 { y = 1 }", output="x"))
    _export_fails(tmp_path, c, "E102", capsys, line=6)


def test_e102_an_assignment_reading_an_earlier_assignment(tmp_path, capsys):
    c = _write(tmp_path, KIND.format(rules="    when x >= 1 { x = 0  y = x }", output="x"))
    err = _export_fails(tmp_path, c, "E102", capsys, line=6)
    assert "this `when` assigns" in err


def test_clamp_then_the_same_threshold_is_allowed_and_select_clip_max_become_cases(tmp_path):
    rules = "    clamp x <= a\n    when x >= a { y = 1 }\n    when a <= x { y = 2 }"
    output = "select(y > 1.5, clip(x, 0, 0.9), 0.5 * max(x, a / 4, 0))"
    c = _write(tmp_path, KIND.format(rules=rules, output=output))
    model, exp, got, ref = _both(tmp_path, c, 0.05, 2e-5, oracle=True)
    root = ET.parse(tmp_path / "c.xml").getroot()
    u = root.find(".//ComponentType[@name='K']/Dynamics/ConditionalDerivedVariable[@name='u']")
    assert len(u.findall("Case")) == 4 + 4  # clip: 2 x 2 cases, max of three: 2 x 2 cases
    assert ref["k"][-1] == pytest.approx(0.9) and got["k"][-1] == pytest.approx(0.9)  # clamped, reset, clipped
    # the output jumps to 0.9 at the reset: within a step of each other (Euler vs exponential Euler)
    jg, jr = int(np.argmax(got["k"] > 0.85)), int(np.argmax(ref["k"] > 0.85))
    assert 0 < jr and abs(jg - jr) <= 2, (jg, jr)
    away = np.abs(np.arange(len(ref["k"])) - jr) > 3
    assert np.max(np.abs(got["k"] - ref["k"])[away]) < 0.01


def test_names_pylems_cannot_take_are_renamed(tmp_path):
    # `t` is time in LEMS, `lambda` a Python keyword, `id` an attribute of every component
    c = _write(tmp_path, """\
kind Clock(id: time) {
    input net
    state t: time = 0, lambda = 0
    d(t)/dt = 1
    d(lambda)/dt = (net - lambda) / id
    output lambda + t / id
}
circuit C {
    k = Clock(20 ms)
    k -> k 0.5
}
""")
    _, exp, got, ref = _both(tmp_path, c, 0.1, 1e-4, oracle=True)
    ct = ET.fromstring((tmp_path / "c.xml").read_text()).find(".//ComponentType[@name='Clock']")
    assert {p.get("name") for p in ct.iter("Parameter")} == {"id_", "t_init", "lambda_init"}
    assert [s.get("name") for s in ct.iter("StateVariable")] == ["t_", "lambda_"]
    assert np.max(np.abs(got["k"] - ref["k"])) < 0.01


def test_bad_set_and_a_weight_sign_the_target_refuses(tmp_path, capsys):
    out = tmp_path / "f.xml"
    assert main(["export", "--lems", str(out), "fictive", "--set", "h_to_t2=1"]) == 1
    assert "error[E090]" in capsys.readouterr().err
    # Silent takes only inhibition
    assert main(["export", "--lems", str(out), "fictive", "--set", "npg.extensor.IP->npg.extensor.PF=1"]) == 1
    assert "error[E094]" in capsys.readouterr().err
    assert not out.exists()


def test_the_exporter_imports_no_body_sweep_or_cli():
    import subprocess
    import sys

    code = ("import sys, npgdsl.export.lems; "
            "bad = [m for m in sys.modules if m.startswith(('npgdsl.body', 'npgdsl.sweep', 'npgdsl.cli', 'lems'))]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)
