"""The NPG does what section 3.3 of the paper says, on scripted and on no inputs."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from npgdsl.frontend import check_files
from npgdsl.run import compile_model, simulate

ROOT = Path(__file__).resolve().parents[1]
CSV = ROOT / "tests/golden/inputs/hindleg_scripted.csv"


@pytest.fixture(scope="module")
def hind():
    return compile_model(check_files([str(ROOT / "circuits/hindlegs.circuit")]).models[0])


@pytest.fixture(scope="module")
def fictive():
    return compile_model(check_files([str(ROOT / "examples/fictive.circuit")]).models[0])


def onsets(t, u, thr=0.5):
    return t[1:][(u[1:] > thr) & (u[:-1] <= thr)]


def test_scripted_transitions_follow_pep_loading_and_aep(hind):
    tr = simulate(hind, 3.5, 0.0005, inputs=CSV)
    t, he, hf = tr.time, tr["LH.npg.extensor.H"], tr["LH.npg.flexor.H"]
    # extensor phase throughout 0.1-1.5 s, although PEP proximity rises at 1.0 s (the leg is loaded)
    sel = (t > 0.1) & (t < 1.5)
    assert he[sel].min() > 0.5 and hf[sel].max() < 0.05
    # extensor -> flexor only once unloaded (1.5 s) ...
    (t_f,) = onsets(t, hf)[:1]
    assert 1.5 < t_f < 1.6
    # ... flexor -> extensor at AEP proximity (2.5 s), not before
    t_e = onsets(t, he)
    assert len(t_e) == 1 and 2.5 < t_e[0] < 2.6
    sel = (t > t_f + 0.05) & (t < 2.5)
    assert hf[sel].min() > 0.5 and he[sel].max() < 0.05
    # the synergies follow: liftoff opens at flexor onset and closes 50 ms later
    lo = tr["LH.liftoff.window"]
    t_lo = onsets(t, lo)
    assert len(t_lo) == 1 and abs(t_lo[0] - t_f) < 0.01
    off = t[1:][(lo[1:] < 0.5) & (lo[:-1] >= 0.5)]
    assert abs((off[0] - t_f) - 0.050) < 0.002


def test_loaded_leg_never_leaves_the_extensor_phase(hind, tmp_path):
    lines = CSV.read_text().splitlines()
    csv = tmp_path / "loaded.csv"
    csv.write_text("\n".join(l if l.startswith(("#", "time")) else ",".join(
        [*l.split(",")[:2], "10", l.split(",")[3]]) for l in lines) + "\n")
    tr = simulate(hind, 3.5, 0.0005, inputs=csv)
    assert tr["LH.npg.flexor.H"].max() < 0.05 and tr["LH.npg.extensor.H"][-1] > 0.5


def _period(tr):
    on = onsets(tr.time, tr["npg.extensor.H"])
    on = on[on > 1.0]
    return float(np.mean(np.diff(on))), len(on)


def test_fictive_npg_alternates_and_its_period_follows_t1_tau(fictive):
    tr = simulate(fictive, 4.0, 0.0005)
    he, hf = tr["npg.extensor.H"], tr["npg.flexor.H"]
    both = (he > 0.5) & (hf > 0.5)
    assert both.mean() < 0.02, "only one module is active at a time, but for the switch"
    p0, n = _period(tr)
    assert n >= 5 and 0.2 < p0 < 1.0
    slow = simulate(fictive, 4.0, 0.0005, overrides={"npg.extensor.T1.tau": 0.15})
    fast = simulate(fictive, 4.0, 0.0005, overrides={"npg.extensor.T1.tau": 0.07})
    assert _period(fast)[0] < p0 < _period(slow)[0]


def test_fictive_npg_is_silent_when_h_to_t1_is_as_in_table_2(fictive):
    tr = simulate(fictive, 3.0, 0.0005, overrides={"h_to_t1": 1.0})
    assert len(onsets(tr.time, tr["npg.flexor.H"])) == 0  # no rhythm without PEP feedback
