"""``npgc``: the command line of npgdsl.

Commands (``npgc COMMAND --help`` for each)::

    npgc check FILE...                 check circuits; diagnostics on stderr
    npgc fmt FILE... [--check|--diff]  rewrite circuits in the canonical layout
    npgc compile [FILE...] [-o DIR]    checked model JSON, kernel source, manifest
    npgc sim [TARGET] [options]        run a scenario, a .circuit or a compiled dir
    npgc analyze TRACE [--json]        gait summary of a trace
    npgc plot TRACE [-o DIR]           Fig. 6 of a trace (PNG, SVG, GIF)
    npgc view TRACE -o FILE.html       a body run in 3D in the browser (one HTML file)
    npgc sweep FILE [--workers N]      a parameter sweep (resumable; Dask with --scheduler)
    npgc tune FILE [--workers N]       CMA-ES tuning on a battery of perturbed runs
    npgc graph FILE                    the circuit as Graphviz DOT (SVG with dot)
    npgc export --lems FILE CIRCUIT    a bodyless circuit as LEMS (pylems runs it)
    npgc schema                        JSON schema of the checked model
    npgc passes                        the compiler's named passes
    npgc info                          versions and where the data files are
    npgc lsp                           the language server for editors (LSP over stdio)

Exit codes: 0 success; 1 a user error (invalid circuit, missing file, bad
``--set`` or CSV, bad usage), printed as ``error[CODE]: message`` without a
traceback; 2 an internal error (a bug in npgdsl; ``NPGDSL_DEBUG=1`` shows
the traceback).
"""
from __future__ import annotations

import dataclasses
import json
import os
import sys
import time as _time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Sequence

import typer

from . import __version__
from .cli_text import install as _install_text_values

_install_text_values()  # text options reach the commands without pydantic (npgdsl/cli_text.py)
from .io.atomic import atomic_write_bytes, atomic_write_text

# The target of `npgc sim` without TARGET (and so of `make sim`): the paper's
# hind-leg experiment (issue 4). The one place to change it.
DEFAULT_TARGET = "hindlegs"

# Scenarios that need no body: name -> (circuit file, description). The
# circuit is looked up in circuits/, then in examples/ (both ship in the wheel).
BODYLESS_SCENARIOS: dict[str, tuple[str, str]] = {
    "fictive": ("fictive.circuit",
                "fictive locomotion: one NPG without sensory input (H -> T1 strong enough to oscillate)"),
}

DEFAULT_DURATION = 5.0  # s, bodyless runs (a scenario file gives its own)
DEFAULT_DT = 0.5e-3  # s, bodyless runs
DEFAULT_OUT = "runs"

class _Console:
    """A rich Console made on first use (rich is not imported by `npgc --help` or `check`)."""

    def __init__(self, **kw):
        self._kw = kw
        self._console = None

    def __getattr__(self, name):
        return getattr(self.real(), name)

    # what makes rich call a stream a terminal although it is not a tty
    _FORCING = ("FORCE_COLOR", "TTY_INTERACTIVE", "TTY_COMPATIBLE")

    @property
    def is_terminal(self) -> bool:
        """rich's answer; for a stream that is no tty (a pipe, a file) without importing rich."""
        if self._console is None and not any(k in os.environ for k in self._FORCING):
            stream = sys.stderr if self._kw.get("stderr") else sys.stdout
            try:
                if not stream.isatty():
                    return False
            except (AttributeError, ValueError, OSError):  # a closed or foreign stream: ask rich
                pass
        return self.real().is_terminal

    def real(self):
        """The rich Console itself, for rich's own objects (a Progress enters it: `with console`)."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(**self._kw)
        return self._console


def Table(*args, **kw):  # noqa: N802 - rich's Table, imported on first use
    from rich.table import Table as _Table

    return _Table(*args, **kw)


def _print_pairs(rows) -> None:
    """Two columns on stdout, names and values, as rich's borderless table lays them out (the
    values wrapped at the terminal's width, or COLUMNS, else 80; names in bold on a terminal),
    without importing rich: the summary that ends every `npgc sim`."""
    import shutil
    import textwrap

    rows = [(str(k), str(v)) for k, v in rows]
    if not rows:
        return
    kw = max(len(k) for k, _ in rows)
    width = max(kw + 22, shutil.get_terminal_size((80, 24)).columns)
    try:
        bold = sys.stdout.isatty() and "NO_COLOR" not in os.environ
    except (AttributeError, ValueError):
        bold = False
    lines = []
    for k, v in rows:
        wrapped = [w for para in (v.splitlines() or [""])
                   for w in (textwrap.wrap(para, width - kw - 2, break_long_words=False, break_on_hyphens=False)
                             or [""])]
        name = f"\x1b[1m{k}\x1b[0m{' ' * (kw - len(k))}" if bold else k.ljust(kw)
        lines.append(f"{name}  {wrapped[0]}".rstrip())
        lines.extend(f"{' ' * kw}  {w}".rstrip() for w in wrapped[1:])
    sys.stdout.write("\n".join(lines) + "\n")


def _say(text: str) -> None:
    """A plain line on stdout (no rich markup: a path may hold brackets; rich not imported)."""
    sys.stdout.write(text + "\n")


out = _Console(highlight=False, soft_wrap=True)
err = _Console(stderr=True, highlight=False, soft_wrap=True)

app = typer.Typer(
    name="npgc",
    help="npgdsl: check, compile and run locomotor neural circuits (Maufroy, Kimura & Takase 2008).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain help: typer's rich help costs its start-up twice over (issue 12)
    context_settings={"help_option_names": ["-h", "--help"]},
)


# --------------------------------------------------------------------------
# Errors and small helpers
# --------------------------------------------------------------------------


def _user_error(code: str, message: str, hint: str | None = None):
    from .errors import UserError

    return UserError(code, message, hint)


def _print_user_error(e) -> None:
    sys.stderr.write(f"error[{e.code}]: {e.message}\n")
    if getattr(e, "hint", None):
        sys.stderr.write(f"help: {e.hint}\n")
    sys.stderr.flush()


def _require_file(path: str, what: str = "file") -> Path:
    p = Path(path)
    if not p.exists():
        from .errors import missing_file

        raise missing_file(path, what)
    return p


def _json_default(o: Any):
    import numpy as np

    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, Path):
        return str(o)
    raise TypeError(f"not JSON serialisable: {type(o).__name__}")


def _dumps(obj: Any) -> str:
    return json.dumps(obj, indent=2, default=_json_default, allow_nan=False) + "\n"


def _print_diagnostics(diagnostics) -> int:
    """Print diagnostics on stderr; return the number of errors."""
    from .diagnostics import render

    n = 0
    for d in diagnostics:
        sys.stderr.write(render(d) + "\n")
        if d.severity == "error":
            n += 1
    sys.stderr.flush()
    return n


def _check(paths: list[str], body_checker=None, require_circuit: bool = True):
    """Check circuit files; print diagnostics; raise Exit(1) on any error (a file without a
    circuit is E052 unless ``require_circuit`` is False). Returns the models."""
    return list(_check_result(paths, body_checker, require_circuit=require_circuit).models)


def _body_checker_for(body: Optional[str]):
    """A binding check against a body file or a scenario's body (and its legs)."""
    if body is None:
        return None
    from .body.bind import body_checker

    scen = _body_scenario_names()
    if body in scen:
        from .body.scenario import load_scenario

        sc = load_scenario(body)
        return body_checker(sc.body, sc.legs)
    if not Path(body).is_file():
        from .diagnostics import did_you_mean

        raise _user_error("E092", f"--body {body}: neither a body file nor a scenario",
                          did_you_mean(body, scen) or "give a body file (circuits/bodies/cat.yaml) or a scenario name")
    return body_checker(body)


def _check_result(paths: list[str], body_checker=None, through: str = "assemble", require_circuit: bool = True,
                  circuit_name: Optional[str] = None):
    from .frontend import check_files

    res = check_files(list(paths), body_checker=body_checker, through=through, require_circuit=require_circuit,
                      circuit=circuit_name)
    n_err = _print_diagnostics(res.diagnostics)
    if n_err or not res.ok:
        sys.stderr.write(f"{n_err} error{'s' if n_err != 1 else ''}\n")
        raise typer.Exit(1)
    return res


def _project_circuits() -> list[Path]:
    """The project's own circuits: the top-level ``.circuit`` files of circuits/ (not std/)."""
    from .resources import circuits_dir

    return sorted(circuits_dir().glob("*.circuit"))


# --------------------------------------------------------------------------
# Version and info
# --------------------------------------------------------------------------


def _info() -> dict[str, Any]:
    import platform

    from . import resources

    info: dict[str, Any] = {"npgdsl": __version__, "python": platform.python_version(),
                            "package": str(Path(__file__).resolve().parent)}
    for name in ("grammar", "codegen", "circuits"):
        try:
            info[f"{name}_dir"] = str(resources.data_dir(name))
        except FileNotFoundError:
            info[f"{name}_dir"] = None
    try:
        info["grammar_file"] = str(resources.grammar_path()) if resources.grammar_path().is_file() else None
    except FileNotFoundError:
        info["grammar_file"] = None
    for mod in ("numba", "numpy", "lark", "pydantic"):
        try:
            info[mod] = __import__(mod).__version__
        except Exception:  # noqa: BLE001 - informative only
            info[mod] = None
    try:
        from importlib.metadata import version

        info["dartpy"] = version("dartpy")
    except Exception:  # noqa: BLE001
        info["dartpy"] = None
    try:
        from .cache import cache_dir

        info["cache_dir"] = str(cache_dir())
    except Exception:  # noqa: BLE001 - the kernel cache may not be importable
        info["cache_dir"] = os.environ.get("NPGDSL_CACHE")
    return info


def _version_callback(value: bool) -> None:
    if value:
        out.print(f"npgc {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version_callback, is_eager=True,
                                 help="Print the version and exit."),
) -> None:
    """npgdsl: check, compile and run locomotor neural circuits (Maufroy, Kimura & Takase 2008)."""


@app.command()
def info(as_json: bool = typer.Option(False, "--json", help="Print as JSON.")) -> None:
    """Versions, and where the grammar, code templates, circuits and kernel cache are."""
    data = _info()
    if as_json:
        sys.stdout.write(_dumps(data))
        return
    _print_pairs(data.items())


# --------------------------------------------------------------------------
# check, schema, passes, graph
# --------------------------------------------------------------------------


@app.command()
def check(files: list[str] = typer.Argument(..., metavar="FILE...", help="Circuit files to check."),
          body: Optional[str] = typer.Option(None, "--body", metavar="BODY|SCENARIO",
                                             help="Also check the circuits' muscles, feet and legs against a body "
                                                  "file or a scenario's body (errors at the circuit's line)."),
          signals: bool = typer.Option(False, "--signals",
                                       help="Also list each circuit's signals: name, unit, what it reads (the "
                                            "columns of an --inputs CSV)."),
          circuit: Optional[str] = typer.Option(None, "--circuit", metavar="NAME",
                                                help="Check only this circuit of a file that holds several."),
          no_cache: bool = typer.Option(False, "--no-cache",
                                        help="Run every pass even when these files were checked clean before "
                                             "and nothing they depend on has changed.")) -> None:
    """Check circuits. Exit 0 when valid; otherwise every diagnostic on stderr and exit 1."""
    # a clean check of unchanged files is answered from the user cache (npgdsl.checkcache)
    keep = body is None and not no_cache
    if keep:
        from . import checkcache

        key = checkcache.command_key(files, (f"--circuit={circuit}", f"--signals={signals}"))
        said = checkcache.lookup(key)
        if said is not None:
            sys.stdout.write(said)
            return
    from .frontend import check_files

    res = check_files(list(files), body_checker=_body_checker_for(body), circuit=circuit)
    n_err = _print_diagnostics(res.diagnostics)
    if n_err or not res.ok:
        sys.stderr.write(f"{n_err} error{'s' if n_err != 1 else ''}\n")
        raise typer.Exit(1)
    lines = []
    for m in res.models:
        lines.append(f"{m.name}: ok ({len(m.neurons)} neurons, {len(m.synapses)} synapses, "
                     f"{len(m.symbols)} parameters, {len(m.signals)} signals)")
        if signals:
            from .units import format_dim

            for sg in m.signals:
                lines.append(f"  {sg.name:28s} {format_dim(sg.dim) or '1':6s} {sg.quantity} of {sg.subject} "
                             f"({sg.leg or 'circuit'})")
    roots = {os.path.realpath(m.sources[0].path) for m in res.models if m.sources}
    for f in files if circuit is None else ():  # a library (kinds and modules, no circuit): say what it holds
        if os.path.realpath(f) not in roots:
            from .lang.passes.parse import parse_file as parse
            from .syntax import KindDecl, ModuleDecl

            tree, _ = parse(Path(f).read_text(encoding="utf-8"), f)
            nk = sum(isinstance(i, KindDecl) for i in tree.items) if tree else 0
            nm = sum(isinstance(i, ModuleDecl) for i in tree.items) if tree else 0
            lines.append(f"{f}: ok, a library ({nk} kinds, {nm} modules; no circuit to run)")
    said = "".join(line + "\n" for line in lines)
    sys.stdout.write(said)
    if keep and not res.diagnostics:
        checkcache.store(key, res.inputs, said)


@app.command("fmt")
def fmt_(files: list[str] = typer.Argument(..., metavar="FILE...", help="Circuit files (or folders of them)."),
         check: bool = typer.Option(False, "--check", help="Write nothing; list the files that would change, exit 1 if any."),
         diff: bool = typer.Option(False, "--diff", help="Write nothing; print a unified diff of each change.")) -> None:
    """Rewrite circuit files in the canonical layout (comments kept, tables aligned)."""
    from .fmt import run

    raise typer.Exit(run(files, check=check, diff=diff))


@app.command()
def lsp() -> None:
    """Run the language server (LSP over stdio) for editors: docs/editor.md."""
    try:
        from .lsp.server import main as serve
    except ImportError as e:  # pygls is a dependency; a partial install may lack it
        raise _user_error("E092", f"the language server needs pygls: {e}", "pip install pygls==2.1.1") from None
    serve()


@app.command()
def schema() -> None:
    """Print the JSON schema of the checked model."""
    from .model import CheckedModel

    sys.stdout.write(_dumps(CheckedModel.model_json_schema()))


def _passes() -> list[tuple[str, str]]:
    from .frontend import PASSES

    return [(str(name), str(doc)) for name, doc in PASSES]


@app.command()
def passes() -> None:
    """List the compiler's named passes, in order."""
    rows = _passes()
    t = Table(show_header=True, box=None)
    t.add_column("pass")
    t.add_column("what it does")
    for name, doc in rows:
        t.add_row(name, doc)
    out.print(t)


@app.command()
def graph(
    file: str = typer.Argument(..., help="A circuit file."),
    output: Optional[Path] = typer.Option(None, "-o", "--output",
                                          help="Write the DOT here (and an SVG beside it when Graphviz is installed)."),
) -> None:
    """The circuit as a Graphviz graph: DOT on stdout, or to -o; SVG when `dot` exists."""
    from . import dot

    _require_file(file, "circuit file")
    models = _check([file])
    for m in models:
        text = dot.to_dot(m, _weights(m))
        if output is None:
            sys.stdout.write(text)
            continue
        target = output if len(models) == 1 else output.with_name(f"{output.stem}_{m.name}{output.suffix}")
        if target.suffix == ".svg":
            atomic_write_bytes(target, dot.dot_to_svg(text))
            err.print(f"wrote {target}")
            continue
        atomic_write_text(target, text)
        err.print(f"wrote {target}")
        if dot.have_dot():
            svg = target.with_suffix(".svg")
            atomic_write_bytes(svg, dot.dot_to_svg(text))
            err.print(f"wrote {svg}")
        else:
            err.print("note: Graphviz `dot` is not installed: no SVG (render with `dot -Tsvg`)")


def _weights(model) -> dict[str, float]:
    from .lang.symbols import evaluate_symbols

    try:
        return evaluate_symbols(model)
    except Exception:  # noqa: BLE001 - labels only
        return {}


# --------------------------------------------------------------------------
# compile
# --------------------------------------------------------------------------


def _versions() -> dict[str, str]:
    import platform

    import llvmlite
    import numba
    import numpy

    return {"npgdsl": __version__, "numba": numba.__version__, "llvmlite": llvmlite.__version__,
            "numpy": numpy.__version__, "python": platform.python_version()}


def _compile_one(model, layout, src, dest: Path, jit: bool) -> dict[str, Any]:
    """Write model.json, the kernel source and manifest.json for ``model`` (with its layout and
    generated kernel source, from the driver) into ``dest``."""
    import hashlib

    from .cache import kernel_hash, kernel_name, load_kernel
    name = kernel_name(src)
    model_json = model.model_dump_json(indent=2) + "\n"
    from .io.atomic import ensure_dir

    ensure_dir(dest, "compiled output")
    atomic_write_text(dest / "model.json", model_json)
    atomic_write_text(dest / f"{name}.py", src.text)
    manifest: dict[str, Any] = {
        "circuit": model.name,
        "schema_version": model.schema_version,
        "model": "model.json",
        "model_sha256": hashlib.sha256(model_json.encode()).hexdigest(),
        "kernel": f"{name}.py",
        "kernel_module": name,
        "kernel_hash": kernel_hash(src),
        "kernel_source_sha256": hashlib.sha256(src.text.encode()).hexdigest(),
        "versions": _versions(),
        "sources": [{"path": s.path, "sha256": s.sha256} for s in model.sources],
        "counts": {"neurons": layout.n_neurons, "synapses": layout.n_synapses, "signals": layout.n_signals,
                   "symbols": len(model.symbols), "state": layout.n_x, "params": layout.n_p},
    }
    if jit:
        k = load_kernel(src)
        manifest["cache"] = str(k.path)
    atomic_write_text(dest / "manifest.json", _dumps(manifest))
    return manifest


def _dump_value(v: Any) -> tuple[str, str]:
    """(file extension, text) of a pass's value."""
    import dataclasses
    import pprint

    from pydantic import BaseModel

    if isinstance(v, BaseModel):
        return "json", v.model_dump_json(indent=2) + "\n"
    if hasattr(v, "text") and isinstance(getattr(v, "text"), str):  # KernelSource
        return "py", v.text
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        try:
            return "json", json.dumps(dataclasses.asdict(v), indent=2, default=str) + "\n"
        except (TypeError, ValueError, RecursionError):
            pass
    return "txt", pprint.pformat(v, width=110, compact=True) + "\n"


def _pass_value(res, model, name: str):
    """The value pass ``name`` produced for ``model`` (the driver keeps every pass's value);
    E098 for a pass that does not exist or keeps no value."""
    names = [n for n, _ in _passes()]
    if name not in names:
        from .diagnostics import did_you_mean

        raise _user_error("E089", f"--dump {name}: no pass named {name!r}",
                          did_you_mean(name, names) or "see `npgc passes`")
    v = res.stages.get(name)
    if isinstance(v, dict) and model.name in v:
        v = v[model.name]
    if v is None or isinstance(v, dict) and not v:
        raise _user_error("E089", f"--dump {name}: pass {name!r} keeps no value to dump (it only produces "
                                  f"diagnostics)",
                          "dump one of: " + ", ".join(n for n in names if res.stages.get(n)))
    return v


@app.command("compile")
def compile_(
    files: Optional[list[str]] = typer.Argument(None, metavar="[FILE...]",
                                                help="Circuit files (default: the project's circuits)."),
    output: Path = typer.Option(Path("build"), "-o", "--output", help="Output folder; one sub-folder per circuit."),
    dump: Optional[list[str]] = typer.Option(None, "--dump", metavar="PASS",
                                             help="Also write the value a pass produced (see `npgc passes`)."),
    jit: bool = typer.Option(False, "--jit/--no-jit", help="Also JIT the kernel into the cache (no JIT at sim)."),
) -> None:
    """Compile circuits: checked model JSON, generated kernel source, manifest (hashes, versions)."""
    paths = list(files) if files else [str(p) for p in _project_circuits()]
    if not paths:
        raise _user_error("E052", "no circuit to compile", "give FILE arguments, or run inside the repository")
    res = _check_result(paths, through="codegen")
    # every --dump resolved before anything is written: a bad one writes nothing
    dumps = {m.name: [(name, *_dump_value(_pass_value(res, m, name))) for name in dump or ()] for m in res.models}
    for m in res.models:
        dest = output / m.name
        manifest = _compile_one(m, res.stages["lower"][m.name], res.stages["codegen"][m.name], dest, jit)
        out.print(f"{m.name}: {dest}/ (model.json, {manifest['kernel']}, manifest.json)")
        for name, ext, text in dumps[m.name]:
            path = atomic_write_text(dest / f"pass_{name}.{ext}", text)
            out.print(f"  pass {name}: {path}")


# --------------------------------------------------------------------------
# sim
# --------------------------------------------------------------------------


@dataclass
class Target:
    name: str  # used for output file names
    kind: str  # "scenario" | "circuit" | "compiled"
    model: Any = None
    scenario: Any = None  # a body scenario object (npgdsl.body.scenario), if any
    description: str = ""
    extra: dict = field(default_factory=dict)


def _find_bodyless_circuit(filename: str) -> Path | None:
    from .resources import circuits_dir, data_dir

    candidates = [circuits_dir() / filename]
    try:
        candidates.append(data_dir("examples") / filename)
    except FileNotFoundError:
        pass
    return next((c for c in candidates if c.is_file()), None)


def _scenario_circuit(sc) -> Path:
    """The controller a body scenario runs: its file's ``circuit`` key if it has one, else
    ``circuits/<scenario>.circuit``."""
    from .resources import circuits_dir

    name = getattr(sc, "circuit", None) or f"{sc.name}.circuit"
    p = Path(name)
    if not p.is_absolute():
        p = circuits_dir() / p
    if not p.is_file():
        raise _user_error("E092", f"the circuit of scenario {sc.name!r} is not installed: {p}")
    return p


def _body_scenarios() -> dict[str, str]:
    """name -> description of the body's scenario files (circuits/scenarios/*.yaml)."""
    from .body import scenario as sc

    return {name: doc for name, doc in sc.list_scenarios()}


def _body_scenario_names() -> list[str]:
    """The body scenarios' names, without loading them (nor importing the body)."""
    from .body.catalog import scenario_names

    return scenario_names()


def scenarios() -> dict[str, str]:
    """Every named scenario and its one-line description."""
    names: dict[str, str] = {}
    for n, (fname, desc) in BODYLESS_SCENARIOS.items():
        if _find_bodyless_circuit(fname) is not None:
            names[n] = desc
    names.update(_body_scenarios())
    return dict(sorted(names.items()))


def _resolve_target(target: str, circuit: Optional[str] = None) -> Target:
    p = Path(target)
    if circuit is not None and target not in _body_scenario_names() and p.suffix not in (".yaml", ".yml", ".circuit"):
        raise _user_error("E092", f"--circuit needs a body scenario or a .circuit file as TARGET, not {target!r}",
                          "e.g. npgc sim hindlegs --circuit my_legs.circuit, or npgc sim two.circuit --circuit B")
    # a scenario's name wins over a folder of the same name that is not a compiled output
    # (e.g. the output folder of an earlier `npgc sim free --out free/`)
    named = target in _body_scenario_names() or target in BODYLESS_SCENARIOS
    if p.is_dir() and not (named and not (p / "manifest.json").is_file()):
        man = p / "manifest.json"
        if not man.is_file():
            raise _user_error("E092", f"{p} is not a compiled output (no manifest.json)",
                              "make one with `npgc compile FILE -o DIR`, or give a .circuit file or a scenario name")
        from .compiled import load_compiled

        model, manifest = load_compiled(p)
        return Target(name=model.name, kind="compiled", model=model, extra={"manifest": manifest})
    if p.suffix in (".yaml", ".yml") and p.is_file() and not named:
        from .body.scenario import load_scenario

        sc = load_scenario(p)  # a scenario file of one's own (B05x errors if it is not one)
        return _scenario_target(p.stem, sc, circuit, sc.doc)
    if p.suffix == ".circuit" or (p.exists() and not named):
        _require_file(target, "circuit file")
        models = list(_check_result([target], circuit_name=circuit).models)
        if len(models) != 1:
            names = ", ".join(m.name for m in models)
            raise _user_error("E052", f"{target} defines {len(models)} circuits ({names}); sim runs one",
                              f"pick one with --circuit NAME, e.g. --circuit {models[0].name}")
        return Target(name=p.stem if circuit is None else circuit, kind="circuit", model=models[0])
    if target in _body_scenario_names():
        from .body.scenario import load_scenario

        sc = load_scenario(target)
        return _scenario_target(target, sc, circuit, sc.doc)
    if target in BODYLESS_SCENARIOS:
        fname, desc = BODYLESS_SCENARIOS[target]
        path = _find_bodyless_circuit(fname)
        if path is None:
            raise _user_error("E092", f"the circuit of scenario {target!r} ({fname}) is not installed")
        models = _check([str(path)])
        return Target(name=target, kind="scenario", model=models[0], description=desc)
    from .diagnostics import did_you_mean

    known = scenarios()
    hint = did_you_mean(target, known) or ("scenarios: " + ", ".join(known) if known else None)
    raise _user_error("E092", f"no such file, compiled output or scenario: {target}", hint)


def _scenario_target(name: str, sc, circuit: Optional[str], description: str) -> Target:
    """A body scenario with its circuit (``--circuit``, else the scenario's), checked against
    the scenario's body."""
    if circuit is not None:
        _require_file(circuit, "circuit file")
    path = Path(circuit) if circuit is not None else _scenario_circuit(sc)
    from .body.bind import body_checker

    models = _check([str(path)], body_checker(sc.body, sc.legs))
    if len(models) != 1:
        raise _user_error("E052", f"{path} defines {len(models)} circuits; sim runs one")
    return Target(name=name, kind="scenario", model=models[0], scenario=sc, description=description)


def _out_paths(out_arg: Optional[str], name: str) -> tuple[Path, Path]:
    """(trace .npz, summary .json) for --out: a .npz file, or a folder (default runs/)."""
    o = Path(out_arg) if out_arg else Path(DEFAULT_OUT)
    if o.suffix == ".npz":
        return o, o.with_suffix(".summary.json")
    return o / f"{name}.npz", o / f"{name}.summary.json"


def _namespace(t: Target):
    """The target's one parameter namespace (circuit symbols, scenario parameters, body values,
    the run's dt without a body: npgdsl.params)."""
    from .params import Namespace

    return Namespace(t.model, t.scenario, run_dt=DEFAULT_DT if t.scenario is None else None)


def _check_set_file_entries(ns, entries) -> None:
    """Each entry of the --set-file files, checked on its own so that a mistake is reported at
    its ``file:line:col``."""
    from .errors import UserError

    for e in entries:
        try:
            ns.assign([(e.name, e.text())])
        except UserError as x:
            raise e.error_from(x) from None


def _record_every(record_dt: Optional[float], dt: float) -> Optional[int]:
    """Steps between recorded rows for --record-dt (None: the circuit's `record every`, or every step)."""
    if record_dt is None:
        return None
    from .run import record_every_of

    return record_every_of(record_dt, dt)


def _simulate(t: Target, duration: Optional[float], dt: Optional[float], sets: list[str], inputs: Optional[str],
              progress=None, event_texts=(), record=None, record_dt: Optional[float] = None,
              record_inputs: bool = False, save_state: Optional[str] = None):
    """Run the target; returns (Trace with ``meta`` completed with steps and timings, status, message)."""
    from .events import parse_event_text
    from .io.trace import Trace

    events = [parse_event_text(e, t.scenario.body_names() if t.scenario is not None else None)
              for e in event_texts or ()]

    t0 = _time.perf_counter()
    status, message = "ok", None
    if t.scenario is not None:
        if inputs is not None:
            raise _user_error("E091", "--inputs scripts the signals of a bodyless run; a body scenario "
                                      "computes its signals", "drop --inputs, or give a .circuit file")
        from .body.sim import run_circuit
        from .lang.symbols import Overrides

        ns = _namespace(t)
        given = ns.assign(sets)
        sc = t.scenario.with_values({**given.scenario, **({"dt": dt} if dt is not None else {})})
        # circuit symbols: the scenario's set_files first, then --set-file and --set
        overrides = Overrides({**ns.base_circuit, **given.circuit},
                              {**{k: e.text() for k, e in t.scenario.circuit_sets.items()},
                               **{k: given.texts[k] for k in given.circuit}})
        if record_dt is not None:
            raise _user_error("E090", "--record-dt is for runs without a body; a body scenario records every "
                                      "record_dt", f"--set record_dt={record_dt:g}s")
        if record_inputs:
            raise _user_error("E091", "--record-inputs records an --inputs CSV; a body scenario computes its signals")
        res, comp = run_circuit(t.model, sc, overrides=overrides,
                                duration=duration, progress=progress, events=events, record=record)
        import numpy as np

        if save_state is not None and res.status == "ok":  # a run that stopped has no state to start from
            from .body.snapshot import end_state, write_state

            t_end = res.steps * sc.params["dt"]
            write_state(save_state, end_state(sc, comp.layout, res), ns,
                        f"The state of {t.name} at t = {t_end:.6g} s, after its last step (npgc sim --save-state).\n"
                        f"Start a run here: npgc sim {t.name} --set-file {save_state}")

        arrays = dict(res.trace)
        time_ = np.asarray(arrays.pop("time"))
        meta = dict(res.meta)
        meta.update({"circuit": t.model.name, "steps": res.steps, "wall_time": res.wall,
                     "realtime_factor": res.realtime_factor if res.wall > 0 else None})
        trace = Trace(time=time_, outputs=arrays, meta=meta)
        status, message = res.status, res.message
        if meta.get("loop_fallback"):  # the same motion, several times slower: say so
            err.print(f"warning: the body loop ran in Python, not compiled: {meta['loop_fallback']} "
                      f"(the run's metadata records it as loop_fallback)")
    else:
        from .run import simulate
        from .lang.symbols import Overrides

        given = _namespace(t).assign(sets)
        overrides = Overrides(given.circuit, {k: given.texts[k] for k in given.circuit})
        step = dt if dt is not None else given.run.get("dt", DEFAULT_DT)
        trace = simulate(t.model, DEFAULT_DURATION if duration is None else duration, step, overrides,
                         inputs=inputs, events=events, record=record, record_inputs=record_inputs,
                         record_every=_record_every(record_dt, step))
        status, message = trace.meta.get("status", "ok"), trace.meta.get("message")
        for w in trace.meta.get("warnings", ()):
            err.print(f"warning: {w}")
    wall = _time.perf_counter() - t0
    meta = trace.meta
    meta.setdefault("steps", meta.get("n_steps", max(0, len(trace.time) - 1)))
    meta.setdefault("wall_time", wall)
    run_s = meta.get("run_seconds") or wall
    sim_s = float(trace.time[-1] - trace.time[0]) if len(trace.time) else 0.0
    meta.setdefault("realtime_factor", sim_s / run_s if run_s > 0 else None)
    meta["status"] = status
    if message:
        meta["message"] = message
    return trace, status, message


def _trace_sha256(path: Path) -> str:
    """The trace file's sha256, in its summary: a reader can tell that the two belong together."""
    from .io.trace import file_sha256

    return file_sha256(path)


def _write_trace(trace, path: Path) -> Path:
    from .io.trace import write_npz

    return write_npz(path, trace)


@app.command()
def sim(
    target: Optional[str] = typer.Argument(None, help=f"A scenario name (see --list), a scenario .yaml file, a "
                                                      f".circuit file, or a compiled output folder. "
                                                      f"Default: {DEFAULT_TARGET}."),
    duration: Optional[float] = typer.Option(None, "--duration", "-t", min=0.0,
                                             help=f"Simulated time, s (default: the scenario's, else {DEFAULT_DURATION:g})."),
    dt: Optional[float] = typer.Option(None, "--dt", min=0.0,
                                       help=f"Time step, s (default: the scenario's, else {DEFAULT_DT:g})."),
    sets: Optional[list[str]] = typer.Option(None, "--set", metavar="NAME=VALUE",
                                             help="Override a parameter (repeatable), e.g. --set fb_tau=10ms."),
    set_files: Optional[list[str]] = typer.Option(None, "--set-file", metavar="YAML",
                                                  help="Overrides from a file (`set:` NAME: VALUE, as `npgc tune` "
                                                       "writes best.yaml); --set wins over it."),
    inputs: Optional[str] = typer.Option(None, "--inputs", metavar="CSV",
                                         help="Sensory signals: a CSV with a time column and one column per signal."),
    out_path: Optional[str] = typer.Option(None, "--out", "-o", metavar="PATH",
                                           help=f"Trace file (.npz) or folder (default {DEFAULT_OUT}/)."),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON on stdout."),
    list_: bool = typer.Option(False, "--list", help="List the named scenarios and exit."),
    list_params: bool = typer.Option(False, "--list-params",
                                     help="List the parameters of TARGET that --set overrides (circuit symbols, "
                                          "scenario parameters, body values body.<key path>), and exit."),
    filter_: Optional[str] = typer.Option(None, "--filter", metavar="PATTERN",
                                          help="With --list-params: only the names matching PATTERN (a glob such "
                                               "as 'body.*.IP.*', or a substring such as 'body.')."),
    plot: bool = typer.Option(False, "--plot", help="Also draw the figures (Fig. 6) beside the trace."),
    settle: float = typer.Option(2.0, "--settle", min=0.0, help="Seconds skipped before the gait analysis."),
    circuit: Optional[str] = typer.Option(None, "--circuit", metavar="FILE|NAME",
                                          help="With a body scenario: run this circuit file instead of the "
                                               "scenario's own (checked against the scenario's body first). With a "
                                               ".circuit file that holds several circuits: the one to run."),
    event_texts: Optional[list[str]] = typer.Option(None, "--event", metavar="'KIND KEY=VALUE ...'",
                                                    help="A scenario event (repeatable; docs/scenarios.md), e.g. "
                                                         "--event 'impulse body=trunk t=5s J=0,0.5,0 N*s'."),
    record: Optional[list[str]] = typer.Option(None, "--record", metavar="GLOB",
                                               help="Record these neuron outputs and states (repeatable globs, e.g. "
                                                    "'*.extensor.*' or 'LH.npg.extensor.H.xp'; default every output)."),
    record_dt: Optional[float] = typer.Option(None, "--record-dt", metavar="SECONDS",
                                              help="Without a body: record every SECONDS (a multiple of --dt)."),
    record_inputs: bool = typer.Option(False, "--record-inputs",
                                       help="Without a body: also record the --inputs signals (keys: their names)."),
    integrator: Optional[str] = typer.Option(None, "--integrator", metavar="exp_euler|rk4",
                                             help="How the ODEs are stepped: exponential Euler (the default) or "
                                                  "fourth-order Runge-Kutta (docs/language.md, Integration)."),
    save_state: Optional[str] = typer.Option(None, "--save-state", metavar="YAML",
                                             help="With a body scenario: write the run's whole state at its end "
                                                  "as an overrides file (a later run starts there with --set-file "
                                                  "or a scenario's set_files; docs/scenarios.md)."),
) -> None:
    """Run a circuit (fictive, scripted with --inputs, or coupled with a body) and write its trace."""
    import math

    for opt, v in (("--duration", duration), ("--dt", dt)):  # one guard for every kind of run
        if v is not None and not (v > 0 and math.isfinite(v)):
            raise _user_error("E095", f"{opt} must be a positive time in seconds, got {v!r}",
                              "e.g. --duration 2 --dt 0.0005")
    if list_:
        sc = scenarios()
        if as_json:
            sys.stdout.write(_dumps(sc))
            return
        t = Table(show_header=True, box=None)
        t.add_column("scenario")
        t.add_column("description")
        for n, d in sc.items():
            t.add_row(n + (" (default)" if n == DEFAULT_TARGET else ""), d)
        out.print(t)
        return
    entries = []
    if set_files:  # issue 5: the overrides file of `npgc tune` (npgdsl/sweep)
        from .io.setfile import read_set_file

        for f in set_files:
            _require_file(f, "--set-file")
            entries += read_set_file(f, "E090", "E090")
        sets = [f"{e.name}={e.text()}" for e in entries] + list(sets or ())
    for s in sets or ():
        if "=" not in s:
            raise _user_error("E090", f"bad --set {s!r}: expected NAME=VALUE", "e.g. --set fb_tau=10ms")
    if list_params:
        _list_params(_resolve_target(target or DEFAULT_TARGET, circuit), as_json, filter_, list(sets or ()))
        return
    if inputs is not None:
        _require_file(inputs, "inputs file")
    tgt = _resolve_target(target or DEFAULT_TARGET, circuit)
    if integrator is not None:
        if integrator not in ("exp_euler", "rk4"):
            raise _user_error("E090", f"--integrator {integrator!r}: the integrators are exp_euler and rk4")
        tgt = dataclasses.replace(tgt, model=tgt.model.model_copy(update={"integrator": integrator}))
    if entries:  # built again by the run: only when there are --set-file entries to check
        _check_set_file_entries(_namespace(tgt), entries)
    trace_path, summary_path = _out_paths(out_path, tgt.name)
    from .io.atomic import check_writable  # issue 15: before the run, not after it

    check_writable(trace_path, "trace"), check_writable(summary_path, "summary")
    if save_state is not None:
        if tgt.scenario is None:
            raise _user_error("E091", "--save-state saves a body run's state; this target has no body",
                              "give a body scenario (npgc sim --list)")
        check_writable(save_state, "state file")
    with _progress(f"simulating {tgt.name}", enabled=not as_json and tgt.scenario is not None) as bar, \
            _activity(f"simulating {tgt.name}", enabled=not as_json and tgt.scenario is None):
        trace, run_status, message = _simulate(tgt, duration, dt, list(sets or ()), inputs, progress=bar,
                                               event_texts=event_texts, record=record, record_dt=record_dt,
                                               record_inputs=record_inputs, save_state=save_state)
    meta = trace.meta
    trace_path = _write_trace(trace, trace_path)

    from .analysis import analyze

    summary = analyze(trace, settle=settle, meta=meta)
    sim_time = float(trace.time[-1]) if len(trace.time) else 0.0
    record = {"target": target or DEFAULT_TARGET, "kind": tgt.kind,
              "circuit": meta.get("circuit") or getattr(tgt.model, "name", None),
              "trace": str(trace_path), "trace_sha256": _trace_sha256(trace_path), "duration": sim_time, "dt": meta.get("dt", dt),
              "overrides": list(sets or ()), "status": run_status, "message": message,
              **({"scenario_set_files": list(tgt.scenario.set_files)}
                 if tgt.scenario is not None and tgt.scenario.set_files else {}),
              **json.loads(summary.model_dump_json())}
    if plot:
        from .plots import plot_trace

        with _activity("drawing figures", enabled=not as_json):
            res = plot_trace(trace, trace_path.parent, stem=trace_path.stem, settle=settle, gif=True,
                             title=f"{tgt.name} ({sim_time:g} s)", footfall=True)
        record["figures"] = [str(p) for p in res.files]
        record["figure_notes"] = list(res.notes)
    atomic_write_text(summary_path, _dumps(record))
    if as_json:
        sys.stdout.write(_dumps(record))
    else:
        _print_summary(record, summary, summary_path)
    if run_status != "ok":
        raise _user_error("E096", message or f"the run stopped: {run_status}",
                          f"the trace up to that point is in {trace_path}")


def _list_params(tgt: Target, as_json: bool, pattern: Optional[str] = None, sets: Sequence[str] = ()) -> None:
    """The overridable parameters of a target (npgdsl.params.Namespace): its circuit's symbols,
    its scenario's parameters and body values, those matching ``pattern`` (a glob, or a
    substring), each with its value after ``sets`` (the command line's --set)."""
    ns = _namespace(tgt)
    rows = ns.rows(ns.assign(sets), pattern)
    if as_json:  # JSON has no infinity: a window that never closes (t_end = inf) is "inf"
        import math

        for r in rows:
            if isinstance(r["value"], float) and not math.isfinite(r["value"]):
                r["value"] = str(r["value"])
        sys.stdout.write(_dumps(rows))
        return
    t = Table(show_header=True, box=None)
    cells = [(r["name"], f"{r['value']:g}" if isinstance(r["value"], (int, float)) else str(r["value"]),
              r["unit"], r["origin"] + (" (--set)" if r["set"] else ""), r["doc"]) for r in rows]
    for i, c in enumerate(("name", "value (SI)", "unit", "origin")):  # never cut a name or a value
        t.add_column(c, no_wrap=True, min_width=max([len(c)] + [len(x[i]) for x in cells]))
    t.add_column("doc")
    for x in cells:
        t.add_row(*x)
    out.print(t)


class _progress:
    """A progress bar of simulated time on stderr (terminals only) for body runs, whose loop
    reports its progress; the context value is the callback ``(t, T)`` or None."""

    def __init__(self, what: str, enabled: bool = True):
        self.what = what
        self.enabled = enabled and err.is_terminal
        self.prog = None
        self.task = None

    def __enter__(self):
        if not self.enabled:
            return None
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        self.prog = Progress(TextColumn("{task.description}"), BarColumn(),
                             TextColumn("{task.completed:.1f}/{task.total:.1f} s simulated"),
                             TimeElapsedColumn(), TimeRemainingColumn(), console=err.real(), transient=True)
        self.prog.__enter__()
        self.task = self.prog.add_task(self.what, total=1.0)

        def update(t: float, total: float) -> None:
            self.prog.update(self.task, completed=t, total=total)

        return update

    def __exit__(self, *a):
        if self.prog is not None:
            return self.prog.__exit__(*a)
        return False


def _activity(what: str, enabled: bool = True):
    """A spinner with the elapsed time on stderr while a long step runs (terminals only).

    The runs are single compiled calls (bodyless) or one loop in npgdsl.body.sim without
    a progress hook, so the honest display is elapsed time, not a percentage."""
    if not (enabled and err.is_terminal):
        return _nullcontext()
    from rich.progress import Progress, SpinnerColumn, TextColumn, TimeElapsedColumn

    prog = Progress(SpinnerColumn(), TextColumn("{task.description}"), TimeElapsedColumn(),
                    console=err.real(), transient=True)

    class _Ctx:
        def __enter__(self):
            prog.__enter__()
            prog.add_task(what, total=None)
            return self

        def __exit__(self, *a):
            return prog.__exit__(*a)

    return _Ctx()


class _nullcontext:
    def __enter__(self):
        return self

    def __exit__(self, *a):
        return False


def _print_summary(record: dict, summary, summary_path: Path | None) -> None:
    rows = [(k, record[k]) for k in ("target", "circuit", "trace") if record.get(k)]
    if record.get("duration") is not None:
        rows.append(("simulated", f"{record['duration']:g} s" + (f" at dt {record['dt']:g} s" if record.get("dt") else "")))
    if summary.wall_time is not None:
        rows.append(("wall time", f"{summary.wall_time:.2f} s"))
    rows.extend(summary.table())
    rows.extend(("note", n) for n in summary.notes)
    rows.extend(("figure", f) for f in record.get("figures", ()))
    rows.extend(("note", n) for n in record.get("figure_notes", ()))
    if summary_path is not None:
        rows.append(("summary", summary_path))
    _print_pairs(rows)


# --------------------------------------------------------------------------
# analyze, plot
# --------------------------------------------------------------------------


def _load_trace(path: str) -> dict[str, Any]:
    import numpy as np

    _require_file(path, "trace")
    from .compiled import is_npz

    if not is_npz(path):
        raise _user_error("E091", f"{path}: not a trace (an .npz file is a zip archive; this is not one)",
                          "traces are written by `npgc sim`")
    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except (OSError, ValueError) as e:
        raise _user_error("E091", f"{path} is not a readable trace (.npz): {e}",
                          "traces are written by `npgc sim`; numpy.load must open them") from None


@app.command("export")
def export_(
    circuit: str = typer.Argument(..., metavar="CIRCUIT", help="A .circuit file, a compiled output folder, or "
                                                               "a bodyless scenario name (fictive)."),
    lems: str = typer.Option(..., "--lems", metavar="FILE", help="Write a LEMS file that pylems runs "
                                                                 "(docs/exchange.md)."),
    duration: Optional[float] = typer.Option(None, "--duration", "-t", min=0.0,
                                             help=f"The Simulation's length, s (default {DEFAULT_DURATION:g})."),
    dt: Optional[float] = typer.Option(None, "--dt", min=0.0, help=f"The Simulation's step, s (default {DEFAULT_DT:g})."),
    sets: Optional[list[str]] = typer.Option(None, "--set", metavar="NAME=VALUE",
                                             help="Override a circuit parameter (repeatable), as `npgc sim`."),
) -> None:
    """Write a bodyless circuit for another simulator: LEMS (pylems runs it as it stands)."""
    from .export.lems import LemsExportError, write_lems

    tgt = _resolve_target(circuit)
    if tgt.scenario is not None:
        raise _user_error("E100", f"scenario {circuit!r} couples its circuit to a body; a LEMS file has no body",
                          "export a bodyless circuit: a .circuit file or " + ", ".join(BODYLESS_SCENARIOS))
    try:
        res = write_lems(lems, tgt.model, list(sets or ()), DEFAULT_DURATION if duration is None else duration,
                         DEFAULT_DT if dt is None else dt)
    except LemsExportError as e:
        sys.stderr.write(e.render() + "\n")
        raise typer.Exit(1)
    out.print(f"wrote {lems}: circuit {tgt.model.name}, {len(res.columns)} outputs, {res.duration:g} s "
              f"in steps of {res.dt:g} s; `pylems -nogui {lems}` writes {res.data_file}")


@app.command()
def analyze(
    trace: str = typer.Argument(..., help="A trace (.npz) written by `npgc sim`."),
    as_json: bool = typer.Option(False, "--json", help="Print as JSON."),
    settle: float = typer.Option(2.0, "--settle", min=0.0, help="Seconds skipped before the analysis."),
    signals: Optional[list[str]] = typer.Option(None, "--signals", metavar="GLOB",
                                                help="Measure these signals' rhythm instead (period, duty, phase "
                                                     "relative to the first): for circuits that are not NPGs."),
) -> None:
    """Gait summary of a trace: speed, fall, cycle period, duty factor, stance/swing, phase, joint ranges."""
    from .analysis import analyze as _analyze

    arrays = _load_trace(trace)
    if signals:
        _analyze_signals(arrays, trace, signals, settle, as_json)
        return
    try:
        s = _analyze(arrays, settle=settle)
    except ValueError as e:
        raise _user_error("E091", f"{trace}: {e}") from None
    if as_json:
        sys.stdout.write(s.model_dump_json(indent=2) + "\n")
        return
    _print_summary({"trace": trace}, s, None)


def _analyze_signals(arrays, trace: str, patterns: list[str], settle: float, as_json: bool) -> None:
    from .analysis.signals import match_signals, signal_rhythms

    try:
        names = match_signals(arrays, [p for s in patterns for p in s.split(",") if p])
    except KeyError as e:
        from .diagnostics import did_you_mean

        keys = [k for k in arrays if k != "time"]
        raise _user_error("E091", f"{trace}: no signal matches {e.args[0]!r}",
                          did_you_mean(e.args[0], keys) or f"the trace holds {len(keys)} series") from None
    rows = signal_rhythms(arrays, names, settle=settle)
    if as_json:
        sys.stdout.write(_dumps(rows))
        return
    t = Table(show_header=True, box=None)
    for c in ("signal", "cycles", "period s", "CV", "duty", f"phase (vs {names[0]})"):
        t.add_column(c)
    for name, r in rows.items():
        t.add_row(name, str(r["cycles"]), *("-" if r[k] is None else format(r[k], spec) for k, spec in
                                            (("period", ".4f"), ("period_cv", ".3f"), ("duty", ".3f"),
                                             ("phase", ".3f"))))
    out.print(t)


@app.command(short_help="Draw the paper's Fig. 6 for a run (PNG, SVG, GIF).")
def plot(
    trace: str = typer.Argument(..., help="A trace (.npz) written by `npgc sim`."),
    output: Optional[Path] = typer.Option(None, "-o", "--output", help="Output folder (default: beside the trace)."),
    settle: float = typer.Option(2.0, "--settle", min=0.0, help="Seconds of settling not drawn (when long enough)."),
    window: float = typer.Option(4.0, "--window", min=0.1, help="Seconds drawn (the end of the run)."),
    gif: bool = typer.Option(True, "--gif/--no-gif", help="Also an animation of the stick figure."),
) -> None:
    """Draw the paper's Fig. 6 for a run (joint angles, activations, stance/swing, stick figure), PNG and SVG."""
    from .plots import plot_trace

    arrays = _load_trace(trace)
    dest = output if output is not None else Path(trace).parent
    try:
        res = plot_trace(arrays, dest, stem=Path(trace).stem, settle=settle, window=window, gif=gif,
                         title=Path(trace).stem, footfall=True)
    except ValueError as e:
        raise _user_error("E091", f"{trace}: {e}") from None
    for f in res.files:
        out.print(f"wrote {f}")
    for n in res.notes:
        err.print(f"note: {n}")


@app.command()
def view(
    trace: str = typer.Argument(..., help="A trace (.npz) of a body run (`npgc sim hindlegs|forelegs|free`)."),
    output: Path = typer.Option(..., "-o", "--output", metavar="FILE.html", help="The page to write."),
    signals: Optional[list[str]] = typer.Option(None, "--signals", metavar="GLOB",
                                                help="Traces for the panel, globs over the trace's keys "
                                                     "(repeat, or comma-separated; default: the first leg's motor neurons)."),
    rate: float = typer.Option(100.0, "--rate", min=1.0, help="Frames kept per simulated second."),
) -> None:
    """Replay a body run in 3D in one self-contained HTML file (three.js; no network needed to view it)."""
    from .viewer import write_view

    _require_file(trace, "trace")
    path, vd = write_view(trace, output, signals, rate)
    out.print(f"wrote {path} ({vd.frames} frames, {len(vd.signals)} traces: {', '.join(vd.signals)})")


# --------------------------------------------------------------------------
# sweep, tune (issue 5; the work is in npgdsl/sweep)
# --------------------------------------------------------------------------



# the options sweep and tune share
_WORKERS = typer.Option(None, "--workers", "-j", min=1, help="Worker processes (default: one per core).")
_SCHEDULER = typer.Option(None, "--scheduler", metavar="ADDRESS",
                          help="Run on a Dask cluster (tcp://host:8786), or `local` for a LocalCluster.")

@app.command()
def sweep(
    file: str = typer.Argument(..., help="A sweep file (YAML; see docs/sweeps.md)."),
    workers: Optional[int] = _WORKERS,
    scheduler: Optional[str] = _SCHEDULER,
    out_dir: Optional[str] = typer.Option(None, "--out", "-o", metavar="DIR",
                                          help="Results folder (default runs/sweep-NAME/); rerun to resume."),
) -> None:
    """Run every point of a sweep file; one row per run in DIR/results.parquet (resumable)."""
    from .sweep.commands import sweep_command

    sweep_command(file, workers, scheduler, out_dir)


@app.command()
def tune(
    file: str = typer.Argument(..., help="A tuning file (YAML; see docs/sweeps.md)."),
    workers: Optional[int] = _WORKERS,
    scheduler: Optional[str] = _SCHEDULER,
    out_dir: Optional[str] = typer.Option(None, "--out", "-o", metavar="DIR",
                                          help="Results folder (default runs/tune-NAME/); rerun to resume."),
) -> None:
    """CMA-ES over a tuning file's parameters, scored on a battery of runs; writes DIR/best.yaml."""
    from .sweep.commands import tune_command

    tune_command(file, workers, scheduler, out_dir)


# --------------------------------------------------------------------------
# Entry point
# --------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> int:
    """The ``npgc`` entry point. Returns (and exits with) the exit code."""
    from typer.exceptions import Abort, Exit, TyperException

    from .errors import UserError

    from .process import entry_process, finish

    code = 0
    try:
        with entry_process(argv):  # the collector of the npgc process (npgdsl/process.py)
            rv = app(args=argv, prog_name="npgc", standalone_mode=False)
        code = rv if isinstance(rv, int) else 0
    except Exit as e:
        code = e.exit_code
    except TyperException as e:  # bad usage: exit 1 (2 is reserved for internal errors)
        _show_usage_error(e)
        code = 0 if type(e).__name__ == "NoArgsIsHelpError" else 1
    except Abort:
        sys.stderr.write("aborted\n")
        code = 1
    except UserError as e:
        _print_user_error(e)
        code = 1
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        code = 130
    except BrokenPipeError:
        code = 0
    except Exception as e:  # noqa: BLE001 - everything else is our bug
        sys.stderr.write(f"error: internal error in npgdsl {__version__}: {type(e).__name__}: {e}\n")
        if os.environ.get("NPGDSL_DEBUG"):
            traceback.print_exc()
        else:
            sys.stderr.write("help: this is a bug in npgdsl; rerun with NPGDSL_DEBUG=1 for the traceback and report it\n")
        code = 2
    sys.stdout.flush()
    return finish(code, argv)


def _show_usage_error(e) -> None:
    try:
        from typer import rich_utils

        rich_utils.rich_format_error(e)
    except Exception:  # noqa: BLE001 - plain text fallback
        sys.stderr.write(f"error: {e.format_message()}\n")


def _entry() -> None:  # pragma: no cover - console script
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
