"""``npgc fmt``: the canonical layout of circuit files (issue 13, "Format").

On every circuit of the project and every fixture of tests/fixtures/valid:
idempotent, the syntax tree and the checked model unchanged, every comment
kept; the project's own circuits are already canonical (``fmt --check``
passes on them). On messy inputs, small golden outputs. The CLI's exit codes.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from npgdsl.cli import main
from npgdsl.fmt import comment_texts, format_source, syntax_key

ROOT = Path(__file__).resolve().parents[1]
PROJECT = sorted(p for d in ("circuits", "examples") for p in (ROOT / d).rglob("*.circuit"))
FIXTURES = sorted((ROOT / "tests" / "fixtures" / "valid").glob("*.circuit"))
ALL = PROJECT + FIXTURES


def _id(p: Path) -> str:
    return str(p.relative_to(ROOT))


def _no_spans(x):
    """A model dump without its source places (spans, file hashes)."""
    if isinstance(x, dict):
        if {"path", "line", "col"} <= set(x):
            return None
        return {k: _no_spans(v) for k, v in x.items() if k != "sha256"}
    if isinstance(x, list):
        return [_no_spans(v) for v in x]
    return x


def _models(path: Path, text: str):
    from npgdsl.frontend import check_files

    res = check_files([str(path)], sources={str(path): text})
    assert not [d for d in res.diagnostics if d.severity == "error"], res.diagnostics
    return [_no_spans(m.model_dump(mode="json")) for m in res.models]


def test_there_are_circuits_to_format():
    assert len(PROJECT) >= 8 and len(FIXTURES) >= 20


@pytest.mark.parametrize("path", PROJECT, ids=_id)
def test_project_circuits_are_canonical(path):
    text = path.read_text()
    new, diags = format_source(text, str(path))
    assert diags == ()
    assert new == text, f"npgc fmt would change {path}"


@pytest.mark.parametrize("path", ALL, ids=_id)
def test_idempotent_same_tree_same_comments(path):
    text = path.read_text()
    new, diags = format_source(text, str(path))
    assert diags == () and new is not None
    again, _ = format_source(new, str(path))
    assert again == new
    assert syntax_key(new, str(path)) == syntax_key(text, str(path))
    assert comment_texts(new) == comment_texts(text)
    # every comment is found: one per line with a `#` (no `#` in strings here; a comment may quote one)
    assert len(comment_texts(text)) == sum(1 for ln in text.splitlines() if "#" in ln)


@pytest.mark.parametrize("path", [p for p in FIXTURES if format_source(p.read_text(), str(p))[0] != p.read_text()]
                         + [ROOT / "circuits" / "hindlegs.circuit"], ids=_id)
def test_checked_model_unchanged(path):
    text = path.read_text()
    new, _ = format_source(text, str(path))
    assert _models(path, new) == _models(path, text)


def test_some_fixtures_do_change():
    # the fixtures are written tersely: the tests above check files that fmt rewrites
    changed = [p for p in FIXTURES if format_source(p.read_text(), str(p))[0] != p.read_text()]
    assert len(changed) >= 5


# ---------------------------------------------------------------- golden outputs

MESSY = '''

# A messy file
import "std/neurons.circuit"
param   a  = 1.5   # first
param long_name=2 # second
kind K( tau : time,g:1/time ) {
      input x : excitatory,y:inhibitory
  state v=0


        d(v)/dt = ( x-y - v ) /tau  # (1)
    when v>=1 { v = 0 }
  output max( 0,-v )
}
circuit C
{


    h = Interneuron(0.1,1,10 ms)
  quite_long = Interneuron(0.5, 0.2, 10 ms)  # q
    t = Tonic(1)
  k=K(10 ms,2 Hz)
    h -> quite_long 4.0
  quite_long -> h -2.0   # inhibition
    t->h 1


}
'''

MESSY_FORMATTED = '''# A messy file
import "std/neurons.circuit"
param a = 1.5        # first
param long_name = 2  # second

kind K(tau: time, g: 1/time) {
    input x: excitatory, y: inhibitory
    state v = 0

    d(v)/dt = (x - y - v) / tau  # (1)
    when v >= 1 { v = 0 }
    output max(0, -v)
}

circuit C {
    h          = Interneuron(0.1, 1,   10 ms)
    quite_long = Interneuron(0.5, 0.2, 10 ms)  # q
    t = Tonic(1)
    k = K(10 ms, 2 Hz)
    h          -> quite_long 4.0
    quite_long -> h          -2.0  # inhibition
    t          -> h          1
}
'''

# a feedback table and a parts block, unaligned; a header comment is kept as written
TABLES = '''import "std/moss.circuit"
parts P {
  window SynergyWindow
     feedforward FeedForward
  sensory Sensory
  gain VariableGain
}
module Leg {
    synergy swing in npg.flexor from onset + 10 ms to end {
        feedback (tau=5 ms) {
  #  s  s_off  K_p  K_v  muscle  w
            length(PB) 0.9 -3 0 -> TA 0.2
            length(PB) 0 0 0.2 s -> PB 0.04
                force(Sol) 0 N 0.01/N 0 s/N -> Gas 0.25
        }
    }
}
'''

TABLES_FORMATTED = '''import "std/moss.circuit"

parts P {
    window      SynergyWindow
    feedforward FeedForward
    sensory     Sensory
    gain        VariableGain
}

module Leg {
    synergy swing in npg.flexor from onset + 10 ms to end {
        feedback (tau = 5 ms) {
            #  s  s_off  K_p  K_v  muscle  w
            length(PB) 0.9 -3     0     -> TA  0.2
            length(PB) 0   0      0.2 s -> PB  0.04
            force(Sol) 0 N 0.01/N 0 s/N -> Gas 0.25
        }
    }
}
'''

# an author's padding (to line up with a header comment) is kept, a hanging sign too;
# a continuation line starts after its open parenthesis
PADDED = '''module M(ti: neuron,
     other) {
    # Table 2: from  to          w
    H   ->  H           4.0
    H   ->  IP         -2.0
    ti -> IP 1
}
'''

PADDED_FORMATTED = '''module M(ti: neuron,
         other) {
    # Table 2: from  to          w
    H   ->  H           4.0
    H   ->  IP         -2.0
    ti  ->  IP          1
}
'''


# line breaks stay where they are; continuation lines are indented; a lone `{` joins its line
LINES = '''import "std/neurons.circuit"
circuit C  # the circuit
{
    a = Interneuron(0.1,
    1, 10 ms)
    a
      -> a 1.0
  ; a -> a 2.0
}
'''

LINES_FORMATTED = '''import "std/neurons.circuit"

circuit C {  # the circuit
    a = Interneuron(0.1,
                    1, 10 ms)
    a
        -> a 1.0
    ; a -> a 2.0
}
'''


@pytest.mark.parametrize("messy, expected", [(MESSY, MESSY_FORMATTED), (TABLES, TABLES_FORMATTED),
                                             (PADDED, PADDED_FORMATTED), (LINES, LINES_FORMATTED)],
                         ids=["messy", "tables", "padded", "lines"])
def test_golden(messy, expected):
    new, diags = format_source(messy, "x.circuit")
    assert diags == ()
    assert new == expected
    assert format_source(expected, "x.circuit")[0] == expected
    assert syntax_key(new) == syntax_key(messy)


def test_messy_model_unchanged(tmp_path):
    p = tmp_path / "m.circuit"
    p.write_text(MESSY)
    new, _ = format_source(MESSY, str(p))
    assert _models(p, new) == _models(p, MESSY)
    assert len(_models(p, MESSY)) == 1


def test_one_line_blocks_and_statements_on_one_line_stay():
    src = "kind Z() { input a  output a }\ncircuit C { z = Z() }\n"
    assert format_source(src)[0] == src
    assert format_source("kind Z() {input a output a}\n")[0] == "kind Z() { input a  output a }\n"


def test_syntax_error_is_a_located_diagnostic():
    new, diags = format_source("circuit C {\n  a = = 1\n}\n", "bad.circuit")
    assert new is None
    assert diags[0].code == "E001" and (diags[0].span.line, diags[0].span.col) == (2, 7)


# ---------------------------------------------------------------- CLI


def test_cli_check_diff_and_write(tmp_path, capsys):
    messy = tmp_path / "m.circuit"
    messy.write_text(MESSY)
    good = tmp_path / "g.circuit"
    good.write_text(MESSY_FORMATTED)

    assert main(["fmt", "--check", str(good)]) == 0
    assert main(["fmt", "--check", str(good), str(messy)]) == 1
    out = capsys.readouterr().out
    assert f"would reformat {messy}" in out and str(good) not in out
    assert messy.read_text() == MESSY  # --check writes nothing

    assert main(["fmt", "--diff", str(messy)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"--- {messy} (original)\n+++ {messy} (formatted)\n")
    assert "+    quite_long -> h          -2.0  # inhibition" in out
    assert messy.read_text() == MESSY

    assert main(["fmt", str(tmp_path)]) == 0  # a folder: its .circuit files
    assert messy.read_text() == MESSY_FORMATTED
    assert [p.name for p in tmp_path.iterdir()] == ["m.circuit", "g.circuit"] or \
        sorted(p.name for p in tmp_path.iterdir()) == ["g.circuit", "m.circuit"]  # no temporary left behind
    assert main(["fmt", "--check", str(messy)]) == 0


def test_cli_syntax_error_left_untouched(tmp_path, capsys):
    bad = tmp_path / "bad.circuit"
    bad.write_text("circuit C {\n  a = = 1\n}\n")
    messy = tmp_path / "m.circuit"
    messy.write_text(MESSY)
    assert main(["fmt", str(bad), str(messy)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:2:7: error[E001]" in err and "^" in err
    assert bad.read_text() == "circuit C {\n  a = = 1\n}\n"
    assert messy.read_text() == MESSY_FORMATTED  # the other file is still formatted


def test_cli_missing_file(tmp_path, capsys):
    assert main(["fmt", str(tmp_path / "nope.circuit")]) == 1
    assert "E092" in capsys.readouterr().err
    binary = tmp_path / "b.circuit"
    binary.write_bytes(b"\xff\xfe circuit")
    assert main(["fmt", str(binary)]) == 1
    assert "error[E092]: cannot read file" in capsys.readouterr().err
    assert binary.read_bytes() == b"\xff\xfe circuit"


def test_cli_project_check_passes(capsys):
    assert main(["fmt", "--check", str(ROOT / "circuits"), str(ROOT / "examples")]) == 0


# ---------------------------------------------------------------- round trip

_SPACES = re.compile(r"(?<=\S)[ \t]+(?=\S)")


def _perturb(text: str, draws: list[int]) -> str:
    """The same tokens with other spacing: gaps of 1-4 spaces, indentation 0-7, extra blank lines."""
    out = []
    it = iter(draws * (len(text) // max(len(draws), 1) + 2))
    for line in text.splitlines():
        body = _SPACES.sub(lambda m: " " * (1 + next(it) % 4), line.strip())
        out.append(" " * (next(it) % 8) + body)
        if next(it) % 7 == 0:
            out.append("")
    return "\n".join(out) + "\n"


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(ALL), st.lists(st.integers(0, 100), min_size=1, max_size=40))
def test_round_trip_on_respaced_circuits(path, draws):
    text = _perturb(path.read_text(), draws)
    new, diags = format_source(text, str(path))
    assert diags == ()
    assert syntax_key(new, str(path)) == syntax_key(text, str(path))
    assert comment_texts(new) == comment_texts(text)
    assert format_source(new, str(path))[0] == new


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(ALL), st.lists(st.integers(0, 10_000), min_size=1, max_size=8))
def test_round_trip_with_other_line_breaks(path, draws):
    """Line breaks put between tokens (anywhere: newlines are whitespace) and indented at random."""
    from npgdsl.fmt import _parse_full, _tokens

    text = path.read_text()
    toks = [t.tok for t in _tokens(_parse_full(text)[0])]
    gaps = [(a.end_pos, b.start_pos) for a, b in zip(toks, toks[1:]) if a.end_line == b.line]
    for d in sorted({draws[0] * d % len(gaps) for d in draws}, reverse=True):
        s, e = gaps[d]
        text = text[:s] + "\n" + " " * (d % 13) + text[e:]
    key = syntax_key(text, str(path))
    new, diags = format_source(text, str(path))
    assert diags == ()
    assert syntax_key(new, str(path)) == key
    assert comment_texts(new) == comment_texts(text)
    assert format_source(new, str(path))[0] == new


def test_fmt_is_language_side_only():
    """npgdsl.fmt imports neither the body, the sweeps nor the CLI (a fresh interpreter)."""
    import os
    import subprocess
    import sys

    code = ("import sys, npgdsl.fmt; bad = [m for m in sys.modules if m.startswith(('npgdsl.body', "
            "'npgdsl.sweep', 'npgdsl.cli', 'npgdsl.run', 'numba'))]; print(bad); sys.exit(1 if bad else 0)")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert r.returncode == 0, r.stdout + r.stderr


def test_a_token_that_spans_lines_keeps_its_line():
    src = "kind K() {\n    state x = 0\n    d(x\n)/dt = 1  # c\n    output x\n}\n"
    assert format_source(src)[0] == src
    assert format_source(src.replace("    d(x", "  d(x"))[0] == src
