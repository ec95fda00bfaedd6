"""Issue 15's front-end classes: nesting, size, unreadable imports, values and where the
caret goes. Each mistake is one located diagnostic (never an exception); the CLI exits 1."""
from __future__ import annotations

import pytest

from npgdsl.cli import main
from npgdsl.diagnostics import render
from npgdsl.frontend import check_files

STD = 'import "std/neurons.circuit"\n'


def _check(tmp_path, text: str, name: str = "x.circuit"):
    p = tmp_path / name
    p.write_text(text)
    return p, check_files([str(p)])


def _codes(res):
    return [(d.code, d.span.line if d.span else None, d.span.col if d.span else None) for d in res.diagnostics]


@pytest.mark.parametrize("text,code", [
    ("kind K(a) {\n    output " + "-" * 5000 + "a\n}\ncircuit C { k = K(1) }\n", "E003"),
    ("kind K(a) {\n    output " + "not " * 5000 + "a\n}\ncircuit C { k = K(1) }\n", "E003"),
    ("param p = " + "+".join(["1"] * 20000) + "\ncircuit C { }\n", "E003"),
    ("param p = " + "^".join(["1"] * 3000) + "\ncircuit C { }\n", "E003"),
    ("".join(f"module M{i} {{ m = M{i + 1}() }}\n" for i in range(2000)) + "module M2000 { }\ncircuit C { m = M0() }\n",
     "E053"),
    ("param p = " + "9" * 5000 + "\ncircuit C { }\n", "E004"),
    ("param p = 1e-400 s\ncircuit C { }\n", "E004"),
])
def test_deep_or_huge_inputs_are_one_located_error(tmp_path, text, code, capsys):
    p, res = _check(tmp_path, text)
    assert [c for c, *_ in _codes(res)] == [code]
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert f"error[{code}]" in err and "Traceback" not in err and "internal error" not in err
    assert max(len(line) for line in err.splitlines()) < 400  # a long line is shown as a window


def test_a_circuit_past_the_neuron_limit_is_E054(tmp_path, monkeypatch):
    monkeypatch.setenv("NPGDSL_MAX_NEURONS", "100")
    body = "".join(f"    t{i} = Tonic(1)\n" for i in range(150))
    p, res = _check(tmp_path, STD + "circuit C {\n" + body + "}\n")
    assert _codes(res) == [("E054", 103, 5)]
    monkeypatch.setenv("NPGDSL_MAX_NEURONS", "1000")
    assert check_files([str(p)]).ok


@pytest.mark.parametrize("data,why", [
    ("kind K(a) { output a }\n".encode("utf-16"), "not UTF-8"),
    ("# caf\u00e9\nkind K(a) { output a }\n".encode("latin-1"), "not UTF-8"),
])
def test_an_unreadable_import_is_an_error_at_the_import(tmp_path, data, why):
    (tmp_path / "lib.circuit").write_bytes(data)
    p, res = _check(tmp_path, 'import "lib.circuit"\ncircuit C { k = K(1) }\n')
    assert _codes(res) == [("E091", 1, 1)]  # not a follow-on E011 for K
    assert why in res.diagnostics[0].message and "lib.circuit" in res.diagnostics[0].message


def test_proc_self_mem_and_long_paths_and_non_circuits(tmp_path):
    _, res = _check(tmp_path, 'import "/proc/self/mem.circuit"\ncircuit C { }\n')
    assert [c for c, *_ in _codes(res)] == ["E051"]
    _, res = _check(tmp_path, 'import "' + "a" * 100_000 + '.circuit"\ncircuit C { }\n')
    assert [c for c, *_ in _codes(res)] == ["E051"] and len(res.diagnostics[0].message) < 400
    _, res = _check(tmp_path, 'import "../../../../etc/shadow"\ncircuit C { }\n')
    assert _codes(res) == [("E051", 1, 1)]
    assert "root:" not in render(res.diagnostics[0], res.sources)  # nothing of the file itself


def test_a_non_utf8_file_is_E092_at_the_byte(tmp_path, capsys):
    p = tmp_path / "x.circuit"
    p.write_bytes(b"circuit C { }\n# caf\xff\n")
    assert main(["check", str(p)]) == 1
    err = capsys.readouterr().err
    assert "x.circuit:2:6: error[E092]" in err and "not UTF-8 text (byte 0xff)" in err


def test_the_caret_is_under_the_token_with_tabs_and_form_feeds(tmp_path):
    _, res = _check(tmp_path, "kind K(a) {\n\toutput\tb\n}\ncircuit C { k = K(1) }\n")
    text = render(res.diagnostics[0], res.sources).splitlines()
    src, caret = text[1], text[2]
    assert src.index("b") == caret.index("^")
    _, res = _check(tmp_path, "# a \f form feed\nkind K(a) { # x \u2028 y\n    output b\n}\ncircuit C { k = K(1) }\n")
    d = res.diagnostics[0]
    assert (d.code, d.span.line) == ("E010", 3)
    text = render(d, res.sources).splitlines()
    assert "output b" in text[1] and text[1].index("b") == text[2].index("^")


@pytest.mark.parametrize("expr,code", [
    ("1 / 0", "E047"), ("log(-1)", "E047"), ("sqrt(-1)", "E047"), ("exp(1e6)", "E047"), ("10^400", "E047"),
    ("(-8)^0.5", "E047"), ("0^-1", "E047"), ("inf - inf", "E047"), ("p", "E048"),
])
def test_constant_defaults_are_evaluated_at_check_time(tmp_path, expr, code):
    _, res = _check(tmp_path, STD + f"param p = {expr}\ncircuit C {{ t = Tonic(p) }}\n")
    assert _codes(res) == [(code, 2, 7)]


def test_cycles_among_params_and_kind_defaults(tmp_path):
    _, res = _check(tmp_path, STD + "param p = q\nparam q = p\ncircuit C { t = Tonic(p) }\n")
    assert [c for c, *_ in _codes(res)] == ["E048"] and "p -> q -> p" in res.diagnostics[0].message \
        or "q -> p -> q" in res.diagnostics[0].message
    _, res = _check(tmp_path, "kind K(a = b, b = a) { output a }\ncircuit C { k = K() }\n")
    assert [c for c, *_ in _codes(res)] == ["E048"]
    _, res = _check(tmp_path, "kind K(a = 2 * b, b = 1) { output a }\ncircuit C { k = K() }\n")
    assert res.ok  # a default may refer to a later parameter
    from npgdsl.lang.symbols import evaluate_symbols

    assert evaluate_symbols(res.models[0])["k.a"] == 2.0


def test_unbounded_inf_passes_and_dependents_are_reported_once(tmp_path):
    _, res = _check(tmp_path, STD + "param p = inf\nparam q = 2 * p\ncircuit C { t = Tonic(min(q, 1)) }\n")
    assert res.ok
    _, res = _check(tmp_path, STD + "param p = 1 / 0\nparam q = 2 * p\ncircuit C { t = Tonic(q) }\n")
    assert _codes(res) == [("E047", 2, 7)]


@pytest.mark.parametrize("text,where", [
    ("kind K(a) {\n    output a\n", (1, 11)),
    ("kind K(a) {\n    output a\n\ncircuit C { k = K(1) }\n", (1, 11)),
    ("kind K(a) { output a }\nmodule M {\n    k = K(1)\n\nmodule N { }\ncircuit C { m = M() }\n", (2, 10)),
])
def test_an_unclosed_brace_is_reported_at_its_opener(tmp_path, text, where):
    _, res = _check(tmp_path, text)
    assert _codes(res) == [("E001", *where)]
    assert "never closed" in res.diagnostics[0].message


@pytest.mark.parametrize("ch,ascii_", [("\u2212", "-"), ("\u00b5", "u"), ("\u03c4", "tau"), ("\u00d7", "*"),
                                       ("\uff11", "1")])
def test_unicode_lookalikes_name_their_ascii_spelling(tmp_path, ch, ascii_):
    text = {"\u2212": "param p = \u22121\n", "\u00b5": "param p = 5 \u00b5s\n", "\u03c4": "param \u03c4 = 1\n",
            "\u00d7": "param p = 2 \u00d7 3\n", "\uff11": "param p = \uff11\n"}[ch] + "circuit C { }\n"
    _, res = _check(tmp_path, text)
    assert len(res.diagnostics) == 1 and res.diagnostics[0].code in ("E002", "E004")
    assert f"`{ascii_}`" in res.diagnostics[0].hint and f"U+{ord(ch):04X}" in res.diagnostics[0].hint


def test_a_dimension_error_points_at_the_offending_term(tmp_path):
    _, res = _check(tmp_path, "kind K(tau: time) {\n    state x = 0\n    d(x)/dt = (1 - x) / tau + exp(tau)\n"
                              "    output x\n}\ncircuit C { k = K(10 ms) }\n")
    got = sorted(_codes(res))
    assert got == [("E041", 3, 15), ("E042", 3, 35)]  # the sum, and the argument of exp (not the whole ODE)


def test_a_wrong_unit_passed_into_a_library_module_is_reported_at_the_argument(tmp_path):
    """h_to_t1 with a unit becomes a synapse weight inside std/npg.circuit: the error points at
    the argument that passed it, in the user's file, not into the library."""
    from npgdsl.resources import data_dir

    text = (data_dir("examples") / "fictive.circuit").read_text()
    assert "param h_to_t1 = 1.5\n" in text
    p, res = _check(tmp_path, text.replace("param h_to_t1 = 1.5\n", "param h_to_t1 = 1.5 ms\n", 1))
    (d,) = res.diagnostics
    assert d.code == "E040" and d.span.path.endswith("x.circuit")
    assert "h_to_t1 = h_to_t1" in text.splitlines()[d.span.line - 1]
