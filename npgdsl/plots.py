"""Figures of a run (issue 4): the paper's Fig. 6, or the neurons of a bodyless run.

:func:`plot_trace` draws, for a trace with a body, one column per leg type
present (hind legs ``LH RH``, forelegs ``LF RF``), as in the paper's Fig. 6:

1. stick-figure snapshots of the left leg over one step cycle (stance dark,
   swing light), from the segment end points ``<leg>.<point>.x`` and
   ``<leg>.<point>.z`` (m, world frame) that the body writes to the trace;
2. the joint angles ``<leg>.<joint>.angle`` (deg; left leg solid, right leg
   dashed);
3. the muscle activations ``<leg>.<muscle>.activation`` of the left leg,
   stacked, each on its own 0-1 baseline;
4. stance (black) / swing (white) bars of each leg from ``<leg>.contact``.

A panel whose keys are missing is replaced by a note saying which keys it
needs; nothing fails because a trace lacks them. For a trace without a body
(fictive or scripted runs) it draws the neuron outputs instead: for each NPG
(keys ``<P>.extensor.H`` / ``<P>.flexor.H``) the outputs of the extensor and
flexor modules over time with the NPG's phase bar, then the other outputs
(motor neurons, ...) stacked.

With ``footfall=True`` (``npgc plot``, ``npgc sim --plot``) and two or more
legs' contacts, a footfall (Hildebrand) diagram
``<stem>_footfall.png``: the stance of each leg over the last strides, time in
cycles of the reference leg (LH), each stride labelled with its class by
Danner et al.'s rule (npgdsl.analysis.gait).

Figures are PNG and SVG (matplotlib, Agg back end), optionally a GIF of the
stick figure: for a free (3D) body two views, side (x-z) and top (x-y, from
the ``<leg>.<point>.y`` keys), else the side view. Every file is written to a temporary name and renamed, so a
reader never sees half a figure.
"""
from __future__ import annotations

import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .io.atomic import atomic_path

LEG_TYPES = {"hind": ("LH", "RH"), "fore": ("LF", "RF")}
LEG_TITLES = {"hind": "Hind legs", "fore": "Forelegs"}
JOINT_ORDER = ("hip", "knee", "ankle", "mtp", "shoulder", "elbow", "wrist", "mcp")
# Points of a leg's chain, proximal to distal; names not listed come last, in
# alphabetical order.
CHAIN_ORDER = ("girdle", "pelvis", "scapula", "hip", "shoulder", "knee", "elbow", "ankle", "wrist",
               "mtp", "mcp", "foot", "hand", "toe", "paw", "tip")
NPG_NEURONS = ("H", "Q", "T1", "T2", "IP", "PF", "NF")
MAX_OTHER = 14


@dataclass
class PlotResult:
    files: list[Path] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def _mpl():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _atomic_savefig(fig, path: Path, **kw) -> Path:
    with atomic_path(path, suffix=path.suffix) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip("."), **kw)
    return path


def _arr(trace: Mapping[str, Any], key: str) -> np.ndarray:
    return np.asarray(trace[key], dtype=float).reshape(-1)


def _window(time: np.ndarray, settle: float, span: float | None) -> tuple[float, float]:
    """The plotted time window: the last ``span`` s, after settling when the trace is long enough."""
    t_first, t_end = float(time[0]), float(time[-1])
    start = t_first
    if t_end - settle >= 0.5:
        start = max(start, settle)
    if span is not None:
        start = max(start, t_end - span)
    return start, t_end


def leg_points(trace: Mapping[str, Any], leg: str) -> list[str]:
    """The names of a leg's chain points present in the trace, proximal first."""
    names = set()
    for k in trace.keys():
        m = re.fullmatch(rf"{leg}\.(\w+)\.x", k)
        if m and f"{leg}.{m.group(1)}.z" in trace:
            names.add(m.group(1))
    order = {n: i for i, n in enumerate(CHAIN_ORDER)}
    return sorted(names, key=lambda n: (order.get(n, len(order)), n))


def leg_joints(trace: Mapping[str, Any], leg: str) -> list[str]:
    names = [m.group(1) for k in trace.keys() if (m := re.fullmatch(rf"{leg}\.(\w+)\.angle", k))]
    order = {n: i for i, n in enumerate(JOINT_ORDER)}
    return sorted(names, key=lambda n: (order.get(n, len(order)), n))


def leg_muscles(trace: Mapping[str, Any], leg: str) -> list[str]:
    # keep the trace's order (the body's declaration order)
    return [m.group(1) for k in trace.keys() if (m := re.fullmatch(rf"{leg}\.(\w+)\.activation", k))]


def has_body(trace: Mapping[str, Any]) -> bool:
    return any(re.fullmatch(r"(LH|RH|LF|RF)\.(contact|\w+\.angle|\w+\.activation)", k) for k in trace.keys())


def _stance_intervals(time: np.ndarray, contact: np.ndarray):
    from .analysis import debounce

    from .analysis import MIN_CONTACT, MIN_GAP, contact_on

    ivals, _ = debounce(time, contact_on(contact), MIN_GAP, MIN_CONTACT)
    return ivals


def _one_cycle(time, trace, leg, t0, t1) -> tuple[float, float]:
    """The last complete touchdown-to-touchdown cycle of ``leg`` inside [t0, t1], else the last second."""
    key = f"{leg}.contact"
    if key in trace:
        tds = [s for s, _ in _stance_intervals(time, _arr(trace, key)) if s > time[0] and t0 <= s <= t1]
        if len(tds) >= 2:
            return tds[-2], tds[-1]
    return max(t0, t1 - 1.0), t1


def _note(ax, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", wrap=True, fontsize=8, color="0.35",
            transform=ax.transAxes)
    ax.set_xticks([])
    ax.set_yticks([])
    for s in ax.spines.values():
        s.set_color("0.8")


def _shade_stance(ax, time, trace, leg, t0, t1) -> None:
    key = f"{leg}.contact"
    if key not in trace:
        return
    for s, e in _stance_intervals(time, _arr(trace, key)):
        if e >= t0 and s <= t1:
            ax.axvspan(max(s, t0), min(e, t1), color="0.92", lw=0, zorder=0)


# --------------------------------------------------------------------------
# Panels of the body figure
# --------------------------------------------------------------------------


def _panel_stick(ax, time, trace, leg, t0, t1, notes) -> None:
    pts = leg_points(trace, leg)
    if len(pts) < 2:
        msg = (f"stick figure: the trace has no segment end points for {leg} "
               f"(keys {leg}.<point>.x and {leg}.<point>.z, e.g. {leg}.hip.x)")
        notes.append(msg)
        _note(ax, msg)
        return
    c0, c1 = _one_cycle(time, trace, leg, t0, t1)
    idx = np.flatnonzero((time >= c0) & (time <= c1))
    n_snap = 12
    pick = idx[np.linspace(0, idx.size - 1, min(n_snap, idx.size)).round().astype(int)]
    contact = _arr(trace, f"{leg}.contact") if f"{leg}.contact" in trace else None
    X = np.stack([_arr(trace, f"{leg}.{p}.x") for p in pts])
    Z = np.stack([_arr(trace, f"{leg}.{p}.z") for p in pts])
    for k, i in enumerate(pick):
        stance = contact is not None and contact[i] > 0.5
        col = "0.1" if stance else "tab:blue"
        ax.plot(X[:, i], Z[:, i], "-o", color=col, lw=1.4 if stance else 1.0, ms=2.5,
                alpha=0.9 if stance else 0.6)
    # the toe's path over the cycle
    ax.plot(X[-1, idx], Z[-1, idx], ":", color="0.5", lw=0.8)
    zmin = min(0.0, float(np.nanmin(Z[:, idx])))
    ax.axhline(zmin if zmin < 0 else 0.0, color="0.4", lw=0.8)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"{leg}: one cycle, {c0:.2f}-{c1:.2f} s (dark: stance, blue: swing)", fontsize=9)


def _panel_angles(ax, time, trace, legs, t0, t1, notes) -> bool:
    w = (time >= t0) & (time <= t1)
    drew = False
    colors = {}
    for li, leg in enumerate(legs):
        for j in leg_joints(trace, leg):
            if j not in colors:
                colors[j] = f"C{len(colors)}"
            a = np.degrees(_arr(trace, f"{leg}.{j}.angle"))
            ax.plot(time[w], a[w], color=colors[j], ls="-" if li == 0 else "--", lw=1.2 if li == 0 else 0.8,
                    label=f"{leg} {j}")
            drew = True
    if not drew:
        msg = f"joint angles: no {legs[0]}.<joint>.angle keys in the trace"
        notes.append(msg)
        _note(ax, msg)
        return False
    _shade_stance(ax, time, trace, legs[0], t0, t1)
    ax.set_ylabel("joint angle (deg)")
    ax.set_xlim(t0, t1)
    ax.legend(fontsize=7, ncol=2, loc="upper right", framealpha=0.8)
    return True


def _panel_activations(ax, time, trace, leg, t0, t1, notes) -> bool:
    muscles = leg_muscles(trace, leg)
    if not muscles:
        msg = f"muscle activations: no {leg}.<muscle>.activation keys in the trace"
        notes.append(msg)
        _note(ax, msg)
        return False
    w = (time >= t0) & (time <= t1)
    _shade_stance(ax, time, trace, leg, t0, t1)
    n = len(muscles)
    for k, m in enumerate(muscles):
        base = (n - 1 - k) * 1.2
        a = _arr(trace, f"{leg}.{m}.activation")[w]
        ax.fill_between(time[w], base, base + np.clip(a, 0, 1.15), color=f"C{k % 10}", alpha=0.75, lw=0)
        ax.axhline(base, color="0.7", lw=0.5)
    ax.set_yticks([(n - 1 - k) * 1.2 + 0.5 for k in range(n)])
    ax.set_yticklabels(muscles, fontsize=8)
    ax.set_ylim(-0.1, n * 1.2)
    ax.set_xlim(t0, t1)
    ax.set_ylabel(f"{leg} activation (0-1 each)")
    return True


def _panel_gait(ax, time, trace, legs, t0, t1, notes) -> bool:
    present = [leg for leg in legs if f"{leg}.contact" in trace]
    if not present:
        msg = "stance/swing: no <leg>.contact keys in the trace"
        notes.append(msg)
        _note(ax, msg)
        return False
    for row, leg in enumerate(present):
        y = len(present) - 1 - row
        spans = [(max(s, t0), min(e, t1) - max(s, t0))
                 for s, e in _stance_intervals(time, _arr(trace, f"{leg}.contact")) if e >= t0 and s <= t1]
        ax.broken_barh(spans, (y + 0.15, 0.7), facecolors="0.1")
        ax.broken_barh([(t0, t1 - t0)], (y + 0.15, 0.7), facecolors="none", edgecolors="0.4", lw=0.6)
    ax.set_yticks([len(present) - 1 - r + 0.5 for r in range(len(present))])
    ax.set_yticklabels(present)
    ax.set_ylim(0, len(present))
    ax.set_xlim(t0, t1)
    ax.set_xlabel("time (s)")
    ax.set_title("stance (black) / swing (white)", fontsize=9)
    return True


def _body_figure(trace, time, t0, t1, title, notes):
    plt = _mpl()
    types = [k for k, legs in LEG_TYPES.items() if any(
        f"{leg}.contact" in trace or leg_joints(trace, leg) or leg_muscles(trace, leg) for leg in legs)]
    ncol = len(types)
    n_act = max([len(leg_muscles(trace, LEG_TYPES[k][0])) for k in types] + [3])
    heights = [2.2, 1.8, 0.35 * n_act + 0.6, 0.25 * 2 + 0.6]
    fig = plt.figure(figsize=(6.4 * ncol, sum(heights) + 1.0), constrained_layout=True)
    gs = fig.add_gridspec(4, ncol, height_ratios=heights)
    for c, key in enumerate(types):
        legs = LEG_TYPES[key]
        left = next((leg for leg in legs if f"{leg}.contact" in trace or leg_joints(trace, leg)), legs[0])
        ax0 = fig.add_subplot(gs[0, c])
        _panel_stick(ax0, time, trace, left, t0, t1, notes)
        ax1 = fig.add_subplot(gs[1, c])
        sub = ax0.get_title()
        ax0.set_title(f"{LEG_TITLES[key]}: {sub}" if sub else LEG_TITLES[key], fontsize=9)
        _panel_angles(ax1, time, trace, legs, t0, t1, notes)
        ax2 = fig.add_subplot(gs[2, c], sharex=ax1)
        _panel_activations(ax2, time, trace, left, t0, t1, notes)
        ax3 = fig.add_subplot(gs[3, c], sharex=ax1)
        _panel_gait(ax3, time, trace, legs, t0, t1, notes)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


# --------------------------------------------------------------------------
# Bodyless runs
# --------------------------------------------------------------------------


def npg_prefixes(trace: Mapping[str, Any]) -> list[str]:
    return sorted(k[: -len(".extensor.H")] for k in trace.keys()
                  if k.endswith(".extensor.H") and k[: -len(".extensor.H")] + ".flexor.H" in trace)


def _neuron_figure(trace, time, t0, t1, title, notes):
    plt = _mpl()
    w = (time >= t0) & (time <= t1)
    prefixes = npg_prefixes(trace)[:4]
    used = set()
    for p in prefixes:
        for mod in ("extensor", "flexor"):
            used.update(f"{p}.{mod}.{n}" for n in NPG_NEURONS)
    other = [k for k in trace.keys() if k != "time" and k not in used and not k.startswith("meta")
             and np.asarray(trace[k]).shape == time.shape and np.issubdtype(np.asarray(trace[k]).dtype, np.number)]
    # the most active first: a trace may hold hundreds of outputs
    if len(other) > MAX_OTHER:
        notes.append(f"{len(other) - MAX_OTHER} more outputs not drawn (only the {MAX_OTHER} most variable)")
        keep = set(sorted(other, key=lambda k: -float(np.nanstd(_arr(trace, k)[w])))[:MAX_OTHER])
        other = [k for k in other if k in keep]  # in the trace's order
    rows = []
    for p in prefixes:
        rows += [("npg", p, "extensor"), ("npg", p, "flexor"), ("phase", p, None)]
    if other:
        rows.append(("other", None, None))
    if not rows:
        rows.append(("empty", None, None))
    hr = {"npg": 1.6, "phase": 0.35, "other": 0.32 * max(len(other), 3), "empty": 1.0}
    heights = [hr[r[0]] for r in rows]
    fig, axes = plt.subplots(len(rows), 1, figsize=(9, sum(heights) + 1.2), sharex=True,
                             gridspec_kw={"height_ratios": heights}, constrained_layout=True, squeeze=False)
    axes = axes[:, 0]
    for ax, (kind, p, mod) in zip(axes, rows):
        if kind == "npg":
            for n in NPG_NEURONS:
                key = f"{p}.{mod}.{n}"
                if key in trace:
                    ax.plot(time[w], _arr(trace, key)[w], lw=1.1 if n in ("H", "IP") else 0.8, label=n)
            ax.set_ylabel("output")
            ax.set_title(f"{p}.{mod}" if p else mod, fontsize=9, loc="left")
            ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        elif kind == "phase":
            e = _arr(trace, f"{p}.extensor.H")
            f = _arr(trace, f"{p}.flexor.H")
            ext = _stance_intervals(time, (e > f).astype(float))
            spans = [(max(s, t0), min(x, t1) - max(s, t0)) for s, x in ext if x >= t0 and s <= t1]
            ax.broken_barh(spans, (0.15, 0.7), facecolors="0.1")
            ax.broken_barh([(t0, t1 - t0)], (0.15, 0.7), facecolors="none", edgecolors="0.4", lw=0.6)
            ax.set_yticks([0.5])
            ax.set_yticklabels(["E / F"])
            ax.set_ylim(0, 1)
            ax.set_title(f"{p or 'npg'}: extensor phase (black) / flexor phase (white)", fontsize=8, loc="left")
        elif kind == "other":
            n = len(other)
            for k, key in enumerate(other):
                a = _arr(trace, key)[w]
                lo, hi = float(np.nanmin(a)), float(np.nanmax(a))
                scale = (hi - lo) if hi > lo else 1.0
                base = (n - 1 - k) * 1.2
                ax.plot(time[w], base + (a - lo) / scale, lw=0.9, color=f"C{k % 10}")
            ax.set_yticks([(n - 1 - k) * 1.2 + 0.5 for k in range(n)])
            ax.set_yticklabels([f"{k}" for k in other], fontsize=7)
            ax.set_ylim(-0.1, n * 1.2)
            ax.set_title("other outputs (each scaled to its own range)", fontsize=9, loc="left")
        else:
            _note(ax, "the trace holds no arrays to draw")
    axes[-1].set_xlabel("time (s)")
    axes[-1].set_xlim(t0, t1)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


# --------------------------------------------------------------------------
# Animation
# --------------------------------------------------------------------------


def _stick_gif(trace, time, t0, t1, path: Path, notes) -> Path | None:
    plt = _mpl()
    from matplotlib.animation import FuncAnimation, PillowWriter

    legs = [leg for leg in ("LH", "RH", "LF", "RF") if len(leg_points(trace, leg)) >= 2]
    if not legs:
        notes.append("animation skipped: the trace has no segment end points (<leg>.<point>.x/.z)")
        return None
    c0, c1 = _one_cycle(time, trace, legs[0], t0, t1)
    c0 = max(t0, c1 - 2 * (c1 - c0))  # two cycles
    idx = np.flatnonzero((time >= c0) & (time <= c1))
    frames = idx[np.linspace(0, idx.size - 1, min(60, idx.size)).round().astype(int)]
    chains = {leg: (np.stack([_arr(trace, f"{leg}.{p}.x") for p in leg_points(trace, leg)]),
                    np.stack([_arr(trace, f"{leg}.{p}.z") for p in leg_points(trace, leg)])) for leg in legs}
    allx = np.concatenate([X[:, idx].ravel() for X, _ in chains.values()])
    allz = np.concatenate([Z[:, idx].ravel() for _, Z in chains.values()])
    top = all(f"{leg}.{p}.y" in trace for leg in legs for p in leg_points(trace, leg))
    if top:
        ys = {leg: np.stack([_arr(trace, f"{leg}.{p}.y") for p in leg_points(trace, leg)]) for leg in legs}
        ally = np.concatenate([Y[:, idx].ravel() for Y in ys.values()])
        fig, (ax, axt) = plt.subplots(2, 1, figsize=(6, 5.6))
    else:
        fig, ax = plt.subplots(figsize=(6, 3))
    ax.set_xlim(np.nanmin(allx) - 0.05, np.nanmax(allx) + 0.05)
    ax.set_ylim(min(0.0, np.nanmin(allz)) - 0.02, np.nanmax(allz) + 0.05)
    ax.set_aspect("equal")
    ax.axhline(0.0, color="0.4", lw=0.8)
    lines = {leg: ax.plot([], [], "-o", ms=3, lw=2, label=leg, color=f"C{i}")[0] for i, leg in enumerate(legs)}
    label = ax.text(0.01, 0.95, "", transform=ax.transAxes, va="top", fontsize=8)
    ax.legend(fontsize=7, loc="upper right")
    tlines = {}
    if top:
        ax.set_title("side (x-z)", fontsize=8)
        axt.set_title("top (x-y)", fontsize=8)
        axt.set_xlim(ax.get_xlim())
        axt.set_ylim(np.nanmin(ally) - 0.05, np.nanmax(ally) + 0.05)
        axt.set_aspect("equal")
        tlines = {leg: axt.plot([], [], "-o", ms=3, lw=2, color=f"C{i}")[0] for i, leg in enumerate(legs)}
        (trunk_line,) = axt.plot([], [], "-", lw=5, color="0.5")

    def draw(i):
        for leg, (X, Z) in chains.items():
            lines[leg].set_data(X[:, i], Z[:, i])
            if top:
                tlines[leg].set_data(X[:, i], ys[leg][:, i])
        if top:  # the trunk between the girdles' first joints
            firsts = [(chains[leg][0][0, i], ys[leg][0, i]) for leg in legs]
            trunk_line.set_data([p[0] for p in firsts], [p[1] for p in firsts])
        label.set_text(f"t = {time[i]:.2f} s")
        return list(lines.values()) + list(tlines.values()) + [label]

    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    try:
        dt = float(np.median(np.diff(time[frames]))) if frames.size > 1 else 0.04
        with atomic_path(path, suffix=".gif") as tmp:
            anim.save(tmp, writer=PillowWriter(fps=max(1, min(50, round(1.0 / max(dt, 1e-3))))))
    finally:
        plt.close(fig)
    return path


# --------------------------------------------------------------------------


def plot_trace(
    trace: Mapping[str, Any],
    out_dir: str | os.PathLike,
    *,
    stem: str = "fig6",
    formats: Sequence[str] = ("png", "svg"),
    settle: float = 2.0,
    window: float | None = 4.0,
    gif: bool = False,
    title: str | None = None,
    footfall: bool = False,
) -> PlotResult:
    """Draw the figures of ``trace`` into ``out_dir`` (see the module doc).

    ``window`` is the span of time drawn (the last seconds of the run, after
    ``settle`` when the run is long enough); None draws everything after it.
    """
    if "time" not in trace:
        raise ValueError("trace has no 'time' array")
    time = np.asarray(trace["time"], dtype=float).reshape(-1)
    if time.size < 2:
        raise ValueError("trace has fewer than two samples")
    out = Path(out_dir)
    res = PlotResult()
    t0, t1 = _window(time, settle, window)
    plt = _mpl()
    body = has_body(trace)
    fig = (_body_figure if body else _neuron_figure)(trace, time, t0, t1, title, res.notes)
    try:
        for fmt in formats:
            res.files.append(_atomic_savefig(fig, out / f"{stem}.{fmt}", dpi=130))
    finally:
        plt.close(fig)
    if body and footfall:
        p = _footfall_figure(trace, time, settle, out / f"{stem}_footfall.png", res.notes)
        if p is not None:
            res.files.append(p)
    if gif:
        if body:
            p = _stick_gif(trace, time, t0, t1, out / f"{stem}_stick.gif", res.notes)
            if p is not None:
                res.files.append(p)
        else:
            res.notes.append("animation skipped: a bodyless trace has no stick figure")
    return res


def _footfall_figure(trace, time, settle, path: Path, notes, strides: int = 4) -> Path | None:
    """The footfall (Hildebrand) diagram of the last ``strides`` complete strides of the
    reference leg: each leg's stance as a bar, time in cycles of the reference leg, each stride
    labelled with Danner et al.'s class (when four legs) and its phases."""
    from .analysis import analyze

    legs = [leg for leg in ("LH", "LF", "RF", "RH") if f"{leg}.contact" in trace]
    if len(legs) < 2:
        return None
    s = analyze(trace, settle=settle)
    ref = s.phase_reference
    if ref is None or ref not in s.legs or len(s.legs[ref].touchdowns) < 2:
        notes.append("footfall diagram skipped: fewer than two touchdowns of the reference leg")
        return None
    R = list(s.legs[ref].touchdowns)
    k1 = len(R) - 1
    k0 = max(0, k1 - strides)
    a, b = R[k0], R[k1]
    plt = _mpl()
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(legs) + 1.4))

    def cyc(t):  # time to cycles of the reference leg (piecewise linear over its strides)
        return np.interp(t, R, np.arange(len(R), dtype=float)) - k0

    for row, leg in enumerate(legs):
        y = len(legs) - 1 - row
        for st, en in _stance_intervals(time, _arr(trace, f"{leg}.contact")):
            if en < a or st > b:
                continue
            x0, x1 = cyc(max(st, a)), cyc(min(en, b))
            ax.broken_barh([(x0, x1 - x0)], (y + 0.15, 0.7), facecolors=f"C{row}")
    by_t = {round(st.t, 9): st for st in s.strides}
    for k in range(k0, k1):
        ax.axvline(k - k0, color="0.6", lw=0.6)
        st = by_t.get(round(R[k], 9))
        if st is not None:
            txt = st.gait + ("" if st.lr is None else f"\nLR {st.lr:.2f}") + \
                ("" if st.fh is None else f" FH {st.fh:.2f}") + ("" if st.diag is None else f" D {st.diag:.2f}")
            ax.text(k - k0 + 0.5, len(legs) + 0.05, txt, ha="center", va="bottom", fontsize=7)
    ax.set_yticks([len(legs) - 1 - r + 0.5 for r in range(len(legs))])
    ax.set_yticklabels(legs)
    ax.set_ylim(0, len(legs) + 0.9)
    ax.set_xlim(0, k1 - k0)
    ax.set_xlabel(f"time (cycles of {ref}, touchdown to touchdown)")
    order = f"; footfall order {s.footfall_order}" if s.footfall_order else ""
    ax.set_title(f"footfall diagram: stance bars{order}", fontsize=9)
    fig.tight_layout()
    try:
        return _atomic_savefig(fig, path, dpi=130)
    finally:
        plt.close(fig)
