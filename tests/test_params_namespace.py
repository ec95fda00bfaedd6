"""The one parameter namespace (npgdsl.params.Namespace): circuit symbols, scenario
parameters, body values and the run's dt, each converted once with its unit; used by
`npgc sim`, `--list-params`, sweeps and tuning runs."""
from __future__ import annotations

import json

import pytest

from npgdsl.body.scenario import load_scenario
from npgdsl.cli import main
from npgdsl.errors import UserError
from npgdsl.frontend import check_files
from npgdsl.params import Namespace
from npgdsl.resources import circuits_dir, data_dir

IP = "body.leg_types.hind.muscles.IP.fmax"


@pytest.fixture(scope="module")
def hind():
    model = check_files([str(circuits_dir() / "hindlegs.circuit")]).models[0]
    return Namespace(model, load_scenario("hindlegs"))


def test_every_origin_in_one_table(hind):
    assert hind["moss_gate"].origin == "circuit"
    assert hind["support_height"].origin == "scenario"
    assert hind[IP].origin == "body" and hind[IP].unit == "N"
    assert "dt" in hind and hind["dt"].origin == "scenario"


def test_values_are_converted_once_with_their_units(hind):
    v = hind.assign(["moss_gate=-2.5", "support_height=24 cm", f"{IP}=60N"])
    assert v.circuit == {"moss_gate": -2.5}
    assert v.scenario == {"support_height": pytest.approx(0.24), IP: 60.0}
    assert v.texts["support_height"] == "24 cm"
    assert hind.convert("LH.npg.extensor.T1.tau", "150 ms") == pytest.approx(0.15)
    assert hind.split({"moss_gate": 1.0, IP: 50.0}).scenario == {IP: 50.0}


@pytest.mark.parametrize("item,code,words", [
    ("support_height=3 s", "B054", "expected a length"),
    ("moss_gat=1", "E090", "did you mean 'moss_gate'"),
    ("LH.npg.extensor.T1.tau=5", "E090", "it is now"),
    ("*.nothing_like_this=1", "E090", "matches no parameter"),
    ("body.leg_types.hind.muscles.IP.fmx=5N", "B054", "did you mean"),
])
def test_mistakes_name_the_parameter_and_suggest(hind, item, code, words):
    with pytest.raises(UserError) as e:
        hind.assign([item])
    assert e.value.code == code and words in (e.value.message + " " + (e.value.hint or ""))


def test_set_takes_globs_and_list_params_shows_values_after_set(capsys):
    fictive = str(data_dir("examples") / "fictive.circuit")
    assert main(["sim", fictive, "--set", "*.T1.tau=150ms", "--list-params", "--filter", "*.T1.tau", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {r["name"] for r in rows} == {"npg.extensor.T1.tau", "npg.flexor.T1.tau"}
    assert all(r["value"] == pytest.approx(0.15) and r["set"] for r in rows)
    assert main(["sim", fictive, "--list-params", "--filter", "*.T1.tau", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert not any(r["set"] for r in rows) and {r["value"] for r in rows} == {0.1, 0.05}


def test_a_glob_set_changes_the_run(tmp_path, capsys):
    fictive = str(data_dir("examples") / "fictive.circuit")
    assert main(["sim", fictive, "--set", "*.T1.tau=150ms", "-t", "0.2", "--out", str(tmp_path), "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["overrides"] == ["*.T1.tau=150ms"]
    import numpy as np

    with np.load(tmp_path / "fictive.npz") as z:
        meta = json.loads(str(z["__meta__"]))
    assert meta["overrides"]["npg.flexor.T1.tau"] == pytest.approx(0.15)
    assert meta["overrides"]["npg.extensor.T1.tau"] == pytest.approx(0.15)
