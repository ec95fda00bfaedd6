"""A bodyless circuit as a LEMS file that pylems runs as it stands.

    export_lems(model, values, duration, dt, data_file) -> LemsExport   (the XML text)
    write_lems(path, model, overrides, duration, dt) -> LemsExport      (written atomically)

What maps to what (docs/exchange.md has the full table):

* every kind used by the circuit is a ``ComponentType`` (extending ``npgdslNeuron``)
  with its parameters, one ``<state>_init`` parameter per state (set by ``OnStart``),
  its ``Dynamics``: ``StateVariable``\\ s, a ``TimeDerivative`` per ODE, one
  ``OnCondition`` per clamp (``x .gt. c`` sets ``x = c``) and per ``when``, a
  ``DerivedVariable`` per input channel (the sum over the synapse children that
  feed it) and the output ``u``. ``min``, ``max``, ``clip`` and ``select``, which
  LEMS expressions lack, become ``ConditionalDerivedVariable``\\ s;
* every synapse is a child component of its target neuron (the type
  ``npgdslInput_from_<pre>``): ``v = w * u_<pre>``, with ``w`` the effective weight
  (``|w|`` into an inhibitory channel, as the kernel's D array) and ``channel``
  the index of the target's input channel it feeds;
* the circuit is one component of its own ``ComponentType`` holding the neurons
  as children; it publishes each presynaptic neuron's output as a derived
  variable ``u_<neuron>``, which the synapses read as a ``Requirement``; its state
  ``started`` (0 during the first step, then 1) multiplies the channels an output reads,
  so that ``u(0)`` sees the channels 0 as in npgdsl;
* the ``Simulation`` (its types are written into the file, so no include is
  needed) runs ``duration`` with step ``dt`` and records every neuron's ``u``
  in one ``OutputFile`` (time, then one column per neuron in model order).

Every number is the value of its symbol with the overrides (``--set``) applied,
in SI units, each parameter written with the SI unit of its dimension
(``Dimension`` and ``Unit`` elements are generated for the dimensions used).

How pylems steps it, and so how it differs from npgdsl's own run: pylems
advances every state with forward Euler (npgdsl uses exponential Euler for
affine ODEs), and it steps one component after another, children first, so
the network publishes the outputs once per step, after all neurons: a neuron's
ODE sees the presynaptic outputs of the previous step, one step later than the
synchronous update of docs/internals.md. The outputs themselves are those of
npgdsl (``u`` from the states and the channels). Both differences vanish as dt
goes to 0; tests/test_export_lems.py measures them.

What is refused (a located error, never an omission):

* E100: a neuron bound to a signal (a body or a scripted ``--inputs`` signal):
  a LEMS file has no source for it;
* E101: an expression with no LEMS form: a non-finite number, a condition used as
  a number, or ``min``/``max``/``clip``/``select`` of a state inside a ``clamp`` or a
  ``when`` (a ConditionalDerivedVariable is evaluated before the step);
* E102: a ``clamp`` or ``when`` that reads a state written by an earlier clamp,
  ``when`` or assignment: pylems evaluates every OnCondition on the values the
  ODE step left, npgdsl on the values left by the earlier rules. The one case
  that is provably the same is allowed: ``when x >= c`` after ``clamp x <= c``
  (and ``when x <= c`` after ``clamp x >= c``) with the same ``c``.

Nothing here imports pylems: the file is plain XML.
"""
from __future__ import annotations

import keyword
import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..io.atomic import atomic_write_text
from ..diagnostics import Diagnostic, render
from ..errors import UserError
from ..lang.builtins import BUILTINS
from ..lang.expr import refs
from ..lower import fill_params, lower
from ..model import Binary, Call, CheckedModel, Dim, Expr, KindDef, Num, Ref, Span, Unary
from ..lang.symbols import Overrides, evaluate_symbols
from ..units import DIMENSIONS, UNITS, ddiv, dmul, dpow, is_dimensionless

__all__ = ["LemsExport", "LemsExportError", "export_lems", "write_lems"]

# Its codes (E100-E102) are in the table of npgdsl/diagnostics.py and in docs/exchange.md.


class LemsExportError(UserError):
    """A construct of the circuit that LEMS (as pylems runs it) cannot express, at its place."""

    def __init__(self, code: str, message: str, span: Span | None = None, hint: str | None = None):
        super().__init__(code, message, hint)
        self.span = span

    @property
    def diagnostic(self) -> Diagnostic:
        return Diagnostic(self.code, self.message, self.span, self.hint)

    def render(self) -> str:
        return render(self.diagnostic)

    def __reduce__(self):
        return (type(self), (self.code, self.message, self.span, self.hint))


@dataclass(frozen=True)
class LemsExport:
    text: str  # the LEMS XML document
    data_file: str  # the OutputFile's fileName (pylems writes it in its working directory)
    columns: tuple[tuple[str, str], ...]  # (neuron path, LEMS id) of each data column after time
    duration: float
    dt: float
    component_types: tuple[str, ...] = field(default=())


# Names that a LEMS variable cannot have in pylems: ``t`` is time, the functions of
# its expression parser, Python's keywords (pylems generates ``self.<name>``), and the
# attributes of pylems's Runnable, which a variable of that name would overwrite.
_LEMS_FUNCTIONS = {"exp", "log", "ln", "sqrt", "sin", "cos", "tan", "sinh", "cosh", "tanh", "abs",
                   "ceil", "floor", "factorial", "random", "H"}
_RUNNABLE_ATTRS = {
    "add_attachment", "add_child", "add_child_to_group", "add_child_typeref", "add_derived_variable",
    "add_event_in_port", "add_event_out_port", "add_instance_variable", "add_method", "add_regime",
    "add_text_variable", "add_variable_recorder", "add_variable_recorder2", "array", "attachments",
    "children", "component", "configure_time", "copy", "current_regime", "debug", "derived_variables",
    "do_startup", "event_in_counters", "event_in_ports", "event_out_callbacks", "event_out_ports",
    "groups", "id", "inc_event_in", "instance_variables", "last_regime", "make_attachment", "methods",
    "new_regime", "parent", "plastic", "pop_state", "push_state", "record_variables",
    "recorded_variables", "regimes", "register_event_out_callback", "register_event_out_link",
    "reset_time", "resolve_path", "single_step", "single_step2", "state_stack", "time_completed",
    "time_step", "time_total", "toxml", "uchildren", "uid", "uid_count", "update_shadow_variables",
    "update_state_variables", "update_derived_variables", "update_derived_parameters",
    "update_kinetic_scheme", "run_startup_event_handlers", "run_preprocessing_event_handlers",
    "run_postprocessing_event_handlers", "self", "dt", "time", "math", "none",
    # attributes of a component element that are not parameters
    "type", "name", "extends", "description",
}
_RESERVED = {"t"} | _LEMS_FUNCTIONS | set(keyword.kwlist) | {"True", "False", "None"} | _RUNNABLE_ATTRS

# Types the file defines besides the kinds (a kind of the same name is renamed).
_BASE_NEURON = "npgdslNeuron"
_BASE_INPUT = "npgdslInput"
_SIM_TYPES = ("Simulation", "OutputFile", "OutputColumn")
# the elements of a LEMS document (a component is written as an element named after its type)
_LEMS_ELEMENTS = ("Lems", "Target", "Include", "Dimension", "Unit", "Assertion", "Constant", "ComponentType",
                  "Component", "Type")


class _Names:
    """Allocates distinct names that pylems can use, keeping the wanted name where possible."""

    def __init__(self, taken: Sequence[str] = ()):
        self.taken = set(taken)

    def get(self, want: str) -> str:
        base = want if want not in _RESERVED and not want.endswith("_shadow") else want + "_"
        name, k = base, 1
        while name in self.taken or name in _RESERVED:
            k += 1
            name = f"{base}_{k}"
        self.taken.add(name)
        return name


def _num(v: float) -> str:
    r = repr(float(v))
    return f"(0 - {r[1:]})" if r.startswith("-") else r


# --------------------------------------------------------------------------
# Dimensions and units
# --------------------------------------------------------------------------


class _Dims:
    """The LEMS Dimension and Unit of each npgdsl dimension used, named once."""

    def __init__(self):
        self.used: dict[tuple[int, int, int], tuple[str, str]] = {}

    def name(self, d: Dim | None) -> str:
        if d is None or is_dimensionless(d):
            return "none"
        return self._entry(d)[0]

    def value(self, v: float, d: Dim | None) -> str:
        if d is None or is_dimensionless(d):
            return repr(float(v))
        return repr(float(v)) + self._entry(d)[1]

    def _entry(self, d: Dim) -> tuple[str, str]:
        key = (d.m, d.kg, d.s)
        if key not in self.used:
            name = next((n for n, nd in DIMENSIONS.items() if nd == d and n not in ("velocity", "dimensionless")),
                        None)
            if name is None:
                def part(sym, e):
                    return "" if e == 0 else f"_{sym}{e}".replace("-", "m")
                name = "dim" + part("l", d.m) + part("m", d.kg) + part("t", d.s)
            unit = next((u for u, (scale, ud) in UNITS.items() if scale == 1.0 and ud == d), None)
            if unit is None:
                unit = f"SI_{name}"  # the SI unit of this dimension (power 0), e.g. N*s/m
            self.used[key] = (name, unit)
        return self.used[key]

    def elements(self) -> list[ET.Element]:
        out = []
        for (m, kg, s), (name, unit) in self.used.items():
            el = ET.Element("Dimension", name=name)
            for attr, e in (("m", kg), ("l", m), ("t", s)):
                if e:
                    el.set(attr, str(e))
            out.append(el)
        for (m, kg, s), (name, unit) in self.used.items():
            out.append(ET.Element("Unit", symbol=unit, dimension=name, power="0"))
        return out


def _dim_of(e: Expr, kd: KindDef) -> Dim | None:
    """The dimension of an expression of kind ``kd`` (None: any, a bare number)."""
    if isinstance(e, Num):
        return None
    if isinstance(e, Ref):
        if e.role == "param":
            return next(p.dim for p in kd.params if p.name == e.name)
        if e.role == "state":
            return next(s.dim for s in kd.states if s.name == e.name)
        return Dim()
    if isinstance(e, Unary):
        return _dim_of(e.arg, kd) if e.op == "neg" else Dim()
    if isinstance(e, Binary):
        a, b = _dim_of(e.left, kd), _dim_of(e.right, kd)
        if e.op in ("+", "-"):
            return a if a is not None else b
        if e.op in ("*", "/"):
            if a is None and b is None:
                return None
            a, b = a or Dim(), b or Dim()
            return dmul(a, b) if e.op == "*" else ddiv(a, b)
        if e.op == "^":
            if a is None or is_dimensionless(a):
                return a
            if isinstance(e.right, Num) and float(e.right.value).is_integer():
                return dpow(a, int(e.right.value))
            return Dim()
        return Dim()  # a condition
    if isinstance(e, Call):
        if e.fn in ("abs", "min", "max", "clip"):
            return next((d for d in (_dim_of(a, kd) for a in e.args) if d is not None), None)
        if e.fn == "select":
            return next((d for d in (_dim_of(a, kd) for a in e.args[1:]) if d is not None), None)
        return Dim()
    return None


def _reads_input(e: Expr) -> bool:
    return any(r.role == "input" for r in refs(e))


def _reads_state(e: Expr) -> set[str]:
    return {r.name for r in refs(e) if r.role == "state"}


# --------------------------------------------------------------------------
# One kind as a ComponentType
# --------------------------------------------------------------------------

_CMP = {"<": ".lt.", "<=": ".le.", ">": ".gt.", ">=": ".ge.", "==": ".eq.", "!=": ".neq."}
_NEG = {"<": ">=", "<=": ">", ">": "<=", ">=": "<", "==": "!=", "!=": "=="}
_ARITH = {"+", "-", "*", "/", "^"}
_DIRECT = {b.name: b.lems for b in BUILTINS.values() if b.lems is not None}  # from the one registry


class _KindType:
    """Translates one kind's expressions and builds its ComponentType."""

    def __init__(self, kd: KindDef, type_name: str, dims: _Dims, started: str):
        self.kd = kd
        self.type_name = type_name
        self.dims = dims
        names = _Names([started])  # the circuit's first-step flag, read as a Requirement
        self.started = started
        self.gate_inputs = False  # while translating the output: channels times `started`
        self.output = names.get("u")
        self.local: dict[str, str] = {}  # kind name -> LEMS name (params, states, inputs)
        for p in kd.params:
            if not p.is_signal:
                self.local[p.name] = names.get(p.name)
        for s in kd.states:
            self.local[s.name] = names.get(s.name)
        for i in kd.inputs:
            self.local[i.name] = names.get(i.name)
        self.init = {s.name: names.get(f"{s.name}_init") for s in kd.states}
        self.children = names.get("inputs")
        self.channel_index = {i.name: k for k, i in enumerate(kd.inputs)}
        self.names = names
        self.helpers: list[tuple[str, Dim | None, list[tuple[tuple[str, ...], str]]]] = []

    # --- expressions ---------------------------------------------------

    def _error(self, code: str, msg: str, span: Span | None, hint: str | None = None):
        return LemsExportError(code, msg, span or self.kd.span, hint)

    _MAX_CASES = 256

    def cases(self, e: Expr, span: Span | None) -> list[tuple[tuple[str, ...], str]]:
        """``e`` as cases (conditions, value): min, max, clip and select, which LEMS expressions
        lack, are lifted to the top, so that one ConditionalDerivedVariable computes ``e``
        (pylems reads a ConditionalDerivedVariable named in another derived variable one phase
        late, so none refers to another)."""
        if isinstance(e, Num):
            if not math.isfinite(e.value):
                raise self._error("E101", f"kind {self.kd.name}: the number {e.value!r} has no LEMS form", span,
                                  "LEMS numbers are finite: use a large finite value")
            return [((), _num(e.value))]
        if isinstance(e, Ref):
            if e.role in ("signal", "signal_rate"):
                raise self._error("E100", f"kind {self.kd.name} reads signal {e.name!r}: a LEMS file has no "
                                          "source for it", span, "export a circuit without signals")
            if e.role == "input" and self.gate_inputs:
                return [((), f"({self.local[e.name]} * {self.started})")]
            return [((), self.local[e.name])]
        if isinstance(e, Unary):
            if e.op != "neg":
                raise self._boolean(span)
            return [(c, f"(0 - {v})") for c, v in self.cases(e.arg, span)]
        if isinstance(e, Binary):
            if e.op not in _ARITH:
                raise self._boolean(span)
            return self._product(self.cases(e.left, span), self.cases(e.right, span), span,
                                 lambda a, b: f"({a} {e.op} {b})")
        if isinstance(e, Call):
            if e.fn in _DIRECT:
                return [(c, f"{_DIRECT[e.fn]}({v})") for c, v in self.cases(e.args[0], span)]
            if e.fn in ("min", "max"):
                out = self.cases(e.args[0], span)
                take, other = (".le.", ".gt.") if e.fn == "min" else (".ge.", ".lt.")
                for arg in e.args[1:]:
                    nxt = []
                    for ca, va in out:
                        for cb, vb in self.cases(arg, span):
                            nxt.append((ca + cb + (f"({va} {take} {vb})",), va))
                            nxt.append((ca + cb + (f"({va} {other} {vb})",), vb))
                    out = self._cap(nxt, span)
                return out
            if e.fn == "clip":
                x, lo, hi = e.args
                return self.cases(Call(fn="min", args=(Call(fn="max", args=(x, lo)), hi)), span)
            if e.fn == "select":
                c, a, b = e.args
                out = []
                for k, pos, neg in self.cond_cases(c, span):
                    out += [(k + ca + (pos,), va) for ca, va in self.cases(a, span)]
                    out += [(k + cb + (neg,), vb) for cb, vb in self.cases(b, span)]
                return self._cap(out, span)
            raise self._error("E101", f"kind {self.kd.name}: the function {e.fn}() has no LEMS form", span)
        raise TypeError(f"not an expression: {e!r}")

    def cond_cases(self, e: Expr, span: Span | None) -> list[tuple[tuple[str, ...], str, str]]:
        """A condition as cases (conditions, the condition, its negation)."""
        if isinstance(e, Binary) and e.op in _CMP:
            return [(c, f"({a} {_CMP[e.op]} {b})", f"({a} {_CMP[_NEG[e.op]]} {b})")
                    for c, (a, b) in self._pairs(self.cases(e.left, span), self.cases(e.right, span), span)]
        if isinstance(e, Binary) and e.op in ("and", "or"):
            other = "or" if e.op == "and" else "and"
            out = []
            for k1, p1, n1 in self.cond_cases(e.left, span):
                for k2, p2, n2 in self.cond_cases(e.right, span):
                    out.append((k1 + k2, f"({p1} .{e.op}. {p2})", f"({n1} .{other}. {n2})"))
            return self._cap(out, span)
        if isinstance(e, Unary) and e.op == "not":
            return [(k, n, p) for k, p, n in self.cond_cases(e.arg, span)]
        return [(c, f"({v} .neq. 0)", f"({v} .eq. 0)") for c, v in self.cases(e, span)]

    def _pairs(self, xs, ys, span):
        return self._cap([(cx + cy, (vx, vy)) for cx, vx in xs for cy, vy in ys], span)

    def _product(self, xs, ys, span, join):
        return [(c, join(a, b)) for c, (a, b) in self._pairs(xs, ys, span)]

    def _cap(self, out, span):
        if len(out) > self._MAX_CASES:
            raise self._error("E101", f"kind {self.kd.name}: this expression needs more than {self._MAX_CASES} "
                                      "cases of min/max/clip/select in LEMS", span,
                              "introduce a state or simplify the expression")
        return out

    def _boolean(self, span):
        return self._error("E101", f"kind {self.kd.name}: a condition used as a number has no LEMS form", span,
                           "write it with select(cond, 1, 0)")

    def num(self, e: Expr, span: Span | None, event: bool = False) -> str:
        """A numeric expression: its LEMS text, or the name of the ConditionalDerivedVariable that
        computes it. ``event``: inside an OnCondition, read on the values after the ODE step,
        where a derived variable (computed before the step) may only hold state-free values."""
        cs = self.cases(e, span)
        if len(cs) == 1 and not cs[0][0]:
            return cs[0][1]
        if event and _reads_state(e):
            raise self._error(
                "E101", f"kind {self.kd.name}: min/max/clip/select of a state inside a clamp or `when` has no "
                        "LEMS form that pylems evaluates after the ODE step", span,
                "LEMS has no conditional expression; split the rule into `when` rules with comparisons")
        fn = e.fn if isinstance(e, Call) and e.fn in ("min", "max", "clip", "select") else "cases"
        name = self.names.get(f"{fn}_{len(self.helpers) + 1}")
        self.helpers.append((name, _dim_of(e, self.kd), cs))
        return name

    def cond(self, e: Expr, span: Span | None, event: bool = False) -> str:
        cs = self.cond_cases(e, span)
        if len(cs) == 1 and not cs[0][0]:
            return cs[0][1]
        # a condition with min/max/...: compare its 0/1 value, computed as cases
        name = self.num(Call(fn="select", args=(e, Num(value=1.0), Num(value=0.0))), span, event)
        return f"({name} .gt. 0.5)"

    # --- the rules after the ODE step ----------------------------------

    def check_rule_order(self) -> None:
        """E102 where pylems's OnConditions (all on the post-ODE values) would differ from npgdsl."""
        written: dict[str, list] = {}  # state -> the rules that wrote it so far

        def where(rule) -> str:
            return f"{rule.span.path}:{rule.span.line}:{rule.span.col}"

        def refuse(rule, state, what, by=None):
            if by is None:
                first = written[state][0]
                by = f"the {'clamp' if hasattr(first, 'op') else '`when`'} at {where(first)} writes"
            raise self._error(
                "E102", f"kind {self.kd.name}: {what} reads state {state!r}, which {by} before it; pylems "
                        "evaluates every OnCondition on the values after the ODE step",
                rule.span, "make the rule read only states that no earlier clamp, `when` or assignment writes")

        for c in self.kd.clamps:
            for s in _reads_state(c.bound) | {c.state}:
                if s in written:
                    refuse(c, s, "this clamp")
            written.setdefault(c.state, []).append(c)
        for r in self.kd.resets:
            for s in _reads_state(r.cond):
                if s in written and not self._same_after_clamp(r.cond, s, written[s]):
                    refuse(r, s, "this `when`'s condition")
            assigned: set[str] = set()
            for target, value in r.assigns:
                for s in _reads_state(value):
                    if s in assigned:
                        refuse(r, s, f"the assignment to {target!r}", by="this `when` assigns")
                    if s in written:
                        refuse(r, s, f"the assignment to {target!r}")
                assigned.add(target)
            for target in assigned:
                written.setdefault(target, []).append(r)

    @staticmethod
    def _same_after_clamp(cond: Expr, state: str, writers: list) -> bool:
        """True when every use of ``state`` in ``cond`` is ``state >= c`` after the only writer
        ``clamp state <= c`` (or ``<=`` after ``>=``): min(x, c) >= c exactly when x >= c."""
        if len(writers) != 1 or not hasattr(writers[0], "op"):
            return False
        clamp = writers[0]
        want = ">=" if clamp.op == "<=" else "<="
        mirrored = "<=" if want == ">=" else ">="

        def ok(e) -> bool:
            if isinstance(e, Binary) and e.op in _CMP:
                if e.op == want and e.left == Ref(name=state, role="state") and e.right == clamp.bound:
                    return True
                if e.op == mirrored and e.right == Ref(name=state, role="state") and e.left == clamp.bound:
                    return True
                return state not in _reads_state(e)
            if isinstance(e, Binary) and e.op in ("and", "or"):
                return ok(e.left) and ok(e.right)
            if isinstance(e, Unary) and e.op == "not":
                return ok(e.arg)
            return state not in _reads_state(e)

        return ok(cond)

    # --- the ComponentType ---------------------------------------------

    def _conditional(self, parent, name, d, cases, exposure=None):
        """A ConditionalDerivedVariable; every case has its condition (pylems cannot order one
        with a default case among other derived variables)."""
        cdv = ET.SubElement(parent, "ConditionalDerivedVariable", name=name, dimension=self.dims.name(d))
        if exposure:
            cdv.set("exposure", exposure)
        for conds, value in cases:
            test = conds[0] if len(conds) == 1 else "(" + " .and. ".join(conds) + ")"
            ET.SubElement(cdv, "Case", condition=test, value=value)

    def element(self) -> ET.Element:
        kd = self.kd
        self.check_rule_order()
        # translate first: helpers are collected on the way
        odes = [(o.state, self.num(o.rhs, o.span)) for o in kd.odes]
        out_span = kd.output_span or kd.span
        self.gate_inputs = True
        output = self.cases(kd.output, out_span)
        self.gate_inputs = False
        reads_input = _reads_input(kd.output)
        clamps = []
        for c in kd.clamps:
            test = ".gt." if c.op == "<=" else ".lt."
            bound = self.num(c.bound, c.span, event=True)
            clamps.append((f"({self.local[c.state]} {test} {bound})", [(c.state, bound)]))
        resets = []
        for r in kd.resets:
            resets.append((self.cond(r.cond, r.span, event=True),
                           [(s, self.num(v, r.span, event=True)) for s, v in r.assigns]))

        ct = ET.Element("ComponentType", name=self.type_name, extends=_BASE_NEURON)
        ct.set("description", (kd.doc or f"npgdsl kind {kd.name}").strip().replace("\n", " "))
        for p in kd.params:
            if not p.is_signal:
                ET.SubElement(ct, "Parameter", name=self.local[p.name], dimension=self.dims.name(p.dim))
        for s in kd.states:
            ET.SubElement(ct, "Parameter", name=self.init[s.name], dimension=self.dims.name(s.dim))
        ET.SubElement(ct, "Children", name=self.children, type=_BASE_INPUT)
        if reads_input:
            ET.SubElement(ct, "Requirement", name=self.started, dimension="none")
        ET.SubElement(ct, "Exposure", name=self.output, dimension="none")
        for s in kd.states:
            ET.SubElement(ct, "Exposure", name=self.local[s.name], dimension=self.dims.name(s.dim))
        dyn = ET.SubElement(ct, "Dynamics")
        for s in kd.states:
            ET.SubElement(dyn, "StateVariable", name=self.local[s.name], dimension=self.dims.name(s.dim),
                          exposure=self.local[s.name])
        for i in kd.inputs:
            ET.SubElement(dyn, "DerivedVariable", name=self.local[i.name], dimension="none",
                          select=f"{self.children}[channel={self.channel_index[i.name]}]/v", reduce="add")
        for name, d, cases in self.helpers:
            self._conditional(dyn, name, d, cases)
        if len(output) == 1 and not output[0][0]:
            ET.SubElement(dyn, "DerivedVariable", name=self.output, dimension="none", exposure=self.output,
                          value=output[0][1])
        else:
            self._conditional(dyn, self.output, None, output, exposure=self.output)
        if kd.states:
            start = ET.SubElement(dyn, "OnStart")
            for s in kd.states:
                ET.SubElement(start, "StateAssignment", variable=self.local[s.name], value=self.init[s.name])
        for state, rhs in odes:
            ET.SubElement(dyn, "TimeDerivative", variable=self.local[state], value=rhs)
        for test, assigns in clamps + resets:
            oc = ET.SubElement(dyn, "OnCondition", test=test)
            for s, v in assigns:
                ET.SubElement(oc, "StateAssignment", variable=self.local[s], value=v)
        return ct


# --------------------------------------------------------------------------
# The document
# --------------------------------------------------------------------------


def _simulation_types() -> list[ET.Element]:
    """The Simulation, OutputFile and OutputColumn types (as LEMS's Simulation.xml), in the file
    so that it runs without includes."""
    of = ET.Element("ComponentType", name="OutputFile")
    ET.SubElement(of, "Text", name="path")
    ET.SubElement(of, "Text", name="fileName")
    ET.SubElement(of, "Children", name="outputColumn", type="OutputColumn")
    ET.SubElement(ET.SubElement(of, "Simulation"), "DataWriter", path="path", fileName="fileName")
    oc = ET.Element("ComponentType", name="OutputColumn")
    ET.SubElement(oc, "Path", name="quantity")
    ET.SubElement(ET.SubElement(oc, "Simulation"), "Record", quantity="quantity")
    sim = ET.Element("ComponentType", name="Simulation")
    ET.SubElement(sim, "Parameter", name="length", dimension="time")
    ET.SubElement(sim, "Parameter", name="step", dimension="time")
    ET.SubElement(sim, "ComponentReference", name="target", type="Component")
    ET.SubElement(sim, "Children", name="outputs", type="OutputFile")
    ET.SubElement(ET.SubElement(sim, "Dynamics"), "StateVariable", name="t", dimension="time")
    ET.SubElement(ET.SubElement(sim, "Simulation"), "Run", component="target", variable="t",
                  increment="step", total="length")
    return [of, oc, sim]


def _check_steps(duration: float, dt: float) -> None:
    from ..run import _steps  # the one rule for --dt and --duration (E095)

    _steps(duration, dt)


def export_lems(model: CheckedModel, values: Mapping[str, float], duration: float, dt: float,
                data_file: str | None = None) -> LemsExport:
    """The LEMS document of ``model`` with the evaluated symbols ``values`` (SI)."""
    duration, dt = float(duration), float(dt)
    _check_steps(duration, dt)
    for n in model.neurons:
        if n.signals:
            b = n.signals[0]
            sig = next((s for s in model.signals if s.name == b.signal), None)
            raise LemsExportError(
                "E100", f"neuron {n.path} reads signal {b.signal!r}: a LEMS file has no source for a "
                        "body or scripted signal", sig.span if sig is not None else n.span,
                "export a bodyless circuit without signals (the fictive NPG, examples/hopf.circuit)")
    by_name = {s.name: s for s in model.symbols}
    for n in model.neurons:
        for sym in list(n.params.values()) + list(n.inits.values()):
            v = values[sym]
            if not math.isfinite(v):
                raise LemsExportError("E101", f"{sym} = {v!r} has no LEMS form (numbers must be finite)",
                                      by_name[sym].span if sym in by_name else n.span,
                                      "give it a finite value (--set NAME=VALUE)")
    for s in model.synapses:
        if math.isinf(values[s.weight]):
            raise LemsExportError("E101", f"the weight {s.weight} = {values[s.weight]!r} has no LEMS form "
                                          "(numbers must be finite)", s.span, "give it a finite value")
    fill_params(lower(model), values)  # E094: a weight's sign its target does not accept (or NaN)

    dims = _Dims()
    dims.name(Dim(s=1))  # time, for the Simulation
    types = _Names(list(_SIM_TYPES) + list(_LEMS_ELEMENTS) + [_BASE_NEURON, _BASE_INPUT])
    used_kinds = list(dict.fromkeys(n.kind for n in model.neurons))
    # neuron ids and the network's published outputs share one namespace (the network runnable)
    net_names = _Names(["neurons"])
    ids = {n.path: net_names.get(n.path.replace(".", "__")) for n in model.neurons}
    # 0 during the first step, then 1: an output reads its channels times `started`, so that
    # u(0) sees the channels 0 as in npgdsl (pylems's start-up computes the outputs before
    # OnStart has set the states, and the synapses' first step sums those)
    started = net_names.get("started")
    kinds = {k: _KindType(model.kinds[k], types.get(k), dims, started) for k in used_kinds}
    kind_elements = [kinds[k].element() for k in used_kinds]
    pres = list(dict.fromkeys(s.pre for s in model.synapses))
    kind_of = {n.path: n.kind for n in model.neurons}
    published = {p: net_names.get(f"u_{ids[p]}") for p in pres}
    syn_types = {p: types.get(f"{_BASE_INPUT}_from_{ids[p]}") for p in pres}
    net_type = types.get(model.name)

    root = ET.Element("Lems")
    root.append(ET.Comment(f" circuit {model.name}, exported by npgdsl (docs/exchange.md): "
                           f"{len(model.neurons)} neurons, {len(model.synapses)} synapses; "
                           f"sources: {', '.join(Path(s.path).name for s in model.sources)} "))
    root.append(ET.Element("Target", component="sim"))
    body: list[ET.Element] = []
    body += _simulation_types()
    base = ET.Element("ComponentType", name=_BASE_NEURON,
                      description="an npgdsl neuron: its output u (dimensionless)")
    ET.SubElement(base, "Exposure", name="u", dimension="none")
    body.append(base)
    inp = ET.Element("ComponentType", name=_BASE_INPUT,
                     description="a synapse onto its parent neuron: v feeds the input channel `channel`")
    ET.SubElement(inp, "Parameter", name="channel", dimension="none")
    ET.SubElement(inp, "Exposure", name="v", dimension="none")
    body.append(inp)
    for p in pres:
        st = ET.Element("ComponentType", name=syn_types[p], extends=_BASE_INPUT,
                        description=f"a synapse from {p}: v = w * u of {p}")
        ET.SubElement(st, "Parameter", name="w", dimension="none")
        ET.SubElement(st, "Parameter", name="channel", dimension="none")
        ET.SubElement(st, "Requirement", name=published[p], dimension="none")
        ET.SubElement(st, "Exposure", name="v", dimension="none")
        ET.SubElement(ET.SubElement(st, "Dynamics"), "DerivedVariable", name="v", dimension="none",
                      exposure="v", value=f"(w * {published[p]})")
        body.append(st)
    body += kind_elements
    nt = ET.Element("ComponentType", name=net_type, description=f"npgdsl circuit {model.name}")
    ET.SubElement(nt, "Children", name="neurons", type=_BASE_NEURON)
    for p in pres:
        ET.SubElement(nt, "Exposure", name=published[p], dimension="none")
    ET.SubElement(nt, "Exposure", name=started, dimension="none")
    nd = ET.SubElement(nt, "Dynamics")
    ET.SubElement(nd, "StateVariable", name=started, dimension="none", exposure=started)
    for p in pres:
        ET.SubElement(nd, "DerivedVariable", name=published[p], dimension="none", exposure=published[p],
                      select=f"{ids[p]}/{kinds[kind_of[p]].output}")
    ET.SubElement(ET.SubElement(nd, "OnStart"), "StateAssignment", variable=started, value="0")
    ET.SubElement(ET.SubElement(nd, "OnCondition", test=f"({started} .lt. 0.5)"), "StateAssignment",
                  variable=started, value="1")
    body.append(nt)

    # the network component
    net = ET.Element(net_type, id="net")
    incoming: dict[str, list] = {}
    for s in model.synapses:
        incoming.setdefault(s.post, []).append(s)
    for n in model.neurons:
        kt = kinds[n.kind]
        kd = kt.kd
        el = ET.SubElement(net, kt.type_name, id=ids[n.path])
        for p in kd.params:
            if not p.is_signal:
                el.set(kt.local[p.name], dims.value(values[n.params[p.name]], p.dim))
        for st in kd.states:
            el.set(kt.init[st.name], dims.value(values[n.inits[st.name]], st.dim))
        child_names = _Names(list(kt.names.taken))
        modes = {i.name: i.mode for i in kd.inputs}
        for s in incoming.get(n.path, ()):
            w = float(values[s.weight])
            channel = s.channel(w)
            weff = abs(w) if modes[channel] == "inhibitory" else w
            ET.SubElement(el, syn_types[s.pre], id=child_names.get(f"from_{ids[s.pre]}"),
                          w=repr(weff), channel=str(kt.channel_index[channel]))
    body.append(net)

    if data_file is None:
        data_file = f"{model.name}.dat"
    sim = ET.Element("Simulation", id="sim", length=dims.value(duration, Dim(s=1)),
                     step=dims.value(dt, Dim(s=1)), target="net")
    of = ET.SubElement(sim, "OutputFile", id="outputs", fileName=data_file, path=".")
    columns = []
    for n in model.neurons:
        ET.SubElement(of, "OutputColumn", id=ids[n.path], quantity=f"{ids[n.path]}/{kinds[n.kind].output}")
        columns.append((n.path, ids[n.path]))
    body.append(sim)

    for el in dims.elements():
        root.append(el)
    for el in body:
        root.append(el)
    ET.indent(root, space="  ")
    text = '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    return LemsExport(text=text, data_file=data_file, columns=tuple(columns), duration=duration, dt=dt,
                      component_types=tuple(kinds[k].type_name for k in used_kinds))


def write_lems(path: str | Path, model: CheckedModel, overrides: Mapping[str, float] | Sequence[str] | None,
               duration: float, dt: float) -> LemsExport:
    """Export and write ``path`` whole or not at all; the data file is ``<stem>.dat``."""
    path = Path(path)
    if overrides is None or isinstance(overrides, Mapping):
        ov = dict(overrides or {})
    else:
        ov = Overrides.parse(model, list(overrides))
    values = evaluate_symbols(model, ov)
    res = export_lems(model, values, duration, dt, data_file=f"{path.stem}.dat")
    atomic_write_text(path, res.text)
    return res
