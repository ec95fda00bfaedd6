"""tools/cat_search.py's gait score (--gait lateral): the touchdown phases in LH's cycle against
the lateral-sequence walk, on synthetic footfalls."""
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import cat_search as S  # noqa: E402


def _trace(offsets, duty=0.6, period=0.8, t_end=10.0, dt=0.001):
    t = np.arange(0.0, t_end, dt)
    tr = {"time": t}
    for leg, off in offsets.items():
        ph = ((t / period) - off) % 1.0
        tr[f"{leg}.contact"] = (ph < duty).astype(float)
    return tr


def test_a_lateral_sequence_walk_scores_zero_and_a_trot_does_not():
    walk = _trace({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75})
    trot = _trace({"LH": 0.0, "LF": 0.5, "RH": 0.5, "RF": 0.0})
    pace = _trace({"LH": 0.0, "LF": 0.0, "RH": 0.5, "RF": 0.5})
    assert S.gait_error(walk, 1.0, 10.0) < 0.01
    # a trot: LF and RF a quarter cycle off, RH right: (0.25 + 0 + 0.25) / 3
    assert abs(S.gait_error(trot, 1.0, 10.0) - 1 / 6) < 0.01
    assert abs(S.gait_error(pace, 1.0, 10.0) - 1 / 6) < 0.01


def test_too_short_a_walk_has_no_gait_error():
    walk = _trace({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, t_end=1.5)
    assert S.gait_error(walk, 1.0, 1.5) is None
    assert S.gait_error(walk, 1.0, 1.0) is None
