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
