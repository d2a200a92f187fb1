"""The arm written out for the oracles: raw bar parameters and the coefficients A11, A12, A22,
K1, K2 of docs/theory.md §3.1, a payload at B adding its point-mass terms.

Shares no code with rrplane's core: :meth:`Bars.arm` builds an ``rrplane.Arm`` only to hand
the same parameters to the code under test.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rrplane import Arm


def coefficients(l1: Any, l2: Any, m1: Any, m2: Any, c1: Any, c2: Any, j1: Any, j2: Any,
                 mp: Any = 0.0) -> tuple[Any, Any, Any, Any, Any]:
    """(A11, A12, A22, K1, K2) of bars with centres c_i (from O, from A), central inertias J_i
    and a point mass mp at B (docs/theory.md §3.1). Plain arithmetic: floats, numpy arrays or
    SymPy symbols alike."""
    a11 = m1 * c1**2 + j1 + (m2 + mp) * l1**2
    a12 = (m2 * c2 + mp * l2) * l1
    a22 = m2 * c2**2 + j2 + mp * l2**2
    k1 = m1 * c1 + (m2 + mp) * l1
    k2 = m2 * c2 + mp * l2
    return a11, a12, a22, k1, k2


def _coefficient(index: int) -> property:
    """The read-only attribute of one of ``Bars.coefficients()`` (A11 A12 A22 K1 K2)."""
    return property(lambda bars: bars.coefficients()[index])


@dataclass(frozen=True)
class Bars:
    """Lengths, masses, centres (from O and from A) and central inertias of the bars, and a
    point mass at B. ``None`` for a centre or an inertia is the homogeneous bar (``l/2``,
    ``m l^2/12``), passed to rrplane as ``None`` so that its own defaults are exercised."""

    l1: float
    l2: float
    m1: float
    m2: float
    c1: float | None = None
    c2: float | None = None
    j1: float | None = None
    j2: float | None = None
    payload: float = 0.0

    @classmethod
    def homogeneous(cls, l1: float, l2: float, m1: float, m2: float,
                    payload: float = 0.0) -> Bars:
        """Homogeneous bars with every parameter given explicitly."""
        return cls(l1, l2, m1, m2, l1 / 2, l2 / 2, m1 * l1**2 / 12, m2 * l2**2 / 12, payload)

    def full(self) -> tuple[float, float, float, float, float, float, float, float, float]:
        """(l1, l2, m1, m2, c1, c2, j1, j2, payload) with the defaults filled in."""
        c1 = self.l1 / 2 if self.c1 is None else self.c1
        c2 = self.l2 / 2 if self.c2 is None else self.c2
        j1 = self.m1 * self.l1**2 / 12 if self.j1 is None else self.j1
        j2 = self.m2 * self.l2**2 / 12 if self.j2 is None else self.j2
        return self.l1, self.l2, self.m1, self.m2, c1, c2, j1, j2, self.payload

    def arm(self) -> Arm:
        """The same arm as an rrplane.Arm."""
        return Arm(self.l1, self.l2, self.m1, self.m2, c1=self.c1, c2=self.c2, J1=self.j1,
                   J2=self.j2, payload=self.payload)

    def scaled(self, k: float) -> Bars:
        """The same arm with every length times ``k`` (inertias times k^2)."""
        l1, l2, m1, m2, c1, c2, j1, j2, mp = self.full()
        return Bars(k * l1, k * l2, m1, m2, k * c1, k * c2, k * k * j1, k * k * j2, mp)

    def payload_in_bar(self) -> Bars:
        """Bar AB and the payload as one rigid body: mass m2 + mp, centre
        (m2 c2 + mp l2)/(m2 + mp) from A, inertia about that centre by the parallel-axis
        theorem; no payload left."""
        l1, l2, m1, m2, c1, c2, j1, j2, mp = self.full()
        m = m2 + mp
        c = (m2 * c2 + mp * l2) / m
        j = j2 + m2 * (c2 - c) ** 2 + mp * (l2 - c) ** 2
        return Bars(l1, l2, m1, m, c1=c1, c2=c, j1=j1, j2=j)

    def coefficients(self) -> tuple[float, float, float, float, float]:
        """(A11, A12, A22, K1, K2)."""
        return coefficients(*self.full())

    # The paper's symbols, each one of coefficients().
    A11 = _coefficient(0)
    A12 = _coefficient(1)
    A22 = _coefficient(2)
    K1 = _coefficient(3)
    K2 = _coefficient(4)
