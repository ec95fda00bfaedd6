"""The facts of dartpy's extension module that the loop without Python relies on
(npgdsl/body/native.py): the mangled names of the DART functions it calls and the address
range of the vtables it checks objects against. Run it after changing the dartpy pin:

    .venv/bin/python tools/dartpy_abi.py           # prints SYMBOLS and VTABLES for native.py
    .venv/bin/python tools/dartpy_abi.py --check   # exit 1 when native.py's differ from the module's

It reads the module's dynamic symbol table with binutils' `nm` (demangled and mangled side by
side), so it needs nothing but the installed wheel. A function that is gone, or a class whose
vtable is no longer exported, is reported: native.py must then fall back (its version check
keeps any other dartpy on the Python loop until native.py is updated).
"""
from __future__ import annotations

import argparse
import subprocess
import sys

# what native.py calls, by its C++ signature (demangled, as nm -C prints it)
FUNCTIONS = {
    "step": "dart::simulation::World::step(bool)",
    "getp": "dart::dynamics::DegreeOfFreedom::getPosition() const",
    "getv": "dart::dynamics::DegreeOfFreedom::getVelocity() const",
    "setf": "dart::dynamics::DegreeOfFreedom::setForce(double)",
    "getimp": "dart::dynamics::BodyNode::getConstraintImpulse() const",
    "dofidx": "dart::dynamics::DegreeOfFreedom::getIndexInSkeleton() const",
    "bodyidx": "dart::dynamics::BodyNode::getIndexInSkeleton() const",
    "ndofs": "dart::dynamics::Skeleton::getNumDofs() const",
}
CLASSES = {"World": "dart::simulation::World", "Skeleton": "dart::dynamics::Skeleton",
           "BodyNode": "dart::dynamics::BodyNode", "DegreeOfFreedom": "dart::dynamics::DegreeOfFreedom"}


def _nm(path: str, demangle: bool) -> list[str]:
    args = ["nm", "-D", "--defined-only", "-S"] + (["-C"] if demangle else []) + [path]
    return subprocess.run(args, check=True, capture_output=True, text=True).stdout.splitlines()


def read_abi(path: str) -> tuple[dict, dict, list[str]]:
    """(function key -> mangled name, class -> (vtable symbol, size), problems) of the module."""
    mangled, plain = _nm(path, False), _nm(path, True)
    if len(mangled) != len(plain):
        raise SystemExit("nm gave different symbol counts with and without -C")
    by_plain: dict[str, tuple[str, int]] = {}
    for m, p in zip(mangled, plain):
        mf, pf = m.split(maxsplit=3), p.split(maxsplit=3)
        if len(mf) == 4 and len(pf) == 4:
            by_plain.setdefault(pf[3], (mf[3], int(mf[1], 16)))
    funcs, vtables, problems = {}, {}, []
    for k, sig in FUNCTIONS.items():
        if sig in by_plain:
            funcs[k] = by_plain[sig][0]
        else:
            problems.append(f"function {sig} is not exported")
    for k, cls in CLASSES.items():
        hit = by_plain.get(f"vtable for {cls}")
        if hit is not None:
            vtables[k] = hit
        elif k != "DegreeOfFreedom":
            problems.append(f"the vtable of {cls} is not exported")
    return funcs, vtables, problems


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare with npgdsl/body/native.py; exit 1 on a difference")
    a = ap.parse_args()
    import dartpy

    from npgdsl.body import native as NT

    funcs, vtables, problems = read_abi(dartpy.__file__)
    from importlib.metadata import version

    print(f"# dartpy {version('dartpy')}: {dartpy.__file__}")
    print("SYMBOLS = {")
    for k, v in funcs.items():
        print(f'    "{k}": "{v}",')
    print("}")
    print("VTABLES = {")
    for k, (sym, size) in vtables.items():
        if k in NT.VTABLES or k != "DegreeOfFreedom":
            print(f'    "{k}": ("{sym}", {size:#x}),')
    print("}")
    if "DegreeOfFreedom" not in vtables:
        print("# DegreeOfFreedom exports no vtable: native.py checks dofs by type, owner and address (_check_dofs)")
    for p in problems:
        print(f"problem: {p}", file=sys.stderr)
    if a.check:
        differ = [k for k in NT.SYMBOLS if funcs.get(k) != NT.SYMBOLS[k]]
        differ += [k for k in NT.VTABLES if vtables.get(k) != NT.VTABLES[k]]
        if differ or problems:
            print(f"native.py differs from the module for: {', '.join(differ) or '-'}", file=sys.stderr)
            return 1
        print("# native.py matches the installed module", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
