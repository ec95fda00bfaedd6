"""DART's own C++ functions, called from compiled code: the coupling loop without Python.

Each physics step of the Python loop (sim.simulate) makes four to five dartpy calls
(getPositions, getVelocities, setForces, step, and on sampled steps getLastCollisionResult
with a walk over its contacts) and one Numba call; their argument conversion, the fresh
numpy arrays and the interpreter cost about half of everything that is not DART. The
functions those calls end in are exported by dartpy's extension module (a C++ member
function is a plain function whose first argument is the object), so compiled code can
call them itself:

    DegreeOfFreedom::getPosition() const, getVelocity() const, setForce(double)
    BodyNode::getConstraintImpulse() const   (the spatial impulse of the constraints on the
                                              body, in its frame: a foot's ground contact)
    World::step(bool)

The state is read and the torques set by the very functions the dartpy calls run, so the
motion is bit-for-bit the Python loop's; the foot forces, which the Python loop takes from
DART's contact list, come from the foot bodies' constraint impulses and agree with it to
round-off (tests/test_body_native.py). ``native_steps`` (generated into every kernel module,
the open loop's too: ``sim.open_loop_kernel``) then runs many physics steps per call, and the loop
returns to Python only to re-arm a hard limit, on a divergence, and every 0.05 s of
simulated time (Ctrl-C, the progress bar).

What this relies on, and how each point is checked before it is used (otherwise
:func:`bind_native` returns None with the reason, and the Python loop runs):

* dartpy exactly 6.20.0 (the pinned version) on x86-64 Linux: the symbol names below are
  its mangled names, and the System V calling convention is what the intrinsics emit.
* pybind11's instance layout: the C++ object's address is the first word after the Python
  object header. Checked on the World, the Skeleton and each foot's BodyNode: the word there
  must point into mapped memory whose first word (the C++ object's vtable pointer) lies
  inside the class's vtable, whose address and size come from the module's symbol table.
* each degree of freedom's and foot's object: ``getIndexInSkeleton`` called on it must give
  its index, and the dofs' positions and velocities must equal ``getPositions`` and
  ``getVelocities``.

The calls go through int64 addresses (``NP``, built per world), so the compiled functions
hold no process-specific constant and stay in Numba's on-disk cache.
"""
from __future__ import annotations

import ctypes
import platform
import sys

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

DARTPY_VERSION = "6.20.0"

# mangled names in dartpy 6.20.0's extension module
SYMBOLS = {
    "step": "_ZN4dart10simulation5World4stepEb",
    "getp": "_ZNK4dart8dynamics15DegreeOfFreedom11getPositionEv",
    "getv": "_ZNK4dart8dynamics15DegreeOfFreedom11getVelocityEv",
    "setf": "_ZN4dart8dynamics15DegreeOfFreedom8setForceEd",
    "getimp": "_ZNK4dart8dynamics8BodyNode20getConstraintImpulseEv",
    "dofidx": "_ZNK4dart8dynamics15DegreeOfFreedom18getIndexInSkeletonEv",
    "bodyidx": "_ZNK4dart8dynamics8BodyNode18getIndexInSkeletonEv",
    "ndofs": "_ZNK4dart8dynamics8Skeleton10getNumDofsEv",
}
# vtables (symbol, size in bytes, from the module's dynamic symbol table)
VTABLES = {
    "World": ("_ZTVN4dart10simulation5WorldE", 0x50),
    "Skeleton": ("_ZTVN4dart8dynamics8SkeletonE", 0x728),
    "BodyNode": ("_ZTVN4dart8dynamics8BodyNodeE", 0x880),
}

# NP (int64): function addresses, object addresses, then one address per dof and per foot
NP_STEP, NP_GETP, NP_GETV, NP_SETF, NP_GETIMP, NP_CLOCK = 0, 1, 2, 3, 4, 5
NP_WORLD, NP_SKEL, NP_ND, NP_NF = 6, 7, 8, 9
NP_TS = 10  # two words: a struct timespec for clock_gettime
NP_RESET = 12  # World::step's resetCommand: 1, or 0 while a force event holds external forces
NP_DOF0 = 13  # then nd dof addresses, then nf foot BodyNode addresses
CLOCK_MONOTONIC = 1  # what time.perf_counter reads on Linux

# NF (float64): the step's q and dq (nd each), the feet's constraint impulses (6 per foot:
# torque then force, in the foot's frame), then the seconds spent in World::step (timed runs)
NF_Q, NF_DQ = 0, 1  # times nd


def nf_size(nd: int, nf: int) -> int:
    return 2 * nd + 6 * nf + 1


_I8P = ir.IntType(8).as_pointer()


def _fn(builder, addr, ret, params):
    return builder.inttoptr(addr, ir.FunctionType(ret, params).as_pointer())


@intrinsic
def call_d_p(typingctx, fn, obj):
    """double fn(obj): a const getter."""
    def codegen(context, builder, sig, args):
        return builder.call(_fn(builder, args[0], ir.DoubleType(), [_I8P]), [builder.inttoptr(args[1], _I8P)])
    return types.float64(types.int64, types.int64), codegen


@intrinsic
def call_i_p(typingctx, fn, obj):
    """size_t fn(obj)."""
    def codegen(context, builder, sig, args):
        return builder.call(_fn(builder, args[0], ir.IntType(64), [_I8P]), [builder.inttoptr(args[1], _I8P)])
    return types.int64(types.int64, types.int64), codegen


@intrinsic
def call_p_p(typingctx, fn, obj):
    """const T& fn(obj): the address of the result."""
    def codegen(context, builder, sig, args):
        r = builder.call(_fn(builder, args[0], _I8P, [_I8P]), [builder.inttoptr(args[1], _I8P)])
        return builder.ptrtoint(r, ir.IntType(64))
    return types.int64(types.int64, types.int64), codegen


@intrinsic
def call_v_pd(typingctx, fn, obj, x):
    """void fn(obj, double)."""
    def codegen(context, builder, sig, args):
        builder.call(_fn(builder, args[0], ir.VoidType(), [_I8P, ir.DoubleType()]),
                     [builder.inttoptr(args[1], _I8P), args[2]])
        return context.get_dummy_value()
    return types.none(types.int64, types.int64, types.float64), codegen


@intrinsic
def call_v_pb(typingctx, fn, obj, flag):
    """void fn(obj, bool); the bool is passed zero-extended to 32 bits (System V)."""
    def codegen(context, builder, sig, args):
        b = builder.zext(builder.icmp_signed("!=", args[2], ir.Constant(ir.IntType(64), 0)), ir.IntType(32))
        builder.call(_fn(builder, args[0], ir.VoidType(), [_I8P, ir.IntType(32)]), [builder.inttoptr(args[1], _I8P), b])
        return context.get_dummy_value()
    return types.none(types.int64, types.int64, types.int64), codegen


@intrinsic
def call_i_ip(typingctx, fn, a, p):
    """int fn(int, void*): clock_gettime."""
    def codegen(context, builder, sig, args):
        r = builder.call(_fn(builder, args[0], ir.IntType(32), [ir.IntType(32), _I8P]),
                         [builder.trunc(args[1], ir.IntType(32)), builder.inttoptr(args[2], _I8P)])
        return builder.sext(r, ir.IntType(64))
    return types.int64(types.int64, types.int64, types.int64), codegen


@intrinsic
def load_f64(typingctx, addr):
    def codegen(context, builder, sig, args):
        return builder.load(builder.inttoptr(args[0], ir.DoubleType().as_pointer()))
    return types.float64(types.int64), codegen


@intrinsic
def load_i64(typingctx, addr):
    def codegen(context, builder, sig, args):
        return builder.load(builder.inttoptr(args[0], ir.IntType(64).as_pointer()))
    return types.int64(types.int64), codegen


# ----------------------------------------------------------------------------------------
# Binding a world: addresses, each checked before it is used.
# ----------------------------------------------------------------------------------------


class NativeWorld:
    """The addresses a compiled loop needs for one world (``NP``) and its scratch ``NF``.
    Holds the world and skeleton, so the objects outlive the addresses."""

    def __init__(self, world, skel, feet, NP: np.ndarray):
        self.world, self.skel, self.feet, self.NP = world, skel, tuple(feet), NP
        self.nd, self.nf = int(NP[NP_ND]), int(NP[NP_NF])
        self.NF = np.zeros(nf_size(self.nd, self.nf))

    def view(self, part: int) -> np.ndarray:
        """q (NF_Q) or dq (NF_DQ) of the last step read."""
        return self.NF[part * self.nd:(part + 1) * self.nd]


_lib_cache: dict = {}


def _library():
    if "lib" not in _lib_cache:
        import dartpy
        _lib_cache["lib"] = ctypes.CDLL(dartpy.__file__)
        _lib_cache["libc"] = ctypes.CDLL(None)
    return _lib_cache["lib"], _lib_cache["libc"]


def _addr(lib, name):
    return ctypes.cast(getattr(lib, name), ctypes.c_void_p).value


def _maps(writable: bool = False) -> list[tuple[int, int]]:
    """This process's readable mappings (``writable``: readable, writable and not executable:
    data, never code), as (start, end)."""
    out = []
    try:
        with open("/proc/self/maps") as f:
            for line in f:
                span, perms = line.split()[:2]
                if perms[0] == "r" and (not writable or (perms[1] == "w" and perms[2] != "x")):
                    lo, hi = span.split("-")
                    out.append((int(lo, 16), int(hi, 16)))
    except OSError:
        pass
    return out


def _readable(addr: int, maps, n: int = 8) -> bool:
    """Whether [addr, addr + n) lies in one readable mapping."""
    return bool(addr) and addr % 8 == 0 and any(lo <= addr and addr + n <= hi for lo, hi in maps)


def _word(addr: int) -> int:
    return ctypes.c_uint64.from_address(addr).value


def cpp_address(obj, vtable: tuple[int, int] | None = None, maps=None) -> int | None:
    """The address of the C++ object a dartpy object wraps, or None when it cannot be
    confirmed (a vtable given as (address, size): the object's first word must point into it)."""
    if type(obj).__basicsize__ < 24:
        return None
    maps = _maps() if maps is None else maps
    p = _word(id(obj) + 16)
    if not _readable(p, maps):
        return None
    if vtable is not None:
        vp = _word(p)
        if not (vtable[0] <= vp < vtable[0] + vtable[1]):
            return None
    return p


def why_not(world, skel, feet=()) -> str | None:
    """None when :func:`bind_native` can bind this world, else the reason it cannot."""
    return _bind(world, skel, feet)[1]


def bind_or_why(world, skel, feet=()) -> tuple[NativeWorld | None, str | None]:
    """(the bound world, None), or (None, the reason it cannot be bound)."""
    return _bind(world, skel, feet)


def bind_native(world, skel, feet=()) -> NativeWorld | None:
    """The compiled loop's addresses for ``world``, its skeleton ``skel`` and the feet's
    BodyNodes, each checked (module docstring), or None when any check fails."""
    return _bind(world, skel, feet)[0]


def _bind(world, skel, feet):
    if sys.platform != "linux" or platform.machine() != "x86_64":
        return None, f"not x86-64 Linux ({sys.platform}, {platform.machine()})"
    try:
        from importlib.metadata import version
        v = version("dartpy")
    except Exception as e:  # pragma: no cover - dartpy is a dependency
        return None, f"dartpy's version unknown ({e})"
    if v != DARTPY_VERSION:
        return None, f"dartpy {v}, not {DARTPY_VERSION}"
    try:
        lib, libc = _library()
        fn = {k: _addr(lib, s) for k, s in SYMBOLS.items()}
        vt = {k: (_addr(lib, s), n) for k, (s, n) in VTABLES.items()}
        clock = _addr(libc, "clock_gettime")
    except (OSError, AttributeError) as e:
        return None, f"a symbol is missing ({e})"
    try:
        if not world.hasSkeleton(skel):
            return None, "the skeleton is not in this world"
    except TypeError:
        return None, "not a dartpy World and Skeleton"
    maps = _maps()
    pw = cpp_address(world, vt["World"], maps)
    ps = cpp_address(skel, vt["Skeleton"], maps)
    if pw is None or ps is None:
        return None, "the World or Skeleton object's layout is not pybind11's simple layout"
    nd, nf = skel.getNumDofs(), len(feet)
    NP = np.zeros(NP_DOF0 + nd + nf, dtype=np.int64)
    NP[NP_STEP], NP[NP_GETP], NP[NP_GETV], NP[NP_SETF] = fn["step"], fn["getp"], fn["getv"], fn["setf"]
    NP[NP_GETIMP], NP[NP_CLOCK] = fn["getimp"], clock
    NP[NP_WORLD], NP[NP_SKEL], NP[NP_ND], NP[NP_NF] = pw, ps, nd, nf
    NP[NP_RESET] = 1
    why = _check_dofs(skel, ps, vt["Skeleton"], maps, NP)
    if why is not None:
        return None, why
    for k, bn in enumerate(feet):
        p = cpp_address(bn, vt["BodyNode"], maps)
        if p is None or cpp_address(bn.getSkeleton(), vt["Skeleton"], maps) != ps:
            return None, f"foot {k}'s BodyNode address cannot be confirmed, or it is not this skeleton's"
        NP[NP_DOF0 + nd + k] = p
    chk = np.zeros(3 * nd + nf + 1)
    _probe(NP, fn["dofidx"], fn["bodyidx"], fn["ndofs"], chk)
    if int(chk[-1]) != nd:
        return None, "Skeleton::getNumDofs through the address disagrees"
    if not np.array_equal(chk[:nd], np.arange(nd)):
        return None, "DegreeOfFreedom::getIndexInSkeleton through the addresses disagrees"
    if not np.array_equal(chk[3 * nd:3 * nd + nf], [bn.getIndexInSkeleton() for bn in feet]):
        return None, "BodyNode::getIndexInSkeleton through the addresses disagrees"
    if not (np.array_equal(chk[nd:2 * nd], skel.getPositions())
            and np.array_equal(chk[2 * nd:3 * nd], skel.getVelocities())):
        return None, "positions or velocities through the addresses disagree"
    return NativeWorld(world, skel, feet, NP), None


def _check_dofs(skel, ps: int, skel_vtable, maps, NP) -> str | None:
    """Each degree of freedom's C++ address into NP, checked before anything is called through
    it. DegreeOfFreedom has no vtable in dartpy 6.20.0 (it is not polymorphic), so instead:
    the Python object is dartpy's DegreeOfFreedom; through dartpy's own binding it belongs to
    this skeleton (whose address and vtable are checked) at its index; its address lies in a
    readable and writable data mapping (never code), 8-byte aligned, one per dof."""
    import dartpy

    dof_type = dartpy.dynamics.DegreeOfFreedom
    writable = _maps(writable=True)
    seen: set[int] = set()
    for k in range(skel.getNumDofs()):
        dof = skel.getDof(k)
        if type(dof) is not dof_type:
            return f"dof {k} is a {type(dof).__name__}, not dartpy's DegreeOfFreedom"
        if cpp_address(dof.getSkeleton(), skel_vtable, maps) != ps or dof.getIndexInSkeleton() != k:
            return f"dof {k} does not belong to this skeleton at index {k}"
        p = cpp_address(dof, None, maps)
        if p is None or p in seen or not _readable(p, writable, 64):
            return f"dof {k}'s object address is not a readable and writable data address"
        seen.add(p)
        NP[NP_DOF0 + k] = p
    return None


@njit(cache=True)
def _probe(NP, fidx, fbidx, fnd, out):
    nd, nf = NP[NP_ND], NP[NP_NF]
    for k in range(nd):
        out[k] = call_i_p(fidx, NP[NP_DOF0 + k])
        out[nd + k] = call_d_p(NP[NP_GETP], NP[NP_DOF0 + k])
        out[2 * nd + k] = call_d_p(NP[NP_GETV], NP[NP_DOF0 + k])
    for k in range(nf):
        out[3 * nd + k] = call_i_p(fbidx, NP[NP_DOF0 + nd + k])
    out[3 * nd + nf] = call_i_p(fnd, NP[NP_SKEL])
