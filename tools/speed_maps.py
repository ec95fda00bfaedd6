"""Tables and figures of docs/speed.md from the two `npgc sweep` results (issue 11).

    npgc sweep examples/sweeps/speed_hindlegs.yaml -j 1 --out runs/speed-hindlegs
    npgc sweep examples/sweeps/speed_forelegs.yaml -j 1 --out runs/speed-forelegs
    .venv/bin/python tools/speed_maps.py [--hind DIR] [--fore DIR] [--img docs/img]

A run walks steadily when it does not fall, has at least 4 cycles per leg, a period CV below 5 %
and a left-right phase within 0.5 +- 0.1 (issue 11). For the forelegs the paper's rule sets the
push at each speed to the hind legs' steady reaction force at that speed; the hind support is a
viscous damper (support_damping, hindlegs.yaml), so that force is support_damping x speed. At each
fore drive the push is where the sweep's push grid crosses push = support_damping x speed (linear
interpolation between the two grid pushes that bracket it; every metric interpolated alike).
Above fore drive RAMP_FROM (2.5) the forelegs sit down within 2 s when started at the drive (a
start transient, docs/speed.md): the runs by the rule there start at RAMP_FROM and ramp the drive
to its value over 3-8 s (a scenario event), 20 s, measured over 10-20 s.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
HIND_DAMPING = 1.8  # N*s/m, circuits/scenarios/hindlegs.yaml support_damping
RAMP_FROM = 2.5  # fore drives above it are reached by a ramp from it (docs/speed.md)
RAMP = (3.0, 8.0, 20.0, 10.0)  # the ramp's start and end, the run's duration and its settle, s
COLS = ["speed_mean", "cycle_period", "stance_duration", "swing_duration", "duty_factor",
        "cycle_period_cv", "phase_left_right"]


def steady(r) -> bool:
    return (not bool(r["fell"]) and r["status"] == "ok" and r["cycles"] >= 4 and r["cycle_period_cv"] < 0.05
            and abs(r["phase_left_right"] - 0.5) <= 0.1)


def load(d: Path) -> pd.DataFrame:
    df = pd.read_parquet(d / "results.parquet")
    df["steady"] = [steady(r) for _, r in df.iterrows()]
    return df


def fore_by_rule(df: pd.DataFrame) -> pd.DataFrame:
    """One row per fore drive: the metrics at the push where push = HIND_DAMPING x speed."""
    rows = []
    for drv, g in df.groupby("fore_drive"):
        g = g.sort_values("push")
        f = (HIND_DAMPING * g["speed_mean"] - g["push"]).to_numpy()
        for i in range(len(g) - 1):
            if f[i] >= 0 > f[i + 1] or f[i] > 0 >= f[i + 1]:
                a, b = g.iloc[i], g.iloc[i + 1]
                w = f[i] / (f[i] - f[i + 1])
                row = {"fore_drive": drv, "push": (1 - w) * a["push"] + w * b["push"],
                       "steady": bool(a["steady"] and b["steady"])}
                for c in COLS:
                    row[c] = (1 - w) * a[c] + w * b[c]
                rows.append(row)
                break
        else:
            rows.append({"fore_drive": drv, "push": np.nan, "steady": False, **{c: np.nan for c in COLS}})
    return pd.DataFrame(rows)


def _checked(name: str):
    """circuits/<name>.circuit checked against the cat's body, and its compiled kernel."""
    from npgdsl.body.bind import body_checker
    from npgdsl.frontend import check_files
    from npgdsl.run import compile_model

    res = check_files([str(ROOT / f"circuits/{name}.circuit")],
                      body_checker=body_checker(str(ROOT / "circuits/bodies/cat.yaml")))
    if not res.ok:
        raise SystemExit(f"circuits/{name}.circuit does not check")
    return res, compile_model(res.models[0])


def rerun_by_rule(est: pd.DataFrame, iterations: int = 3) -> pd.DataFrame:
    """The forelegs run again at each drive, starting from the interpolated push, with the push set
    to HIND_DAMPING x the speed of the previous run (``iterations`` runs; the last one reported)."""
    from npgdsl.analysis import analyze
    from npgdsl.body.sim import run_circuit
    from npgdsl.events import parse_event_text

    res, comp = _checked("forelegs")
    rows = []
    last = 1.0
    for _, e in est.sort_values("fore_drive").iterrows():
        drive = float(e["fore_drive"])
        push = e["push"] if not pd.isna(e["push"]) else last  # no crossing on the grid: the drive below's push
        ramp = drive > RAMP_FROM
        t0, t1, dur, settle = RAMP if ramp else (None, None, None, 2.0)
        for _i in range(iterations):
            if ramp:
                ev = parse_event_text(f"ramp param=fore_drive from={t0}s to={t1}s value={drive}")
                r, _ = run_circuit(res.models[0], "forelegs", sets=[f"push={push}N"], overrides={"fore_drive": RAMP_FROM},
                                   compiled=comp, neurons=("LF.npg", "RF.npg"), duration=dur, events=(ev,))
            else:
                r, _ = run_circuit(res.models[0], "forelegs", sets=[f"push={push}N"], overrides={"fore_drive": drive},
                                   compiled=comp, neurons=("LF.npg", "RF.npg"))
            s = analyze(r.trace, settle=settle)
            used, push = push, HIND_DAMPING * (s.speed_mean or 0.0)
        last = push if s.speed_mean else last
        legs = [g for g in s.legs.values() if g.cycles > 0]
        m = (lambda f: float(np.mean([getattr(g, f) for g in legs])) if legs else np.nan)  # noqa: E731
        row = {"fore_drive": drive, "push": used, "start": f"ramp from {RAMP_FROM:g}" if ramp else "at the drive",
               "speed_mean": s.speed_mean,
               "cycle_period": m("cycle_period"), "stance_duration": m("stance_duration"),
               "swing_duration": m("swing_duration"), "duty_factor": m("duty_factor"),
               "cycle_period_cv": float(max(g.cycle_period_cv for g in legs)) if legs else np.nan,
               "phase_left_right": s.phase_left_right, "fell": s.fell, "status": r.status,
               "cycles": min((g.cycles for g in s.legs.values()), default=0)}
        npg = s.npg.get("LF.npg") if isinstance(s.npg, dict) else None
        row["npg_extensor"] = getattr(npg, "extensor_duration", np.nan) if npg is not None else np.nan
        row["npg_flexor"] = getattr(npg, "flexor_duration", np.nan) if npg is not None else np.nan
        # the run is at the rule when its push is within 5 % of HIND_DAMPING x its own speed
        row["rule"] = used / (HIND_DAMPING * s.speed_mean) if s.speed_mean else np.nan
        row["steady"] = steady(row) and abs(row["rule"] - 1) < 0.05
        rows.append(row)
    return pd.DataFrame(rows)


def hind_npg(drives) -> pd.DataFrame:
    """The hind legs' NPG phases (LH, seconds 2-12) at each drive: a run of hindlegs each."""
    from npgdsl.analysis import analyze
    from npgdsl.body.sim import run_circuit

    res, comp = _checked("hindlegs")
    rows = []
    for d in drives:
        r, _ = run_circuit(res.models[0], "hindlegs", overrides={"hind_drive": d}, compiled=comp,
                           neurons=("LH.npg", "RH.npg"))
        npg = analyze(r.trace, settle=2.0).npg.get("LH.npg")
        rows.append({"hind_drive": d, "npg_extensor": getattr(npg, "extensor_duration", np.nan),
                     "npg_flexor": getattr(npg, "flexor_duration", np.nan)})
    return pd.DataFrame(rows)


def table(df: pd.DataFrame, drive: str, extra=()) -> str:
    head = [drive, *extra, "speed (m/s)", "period (s)", "stance (s)", "swing (s)", "duty", "period CV", "L-R phase",
            "steady"]
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for _, r in df.iterrows():
        cells = [f"{r[drive]:g}", *(f"{r[e]:.3f}" for e in extra)]
        cells += [("-" if pd.isna(r[c]) else f"{r[c]:.3f}") for c in COLS]
        cells.append("yes" if r["steady"] else "no")
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out)


def plot(df: pd.DataFrame, drive: str, title: str, path: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = df[df["steady"]]
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    ax[0].plot(ok[drive], ok["speed_mean"], "o-k")
    ax[0].set_xlabel(f"drive ({drive})")
    ax[0].set_ylabel("speed (m/s)")
    for x, xl, a in ((drive, f"drive ({drive})", ax[1]), ("speed_mean", "speed (m/s)", ax[2])):
        for c, lab, st in (("cycle_period", "period", "o-k"), ("stance_duration", "stance", "s-C0"),
                           ("swing_duration", "swing", "^-C3")):
            a.plot(ok[x], ok[c], st, label=lab)
        a.set_xlabel(xl)
        a.set_ylabel("s")
        a2 = a.twinx()
        a2.plot(ok[x], ok["duty_factor"], "d--C2", label="duty")
        a2.set_ylabel("duty")
        a2.set_ylim(0.4, 0.8)
        if a is ax[2]:
            h1, l1 = a.get_legend_handles_labels()
            h2, l2 = a2.get_legend_handles_labels()
            a.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper right")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hind", default=str(ROOT / "runs/speed-hindlegs"))
    ap.add_argument("--fore", default=str(ROOT / "runs/speed-forelegs"))
    ap.add_argument("--img", default=str(ROOT / "docs/img"))
    a = ap.parse_args()
    img = Path(a.img)
    h = load(Path(a.hind)).sort_values("hind_drive")
    print("## hindlegs\n")
    print(table(h, "hind_drive"))
    plot(h, "hind_drive", "hindlegs: speed and timing against the PFCM drive (steady walks)", img / "speed_hindlegs.png")
    hn = hind_npg(h[h["steady"]]["hind_drive"].tolist()).merge(h[["hind_drive", "speed_mean"]], on="hind_drive")
    print("\n| hind_drive | speed (m/s) | NPG extensor (s) | NPG flexor (s) |\n|---|---|---|---|")
    for _, r in hn.iterrows():
        print(f"| {r['hind_drive']:g} | {r['speed_mean']:.3f} | {r['npg_extensor']:.3f} | {r['npg_flexor']:.3f} |")
    fd = load(Path(a.fore))
    f = fore_by_rule(fd).sort_values("fore_drive")
    print("\n## forelegs, push = hind reaction force at the speed (interpolated on the grid)\n")
    print(table(f, "fore_drive", extra=("push",)))
    fr = rerun_by_rule(f)
    print("\n## forelegs, rerun at push = 1.8 N*s/m x the speed of the run before (rule: push / (1.8 N*s/m x "
          "speed); steady needs it within 5 % of 1)\n")
    print(table(fr, "fore_drive", extra=("push", "rule")))
    print(f"\n(drives above {RAMP_FROM:g}: started at {RAMP_FROM:g} and ramped over {RAMP[0]:g}-{RAMP[1]:g} s, "
          f"{RAMP[2]:g} s runs measured after {RAMP[3]:g} s)")
    print("\n| fore_drive | NPG extensor (s) | NPG flexor (s) |\n|---|---|---|")
    for _, r in fr.iterrows():
        print(f"| {r['fore_drive']:g} | {r['npg_extensor']:.3f} | {r['npg_flexor']:.3f} |")
    plot(fr, "fore_drive", "forelegs (push = 1.8 N*s/m x speed): speed and timing against the PFCM drive",
         img / "speed_forelegs.png")
    print("\n## forelegs, whole grid\n")
    print(table(fd.sort_values(["fore_drive", "push"]), "fore_drive", extra=("push",)))


if __name__ == "__main__":
    main()
