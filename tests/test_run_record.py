"""What a run records (issue 13): outputs and states by glob, the interval of a run without a
body, the --inputs signals themselves; the same numbers as the full run."""
from __future__ import annotations

import numpy as np
import pytest

from npgdsl.errors import UserError
from npgdsl.frontend import check_files
from npgdsl.interp import Interpreter
from npgdsl.lang.symbols import evaluate_symbols
from npgdsl.resources import data_dir
from npgdsl.run import compile_model, simulate


@pytest.fixture(scope="module")
def fictive():
    m = check_files([str(data_dir("examples") / "fictive.circuit")]).models[0]
    return m, compile_model(m)


def test_states_and_outputs_by_glob_are_the_full_run_s(fictive):
    m, comp = fictive
    full = simulate(comp, 0.5, 0.5e-3)
    part = simulate(comp, 0.5, 0.5e-3, record=["*.extensor.T1*", "npg.flexor.H"], record_every=4)
    assert set(part.outputs) == {"npg.extensor.T1", "npg.extensor.T1.xp", "npg.extensor.T1.xm", "npg.flexor.H"}
    assert np.array_equal(part.time, full.time[::4])
    for k in ("npg.extensor.T1", "npg.flexor.H"):
        assert np.array_equal(part.outputs[k], full.outputs[k][::4]), k
    # the states against the interpreter (the kernel's oracle), at the end of the run
    it = Interpreter(m, evaluate_symbols(m), 0.5e-3)
    it.init_outputs({})
    for _ in range(1000):
        it.step({})
    xp = it.by_path["npg.extensor.T1"].states["xp"]
    assert part.outputs["npg.extensor.T1.xp"][-1] == pytest.approx(xp, rel=1e-9, abs=1e-12)


def test_unknown_patterns_are_refused(fictive):
    _, comp = fictive
    with pytest.raises(UserError) as e:
        simulate(comp, 0.1, 0.5e-3, record=["npg.extensor.Q.nope"])
    assert e.value.code == "E090"


def test_the_inputs_are_recorded_with_the_outputs(tmp_path, capsys):
    from npgdsl.cli import main

    p = tmp_path / "c.circuit"
    p.write_text('import "std/neurons.circuit"\nmodule L {\n    muscles M\n    s = Relay(contact(f))\n'
                 '    feet f\n}\ncircuit C { l = L() }\n')
    csv = tmp_path / "in.csv"
    csv.write_text("time,l.f.contact\n0,0\n0.1,1\n0.2,1\n")
    assert main(["sim", str(p), "--inputs", str(csv), "-t", "0.2", "--record-inputs", "--record-dt", "0.01",
                 "--out", str(tmp_path / "o")]) == 0
    capsys.readouterr()
    with np.load(tmp_path / "o" / "c.npz") as z:
        t, c = z["time"], z["l.f.contact"]
    assert len(t) == 21 and np.allclose(c, np.interp(t, [0, 0.1, 0.2], [0, 1, 1]))
    assert main(["sim", str(p), "-t", "0.2", "--record-dt", "0.0007", "--out", str(tmp_path / "o")]) == 1
    assert "not a positive multiple" in capsys.readouterr().err


def test_a_record_statement_chooses_what_runs_record(tmp_path, capsys):
    from npgdsl.cli import main

    text = (data_dir("examples") / "fictive.circuit").read_text()
    init = "    init npg.extensor.H.xp = 2"
    assert init in text
    p = tmp_path / "rec.circuit"
    p.write_text(text.replace(init, '    record "npg.extensor.H", "*.T1.xp"\n' + init))
    m = check_files([str(p)]).models[0]
    assert m.record == ("npg.extensor.H", "*.T1.xp")
    tr = simulate(compile_model(m), 0.2, 0.5e-3)
    assert set(tr.outputs) == {"npg.extensor.H", "npg.extensor.T1.xp", "npg.flexor.T1.xp"}
    # --record overrides the statement
    assert main(["sim", str(p), "-t", "0.1", "--record", "npg.flexor.H", "--out", str(tmp_path / "o")]) == 0
    capsys.readouterr()
    with np.load(tmp_path / "o" / "rec.npz") as z:
        assert {k for k in z.files if k not in ("time", "__meta__")} == {"npg.flexor.H"}
    # a pattern that matches nothing, and `record` in a module, are E055 at their place
    p.write_text(text.replace(init, '    record "*.T1.xq"\n' + init))
    res = check_files([str(p)])
    assert [d.code for d in res.diagnostics] == ["E055"] and res.diagnostics[0].span.col == 12
    q = tmp_path / "mod.circuit"
    q.write_text('import "std/neurons.circuit"\nmodule M {\n    t = Tonic(1)\n    record "t"\n}\ncircuit C { m = M() }\n')
    assert [d.code for d in check_files([str(q)]).diagnostics] == ["E055"]


def test_record_every_and_inputs_in_the_circuit(tmp_path, capsys):
    from npgdsl.cli import main

    p = tmp_path / "c.circuit"
    p.write_text('import "std/neurons.circuit"\nmodule L {\n    muscles M\n    s = Relay(contact(f))\n'
                 '    feet f\n}\ncircuit C {\n    l = L()\n    record "l.s", every 10 ms, inputs\n}\n')
    m = check_files([str(p)]).models[0]
    assert (m.record, m.record_dt, m.record_inputs) == (("l.s",), 0.01, True)
    csv = tmp_path / "in.csv"
    csv.write_text("time,l.f.contact\n0,0\n0.1,1\n0.2,1\n")
    assert main(["sim", str(p), "--inputs", str(csv), "-t", "0.2", "--out", str(tmp_path / "o")]) == 0
    capsys.readouterr()
    with np.load(tmp_path / "o" / "c.npz") as z:
        assert len(z["time"]) == 21 and {k for k in z.files if k not in ("time", "__meta__")} == {"l.s", "l.f.contact"}
    p.write_text(p.read_text().replace("every 10 ms", "every 10 N"))
    assert [d.code for d in check_files([str(p)]).diagnostics] == ["E040"]
