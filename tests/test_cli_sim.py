"""npgc sim / analyze / plot: real runs of small circuits, bad inputs give clear errors."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from npgdsl.cli import DEFAULT_TARGET, main

RING = """\
kind Rotor(omega: frequency) {
    state x = 1, y = 0
    d(x)/dt = -omega * y
    d(y)/dt = omega * x
    output x
}
kind Relay(s: signal(dimensionless)) {
    output s
}
param speed = 6.2832 Hz
circuit Ring {
    muscles M
    a = Rotor(speed)
    r = Relay(length(M))
}
"""


@pytest.fixture
def ring(tmp_path) -> Path:
    p = tmp_path / "ring.circuit"
    p.write_text(RING)
    return p


def run(capsys, *argv):
    code = main(list(map(str, argv)))
    cap = capsys.readouterr()
    return code, cap.out, cap.err


def test_sim_circuit_json_and_trace(capsys, tmp_path, ring):
    out = tmp_path / "o" / "ring.npz"
    code, stdout, err = run(capsys, "sim", ring, "--duration", "1", "--dt", "0.001", "--out", out, "--json")
    assert code == 0, err
    rec = json.loads(stdout)
    assert rec["circuit"] == "Ring" and rec["kind"] == "circuit"
    assert rec["duration"] == pytest.approx(1.0)
    assert rec["dt"] == pytest.approx(0.001)
    assert rec["steps"] == 1000
    assert rec["realtime_factor"] > 0
    assert Path(rec["trace"]) == out
    with np.load(out) as z:  # plain numpy reads it
        assert z["time"].shape == (1001,)
        assert z["time"][-1] == pytest.approx(1.0)
        # one period of cos(2*pi*t) by t = 1 s (forward Euler on a rotor: within a few %)
        a = z["a"]
        assert a[0] == pytest.approx(1.0)
        assert a[250] == pytest.approx(0.0, abs=0.05)
        assert a[500] == pytest.approx(-1.0, abs=0.05)
    # the summary file beside the trace holds the same record
    assert json.loads((out.with_suffix(".summary.json")).read_text()) == rec


def test_sim_set_changes_the_run_without_recompiling(capsys, tmp_path, ring):
    out = tmp_path / "slow.npz"
    code, stdout, err = run(capsys, "sim", ring, "-t", "1", "--set", "speed=3.1416Hz", "-o", out, "--json")
    assert code == 0, err
    with np.load(out) as z:
        i = int(np.argmin(abs(z["time"] - 1.0)))
        assert z["a"][i] == pytest.approx(-1.0, abs=0.05)  # half a period at half the speed
    assert json.loads(stdout)["overrides"] == ["speed=3.1416Hz"]


def test_sim_inputs_csv_drives_signals(capsys, tmp_path, ring):
    csv = tmp_path / "in.csv"
    csv.write_text("time,M.length\n0,0\n1,2\n")
    out = tmp_path / "scripted.npz"
    code, _, err = run(capsys, "sim", ring, "-t", "1", "--inputs", csv, "-o", out)
    assert code == 0, err
    with np.load(out) as z:
        i = int(np.argmin(abs(z["time"] - 0.5)))
        assert z["r"][i] == pytest.approx(1.0, abs=0.01)


@pytest.mark.parametrize("argv,code_,needle", [
    (["--set", "speed"], "E090", "NAME=VALUE"),
    (["--set", "sped=1Hz"], "E090", "speed"),          # did-you-mean
    (["--set", "speed=3ms"], "E090", "frequency"),     # wrong dimension
    (["--set", "speed=fast"], "E090", ""),
    (["--inputs", "missing.csv"], "E092", "missing.csv"),
])
def test_sim_bad_options_are_user_errors(capsys, tmp_path, ring, monkeypatch, argv, code_, needle):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "sim", ring, "-t", "0.1", "-o", tmp_path / "x.npz", *argv)
    assert code == 1
    assert f"error[{code_}]" in err and needle in err
    assert "Traceback" not in err and "internal error" not in err
    assert not (tmp_path / "x.npz").exists()


@pytest.mark.parametrize("content,needle", [
    ("tim,M.length\n0,1\n", "time"),
    ("time,M.lenght\n0,1\n", "M.length"),
    ("time,M.length\n0,1\n0,2\n", "increase"),
    ("time,M.length\n0,abc\n", "not a number"),
    ("", "empty"),
])
def test_sim_bad_csv(capsys, tmp_path, ring, content, needle):
    csv = tmp_path / "bad.csv"
    csv.write_text(content)
    code, _, err = run(capsys, "sim", ring, "-t", "0.1", "--inputs", csv, "-o", tmp_path / "x.npz")
    assert code == 1
    assert "error[E091]" in err and needle in err and "Traceback" not in err


def test_sim_unknown_target_suggests(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "sim", "fictiv")
    assert code == 1
    assert "error[E092]" in err and "fictive" in err


def test_sim_list(capsys):
    code, out, _ = run(capsys, "sim", "--list", "--json")
    assert code == 0
    names = json.loads(out)
    assert "fictive" in names and DEFAULT_TARGET in names
    code, out, _ = run(capsys, "sim", "--list")
    assert code == 0 and "(default)" in out


def test_sim_list_params(capsys, ring):
    code, out, _ = run(capsys, "sim", ring, "--list-params", "--json")
    assert code == 0
    rows = {r["name"]: r for r in json.loads(out)}
    assert rows["speed"]["value"] == pytest.approx(6.2832)
    assert rows["speed"]["unit"] == "1/s"


def test_default_sim_is_the_hindlegs_walk_with_figures(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, stdout, err = run(capsys, "sim", "--duration", "3", "--out", "out", "--plot", "--settle", "1", "--json")
    assert code == 0, err
    rec = json.loads(stdout)
    assert DEFAULT_TARGET == "hindlegs" and rec["target"] == "hindlegs"
    assert rec["fell"] is False and rec["speed_mean"] > 0.3
    assert set(rec["legs"]) == {"LH", "RH"}
    files = sorted(p.name for p in (tmp_path / "out").iterdir())
    stem = Path(rec["trace"]).stem
    for suffix in (".npz", ".summary.json", ".png", ".svg"):
        assert stem + suffix in files
    assert not [f for f in files if f.startswith(".")]


def test_fictive_period_follows_t1_tau(capsys, tmp_path):
    periods = []
    for tau in ("100ms", "150ms"):
        out = tmp_path / f"f{tau}.npz"
        code, stdout, err = run(capsys, "sim", "fictive", "-t", "4", "--settle", "1", "-o", out, "--json",
                                "--set", f"npg.extensor.T1.tau={tau}")
        assert code == 0, err
        periods.append(json.loads(stdout)["npg"]["npg"]["period"])
    assert periods[1] > periods[0] * 1.05


def test_compiled_dir_is_a_sim_target(capsys, tmp_path, ring):
    code, _, err = run(capsys, "compile", ring, "-o", tmp_path / "build")
    assert code == 0, err
    code, stdout, err = run(capsys, "sim", tmp_path / "build" / "Ring", "-t", "0.5", "-o", tmp_path / "c.npz",
                            "--json")
    assert code == 0, err
    assert json.loads(stdout)["kind"] == "compiled"
    code, _, err = run(capsys, "sim", tmp_path, "-t", "0.5")
    assert code == 1 and "manifest.json" in err


# --------------------------------------------------------------------------
# analyze and plot on a trace with a body (synthetic, written as a plain NPZ)
# --------------------------------------------------------------------------


def walking_npz(path: Path) -> Path:
    t = np.arange(0.0, 8.0, 0.001)
    arrays = {"time": t, "trunk.x": 0.6 * t, "trunk.vx": 0.6 + 0 * t, "trunk.z": 0.25 + 0 * t,
              "trunk.pitch": 0 * t}
    for i, leg in enumerate(("LH", "RH")):
        ph = (t / 1.0 + 0.5 * i) % 1.0
        arrays[f"{leg}.contact"] = (ph < 0.65).astype(float)
        arrays[f"{leg}.grf"] = 15 * arrays[f"{leg}.contact"]
        for j, joint in enumerate(("hip", "knee", "ankle")):
            arrays[f"{leg}.{joint}.angle"] = 0.3 * math.sin(1 + j) * np.sin(2 * np.pi * ph)
        for m in ("IP", "Sol"):
            arrays[f"{leg}.{m}.activation"] = np.clip(np.sin(2 * np.pi * ph), 0, 1)
    arrays["__meta__"] = np.array(json.dumps({"n_steps": 16000, "run_seconds": 0.4}))
    np.savez(path, **arrays)
    return path


def test_analyze_json(capsys, tmp_path):
    p = walking_npz(tmp_path / "walk.npz")
    code, out, err = run(capsys, "analyze", p, "--json")
    assert code == 0, err
    s = json.loads(out)
    assert s["speed_mean"] == pytest.approx(0.6, abs=1e-6)
    assert s["fell"] is False
    assert s["legs"]["LH"]["cycle_period"] == pytest.approx(1.0, abs=0.002)
    assert s["legs"]["RH"]["duty_factor"] == pytest.approx(0.65, abs=0.005)
    assert s["phase_left_right"] == pytest.approx(0.5, abs=0.01)
    assert s["steps"] == 16000
    assert s["realtime_factor"] == pytest.approx(8.0 / 0.4, rel=0.01)
    code, out, _ = run(capsys, "analyze", p)
    assert code == 0 and "speed_mean" in out and "LH" in out


def test_analyze_bad_files(capsys, tmp_path):
    code, _, err = run(capsys, "analyze", tmp_path / "none.npz")
    assert code == 1 and "error[E092]" in err
    bad = tmp_path / "bad.npz"
    bad.write_text("not a zip")
    code, _, err = run(capsys, "analyze", bad)
    assert code == 1 and "error[E091]" in err
    notime = tmp_path / "notime.npz"
    np.savez(notime, x=np.zeros(3))
    code, _, err = run(capsys, "analyze", notime)
    assert code == 1 and "time" in err


def test_plot_command(capsys, tmp_path):
    p = walking_npz(tmp_path / "walk.npz")
    code, out, err = run(capsys, "plot", p, "-o", tmp_path / "fig", "--no-gif")
    assert code == 0, err
    assert (tmp_path / "fig" / "walk.png").read_bytes()[:4] == b"\x89PNG"
    assert (tmp_path / "fig" / "walk.svg").exists()
    # no segment end points in this trace: the stick figure falls back with a note
    assert "stick figure" in err


# --------------------------------------------------------------------------
# body scenarios (short runs)
# --------------------------------------------------------------------------


def test_sim_body_scenario_short_run(capsys, tmp_path):
    out = tmp_path / "hind.npz"
    code, stdout, err = run(capsys, "sim", "hindlegs", "-t", "0.2", "-o", out, "--json",
                            "--set", "support_height=0.234m", "--set", "moss_gate=-3")
    assert code == 0, err
    rec = json.loads(stdout)
    assert rec["kind"] == "scenario" and rec["circuit"] == "HindLegs" and rec["has_body"] is True
    assert rec["status"] == "ok" and rec["duration"] == pytest.approx(0.2, abs=0.002)
    with np.load(out) as z:
        for key in ("time", "trunk.x", "trunk.z", "LH.contact", "RH.grf", "LH.hip.angle", "LH.Sol.activation"):
            assert key in z.files, key
        meta = json.loads(str(z["__meta__"]))
    assert meta["params"]["support_height"] == pytest.approx(0.234)


def test_sim_body_scenario_divergence_keeps_the_trace(capsys, tmp_path):
    out = tmp_path / "div.npz"
    code, stdout, err = run(capsys, "sim", "hindlegs", "-t", "0.2", "-o", out, "--json",
                            "--set", "max_joint_speed=0.01rad/s")
    assert code == 1
    assert "error[E096]" in err and "diverged" in err and str(out) in err
    assert json.loads(stdout)["status"] == "diverged"
    assert json.loads(out.with_suffix(".summary.json").read_text())["status"] == "diverged"
    with np.load(out) as z:
        assert "time" in z.files


def test_sim_body_scenario_unknown_set(capsys, tmp_path):
    code, _, err = run(capsys, "sim", "hindlegs", "-t", "0.1", "-o", tmp_path / "x.npz",
                       "--set", "suport_height=0.24m")
    assert code == 1
    assert "error[E090]" in err and "support_height" in err
    assert not (tmp_path / "x.npz").exists()


def test_a_scenario_name_wins_over_a_folder_of_that_name(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "fictive").mkdir()  # e.g. the output folder of an earlier run
    code, stdout, err = run(capsys, "sim", "fictive", "--duration", "0.5", "--out", "fictive", "--json")
    assert code == 0, err
    assert json.loads(stdout)["target"] == "fictive"
    code, _, err = run(capsys, "sim", "fictive", "--duration", "0.5", "--out", "fictive", "--json")
    assert code == 0, err  # and again, now that the folder holds a trace
