"""docs/tutorial.md section 9: examples/coupled_hindlegs.circuit, a user's inter-leg rule. It
checks, it runs on the hind legs' scenario through `--circuit`, the rule is what keeps the legs
alternating at a high drive, and a misspelt member is E012 at its place with the member meant."""
from __future__ import annotations

import json
from pathlib import Path

from npgdsl.cli import main

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "coupled_hindlegs.circuit"


def _sim(capsys, tmp_path, *sets, duration="6"):
    args = ["sim", "hindlegs", "--circuit", str(EXAMPLE), "-t", duration, "--json", "-o", str(tmp_path / "t.npz")]
    for s in sets:
        args += ["--set", s]
    code = main(args)
    cap = capsys.readouterr()
    assert code == 0, cap.err
    return json.loads(cap.out)


def test_the_rule_keeps_the_legs_alternating_at_a_high_drive(capsys, tmp_path):
    on = _sim(capsys, tmp_path, "hind_drive=4")
    assert on["status"] == "ok" and not on["fell"]
    assert on["speed_mean"] > 0.8
    assert abs(on["phase_left_right"] - 0.5) < 0.05
    off = _sim(capsys, tmp_path, "hind_drive=4", "veto=0")
    assert off["speed_mean"] < 0.3
    assert off["phase_left_right"] is None  # no complete step cycle: the legs move in phase
    lh, rh = off["npg"]["LH.npg"], off["npg"]["RH.npg"]
    assert lh["flexor_duration"] > 3 * lh["extensor_duration"] and rh["flexor_duration"] > 3 * rh["extensor_duration"]


def test_at_the_papers_drive_the_rule_never_acts(capsys, tmp_path):
    on, off = _sim(capsys, tmp_path), _sim(capsys, tmp_path, "veto=0")
    assert abs(on["speed_mean"] - off["speed_mean"]) < 0.01
    assert abs(on["phase_left_right"] - 0.5) < 0.05 and abs(off["phase_left_right"] - 0.5) < 0.05


def test_a_misspelt_member_is_located(capsys, tmp_path):
    bad = tmp_path / "coupled_hindlegs.circuit"
    text = EXAMPLE.read_text()
    assert text.count("sLH.unsupported -> RH") == 1
    bad.write_text(text.replace("sLH.unsupported -> RH", "sLH.unsuported -> RH"))
    code = main(["check", str(bad)])
    cap = capsys.readouterr()
    out = cap.out + cap.err
    assert code != 0
    line = text.splitlines().index(next(l for l in text.splitlines() if "sLH.unsupported -> RH" in l)) + 1
    assert f"coupled_hindlegs.circuit:{line}:5: error[E012]" in out
    assert "did you mean 'unsupported'?" in out
    assert "Traceback" not in out
