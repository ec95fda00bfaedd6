"""Hand-made CheckedModels for the back-end tests (no front end needed).

The kinds mirror circuits/std/neurons.circuit and std/moss.circuit; the
models mirror the NPG of std/npg.circuit (fictive) and the hind-leg controller
of circuits/hindlegs.circuit (structure, not every detail). A tiny expression
parser (this file only) turns the kinds' equations into Expr trees.
"""
from __future__ import annotations

import re
from pathlib import Path

from npgdsl.model import (ODE, Affine, Binary, Call, CheckedModel, Clamp, Dim, InputDecl, KindDef, Leg,
                          Neuron, Num, ParamDecl, Ref, Reset, Signal, SignalBinding, SignalDecl, 
                          SourceFile, Span, StateDecl, Symbol, Synapse, Unary)
from npgdsl.resources import circuits_dir

T = Dim(s=1)
ONE = Dim()
FORCE = Dim(m=1, kg=1, s=-2)
STD = str(circuits_dir() / "std" / "neurons.circuit")
MOSS = str(circuits_dir() / "std" / "moss.circuit")


def span(line: int, path: str = STD, col: int = 1) -> Span:
    return Span(path=path, line=line, col=col)


# --------------------------------------------------------------------------
# A tiny expression parser: or/and/not, comparisons, + - * / ^, unary -, calls, d(s)/dt
# --------------------------------------------------------------------------

_TOK = re.compile(r"\s*(?:(\d+\.?\d*(?:[eE][+-]?\d+)?|\.\d+)|(d\(\s*[A-Za-z_]\w*\s*\)\s*/\s*dt)|([A-Za-z_]\w*)|(<=|>=|==|!=|[-+*/^(),<>]))")


class _Parser:
    def __init__(self, text: str, roles: dict[str, str]):
        self.toks = []
        pos = 0
        text = text.strip()
        while pos < len(text):
            m = _TOK.match(text, pos)
            if not m:
                raise SyntaxError(f"bad token at {text[pos:]!r}")
            pos = m.end()
            num, rate, ident, op = m.groups()
            if num is not None:
                self.toks.append(("num", float(num)))
            elif rate is not None:
                self.toks.append(("rate", re.search(r"\(\s*(\w+)", rate).group(1)))
            elif ident is not None:
                self.toks.append(("op", ident) if ident in ("and", "or", "not") else ("id", ident))
            else:
                self.toks.append(("op", op))
        self.i = 0
        self.roles = roles

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else ("eof", None)

    def take(self, val=None):
        t = self.peek()
        if val is not None and t[1] != val:
            raise SyntaxError(f"expected {val!r}, got {t}")
        self.i += 1
        return t

    def parse(self):
        e = self.orx()
        if self.peek()[0] != "eof":
            raise SyntaxError(f"trailing {self.peek()}")
        return e

    def orx(self):
        e = self.andx()
        while self.peek() == ("op", "or"):
            self.take()
            e = Binary(op="or", left=e, right=self.andx())
        return e

    def andx(self):
        e = self.notx()
        while self.peek() == ("op", "and"):
            self.take()
            e = Binary(op="and", left=e, right=self.notx())
        return e

    def notx(self):
        if self.peek() == ("op", "not"):
            self.take()
            return Unary(op="not", arg=self.notx())
        return self.cmp()

    def cmp(self):
        e = self.add()
        if self.peek()[0] == "op" and self.peek()[1] in ("<", "<=", ">", ">=", "==", "!="):
            op = self.take()[1]
            e = Binary(op=op, left=e, right=self.add())
        return e

    def add(self):
        e = self.mul()
        while self.peek()[0] == "op" and self.peek()[1] in "+-":
            op = self.take()[1]
            e = Binary(op=op, left=e, right=self.mul())
        return e

    def mul(self):
        e = self.unary()
        while self.peek()[0] == "op" and self.peek()[1] in ("*", "/"):
            op = self.take()[1]
            e = Binary(op=op, left=e, right=self.unary())
        return e

    def unary(self):
        if self.peek() == ("op", "-"):
            self.take()
            return Unary(op="neg", arg=self.unary())
        return self.power()

    def power(self):
        e = self.atom()
        if self.peek() == ("op", "^"):
            self.take()
            e = Binary(op="^", left=e, right=self.unary())
        return e

    def atom(self):
        kind, val = self.take()
        if kind == "num":
            return Num(value=val)
        if kind == "rate":
            return Ref(name=val, role="signal_rate")
        if kind == "id":
            if self.peek() == ("op", "("):
                self.take()
                args = [self.orx()]
                while self.peek() == ("op", ","):
                    self.take()
                    args.append(self.orx())
                self.take(")")
                return Call(fn=val, args=tuple(args))
            if val not in self.roles:
                raise SyntaxError(f"unknown name {val!r}")
            return Ref(name=val, role=self.roles[val])
        if (kind, val) == ("op", "("):
            e = self.orx()
            self.take(")")
            return e
        raise SyntaxError(f"unexpected {val!r}")


def kind(name, *, params=(), inputs=(), signals=(), states=(), odes=(), clamps=(), resets=(), output,
         line=1, path=STD) -> KindDef:
    """params: (name, Dim); inputs: (name, mode); signals: names; states: (name, Dim, init text);
    odes: (state, rhs, a, b) with a/b None for forward Euler; clamps: (state, op, bound);
    resets: (cond, ((state, expr), ...))."""
    roles = {p: "param" for p, _ in params}
    roles.update({i: "input" for i, _ in inputs})
    roles.update({s: "signal" for s in signals})
    roles.update({s: "state" for s, _, _ in states})

    def ex(t, r=roles):
        return _Parser(str(t), r).parse()

    param_roles = {p: "param" for p, _ in params}
    ode_list = []
    for k, (st, rhs, a, b) in enumerate(odes):
        aff = None
        if a is not None:
            be = ex(b)
            from npgdsl.lower import expr_refs
            aff = Affine(a=ex(a), b=be, b_is_parametric=all(r == "param" for _, r in expr_refs(be)))
        ode_list.append(ODE(state=st, rhs=ex(rhs), affine=aff, span=span(line + 1 + k, path)))
    return KindDef(
        name=name,
        params=tuple(ParamDecl(name=p, dim=d) for p, d in params),
        inputs=tuple(InputDecl(name=i, mode=m) for i, m in inputs),
        signals=tuple(SignalDecl(name=s) for s in signals),
        states=tuple(StateDecl(name=s, dim=d, init=ex(i, param_roles)) for s, d, i in states),
        odes=tuple(ode_list),
        clamps=tuple(Clamp(state=s, op=op, bound=ex(b), span=span(line + 5, path)) for s, op, b in clamps),
        resets=tuple(Reset(cond=ex(c), assigns=tuple((s, ex(v)) for s, v in asg), span=span(line + 6, path))
                     for c, asg in resets),
        output=ex(output), span=span(line, path))


INTERNEURON = kind(
    "Interneuron", params=[("theta", ONE), ("gain", ONE), ("tau", T)],
    inputs=[("exc", "excitatory"), ("inh", "inhibitory")], states=[("xp", ONE, "0"), ("xm", ONE, "0")],
    odes=[("xp", "(exc - xp) / tau", "exc / tau", "-1 / tau"), ("xm", "(inh - xm) / tau", "inh / tau", "-1 / tau")],
    clamps=[("xm", "<=", "1")], resets=[("xm >= 1", (("xp", "0"),))],
    output="max(0, 1 - exp((theta - xp) * gain) - xm)", line=7)

SENSORY = kind(
    "Sensory", params=[("s_off", ONE), ("K_p", ONE), ("K_v", T), ("tau", T)], inputs=[("inh", "inhibitory")],
    signals=["s"], states=[("xp", ONE, "0"), ("xm", ONE, "0")],
    odes=[("xp", "(K_p * (s - s_off) + K_v * d(s)/dt - xp) / tau", "(K_p * (s - s_off) + K_v * d(s)/dt) / tau", "-1 / tau"),
          ("xm", "(inh - xm) / tau", "inh / tau", "-1 / tau")],
    clamps=[("xm", "<=", "1")], output="max(0, min(xp, 1) - xm)", line=21)

MOTOR = kind("MotorNeuron", inputs=[("net", "all")], output="max(0, net)", line=32)
VG = kind("VariableGain", inputs=[("signal", "all"), ("gain", "all")], output="signal * gain", line=38)
TONIC = kind("Tonic", params=[("level", ONE)], output="level", line=44)
FF = kind("FeedForward", inputs=[("drive", "all"), ("window", "all")], output="drive * window", line=51)
RELAY = kind("Relay", signals=["s"], output="s", line=58)
WINDOW = kind(
    "SynergyWindow", params=[("t_start", T), ("t_end", T), ("start_on_event", ONE), ("end_on_event", ONE)],
    inputs=[("phase", "all"), ("start_event", "all"), ("end_event", "all"), ("gate", "inhibitory")],
    states=[("t", T, "0"), ("open", ONE, "0"), ("done", ONE, "0")],
    odes=[("t", "1", "1", "0")],
    resets=[("phase < 0.5", (("t", "0"), ("open", "0"), ("done", "0"))),
            ("phase >= 0.5 and done < 0.5 and t >= t_start and (start_on_event < 0.5 or start_event >= 0.5)", (("open", "1"),)),
            ("open >= 0.5 and (t >= t_end or (end_on_event >= 0.5 and end_event >= 0.5))", (("open", "0"), ("done", "1")))],
    output="open * max(0, 1 - gate)", line=8, path=MOSS)

STD_KINDS = {k.name: k for k in (INTERNEURON, SENSORY, MOTOR, VG, TONIC, FF, RELAY, WINDOW)}


# --------------------------------------------------------------------------
# A model builder
# --------------------------------------------------------------------------


class Builder:
    def __init__(self, name: str, kinds: dict[str, KindDef] | None = None):
        self.name = name
        self.kinds = dict(kinds or STD_KINDS)
        self.neurons: list[Neuron] = []
        self.synapses: list[Synapse] = []
        self.symbols: dict[str, Symbol] = {}
        self.signals: dict[str, Signal] = {}
        self._line = 100

    def sym(self, name, dim, default, origin):
        d = default if not isinstance(default, (int, float)) else Num(value=float(default))
        if isinstance(default, str):
            d = Ref(name=default, role="symbol")
        self.symbols[name] = Symbol(name=name, dim=dim, default=d, origin=origin, span=span(self._line, "model"))
        return name

    def param(self, name, value, dim=ONE):
        return self.sym(name, dim, value, "param")

    def signal(self, name, quantity="length"):
        if name not in self.signals:
            leg, subject = name.split(".")[0], name.split(".")[-2]
            dim = FORCE if quantity == "force" else ONE
            self.signals[name] = Signal(name=name, leg=leg, subject=subject, quantity=quantity, dim=dim, span=span(1, "model"))
        return name

    def neuron(self, path, kind_name, params=None, inits=None, signals=None):
        kd = self.kinds[kind_name]
        params = params or {}
        inits = inits or {}
        psyms = {}
        slots = {sg.name for sg in kd.signals}
        for p in kd.params:
            if p.name in slots:
                continue
            psyms[p.name] = self.sym(f"{path}.{p.name}", p.dim, params[p.name], "neuron_param")
        isyms = {}
        for st in kd.states:
            isyms[st.name] = self.sym(f"{path}.{st.name}.init", st.dim, inits.get(st.name, 0.0), "init")
        binds = tuple(SignalBinding(slot=s, signal=self.signal(*sig) if isinstance(sig, tuple) else self.signal(sig))
                      for s, sig in (signals or {}).items())
        self._line += 1
        self.neurons.append(Neuron(path=path, kind=kind_name, params=psyms, inits=isyms, signals=binds, span=span(self._line, "model")))
        return path

    def synapse(self, pre, post, w, channel=None):
        post_kind = self.kinds[next(n.kind for n in self.neurons if n.path == post)]
        modes = {i.name: i.mode for i in post_kind.inputs}
        if channel is not None:
            mode = modes[channel]
            pos = channel if mode != "inhibitory" else None
            neg = channel if mode != "excitatory" else None
        else:
            pos = next((i.name for i in post_kind.inputs if i.mode in ("excitatory", "all")), None)
            neg = next((i.name for i in post_kind.inputs if i.mode in ("inhibitory", "all")), None)
        name = f"{pre}->{post}"
        k = 2
        while name in self.symbols:
            name = f"{pre}->{post}#{k}"
            k += 1
        self.sym(name, ONE, w, "weight")
        self._line += 1
        self.synapses.append(Synapse(pre=pre, post=post, channel_pos=pos, channel_neg=neg, weight=name, span=span(self._line, "model")))

    def build(self) -> CheckedModel:
        return CheckedModel(
            name=self.name, sources=(SourceFile(path="model", sha256="0" * 64),), kinds=self.kinds,
            neurons=tuple(self.neurons), synapses=tuple(self.synapses), symbols=tuple(self.symbols.values()),
            signals=tuple(self.signals.values()), legs=(), actuators=(), span=span(1, "model"))


# --------------------------------------------------------------------------
# Reference models
# --------------------------------------------------------------------------

TABLE1 = {"H": (0.1, 1, 0.010), "Q": (0.5, 0.2, 0.010), "T1": (1, 0.5, None), "T2": (0.1, 1, 0.010), "IP": (0.1, 1, 0.005)}


def add_npg(b: Builder, prefix: str, ti: str, h_to_t1, ip_drive, sensory=None, start_extensor=True):
    """The NPG (std/npg.circuit): extensor and flexor PhaseModules."""
    mods = {"extensor": (0.100, 1.5), "flexor": (0.050, 2.0)}
    for m, (t1_tau, _) in mods.items():
        for n, (theta, gain, tau) in TABLE1.items():
            path = f"{prefix}npg.{m}.{n}"
            b.neuron(path, "Interneuron", {"theta": theta, "gain": gain, "tau": t1_tau if tau is None else tau},
                     inits={"xp": 2.0} if (n == "H" and ((m == "extensor") == start_extensor)) else None)
        if sensory:
            for n in ("PF", "NF"):
                sig, s_off, K_p = sensory[m][n]
                b.neuron(f"{prefix}npg.{m}.{n}", "Sensory", {"s_off": s_off, "K_p": K_p, "K_v": 0.0, "tau": 0.005},
                         signals={"s": sig})
    for m, (_, pf_to_t1) in mods.items():
        o = "flexor" if m == "extensor" else "extensor"
        P = f"{prefix}npg.{m}."
        Oth = f"{prefix}npg.{o}."
        b.synapse(P + "H", P + "H", 4.0)
        b.synapse(P + "H", P + "Q", 4.0)
        b.synapse(P + "H", P + "T1", h_to_t1)
        b.synapse(P + "H", P + "IP", -2.0)
        b.synapse(P + "Q", Oth + "H", -5.0)
        b.synapse(P + "Q", Oth + "T1", -5.0)
        b.synapse(P + "Q", Oth + "T2", -5.0)
        b.synapse(P + "T1", P + "T2", 5.0)
        b.synapse(P + "T2", P + "H", -2.0)
        b.synapse(P + "T2", P + "Q", -3.0)
        b.synapse(P + "T2", Oth + "H", 3.0)
        if sensory:
            b.synapse(P + "IP", P + "PF", -2.0)
            b.synapse(P + "PF", P + "T1", pf_to_t1)
            b.synapse(P + "NF", P + "T2", -1.5)
        b.synapse(ti, P + "IP", ip_drive)


def fictive_model(h_to_t1: float = 3.0) -> CheckedModel:
    """The NPG without sensory input, H -> T1 strong enough to oscillate on its own."""
    b = Builder("Fictive")
    b.param("h_to_t1", h_to_t1)
    b.param("ip_drive", 2.71)
    b.neuron("ti", "Tonic", {"level": 1.0})
    add_npg(b, "", "ti", "h_to_t1", "ip_drive")
    return b.build()


HIND_MUSCLES = ("IP", "AB", "PB", "VL", "Gas", "Sol", "TA")
# synergy: (module, t_start, t_end, start_on_event, end_on_event, feedforward, feedback)
HIND_SYNERGIES = {
    "liftoff": ("flexor", 0.0, 0.050, 0, 0, {"PB": 0.2, "TA": 0.1}, []),
    "swing": ("flexor", 0.010, 1e9, 0, 0, {"IP": 0.5, "TA": 0.5},
              [("PB", "length", 0.9, -3, 0, "TA", 0.2), ("PB", "length", 0, 0, 0.2, "PB", 0.04)]),
    "touchdown": ("extensor", 0.0, 1e9, 0, 1, {"IP": 0.05, "VL": 0.05, "Gas": 0.1, "TA": 0.5},
                  [("PB", "length", 0, 0, 0.2, "PB", 0.04)]),
    "stance": ("extensor", 0.0, 1e9, 1, 0, {"AB": 0.2, "VL": 0.1, "Gas": 0.05, "Sol": 0.1},
               [("AB", "length", 0.8, 3, 0.5, "AB", 1.0), ("VL", "force", 0, 0.007, 0, "VL", 0.25),
                ("Sol", "force", 0, 0.01, 0, "Gas", 0.25), ("Gas", "force", 0, 0.01, 0, "Sol", 0.25),
                ("VL", "length", 0.8, 4, 0, "VL", 0.1), ("IP", "length", 0.8, 2, 0, "VL", 0.6),
                ("IP", "length", 0.8, 2, 0, "Sol", 0.6), ("IP", "length", 0.8, 2, 0, "IP", 0.2)]),
}


def add_hindleg(b: Builder, leg: str, start_extensor: bool = True):
    """A leg controller shaped like HindLeg of circuits/hindlegs.circuit."""
    P = f"{leg}."
    ti = b.neuron(P + "ti", "Tonic", {"level": 1.0})
    sensory = {"extensor": {"PF": ((f"{leg}.IP.length", "length"), 0.8, 5), "NF": ((f"{leg}.Sol.force", "force"), 5.0, 1.0)},
               "flexor": {"PF": ((f"{leg}.AB.length", "length"), 0.6, 5), "NF": ((f"{leg}.AB.length", "length"), 0.9, -20)}}
    add_npg(b, P, ti, 1.0, "ip_drive", sensory=sensory, start_extensor=start_extensor)
    for m in HIND_MUSCLES:
        b.neuron(f"{P}mn.{m}", "MotorNeuron")
    touch = b.neuron(P + "touch", "Relay", signals={"s": (f"{leg}.foot.contact", "contact")})
    for syn, (mod, t0, t1, son, eon, ff, fb) in HIND_SYNERGIES.items():
        S = f"{P}moss.{syn}."
        w = b.neuron(S + "window", "SynergyWindow", {"t_start": t0, "t_end": t1, "start_on_event": son, "end_on_event": eon})
        b.synapse(f"{P}npg.{mod}.H", w, 1.0, "phase")
        b.synapse(touch, w, 1.0, "start_event")
        b.synapse(touch, w, 1.0, "end_event")
        b.synapse(f"{P}npg.{mod}.IP", w, "moss_gate", "gate")
        for mus, wt in ff.items():
            f = b.neuron(S + f"ff.{mus}", "FeedForward")
            b.synapse(ti, f, wt, "drive")
            b.synapse(w, f, 1.0, "window")
            b.synapse(f, f"{P}mn.{mus}", 1.0)
        for k, (mus_s, q, s_off, K_p, K_v, mus, wt) in enumerate(fb):
            sn = b.neuron(S + f"fb{k}.sn", "Sensory", {"s_off": s_off, "K_p": K_p, "K_v": K_v, "tau": "fb_tau"},
                          signals={"s": (f"{leg}.{mus_s}.{q}", q)})
            vg = b.neuron(S + f"fb{k}.vg", "VariableGain")
            b.synapse(sn, vg, 1.0, "signal")
            b.synapse(w, vg, wt, "gain")
            b.synapse(vg, f"{P}mn.{mus}", 1.0)


def legs_model(legs=("LH", "RH", "LF", "RF")) -> CheckedModel:
    """The leg controller instanced once per leg (the benchmark's four-leg controller shape)."""
    b = Builder("Legs" + str(len(legs)))
    b.param("moss_gate", -2.0)
    b.param("fb_tau", 0.005, T)
    b.param("ip_drive", 2.71)
    for k, leg in enumerate(legs):
        add_hindleg(b, leg, start_extensor=(k % 2 == 0))
    return b.build()


# --------------------------------------------------------------------------
# Session helpers: one cache directory per test process, compiled kernels memoised
# --------------------------------------------------------------------------

import os
import sys
import tempfile

import numpy as np

REPO = Path(__file__).resolve().parent.parent
_CACHE_DIR = None
_COMPILED = {}
_CHECKED = {}


def use_session_cache() -> str:
    """Point NPGDSL_CACHE at a fresh directory, once per test process."""
    global _CACHE_DIR
    if _CACHE_DIR is None:
        _CACHE_DIR = tempfile.mkdtemp(prefix="npgdsl-test-cache-")
        os.environ["NPGDSL_CACHE"] = _CACHE_DIR
    return _CACHE_DIR


def compiled(model, key=None):
    """compile_model(model), memoised per key (default: the model's name)."""
    from npgdsl.run import compile_model

    use_session_cache()
    key = key or model.name
    if key not in _COMPILED:
        _COMPILED[key] = compile_model(model)
    return _COMPILED[key]


def have_frontend() -> bool:
    try:
        from npgdsl.frontend import check_files  # noqa: F401
    except ImportError:
        return False
    return True


def checked(relpath: str):
    """The checked model of a project circuit file (front end), memoised."""
    if relpath not in _CHECKED:
        from npgdsl.frontend import check_files

        res = check_files([str(REPO / relpath)])
        errors = [d for d in res.diagnostics if getattr(d, "severity", "error") == "error"]
        assert res.models and not errors, [str(d) for d in res.diagnostics]
        _CHECKED[relpath] = res.models[0]
    return _CHECKED[relpath]


def std_kinds() -> dict:
    """The standard library's kinds as the front end checks them (hand-made ones without it)."""
    if have_frontend():
        try:
            return dict(checked("circuits/hindlegs.circuit").kinds)
        except Exception:  # noqa: BLE001 - fall back to the hand-made kinds
            pass
    return dict(STD_KINDS)


def states_run(comp, n, dt, sigtab=None, overrides=None):
    """Step the compiled kernel n times from Python; returns X after each step (n+1 rows)."""
    values, P, X, I, D = comp.arrays(overrides, dt)
    ns = comp.layout.n_signals
    if sigtab is None:
        sigtab = np.zeros((1, 2 * ns))
    k = comp.kernel
    k.init_outputs(X, P, I, D, np.ascontiguousarray(sigtab[0]))
    rows = [X.copy()]
    for j in range(n):
        sig = np.ascontiguousarray(sigtab[0] if sigtab.shape[0] == 1 else sigtab[j])
        k.step(X, P, I, D, sig, dt)
        rows.append(X.copy())
    return np.array(rows), values


def state_col(comp, path, state):
    """Index in X of a neuron's state."""
    for b in comp.layout.blocks:
        if path in b.paths:
            return b.state_base[state] + b.paths.index(path)
    raise KeyError(path)
