"""A scenario file imports overrides files (``set_files:``): scenario parameters and body values
apply when it loads, circuit symbols reach the circuit that runs; a best.yaml of `npgc tune`
with body values round-trips through a scenario's set_files and `npgc sim --set-file`."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from npgdsl.body.overrides import body_value
from npgdsl.body.scenario import load_scenario
from npgdsl.errors import UserError
from npgdsl.resources import circuits_dir

IP = "body.leg_types.hind.muscles.IP.fmax"
SOFT = "body.leg_types.hind.joints.knee.soft.upper"
THIGH = "body.leg_types.hind.segments.thigh.mass"
HINDLEGS = (circuits_dir() / "scenarios" / "hindlegs.yaml").read_text()


def _scenario(tmp_path: Path, *set_files: str, name: str = "mine.yaml") -> Path:
    p = tmp_path / name
    p.write_text(HINDLEGS + "set_files: [" + ", ".join(set_files) + "]\n")
    return p


def _best(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_set_files_apply_over_the_parameters_and_under_set(tmp_path):
    _best(tmp_path / "tuning" / "a.yaml", """\
set:
  start_pitch: "-3 deg"
  "body.leg_types.hind.muscles.IP.fmax": "55 N"
  moss_gate: -2.5
  support_height: "0.24 m"
""")
    _best(tmp_path / "tuning" / "b.yaml", 'set:\n  support_height: "0.235 m"\n  moss_gate: -1.5\n')
    p = _scenario(tmp_path, "tuning/a.yaml", "tuning/b.yaml")
    sc = load_scenario(p)
    assert sc.params["start_pitch"] == pytest.approx(math.radians(-3))  # over the file's -2.27 deg
    assert sc.params["support_height"] == 0.235  # a later file wins
    assert body_value(sc.body, IP) == 55.0
    assert [Path(f).name for f in sc.set_files] == ["a.yaml", "b.yaml"]
    assert list(sc.circuit_sets) == ["moss_gate"]  # kept for the circuit
    # --set wins over the files
    sc2 = load_scenario(p, ["start_pitch=-1 deg", f"{IP}=60 N"])
    assert sc2.params["start_pitch"] == pytest.approx(math.radians(-1)) and body_value(sc2.body, IP) == 60.0
    from npgdsl.cli import _resolve_target

    t = _resolve_target(str(p))
    assert t.model.name == "HindLegs" and t.name == "mine"
    assert t.scenario.circuit_overrides(t.model) == {"moss_gate": -1.5}


@pytest.mark.parametrize("entry, code, where, words", [
    ('"body.leg_types.hind.muscles.IP.fmx": "55 N"', "B053", "best.yaml:2:3", ["unknown body parameter"]),
    ('"body.leg_types.hind.muscles.IP.fmax": "55 m"', "B052", "best.yaml:2:42", ["expected a force"]),
    ('start_pitch: "3 m"', "B052", "best.yaml:2:16", ["expected a dimensionless"]),
    ('"body.leg_types.fore.muscles.T.fmax": "300 N"', "B052", "best.yaml:2:", ["no effect"]),
])
def test_bad_entries_are_located_in_the_overrides_file(tmp_path, entry, code, where, words):
    _best(tmp_path / "best.yaml", f"set:\n  {entry}\n")
    with pytest.raises(UserError) as e:
        load_scenario(_scenario(tmp_path, "best.yaml"))
    assert e.value.code == code, e.value
    assert where in e.value.message, e.value.message
    for w in words:
        assert w in e.value.message, e.value.message
    if code == "B053":
        assert "did you mean" in (e.value.hint or "")


def test_missing_or_bad_overrides_files(tmp_path):
    with pytest.raises(UserError) as e:
        load_scenario(_scenario(tmp_path, "nope.yaml"))
    assert e.value.code == "B050" and "mine.yaml:" in e.value.message and "set_files.0" in e.value.message
    assert "relative to the scenario file" in e.value.hint
    _best(tmp_path / "list.yaml", "- 1\n- 2\n")
    with pytest.raises(UserError) as e:
        load_scenario(_scenario(tmp_path, "list.yaml"))
    assert e.value.code == "B050" and "list.yaml:1:1" in e.value.message and "`set:`" in e.value.message


def test_an_unknown_circuit_name_is_reported_when_the_circuit_is_known(tmp_path, capsys):
    _best(tmp_path / "best.yaml", 'set:\n  moss_gat: -2\n')
    p = _scenario(tmp_path, "best.yaml")
    load_scenario(p)  # no circuit yet: kept
    from npgdsl.cli import main

    assert main(["sim", str(p), "--list-params", "--json"]) == 1
    err = capsys.readouterr().err
    assert "error[B053]" in err and "best.yaml:2:3" in err and "moss_gat" in err
    assert "did you mean 'moss_gate'" in err
    _best(tmp_path / "best.yaml", 'set:\n  moss_gate: "2 s"\n')
    assert main(["sim", str(p), "--list-params", "--json"]) == 1
    err = capsys.readouterr().err
    assert "error[B052]" in err and "best.yaml:2:14" in err and "dimensionless" in err


TUNE = """\
tune: body-roundtrip
target: hindlegs
duration: 1 s
settle: 0.5 s
parameters:
  body.leg_types.hind.muscles.IP.fmax: {low: 30 N, high: 80 N}
  body.leg_types.hind.joints.knee.soft.upper: {low: 120 deg, high: 140 deg}
  body.leg_types.hind.segments.thigh.mass: {low: 0.1 kg, high: 0.2 kg, log: true}
  LH.hip: {low: -40 deg, high: -25 deg}
  moss_gate: {low: -3, high: -1}
objective: {expr: "abs(speed_mean - 0.6)"}
battery:
  - {name: nominal}
  - {name: strong_ip, scale: {body.leg_types.hind.muscles.IP.fmax: 1.1}}
  - {name: heavy, add: {body.leg_types.hind.segments.thigh.mass: 20 g}}
generations: 1
"""


def test_a_tuned_best_yaml_round_trips_through_a_scenario_and_set_file(tmp_path):
    from npgdsl.sweep.commands import set_file_args
    from npgdsl.sweep.spec import load_tune, write_set_file
    from npgdsl.lang.symbols import Overrides

    (tmp_path / "t.yaml").write_text(TUNE)
    plan = load_tune(tmp_path / "t.yaml")
    assert {plan.info.params[n].origin for n in plan.names} == {"body", "scenario", "circuit"}
    assert plan.info.params[IP].default == pytest.approx(48.878)
    # the battery perturbs body values relative to the candidate's
    runs = dict(plan.battery_runs({**plan.decode(plan.x0), IP: 50.0}))
    assert runs["strong_ip"][IP] == pytest.approx(55.0) and runs["nominal"][IP] == 50.0
    assert runs["heavy"][THIGH] == pytest.approx(plan.decode(plan.x0)[THIGH] + 0.02)
    best = plan.decode(np.array([0.37, 0.61, 0.29, 0.83, 0.11]))
    bf = write_set_file(tmp_path / "runs" / "best.yaml", best, plan.info, "a header")
    text = bf.read_text()
    assert '"55.0' not in text and " N\"" in text and " rad\"" in text and " kg\"" in text
    # (a) a scenario file that imports it
    sc = load_scenario(_scenario(tmp_path, "runs/best.yaml"))
    for n in (IP, SOFT, THIGH):
        assert body_value(sc.body, n) == best[n], n  # exactly: values are written with repr
    assert sc.params["LH.hip"] == best["LH.hip"]
    # (b) npgc sim --set-file (the --set strings)
    args = set_file_args([bf])
    sc2 = load_scenario("hindlegs", [a for a in args if not a.startswith("moss_gate=")])
    assert sc2.body == sc.body and sc2.params == sc.params
    ov = Overrides.parse(plan.info.model, [a for a in args if a.startswith("moss_gate=")])
    assert dict(ov) == sc.circuit_overrides(plan.info.model) == {"moss_gate": best["moss_gate"]}
    # (c) a tune or sweep file's set_files: the same SI values
    (tmp_path / "s.yaml").write_text("sweep: s\ntarget: hindlegs\nset_files: [runs/best.yaml]\n"
                                     "parameters: {start_speed: [0.5 m/s]}\n")
    from npgdsl.sweep.spec import load_sweep

    assert load_sweep(tmp_path / "s.yaml").fixed == best


def test_npgc_sim_scenario_file_runs_like_set_file(tmp_path):
    """The circuit symbols (and body values) of a scenario's set_files reach the run: the same
    trace as `npgc sim hindlegs --set-file best.yaml`, and not the default one."""
    from npgdsl.cli import main

    _best(tmp_path / "best.yaml", 'set:\n  "LH.npg.extensor.H.xp.init": 0.3\n'
                                  '  "body.leg_types.hind.muscles.AB.fmax": "200 N"\n  start_speed: "0.3 m/s"\n')
    p = _scenario(tmp_path, "best.yaml")

    def run(*args):
        out = tmp_path / f"r{len(list(tmp_path.glob('r*.npz')))}.npz"
        assert main(["sim", *args, "-t", "0.02", "--json", "--out", str(out)]) == 0
        return dict(np.load(out))

    a = run(str(p))
    b = run("hindlegs", "--set-file", str(tmp_path / "best.yaml"))
    c = run("hindlegs")
    assert a.keys() == b.keys()
    for k in a:
        if k != "__meta__":  # timings
            assert np.array_equal(a[k], b[k]), k
    assert not np.array_equal(a["LH.npg.extensor.H"], c["LH.npg.extensor.H"])
    assert not np.array_equal(a["trunk.vx"], c["trunk.vx"])


def test_sweep_of_a_scenario_file_uses_its_set_files(tmp_path):
    _best(tmp_path / "best.yaml", 'set:\n  moss_gate: -2.5\n  "body.leg_types.hind.muscles.IP.fmax": "55 N"\n')
    p = _scenario(tmp_path, "best.yaml")
    (tmp_path / "s.yaml").write_text(f"sweep: s\ntarget: {p.name}\nduration: 0.2 s\nsettle: 0.1 s\n"
                                     "parameters: {support_height: [0.24 m]}\nmetrics: [effort]\n")
    from npgdsl.sweep.spec import load_sweep
    from npgdsl.sweep.target import Runtime

    plan = load_sweep(tmp_path / "s.yaml")
    assert plan.info.params["moss_gate"].default == -2.5 and plan.info.params[IP].default == 55.0
    rt = Runtime(plan.info.spec(plan.settle))
    assert rt.base_circuit == {"moss_gate": -2.5}
    assert body_value(rt.scenario.body, IP) == 55.0
    r = rt.run(plan.task(plan.runs[0]))
    assert r["status"] == "ok", r["error"]
    assert json.dumps(r["metrics"])


def test_npgc_sim_set_file_errors_are_located(tmp_path, capsys):
    from npgdsl.cli import main

    for text, code, where, words in [
        ('set:\n  "body.leg_types.hind.muscles.IP.fmx": "55 N"\n', "B054", "bad.yaml:2:3", "did you mean"),
        ("set:\n  start_pitch: 3 m\n", "B054", "bad.yaml:2:16", "expected a dimensionless"),
        ("set:\n  moss_gat: 3\n", "E090", "bad.yaml:2:3", "did you mean 'moss_gate'"),
    ]:
        _best(tmp_path / "bad.yaml", text)
        assert main(["sim", "hindlegs", "-t", "0.01", "--set-file", str(tmp_path / "bad.yaml"),
                     "--out", str(tmp_path / "o")]) == 1
        err = capsys.readouterr().err
        assert f"error[{code}]" in err and where in err and words in err, err
