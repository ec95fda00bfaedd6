"""Issue 15: malformed inputs (tests/fixtures/reliability/) exit 1 with a stable code and a
location -- YAML alias bombs, recursive aliases, deep nesting, files that are not UTF-8 or not
what they should be, sweeps that are too big or named to escape their folder."""
from __future__ import annotations

from pathlib import Path

import pytest

from npgdsl.cli import main

ROOT = Path(__file__).resolve().parents[1]
F = "tests/fixtures/reliability"

# (argv, code, where the message starts: file:line:col or file, words of the message)
CASES = [
    (["sim", "hindlegs", "--set-file", f"{F}/set_recursive_alias.yaml"], "E090",
     f"{F}/set_recursive_alias.yaml:1:6", "recursive alias"),
    (["sim", f"{F}/scenario_recursive_alias.yaml"], "B050", f"{F}/scenario_recursive_alias.yaml:1:7", "recursive alias"),
    (["check", "--body", f"{F}/body_billion_laughs.yaml", "circuits/hindlegs.circuit"], "B001",
     f"{F}/body_billion_laughs.yaml:1:50", "aliases expand to more than 100,000 values"),
    (["sweep", f"{F}/sweep_billion_laughs.yaml"], "S001", f"{F}/sweep_billion_laughs.yaml:3:50", "aliases expand"),
    (["sim", "fictive", "--set-file", f"{F}/set_billion_laughs.yaml"], "E090", f"{F}/set_billion_laughs.yaml:1:50",
     "aliases expand"),
    (["sweep", f"{F}/sweep_deep_lists.yaml"], "S001", f"{F}/sweep_deep_lists.yaml:3:", "nesting depth"),
    (["sim", "fictive", "--set-file", f"{F}/set_latin1.yaml"], "E090", f"{F}/set_latin1.yaml:2:22",
     "not UTF-8 text (byte 0xe9)"),
    (["sim", "fictive", "--set-file", f"{F}/set_binary.yaml"], "E090", f"{F}/set_binary.yaml:2:118", "not UTF-8 text"),
    (["check", f"{F}/circuit_latin1.circuit"], "E092", f"{F}/circuit_latin1.circuit:2:6", "not UTF-8 text (byte 0xe9)"),
    (["sweep", f"{F}/sweep_escaping_name.yaml"], "S011", f"{F}/sweep_escaping_name.yaml:1:8", "is not a plain name"),
    (["sweep", f"{F}/sweep_billion_runs.yaml"], "S015", f"{F}/sweep_billion_runs.yaml:7:41",
     "num: 1,000,000,000 runs, more than the limit of 100,000"),
    (["sweep", f"{F}/sweep_product_too_big.yaml"], "S015", f"{F}/sweep_product_too_big.yaml:6:3", "1,000,000 runs"),
    (["analyze", f"{F}/not_a_trace.npz"], "E091", f"{F}/not_a_trace.npz", "not a trace"),
    (["plot", f"{F}/not_a_trace.npz"], "E091", f"{F}/not_a_trace.npz", "not a trace"),
    (["sim", f"{F}/compiled_bad_model"], "E091", f"{F}/compiled_bad_model/model.json:3:1", "not valid JSON"),
    (["sim", "examples/fictive.circuit", "--inputs", F, "--duration", "0.01"], "E091", F, "is a folder, not a file"),
    (["sim", "fictive", "--set-file", "/dev/zero"], "E090", "/dev/zero", "not a regular file"),
]


@pytest.mark.parametrize("argv,code,where,words", CASES, ids=[f"{c[0][0]}-{Path(c[2]).name}" for c in CASES])
def test_malformed_input_exits_1_located(argv, code, where, words, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert f"[{code}]" in err, err
    assert where in err and words in err, err


def test_the_sweep_limit_is_configurable(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("NPGDSL_MAX_SWEEP_RUNS", "10")
    assert main(["sweep", "examples/sweeps/fictive_sweep.yaml"]) == 1  # 5 x 4 = 20 runs
    assert "20 runs, more than the limit of 10" in capsys.readouterr().err


def test_yaml_places_are_kept_by_the_libyaml_composer(tmp_path):
    """The C composer gives the places the pure-Python one gave (body files are read with it)."""
    import yaml

    from npgdsl.io import yamlsrc

    text = (ROOT / "circuits" / "bodies" / "cat.yaml").read_text()

    def walk(n):
        yield n.tag, n.start_mark.line, n.start_mark.column, getattr(n, "value", None) if isinstance(n, yaml.ScalarNode) else None
        for c in (n.value if isinstance(n, yaml.SequenceNode) else [x for kv in n.value for x in kv]
                  if isinstance(n, yaml.MappingNode) else []):
            yield from walk(c)

    assert yamlsrc._LOADER is yaml.CSafeLoader
    assert list(walk(yaml.compose(text, Loader=yaml.CSafeLoader))) == list(walk(yaml.compose(text, Loader=yaml.SafeLoader)))


def test_a_yaml_file_is_composed_once_per_process_and_each_caller_gets_a_copy(tmp_path, monkeypatch):
    from npgdsl.io import yamlsrc

    p = tmp_path / "s.yaml"
    p.write_text("set:\n  a: 1\n")
    calls = []
    real = yamlsrc._compose
    monkeypatch.setattr(yamlsrc, "_compose", lambda *a: calls.append(a) or real(*a))
    a = yamlsrc.load_located(p)
    a.data["set"]["a"] = 99
    b = yamlsrc.load_located(tmp_path / "." / "s.yaml")
    assert b.data == {"set": {"a": 1}} and len(calls) == 1
    assert b.where(("set", "a")) == f"{tmp_path / '.' / 's.yaml'}:2:6"
    p.write_text("set:\n  a: 2\n  b: 3\n")  # changed: read again
    assert yamlsrc.load_located(p).data == {"set": {"a": 2, "b": 3}} and len(calls) == 2
