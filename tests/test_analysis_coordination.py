"""Issue 10's measures: phases relative to LH, footfall order, Danner et al.'s class of every stride
(synthetic footfalls of each gait of the rule), trunk attitude and heading drift, and the collapse
criterion of ``fell`` (synthetic, and a short real run of the hind legs on a lowered support)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from npgdsl.analysis import analyze
from npgdsl.analysis.gait import circ_stats, danner_class

DT = 0.001
ROOT = Path(__file__).resolve().parents[1]


def quad_trace(offsets, duty=0.65, period=1.0, duration=12.0, hip=0.22, shoulder=0.22):
    """Four legs stepping with the given touchdown offsets (fractions of a cycle after LH)."""
    t = np.arange(0.0, duration, DT)
    tr = {"time": t, "trunk.x": 0.6 * t, "trunk.z": np.full_like(t, 0.22),
          "trunk.pitch": 0.02 * np.sin(2 * np.pi * t), "trunk.roll": 0.05 * np.sin(2 * np.pi * t + 1.0),
          "trunk.yaw": 0.01 * t, "hip.z": np.full_like(t, hip), "shoulder.z": np.full_like(t, shoulder)}
    for leg in ("LH", "RH", "LF", "RF"):
        c = np.zeros_like(t)
        t0 = 0.1 + offsets.get(leg, 0.0) * period
        k = 0
        while t0 + k * period < duration:
            a = t0 + k * period
            c[(t >= a) & (t < a + duty * period)] = 1.0
            k += 1
        tr[f"{leg}.contact"] = c
    return tr


GAITS = {
    # gait: (offsets of LH, RH, LF, RF after LH; duty)
    "walk": ({"RH": 0.5, "LF": 0.25, "RF": 0.75}, 0.65),  # the cat's lateral-sequence walk
    "trot": ({"RH": 0.5, "LF": 0.5, "RF": 0.0}, 0.45),
    "pace": ({"RH": 0.5, "LF": 0.0, "RF": 0.5}, 0.45),
    "gallop": ({"RH": 0.1, "LF": 0.5, "RF": 0.6}, 0.35),
    "bound": ({"RH": 0.0, "LF": 0.5, "RF": 0.5}, 0.35),
}


@pytest.mark.parametrize("gait", sorted(GAITS))
def test_every_gait_of_the_rule_on_synthetic_footfalls(gait):
    offs, duty = GAITS[gait]
    s = analyze(quad_trace(offs, duty=duty), settle=2.0)
    assert s.phase_reference == "LH"
    for leg, want in offs.items():
        p = s.phases[leg]
        assert min(abs(p.mean - want), 1 - abs(p.mean - want)) < 0.003, (leg, p.mean)
        assert p.strength == pytest.approx(1.0, abs=1e-9)
    assert len(s.strides) >= 8
    assert s.gait == gait
    assert s.gait_fractions == {gait: 1.0}
    assert s.walk_fraction == (1.0 if gait == "walk" else 0.0)


def test_walk_footfall_order_and_phases():
    s = analyze(quad_trace(GAITS["walk"][0]), settle=2.0)
    assert s.footfall_order == "LH-LF-RH-RF" and s.footfall_order_fraction == 1.0
    st = s.strides[0]
    assert st.lr == pytest.approx(0.5, abs=0.002) and st.fh == pytest.approx(0.25, abs=0.002)
    assert st.diag == pytest.approx(0.75, abs=0.002) and st.duty == pytest.approx(0.65, abs=0.002)
    trot = analyze(quad_trace(GAITS["trot"][0], duty=0.45), settle=2.0)
    assert trot.footfall_order in ("LH-RF-LF-RH", "LH-RF-RH-LF")  # diagonal pair together


def jittered_trot(jitter=0.02, duty=0.45, period=0.8, duration=14.0, seed=3):
    """A trot whose diagonal partner (RF) lands up to ``jitter`` of a cycle before or after LH,
    at random: about half its touchdowns fall just before LH's stride starts."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, DT)
    tr = quad_trace({"RH": 0.5, "LF": 0.5, "RF": 0.0}, duty=duty, period=period, duration=duration)
    c = np.zeros_like(t)
    k = 0
    while 0.1 + k * period < duration:
        a = 0.1 + k * period + rng.uniform(-jitter, jitter) * period
        c[(t >= a) & (t < a + duty * period)] = 1.0
        k += 1
    tr["RF.contact"] = c
    return tr


def test_a_diagonal_partner_landing_just_before_lh_is_phase_one_not_a_missing_step():
    """The cat's trot: RF lands within a few hundredths of a cycle of LH, on either side. A stride
    whose RF touchdown fell just before its start has none inside it; the analysis takes the
    nearest one (within 0.1 of the stride) at its circular phase, so every stride is a trot, has a
    footfall order, and a push recovery sees no phantom deviation (docs/analysis.md)."""
    from npgdsl.analysis.gait import stride_phases, stride_touchdown
    from npgdsl.analysis.recovery import recovery

    tr = jittered_trot()
    s = analyze(tr, settle=2.0)
    tds = {leg: list(g.touchdowns) for leg, g in s.legs.items()}
    R = tds["LH"]
    before = sum(1 for k in range(len(R) - 1) if not any(R[k] <= x < R[k + 1] for x in tds["RF"]))
    assert before >= 2  # the case under test occurs in this footfall pattern
    assert s.gait_fractions == {"trot": 1.0}
    assert len(s.strides) >= 12 and all(st.diag is not None for st in s.strides)
    assert s.footfall_order_fraction is not None
    for a, b, ph in stride_phases(tds, "LH"):
        assert min(ph["RF"], 1 - ph["RF"]) <= 0.021 + 1e-9
    r = recovery(tr, 6.0)
    assert r["strides"] == 0 and all(row["phase_dev"] < 0.05 for row in r["after"])
    # the rule itself: inside first; else the nearest within 0.1 of the stride, outside either end
    assert stride_touchdown([0.5, 0.95], 0.0, 1.0) == (0.5, 0.5)
    assert stride_touchdown([-0.03, 1.05], 0.0, 1.0) == pytest.approx((-0.03, 0.97))
    assert stride_touchdown([-0.08, 1.02], 0.0, 1.0) == pytest.approx((1.02, 0.02))
    assert stride_touchdown([-0.2, 1.2], 0.0, 1.0) is None  # a real missing step


def test_rule_boundaries():
    # a walk's phases with a duty of 0.5 or less is no walk, and nothing else either
    assert danner_class(0.45, 0.5, 0.75, 0.25) == "unclassified"
    assert danner_class(0.65, 0.5, 0.75, 0.25) == "walk"
    assert danner_class(0.65, 0.5, 0.5, 0.5) == "unclassified"  # diagonal 0.5: no rule
    assert danner_class(0.3, 0.98, 0.5, 0.5) == "bound"
    assert danner_class(0.3, 0.8, 0.5, 0.5) == "gallop"
    assert danner_class(0.3, 0.5, 0.95, 0.5) == "trot"
    assert danner_class(None, None, 0.5, 0.5) == "unclassified"


def test_jittered_phases_vector_strength():
    rng = np.random.default_rng(1)
    ph = 0.3 + 0.05 * rng.standard_normal(2000)
    m, r = circ_stats(ph)
    assert m == pytest.approx(0.3, abs=0.01)
    assert r == pytest.approx(math.exp(-0.5 * (2 * math.pi * 0.05) ** 2), abs=0.01)
    m, r = circ_stats(rng.uniform(0, 1, 5000))
    assert r < 0.05


def test_trunk_attitude_and_heading_drift():
    s = analyze(quad_trace(GAITS["walk"][0]), settle=2.0)
    assert s.trunk_angles["roll"].range == pytest.approx(0.1, abs=1e-4)
    assert s.trunk_angles["pitch"].max == pytest.approx(0.02, abs=1e-4)
    assert s.heading_drift == pytest.approx(0.01 * (s.t_end - s.t_start), abs=1e-9)
    assert s.heading_drift_max == pytest.approx(s.heading_drift, abs=1e-12)
    # yaw through +-pi is unwrapped: no jump of 2 pi
    tr = quad_trace(GAITS["walk"][0])
    tr["trunk.yaw"] = np.angle(np.exp(1j * (math.pi - 0.1 + 0.02 * tr["time"])))
    s = analyze(tr, settle=2.0)
    assert s.heading_drift == pytest.approx(0.02 * (s.t_end - s.t_start), abs=1e-9)


# --------------------------------------------------------------------------
# collapse
# --------------------------------------------------------------------------


def test_collapse_synthetic():
    meta = {"leg_lengths": {"LH": 0.27, "RH": 0.27, "LF": 0.245, "RF": 0.245}}
    ok = analyze(quad_trace(GAITS["walk"][0]), settle=2.0, meta=meta)
    assert ok.fell is False and ok.collapsed is False
    assert ok.girdles["hip"].threshold == pytest.approx(0.8 * 0.22)
    assert ok.girdles["hip"].standing_min == pytest.approx(0.6 * 0.27)
    # hips sink to 1 cm above the ground at the end; the trunk's centre stays up
    tr = quad_trace(GAITS["walk"][0])
    t = tr["time"]
    tr["hip.z"] = np.where(t > 8.0, 0.22 - (0.21 * np.minimum(1.0, (t - 8.0) / 2.0)), 0.22)
    s = analyze(tr, settle=2.0, meta=meta)
    assert s.fell is True and s.collapsed is True and s.fall_reason == "hip collapsed"
    assert 8.0 < s.fall_time < 8.5 and s.girdles["hip"].min == pytest.approx(0.01, abs=1e-3)
    assert s.girdles["shoulder"].collapsed is False
    # sat down before the window: a standing height below 0.6 leg lengths
    s = analyze(quad_trace(GAITS["walk"][0], hip=0.135), settle=2.0, meta=meta)
    assert s.fell is True and s.collapsed is True and s.fall_time == 2.0
    assert any(n.startswith("fallen already when the window begins at 2.00 s") for n in s.notes)
    assert not any(n.startswith("fallen already") for n in ok.notes)
    # the leg lengths from the trace's stick points when the metadata has none
    tr = quad_trace(GAITS["walk"][0], hip=0.135)
    for leg in ("LH", "RH"):
        for i, p in enumerate(("hip", "knee", "ankle", "toe")):
            tr[f"{leg}.{p}.x"] = np.zeros_like(t)
            tr[f"{leg}.{p}.z"] = np.full_like(t, 0.3 - [0.0, 0.1, 0.205, 0.27][i])
    s = analyze(tr, settle=2.0)
    assert s.girdles["hip"].leg_length == pytest.approx(0.27) and s.collapsed is True


def test_a_foot_past_the_ground_edge_is_said():
    """A walk that reaches the end of the ground box (the run's ground_extent): the time a toe
    passes it, a note, and a fall after it is blamed on the edge."""
    meta = {"leg_lengths": {"LH": 0.27, "RH": 0.27, "LF": 0.245, "RF": 0.245},
            "ground_extent": [[-10.0, 10.0], [-10.0, 10.0]]}
    tr = quad_trace(GAITS["walk"][0])
    t = tr["time"]
    for leg in ("LH", "RH", "LF", "RF"):
        tr[f"{leg}.toe.x"] = 0.6 * t + (0.3 if leg.endswith("F") else 0.0)
        tr[f"{leg}.toe.y"] = np.full_like(t, 0.05 if leg.startswith("L") else -0.05)
    inside = analyze(tr, settle=2.0, meta=meta)
    assert inside.left_ground_time is None and not any("edge" in n for n in inside.notes)
    tr["LF.toe.x"] = 1.5 * t  # 10 m at 6.67 s
    s = analyze(tr, settle=2.0, meta=meta)
    assert s.left_ground_time == pytest.approx(10 / 1.5, abs=0.01)
    assert any("edge of the ground" in n for n in s.notes)
    tr["hip.z"] = np.where(t > 7.0, 0.02, 0.22)  # and then the hips drop
    s = analyze(tr, settle=2.0, meta=meta)
    assert s.fell and s.fall_reason.startswith("left the ground at 6.67 s, then hip collapsed")
    tr["LF.toe.x"] = np.full_like(t, 0.3)
    tr["LF.toe.y"] = np.where(t > 5.0, 10.5, 0.05)  # sideways off it
    assert analyze(tr, settle=2.0, meta=meta).left_ground_time == pytest.approx(5.0, abs=0.01)
    assert analyze(tr, settle=2.0, meta={**meta, "ground_extent": None}).left_ground_time is None


@pytest.fixture(scope="module")
def hind():
    from npgdsl.body.bind import body_checker
    from npgdsl.body.scenario import load_scenario
    from npgdsl.frontend import check_files
    from npgdsl.run import compile_model

    sc = load_scenario("hindlegs")
    m = check_files([str(ROOT / "circuits" / "hindlegs.circuit")], body_checker=body_checker(sc.body)).models[0]
    return m, compile_model(m)


def test_hindlegs_on_a_lowered_support_collapses(hind):
    """issue 10: the support 1.5 cm lower, the hind legs sit down (hips about 0.14 m); before,
    ``fell`` said false."""
    from npgdsl.body.sim import run_circuit

    model, comp = hind
    low, _ = run_circuit(model, "hindlegs", sets=["support_height=0.2222 m"], compiled=comp, duration=3.5,
                         neurons=())
    s = analyze(low.trace, settle=2.0, meta=low.meta)
    assert s.fell is True and s.collapsed is True and s.fall_reason == "hip collapsed"
    assert s.girdles["hip"].standing < 0.6 * 0.27 and s.girdles["hip"].leg_length == pytest.approx(0.27)
    nom, _ = run_circuit(model, "hindlegs", compiled=comp, duration=3.5, neurons=())
    s = analyze(nom.trace, settle=2.0, meta=nom.meta)
    assert s.fell is False and s.collapsed is False
    assert s.girdles["hip"].standing > 0.2
    assert nom.meta["ground_extent"] == [[-30.0, 30.0], [-10.0, 10.0]] and s.left_ground_time is None


def test_footfall_diagram(tmp_path):
    from npgdsl.plots import plot_trace

    res = plot_trace(quad_trace(GAITS["walk"][0]), tmp_path, footfall=True)
    names = sorted(p.name for p in res.files)
    assert names == ["fig6.png", "fig6.svg", "fig6_footfall.png"]
    assert (tmp_path / "fig6_footfall.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [n for n in res.notes if "footfall" in n]


def test_lateral_points_of_the_free_body(tmp_path):
    """The top view's keys: world y of every joint and toe, from the trunk's full rotation."""
    from npgdsl.body.bind import bind
    from npgdsl.body.scenario import load_scenario
    from npgdsl.body.sim import simulate
    from npgdsl.body.world import build_world
    from npgdsl.plots import plot_trace

    sc = load_scenario("free", ["start_height=0.4 m", "solve_feet=0"])
    bw = build_world(sc)
    b = bind(bw)
    r = simulate(bw, b, None, np.zeros(len(b.muscles)), duration=0.1)
    tr = r.trace
    for leg in sc.legs:
        off = next(j for j in sc.body.legs[leg].joints).offset
        assert tr[f"{leg}.{sc.body.legs[leg].joints[0].short}.y"][0] == pytest.approx(off[1], abs=1e-9)
        for j in sc.body.legs[leg].joints[1:]:
            assert f"{leg}.{j.short}.y" in tr
        assert f"{leg}.toe.y" in tr
    assert np.all(tr["trunk.y"] == tr["trunk.y"][0])  # falls straight down
    # the side view's x and z and the top view's y are one chain: segment lengths are kept
    L = [s.length for s in sc.body.legs["LH"].segments]
    p = [np.array([tr[f"LH.{n}.x"][-1], tr[f"LH.{n}.y"][-1], tr[f"LH.{n}.z"][-1]]) for n in ("hip", "knee")]
    assert np.linalg.norm(p[1] - p[0]) == pytest.approx(L[0], rel=1e-9)
    res = plot_trace(tr, tmp_path, settle=0.0, gif=True, formats=("png",))
    assert any(f.name.endswith("_stick.gif") for f in res.files)


def test_recovery_after_a_push():
    """Synthetic walk whose LF is 0.2 of a cycle late for the two strides after a push at 6.05 s,
    then back: two strides to recover; the speed dips 10 % over the same strides."""
    from npgdsl.analysis.recovery import recovery

    offs, duty = GAITS["walk"]
    t = np.arange(0.0, 14.0, DT)
    tr = quad_trace(offs, duty=duty, duration=14.0)
    c = np.zeros_like(t)
    for k in range(14):
        a = 0.1 + k + offs["LF"] + (0.2 if k in (6, 7) else 0.0)
        c[(t >= a) & (t < a + duty)] = 1.0
    tr["LF.contact"] = c
    v = np.where((t >= 6.1) & (t < 8.1), 0.54, 0.6)
    tr["trunk.x"] = np.concatenate([[0.0], np.cumsum(v[:-1] * DT)])
    r = recovery(tr, 6.05, settle=2.0)
    assert r["reference"] == "LH" and r["strides"] == 2
    assert r["phases"]["LF"] == pytest.approx(0.25, abs=0.003) and r["speed"] == pytest.approx(0.6, rel=1e-3)
    assert [round(x["phase_dev"], 2) for x in r["after"][:3]] == [0.2, 0.2, 0.0]
    clean = recovery(quad_trace(offs, duty=duty), 6.05, settle=2.0)
    assert clean["strides"] == 0


def switching_trace(schedule, period=1.0):
    """Four legs whose offsets after LH change stride by stride: ``schedule`` is a list of
    (strides, offsets, duty, drive); the trunk moves at 0.3 + 0.25 * drive m/s in each stride, and
    the drive is recorded as LH.pfcm.D (the PFCM's tonic output)."""
    plan = [(offs, duty, drive) for n, offs, duty, drive in schedule for _ in range(n)]
    duration = 0.1 + period * (len(plan) + 1)
    t = np.arange(0.0, duration, DT)
    tr = {"time": t, "trunk.z": np.full_like(t, 0.22), "hip.z": np.full_like(t, 0.22),
          "shoulder.z": np.full_like(t, 0.22)}
    v = np.zeros_like(t)
    drive = np.zeros_like(t)
    for leg in ("LH", "RH", "LF", "RF"):
        tr[f"{leg}.contact"] = np.zeros_like(t)
    for k, (offs, duty, d) in enumerate(plan + [plan[-1]]):
        a = 0.1 + k * period
        m = (t >= a) & (t < a + period)
        v[m], drive[m] = 0.3 + 0.25 * d, d
        for leg in ("LH", "RH", "LF", "RF"):
            td = a + offs.get(leg, 0.0) * period
            tr[f"{leg}.contact"][(t >= td) & (t < td + duty * period)] = 1.0
    tr["trunk.x"] = np.concatenate(([0.0], np.cumsum(v[:-1] * DT)))
    tr["LH.pfcm.D"] = drive
    return tr


def test_gait_switches_and_their_hysteresis_on_synthetic_footfalls():
    """walk -> (2 unclassified) -> trot, a one-stride walk excursion, trot -> (1) -> walk: two
    switches, placed at the first stride of the new gait, with the strides between, the speed and
    the drive of the switch; the excursion is not one."""
    from npgdsl.analysis.gait import gait_hysteresis

    walk, trot = GAITS["walk"][0], GAITS["trot"][0]
    odd = {"RH": 0.5, "LF": 0.5, "RF": 0.5}  # diagonal 0.5: neither walk nor trot
    s = analyze(switching_trace([(6, walk, 0.65, 1.0), (2, odd, 0.55, 1.5), (6, trot, 0.45, 2.0),
                                 (1, walk, 0.65, 2.0), (5, trot, 0.45, 1.6), (1, odd, 0.55, 1.2),
                                 (6, walk, 0.65, 0.8)]), settle=0.05)
    gaits = [st.gait for st in s.strides]
    assert gaits[:6] == ["walk"] * 6 and gaits[6:8] == ["unclassified"] * 2 and gaits[8:14] == ["trot"] * 6
    assert gaits[14] == "walk" and gaits[15:20] == ["trot"] * 5 and gaits[20] == "unclassified"
    assert s.strides[3].speed == pytest.approx(0.55, abs=1e-3) and s.strides[3].drive == pytest.approx(1.0)
    up, down = s.gait_switches
    assert (up.from_gait, up.to_gait, up.strides) == ("walk", "trot", 2)
    assert up.t == pytest.approx(s.strides[8].t) and up.t_from == pytest.approx(s.strides[6].t, abs=2 * DT)
    assert up.speed == pytest.approx(0.3 + 0.25 * (1.0 + 1.5 + 1.5 + 2.0) / 4, abs=1e-3)
    assert up.drive == pytest.approx((1.0 + 1.5 + 1.5 + 2.0) / 4)
    assert (down.from_gait, down.to_gait, down.strides) == ("trot", "walk", 1)
    assert down.t == pytest.approx(s.strides[21].t)
    assert down.speed == pytest.approx(0.3 + 0.25 * (1.6 + 1.2 + 0.8) / 3, abs=1e-3)
    (h,) = gait_hysteresis([sw.model_dump() for sw in s.gait_switches])
    assert h["gaits"] == ("walk", "trot") and h["width"] == pytest.approx(up.speed - down.speed)
    assert any(name == "gait switch" and "walk -> trot" in text and "2 strides between" in text
               for name, text in s.table())
    from npgdsl.sweep.summary import body_metrics, metric_names

    tr = switching_trace([(6, walk, 0.65, 1.0), (2, odd, 0.55, 1.5), (6, trot, 0.45, 2.0), (1, walk, 0.65, 2.0),
                          (5, trot, 0.45, 1.6), (1, odd, 0.55, 1.2), (6, walk, 0.65, 0.8)])
    m = body_metrics(analyze(tr, settle=0.05), tr, 0.05, False)
    assert m["gait_switch_count"] == 2
    assert (m["walk_trot_speed"], m["trot_walk_speed"]) == (pytest.approx(up.speed), pytest.approx(down.speed))
    assert m["walk_trot_hysteresis"] == pytest.approx(up.speed - down.speed)
    assert {"gait_switch_count", "walk_trot_speed", "trot_walk_speed", "walk_trot_hysteresis"} <= set(metric_names("body"))
    # a steady gait has none; nor does a gait that settles only once
    assert analyze(quad_trace(walk), settle=2.0).gait_switches == ()
    assert analyze(switching_trace([(2, trot, 0.45, 1.0), (8, walk, 0.65, 1.0)]), settle=0.05).gait_switches == ()
