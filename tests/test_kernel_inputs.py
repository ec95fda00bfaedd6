"""Scripted signals from CSV (E091, E092), linear interpolation and rates, and NPZ traces."""
import os
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
import kernel_models as km  # noqa: E402
from npgdsl.errors import UserError  # noqa: E402
from npgdsl.run import ScriptedInputs, read_inputs, signal_table, simulate  # noqa: E402
from npgdsl.io.trace import Trace, read_npz, write_npz  # noqa: E402

SIGNALS = ["L.x.length", "L.y.force"]


def _csv(tmp_path, text, name="in.csv"):
    p = tmp_path / name
    p.write_text(text)
    return p


@pytest.mark.parametrize("text,line,needle", [
    ("t,L.x.length\n0,1\n", 1, "no `time` column"),
    ("time,L.x.lenght\n0,1\n", 1, "unknown signal column 'L.x.lenght'"),
    ("time,L.x.length\n0,1\n0.1,2\n0.1,3\n", 4, "does not increase"),
    ("time,L.x.length\n0,1\n0.1,abc\n", 3, "'abc' is not a number"),
    ("time,L.x.length\n0,1\n0.1\n", 3, "1 cells"),
    ("time,L.x.length\n", 1, "no data rows"),
    ("# a comment\ntime,L.x.length,L.x.length\n0,1,1\n", 2, "appears twice"),
])
def test_bad_csv_is_e091_with_the_line(tmp_path, text, line, needle):
    with pytest.raises(UserError) as e:
        read_inputs(_csv(tmp_path, text), SIGNALS)
    assert e.value.code == "E091"
    assert f"in.csv:{line}:" in e.value.message and needle in e.value.message, e.value.message
    if "lenght" in text:
        assert "did you mean 'L.x.length'" in e.value.hint


def test_missing_csv_is_e092(tmp_path):
    with pytest.raises(UserError) as e:
        read_inputs(tmp_path / "nope.csv", SIGNALS)
    assert e.value.code == "E092"


def test_interpolation_and_rate_of_the_current_segment(tmp_path):
    inp = read_inputs(_csv(tmp_path, "time, L.x.length\n0.1, 1\n0.2, 3\n0.4, 2\n"), SIGNALS)
    dt = 0.05
    tab = signal_table(SIGNALS, inp, 11, dt)  # t = 0, 0.05, ..., 0.5
    x, r = tab[:, 0], tab[:, 1]
    np.testing.assert_allclose(x, [1, 1, 1, 2, 3, 2.75, 2.5, 2.25, 2, 2, 2], rtol=1e-12)
    np.testing.assert_allclose(r, [0, 0, 20, 20, -5, -5, -5, -5, 0, 0, 0], rtol=1e-12)
    assert np.all(tab[:, 2:] == 0.0)  # a signal not in the file is 0
    assert signal_table(SIGNALS, None, 11, dt).shape == (1, 4)


def _scripted_model():
    b = km.Builder("Scripted", km.std_kinds())
    b.neuron("rx", "Relay", signals={"s": "L.x.length"})
    b.neuron("sv", "Sensory", {"s_off": 0.0, "K_p": 0.0, "K_v": 0.001, "tau": 0.001}, signals={"s": "L.y.force"})
    b.neuron("mn", "MotorNeuron")
    b.synapse("rx", "mn", 1.0)
    return b.build()


def test_simulate_reads_the_csv(tmp_path):
    m = _scripted_model()
    comp = km.compiled(m)
    csv = _csv(tmp_path, "time,L.x.length,L.y.force\n0,0,0\n0.1,1,50\n0.2,-1,50\n")
    tr = simulate(comp, 0.3, 1e-3, inputs=str(csv))
    t = tr.time
    assert len(t) == 301
    # the relay shows s(t - dt) (it reads the signal of the step that ends at t)
    expected = np.interp(t[1:] - 1e-3, [0, 0.1, 0.2], [0, 1, -1])
    np.testing.assert_allclose(tr["rx"][1:], expected, atol=1e-12)
    np.testing.assert_allclose(tr["mn"][2:], np.maximum(0, expected[:-1]), atol=1e-12)
    # the sensory neuron's rate term: K_v * slope (500 N/s * 0.001 s/N = 0.5), then 0
    sv = tr["sv"]
    assert sv[int(0.09 / 1e-3)] == pytest.approx(0.5, rel=1e-6)
    assert sv[int(0.19 / 1e-3)] < 1e-6
    assert tr.meta["inputs"] == str(csv)


def test_write_npz_is_atomic_and_plain_numpy(tmp_path):
    tr = Trace(time=np.arange(5) * 0.1, outputs={"LH.npg.extensor.H": np.linspace(0, 1, 5), "b": np.ones(5)},
               meta={"circuit": "X", "dt": 0.1})
    out = tmp_path / "sub" / "run.npz"
    write_npz(out, tr)
    assert [p.name for p in out.parent.iterdir()] == ["run.npz"]  # no temporary left behind
    with np.load(out) as z:  # plain numpy, no pickles
        assert set(z.files) == {"time", "LH.npg.extensor.H", "b", "__meta__"}
        np.testing.assert_array_equal(z["LH.npg.extensor.H"], tr["LH.npg.extensor.H"])
    back = read_npz(out)
    assert back.meta == {"circuit": "X", "dt": 0.1} and np.array_equal(back.time, tr.time)
    write_npz(tr, out)  # the (trace, path) order works too and replaces the file
    assert read_npz(out).paths == ["LH.npg.extensor.H", "b"]


def test_a_failed_write_leaves_the_old_file(tmp_path, monkeypatch):
    out = tmp_path / "run.npz"
    write_npz(out, Trace(time=np.zeros(1), outputs={"a": np.zeros(1)}))
    before = out.read_bytes()

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", boom)
    from npgdsl.errors import UserError

    with pytest.raises(UserError) as e:  # an output that cannot be written is E099 (issue 15)
        write_npz(out, Trace(time=np.zeros(2), outputs={"a": np.ones(2)}))
    assert e.value.code == "E099" and "disk full" in e.value.message
    assert out.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]
