"""The integrators (issue 13): exponential Euler (the default, first order on a coupled system)
and fourth-order Runge-Kutta; each scheme's convergence order measured on a harmonic
oscillator whose solution is known, and the kernel against the interpreter for both."""
from __future__ import annotations

import math

import numpy as np
import pytest

from npgdsl.frontend import check_files
from npgdsl.interp import interpret
from npgdsl.lang.symbols import evaluate_symbols
from npgdsl.run import compile_model, simulate

OSC = """kind Osc(w: frequency) {
    state x = 1, v: frequency = 0
    d(x)/dt = v
    d(v)/dt = -w * w * x
    output x
}
circuit C { o = Osc(6.283185307179586 Hz) }
"""


@pytest.fixture(scope="module")
def osc(tmp_path_factory):
    p = tmp_path_factory.mktemp("osc") / "osc.circuit"
    p.write_text(OSC)
    return check_files([str(p)]).models[0]


@pytest.mark.parametrize("integrator,order", [("exp_euler", 1), ("rk4", 4)])
def test_convergence_order(osc, integrator, order):
    c = compile_model(osc.model_copy(update={"integrator": integrator}))
    T = 1.1  # not at a peak, where the phase error would enter only quadratically
    errs = [abs(simulate(c, T, dt).outputs["o"][-1] - math.cos(2 * math.pi * T)) for dt in (4e-3, 2e-3, 1e-3)]
    measured = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(abs(m - order) < 0.15 for m in measured), measured


@pytest.mark.parametrize("integrator", ["exp_euler", "rk4"])
def test_kernel_equals_the_interpreter(osc, integrator):
    m = osc.model_copy(update={"integrator": integrator})
    k = simulate(compile_model(m), 0.3, 1e-3).outputs["o"]
    ref = interpret(m, evaluate_symbols(m), 1e-3, 300)["o"]
    assert np.allclose(k, ref, rtol=1e-12, atol=1e-14)


def test_the_cli_takes_the_integrator(tmp_path, capsys):
    import json

    from npgdsl.cli import main

    p = tmp_path / "osc.circuit"
    p.write_text(OSC)
    assert main(["sim", str(p), "-t", "0.5", "--integrator", "rk4", "--out", str(tmp_path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["status"] == "ok"
    assert main(["sim", str(p), "-t", "0.5", "--integrator", "rk5", "--out", str(tmp_path)]) == 1
    assert "the integrators are exp_euler and rk4" in capsys.readouterr().err
