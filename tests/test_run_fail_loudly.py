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
