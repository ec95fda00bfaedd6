"""Figures from synthetic traces: files exist, are whole images, and the notes say what is missing."""
from __future__ import annotations

import numpy as np
import pytest

from npgdsl.plots import leg_points, npg_prefixes, plot_trace

DT = 0.002
HIND_MUSCLES = ("IP", "AB", "PB", "VL", "Gas", "Sol", "TA")
FORE_MUSCLES = ("BC", "LD", "B", "T", "WE")


def body_trace(legs=("LH", "RH"), duration=6.0, positions=True, period=0.9, duty=0.65):
    t = np.arange(0.0, duration, DT)
    tr = {"time": t, "trunk.x": 0.6 * t, "trunk.z": 0.24 + 0 * t, "trunk.vx": 0.6 + 0 * t}
    for i, leg in enumerate(legs):
        ph = ((t / period) + 0.5 * (i % 2)) % 1.0
        stance = ph < duty
        tr[f"{leg}.contact"] = stance.astype(float)
        tr[f"{leg}.grf"] = 14.0 * stance
        hind = leg in ("LH", "RH")
        joints = ("hip", "knee", "ankle") if hind else ("shoulder", "elbow", "wrist")
        muscles = HIND_MUSCLES if hind else FORE_MUSCLES
        # stance sweeps the leg back, swing brings it forward
        sweep = np.where(stance, ph / duty, 1 - (ph - duty) / (1 - duty))
        a1 = -0.5 + 1.0 * sweep
        a2 = 0.4 + 0.3 * np.sin(2 * np.pi * ph) ** 2
        a3 = -0.3 + 0.2 * np.cos(2 * np.pi * ph)
        for j, a in zip(joints, (a1, a2, a3)):
            tr[f"{leg}.{j}.angle"] = a
        for k, m in enumerate(muscles):
            tr[f"{leg}.{m}.activation"] = np.clip(np.sin(2 * np.pi * (ph + k / len(muscles))), 0, 1)
            tr[f"{leg}.{m}.force"] = 20 * tr[f"{leg}.{m}.activation"]
            tr[f"{leg}.{m}.length"] = 1.0 + 0.1 * np.sin(2 * np.pi * ph)
        if positions:
            x0 = tr["trunk.x"] + (-0.12 if hind else 0.12)
            z0 = 0.24 + 0 * t
            pts = [(x0, z0)]
            lengths = (0.1, 0.1, 0.07)
            ang = np.zeros_like(t)
            for L, a in zip(lengths, (a1, a2, a3)):
                ang = ang + a
                x, z = pts[-1]
                pts.append((x - L * np.sin(-ang), z - L * np.cos(ang)))
            names = (joints[0], joints[1], joints[2], "toe")
            for n, (x, z) in zip(names, pts):
                tr[f"{leg}.{n}.x"] = x
                tr[f"{leg}.{n}.z"] = z
    return tr


def is_png(path):
    return path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_hindlegs_fig6_png_svg(tmp_path):
    res = plot_trace(body_trace(), tmp_path, title="hindlegs (synthetic)")
    names = sorted(p.name for p in res.files)
    assert names == ["fig6.png", "fig6.svg"]
    assert is_png(tmp_path / "fig6.png")
    svg = (tmp_path / "fig6.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and svg.rstrip().endswith("</svg>")
    # each panel's data is present: muscle labels and joint legends in the SVG text
    for label in ("Sol", "TA", "LH hip", "RH knee", "stance"):
        assert label in svg
    assert res.notes == []
    # no temporary files left behind
    assert sorted(p.name for p in tmp_path.iterdir()) == names


def test_four_legs_two_columns(tmp_path):
    res = plot_trace(body_trace(legs=("LH", "RH", "LF", "RF")), tmp_path, stem="free")
    svg = (tmp_path / "free.svg").read_text()
    assert "Hind legs" in svg and "Forelegs" in svg and "WE" in svg
    assert res.notes == []
    from PIL import Image

    w1, _ = Image.open(tmp_path / "free.png").size
    plot_trace(body_trace(), tmp_path, stem="hind")
    w2, _ = Image.open(tmp_path / "hind.png").size
    assert w1 > 1.5 * w2


def test_missing_positions_fall_back_with_a_note(tmp_path):
    res = plot_trace(body_trace(positions=False), tmp_path, gif=True)
    assert (tmp_path / "fig6.png").exists()
    assert any("stick figure" in n and "LH.hip.x" in n for n in res.notes)
    assert any("animation skipped" in n for n in res.notes)
    assert not list(tmp_path.glob("*.gif"))


def test_stick_gif(tmp_path):
    res = plot_trace(body_trace(duration=3.0), tmp_path, gif=True, formats=("png",))
    gif = tmp_path / "fig6_stick.gif"
    assert gif in res.files
    from PIL import Image

    im = Image.open(gif)
    assert im.format == "GIF" and im.n_frames > 10


def test_leg_points_order():
    tr = body_trace(duration=1.0)
    assert leg_points(tr, "LH") == ["hip", "knee", "ankle", "toe"]
    assert leg_points(tr, "LF") == []


def fictive_trace(duration=3.0):
    t = np.arange(0.0, duration, 0.001)
    ext = (((t / 0.4) % 1.0) < 0.6).astype(float)
    tr = {"time": t}
    for p in ("LH.npg", "RH.npg"):
        for mod, act in (("extensor", ext), ("flexor", 1 - ext)):
            for k, n in enumerate(("H", "Q", "T1", "T2", "IP")):
                tr[f"{p}.{mod}.{n}"] = act * (1 - 0.1 * k) if n != "IP" else 1 - act
    for k in range(20):
        tr[f"LH.mn.M{k}"] = np.sin(t * (k + 1))
    return tr


def test_fictive_neuron_figure(tmp_path):
    tr = fictive_trace()
    assert npg_prefixes(tr) == ["LH.npg", "RH.npg"]
    res = plot_trace(tr, tmp_path, stem="fictive", settle=0.5)
    svg = (tmp_path / "fictive.svg").read_text()
    assert "LH.npg.extensor" in svg and "RH.npg.flexor" in svg and "T1" in svg
    assert any("6 more outputs" in n for n in res.notes)
    assert is_png(tmp_path / "fictive.png")


def test_bad_trace_raises_value_error(tmp_path):
    with pytest.raises(ValueError):
        plot_trace({"x": np.zeros(3)}, tmp_path)
    with pytest.raises(ValueError):
        plot_trace({"time": np.zeros(1)}, tmp_path)
