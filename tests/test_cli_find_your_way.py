"""Finding one's way (issue 13): `npgc check --signals` lists a circuit's signals with their
units; `--circuit NAME` picks one circuit of a file that holds several (check and sim)."""
from __future__ import annotations

import json

from npgdsl.cli import main
from npgdsl.resources import circuits_dir

TWO = 'import "std/neurons.circuit"\ncircuit A { t = Tonic(1) }\ncircuit B { t = Tonic(2)  u = Tonic(3) }\n'


def test_check_lists_the_signals_with_units(capsys):
    assert main(["check", str(circuits_dir() / "hindlegs.circuit"), "--signals"]) == 0
    out = capsys.readouterr().out
    lines = [ln.split() for ln in out.splitlines() if ln.startswith("  ")]
    assert len(lines) == 16
    by_name = {ln[0]: ln[1] for ln in lines}
    assert by_name["LH.Sol.force"] == "N" and by_name["LH.foot.contact"] == "1"


def test_circuit_picks_one_of_several(tmp_path, capsys):
    p = tmp_path / "two.circuit"
    p.write_text(TWO)
    assert main(["check", str(p), "--circuit", "B"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("B: ok (2 neurons") and "A:" not in out
    assert main(["check", str(p), "--circuit", "C"]) == 1
    assert "no circuit named 'C'" in capsys.readouterr().err
    assert main(["sim", str(p), "-t", "0.01", "--out", str(tmp_path / "o")]) == 1
    assert "pick one with --circuit NAME" in capsys.readouterr().err
    assert main(["sim", str(p), "--circuit", "B", "-t", "0.01", "--out", str(tmp_path / "o"), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["circuit"] == "B"


def test_a_csv_shorter_than_the_run_is_a_warning(tmp_path, capsys):
    p = tmp_path / "two.circuit"
    p.write_text('import "std/neurons.circuit"\nmodule L {\n    muscles M\n    s = Relay(contact(f))\n'
                 '    feet f\n}\ncircuit C { l = L() }\n')
    csv = tmp_path / "in.csv"
    csv.write_text("time,l.f.contact\n0,0\n0.05,1\n")
    assert main(["sim", str(p), "--inputs", str(csv), "-t", "0.2", "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert "warning: --inputs" in err and "ends at t = 0.05 s, before the run's 0.2 s" in err


def test_analyze_measures_any_named_signals(tmp_path, capsys):
    """A synthetic trace: two square waves of period 0.8 s, duty 0.25 and 0.5, the second a
    quarter cycle later; and a constant."""
    import numpy as np

    from npgdsl.io.trace import Trace, write_npz

    t = np.arange(0, 10, 0.001)
    a = ((t % 0.8) < 0.2).astype(float)
    b = (((t - 0.2) % 0.8) < 0.4).astype(float)
    write_npz(tmp_path / "sq.npz", Trace(time=t, outputs={"x.a": a, "x.b": b, "c": np.ones_like(t)}, meta={}))
    assert main(["analyze", str(tmp_path / "sq.npz"), "--signals", "x.*", "--signals", "c", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert list(rows) == ["x.a", "x.b", "c"]
    assert abs(rows["x.a"]["period"] - 0.8) < 2e-3 and abs(rows["x.a"]["duty"] - 0.25) < 5e-3
    assert abs(rows["x.b"]["duty"] - 0.5) < 5e-3 and abs(rows["x.b"]["phase"] - 0.25) < 5e-3
    assert rows["c"]["cycles"] == 0 and rows["c"]["period"] is None
    assert main(["analyze", str(tmp_path / "sq.npz"), "--signals", "y.*"]) == 1
    assert "no signal matches 'y.*'" in capsys.readouterr().err
