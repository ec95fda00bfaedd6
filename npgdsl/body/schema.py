"""The body file: a declarative YAML description of the cat, validated with pydantic v2.

``load_body(path)`` returns a :class:`BodySpec`: every quantity in SI, every name resolved,
one :class:`LegSpec` per leg instance (LH, RH, LF, RF). Mistakes become
``npgdsl.errors.UserError`` with a ``file:line:col``, the key path and a did-you-mean:

======  ===============================================================
B001    not valid YAML (or a duplicated key)
B002    unknown key
B003    bad value (wrong type, wrong unit or dimension, out of range)
B004    unknown name (segment, joint, leg type, girdle, muscle)
B005    inconsistent body (a joint chain that is not a tree, a muscle
        with no arm, a reference posture missing a joint, ...)
======  ===============================================================

The format is documented in docs/body.md; ``circuits/bodies/cat.yaml`` is the example.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Literal, Optional, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationError, model_validator

from ..model import Dim
from ..units import DIMENSIONLESS, FORCE, LENGTH, MASS, TIME, TORQUE, describe_dim, parse_quantity
from . import muscles as MK
from ..io.yamlsrc import Located, load_located, merge_located, raise_validation, suggest

# --------------------------------------------------------------------------
# Quantities: "0.10 m", "3.5 kg", "-30 deg", "85 percent".
# --------------------------------------------------------------------------

ROT_STIFFNESS = TORQUE  # N*m/rad (rad is dimensionless)
ROT_DAMPING = Dim(m=2, kg=1, s=-1)  # N*m*s/rad
INERTIA = Dim(m=2, kg=1)
from ..units import ANGULAR_SPEED, LIN_DAMPING, SPEED  # noqa: E402,F401


class SI(float):
    """A float already in SI units: a quantity field takes it as it is (no unit needed)."""


def _quantity(dim: Dim, what: str, example: str, *constraints, unit_required: bool = True):
    """A float field given as a quantity of dimension ``dim`` ("0.10 m"), in SI; ``what`` and
    ``example`` (a value of it, with its unit) are said in its errors. A bare number other than 0
    needs its unit unless ``unit_required`` is false."""
    def parse(v):
        if isinstance(v, SI):  # a value already in SI (an override from a sweep or tuning run)
            return float(v)
        if isinstance(v, bool):
            raise ValueError(f"expected {what}, got {v!r}")
        if isinstance(v, (int, float)):
            if unit_required and v != 0:
                raise ValueError(f"expected {what} with a unit (e.g. '{example}'), got the bare number {v}")
            if not unit_required or v == 0:
                return float(v)
        if not isinstance(v, str):
            raise ValueError(f"expected {what}, got {type(v).__name__}")
        try:
            value, d = parse_quantity(v)
        except KeyError as e:
            raise ValueError(f"unknown unit {e.args[0]!r} in {v!r}")
        except ValueError:
            raise ValueError(f"expected {what} such as '{example}', got {v!r}")
        if d != dim:
            raise ValueError(f"expected {what} (e.g. '{example}'), got {v!r}, which is {describe_dim(d)}")
        if what == "an angle" and not any(u in v for u in ("deg", "rad")):
            raise ValueError(f"an angle needs its unit, 'deg' or 'rad' (got {v!r})")
        return value

    # what the body-file overrides (npgdsl/body/overrides.py) read: the field's dimension and name
    parse.dim, parse.what = dim, what
    return Annotated[float, BeforeValidator(parse), *constraints]


Length = _quantity(LENGTH, "a length", "2 cm")
Mass = _quantity(MASS, "a mass", "0.1 kg", Field(gt=0))  # a mass is positive
Force = _quantity(FORCE, "a force", "50 N")
Time = _quantity(TIME, "a time", "6 ms")
Angle = _quantity(DIMENSIONLESS, "an angle", "-30 deg")
TorqueQ = _quantity(TORQUE, "a torque", "0.1 N*m")
RotStiffness = _quantity(ROT_STIFFNESS, "a rotational stiffness", "0.02 N*m/rad")
RotDamping = _quantity(ROT_DAMPING, "a rotational damping", "0.002 N*m*s/rad")
InertiaQ = _quantity(INERTIA, "an inertia", "2e-4 kg*m^2")
LinDamping = _quantity(LIN_DAMPING, "a linear damping", "1.5 N*s/m")
Speed = _quantity(SPEED, "a speed", "0.5 m/s")
AngSpeed = _quantity(ANGULAR_SPEED, "an angular speed", "-0.3 rad/s")
Fraction = _quantity(DIMENSIONLESS, "a fraction", "85 percent", unit_required=False)
Number = _quantity(DIMENSIONLESS, "a number", "1", unit_required=False)


class M(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# --------------------------------------------------------------------------
# The file's models.
# --------------------------------------------------------------------------


class Ground(M):
    friction: Annotated[float, Field(ge=0)] = 1.0
    restitution: Annotated[float, Field(ge=0, le=1)] = 0.0
    size: tuple[Length, Length, Length] = (20.0, 20.0, 0.1)


class Trunk(M):
    size: tuple[Length, Length, Length]  # x (forward), y (lateral), z (vertical)
    mass: Mass
    com: Length = 0.0  # forward offset of the COM from the box centre


class Girdle(M):
    x: Length  # forward position of the joint line in the trunk frame (box centre)
    z: Length = 0.0  # height of the joint centres below (-) or above (+) the trunk axis
    pitch: Angle = 0.0  # the girdle joints' frame pitched about y (+ = front lower) against the trunk


PAW_MAX = 0.04  # issue 10: no paw wider than a cat's (biomech.md: 2.5-3 cm)


class Segment(M):
    length: Length
    mass: Mass
    radius: Length  # capsule radius
    inertia: Optional[tuple[InertiaQ, InertiaQ, InertiaQ]] = None  # about the COM; default: uniform rod
    collide: bool = False  # only feet collide
    # a foot's paw across (y): two toe spheres whose outer edges are paw_width apart (default:
    # one sphere). At most a cat's paw, 4 cm (issue 10).
    paw_width: Optional[Length] = None

    @model_validator(mode="after")
    def _paw(self):
        if self.paw_width is not None and not 0.0 < self.paw_width <= PAW_MAX:
            raise ValueError(f"paw_width {self.paw_width * 100:.3g} cm: a paw is at most a cat's, "
                             f"{PAW_MAX * 100:.0f} cm across (and more than 0)")
        if self.paw_width is not None and not self.collide:
            raise ValueError("paw_width is for a foot segment (collide: true)")
        return self


class SoftLimit(M):
    lower: Angle  # onset below which a restoring torque grows
    upper: Angle
    stiffness: TorqueQ  # k in k*(exp(d/w) - 1)
    width: Angle  # w
    max_torque: TorqueQ = 2.0


class Joint(M):
    parent: str  # 'girdle' or a segment of the same leg
    child: str
    axis: tuple[float, float, float] = (0.0, 1.0, 0.0)
    positive: str  # anatomical meaning of +theta ('extension', 'flexion', 'retraction', ...)
    range: tuple[Angle, Angle]  # hard limits (DART position limits)
    stiffness: RotStiffness = 0.0  # implicit DART spring towards 'rest'
    rest: Angle = 0.0
    damping: RotDamping = 0.0  # implicit DART joint damping
    soft: Optional[SoftLimit] = None
    # mirror: a right leg's axis is mirrored through the sagittal plane (x and z negated), so
    # that + means the same anatomically on both sides (abduction about x)
    mirror: bool = False

    @model_validator(mode="after")
    def _order(self):
        if not self.range[0] < self.range[1]:
            raise ValueError("range must be [lower, upper] with lower < upper")
        if self.soft is not None and not self.soft.lower < self.soft.upper:
            raise ValueError("soft.lower must be below soft.upper")
        return self


class Geometry(M):
    """A triangle path: origin at distance a, insertion at b from the joint; the angle
    gamma between them is gamma_ref at the reference posture and moves with the joint."""

    origin: Length
    insertion: Length
    angle_ref: Angle
    sign: Literal[1, -1]  # +1: the muscle shortens as theta grows (r > 0)


Arm = Union[Length, Geometry]


class Tendon(M):
    length: Optional[Length] = None  # tendon length at F0 (LT0)
    ratio: Optional[Fraction] = None  # or LT0 = ratio * L0
    ct: float = MK.TENDON["ct"]
    kt: float = MK.TENDON["kt"]
    lrt: float = MK.TENDON["lrt"]

    @model_validator(mode="after")
    def _one(self):
        if (self.length is None) == (self.ratio is None):
            raise ValueError("give exactly one of 'length' and 'ratio'")
        return self


class Activation(M):
    rise: Time
    fall: Time


class NaturalLength(M):
    fraction: Fraction  # L0 = fraction * the longest fibre length over the spanned joints' soft ranges
    of: Literal["max_length"] = "max_length"


class Muscle(M):
    fmax: Annotated[Force, Field(ge=0)]
    l0: Optional[Length] = None  # natural (optimal) fibre length
    natural_length: Optional[NaturalLength] = None
    x_ref: Optional[Number] = None  # normalised fibre length at the reference posture
    length_ref: Optional[Length] = None  # or the fibre length there
    fibre: Literal["slow", "fast"]
    arms: dict[str, Arm]
    tendon: Optional[Tendon] = None
    activation: Optional[Activation] = None
    lmax: Number = 1.2  # PE1's Lmax / L0
    curves: dict[str, float] = {}  # overrides of the Brown constants (beta, omega, ...)

    @model_validator(mode="after")
    def _lengths(self):
        if (self.l0 is None) == (self.natural_length is None):
            raise ValueError("give exactly one of 'l0' and 'natural_length'")
        if (self.x_ref is None) == (self.length_ref is None):
            raise ValueError("give exactly one of 'x_ref' and 'length_ref'")
        if not self.arms:
            raise ValueError("a muscle needs at least one arm")
        bad = set(self.curves) - set(MK.SLOW) - set(MK.PASSIVE)
        if bad:
            raise ValueError(f"unknown curve constant {sorted(bad)[0]!r}")
        return self


class Foot(M):
    segment: str
    aliases: list[str] = []


class LegType(M):
    girdle: str
    segments: dict[str, Segment]
    joints: dict[str, Joint]
    muscles: dict[str, Muscle]
    feet: dict[str, Foot]
    reference_posture: dict[str, Angle]
    activation: Optional[Activation] = None  # default for this leg type's muscles


class Leg(M):
    type: str
    side: Literal["left", "right"]
    offset: Length  # lateral distance of the joint line from the midline


class Support(M):
    at: str  # a girdle: the pivot is on the trunk axis at that girdle's x
    kind: Literal["slider_pitch"] = "slider_pitch"


class BodyFile(M):
    body: str
    ground: Ground = Ground()
    trunk: Trunk
    girdles: dict[str, Girdle]
    activation: Activation
    leg_types: dict[str, LegType]
    legs: dict[str, Leg]
    supports: dict[str, Support] = {}


# --------------------------------------------------------------------------
# The resolved body.
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class SegmentSpec:
    name: str  # "<leg>.<segment>"
    length: float
    mass: float
    radius: float
    inertia: tuple[float, float, float]
    collide: bool
    paw_width: Optional[float] = None


@dataclass(frozen=True)
class JointSpec:
    name: str  # "<leg>.<joint>"
    short: str
    parent: str  # "trunk" or "<leg>.<segment>"
    child: str
    offset: tuple[float, float, float]  # joint position in the parent frame
    axis: tuple[float, float, float]
    positive: str
    lower: float
    upper: float
    stiffness: float
    rest: float
    damping: float
    soft: Optional[tuple[float, float, float, float, float]]  # lower, upper, k, w, tmax
    pitch: float = 0.0  # the joint frame's pitch about y in the parent (a girdle's `pitch`)


@dataclass(frozen=True)
class SpanSpec:
    joint: str  # "<leg>.<joint>"
    kind: int  # 0 constant, 1 triangle
    r: float  # constant arm, or the arm at the reference posture for a triangle
    theta_ref: float
    a: float = 0.0
    b: float = 0.0
    gamma_ref: float = 0.0
    sign: float = 1.0


@dataclass(frozen=True)
class MuscleSpec:
    name: str  # "<leg>.<muscle>"
    leg: str
    short: str
    fmax: float
    l0: float
    l_ref: float  # MTU length at the reference posture (m)
    x_ref: float
    lt0: float  # 0 without tendon
    tact: float
    tdeact: float
    lmax: float
    curves: dict  # the Brown constants, fibre type plus overrides
    fibre: str
    spans: tuple[SpanSpec, ...]


@dataclass(frozen=True)
class FootSpec:
    name: str  # "<leg>.<foot>"
    leg: str
    short: str
    segment: str
    aliases: tuple[str, ...]


@dataclass(frozen=True)
class LegSpec:
    name: str
    type: str
    girdle: str
    side: str
    joints: tuple[JointSpec, ...]  # in chain order
    segments: tuple[SegmentSpec, ...]
    muscles: tuple[MuscleSpec, ...]
    feet: tuple[FootSpec, ...]
    reference: dict


@dataclass(frozen=True)
class BodySpec:
    name: str
    path: str
    ground: Ground
    trunk: Trunk
    girdles: dict
    legs: dict  # name -> LegSpec
    supports: dict  # name -> Support
    source: Located = field(repr=False, compare=False)
    file: Optional[BodyFile] = field(default=None, repr=False, compare=False)  # the validated file
    overrides: dict = field(default_factory=dict)  # `body.<key path>` -> SI, applied to `base`
    base: Optional["BodySpec"] = field(default=None, repr=False, compare=False)  # the body as its file says

    def muscles(self, legs=None):
        return [m for l in self.legs.values() if legs is None or l.name in legs for m in l.muscles]


def load_body(path: str | Path) -> BodySpec:
    src = load_located(path, "B001")
    src = _with_base(src, ())
    try:
        bf = BodyFile.model_validate(src.data)
    except ValidationError as e:
        raise_validation(src, e, BodyFile, "B002", "B003")
    return resolve(bf, src)


def _with_base(src: Located, seen: tuple) -> Located:
    """A body file with ``base: OTHER.yaml`` (beside it) is that file with this one's values
    merged over it (mappings key by key; yamlsrc.merge_located)."""
    if not isinstance(src.data, dict) or "base" not in src.data:
        return src
    b = src.data["base"]
    if not isinstance(b, str):
        raise src.error("B003", ("base",), "base: expects a body file name, e.g. 'cat.yaml'")
    bp = Path(src.path).parent / b
    if not bp.is_file():
        raise src.error("B004", ("base",), f"base body file not found: {bp}", "give a path relative to this file")
    if str(bp.resolve()) in seen:
        raise src.error("B005", ("base",), "the base files form a cycle")
    base = _with_base(load_located(bp, "B001"), seen + (str(Path(src.path).resolve()),))
    return merge_located(base, src, drop=("base",))


def _rod_inertia(seg: Segment) -> tuple[float, float, float]:
    if seg.inertia is not None:
        return seg.inertia
    m, L, r = seg.mass, seg.length, seg.radius
    ixx = m * L * L / 12.0 + m * r * r / 4.0
    return (ixx, ixx, m * r * r / 2.0)


def resolve(bf: BodyFile, src: Located) -> BodySpec:
    legs = {}
    for lname, leg in bf.legs.items():
        kp = ("legs", lname)
        if leg.type not in bf.leg_types:
            raise src.error("B004", kp + ("type",), f"unknown leg type '{leg.type}'", suggest(leg.type, bf.leg_types))
        lt = bf.leg_types[leg.type]
        tkp = ("leg_types", leg.type)
        if lt.girdle not in bf.girdles:
            raise src.error("B004", tkp + ("girdle",), f"unknown girdle '{lt.girdle}'", suggest(lt.girdle, bf.girdles))
        legs[lname] = _resolve_leg(lname, leg, lt, bf, src, tkp)
    for sname, sup in bf.supports.items():
        if sup.at not in bf.girdles:
            raise src.error("B004", ("supports", sname, "at"), f"unknown girdle '{sup.at}'", suggest(sup.at, bf.girdles))
    return BodySpec(bf.body, src.path, bf.ground, bf.trunk, dict(bf.girdles), legs, dict(bf.supports), src, bf)


def _resolve_leg(lname, leg: Leg, lt: LegType, bf: BodyFile, src: Located, tkp) -> LegSpec:
    side = 1.0 if leg.side == "left" else -1.0
    g = bf.girdles[lt.girdle]
    # joints: a chain (tree) rooted at the girdle
    children = {}
    for jname, j in lt.joints.items():
        jkp = tkp + ("joints", jname)
        if j.parent != "girdle" and j.parent not in lt.segments:
            raise src.error("B004", jkp + ("parent",), f"unknown parent '{j.parent}' (a segment of this leg type, or 'girdle')",
                            suggest(j.parent, list(lt.segments) + ["girdle"]))
        if j.child not in lt.segments:
            raise src.error("B004", jkp + ("child",), f"unknown segment '{j.child}'", suggest(j.child, lt.segments))
        if j.child in children:
            raise src.error("B005", jkp + ("child",), f"segment '{j.child}' is the child of two joints")
        children[j.child] = jname
        n = math.sqrt(sum(a * a for a in j.axis))
        if n == 0:
            raise src.error("B003", jkp + ("axis",), "the axis must not be zero")
    order = []
    frontier = ["girdle"]
    while frontier:
        p = frontier.pop(0)
        for jname, j in lt.joints.items():
            if j.parent == p:
                order.append(jname)
                frontier.append(j.child)
    if len(order) != len(lt.joints):
        bad = next(j for j in lt.joints if j not in order)
        raise src.error("B005", tkp + ("joints", bad), f"joint '{bad}' is not connected to the girdle")
    for sname in lt.segments:
        if sname not in children:
            raise src.error("B005", tkp + ("segments", sname), f"segment '{sname}' is not the child of any joint")
    joints = []
    for jname in order:
        j = lt.joints[jname]
        if j.parent == "girdle":
            parent = "trunk"
            off = (g.x, side * leg.offset, g.z)
            pitch = g.pitch
        else:
            parent = f"{lname}.{j.parent}"
            off = (0.0, 0.0, -lt.segments[j.parent].length)
            pitch = 0.0
        soft = None
        if j.soft is not None:
            s = j.soft
            soft = (s.lower, s.upper, s.stiffness, s.width, s.max_torque)
        ax = tuple(a / math.sqrt(sum(b * b for b in j.axis)) for a in j.axis)
        if j.mirror and side < 0:
            ax = (-ax[0], ax[1], -ax[2])
        joints.append(JointSpec(f"{lname}.{jname}", jname, parent, f"{lname}.{j.child}", off,
                                ax, j.positive,
                                j.range[0], j.range[1], j.stiffness, j.rest, j.damping, soft, pitch))
    segs = tuple(SegmentSpec(f"{lname}.{n}", s.length, s.mass, s.radius, _rod_inertia(s), s.collide, s.paw_width)
                 for n, s in lt.segments.items())
    # reference posture
    for jn in lt.reference_posture:
        if jn not in lt.joints:
            raise src.error("B004", tkp + ("reference_posture", jn), f"unknown joint '{jn}'", suggest(jn, lt.joints), key=True)
    muscles = []
    for mname, m in lt.muscles.items():
        mkp = tkp + ("muscles", mname)
        spans = []
        for jn, arm in m.arms.items():
            if jn not in lt.joints:
                raise src.error("B004", mkp + ("arms", jn), f"unknown joint '{jn}'", suggest(jn, lt.joints), key=True)
            if jn not in lt.reference_posture:
                raise src.error("B005", tkp + ("reference_posture",), f"muscle '{mname}' spans joint '{jn}', which has no reference angle")
            th = lt.reference_posture[jn]
            if isinstance(arm, Geometry):
                a, b, g0, sg = arm.origin, arm.insertion, arm.angle_ref, float(arm.sign)
                ell = math.sqrt(a * a + b * b - 2 * a * b * math.cos(g0))
                if ell <= 0:
                    raise src.error("B003", mkp + ("arms", jn), "degenerate geometry (zero path length)")
                spans.append(SpanSpec(f"{lname}.{jn}", 1, sg * a * b * math.sin(g0) / ell, th, a, b, g0, sg))
            else:
                if arm == 0:
                    raise src.error("B003", mkp + ("arms", jn), "a moment arm must not be 0")
                spans.append(SpanSpec(f"{lname}.{jn}", 0, arm, th))
        fib = dict(MK.SLOW if m.fibre == "slow" else MK.FAST)
        fib.update(MK.PASSIVE)
        fib.update(m.curves)
        # lengths
        if m.natural_length is not None:
            if m.length_ref is None:
                raise src.error("B005", mkp, "'natural_length' needs 'length_ref' (the fibre length at the reference posture)")
            lmax_path = _max_path_length(m.length_ref, spans, lt, src, mkp)
            l0 = m.natural_length.fraction * lmax_path
        else:
            l0 = m.l0
        lf_ref = m.length_ref if m.length_ref is not None else m.x_ref * l0
        if l0 <= 0 or lf_ref <= 0:
            raise src.error("B003", mkp, "lengths must be positive")
        lt0 = 0.0
        if m.tendon is not None:
            lt0 = m.tendon.length if m.tendon.length is not None else m.tendon.ratio * l0
            fib.update(ct=m.tendon.ct, kt=m.tendon.kt, lrt=m.tendon.lrt)
        l_ref = lf_ref + lt0 * fib.get("lrt", MK.TENDON["lrt"]) if lt0 > 0 else lf_ref
        act = m.activation or lt.activation or bf.activation
        muscles.append(MuscleSpec(f"{lname}.{mname}", lname, mname, m.fmax, l0, l_ref, lf_ref / l0, lt0,
                                  act.rise, act.fall, m.lmax, fib, m.fibre, tuple(spans)))
    feet = []
    for fname, f in lt.feet.items():
        if f.segment not in lt.segments:
            raise src.error("B004", tkp + ("feet", fname, "segment"), f"unknown segment '{f.segment}'", suggest(f.segment, lt.segments))
        feet.append(FootSpec(f"{lname}.{fname}", lname, fname, f"{lname}.{f.segment}", tuple(f.aliases)))
    return LegSpec(lname, leg.type, lt.girdle, leg.side, tuple(joints), segs, tuple(muscles), tuple(feet),
                   dict(lt.reference_posture))


def span_length(sp: SpanSpec, theta: float) -> float:
    """Change of MTU length from this span relative to the reference posture (m)."""
    if sp.kind == 0:
        return -sp.r * (theta - sp.theta_ref)
    g = sp.gamma_ref - sp.sign * (theta - sp.theta_ref)
    ell = math.sqrt(sp.a ** 2 + sp.b ** 2 - 2 * sp.a * sp.b * math.cos(g))
    ell0 = math.sqrt(sp.a ** 2 + sp.b ** 2 - 2 * sp.a * sp.b * math.cos(sp.gamma_ref))
    return ell - ell0


def _max_path_length(l_ref, spans, lt: LegType, src, mkp) -> float:
    """The longest fibre length (rigid tendon) over the corners and a grid of the spanned
    joints' soft-limit ranges (hard range where a joint has no soft limit)."""
    grids = []
    for sp in spans:
        j = lt.joints[sp.joint.split(".", 1)[1]]
        lo, hi = (j.soft.lower, j.soft.upper) if j.soft is not None else j.range
        grids.append([lo + (hi - lo) * i / 20.0 for i in range(21)])
    best = -1.0
    for combo in itertools.product(*grids):
        best = max(best, l_ref + sum(span_length(sp, th) for sp, th in zip(spans, combo)))
    if best <= 0:
        raise src.error("B005", mkp, "the muscle path length is not positive over the joint ranges")
    return best
