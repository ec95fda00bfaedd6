"""`npgc view`: the page in a real browser (headless Chromium over the DevTools protocol), and
the poses it draws against DART's own body positions.

The browser part loads the page of a hindlegs run and of a free run from disk and checks:
no console error, no exception, nothing fetched but the page itself (file:) and its inlined
data: modules; a frame drawn at two slider positions differs (canvas pixels); moving the
slider (real mouse clicks on it) moves the trace panel's cursor. Without /usr/bin/chromium it
skips, unless NPGDSL_REQUIRE_BROWSER or CI is set (.ci/run sets it and installs chromium).
"""
from __future__ import annotations

import base64
import io
import itertools
import json
import os
import re
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = shutil.which("chromium") or ("/usr/bin/chromium" if Path("/usr/bin/chromium").exists() else None)
REQUIRED = bool(os.environ.get("NPGDSL_REQUIRE_BROWSER") or os.environ.get("CI"))
FLAGS = ["--headless", "--no-sandbox", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--hide-scrollbars", "--mute-audio", "--no-first-run", "--no-default-browser-check",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=800,560", "--remote-debugging-port=0"]


# ------------------------------------------------------------------ runs and pages


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A short hindlegs walk (the controller in the loop) and a free cat that tips over."""
    from npgdsl.body.bind import body_checker
    from npgdsl.body.scenario import load_scenario
    from npgdsl.body.sim import run_circuit, run_open_loop, write_trace
    from npgdsl.frontend import check_files

    d = tmp_path_factory.mktemp("view")
    sc = load_scenario("hindlegs")
    res = check_files([str(ROOT / "circuits" / "hindlegs.circuit")], body_checker=body_checker(sc.body, sc.legs))
    hind, _ = run_circuit(res.models[0], sc, duration=1.5, neurons=("LH.mn", "RH.mn"))
    assert hind.status == "ok"
    # one-sided excitations: the free cat rolls over sideways (as tests/test_body_loop.py)
    free = run_open_loop("free", {"LH.VL": 0.3, "LF.T": 0.3, "*.Sol": 0.2, "RH.AB": 0.1}, duration=0.6)
    # the whole cat (abduction joints, two-sphere paws), pushed sideways by its abductors
    cat = run_open_loop("cat", {"*.ABD": 0.4, "LH.ADD": 0.05, "*.Sol": 0.2}, duration=0.5)
    return {"dir": d, "hindlegs": write_trace(d / "hindlegs.npz", hind), "free": write_trace(d / "free.npz", free),
            "free_result": free, "cat": write_trace(d / "cat.npz", cat)}


def _npgc(*args):
    from npgdsl.cli import main

    return main([str(a) for a in args])


@pytest.fixture(scope="module")
def pages(runs):
    d = runs["dir"]
    assert _npgc("view", runs["hindlegs"], "-o", d / "hindlegs.html", "--signals", "LH.mn.*",
                 "--signals", "LH.IP.activation,LH.contact") == 0
    assert _npgc("view", runs["free"], "-o", d / "free.html") == 0
    assert _npgc("view", runs["cat"], "-o", d / "cat.html") == 0
    return {"hindlegs": d / "hindlegs.html", "free": d / "free.html", "cat": d / "cat.html"}


# ------------------------------------------------------------------ the poses (no browser)


def _rotate(q, v):
    """Rotate vectors v (n, 3) by unit quaternions q = (w, x, y, z) (n, 4)."""
    w, u = q[:, :1], q[:, 1:]
    return v + 2 * np.cross(u, np.cross(u, v) + w * v)


def _world_points(data, leg):
    """World positions (frames, points, 3) of a leg's joints and toe as the page places them."""
    P = data["trunk"]["pose"]
    q = np.array([P["qw"], P["qx"], P["qy"], P["qz"]]).T
    t = np.array([P["x"], P["y"], P["z"]]).T
    L = next(l for l in data["legs"] if l["name"] == leg)
    out = []
    for k in range(len(L["points"])):
        y = np.array(L["y"][k]) if isinstance(L["y"][k], list) else np.full(len(t), L["y"][k])
        local = np.stack([np.array(L["x"][k]), y, np.array(L["z"][k])], axis=1)
        out.append(t + _rotate(q, local))
    return np.stack(out, axis=1)


def test_support_poses_are_the_traces_stick_points(runs):
    """On a support the page's joints and toes are the trace's own world positions (the
    sagittal kinematics of the run), every frame kept."""
    from npgdsl.io.trace import read_npz
    from npgdsl.viewer import view_data

    tr = read_npz(runs["hindlegs"])
    vd = view_data(tr, rate=1000)  # every recorded row
    assert vd.frames == len(tr.time)
    for leg in ("LH", "RH"):
        W = _world_points(vd.data, leg)
        for k, p in enumerate(("hip", "knee", "ankle", "toe")):
            assert np.max(np.abs(W[:, k, 0] - tr[f"{leg}.{p}.x"])) < 2e-4, (leg, p)
            assert np.max(np.abs(W[:, k, 2] - tr[f"{leg}.{p}.z"])) < 2e-4, (leg, p)
        lat = W[:, :, 1]
        assert np.all(np.sign(lat) == (1 if leg == "LH" else -1))  # LH on the left (+y)
    # the page's contact flags are the trace's
    L = next(l for l in vd.data["legs"] if l["name"] == "LH")
    assert L["contact"] == (tr["LH.contact"] > 0.5).astype(int).tolist() and 0 < sum(L["contact"]) < len(L["contact"])


@pytest.mark.parametrize("name", ["free", "cat"])
def test_free_poses_match_dart_in_3d(runs, name):
    """The free cat rolls over (about 2 rad), the whole cat (abduction joints) spreads its
    legs: the page's toes, from the recorded trunk pose and the trunk-frame legs, are where
    DART puts the feet for the recorded state."""
    from npgdsl.body import sim as S
    from npgdsl.body.scenario import load_scenario
    from npgdsl.body.world import build_world
    from npgdsl.io.trace import read_npz
    from npgdsl.viewer import view_data

    tr = read_npz(runs[name])
    if name == "free":
        assert np.max(np.abs(tr["trunk.roll"])) > 0.5
    else:  # the legs move sideways: the page's y changes frame by frame
        assert np.ptp(tr["LH.abduction.angle"]) > 0.05
        L = next(l for l in view_data(tr, rate=1000).data["legs"] if l["name"] == "LH")
        assert isinstance(L["y"][-1], list) and np.ptp(L["y"][-1]) > 0.005
    vd = view_data(tr, rate=1000)
    bw = build_world(load_scenario(name))
    skel = bw.skel
    rows = np.linspace(0, len(tr.time) - 1, 12).astype(int)
    worst = 0.0
    for i in rows:
        qw, qx, qy, qz = (tr[f"trunk.{c}"][i] for c in ("qw", "qx", "qy", "qz"))
        th = 2 * np.arctan2(np.linalg.norm([qx, qy, qz]), qw)
        axis = np.array([qx, qy, qz]) / max(np.linalg.norm([qx, qy, qz]), 1e-300)
        q = skel.getPositions()
        q[0:3] = axis * th
        q[3:6] = [tr["trunk.x"][i], tr["trunk.y"][i], tr["trunk.z"][i]]
        for name, d in bw.dof.items():
            q[d] = tr[f"{name}.angle"][i]
        skel.setPositions(q)
        for f, bn in bw.feet:
            if name == "free":
                toe = np.asarray(S._toe(bn).getWorldTransform().translation())  # the toe sphere's centre
            else:  # a paw of two spheres, either side of the foot's end: the end itself
                foot = next(sg for sg in bw.scenario.body.legs[f.leg].segments if sg.name == bn.getName())
                toe = np.asarray(bn.getWorldTransform().multiply(np.array([0.0, 0.0, -foot.length])))
            page = _world_points(vd.data, f.leg)[i, -1]
            worst = max(worst, float(np.max(np.abs(page - toe))))
    assert worst < 3e-4, worst  # the page's data is rounded to 0.01 mm, quaternions to 1e-6


def test_bad_signals_glob_and_a_bodyless_trace_are_user_errors(runs, tmp_path, capsys):
    assert _npgc("view", runs["hindlegs"], "-o", tmp_path / "x.html", "--signals", "LH.mn.XX*") == 1
    err = capsys.readouterr().err
    assert "error[V002]" in err and "LH.mn.XX*" in err and "Traceback" not in err
    from npgdsl.io.trace import Trace, write_npz

    write_npz(tmp_path / "fictive.npz", Trace(np.arange(3.0), {"npg.H": np.zeros(3)}, {"circuit": "Fictive"}))
    assert _npgc("view", tmp_path / "fictive.npz", "-o", tmp_path / "y.html") == 1
    assert "error[V001]" in capsys.readouterr().err
    assert not (tmp_path / "x.html").exists() and not (tmp_path / "y.html").exists()


def test_page_is_self_contained(pages):
    html = pages["hindlegs"].read_text()
    assert "three.js 0.170.0" in html and "Copyright" in html  # the licence travels with the code
    srcs = re.findall(r"""(?:src|href)\s*=\s*["']([^"']+)""", html)
    assert srcs == [], srcs  # no external script, style sheet or image
    imap = json.loads(re.search(r'<script type="importmap">(.*?)</script>', html, re.S).group(1))
    assert set(imap["imports"]) == {"three", "three/addons/controls/OrbitControls.js"}
    assert all(u.startswith("data:text/javascript;base64,") for u in imap["imports"].values())
    three = base64.b64decode(imap["imports"]["three"].split(",", 1)[1]).decode()
    assert three == (ROOT / "vendor" / "three" / "three.module.min.js").read_text()


# ------------------------------------------------------------------ the browser


class CDP:
    """A minimal DevTools-protocol client: one page target, commands and events."""

    def __init__(self, ws_url: str):
        import websocket  # websocket-client (test extra)

        self.ws = websocket.create_connection(ws_url, timeout=30, suppress_origin=True)
        self.ids = itertools.count(1)
        self.events: list[dict] = []

    def send(self, method: str, **params):
        i = next(self.ids)
        self.ws.send(json.dumps({"id": i, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == i:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def eval(self, expr: str):
        r = self.send("Runtime.evaluate", expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expr}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def wait(self, expr: str, timeout: float = 20.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self.eval(expr):
                return
            time.sleep(0.1)
        raise TimeoutError(expr)

    def close(self):
        self.ws.close()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    if CHROMIUM is None:
        if REQUIRED:
            pytest.fail("chromium is not installed (.ci/run installs Debian's `chromium` package)")
        pytest.skip("chromium is not installed (apt-get install chromium); CI installs it and runs this test")
    try:
        import websocket  # noqa: F401  (websocket-client, the test extra)
    except ImportError:
        if REQUIRED:
            pytest.fail("websocket-client is not installed (pip install -e .[test])")
        pytest.skip("websocket-client is not installed (the test extra: pip install websocket-client==1.9.2)")
    prof = tmp_path_factory.mktemp("chromium-profile")
    proc = subprocess.Popen([CHROMIUM, *FLAGS, f"--user-data-dir={prof}", "about:blank"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ws = None
    end = time.monotonic() + 30
    while time.monotonic() < end and ws is None:
        line = proc.stderr.readline()
        if not line and proc.poll() is not None:
            break
        m = re.search(r"DevTools listening on (ws://\S+)", line)
        ws = m.group(1) if m else None
    if ws is None:
        proc.kill()
        pytest.fail("chromium did not start its DevTools endpoint")
    port = re.match(r"ws://[^:/]+:(\d+)/", ws).group(1)
    yield {"proc": proc, "ws": ws, "port": port}
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()


def _open(browser, page: Path) -> CDP:
    top = CDP(browser["ws"])
    target = top.send("Target.createTarget", url="about:blank")["targetId"]
    top.close()
    c = CDP(f"ws://127.0.0.1:{browser['port']}/devtools/page/{target}")
    for dom in ("Runtime", "Log", "Network", "Page"):
        c.send(f"{dom}.enable")
    c.send("Page.navigate", url=page.as_uri())
    c.wait("document.body && document.body.dataset.ready === '1'")
    return c


def _problems(c: CDP) -> list[str]:
    c.eval("1")  # drain events that arrived meanwhile
    out = []
    for e in c.events:
        m, p = e["method"], e.get("params", {})
        if m == "Runtime.exceptionThrown":
            out.append(f"exception: {p['exceptionDetails'].get('exception', {}).get('description') or p['exceptionDetails']}")
        elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            out.append(f"console.{p['type']}: {[a.get('value', a.get('description')) for a in p.get('args', [])]}")
        elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
            out.append(f"log error: {p['entry'].get('text')} {p['entry'].get('url', '')}")
    return out


def _requests(c: CDP) -> list[str]:
    return [e["params"]["request"]["url"] for e in c.events if e["method"] == "Network.requestWillBeSent"]


def _pixels(c: CDP) -> np.ndarray:
    from matplotlib.image import imread

    url = c.eval("document.querySelector('#view canvas').toDataURL('image/png')")
    return imread(io.BytesIO(base64.b64decode(url.split(",", 1)[1])), format="png")[..., :3]


def _cursor_x(c: CDP) -> float:
    return float(c.eval("document.getElementById('cursor').getAttribute('x1')"))


def _click_slider(c: CDP, fraction: float) -> None:
    r = c.eval("(() => { const b = document.getElementById('slider').getBoundingClientRect();"
               " return [b.left, b.top, b.width, b.height]; })()")
    x, y = r[0] + 8 + fraction * (r[2] - 16), r[1] + r[3] / 2  # the thumb's centre spans the track minus its width
    for kind in ("mousePressed", "mouseReleased"):
        c.send("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)


def test_hindlegs_page_in_chromium(browser, pages):
    c = _open(browser, pages["hindlegs"])
    try:
        assert _problems(c) == []
        reqs = _requests(c)
        assert reqs and all(u.startswith(("file:", "data:")) for u in reqs), reqs  # nothing from the network
        assert c.eval("npgcView.signals") == ["LH.mn.IP", "LH.mn.AB", "LH.mn.PB", "LH.mn.VL", "LH.mn.Gas",
                                              "LH.mn.Sol", "LH.mn.TA", "LH.IP.activation", "LH.contact"]
        n = c.eval("npgcView.frames")
        assert n == 151  # 1.5 s at the default 100 frames/s, both ends
        assert c.eval("npgcView.frame()") == 0
        a = _pixels(c)
        assert a.std() > 0.02  # something was drawn (WebGL works)
        x0 = _cursor_x(c)

        _click_slider(c, 0.25)
        f1 = c.eval("npgcView.frame()")
        x1 = _cursor_x(c)
        b = _pixels(c)
        _click_slider(c, 0.75)
        f2 = c.eval("npgcView.frame()")
        x2 = _cursor_x(c)
        d = _pixels(c)
        assert int(c.eval("document.getElementById('slider').value")) == f2
        assert 0 < f1 < f2 < n - 1 and abs(f1 - 0.25 * (n - 1)) <= 3 and abs(f2 - 0.75 * (n - 1)) <= 3, (f1, f2)
        assert x0 < x1 < x2  # the cursor followed the slider ...
        span = c.eval("(() => { const s = document.getElementById('traces'); return +s.getAttribute('width'); })()")
        assert abs((x2 - x1) - 0.5 * (span - 170 - 64)) < 0.02 * span  # ... by half the plot's width
        for p, q in ((a, b), (b, d)):
            changed = np.mean(np.abs(p - q).max(axis=2) > 0.05)
            assert changed > 0.002, changed  # a frame at another time is another picture
        # the panel's current values are the trace's at that frame
        txt = c.eval("document.querySelectorAll('#traces text.val')[0].textContent")
        from npgdsl.io.trace import read_npz

        tr = read_npz(pages["hindlegs"].with_suffix(".npz"))
        t2 = c.eval(f"npgcView.times[{f2}]")
        v = float(tr["LH.mn.IP"][int(np.argmin(np.abs(tr.time - t2)))])
        assert abs(float(txt) - v) <= 0.01 * max(1.0, abs(v)), (txt, v)
        # play advances the clock at the chosen speed (simulated s per wall s, the page's clock;
        # a slow software renderer drops frames but not time), and pause shows where it stopped
        shown = {}
        for speed in (0.1, 1.0):
            c.eval(f"document.getElementById('speed').value = '{speed:g}'; npgcView.setFrame(0)")
            c.eval("document.getElementById('play').click()")
            time.sleep(0.4)
            c.eval("document.getElementById('play').click()")
            run = c.eval("npgcView.lastRun()")
            assert c.eval("npgcView.playing()") is False and run["speed"] == speed
            assert run["wall"] >= 0.4 and abs(run["sim"] - speed * run["wall"]) < 1e-6 + 0.001 * run["sim"], run
            shown[speed] = c.eval("npgcView.frame()")
            assert c.eval(f"npgcView.times[{shown[speed]}]") <= run["sim"] < c.eval(f"npgcView.times[{shown[speed] + 1}]")
        assert 0 < shown[0.1] < shown[1.0], shown
        assert _problems(c) == []
    finally:
        c.close()


@pytest.mark.parametrize("name", ["free", "cat"])
def test_free_page_in_chromium(browser, pages, name):
    c = _open(browser, pages[name])
    try:
        assert _problems(c) == []
        # no circuit, no motor neurons: the first leg's activations by default
        muscles = ("IP", "AB", "PB", "VL", "Gas", "Sol", "TA") + (("ABD", "ADD") if name == "cat" else ())
        assert sorted(c.eval("npgcView.signals")) == sorted(f"LH.{m}.activation" for m in muscles)
        n = c.eval("npgcView.frames")
        a = _pixels(c)
        c.eval(f"npgcView.setFrame({n - 1})")
        b = _pixels(c)
        assert np.mean(np.abs(a - b).max(axis=2) > 0.05) > 0.002
        assert _problems(c) == []
    finally:
        c.close()
