"""The checked model: what the front end hands to lowering.

Every value here is immutable (frozen pydantic models) and serialisable to
JSON; ``npgc schema`` prints the JSON schema of :class:`CheckedModel`.

The checked model is *flat*: templates are elaborated, names are resolved to
dotted instance paths, every quantity is in SI units and every dimension has
been checked. Nothing downstream needs the syntax tree again.

Vocabulary
----------
kind        a neuron model declared in the language (``kind Interneuron(...) {...}``)
neuron      one instance of a kind, named by its dotted path (``LH.npg.extensor.H``)
symbol      a named, overridable scalar (a ``param``, a module parameter of one
            instance, one neuron's parameter, a synapse weight, a state's initial
            value). Symbols are kernel inputs, never baked constants: ``--set``
            overrides them without recompiling.
signal      a sensory quantity bound by name (``LH.IP.length``), supplied every
            step by a body, a CSV file, or 0.
"""
from __future__ import annotations

from typing import Annotated, Literal, Union

from pydantic import Field

from .frozen import Frozen
from .units import Dim  # the dimension lives with the unit table (no import cycle)

SCHEMA_VERSION = 2  # 2: symbol defaults are Exprs (one expression tree)


class Span(Frozen):
    """A place in a source file (1-based line and column)."""

    path: str
    line: int
    col: int
    end_line: int | None = None
    end_col: int | None = None


# --------------------------------------------------------------------------
# Expressions inside kinds (resolved; names carry their role).
# --------------------------------------------------------------------------

RefRole = Literal["param", "state", "input", "signal", "signal_rate", "symbol"]


class Num(Frozen):
    op: Literal["num"] = "num"
    value: float


class Ref(Frozen):
    op: Literal["ref"] = "ref"
    name: str
    role: RefRole


class Unary(Frozen):
    op: Literal["neg", "not"]
    arg: "Expr"


class Binary(Frozen):
    op: Literal["+", "-", "*", "/", "^", "<", "<=", ">", ">=", "==", "!=", "and", "or"]
    left: "Expr"
    right: "Expr"


class Call(Frozen):
    """A builtin function: exp, log, sqrt, abs, tanh, min, max, clip, select."""

    op: Literal["call"] = "call"
    fn: str
    args: tuple["Expr", ...]


Expr = Annotated[Union[Num, Ref, Unary, Binary, Call], Field(discriminator="op")]


class Affine(Frozen):
    """``rhs == a + b * x`` with ``a`` and ``b`` free of ``x``.

    Found by the compiler for each ODE; when it exists the state is advanced
    with exponential Euler (exact when ``a`` and ``b`` are constant over the
    step), otherwise with forward Euler.
    """

    a: Expr
    b: Expr
    b_is_parametric: bool = Field(
        description="b depends on parameters only: exp(b*dt) is computed once per run"
    )


class ParamDecl(Frozen):
    name: str
    # The dimension is ``dim`` times the product of dim(signal)^power over
    # ``signal_dims`` (e.g. ``K_p: 1/dim(s)`` is dim=1, signal_dims=(("s", -1),)).
    dim: Dim
    signal_dims: tuple[tuple[str, int], ...] = ()
    default: Expr | None = None  # over other params of the kind
    is_signal: bool = False  # a ``signal`` parameter: bound to a model signal, not a number
    # the values it may take (``tau: time > 0``): (operator, SI bound), all must hold
    domain: tuple[tuple[Literal["<", "<=", ">", ">="], float], ...] = ()


class InputDecl(Frozen):
    name: str
    # all: sum of u*w; excitatory: sum of u*w over w > 0; inhibitory: sum of u*|w| over w < 0
    mode: Literal["all", "excitatory", "inhibitory"] = "all"


class SignalDecl(Frozen):
    name: str
    dim: Dim | None = None  # None: the dimension is that of whatever signal is bound


class StateDecl(Frozen):
    name: str
    dim: Dim
    init: Expr  # over the kind's params


class ODE(Frozen):
    state: str
    rhs: Expr
    affine: Affine | None
    span: Span


class Clamp(Frozen):
    state: str
    op: Literal["<=", ">="]
    bound: Expr
    span: Span


class Reset(Frozen):
    cond: Expr
    assigns: tuple[tuple[str, Expr], ...]
    span: Span


class KindDef(Frozen):
    """A neuron kind: the equations of one unit, written in the language."""

    name: str
    params: tuple[ParamDecl, ...]
    inputs: tuple[InputDecl, ...]
    signals: tuple[SignalDecl, ...]
    states: tuple[StateDecl, ...]
    odes: tuple[ODE, ...]
    clamps: tuple[Clamp, ...]
    resets: tuple[Reset, ...]
    output: Expr
    span: Span
    output_span: Span | None = None
    doc: str = ""


# --------------------------------------------------------------------------
# Symbols: overridable scalars with a default that may depend on other symbols.
# A default is an Expr whose Refs have the role "symbol" (one expression tree).
# --------------------------------------------------------------------------


class Symbol(Frozen):
    name: str
    dim: Dim
    default: Expr  # over other symbols (Refs of role "symbol")
    origin: Literal["param", "module_param", "neuron_param", "weight", "init"]
    span: Span
    doc: str = ""  # the comment on the declaring line, if any


# --------------------------------------------------------------------------
# The elaborated network.
# --------------------------------------------------------------------------


class SignalBinding(Frozen):
    """A kind's signal slot bound to a named signal of the model."""

    slot: str  # the kind's signal name, e.g. "s"
    signal: str  # the model signal, e.g. "LH.IP.length"


class Neuron(Frozen):
    path: str
    kind: str
    params: dict[str, str]  # kind param -> symbol name
    inits: dict[str, str]  # kind state -> symbol name of its initial value
    signals: tuple[SignalBinding, ...] = ()
    span: Span


def weight_sign(w: float, takes_positive: bool) -> str | None:
    """Which of a synapse's channels a weight value feeds: "pos" for w >= 0, "neg" for w < 0,
    None for NaN. A zero weight (-0 too) adds nothing, so on a synapse without a positive
    channel it feeds the negative one (a pathway switched off by its weight). The one rule the
    signs pass, the kernel's parameters (lower.fill_params), the interpreter and the LEMS
    export share."""
    if w != w:
        return None
    if w < 0.0 or (w == 0.0 and not takes_positive):
        return "neg"
    return "pos"


class Synapse(Frozen):
    pre: str
    post: str
    # Channel of ``post`` that receives the synapse when the weight is >= 0 / < 0 (a zero
    # weight: the negative channel when there is no positive one; weight_sign).
    # None: that sign is not accepted (the weight symbol is checked at run time).
    channel_pos: str | None
    channel_neg: str | None
    weight: str  # symbol name
    span: Span

    def channel(self, w: float) -> str | None:
        """The channel that weight value ``w`` feeds; None when this synapse does not take it."""
        side = weight_sign(w, self.channel_pos is not None)
        return None if side is None else (self.channel_pos if side == "pos" else self.channel_neg)


Quantity = Literal["length", "velocity", "force", "contact", "grf", "trunk"]


class Signal(Frozen):
    name: str  # "<leg>.<muscle>.<quantity>", "<leg>.<foot>.contact" or "<leg>.<foot>.grf"
    leg: str  # dotted path of the module instance that declares the muscle or foot
    subject: str  # the muscle or foot name
    quantity: Quantity
    dim: Dim
    span: Span  # first reference


class Actuator(Frozen):
    """A motor neuron whose output is a muscle's excitation."""

    leg: str
    muscle: str
    neuron: str
    span: Span


class Leg(Frozen):
    """A module instance that declares muscles and feet (it binds to a body leg)."""

    path: str
    module: str
    muscles: tuple[str, ...]
    feet: tuple[str, ...]
    span: Span  # the module's name in its declaration
    instance_span: Span | None = None  # where the leg is instanced (``LH = HindLeg()``)
    name_spans: dict[str, Span] = {}  # each muscle and foot name in the muscles / feet declaration


class SourceFile(Frozen):
    path: str
    sha256: str


class CheckedModel(Frozen):
    schema_version: int = SCHEMA_VERSION
    name: str  # the circuit's name
    sources: tuple[SourceFile, ...]
    kinds: dict[str, KindDef]
    neurons: tuple[Neuron, ...]
    synapses: tuple[Synapse, ...]
    symbols: tuple[Symbol, ...]
    signals: tuple[Signal, ...]
    legs: tuple[Leg, ...]
    actuators: tuple[Actuator, ...]
    span: Span
    # how the kind's ODEs are stepped (docs/language.md, Integration): exponential Euler where the
    # right-hand side is affine in the state (else forward Euler), or classical fourth-order
    # Runge-Kutta of each neuron's ODEs (inputs and signals held over the step)
    integrator: Literal["exp_euler", "rk4"] = "exp_euler"
    # what a run records (the circuit's `record` statements: globs of outputs and states); () = every output
    record: tuple[str, ...] = ()
    record_dt: float | None = None  # `record every 1 ms`: the interval of a run without a body (s)
    record_inputs: bool = False  # `record inputs`: the scripted signals too


for _m in (Unary, Binary, Call, Affine, ParamDecl, StateDecl, ODE, Clamp, Reset, KindDef, Symbol):
    _m.model_rebuild()
