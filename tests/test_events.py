"""Scenario events (npgdsl/events.py, npgdsl/body/events.py): impulses and force pulses change a
body's momentum by what they say, parameter steps and ramps reach their values at their times,
a cut zeroes its signal, every mistake is a located error with its code. Short runs."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from npgdsl.body.bind import bind, body_checker
from npgdsl.body.events import body_events
from npgdsl.body.muscles import body_init_fibres, body_sense
from npgdsl.body.scenario import load_scenario
from npgdsl.body.sim import run_circuit, simulate
from npgdsl.body.world import build_world
from npgdsl.cli import main
from npgdsl.errors import UserError
from npgdsl.events import parse_event_text
from npgdsl.frontend import check_files
from npgdsl.run import compile_model
from npgdsl.run import simulate as run_bodyless

ROOT = Path(__file__).resolve().parents[1]
DT = 0.5e-3


# --------------------------------------------------------------------------
# impulses and forces (the whole cat, free, in the air: no contact)
# --------------------------------------------------------------------------


def _momentum_after(events, body_names_from=None):
    """Total linear momentum of the free cat after one step that starts at 30 ms, evaluated at
    the positions of that step's start (DART's step changes the velocities by dt M^-1 F at
    those positions, so the momentum theorem holds there to round-off)."""
    sc = load_scenario("free", ["start_height=0.4 m", "solve_feet=0"])
    bw = build_world(sc)
    b = bind(bw)
    X = np.zeros(len(b.muscles))
    simulate(bw, b, None, X, duration=0.03)
    q = bw.skel.getPositions()
    evs = [parse_event_text(t, sc.body_names()) for t in events]
    res = simulate(bw, b, None, X, duration=DT, events=body_events(evs, bw, b))
    bw.skel.setPositions(q)
    return bw.skel.getMass() * np.asarray(bw.skel.getCOMLinearVelocity()), res, bw


@pytest.fixture(scope="module")
def p_ref():
    return _momentum_after([])[0]


@pytest.mark.parametrize("body", ["trunk", "LH.shank", "RF.hand"])
def test_impulse_changes_momentum_by_exactly_J(p_ref, body):
    J = np.array([0.1, 0.5, -0.2])
    p, res, bw = _momentum_after([f"impulse body={body} t=0 J={J[0]},{J[1]},{J[2]} N*s"])
    assert np.allclose(p - p_ref, J, rtol=0, atol=1e-12)
    assert res.meta["events"] == [{"event": "impulse", "t": 0.0, "body": body, "J": list(J), "step": 0}]


def test_force_pulse_over_steps(p_ref):
    # a one-step pulse: F dt exactly; the world is left without external force and resetCommand 1
    p, res, bw = _momentum_after(["force body=trunk from=0 to=0.5ms F=2,-4,6 N"])
    assert np.allclose(p - p_ref, np.array([2.0, -4.0, 6.0]) * DT, rtol=0, atol=1e-12)
    assert np.all(np.asarray(bw.skel.getBodyNode("trunk").getExternalForceGlobal()) == 0.0)
    nat = bw.extra.get("native")
    if nat is not None:
        from npgdsl.body import native as NT

        assert nat.NP[NT.NP_RESET] == 1


def test_long_force_pulse_is_held_by_the_native_loop():
    """A 20 ms pulse on the falling cat: the momentum gained is F T (to the integrator's drift of
    the legs' internal motion), the same in the native and the Python loop."""
    from npgdsl.body import sim as S

    def run(native):
        old = S.NATIVE_LOOP
        S.NATIVE_LOOP = native
        try:
            out = []
            for ev in ([], ["force body=trunk from=10ms to=30ms F=0,5,0 N"]):
                sc = load_scenario("free", ["start_height=0.4 m", "solve_feet=0"])
                bw = build_world(sc)
                b = bind(bw)
                evs = [parse_event_text(t, sc.body_names()) for t in ev]
                r = simulate(bw, b, None, np.zeros(len(b.muscles)), duration=0.04, events=body_events(evs, bw, b))
                out.append((bw.skel.getMass() * np.asarray(bw.skel.getCOMLinearVelocity()), r.meta["loop"]))
            return out[1][0] - out[0][0], out[1][1]
        finally:
            S.NATIVE_LOOP = old

    dp_nat, loop = run(True)
    dp_py, loop_py = run(False)
    assert loop_py == "python"
    assert dp_nat[1] == pytest.approx(5.0 * 0.02, rel=2e-3)
    assert abs(dp_nat[0]) < 1e-3 and abs(dp_nat[2]) < 1e-3
    assert np.array_equal(dp_nat, dp_py)  # the two loops: the same motion bit for bit


# --------------------------------------------------------------------------
# parameter steps and ramps, cuts
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def fictive():
    return compile_model(check_files([str(ROOT / "examples" / "fictive.circuit")]).models[0])


def test_bodyless_ramp_and_step_reach_their_values(fictive):
    evs = [parse_event_text("ramp param=ti.level from=1s to=2s value=0.5"),
           parse_event_text("step param=ti.level t=2.5s value=2")]
    tr = run_bodyless(fictive, 3.0, DT, None, events=evs)
    u = tr.outputs["ti"]  # a tonic neuron: its output is its level, one step later

    def at(t):  # the value the step starting at t used: the output recorded at t + dt
        return u[int(round(t / DT)) + 1]

    assert at(0.5) == 1.0 and at(0.9995) == 1.0
    assert at(1.0) == pytest.approx(1.0, abs=1e-12)
    assert at(1.5) == pytest.approx(0.75, abs=1e-12)
    assert at(1.504) == pytest.approx(0.75, abs=1e-12) and at(1.505) == pytest.approx(0.7475, abs=1e-12)
    assert at(2.0) == pytest.approx(0.5, abs=1e-12) and at(2.4) == pytest.approx(0.5, abs=1e-12)
    assert at(2.5) == 2.0 and at(2.9) == 2.0
    assert [e["event"] for e in tr.meta["events"]] == ["ramp", "step"]
    # before the first event the run is the run without events, bit for bit
    tr0 = run_bodyless(fictive, 3.0, DT, None)
    n = int(round(1.0 / DT))
    for k in tr0.outputs:
        assert np.array_equal(tr0.outputs[k][:n + 1], tr.outputs[k][:n + 1])
    # recording every 4th step keeps the same samples
    tr4 = run_bodyless(fictive, 3.0, DT, None, events=evs, record_every=4)
    assert np.array_equal(tr4.outputs["ti"], u[::4])


@pytest.fixture(scope="module")
def hind():
    sc = load_scenario("hindlegs")
    m = check_files([str(ROOT / "circuits" / "hindlegs.circuit")], body_checker=body_checker(sc.body)).models[0]
    return m, compile_model(m)


def test_body_ramp_reaches_its_values(hind):
    model, comp = hind
    ev = parse_event_text("ramp param=LH.ti.level from=0.2s to=0.6s start=0.5 value=1.5")
    res, _ = run_circuit(model, "hindlegs", compiled=comp, duration=0.8, neurons=("LH.ti",), events=[ev])
    t, u = res.trace["time"], res.trace["LH.ti"]
    # updated every 5 ms (RAMP_EVERY), the value at the update's time, held in between; a
    # body trace's row at t holds the outputs of the controller step at t
    for tt, want in ((0.1, None), (0.2, 0.5), (0.204, 0.5), (0.205, 0.5125), (0.4, 1.0), (0.6, 1.5), (0.75, 1.5)):
        i = int(np.argmin(abs(t - tt)))
        if want is None:
            assert u[i] != 0.5
        else:
            assert u[i] == pytest.approx(want, abs=1e-12), tt


def _hind_run_with_sig(model, comp, events):
    """run_circuit's steps, keeping the signal array the loop leaves (its last step's signals)."""
    sc = load_scenario("hindlegs")
    bw = build_world(sc)
    values, P, X, I, D = comp.arrays(None, dt=bw.dt)
    lay = comp.layout
    b = bind(bw, model, lay.output_index, lay.signal_index, n_signals=lay.n_signals)
    sig = np.zeros(2 * max(lay.n_signals, 1))
    body_sense(bw.skel.getPositions(), bw.skel.getVelocities(), np.zeros(2), np.zeros(2), b.B, b.BI, b.BS, sig)
    body_init_fibres(b.B, b.BI, b.BS)
    comp.kernel.init_outputs(X, P, I, D, sig)
    ev = body_events(events, bw, b, comp, None)
    res = simulate(bw, b, comp.kernel.loop_step, X, P, I, D, sig, duration=0.5, events=ev)
    return res, sig, lay, b


def test_cut_zeroes_the_signal(hind):
    model, comp = hind
    _, sig0, lay, b = _hind_run_with_sig(model, comp, [])
    k = lay.signal_index("LH.IP.length")
    assert sig0[2 * k] != 0.0
    res, sig1, _, b1 = _hind_run_with_sig(model, comp, [parse_event_text("cut signal=LH.IP.length t=0.3s")])
    assert sig1[2 * k] == 0.0 and sig1[2 * k + 1] == 0.0
    # only that signal: the others are read as before (the binding's own table is untouched)
    j = lay.signal_index("RH.IP.length")
    assert sig1[2 * j] != 0.0
    assert -1 not in list(b1.BI)  # the run cut its copy of the table, not the binding's
    assert res.meta["events"][0]["signal"] == "LH.IP.length"


# --------------------------------------------------------------------------
# scenario files, the CLI, errors
# --------------------------------------------------------------------------


def _scenario_with(tmp_path, events_yaml: str) -> Path:
    text = (ROOT / "circuits" / "scenarios" / "hindlegs.yaml").read_text()
    p = tmp_path / "ev.yaml"
    p.write_text(text + "events:\n" + events_yaml)
    return p


def test_scenario_file_events(tmp_path):
    p = _scenario_with(tmp_path, '  - {event: impulse, body: trunk, t: 5 s, J: "0, 0.5, 0 N*s"}\n'
                                 '  - {event: ramp, param: ip_drive, from: 3 s, to: 6 s, value: 1.5}\n'
                                 '  - event: cut\n    signal: LH.foot.contact\n    t: 4 s\n')
    sc = load_scenario(str(p))
    kinds = [(e.kind, e.t0, e.t1) for e in sc.events]
    assert kinds == [("impulse", 5.0, 5.0), ("ramp", 3.0, 6.0), ("cut", 4.0, 4.0)]
    assert sc.events[0].vector == (0.0, 0.5, 0.0)
    assert sc.with_overrides(["support_height=0.24 m"]).events == sc.events


@pytest.mark.parametrize("entry,code,where,text", [
    ("  - {event: shove, t: 1 s}\n", "B060", ":41:", "unknown event kind 'shove'"),
    ("  - {event: impulse, t: 1 s, J: '0, 1, 0 N*s', bdy: trunk}\n", "B060", ":41:", "unknown field 'bdy'"),
    ("  - {event: impulse, t: 1 s}\n", "B060", ":41:", "needs 'J'"),
    ("  - {event: impulse, t: 1 s, J: '0, 1, 0 N'}\n", "B061", ":41:", "expected"),
    ("  - {event: impulse, t: 1 s, J: '0, 1 N*s'}\n", "B061", ":41:", "three components"),
    ("  - {event: force, from: 2 s, to: 1 s, F: '0, 1, 0 N'}\n", "B061", ":41:", "must be after"),
    ("  - {event: step, param: ip_drive, t: -1 s, value: 1}\n", "B061", ":41:", "before the start"),
    ("  - {event: impulse, body: trnk, t: 1 s, J: '0, 1, 0 N*s'}\n", "B062", ":41:", "unknown body 'trnk'"),
    ("  - 3\n", "B060", ":41:", "an event is a mapping"),
])
def test_scenario_file_event_errors(tmp_path, entry, code, where, text):
    p = _scenario_with(tmp_path, entry)
    with pytest.raises(UserError) as e:
        load_scenario(str(p))
    assert e.value.code == code
    assert str(p) in e.value.message and where in e.value.message and text in e.value.message


def test_run_time_errors_are_located(tmp_path, hind):
    model, comp = hind
    p = _scenario_with(tmp_path, "  - {event: step, param: ip_drve, t: 1 s, value: 1}\n")
    with pytest.raises(UserError) as e:
        run_circuit(model, load_scenario(str(p)), compiled=comp, duration=0.01)
    assert e.value.code == "B063" and ":41:" in e.value.message and "ip_drive" in (e.value.hint or "")
    p = _scenario_with(tmp_path, "  - {event: step, param: ip_drive, t: 1 s, value: 1 N}\n")
    with pytest.raises(UserError) as e:
        run_circuit(model, load_scenario(str(p)), compiled=comp, duration=0.01)
    assert e.value.code == "B061"
    p = _scenario_with(tmp_path, "  - {event: cut, signal: LH.foot.contac, t: 1 s}\n")
    with pytest.raises(UserError) as e:
        run_circuit(model, load_scenario(str(p)), compiled=comp, duration=0.01)
    assert e.value.code == "B064" and "LH.foot.contact" in (e.value.hint or "")


def test_cli_event_option(capsys, tmp_path):
    code = main(["sim", "hindlegs", "--duration", "0.05", "--out", str(tmp_path / "h.npz"), "--json",
                 "--event", "impulse body=trunk t=0.02s J=0,0.1,0 N*s", "--event", "step param=ip_drive t=0.01 s value=1.2"])
    cap = capsys.readouterr()
    assert code == 0, cap.err
    from npgdsl.io.trace import read_npz

    meta = read_npz(tmp_path / "h.npz").meta
    assert [e["event"] for e in meta["events"]] == ["impulse", "step"]
    assert meta["events"][0]["step"] == 40
    # a mistake: code, the option's text and a caret under the field
    code = main(["sim", "hindlegs", "--duration", "0.05", "--out", str(tmp_path / "h.npz"),
                 "--event", "impulse body=trunk t=0.02s J=0,0.1,0 N"])
    err = capsys.readouterr().err
    assert code == 1
    assert "error[B061]" in err and "at 'J'" in err and "^" in err and "Traceback" not in err
    code = main(["sim", str(ROOT / "examples" / "fictive.circuit"), "--duration", "0.05", "--out", str(tmp_path / "f.npz"),
                 "--event", "impulse t=0.02s J=0,0.1,0 N*s"])
    err = capsys.readouterr().err
    assert code == 1 and "error[B062]" in err and "needs a body" in err


@pytest.mark.parametrize("text,code,msg", [
    ("", "B060", "empty event"),
    ("jump t=1s", "B060", "unknown event kind"),
    ("impulse 5s J=0,0,1 N*s", "B060", "is not KEY=VALUE"),
    ("impulse t=1s t=2s J=0,0,1 N*s", "B060", "given twice"),
    ("cut t=1s", "B060", "needs 'signal'"),
    ("ramp param=x from=1s to=1s value=2", "B061", "must be after"),
    ("impulse t=1 m J=0,0,1 N*s", "B061", "expected a time"),
])
def test_cli_event_text_errors(text, code, msg):
    with pytest.raises(UserError) as e:
        parse_event_text(text, ["trunk"])
    assert e.value.code == code and msg in e.value.message


def test_bodyless_cut_of_a_scripted_signal(tmp_path):
    """A cut in a run with scripted inputs: the signal's column reads 0 from the cut on; before it
    the run is the run without the cut, bit for bit; the sensory neurons that read it then
    differ, and read what they read when the file holds 0 for it from there on."""
    from npgdsl.run import read_inputs

    m = check_files([str(ROOT / "circuits" / "hindlegs.circuit")]).models[0]
    comp = compile_model(m)
    csv = ROOT / "tests" / "golden" / "inputs" / "hindleg_scripted.csv"
    inputs = read_inputs(csv, comp.layout.signals)
    assert "LH.Sol.force" in inputs.columns
    ev = parse_event_text("cut signal=LH.Sol.force t=1.5s")
    a = run_bodyless(comp, 3.0, DT, None, inputs=inputs)
    b = run_bodyless(comp, 3.0, DT, None, inputs=inputs, events=[ev])
    k = int(round(1.5 / DT))
    changed = [p for p in a.outputs if not np.array_equal(a.outputs[p][k + 1:], b.outputs[p][k + 1:])]
    for p in a.outputs:
        assert np.array_equal(a.outputs[p][:k + 1], b.outputs[p][:k + 1]), p
    assert changed
    # the same as a file whose column is 0 from the cut on (rows at the cut and after)
    T = inputs.time
    col = inputs.columns["LH.Sol.force"].copy()
    t_new = np.sort(np.unique(np.concatenate([T, [1.5 - 1e-12, 1.5]])))
    cols = {n: np.interp(t_new, T, c) for n, c in inputs.columns.items()}
    cols["LH.Sol.force"] = np.where(t_new >= 1.5, 0.0, np.interp(t_new, T, col))
    from npgdsl.run import ScriptedInputs

    c = run_bodyless(comp, 3.0, DT, None, inputs=ScriptedInputs(t_new, cols))
    for p in changed:
        assert np.allclose(c.outputs[p][k + 2:], b.outputs[p][k + 2:], atol=1e-9), p


def test_a_scenario_file_that_extends_another(tmp_path):
    sc = load_scenario(str(ROOT / "examples" / "scenarios" / "hindlegs_push.yaml"))
    base = load_scenario("hindlegs")
    assert sc.name == "hindlegs_push" and sc.legs == base.legs and sc.body is not None
    assert sc.params["duration"] == 10.0 and sc.params["support_height"] == base.params["support_height"]
    assert [e.kind for e in sc.events] == ["impulse", "impulse", "force"]
    assert sc.circuit.endswith("hindlegs.circuit")
    # an extension of the extension adds its events after the base's
    p = tmp_path / "x.yaml"
    p.write_text(f"scenario: x\nextends: {ROOT / 'examples' / 'scenarios' / 'hindlegs_push.yaml'}\n"
                 "parameters: {support_height: 0.24 m}\nevents:\n  - {event: cut, signal: LH.foot.contact, t: 9 s}\n")
    x = load_scenario(str(p))
    assert [e.kind for e in x.events] == ["impulse", "impulse", "force", "cut"]
    assert x.params["support_height"] == pytest.approx(0.24) and x.params["duration"] == 10.0
    for text, code, what in (("scenario: y\nextends: hindlgs\n", "B053", "unknown scenario 'hindlgs'"),
                             ("scenario: y\nextends: hindlegs\nparameters: {suport_height: 1 cm}\n", "B051",
                              "unknown scenario parameter"),
                             ("scenario: y\nextends: hindlegs\nlegs: [LH]\n", "B051", "legs"),
                             ("scenario: y\nextends: y.yaml\n", "B052", "loop")):
        q = tmp_path / "y.yaml"
        q.write_text(text)
        with pytest.raises(UserError) as e:
            load_scenario(str(q))
        assert e.value.code == code and what in e.value.message and str(q) in e.value.message, e.value.message


def test_the_cat_push_example_applies_its_sideways_impulse():
    """examples/scenarios/cat_push.yaml (issue 10): `extends: cat` plus one lateral impulse."""
    from npgdsl.body.scenario import load_scenario
    from npgdsl.resources import data_dir

    sc = load_scenario(str(data_dir("examples") / "scenarios" / "cat_push.yaml"))
    assert sc.name == "cat_push" and sc.root == "free" and sc.params["duration"] == 12.0
    (ev,) = sc.events
    assert ev.kind == "impulse" and ev.describe()["J"] == [0.0, 0.31, 0.0]


def test_the_cat_push_example_walks_on_and_recovers(capsys, tmp_path):
    """What its header says: no fall in the 12 s, phases and speed back within 3 strides (0 on the
    committed cat). A change of the cat's values that loses this sideways push shows here (#62: a
    fore drive of 1.1 fell at 6.8 s)."""
    import json

    import numpy as np

    from npgdsl.analysis.recovery import recovery
    from npgdsl.cli import main
    from npgdsl.resources import data_dir

    out = tmp_path / "push.npz"
    code = main(["sim", str(data_dir("examples") / "scenarios" / "cat_push.yaml"), "--json", "-o", str(out)])
    cap = capsys.readouterr()
    assert code == 0, cap.err
    s = json.loads(cap.out)
    assert not s["fell"], s["fall_time"]
    rec = recovery(dict(np.load(out)), 6.0, settle=2.0)
    assert rec["strides"] is not None and rec["strides"] <= 3, rec


def test_a_weight_ramped_in_from_zero_takes_the_slopes_after_one_exact_update(monkeypatch):
    """A coupling weight whose value before the ramp is 0 (its channel changes at 0) ramped from
    0.5 to 0.85: the first update is evaluated exactly, every later one from the slopes (one
    exact evaluation of the arrays in the run, not one per update: a 12 s ramp of the whole cat
    took 40 s and 4 GB before), and the run is the run with every update evaluated exactly, to 1e-9."""
    from npgdsl import events as E

    sc = load_scenario("cat")
    m = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs)).models[0]
    comp = compile_model(m)
    ov = sc.circuit_overrides(m)
    ev = parse_event_text("ramp param=coord_settle_hind from=0.2s to=0.6s start=0.5 value=0.85")
    from npgdsl.lang import symbols as SY

    calls = {"n": 0}
    real, real_re = type(comp).arrays, SY.reevaluate_symbols  # a whole evaluation, an exact update

    def counting(self, *a, **k):
        calls["n"] += 1
        return real(self, *a, **k)

    def counting_re(*a, **k):
        calls["n"] += 1
        return real_re(*a, **k)

    monkeypatch.setattr(type(comp), "arrays", counting)
    monkeypatch.setattr(SY, "reevaluate_symbols", counting_re)
    fast, _ = run_circuit(m, sc, compiled=comp, overrides=ov, duration=0.8, events=[ev])
    n_fast = calls["n"]
    assert n_fast <= 6, n_fast  # the run's own arrays, the three slope probes, the first update
    init = E.ParamEvents.__init__

    def exact_only(self, *a, **k):
        init(self, *a, **k)
        assert "coord_settle_hind" in self.refresh  # 0 is off the line of 0.5 .. 0.85
        self.slopes, self.refresh, self.exact = {}, set(), list(self.names)

    monkeypatch.setattr(E.ParamEvents, "__init__", exact_only)
    calls["n"] = 0
    slow, _ = run_circuit(m, sc, compiled=comp, overrides=ov, duration=0.8, events=[ev])
    n_updates = int(round(0.4 / E.RAMP_EVERY)) + 1
    assert calls["n"] - n_fast >= n_updates - 1, (calls["n"], n_fast)
    for k in ("trunk.x", "trunk.roll", "trunk.pitch", "LH.grf", "RF.grf"):
        assert np.allclose(fast.trace[k], slow.trace[k], rtol=0, atol=1e-9), k


def test_an_exact_update_evaluates_what_changed_and_gives_the_whole_evaluation(monkeypatch):
    """A threshold that is not affine in P (coord_unload_force, the paw load's scale) ramped on
    the whole cat: each update re-evaluates the symbols it reaches (reevaluate_symbols), and
    the run is bit for bit the run whose every update evaluates every symbol again."""
    from npgdsl import events as E
    from npgdsl.lang import symbols as SY

    sc = load_scenario("cat")
    m = check_files([sc.circuit], body_checker=body_checker(sc.body, sc.legs)).models[0]
    comp = compile_model(m)
    ov = sc.circuit_overrides(m)
    ev = parse_event_text("ramp param=coord_unload_force from=0.1s to=0.4s start=5N value=7N")
    pe = E.ParamEvents([ev], comp, ov, DT, [])
    assert pe.exact == ["coord_unload_force"]
    reached = SY.SymbolGraph(m).reached(["coord_unload_force"])
    assert 0 < len(reached) < len(m.symbols) // 10, len(reached)
    fast, _ = run_circuit(m, sc, compiled=comp, overrides=ov, duration=0.5, events=[ev])

    def whole(model, values, overrides, changed, graph=None):
        return SY.evaluate_symbols(model, overrides)

    monkeypatch.setattr(SY, "reevaluate_symbols", whole)
    slow, _ = run_circuit(m, sc, compiled=comp, overrides=ov, duration=0.5, events=[ev])
    for k in fast.trace:
        if k != "__meta__":
            assert np.array_equal(fast.trace[k], slow.trace[k]), k
