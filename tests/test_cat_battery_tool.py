"""tools/cat_battery.py's ensemble: the start-speed conditions of the basin measure (quadruped.md #33)."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import cat_battery as B  # noqa: E402


def test_ensemble_start_speeds_step_by_one_micrometre_per_second():
    names = B.ensemble(5, 0.6)
    assert names == ["v0+0um/s", "v0+1um/s", "v0-1um/s", "v0+2um/s", "v0-2um/s"]
    speeds = [float(B.BATTERY[n][0].split("=")[1][:-3]) for n in names]
    assert [round((v - 0.6) * 1e6, 6) for v in speeds] == [0.0, 1.0, -1.0, 2.0, -2.0]
    assert speeds[0] == 0.6  # the first is the scenario's own start, bit for bit
