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


def _walking(duty):
    tr = _trace({"LH": 0.0, "LF": 0.25, "RH": 0.5, "RF": 0.75}, duty=duty)
    t = tr["time"]
    tr["trunk.x"] = 0.6 * t
    for k in ("trunk.z", "hip.z", "shoulder.z"):
        tr[k] = np.full_like(t, 0.22)
    for k in ("trunk.roll", "trunk.pitch", "trunk.yaw"):
        tr[k] = np.zeros_like(t)
    return type("Out", (), {"trace": tr})()


def test_the_duty_term_charges_each_leg_below_the_floor_and_nothing_above():
    """--duty: duty_weight per unit of duty factor short, summed over the four legs; only on a run
    without a push that walks to its end."""
    base, _ = S.score(_walking(0.55), 10.0)
    short, info = S.score(_walking(0.55), 10.0, duty=0.6)
    assert all(abs(v - 0.55) < 0.01 for v in info["duty"].values())
    assert abs((short - base) - 4 * 50.0 * 0.05) < 0.5  # four legs 0.05 short: 10 points
    above, info = S.score(_walking(0.65), 10.0, duty=0.6)
    assert above == S.score(_walking(0.65), 10.0)[0] and "duty" in info
    heavier, _ = S.score(_walking(0.55), 10.0, duty=0.6, duty_weight=100.0)
    assert abs((heavier - base) - 4 * 100.0 * 0.05) < 1.0
    # a push run is scored by its recovery, not its duty
    pushed, info = S.score(_walking(0.55), 10.0, push_at=5.0, duty=0.6)
    assert "duty" not in info and pushed == S.score(_walking(0.55), 10.0, push_at=5.0)[0]


def test_a_value_the_start_file_lacks_begins_where_the_scenario_leaves_it():
    """--start with a file that does not set a value: the search begins at the scenario's value
    (the circuit's default under its set files), not mid-range; a drive started at 0.85 instead
    of 1.0 made every candidate of a search fall within 6 s."""
    cur = {"hind_drive": 1.0, "trunk_com": 0.022, "roll_kp": 10.9}
    names = ["hind_drive", "trunk_com", "roll_kp", "coord_release"]
    x = S.start_point(names, cur, start={"roll_kp": 30.0})
    lo, hi = S.SPACE["hind_drive"][:2]
    assert abs(x[0] - (1.0 - lo) / (hi - lo)) < 1e-12
    lo, hi = S.SPACE["trunk_com"][:2]  # written in cm, current in SI
    assert abs(x[1] - (2.2 - lo) / (hi - lo)) < 1e-12
    assert abs(x[2] - 0.5) < 1e-12  # roll_kp 30 of 0-60, from the start file
    assert x[3] == 0.5  # not in the circuit: mid-range
    # --fresh: its value, or the range's low end
    x = S.start_point(names, cur, fresh={"hind_drive": 0.5})
    assert abs(x[0] - (0.5 - S.SPACE["hind_drive"][0]) / (S.SPACE["hind_drive"][1] - S.SPACE["hind_drive"][0])) < 1e-12
    assert x[1] == 0.0 and x[2] == 0.0
