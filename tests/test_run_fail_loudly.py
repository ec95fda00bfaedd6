"""A run without a body that goes to inf or NaN stops with E096, exit 1, and keeps the
trace up to the first non-finite output (issue 13: never a NaN reported as success)."""
from __future__ import annotations

import json

import numpy as np

from npgdsl.cli import main
from npgdsl.resources import data_dir


def test_a_bodyless_blow_up_is_E096_with_the_trace_so_far(tmp_path, capsys):
    hopf = str(data_dir("examples") / "hopf.circuit")
    out = tmp_path / "r"
    code = main(["sim", hopf, "--dt", "0.05", "--set", "hopf.alpha=100Hz", "--duration", "20", "--out", str(out),
                 "--json"])
    cap = capsys.readouterr()
    assert code == 1 and "error[E096]" in cap.err and "the trace stops there" in cap.err
    record = json.loads(cap.out)
    assert record["status"] == "diverged"
    with np.load(out / "hopf.npz") as z:
        t = z["time"]
        ys = [z[k] for k in z.files if k != "time" and z[k].shape == t.shape]
    assert ys
    assert 0 < t[-1] < 20
    assert not all(np.isfinite(y[-1]) for y in ys)  # the first bad row is kept ...
    assert all(np.isfinite(y[:-1]).all() for y in ys)  # ... and nothing after it


def test_a_finite_run_is_ok(tmp_path, capsys):
    hopf = str(data_dir("examples") / "hopf.circuit")
    code = main(["sim", hopf, "--duration", "1", "--out", str(tmp_path), "--json"])
    assert code == 0 and json.loads(capsys.readouterr().out)["status"] == "ok"


def test_a_bare_number_for_a_time_suggests_the_unit_in_use(tmp_path, capsys):
    fictive = str(data_dir("examples") / "fictive.circuit")
    code = main(["sim", fictive, "--set", "npg.extensor.T1.tau=500", "--duration", "0.1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and "E090" in err and "500ms (it is now 100 ms)" in err
    assert not list(tmp_path.iterdir())  # nothing written


def test_a_non_finite_set_is_refused(tmp_path, capsys):
    fictive = str(data_dir("examples") / "fictive.circuit")
    code = main(["sim", fictive, "--set", "h_to_t1=inf", "--duration", "0.1", "--out", str(tmp_path)])
    assert code == 1 and "not a finite number" in capsys.readouterr().err


def test_an_unknown_kind_is_one_error_not_its_synapses_too(tmp_path):
    from npgdsl.frontend import check_files

    p = tmp_path / "x.circuit"
    p.write_text('import "std/neurons.circuit"\ncircuit C {\n    a = Interneuorn(0.1, 1, 10 ms)\n'
                 '    b = Interneuron(0.1, 1, 10 ms)\n    a -> b 1.0\n    b -> a 1.0\n}\n')
    res = check_files([str(p)])
    assert [(d.code, d.span.line) for d in res.diagnostics] == [("E011", 3)]


def test_a_set_outside_a_kinds_domain_is_refused_at_run_time(tmp_path, capsys):
    fictive = str(data_dir("examples") / "fictive.circuit")
    code = main(["sim", fictive, "--set", "npg.extensor.T1.tau=-25ms", "--duration", "0.1", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and "E090" in err and "must be > 0 ms; it is -25 ms" in err
    code = main(["sim", fictive, "--set", "npg.extensor.t1_tau=0ms", "--duration", "0.1", "--out", str(tmp_path)])
    err = capsys.readouterr().err  # through a module parameter that the neuron's tau follows
    assert code == 1 and "parameter tau of npg.extensor.T1" in err


def test_dump_of_a_pass_without_a_value_is_E089_and_writes_nothing(tmp_path, capsys):
    fictive = str(data_dir("examples") / "fictive.circuit")
    out = tmp_path / "build"
    assert main(["compile", fictive, "-o", str(out), "--dump", "units"]) == 1
    assert "E089" in capsys.readouterr().err and not out.exists()
    assert main(["compile", fictive, "-o", str(out), "--dump", "signs", "--dump", "codegen"]) == 0
    capsys.readouterr()
    assert (out / "Fictive" / "pass_signs.json").is_file() or (out / "Fictive" / "pass_signs.txt").is_file()
    assert (out / "Fictive" / "pass_codegen.py").is_file()


def test_an_empty_file_or_a_library_is_not_passed_silently(tmp_path, capsys):
    empty = tmp_path / "empty.circuit"
    empty.write_text("# nothing here\n")
    for cmd in (["check"], ["compile", "-o", str(tmp_path / "b")], ["graph"]):
        assert main(cmd[:1] + [str(empty)] + cmd[1:]) == 1
        assert "E052" in capsys.readouterr().err
    lib = str(data_dir("circuits") / "std" / "neurons.circuit")
    assert main(["check", lib]) == 0
    assert "a library (7 kinds, 0 modules; no circuit to run)" in capsys.readouterr().out
    for cmd in (["compile", "-o", str(tmp_path / "b")], ["graph"]):
        assert main(cmd[:1] + [lib] + cmd[1:]) == 1
        assert "no circuit in" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


import pytest  # noqa: E402


@pytest.mark.parametrize("argv,code,words", [
    (["sim", "fictive", "--duration", "0"], "E095", "--duration must be a positive time"),
    (["sim", "hindlegs", "--duration", "0"], "E095", "--duration must be a positive time"),
    (["sim", "fictive", "--dt", "0"], "E095", "--dt must be a positive time"),
    (["sim", "fictive", "--duration", "1e300"], "E095", "would need about"),
    (["sim", "hindlegs", "--set", "dt=0ms"], "B054", "dt: must be > 0"),
    (["sim", "hindlegs", "--set", "dt=-1ms"], "B054", "dt: must be > 0"),
    (["sim", "hindlegs", "--set", "duration=-1s"], "B054", "duration: must be > 0"),
    (["sim", "hindlegs", "--set", "friction=-1"], "B054", "friction: must be >= 0"),
    (["sim", "hindlegs", "--set", "record_dt=-1ms"], "B054", "record_dt: must be > 0"),
    (["sim", "hindlegs", "--set", "trunk_mass=-1kg"], "B054", "trunk_mass: must be > 0"),
])
def test_values_a_run_cannot_take_are_refused_before_it_starts(tmp_path, capsys, argv, code, words):
    assert main(argv + ["--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert f"error[{code}]" in err and words in err and "internal error" not in err
    assert not list(tmp_path.iterdir())


def test_a_scenario_file_with_a_bad_step_is_located(tmp_path, capsys):
    from npgdsl.resources import circuits_dir

    text = (circuits_dir() / "scenarios" / "hindlegs.yaml").read_text()
    assert "\n  dt: 0.5 ms " in text
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("\n  dt: 0.5 ms ", "\n  dt: 0 ms   ", 1))
    assert main(["sim", str(bad), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert "bad.yaml:" in err and "B052" in err and "must be > 0" in err


def test_a_tuning_objective_is_never_nan():
    """A NaN or inf term (or weight) is a failed run's score, not 'best nan'."""
    from types import SimpleNamespace

    from pydantic import ValidationError

    from npgdsl.sweep.expr import parse_expr
    from npgdsl.sweep.spec import CheckedTerm, Term, TunePlan

    with pytest.raises(ValidationError):
        Term(expr="x", weight=float("nan"))
    plan = SimpleNamespace(terms=[CheckedTerm(parse_expr("x"), 1e300), CheckedTerm(parse_expr("x"), 1e300)],
                           failed=1000.0, aggregate="mean", battery=[SimpleNamespace(name=n) for n in "abc"])
    f, vals = TunePlan.value(plan, [("ok", {"x": 10.0}), ("ok", {"x": float("nan")}), ("ok", {"x": 1e10})])
    assert vals == [2e301, 1000.0, 1000.0]  # a NaN metric, an overflow to inf: the failed score
    assert f == (2e301 + 2000.0) / 3


@pytest.mark.parametrize("item,words", [
    ("body.leg_types.hind.muscles.IP.fmax=-5N", "greater than or equal to 0"),
    ("body.leg_types.hind.segments.thigh.mass=-0.1kg", "greater than 0"),
])
def test_body_values_a_body_cannot_have_are_refused(tmp_path, capsys, item, words):
    assert main(["sim", "hindlegs", "-t", "0.02", "--set", item, "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "error[B054]" in err and words in err
