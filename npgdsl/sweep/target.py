"""What a sweep or a tuning run simulates, and the worker side that runs it.

Parent side: :func:`resolve_target` turns the ``target``/``circuit`` of a sweep
or tune file into a :class:`TargetInfo`: the checked model, the body scenario
(if any), the table of every parameter a file may set (circuit symbols,
scenario parameters, body values ``body.<key path>``, and ``dt``), and the
metric names.

Worker side: a :class:`TargetSpec` (plain, picklable: the model as JSON, the
scenario's name or path) is all a worker receives once; :func:`runtime_for`
builds a :class:`Runtime` from it once per process: the compiled kernel (loaded
from the npgdsl kernel cache, which the parent filled) and, for body
scenarios, a small cache of DART worlds. A world is reused across runs by
resetting it (``World.reset`` + the scenario's start state) when the
parameters that shape it (and the body values) are the same; worlds never
leave the process.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import socket
import threading
import time
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


from ..errors import UserError
from ..params import Namespace, Param

__all__ = ["Param", "TargetInfo", "TargetSpec", "Runtime", "resolve_target", "runtime_for", "NON_WORLD_PARAMS"]


@dataclass(frozen=True)
class TargetSpec:
    """Everything a worker needs to run the target; small and picklable."""

    kind: str  # "fictive" | "body"
    name: str
    model_json: str
    scenario: str | None = None  # scenario name or absolute path (body)
    npg: str | None = None  # fictive: prefix of the NPG whose extensor H gives the rhythm
    settle: float = 1.0
    key: str = ""  # hash of the above (runtime cache key)

    @staticmethod
    def make(**kw) -> "TargetSpec":
        s = TargetSpec(**kw)
        h = hashlib.sha256("\0".join(str(getattr(s, f.name)) for f in dataclasses.fields(s) if f.name != "key")
                           .encode()).hexdigest()[:16]
        return dataclasses.replace(s, key=h)


@dataclass
class TargetInfo:
    kind: str
    name: str
    model: Any  # CheckedModel
    scenario: Any = None  # npgdsl.body.scenario.Scenario
    circuit_path: str = ""
    params: dict[str, Param] = field(default_factory=dict)
    metrics: list[str] = field(default_factory=list)
    npg: str | None = None
    default_duration: float = 5.0
    default_dt: float = 0.5e-3

    def spec(self, settle: float) -> TargetSpec:
        sc = None
        if self.scenario is not None:
            sc = self.scenario.path if Path(self.scenario.path).is_file() else self.scenario.name
            sc = str(Path(sc).resolve()) if Path(sc).is_file() else sc
        return TargetSpec.make(kind=self.kind, name=self.name, model_json=self.model.model_dump_json(),
                               scenario=sc, npg=self.npg, settle=float(settle))

    namespace: Any = None  # npgdsl.params.Namespace

    def convert(self, name: str, value: Any) -> float:
        """A value from a file (number or ``"120 ms"``) as the SI float of parameter ``name``.

        Raises ``UserError`` (S012 unknown name, S011 bad value); the caller adds the place."""
        if name not in self.params:
            from ..io.yamlsrc import suggest

            raise UserError("S012", f"unknown parameter '{name}' of target '{self.name}'",
                            suggest(name, self.params) or "`npgc sim TARGET --list-params` lists them")
        try:
            return self.namespace.convert(name, value, where="")
        except UserError as e:
            raise UserError("S011", e.message, e.hint) from None

    def split(self, values: Mapping[str, float]) -> tuple[dict, dict, float | None]:
        """(circuit overrides, scenario overrides and body values, dt of a bodyless run)."""
        v = self.namespace.split(values)
        return v.circuit, v.scenario, v.run.get("dt")


def _check_circuit(path: Path):
    from ..frontend import check_files

    res = check_files([str(path)])
    if not res.ok or len(res.models) != 1:
        from ..diagnostics import render

        errs = [render(d) for d in res.diagnostics if d.severity == "error"]
        if not errs and len(res.models) != 1:
            errs = [f"{path} defines {len(res.models)} circuits; a sweep runs one"]
        raise UserError("S020", f"the circuit {path} does not check:\n" + "\n".join(errs[:5]))
    return res.models[0]


def _bodyless(name: str) -> Path | None:
    from ..resources import circuits_dir, data_dir

    cands = [circuits_dir() / f"{name}.circuit"]
    try:
        cands.append(data_dir("examples") / f"{name}.circuit")
    except FileNotFoundError:
        pass
    return next((c for c in cands if c.is_file()), None)


def resolve_target(target: str, circuit: str | None, base: Path, npg: str | None = None) -> TargetInfo:
    """``target``: a .circuit file (bodyless), a bodyless scenario name (``fictive``), or a body
    scenario (name in circuits/scenarios, or a .yaml path); ``circuit`` (body only) defaults to
    ``circuits/<scenario>.circuit``. Relative paths are taken from ``base`` (the file's folder)."""
    from ..body.scenario import load_scenario, scenario_dir
    from .summary import metric_names

    def rel(p: str) -> Path:
        q = Path(p)
        return q if q.is_absolute() else (base / q)

    tp = rel(target)
    info: TargetInfo
    if tp.suffix == ".circuit" or (tp.is_file() and tp.suffix != ".yaml"):
        if not tp.is_file():
            raise UserError("S020", f"circuit file not found: {tp}")
        model = _check_circuit(tp)
        info = TargetInfo("fictive", tp.stem, model, circuit_path=str(tp))
    elif tp.suffix == ".yaml" or (scenario_dir() / f"{target}.yaml").is_file():
        sc = load_scenario(str(tp) if tp.suffix == ".yaml" else target)
        cp = rel(circuit) if circuit else (Path(sc.circuit) if sc.circuit else None)
        if cp is None:
            from ..resources import circuits_dir

            cp = circuits_dir() / f"{sc.name}.circuit"
            if not cp.is_file():
                raise UserError("S020", f"scenario '{sc.name}' needs a circuit: no {cp}", "add `circuit: FILE`")
        if not cp.is_file():
            raise UserError("S020", f"circuit file not found: {cp}")
        model = _check_circuit(cp)
        info = TargetInfo("body", sc.name, model, scenario=sc, circuit_path=str(cp),
                          default_duration=float(sc.params["duration"]), default_dt=float(sc.params["dt"]))
    else:
        p = _bodyless(target)
        if p is None:
            from ..body.scenario import list_scenarios
            from ..io.yamlsrc import suggest

            known = ["fictive"] + [n for n, _ in list_scenarios()]
            raise UserError("S020", f"no such target: {target!r} (a .circuit file, 'fictive' or a body scenario)",
                            suggest(target, known))
        model = _check_circuit(p)
        info = TargetInfo("fictive", target, model, circuit_path=str(p))
    if circuit and info.kind == "fictive":
        raise UserError("S020", "`circuit` goes with a body scenario; a bodyless target is its own circuit")
    # the one parameter namespace: circuit symbols (a body scenario's set_files are their
    # defaults here), scenario parameters and body values, or the run's dt without a body
    ns = Namespace(info.model, info.scenario if info.kind == "body" else None,
                   run_dt=info.default_dt if info.kind != "body" else None)
    info.namespace = ns
    params = {k: p for k, p in ns.params.items() if k != "duration"}
    if info.kind == "body":
        sc = info.scenario
        joints = [j.name for leg in sc.legs for j in sc.body.legs[leg].joints]
        info.metrics = metric_names("body", sc.legs, joints)
    else:
        hs = [n.path if hasattr(n, "path") else str(n) for n in info.model.neurons]
        ext = [h[: -len(".extensor.H")] for h in hs if h.endswith(".extensor.H")]
        if npg is not None:
            if npg not in ext:
                from ..io.yamlsrc import suggest

                raise UserError("S020", f"no NPG {npg!r} in {info.name} (no neuron {npg}.extensor.H)",
                                suggest(npg, ext))
            info.npg = npg
        elif ext:
            info.npg = ext[0]
        else:
            raise UserError("S020", f"{info.name} has no NPG (no neuron '<name>.extensor.H'): no rhythm to measure")
        info.metrics = metric_names("fictive")
    info.params = params
    return info


# --------------------------------------------------------------------------
# Worker side
# --------------------------------------------------------------------------

# scenario parameters that build_world does not read (set_start, bind and the loop do):
# a world is reused across runs that differ only in these (and in <leg>.* start angles).
# Body values (body.<key path>) always shape the world: a run with other body values builds
# its own (the world's legs, joints and segments, and the binding's muscles, come from them)
NON_WORLD_PARAMS = frozenset({"duration", "record_dt", "push", "start_speed", "start_pitch", "start_height",
                              "fmax_scale", "max_joint_speed", "activation_init", "solve_feet", "stop_height",
                              "stop_tilt"})
MAX_WORLDS = 8

_RUNTIMES: dict[str, "Runtime"] = {}
_LOCK = threading.Lock()


def runtime_for(spec: TargetSpec) -> "Runtime":
    """The process's Runtime for ``spec``, built on first use."""
    rt = _RUNTIMES.get(spec.key)
    if rt is None:
        with _LOCK:
            rt = _RUNTIMES.get(spec.key)
            if rt is None:
                rt = Runtime(spec)
                _RUNTIMES[spec.key] = rt
    return rt


def _world_key(params: Mapping[str, float], body_values: Mapping[str, float] | None = None) -> tuple:
    from ..body.world import IN_PLACE_PARAMS

    return (tuple(sorted((k, float(v)) for k, v in params.items()
                         if "." not in k and k not in NON_WORLD_PARAMS and k not in IN_PLACE_PARAMS)),
            tuple(sorted((k, float(v)) for k, v in (body_values or {}).items())))


class Runtime:
    """The compiled kernel (and, for body scenarios, the worlds) of one process."""

    def __init__(self, spec: TargetSpec):
        t0 = time.perf_counter()
        from ..model import CheckedModel
        from ..run import compile_model

        self.spec = spec
        self.model = CheckedModel.model_validate_json(spec.model_json)
        self.comp = compile_model(self.model)
        self.scenario = None
        self.base_circuit: dict[str, float] = {}
        self._local = threading.local()
        self.worlds_built = 0
        if spec.kind == "body":
            from ..body.scenario import load_scenario

            self.scenario = load_scenario(spec.scenario)
            # circuit symbols of the scenario's set_files (the parent checked them)
            self.base_circuit = self.scenario.circuit_overrides(self.model)
            self.comp.kernel.loop_step  # noqa: B018 - fail early if the kernel has no coupled step
        self.init_seconds = time.perf_counter() - t0
        self.host = socket.gethostname()

    # -- worlds ----------------------------------------------------------------
    def world(self, sc):
        """A DART world in the start state of scenario ``sc``: reused when its shape matches."""
        from ..body.world import apply_in_place, build_world, set_start

        cache = getattr(self._local, "worlds", None)
        if cache is None:
            cache = self._local.worlds = OrderedDict()
        key = _world_key(sc.params, sc.body.overrides)
        bw = cache.get(key)
        if bw is None:
            bw = build_world(sc)
            self.worlds_built += 1
            cache[key] = bw
            while len(cache) > MAX_WORLDS:
                cache.popitem(last=False)
        else:
            cache.move_to_end(key)
            bw.scenario = sc
            bw.push = sc.params.get("push", 0.0)
            bw.world.reset()
            apply_in_place(bw, sc)  # support height and damping (world.IN_PLACE_PARAMS)
            set_start(bw)
        return bw

    def _arrays(self, overrides: Mapping[str, float], dt: float):
        """``Compiled.arrays`` for one run, memoised on (overrides, dt): runs that vary only
        scenario or body values share the evaluation; each gets its own copies."""
        cache = getattr(self._local, "arrays", None)
        if cache is None:
            cache = self._local.arrays = OrderedDict()
        key = (tuple(sorted((k, float(v)) for k, v in overrides.items())), float(dt))
        hit = cache.get(key)
        if hit is None:
            hit = cache[key] = self.comp.arrays(overrides, dt=dt)
            while len(cache) > 16:
                cache.popitem(last=False)
        values, P, X, I, D = hit
        return dict(values), P.copy(), X.copy(), I.copy(), D.copy()

    # -- one run ---------------------------------------------------------------
    def run(self, task: Mapping[str, Any]) -> dict[str, Any]:
        """Run one task; never raises (a failure is a result with status 'error')."""
        t0 = time.perf_counter()
        out: dict[str, Any] = {"run_id": task["run_id"], "status": "ok", "error": None, "metrics": {},
                               "sim_seconds": 0.0, "pid": os.getpid(), "host": self.host,
                               "init_seconds": self.init_seconds}
        try:
            if self.spec.kind == "body":
                self._run_body(task, out)
            else:
                self._run_fictive(task, out)
        except UserError as e:
            out["status"], out["error"] = "error", str(e)
        except Exception as e:  # noqa: BLE001 - a failed run is a row, not a crash
            out["status"], out["error"] = "error", f"{type(e).__name__}: {e}"
        out["wall_time"] = time.perf_counter() - t0
        return out

    def _run_fictive(self, task, out):
        from ..run import simulate
        from .summary import fictive_summary

        dt = task.get("dt") or 0.5e-3
        tr = simulate(self.comp, float(task["duration"]), dt, dict(task.get("circuit") or {}),
                      events=tuple(task.get("events") or ()))
        out["sim_seconds"] = float(tr.meta.get("run_seconds", 0.0))
        h = tr[f"{self.spec.npg}.extensor.H"]
        s = fictive_summary(h, dt * tr.meta.get("record_every", 1), self.spec.settle)
        out["metrics"] = s.model_dump()
        if not s.finite:
            out["status"], out["error"] = "diverged", f"{self.spec.npg}.extensor.H is not finite"
        if task.get("trace"):
            from ..io.trace import write_npz

            write_npz(task["trace"], tr)

    def _run_body(self, task, out):
        from ..analysis import analyze
        from ..body.sim import run_bound
        from .summary import body_metrics

        sc = self.scenario.with_values(task.get("scenario") or {})
        bw = self.world(sc)
        circuit = {**self.base_circuit, **(task.get("circuit") or {})}
        events = tuple(task.get("events") or ())
        res = run_bound(bw, sc, self.model, self.comp, circuit, duration=float(task["duration"]),
                        arrays=self._arrays(circuit, bw.dt), neurons=(), events=events)
        out["sim_seconds"] = float(res.wall)
        diverged = res.status != "ok"
        settle = self.spec.settle
        summary = analyze(res.trace, settle=settle, meta={"steps": res.steps, "wall_time": res.wall,
                                                          "leg_lengths": res.meta.get("leg_lengths"),
                                                          "stopped": res.meta.get("stopped")})
        from ..analysis.walks import walk_metrics

        out["metrics"] = body_metrics(summary, res.trace, settle, diverged,
                                      walk_metrics(res.trace, res.status, sc.body, sc.legs, settle),
                                      events=events, duration=float(task["duration"]),
                                      stopped=res.meta.get("stopped") is not None)
        if diverged:
            out["status"], out["error"] = "diverged", res.message
        if task.get("trace"):
            from ..io.trace import Trace, write_npz

            t = res.trace
            write_npz(task["trace"], Trace(time=t["time"], outputs={k: v for k, v in t.items() if k != "time"},
                                           meta={**res.meta, "overrides": dict(task.get("circuit") or {})}))

    def run_many(self, tasks: list[Mapping[str, Any]]) -> list[dict[str, Any]]:
        """Several tasks; bodyless tasks without traces or events run as one vectorised kernel call."""
        if self.spec.kind == "fictive" and len(tasks) > 1 and not any(t.get("trace") or t.get("events") for t in tasks):
            from .vector import run_batch

            try:
                return run_batch(self, tasks, int(tasks[0].get("batch") or len(tasks)))
            except Exception:  # noqa: BLE001 - fall back to one at a time (each failure is its row)
                pass
        return [self.run(t) for t in tasks]


def finite_or_none(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    return v
