"""Gait analysis on synthetic traces whose answers are known by construction."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from npgdsl.analysis import GaitSummary, analyze, debounce

DT = 0.001


def contact_wave(t, touchdowns, stance, chatter=0, loss=0.003):
    """1 from each touchdown for ``stance`` s, with ``chatter`` brief losses per stance."""
    c = np.zeros_like(t)
    for td, st in zip(touchdowns, stance):
        c[(t >= td) & (t < td + st)] = 1.0
        for k in range(chatter):
            a = td + st * (k + 1) / (chatter + 1)
            c[(t >= a) & (t < a + loss)] = 0.0
    return c


def make_trace(period=1.0, duty=0.65, offset=0.5, speed=0.6, duration=14.0, chatter=0,
               periods=None, fall_at=None, legs=("LH", "RH")):
    t = np.arange(0.0, duration, DT)
    if periods is None:
        periods = [period] * int(duration / period + 2)
    td = np.concatenate(([0.1], 0.1 + np.cumsum(periods)))
    st = [duty * p for p in periods] + [duty * periods[-1]]
    tr = {"time": t}
    tr["trunk.x"] = speed * t + 0.01 * np.sin(2 * np.pi * t / period)
    tr["trunk.vx"] = np.gradient(tr["trunk.x"], t)
    z = 0.25 + 0.004 * np.sin(2 * np.pi * t / period)
    if fall_at is not None:
        z = np.where(t > fall_at, 0.25 - 0.2 * np.minimum(1.0, (t - fall_at) / 0.3), z)
    tr["trunk.z"] = z
    tr["trunk.pitch"] = 0.02 * np.sin(2 * np.pi * t / period)
    for i, leg in enumerate(legs):
        shift = offset * period * (i % 2)
        tr[f"{leg}.contact"] = contact_wave(t, td + shift, st, chatter)
        tr[f"{leg}.grf"] = 15.0 * tr[f"{leg}.contact"]
    tr["LH.hip.angle"] = 1.8 + 0.4 * np.sin(2 * np.pi * t / period)
    tr["LH.knee.angle"] = 2.1 + 0.3 * np.cos(2 * np.pi * t / period)
    return tr


def test_regular_alternating_gait():
    s = analyze(make_trace(), settle=2.0)
    assert s.has_body
    assert s.fell is False
    assert s.speed_mean == pytest.approx(0.6, abs=0.003)
    for leg in ("LH", "RH"):
        g = s.legs[leg]
        assert g.cycles >= 10
        assert g.cycle_period == pytest.approx(1.0, abs=2 * DT)
        assert g.cycle_period_cv == pytest.approx(0.0, abs=1e-3)
        assert g.duty_factor == pytest.approx(0.65, abs=0.003)
        assert g.stance_duration == pytest.approx(0.65, abs=2 * DT)
        assert g.swing_duration == pytest.approx(0.35, abs=2 * DT)
        assert g.contact_losses == 0
    assert s.phase_left_right == pytest.approx(0.5, abs=0.005)
    assert s.phase_pairs["LH-RH"] == pytest.approx(0.5, abs=0.005)
    assert s.joints["LH.hip"].range == pytest.approx(0.8, abs=1e-3)
    assert s.joints["LH.knee"].range == pytest.approx(0.6, abs=1e-3)
    assert s.joints["LH.hip"].min == pytest.approx(1.4, abs=1e-3)


@pytest.mark.parametrize("period,duty,offset", [(0.8, 0.6, 0.5), (1.1, 0.7, 0.3), (0.9, 0.5, 0.0)])
def test_other_gaits(period, duty, offset):
    s = analyze(make_trace(period=period, duty=duty, offset=offset), settle=2.0)
    g = s.legs["RH"]
    assert g.cycle_period == pytest.approx(period, abs=2 * DT)
    assert g.duty_factor == pytest.approx(duty, abs=0.005)
    assert g.swing_duration == pytest.approx(period * (1 - duty), abs=2 * DT)
    ph = s.phase_left_right
    assert min(abs(ph - offset), 1 - abs(ph - offset)) < 0.01


def test_contact_chatter_is_debounced():
    clean = analyze(make_trace(), settle=2.0)
    noisy = analyze(make_trace(chatter=6), settle=2.0)
    for leg in ("LH", "RH"):
        assert noisy.legs[leg].cycle_period == pytest.approx(clean.legs[leg].cycle_period, abs=1e-9)
        assert noisy.legs[leg].duty_factor == pytest.approx(clean.legs[leg].duty_factor, abs=1e-9)
        assert noisy.legs[leg].cycles == clean.legs[leg].cycles
        assert noisy.legs[leg].contact_losses >= 6 * 10
    # without the debouncing, each loss looks like a step: the answer is wrong
    raw = analyze(make_trace(chatter=6), settle=2.0, min_gap=0.0, min_contact=0.0)
    assert raw.legs["LH"].cycle_period < 0.5


def test_contact_without_force_is_the_grazing_share():
    """legs.<leg>.contact_without_force: the samples with the contact flag set and no vertical force
    (below 1 uN: DART's +-1e-15 N of a grazing contact counts as none), over the window; the duty
    factor itself stays contact-based; None without a grf trace."""
    tr = make_trace()
    t = tr["time"]
    # the last 50 ms of every stance (0.65 s of each 1 s cycle) carries no load: 0.05 of the samples
    phase = (t - 0.1) % 1.0
    graze = (tr["LH.contact"] > 0.5) & (phase >= 0.60) & (phase < 0.65)
    tr["LH.grf"] = np.where(graze, 1e-15 * np.cos(t), tr["LH.grf"])
    s = analyze(tr, settle=2.0)
    assert s.legs["LH"].contact_without_force == pytest.approx(0.05, abs=0.002)
    assert s.legs["RH"].contact_without_force == 0.0
    assert s.legs["LH"].duty_factor == pytest.approx(0.65, abs=0.003)  # unchanged: contact-based
    del tr["RH.grf"]
    assert analyze(tr, settle=2.0).legs["RH"].contact_without_force is None
    rows = dict(analyze(tr, settle=2.0).table())
    assert "contact without force 5.0% of the samples" in rows["LH"]
    assert "contact without force" not in rows["RH"]


def test_load_fraction_is_the_stance_by_load():
    """legs.<leg>.load_fraction: the window's samples with the paw above LOAD_FORCE (0.5 N), the duty
    factor by load: grazing (no force) and a light touch (0.3 N) count as unloaded, 0.6 N as loaded;
    None without a grf trace; the leg's line prints it."""
    from npgdsl.analysis.summary import LOAD_FORCE

    assert LOAD_FORCE == 0.5
    tr = make_trace()
    t = tr["time"]
    phase = (t - 0.1) % 1.0
    on = tr["LH.contact"] > 0.5
    tr["LH.grf"] = np.where(on & (phase >= 0.60) & (phase < 0.65), 1e-15, tr["LH.grf"])   # grazing
    tr["LH.grf"] = np.where(on & (phase >= 0.55) & (phase < 0.60), 0.3, tr["LH.grf"])     # a light touch
    tr["RH.grf"] = np.where(tr["RH.contact"] > 0.5, 0.6, 0.0)                               # light but loaded
    s = analyze(tr, settle=2.0)
    assert s.legs["LH"].load_fraction == pytest.approx(0.55, abs=0.002)
    assert s.legs["RH"].load_fraction == pytest.approx(0.65, abs=0.002)
    assert s.legs["LH"].duty_factor == pytest.approx(0.65, abs=0.003)  # the duty factor stays contact-based
    assert "loaded 55.0%" in dict(s.table())["LH"]
    # a sweep metric, per leg and as the mean over the legs
    from npgdsl.sweep.summary import body_metrics, metric_names

    m = body_metrics(s, tr, 2.0, False)
    assert m["legs.LH.load_fraction"] == s.legs["LH"].load_fraction
    assert m["load_fraction"] == pytest.approx(np.mean([s.legs[l].load_fraction for l in s.legs]))
    assert {"load_fraction", "legs.LH.load_fraction"} <= set(metric_names("body", legs=("LH", "RH")))
    del tr["RH.grf"]
    s = analyze(tr, settle=2.0)
    assert s.legs["RH"].load_fraction is None and "loaded" not in dict(s.table())["RH"]


def test_period_cv_matches_construction():
    rng = np.random.default_rng(3)
    periods = list(1.0 + 0.05 * rng.standard_normal(20))
    s = analyze(make_trace(periods=periods, duration=16.0), settle=2.0)
    td = np.concatenate(([0.1], 0.1 + np.cumsum(periods)))
    # the cycles that start at or after 2 s and end before the trace does
    T = np.array([b - a for a, b in zip(td, td[1:]) if a >= 2.0 and b <= 16.0 - DT])
    g = s.legs["LH"]
    assert g.cycles == T.size
    assert g.cycle_period == pytest.approx(T.mean(), abs=2 * DT)
    assert g.cycle_period_cv == pytest.approx(T.std(ddof=1) / T.mean(), rel=0.05)


def test_fall_detected_with_time():
    s = analyze(make_trace(fall_at=7.0), settle=2.0)
    assert s.fell is True
    assert 7.0 < s.fall_time < 7.3
    assert s.trunk_height_settled == pytest.approx(0.25, abs=0.005)
    assert analyze(make_trace(), settle=2.0).fell is False


def test_non_finite_height_is_a_fall():
    tr = make_trace()
    tr["trunk.z"] = tr["trunk.z"].copy()
    tr["trunk.z"][9000:] = np.nan
    assert analyze(tr).fell is True


def test_settle_window_excludes_startup():
    tr = make_trace()
    # a wild start-up: constant contact and no forward motion in the first 2 s
    early = tr["time"] < 2.0
    tr["LH.contact"] = np.where(early, 1.0, tr["LH.contact"])
    tr["trunk.x"] = np.where(early, 0.6 * 2.0, tr["trunk.x"])
    s = analyze(tr, settle=2.0)
    assert s.legs["LH"].cycle_period == pytest.approx(1.0, abs=2 * DT)
    assert s.t_start == pytest.approx(2.0, abs=DT)
    # with no settling the start-up changes the speed
    assert analyze(tr, settle=0.0).speed_mean < 0.55


def test_forelegs_pair_and_four_legs():
    s = analyze(make_trace(legs=("LF", "RF")))
    assert set(s.legs) == {"LF", "RF"}
    assert s.phase_pairs == {"LF-RF": pytest.approx(0.5, abs=0.005)}
    assert s.phase_left_right == pytest.approx(0.5, abs=0.005)
    t = make_trace(legs=("LH", "RH", "LF", "RF"), offset=0.25)
    s4 = analyze(t)
    assert set(s4.phase_pairs) == {"LH-RH", "LF-RF"}
    assert s4.phase_left_right == pytest.approx(0.25, abs=0.005)


def test_metadata_from_argument_and_keys():
    tr = make_trace(duration=5.0)
    tr["meta.steps"] = np.array(10000)
    tr["meta.realtime_factor"] = np.array([23.5])
    s = analyze(tr)
    assert s.steps == 10000 and s.realtime_factor == pytest.approx(23.5)
    s = analyze(tr, meta={"steps": 42})
    assert s.steps == 42
    tr2 = make_trace(duration=5.0)
    tr2["__meta__"] = np.array(json.dumps({"steps": 7, "realtime_factor": 3.0}))
    s = analyze(tr2)
    assert (s.steps, s.realtime_factor) == (7, 3.0)


def test_too_short_and_bodyless():
    t = np.arange(0, 1.0, DT)
    s = analyze({"time": t, "x.y": np.zeros_like(t)}, settle=2.0)
    assert s.legs == {} and s.speed_mean is None and s.fell is None
    assert any("before" in n for n in s.notes)
    with pytest.raises(ValueError):
        analyze({"x": t})


def square(t, period, duty, start=0.0):
    return (((t - start) % period) < duty * period).astype(float)


def test_npg_rhythm_of_a_fictive_trace():
    t = np.arange(0, 6.0, DT)
    ext = square(t, 0.4, 0.6, start=0.05)
    flx = 1.0 - ext
    tr = {"time": t, "npg.extensor.H": ext, "npg.flexor.H": flx, "npg.extensor.T1": 0.5 * ext}
    s = analyze(tr, settle=1.0)
    assert not s.has_body
    r = s.npg["npg"]
    assert r.period == pytest.approx(0.4, abs=2 * DT)
    assert r.extensor_duration == pytest.approx(0.24, abs=2 * DT)
    assert r.flexor_duration == pytest.approx(0.16, abs=2 * DT)
    assert r.period_cv == pytest.approx(0.0, abs=0.01)
    # a silent NPG has no cycles
    s0 = analyze({"time": t, "A.extensor.H": 0 * t, "A.flexor.H": 0 * t}, settle=1.0)
    assert s0.npg["A"].cycles == 0 and s0.npg["A"].period is None


def test_debounce_primitive():
    t = np.arange(0, 1.0, 0.01)
    on = np.zeros_like(t, dtype=bool)
    on[10:40] = True
    on[25] = False          # a 10 ms gap: filled
    on[60:62] = True        # a 20 ms blip: dropped
    on[80:] = True
    iv, filled = debounce(t, on, min_gap=0.05, min_on=0.03)
    assert filled == 1
    assert iv == [(pytest.approx(0.10), pytest.approx(0.40)), (pytest.approx(0.80), pytest.approx(0.99))]


def test_summary_is_json_round_trip_with_stable_names():
    s = analyze(make_trace())
    d = json.loads(s.model_dump_json())
    for key in ("speed_mean", "fell", "phase_left_right", "realtime_factor", "steps", "legs", "joints"):
        assert key in d
    for key in ("cycle_period", "cycle_period_cv", "duty_factor", "stance_duration", "swing_duration"):
        assert key in d["legs"]["LH"]
    assert GaitSummary.model_validate(d) == s
    assert all(isinstance(v, str) for _, v in s.table())
    assert not math.isnan(d["speed_mean"])


def test_has_body_even_when_the_run_is_shorter_than_settling():
    s = analyze(make_trace(duration=1.0), settle=2.0)
    assert s.has_body is True and s.legs == {} and s.speed_mean is None
