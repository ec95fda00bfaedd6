"""Circuits are checked against the body: unknown body names are errors at the circuit's line."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NPGC = [sys.executable, "-m", "npgdsl.cli"]


def _leg_with_extra_muscle(tmp_path: Path) -> Path:
    text = (ROOT / "circuits/hindlegs.circuit").read_text()
    text = text.replace("muscles IP, AB, PB, VL, Gas, Sol, TA", "muscles IP, AB, PB, VL, Gas, Sol, TA, SA")
    text = text.replace("mn[IP, AB, PB, VL, Gas, Sol, TA]", "mn[IP, AB, PB, VL, Gas, Sol, TA, SA]")
    text = text.replace('import "std/', f'import "{ROOT}/circuits/std/')
    p = tmp_path / "sa.circuit"
    p.write_text(text)
    return p


def test_check_against_a_body_points_at_the_muscle(tmp_path):
    p = _leg_with_extra_muscle(tmp_path)
    plain = subprocess.run(NPGC + ["check", str(p)], capture_output=True, text=True, cwd=tmp_path)
    assert plain.returncode == 0, plain.stderr  # a valid circuit on its own
    r = subprocess.run(NPGC + ["check", "--body", "hindlegs", str(p)], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 1
    line = next(i for i, l in enumerate(p.read_text().splitlines(), 1) if l.strip().startswith("muscles"))
    col = p.read_text().splitlines()[line - 1].index("SA") + 1
    assert f"sa.circuit:{line}:{col}: error[E080]: muscle 'SA' is not a muscle of body leg 'LH'" in r.stderr
    assert "Traceback" not in r.stderr


def test_sim_with_another_circuit_is_checked_before_it_runs(tmp_path):
    p = _leg_with_extra_muscle(tmp_path)
    r = subprocess.run(NPGC + ["sim", "hindlegs", "--circuit", str(p), "--duration", "0.05", "--out",
                               str(tmp_path / "t.npz")], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 1 and "error[E080]" in r.stderr
    assert not (tmp_path / "t.npz").exists()  # nothing written for a circuit that does not bind


def test_unknown_body_is_a_clear_error(tmp_path):
    r = subprocess.run(NPGC + ["check", "--body", "hindleg", str(ROOT / "circuits/hindlegs.circuit")],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 1 and "error[E092]" in r.stderr and "did you mean 'hindlegs'" in r.stderr
