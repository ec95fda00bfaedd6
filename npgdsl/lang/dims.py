"""Dimensions during checking: SI exponents with signal variables (``dim(s)``), and the
dimensions of the signals a circuit reads."""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from .. import model as M
from ..units import DIMENSIONLESS, FORCE, FREQUENCY, describe_dim, format_dim

SIGNAL_QUANTITIES: dict[str, M.Dim] = {
    "length": DIMENSIONLESS,  # normalised by the muscle's natural length
    "velocity": FREQUENCY,  # natural lengths per second
    "force": FORCE,
    "contact": DIMENSIONLESS,  # 0 or 1
    "grf": FORCE,  # the foot's vertical ground reaction force
    "trunk": DIMENSIONLESS,  # a body-level signal of the trunk (lang/trunksig.py); dim per subject
}
FOOT_QUANTITIES = ("contact", "grf")


@lru_cache(maxsize=None)
def _dim(m: int, kg: int, s: int) -> M.Dim:
    return M.Dim(m=m, kg=kg, s=s)  # immutable: one object per dimension


@dataclass(frozen=True)
class XD:
    m: int = 0
    kg: int = 0
    s: int = 0
    vars: tuple[tuple[str, int], ...] = ()

    @staticmethod
    def of(d: M.Dim) -> "XD":
        return XD(d.m, d.kg, d.s)

    def _v(self) -> dict[str, int]:
        return dict(self.vars)

    def __mul__(self, o: "XD") -> "XD":
        v = self._v()
        for k, p in o.vars:
            v[k] = v.get(k, 0) + p
        return XD(self.m + o.m, self.kg + o.kg, self.s + o.s, tuple(sorted((k, p) for k, p in v.items() if p)))

    def __truediv__(self, o: "XD") -> "XD":
        return self * o ** -1

    def __pow__(self, n: int) -> "XD":
        return XD(self.m * n, self.kg * n, self.s * n, tuple((k, p * n) for k, p in self.vars))

    def base(self) -> M.Dim:
        return _dim(self.m, self.kg, self.s)

    def subst(self, env: dict[str, M.Dim]) -> "XD":
        if not self.vars:
            return self
        out = XD(self.m, self.kg, self.s)
        for k, p in self.vars:
            if k in env:
                out = out * XD.of(env[k]) ** p
            else:
                out = out * XD(vars=((k, p),))
        return out

    def __str__(self) -> str:
        txt = format_dim(self.base()) if (self.m or self.kg or self.s) else ""
        for k, p in self.vars:
            piece = f"dim({k})" + (f"^{p}" if p not in (1, -1) else "")
            if p < 0:
                txt = (txt or "1") + "/" + piece
            else:
                txt = (txt + "*" if txt else "") + piece
        return txt or "1"

    def describe(self) -> str:
        if not self.vars:
            return describe_dim(self.base())
        return f"a quantity in {self}"


ONE = XD()
ZERO_DIM = "any"  # a bare 0 fits every dimension
BOOL = "bool"
