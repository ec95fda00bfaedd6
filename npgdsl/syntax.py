"""The syntax tree: source text -> frozen dataclasses (the parse pass's output).

The grammar lives in ``grammar/npgdsl.lark`` (one source of truth); the LALR parser
and the tree builder are in :mod:`npgdsl.parser` (which imports lark). Every node
carries the :class:`Span` of its source text. ``lang.passes.parse.parse_file`` is the
entry point: a file's tree from the user cache when the file is unchanged
(``treecache``: lark is then not even imported), else from the parser.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from .model import Span

# ----------------------------------------------------------------------------
# Syntax tree
# ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Node:
    span: Span


# expressions
@dataclass(frozen=True)
class ENum(Node):
    value: float  # SI
    unit: str | None  # the unit as written, None for a bare number
    scale_dim: tuple | None = None  # (m, kg, s) exponents of the unit


@dataclass(frozen=True)
class EPath(Node):
    parts: tuple[str, ...]

    @property
    def text(self) -> str:
        return ".".join(self.parts)


@dataclass(frozen=True)
class EArg(Node):
    name: str | None
    value: "Expr"


@dataclass(frozen=True)
class ECall(Node):
    fn: str
    fn_span: Span
    args: tuple[EArg, ...]


@dataclass(frozen=True)
class EDeriv(Node):
    name: str


@dataclass(frozen=True)
class EUnary(Node):
    op: str  # "neg" | "not"
    arg: "Expr"


@dataclass(frozen=True)
class EBinary(Node):
    op: str
    left: "Expr"
    right: "Expr"
    op_span: Span | None = None


Expr = Union[ENum, EPath, ECall, EDeriv, EUnary, EBinary]


# dimensions as written
@dataclass(frozen=True)
class DName(Node):
    name: str


@dataclass(frozen=True)
class DOne(Node):
    pass


@dataclass(frozen=True)
class DOf(Node):
    name: str


@dataclass(frozen=True)
class DBin(Node):
    op: str  # "*" | "/"
    left: "DimT"
    right: "DimT"


@dataclass(frozen=True)
class DPow(Node):
    base: "DimT"
    power: int


@dataclass(frozen=True)
class DSignal(Node):
    dim: "DimT | None" = None  # signal(force): the signal must have this dimension


DimT = Union[DName, DOne, DOf, DBin, DPow, DSignal]


# kinds
@dataclass(frozen=True)
class KParam(Node):
    name: str
    type: DimT | None
    default: Expr | None
    domain: tuple["Bound", ...] = ()  # `tau: time > 0`: the values the parameter may take


@dataclass(frozen=True)
class Bound(Node):
    op: str  # < <= > >=
    value: "ENum"


@dataclass(frozen=True)
class SInput(Node):
    name: str
    mode: str


@dataclass(frozen=True)
class SState(Node):
    name: str
    dim: DimT | None
    init: Expr


@dataclass(frozen=True)
class SODE(Node):
    state: str
    rhs: Expr


@dataclass(frozen=True)
class SClamp(Node):
    state: str
    op: str
    bound: Expr


@dataclass(frozen=True)
class SAssign(Node):
    name: str
    value: Expr


@dataclass(frozen=True)
class SWhen(Node):
    cond: Expr
    assigns: tuple[SAssign, ...]


@dataclass(frozen=True)
class SOutput(Node):
    expr: Expr


@dataclass(frozen=True)
class KindDecl(Node):
    name: str
    params: tuple[KParam, ...]
    inputs: tuple[SInput, ...]
    states: tuple[SState, ...]
    odes: tuple[SODE, ...]
    clamps: tuple[SClamp, ...]
    whens: tuple[SWhen, ...]
    outputs: tuple[SOutput, ...]
    doc: str = ""


# modules
@dataclass(frozen=True)
class MParam(Node):
    name: str
    type: DimT | None
    default: Expr | None


@dataclass(frozen=True)
class MInstance(Node):
    target: EPath
    call: ECall


@dataclass(frozen=True)
class MFamily(Node):
    name: str
    members: tuple[tuple[str, Span], ...]
    call: ECall


@dataclass(frozen=True)
class MSlot(Node):
    names: tuple[tuple[str, Span], ...]


@dataclass(frozen=True)
class MSynapse(Node):
    pre: EPath
    post: EPath
    weight: Expr


@dataclass(frozen=True)
class MParamDecl(Node):
    name: str
    dim: DimT | None
    value: Expr
    doc: str = ""


@dataclass(frozen=True)
class MNames(Node):
    what: str  # "muscles" | "feet"
    names: tuple[tuple[str, Span], ...]


@dataclass(frozen=True)
class MRole(Node):
    what: str  # "phase" | "gate"
    target: EPath


@dataclass(frozen=True)
class MMoss(Node):
    parts: str
    parts_span: Span
    drive: EPath
    motors: str
    motors_span: Span
    gate: Expr


@dataclass(frozen=True)
class MInit(Node):
    target: EPath
    value: Expr


@dataclass(frozen=True)
class MRecord(Node):
    """``record "*.extensor.*", "LH.npg"`` in a circuit: what its runs record (globs of neuron
    outputs and states; ``npgc sim --record`` overrides it)."""

    patterns: tuple[str, ...]
    spans: tuple[Span, ...]
    every: "ENum | None" = None  # `every 1 ms`: the recording interval of a run without a body
    inputs: bool = False  # `inputs`: also the scripted signals


@dataclass(frozen=True)
class MSetFile(Node):
    """``set "best.yaml"`` in a circuit: the overrides file's values become symbol defaults."""

    target: str


@dataclass(frozen=True)
class SynStart(Node):
    offset: Expr | None  # None: at onset (or event only)
    event: EPath | None


@dataclass(frozen=True)
class SynEnd(Node):
    offset: Expr | None  # None with event None: end of phase
    event: EPath | None


@dataclass(frozen=True)
class FFItem(Node):
    muscle: str
    weight: Expr


@dataclass(frozen=True)
class FBRow(Node):
    cells: tuple[Expr, ...]
    muscle: str
    muscle_span: Span
    weight: Expr


@dataclass(frozen=True)
class FBBlock(Node):
    kwargs: tuple[EArg, ...]
    rows: tuple[FBRow, ...]


@dataclass(frozen=True)
class MSynergy(Node):
    name: str
    module: EPath
    start: SynStart
    end: SynEnd
    feedforward: tuple[FFItem, ...]
    feedback: tuple[FBBlock, ...]
    drive: EPath | None = None    # `drive PATH`: this synergy's tonic unit instead of the moss's


MStmt = Union[MInstance, MFamily, MSlot, MSynapse, MParamDecl, MNames, MRole, MMoss, MInit, MSetFile, MSynergy,
              MRecord]


@dataclass(frozen=True)
class ModuleDecl(Node):
    name: str
    params: tuple[MParam, ...]
    body: tuple[MStmt, ...]
    is_circuit: bool
    doc: str = ""


@dataclass(frozen=True)
class ParamDecl(Node):
    name: str
    dim: DimT | None
    value: Expr
    doc: str = ""


@dataclass(frozen=True)
class PartsDecl(Node):
    name: str
    roles: tuple[tuple[str, str, Span], ...]  # role, kind, span


@dataclass(frozen=True)
class ImportDecl(Node):
    target: str


Item = Union[ImportDecl, ParamDecl, KindDecl, ModuleDecl, PartsDecl]


@dataclass(frozen=True)
class SourceFileTree:
    path: str
    text: str
    items: tuple[Item, ...] = field(default_factory=tuple)


# ----------------------------------------------------------------------------
# The parser's options and limits (npgdsl/parser.py)
# ----------------------------------------------------------------------------

# the options of the language's parser (npgc fmt adds keep_all_tokens and a comment callback)
PARSER_OPTIONS = {"parser": "lalr", "lexer": "contextual", "propagate_positions": True, "maybe_placeholders": True}
MAX_SYNTAX_DEPTH = 200  # levels of the parse tree (an expression of ~100 nested operations)
MAX_NAME = 255  # characters of one name (a trace key, a file member, must stay short)


