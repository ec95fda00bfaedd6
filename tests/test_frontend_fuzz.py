"""Random and mutated sources never make the front end raise: only diagnostics."""
from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from npgdsl.diagnostics import render
from npgdsl.frontend import check_files

ROOT = Path(__file__).resolve().parents[1]
SEEDS = [ROOT / "circuits/hindlegs.circuit", ROOT / "examples/fictive.circuit", ROOT / "circuits/std/moss.circuit",
         ROOT / "examples/hopf.circuit"]
TEXTS = [p.read_text() for p in SEEDS]
TOKENS = ["->", "=", "(", ")", "{", "}", ",", ".", "ms", "N", "1/N", "-", "+", "*", "/", "^", "0", "1.5", "x", "H",
          "kind", "module", "circuit", "synergy", "from", "to", "onset", "end", "in", "slot", "init", "param",
          "d(x)/dt", "output", "state", "input", "when", "clamp", "length(IP)", "#", "\n", '"', "[", "]", ":"]


def _check(text: str, tmp: Path):
    p = tmp / "fuzz.circuit"
    p.write_text(text)
    res = check_files([str(p)])
    for d in res.diagnostics:
        assert d.code.startswith("E") and len(d.code) == 4
        render(d, res.sources)
    return res


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(range(len(TEXTS))), st.lists(st.tuples(st.floats(0, 1), st.integers(0, 3),
                                                              st.sampled_from(TOKENS)), min_size=1, max_size=4))
def test_mutated_reference_circuits_give_diagnostics_only(tmp_path, which, edits):
    text = TEXTS[which]
    for pos, op, tok in edits:
        i = int(pos * len(text))
        if op == 0:  # insert a token
            text = text[:i] + " " + tok + " " + text[i:]
        elif op == 1:  # delete a stretch
            text = text[:i] + text[i + 1 + len(tok):]
        elif op == 2:  # replace a stretch
            text = text[:i] + tok + text[i + len(tok):]
        else:  # duplicate a line
            start = text.rfind("\n", 0, i) + 1
            end = text.find("\n", i)
            end = len(text) if end < 0 else end
            text = text[:end] + "\n" + text[start:end] + text[end:]
    _check(text, tmp_path)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(TOKENS), max_size=40))
def test_random_token_soup_gives_diagnostics_only(tmp_path, toks):
    _check('import "std/neurons.circuit"\n' + " ".join(toks), tmp_path)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(max_size=200))
def test_arbitrary_text_gives_diagnostics_only(tmp_path, text):
    _check(text, tmp_path)
