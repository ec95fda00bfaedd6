"""grf(foot), the foot's vertical ground reaction force, binds to the body and reads the load."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from npgdsl.body.bind import body_checker
from npgdsl.body.scenario import load_scenario
from npgdsl.body.sim import run_circuit
from npgdsl.frontend import check_files

ROOT = Path(__file__).resolve().parents[1]


def test_leg_loading_from_the_ground_reaction_force(tmp_path):
    text = (ROOT / "circuits/hindlegs.circuit").read_text()
    old = "npg.extensor.NF = Sensory(force(Sol),  5 N,    1/N,   0,    5 ms)"
    assert old in text
    text = text.replace(old, "npg.extensor.NF = Sensory(grf(foot),   5 N,    1/N,   0,    5 ms)")
    text = text.replace('import "std/', f'import "{ROOT}/circuits/std/')
    p = tmp_path / "grf.circuit"
    p.write_text(text)
    sc = load_scenario("hindlegs")
    res = check_files([str(p)], body_checker=body_checker(sc.body, sc.legs))
    assert res.ok, [d.headline() for d in res.diagnostics]
    (m,) = res.models
    assert "LH.foot.grf" in {s.name for s in m.signals}
    out, _ = run_circuit(m, sc, duration=2.0, neurons=("LH.npg.extensor.NF",))
    assert out.status == "ok"
    tr = out.trace
    nf, grf, t = tr["LH.npg.extensor.NF"], tr["LH.grf"], tr["time"]
    late = t > 0.3
    loaded = late & (grf > 8.0)
    unloaded = late & (grf < 0.5)
    assert loaded.any() and unloaded.any()
    # NF_E = min(1, (grf - 5 N) / 1 N) after a 5 ms filter: on under load, off in the air
    assert np.median(nf[loaded]) > 0.9
    assert np.median(nf[unloaded]) < 0.05
