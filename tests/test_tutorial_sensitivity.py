"""docs/tutorial.md section 8: examples/sweeps/hindlegs_lost_values.yaml, a one-at-a-time sweep of
the hind legs' three values that are not in the paper. The plan is the scenario's own run, then
each value alone; every run walks, and none moves the speed by more than 0.02 m/s (the tutorial's
claim)."""
from __future__ import annotations

import math
from pathlib import Path

from npgdsl.sweep.sweep import run_sweep

ROOT = Path(__file__).resolve().parents[1]
FILE = ROOT / "examples" / "sweeps" / "hindlegs_lost_values.yaml"


def test_the_lost_values_one_at_a_time(tmp_path):
    res = run_sweep(FILE, workers=2, out=tmp_path / "lost")
    df = res.frame
    assert len(df) == 7 and (df["status"] == "ok").all()
    names = ["moss_gate", "fb_tau", "ip_drive"]
    # the first row sets none of them; every other row sets exactly one
    set_per_row = [sum(not math.isnan(r[n]) for n in names) for _, r in df.iterrows()]
    assert set_per_row == [0, 1, 1, 1, 1, 1, 1]
    base = df.iloc[0]["speed_mean"]
    assert abs(base - 0.6) < 0.01
    assert not df["fell"].any()
    assert (abs(df["speed_mean"] - base) < 0.02).all(), df[["speed_mean", *names]]
    assert (abs(df["phase_left_right"] - 0.5) < 0.05).all()
