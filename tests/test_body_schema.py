"""Body and scenario files: validation with places, units, sources; binding a circuit (issue 3)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from npgdsl.body.schema import load_body
from npgdsl.body.scenario import load_scenario
from npgdsl.errors import UserError

ROOT = Path(__file__).resolve().parents[1]
# the body as issue 3 left it (tests/fixtures/body/cat_issue3.yaml): the error-place tests edit
# its text, which issue 4's tuning of circuits/bodies/cat.yaml must not break
CAT = ROOT / "tests" / "fixtures" / "body" / "cat_issue3.yaml"


def _bad(tmp_path, old, new):
    text = CAT.read_text()
    assert old in text
    p = tmp_path / "cat.yaml"
    p.write_text(text.replace(old, new, 1))
    with pytest.raises(UserError) as e:
        load_body(p)
    line = next(i + 1 for i, l in enumerate(p.read_text().splitlines()) if new.strip().splitlines()[0] in l)
    return e.value, line, str(p)


def test_the_cat_loads():
    b = load_body(CAT)
    assert set(b.legs) == {"LH", "RH", "LF", "RF"}
    assert [m.short for m in b.legs["LH"].muscles] == ["IP", "AB", "PB", "VL", "Gas", "Sol", "TA"]
    assert [m.short for m in b.legs["LF"].muscles] == ["BC", "LD", "B", "T", "WE"]
    assert b.trunk.mass == pytest.approx(3.5)
    pb = next(m for m in b.legs["LH"].muscles if m.short == "PB")
    assert {sp.joint for sp in pb.spans} == {"LH.hip", "LH.knee"}
    gas = next(m for m in b.legs["LH"].muscles if m.short == "Gas")
    assert {sp.joint for sp in gas.spans} == {"LH.knee", "LH.ankle"}
    # PB: L0 = 85 % of its longest fibre length over the hip and knee soft ranges
    lmax = max(pb.l_ref + sum(-sp.r * (th - sp.theta_ref) for sp, th in zip(pb.spans, combo))
               for combo in [(h, k) for h in (-1.5708, 0.4363) for k in (0.2618, 2.3562)])
    assert pb.l0 == pytest.approx(0.85 * lmax, rel=1e-5)
    # the legs sit in parasagittal planes at lateral offsets
    lh = b.legs["LH"].joints[0].offset
    rh = b.legs["RH"].joints[0].offset
    assert lh[1] == pytest.approx(0.035) and rh[1] == pytest.approx(-0.035)


def test_every_value_in_the_cat_cites_a_source():
    """Each line that sets a number carries a source tag, or sits in a block whose comment does."""
    tags = re.compile(r"\[(BM|WF|WR|FF|P|est)[^\]]*\]|issue 3")
    lines = CAT.read_text().splitlines()
    for i, l in enumerate(lines):
        code = l.split("#", 1)[0]
        if not re.search(r"\d", code) or code.strip().startswith("-"):
            continue
        ctx = "\n".join(lines[max(0, i - 8):i + 2])
        assert tags.search(l) or tags.search(ctx), f"line {i + 1} has no source: {l.strip()}"


def test_unknown_key_names_place_and_suggests(tmp_path):
    e, line, p = _bad(tmp_path, "  mass: 3.5 kg ", "  mas: 3.5 kg ")
    assert e.code == "B002" and f"{p}:{line}:3" in e.message and "trunk.mas" in e.message
    assert "mass" in e.hint


def test_wrong_dimension_is_an_error_at_the_value(tmp_path):
    e, line, p = _bad(tmp_path, "{length: 0.100 m, mass: 0.12 kg, radius: 12 mm}", "{length: 0.100 kg, mass: 0.12 kg, radius: 12 mm}")
    assert e.code == "B003" and f"{p}:{line}:" in e.message
    assert "leg_types.hind.segments.thigh.length" in e.message and "a length" in e.message and "mass" in e.message


def test_angle_needs_a_unit(tmp_path):
    e, line, p = _bad(tmp_path, "range: [5 deg, 150 deg]", "range: [5, 150 deg]")
    assert e.code == "B003" and "unit" in e.message and f":{line}:" in e.message


def test_unknown_joint_in_a_muscle_suggests(tmp_path):
    e, line, p = _bad(tmp_path, "arms: {knee: -1.24 cm}", "arms: {kne: -1.24 cm}")
    assert e.code == "B004" and "kne" in e.message and "knee" in e.hint and f":{line}:" in e.message


def test_bad_fibre_type_and_yaml(tmp_path):
    e, line, _ = _bad(tmp_path, "fibre: slow,", "fibre: slwo,")
    assert e.code == "B003" and "slow" in e.hint
    p = tmp_path / "broken.yaml"
    p.write_text("body: cat\ntrunk: {size: [1 m\n")
    with pytest.raises(UserError) as ei:
        load_body(p)
    assert ei.value.code == "B001" and str(p) in ei.value.message


def test_scenario_overrides_are_dimension_checked():
    sc = load_scenario("hindlegs", ["support_height=24cm", "support_damping=2 N*s/m"])
    assert sc.params["support_height"] == pytest.approx(0.24)
    with pytest.raises(UserError) as e:
        load_scenario("hindlegs", ["support_hieght=1m"])
    assert e.value.code == "B054" and "support_height" in e.value.hint
    with pytest.raises(UserError) as e:
        load_scenario("hindlegs", ["push=3 m"])
    assert "force" in e.value.message
    with pytest.raises(UserError) as e:
        load_scenario("hindleg")
    assert "hindlegs" in e.value.hint


def _model(circuit_text, tmp_path):
    from npgdsl.frontend import check_files

    src = tmp_path / "t.circuit"
    src.write_text(circuit_text)
    r = check_files([str(src)], require_circuit=True)
    assert not [d for d in r.diagnostics if d.severity == "error"], r.diagnostics
    return r.models[0], src


def test_the_hindlegs_circuit_binds_and_a_misspelt_one_does_not(tmp_path):
    from npgdsl.body.bind import body_checker, check_binding
    from npgdsl.frontend import check_files

    body = load_body(CAT)
    r = check_files([str(ROOT / "circuits/hindlegs.circuit")], body_checker=body_checker(body))
    assert r.diagnostics == () and r.models
    m = r.models[0]
    assert check_binding(m, body) == ()
    # the same circuit on the forelegs scenario: its legs are not there
    d = check_binding(m, body, legs_present=("LF", "RF"))
    assert d and all(x.code == "E080" for x in d)
    # a muscle the body does not have: an error at the circuit's line with a did-you-mean
    text = (ROOT / "circuits/hindlegs.circuit").read_text().replace("muscles IP, AB, PB, VL, Gas, Sol, TA",
                                                                    "muscles IP, AB, PB, VL, Gas, Soll, TA")
    text = text.replace("Sol", "Soll").replace("Solll", "Soll")
    text = text.replace('import "std/', f'import "{ROOT}/circuits/std/')
    m2, src = _model(text, tmp_path)
    d = check_binding(m2, body)
    assert d, "Soll must not bind"
    first = d[0]
    assert first.code == "E080" and "Soll" in first.message and first.span.path.endswith("t.circuit")
    assert first.span.line >= 1 and "Sol" in (first.hint or "")
