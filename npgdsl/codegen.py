"""Code generation: a :class:`~npgdsl.lower.Layout` to a readable Numba kernel module.

The module (template ``codegen/kernel.py.tmpl``) has one loop per kind over its
instances, with the kind's equations inlined and each line commented with its
source; counts and offsets are literals, every number of the model is read
from the arrays. See docs/internals.md for the step semantics and the ABI.
"""
from __future__ import annotations

import keyword
import string
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from . import __version__
from .lang.expr import refs, render
from .lower import KindBlock, Layout
from .model import Expr, KindDef, Num, Span
from .resources import circuits_dir, codegen_dir

__all__ = ["KernelSource", "generate", "open_loop_source", "expr_source"]


@dataclass(frozen=True)
class KernelSource:
    """The generated kernel module's text (its hash is taken by npgdsl.cache)."""

    text: str
    model_name: str
    n_neurons: int


# --------------------------------------------------------------------------
# Expressions
# --------------------------------------------------------------------------

def expr_source(e: Expr) -> str:
    """An expression in the language's own syntax (for comments)."""
    return render(e, "source")


def _py(e: Expr, names: dict[tuple[str, str], str]) -> str:
    """An expression as numba-compatible Python over the kind's local names."""
    return render(e, "numba", lambda r: names[(r.role, r.name)])


# --------------------------------------------------------------------------
# Per-kind code
# --------------------------------------------------------------------------

_RESERVED = set(keyword.kwlist) | set(keyword.softkwlist) | {
    "X", "P", "I", "D", "sig", "dt", "math", "njit", "i", "n", "j", "k", "b", "E", "F",
    "ch", "bound",
    "min", "max", "abs", "range", "True", "False", "None", "int", "float", "bool",
    "prepare", "step", "run", "init_outputs", "coupled_step", "body_sense", "body_actuate",
}


def _where(span: Span) -> str:
    # deterministic for a given model (the text is hashed): no lookups relative to the cwd
    p = Path(span.path)
    shown = p.as_posix()
    if p.is_absolute():
        try:
            shown = p.relative_to(circuits_dir()).as_posix()
        except ValueError:
            shown = p.name
    return f"{shown}:{span.line}"


class _Names:
    def __init__(self, kd: KindDef):
        self.taken = set(_RESERVED)
        self.map: dict[tuple[str, str], str] = {}
        slots = {sg.name for sg in kd.signals}
        for prm in kd.params:
            if prm.name not in slots:
                self.map[("param", prm.name)] = self._new(prm.name)
        for inp in kd.inputs:
            self.map[("input", inp.name)] = self._new(inp.name)
        for sg in kd.signals:
            self.map[("signal", sg.name)] = self._new(sg.name)
        for st in kd.states:
            self.map[("state", st.name)] = self._new(st.name)
        for sg in kd.signals:
            self.map[("signal_rate", sg.name)] = self._new(f"d_{sg.name}")
        self.next = {st.name: self._new(f"{self.map[('state', st.name)]}_next") for st in kd.states}
        self.sigidx = {sg.name: self._new(f"js__{sg.name}", internal=True) for sg in kd.signals}  # int locals

    def _new(self, base: str, internal: bool = False) -> str:
        if base.startswith("js__") and not internal:
            base = "v_" + base
        cand = base if base.isidentifier() else "v_" + "".join(c if c.isalnum() else "_" for c in base)
        while cand in self.taken:
            cand += "_"
        self.taken.add(cand)
        return cand


def _uses(kd: KindDef, exprs) -> set[tuple[str, str]]:
    out: set[tuple[str, str]] = set()
    for e in exprs:
        out |= {(r.role, r.name) for r in refs(e)}
    return out


def _kind_exprs(kd: KindDef, with_dynamics: bool):
    exprs = [kd.output]
    if with_dynamics:
        for o in kd.odes:
            exprs.append(o.rhs)
            if o.affine is not None:
                exprs += [o.affine.a, o.affine.b]
        for c in kd.clamps:
            exprs.append(c.bound)
        for r in kd.resets:
            exprs.append(r.cond)
            exprs += [a for _, a in r.assigns]
    return exprs


def _loads(b: KindBlock, nm: _Names, used: set, ind: str, channels_zero: bool) -> list[str]:
    kd = b.kind
    lines: list[str] = []
    for prm, off in b.param_base.items():
        if ("param", prm) in used:
            lines.append(f"{ind}{nm.map[('param', prm)]} = P[{off} + i]")
    for inp in kd.inputs:
        if ("input", inp.name) in used:
            v = nm.map[("input", inp.name)]
            if channels_zero:
                lines.append(f"{ind}{v} = 0.0  # input {inp.name}: all channels are 0 at t = 0")
            else:
                lines.append(f"{ind}{v} = X[{b.input_base[inp.name]} + i]  # input {inp.name} ({inp.mode})")
    for sg in kd.signals:
        val = ("signal", sg.name) in used
        rate = ("signal_rate", sg.name) in used
        if val or rate:
            j = nm.sigidx[sg.name]
            lines.append(f"{ind}{j} = 2 * I[{b.signal_base[sg.name]} + i]  # signal {sg.name}")
            if val:
                lines.append(f"{ind}{nm.map[('signal', sg.name)]} = sig[{j}]")
            if rate:
                lines.append(f"{ind}{nm.map[('signal_rate', sg.name)]} = sig[{j} + 1]")
    return lines


def _state_loads(b: KindBlock, nm: _Names, ind: str) -> list[str]:
    return [f"{ind}{nm.map[('state', st.name)]} = X[{b.state_base[st.name]} + i]" for st in b.kind.states]


def _header(b: KindBlock, what: str) -> str:
    last = b.first + b.count - 1
    return (f"    # ---- {b.name}: neurons {b.first}..{last} ({b.count}) -- {what}  "
            f"[kind at {_where(b.kind.span)}]")


def _prepare_block(b: KindBlock) -> list[str]:
    kd = b.kind
    odes = [o for o in kd.odes if o.state in b.derived_base]
    if not odes:
        return []
    nm = _Names(kd)
    used = _uses(kd, [o.affine.b for o in odes])
    ind = "        "
    out = [_header(b, "E = exp(b*dt), F = (E - 1)/b"), f"    for i in range({b.count}):"]
    out += _loads(b, nm, used, ind, channels_zero=False)
    for o in odes:
        e_off, f_off = b.derived_base[o.state]
        out.append(f"{ind}# d({o.state})/dt = {expr_source(o.rhs)} = a + b*{o.state}, "
                   f"b = {expr_source(o.affine.b)}  {_where(o.span)}")
        out.append(f"{ind}b = {_py(o.affine.b, nm.map)}")
        out.append(f"{ind}E = math.exp(b * dt)")
        out.append(f"{ind}D[{e_off} + i] = E")
        out.append(f"{ind}if b == 0.0:")
        out.append(f"{ind}    D[{f_off} + i] = dt")
        out.append(f"{ind}else:")
        out.append(f"{ind}    D[{f_off} + i] = (E - 1.0) / b")
    return out


def _rk4_lines(b: KindBlock, nm: "_Names", ind: str) -> list[str]:
    """Classical RK4 of the neuron's ODEs (channels and signals held at their values at t):
    four evaluations of every right-hand side, on stage states of their own."""
    kd = b.kind
    st = nm.map
    xs = {o.state: st[("state", o.state)] for o in kd.odes}
    out = [f"{ind}# 3. ODEs by fourth-order Runge-Kutta (inputs and signals held over the step)"]
    stage_names = dict(st)
    ks: dict[str, list[str]] = {o.state: [] for o in kd.odes}
    for stage, (c, frac) in enumerate(((None, 0.0), ("0.5", 1), ("0.5", 2), ("1.0", 3)), start=1):
        if stage > 1:
            for o in kd.odes:
                v = nm._new(f"{xs[o.state]}_s{stage}", internal=True)
                out.append(f"{ind}{v} = {xs[o.state]} + {c} * dt * {ks[o.state][frac - 1]}")
                stage_names[("state", o.state)] = v
        for o in kd.odes:
            k = nm._new(f"{xs[o.state]}_k{stage}", internal=True)
            if stage == 1:
                out.append(f"{ind}# d({o.state})/dt = {expr_source(o.rhs)}  {_where(o.span)}")
            out.append(f"{ind}{k} = {_py(o.rhs, stage_names)}")
            ks[o.state].append(k)
    for o in kd.odes:
        k1, k2, k3, k4 = ks[o.state]
        out.append(f"{ind}{nm.next[o.state]} = {xs[o.state]} + dt / 6.0 * ({k1} + 2.0 * {k2} + 2.0 * {k3} + {k4})")
    return out


def _step_block(b: KindBlock, integrator: str = "exp_euler") -> list[str]:
    kd = b.kind
    nm = _Names(kd)
    used = _uses(kd, _kind_exprs(kd, True))
    ind = "        "
    out = [_header(b, "steps 2-6 (mode 1: 6 only)"), f"    for i in range({b.count}):"]
    out += _loads(b, nm, used, ind, channels_zero=False)
    out += _state_loads(b, nm, ind)
    st = nm.map
    dyn = bool(kd.odes or kd.clamps or kd.resets)
    head = len(out)
    if kd.odes and integrator == "rk4":
        out += _rk4_lines(b, nm, ind)
    elif kd.odes:
        out.append(f"{ind}# 3. ODEs, all right-hand sides on the states at time t")
    for o in (kd.odes if integrator != "rk4" else ()):
        x = st[("state", o.state)]
        xn = nm.next[o.state]
        src = f"d({o.state})/dt = {expr_source(o.rhs)}"
        if o.affine is None:
            out.append(f"{ind}# {src}  [forward Euler]  {_where(o.span)}")
            out.append(f"{ind}{xn} = {x} + dt * ({_py(o.rhs, st)})")
        elif o.state in b.derived_base:
            e_off, f_off = b.derived_base[o.state]
            out.append(f"{ind}# {src}  [exponential Euler; a = {expr_source(o.affine.a)}, "
                       f"E and F = (E - 1)/b from prepare]  {_where(o.span)}")
            out.append(f"{ind}{xn} = {x} * D[{e_off} + i] + ({_py(o.affine.a, st)}) * D[{f_off} + i]")
        else:
            out.append(f"{ind}# {src}  [exponential Euler; a = {expr_source(o.affine.a)}, "
                       f"b = {expr_source(o.affine.b)}]  {_where(o.span)}")
            out.append(f"{ind}b = {_py(o.affine.b, st)}")
            out.append(f"{ind}if b == 0.0:")
            out.append(f"{ind}    {xn} = {x} + ({_py(o.affine.a, st)}) * dt")
            out.append(f"{ind}else:")
            out.append(f"{ind}    E = math.exp(b * dt)")
            out.append(f"{ind}    {xn} = {x} * E + ({_py(o.affine.a, st)}) * (E - 1.0) / b")
    for o in kd.odes:
        out.append(f"{ind}{st[('state', o.state)]} = {nm.next[o.state]}")
    if kd.clamps:
        out.append(f"{ind}# 4. clamps")
    for c in kd.clamps:
        x = st[("state", c.state)]
        bound = _py(c.bound, st)
        out.append(f"{ind}# clamp {c.state} {c.op} {expr_source(c.bound)}  {_where(c.span)}")
        cmp = ">" if c.op == "<=" else "<"
        if isinstance(c.bound, Num):
            out.append(f"{ind}if {x} {cmp} {bound}:")
            out.append(f"{ind}    {x} = {bound}")
        else:
            out.append(f"{ind}bound = {bound}")
            out.append(f"{ind}if {x} {cmp} bound:")
            out.append(f"{ind}    {x} = bound")
    if kd.resets:
        out.append(f"{ind}# 5. resets")
    for r in kd.resets:
        assigns = "  ".join(f"{s} = {expr_source(v)}" for s, v in r.assigns)
        out.append(f"{ind}# when {expr_source(r.cond)} {{ {assigns} }}  {_where(r.span)}")
        out.append(f"{ind}if {_py(r.cond, st)}:")
        for s, v in r.assigns:
            out.append(f"{ind}    {st[('state', s)]} = {_py(v, st)}")
        if not r.assigns:
            out.append(f"{ind}    pass")
    changed = {o.state for o in kd.odes} | {c.state for c in kd.clamps} | {s for r in kd.resets for s, _ in r.assigns}
    for s in kd.states:
        if s.name in changed:
            out.append(f"{ind}X[{b.state_base[s.name]} + i] = {st[('state', s.name)]}")
    if dyn:  # steps 3-5 only when stepping (mode 0), not for u(0)
        out[head:] = [f"{ind}if mode == 0:"] + ["    " + line for line in out[head:]]
    out.append(f"{ind}# 6. output {expr_source(kd.output)}  {_where(kd.span)}")
    out.append(f"{ind}X[{b.first} + i] = {_py(kd.output, st)}")
    return out


# --------------------------------------------------------------------------
# The module
# --------------------------------------------------------------------------


@lru_cache(maxsize=None)
def _template() -> string.Template:
    return string.Template((codegen_dir() / "kernel.py.tmpl").read_text(encoding="utf-8"))


def _layout_table(layout: Layout) -> str:
    rows = ["# Layout per kind (blocks of `count` entries, one per instance):"]
    for b in layout.blocks:
        rows.append(f"#   {b.name} x{b.count}, neurons {b.first}..{b.first + b.count - 1}")
        for name, off in b.param_base.items():
            rows.append(f"#     P[{off}:{off + b.count}]  param {name}")
        for name, off in b.state_base.items():
            rows.append(f"#     X[{off}:{off + b.count}]  state {name}")
        for name, off in b.input_base.items():
            rows.append(f"#     X[{off}:{off + b.count}]  input {name}")
        for name, off in b.signal_base.items():
            rows.append(f"#     I[{off}:{off + b.count}]  signal slot {name} (signal index)")
        for name, (e, f) in b.derived_base.items():
            rows.append(f"#     D[{e}:{e + b.count}], D[{f}:{f + b.count}]  E, F of d({name})/dt")
    S = layout.n_synapses
    rows.append(f"#   synapses x{S}: I[0:{S}] pre, I[{S}:{2 * S}] channel slot in X; "
                f"P[{layout.w_base}:{layout.w_base + S}] weights (the first {layout.n_abs} add u*|w|)")
    return "\n".join(rows)


def generate(layout: Layout, controller: bool = True) -> KernelSource:
    """The kernel module's source for ``layout`` (deterministic: same layout, same text).

    ``controller=False``: the controller's call in ``coupled_step`` and ``loop_step`` is
    rendered as a comment, so X holds the muscles' excitations as given (the open loop)."""
    neuron_rows = [f"#   {i:5d}  {k:<16s} {p}" for i, (p, k) in enumerate(zip(layout.neurons, layout.neuron_kinds))]
    sig_rows = ["#", "# Signals (sig[2k] value, sig[2k+1] rate):"] if layout.signals else []
    sig_rows += [f"#   {k:5d}  {s}" for k, s in enumerate(layout.signals)]
    sources = "\n".join(f"#   {p}  sha256 {h[:16]}" for p, h in layout.sources) or "#   (no source files)"

    prep, stp = [], []
    for b in layout.blocks:
        prep += ["    " + line for line in _prepare_block(b)]
        stp += ["    " + line for line in _step_block(b, layout.integrator)]
    text = _template().substitute(
        model_name=layout.model_name,
        npgdsl_version=__version__,
        sources=sources,
        n_x=layout.n_x, n_p=layout.n_p, n_i=layout.n_i, n_d=layout.n_d,
        n_sig2=2 * layout.n_signals, n_signals=layout.n_signals,
        n_neurons=layout.n_neurons, n_synapses=layout.n_synapses,
        layout_table=_layout_table(layout),
        neuron_table="\n".join(neuron_rows) or "#   (none)",
        signal_table="\n".join(sig_rows),
        prepare_body="\n".join(prep),
        step_body="\n".join(stp),
        channel_base=layout.channel_base,
        channel_end=layout.channel_base + layout.channel_count,
        i_slot=layout.i_slot, n_abs=layout.n_abs, w_base=layout.w_base, dw_base=layout.dw_base,
        no_controller="" if controller else "# no controller (the open loop): ",
    )
    return KernelSource(text=text, model_name=layout.model_name, n_neurons=layout.n_neurons)


_NO_CIRCUIT = Layout(model_name="(none: the open loop)", blocks=(), neurons=(), neuron_kinds=(), signals=(),
                     synapses=(), n_x=0, n_p=0, n_i=0, n_d=1, p_symbols=(), x0_symbols=(), signal_slots=(),
                     w_base=0, i_pre=0, i_slot=0, n_abs=0, dw_base=1, channel_base=0, channel_count=0)


def open_loop_source() -> KernelSource:
    """The kernel module of no circuit without the controller's call: its ``loop_step`` and
    ``native_steps`` are the coupling loop of the open loop (npgdsl/body/sim.py), where X
    holds the muscles' excitations. The loop is written once, in the template."""
    return generate(_NO_CIRCUIT, controller=False)
