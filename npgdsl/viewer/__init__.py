"""``npgc view``: a body run replayed in 3D in one self-contained HTML file.

The page is three.js (the npm package ``three``, its minified ES-module build shipped
in ``vendor/three/``, inlined) plus :file:`viewer.js`; the run's data is a JSON block
of the same page, so it opens from disk with no network.

What is drawn comes from the trace and the body file, never from a second forward
kinematics: each leg's joint and toe positions in the trunk's frame are
:func:`npgdsl.body.kinematics.stick_points` of the recorded joint angles with the trunk
at the origin (every leg joint turns about the trunk's +y, so a leg stays in its
parasagittal plane at the lateral offset of its joints), and the page places the trunk
in the world with the recorded trunk pose: ``trunk.x``/``trunk.z``/``trunk.pitch`` on a
support root; ``trunk.y`` and the orientation quaternion ``trunk.qw``/``qx``/``qy``/``qz``
on the free root. Segment lengths, radii, the trunk box and the support come from the
body file and scenario the run recorded (``body_file``, ``scenario_file``,
``body_values`` of the trace's metadata).

Codes: V001 a trace that is not a body run (or whose body cannot be found, or that lacks a
leg's joint angle), V002 a
``--signals`` glob that matches nothing, V003 a free-body trace without the 3D pose
(written before ``trunk.y`` and the quaternion were recorded).
"""
from __future__ import annotations

import base64
import fnmatch
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import UserError
from ..resources import data_dir

__all__ = ["ViewData", "view_data", "render_html", "write_view", "THREE_VERSION", "DEFAULT_RATE"]

THREE_VERSION = "0.170.0"  # vendor/three/ (npm pack three@0.170.0)
DEFAULT_RATE = 100.0  # frames per simulated second kept in the page (the trace has 1000)
_HERE = Path(__file__).resolve().parent
_POSE_FREE = ("trunk.y", "trunk.qw", "trunk.qx", "trunk.qy", "trunk.qz")


@dataclass
class ViewData:
    data: dict  # the page's JSON
    signals: list[str]
    frames: int


def _scenario_of(meta: dict, where: str):
    """The run's scenario (its file if it still exists, else the built-in of that name),
    with the body values the run overrode."""
    from ..body.scenario import load_scenario

    name = meta.get("scenario")
    if not name:
        raise UserError("V001", f"{where}: not a body run (no scenario in the trace's metadata)",
                        "`npgc view` shows traces of the body scenarios: npgc sim hindlegs|forelegs|free")
    f = meta.get("scenario_file")
    src = f if f and Path(f).is_file() else name
    try:
        sc = load_scenario(src)
    except UserError as e:
        raise UserError("V001", f"{where}: the run's scenario '{name}' cannot be loaded: {e.message}",
                        "the scenario file the run used must exist, or the run must be of a built-in scenario") from None
    bf = meta.get("body_file")
    if bf and Path(bf).resolve() != Path(sc.body.path).resolve() and Path(bf).is_file():
        import dataclasses

        from ..body.schema import load_body

        sc = dataclasses.replace(sc, body=load_body(bf))
    values = meta.get("body_values") or {}
    return sc.with_values(values) if values else sc


def _match(globs: Sequence[str], keys: Sequence[str], where: str) -> list[str]:
    out: list[str] = []
    for g in globs:
        hit = [k for k in keys if fnmatch.fnmatchcase(k, g)]
        if not hit:
            from ..io.yamlsrc import suggest

            # a near key (glob characters dropped), else examples of what a glob looks like
            hint = suggest(g.replace("*", "").replace("?", ""), keys) if not any(c in g for c in "*?[") else None
            if not hint or hint.startswith("expected"):
                hint = "a glob over the trace's keys, e.g. 'LH.mn.*', '*.IP.activation', 'RH.npg.*.H'"
            raise UserError("V002", f"{where}: --signals {g!r} matches no signal of the trace", hint)
        out += [k for k in hit if k not in out]
    return out


def _split_globs(signals) -> list[str]:
    return [g.strip() for s in (signals or ()) for g in str(s).split(",") if g.strip()]


def view_data(trace, where: str = "trace", signals: Sequence[str] | None = None,
              rate: float = DEFAULT_RATE) -> ViewData:
    """The page's data from a :class:`~npgdsl.io.trace.Trace`: trunk pose, leg points in the
    trunk frame, contacts, the chosen signals, every ``1/rate`` s of simulated time."""
    from ..body.kinematics import is_planar, leg_points_3d, leg_segments, stick_points

    meta = trace.meta
    if "trunk.x" not in trace or "trunk.pitch" not in trace:
        raise UserError("V001", f"{where}: not a body run (no trunk pose in the trace)",
                        "`npgc view` shows traces of the body scenarios: npgc sim hindlegs|forelegs|free")
    sc = _scenario_of(meta, where)
    body = sc.body
    legs = [body.legs[n] for n in sc.legs]
    t = np.asarray(trace.time, dtype=float)
    n = len(t)
    if n < 2:
        raise UserError("V001", f"{where}: the trace has {n} sample(s); a replay needs two or more")
    rec = float(meta.get("record_dt") or (t[1] - t[0]))
    stride = max(1, int(round(1.0 / (rate * rec)))) if rate > 0 else 1
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)

    def col(k):
        return np.asarray(trace[k], dtype=float)[idx]

    # the legs in the trunk's frame: the project's kinematics with the trunk at the origin
    zeros = np.zeros(n)
    local = {"trunk.x": zeros, "trunk.z": zeros, "trunk.pitch": zeros}
    for leg in legs:
        for jt in leg.joints:
            k = f"{jt.name}.angle"
            if k not in trace:
                raise UserError("V001", f"{where}: the trace has no {k} (leg {leg.name} of scenario '{sc.name}')")
            local[k] = np.asarray(trace[k], dtype=float)
    pts = stick_points(local, [leg for leg in legs if is_planar(leg)])
    legs_out = []
    for leg in legs:
        names = [jt.short for jt in leg.joints] + ["toe"]
        if is_planar(leg):  # the sagittal chain; each point's y is the joints' fixed offsets
            ys = np.cumsum([jt.offset[1] for jt in leg.joints]).tolist()
            ys.append(ys[-1])
            xs = [_r(pts[f"{leg.name}.{p}.x"][idx]) for p in names]
            zs = [_r(pts[f"{leg.name}.{p}.z"][idx]) for p in names]
        else:  # a 3D chain (abduction joints, pitched girdle frames): y changes frame by frame
            chain = dict(leg_points_3d(local, leg, n))
            xs = [_r(chain[p][idx, 0]) for p in names]
            ys = [_r(chain[p][idx, 1]) for p in names]
            zs = [_r(chain[p][idx, 2]) for p in names]
        foot = next((f for f in leg.feet), None)
        ck = f"{leg.name}.contact"
        legs_out.append({
            "name": leg.name,
            "points": names,
            "y": ys,
            "x": xs,
            "z": zs,
            "radius": [s.radius for s in leg_segments(leg)],
            "length": [s.length for s in leg_segments(leg)],
            "foot": foot.name if foot else None,
            "contact": (col(ck) > 0.5).astype(int).tolist() if ck in trace else None,
        })
    if sc.root == "support":
        p = col("trunk.pitch")
        pose = {"x": _r(col("trunk.x")), "y": [0.0] * len(idx), "z": _r(col("trunk.z")),
                "qw": _r(np.cos(p / 2), 6), "qx": [0.0] * len(idx), "qy": _r(np.sin(p / 2), 6),
                "qz": [0.0] * len(idx)}
        sup = body.supports[sc.support]
        support = {"girdle": sup.at, "x": _r(col("support.x")) if "support.x" in trace else None,
                   "height": float((meta.get("params") or {}).get("support_height", sc.params.get("support_height", 0.0)))}
    else:
        missing = [k for k in _POSE_FREE if k not in trace]
        if missing:
            raise UserError("V003", f"{where}: a free-body trace without its 3D pose ({', '.join(missing)})",
                            "run it again with this npgdsl (`npgc sim free ...`): it records trunk.y and the "
                            "trunk's orientation quaternion")
        pose = {"x": _r(col("trunk.x")), "y": _r(col("trunk.y")), "z": _r(col("trunk.z")),
                **{k: _r(col(f"trunk.{k}"), 6) for k in ("qw", "qx", "qy", "qz")}}
        support = None
    keys = [k for k in trace.keys() if k != "time"]
    globs = _split_globs(signals)
    if not globs:
        first = legs[0].name
        globs = [f"{first}.mn.*"] if any(k.startswith(f"{first}.mn.") for k in keys) else [f"{first}.*.activation"]
    chosen = _match(globs, keys, where)
    sig = []
    for k in chosen:
        v = np.asarray(trace[k], dtype=float)[idx]
        fin = v[np.isfinite(v)]
        sig.append({"name": k, "v": _r(v, 5), "min": float(fin.min()) if fin.size else 0.0,
                    "max": float(fin.max()) if fin.size else 0.0})
    data = {
        "title": f"{meta['circuit']} on {sc.name}" if meta.get("circuit") else sc.name,
        "scenario": sc.name, "root": sc.root, "status": meta.get("status", "ok"),
        "t": _r(t[idx], 6),
        "trunk": {"size": list(body.trunk.size), "pose": pose},
        "legs": legs_out,
        "support": support,
        "ground": {"size": list(body.ground.size)},
        "signals": sig,
    }
    return ViewData(data, chosen, len(idx))


def _r(a, nd: int = 5) -> list:
    a = np.asarray(a, dtype=float)
    return [None if not math.isfinite(x) else x for x in np.round(a, nd).tolist()]


def _vendor(name: str) -> str:
    return (data_dir("vendor") / "three" / name).read_text(encoding="utf-8")


def _data_url(js: str) -> str:
    return "data:text/javascript;base64," + base64.b64encode(js.encode("utf-8")).decode("ascii")


def _json_script(obj) -> str:
    # inside <script type="application/json">: no "</" may close the element early
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def render_html(vd: ViewData) -> str:
    """The page: the template with three.js (as import-map data URLs), the viewer and the data."""
    page = (_HERE / "page.html").read_text(encoding="utf-8")
    imports = {"three": _data_url(_vendor("three.module.min.js")),
               "three/addons/controls/OrbitControls.js": _data_url(_vendor("OrbitControls.js"))}
    repl = {
        "{{TITLE}}": _html_escape(vd.data["title"] or "npgc view"),
        "{{IMPORTMAP}}": json.dumps({"imports": imports}).replace("</", "<\\/"),
        "{{DATA}}": _json_script(vd.data),
        "{{VIEWER}}": (_HERE / "viewer.js").read_text(encoding="utf-8").replace("</script", "<\\/script"),
        "{{THREE_LICENSE}}": _html_escape(_vendor("LICENSE")).replace("--", "- -"),
        "{{THREE_VERSION}}": THREE_VERSION,
    }
    for k, v in repl.items():
        page = page.replace(k, v)
    return page


def _html_escape(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def write_view(trace_path: str | Path, out: str | Path, signals: Sequence[str] | None = None,
               rate: float = DEFAULT_RATE) -> tuple[Path, ViewData]:
    """Read a trace, write its page to ``out`` (atomically). Returns (path, data)."""
    from ..io.atomic import atomic_write_text
    from ..io.trace import read_npz

    try:
        tr = read_npz(trace_path)
    except (OSError, ValueError) as e:
        raise UserError("E091", f"{trace_path} is not a readable trace (.npz): {e}",
                        "traces are written by `npgc sim`; numpy.load must open them") from None
    vd = view_data(tr, str(trace_path), signals, rate)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out, render_html(vd))
    return out, vd
