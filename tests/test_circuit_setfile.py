"""`set "FILE"` in a circuit: an overrides file (best.yaml of `npgc tune`) becomes the defaults
of the circuit's symbols; a bad entry is a diagnostic in the YAML file (E097)."""
from __future__ import annotations

import numpy as np
import pytest

from npgdsl.diagnostics import render
from npgdsl.frontend import check_files
from npgdsl.resources import data_dir
from npgdsl.lang.symbols import evaluate_symbols

FICTIVE = (data_dir("examples") / "fictive.circuit").read_text()
INIT = "    init npg.extensor.H.xp = 2      # start in the extensor phase\n"


def _circuit(tmp_path, yaml_text: str | None, line: str = '    set "best.yaml"\n'):
    assert INIT in FICTIVE
    p = tmp_path / "fict.circuit"
    p.write_text(FICTIVE.replace(INIT, INIT + line))
    if yaml_text is not None:
        (tmp_path / "best.yaml").write_text(yaml_text)
    return check_files([str(p)])


def test_set_file_values_become_defaults_and_dependents_follow(tmp_path):
    res = _circuit(tmp_path, 'set:\n  "npg.extensor.T1.tau": "0.2245 s"\n  h_to_t1: 2.169\n')
    assert res.ok, "\n".join(render(d) for d in res.diagnostics)
    m = res.models[0]
    v = evaluate_symbols(m)
    assert v["npg.extensor.T1.tau"] == 0.2245
    assert v["h_to_t1"] == 2.169 and v["npg.h_to_t1"] == 2.169  # defaults that refer to it follow
    sym = {s.name: s for s in m.symbols}
    assert "set by" in sym["h_to_t1"].doc and "best.yaml" in sym["h_to_t1"].doc
    assert any(s.path.endswith("best.yaml") for s in m.sources)  # provenance of the model
    # --set still wins over the file
    assert evaluate_symbols(m, {"h_to_t1": 1.7})["npg.h_to_t1"] == 1.7
    plain = evaluate_symbols(check_files([str(data_dir("examples") / "fictive.circuit")]).models[0])
    assert plain["npg.extensor.T1.tau"] != 0.2245 and plain["h_to_t1"] == 1.5


def _diags(res):
    return [(d.code, d.span.path.rsplit("/", 1)[-1], d.span.line, d.span.col) for d in res.diagnostics]


def test_bad_entries_are_diagnostics_in_the_yaml_file(tmp_path):
    res = _circuit(tmp_path, 'set:\n  "npg.extensor.T1.tua": "0.2 s"\n  h_to_t1: 2 s\n  start_pitch: -2 deg\n')
    assert not res.ok and not res.models
    assert _diags(res) == [("E097", "best.yaml", 2, 3), ("E097", "best.yaml", 3, 12), ("E097", "best.yaml", 4, 3)]
    d = res.diagnostics
    assert "did you mean 'npg.extensor.T1.tau'" in d[0].hint
    assert "dimensionless" in d[1].message and "--set" not in (d[1].hint or "")
    assert "scenario parameter" in d[2].message and "set_files" in d[2].hint
    text = render(d[0])
    assert "^" in text and "imported by this `set` (" in text and "fict.circuit:" in text


def test_missing_or_bad_files(tmp_path):
    res = _circuit(tmp_path, None, '    set "nope.yaml"\n')
    assert [(c, f) for c, f, *_ in _diags(res)] == [("E092", "fict.circuit")]
    assert "nope.yaml" in res.diagnostics[0].message
    res = _circuit(tmp_path, "- 1\n")
    assert [(c, f) for c, f, *_ in _diags(res)] == [("E097", "fict.circuit")]
    assert "`set:`" in res.diagnostics[0].message


def test_a_fictive_tune_best_yaml_is_imported_by_the_circuit(tmp_path, monkeypatch):
    from npgdsl.sweep.spec import load_tune
    from npgdsl.sweep.tune import _write_outputs

    plan = load_tune(data_dir("examples") / "sweeps" / "fictive_tune.yaml")
    best = plan.decode(np.full(len(plan.names), 0.3))
    history = [{"generation": 1, "candidate": 0, "params": best, "objective": 0.5, "runs": [0.5] * len(plan.battery)}]
    from npgdsl.sweep import tune as T

    monkeypatch.setattr(T, "plot_history", lambda *a, **k: None)  # no figure needed here
    bf, _ = _write_outputs(plan, history, tmp_path)
    text = bf.read_text()
    assert 'set "best.yaml"' in text  # the header says how a circuit imports it
    res = _circuit(tmp_path, None)
    assert res.ok, "\n".join(render(d) for d in res.diagnostics)
    v = evaluate_symbols(res.models[0])
    for n in plan.names:
        assert v[n] == best[n], n


SIGNS = """\
kind Inh(tau: time = 10 ms) {
    input inh: inhibitory
    state x: 1 = 0
    d(x)/dt = (-x + inh) / tau
    output x
}
kind Src() {
    output 1
}
circuit Signs {
    a = Src()
    b = Inh()
    a -> b W
    set "w.yaml"
}
"""


@pytest.mark.parametrize("literal,file_value,ok", [("1", "-2", True), ("-1", "2", False)])
def test_weight_signs_are_judged_after_the_set_file(tmp_path, literal, file_value, ok):
    """A circuit's `set` file is applied before the signs pass judges which input a weight feeds:
    a literal 1 made -2 feeds an inhibitory-only input; a literal -1 made 2 is E060 at check time."""
    p = tmp_path / "signs.circuit"
    p.write_text(SIGNS.replace("W", literal))
    (tmp_path / "w.yaml").write_text(f'set:\n  "a->b": {file_value}\n')
    res = check_files([str(p)])
    assert res.ok is ok, "\n".join(render(d) for d in res.diagnostics)
    if ok:
        m = res.models[0]
        assert evaluate_symbols(m)["a->b"] == -2.0
        assert m.synapses[0].channel_neg == "inh" and m.synapses[0].channel_pos is None
    else:
        assert [(d.code, d.span.line) for d in res.diagnostics] == [("E060", 13)]
        assert "positive weight (2)" in res.diagnostics[0].message


TWO_INH = SIGNS.replace("    input inh: inhibitory\n", "    input inh: inhibitory\n    input inh2: inhibitory\n").replace(
    "(-x + inh)", "(-x + inh + inh2)")


def _run_b(model, **sets):
    """b's output over 20 steps, from the generated kernel and from the interpreter."""
    from npgdsl.interp import Interpreter
    from npgdsl.run import simulate

    tr = simulate(model, 0.01, 0.5e-3, overrides=sets)
    it = Interpreter(model, evaluate_symbols(model, sets), 0.5e-3)
    it.init_outputs({})
    xs = []
    for _ in range(20):
        it.step({})
        xs.append(it.outputs()["b"])
    return np.asarray(tr["b"]), np.asarray(xs)


@pytest.mark.parametrize("literal", ["0", "-0", "-0.0"])
def test_a_zero_weight_on_an_inhibitory_input_switches_the_pathway_off(tmp_path, literal):
    """A weight of 0 (or -0, a param's `-w` at w = 0) adds nothing, so a target that takes only
    negative weights takes it on its negative channel (model.weight_sign): the circuit checks,
    and the kernel and the interpreter both run b as if the synapse were not there."""
    p = tmp_path / "signs.circuit"
    p.write_text(SIGNS.replace("W", literal).replace('    set "w.yaml"\n', ""))
    res = check_files([str(p)])
    assert res.ok, "\n".join(render(d) for d in res.diagnostics)
    m = res.models[0]
    assert m.synapses[0].channel_pos is None and m.synapses[0].channel_neg == "inh"
    kernel, interp = _run_b(m)
    assert np.all(kernel == 0.0) and np.all(interp == 0.0)


def test_a_zero_weight_set_at_run_time_switches_the_pathway_off(tmp_path):
    """A weight compiled on an inhibitory-only input (default -1) set to 0 at run time runs with
    the pathway off; set to +1 it is still E094."""
    from npgdsl.errors import UserError
    from npgdsl.run import simulate

    p = tmp_path / "signs.circuit"
    p.write_text(SIGNS.replace("W", "-1").replace('    set "w.yaml"\n', ""))
    m = check_files([str(p)]).models[0]
    on, _ = _run_b(m)
    kernel, interp = _run_b(m, **{"a->b": 0.0})
    assert on[-1] > 0.1 and np.all(kernel == 0.0) and np.all(interp == 0.0)
    with pytest.raises(UserError) as e:
        simulate(m, 0.01, 0.5e-3, overrides={"a->b": 1.0})
    assert e.value.code == "E094"


def test_a_zero_weight_on_two_inhibitory_inputs_asks_which(tmp_path):
    """With two inhibitory inputs and no excitatory one, a zero weight is as ambiguous as a
    negative one: E061, naming the inputs."""
    p = tmp_path / "signs.circuit"
    p.write_text(TWO_INH.replace("W", "0").replace('    set "w.yaml"\n', ""))
    res = check_files([str(p)])
    assert [(d.code, d.span.line) for d in res.diagnostics] == [("E061", 14)]
    assert "inh, inh2" in res.diagnostics[0].message