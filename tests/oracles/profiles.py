"""The normalized rise profiles of cam design, derived in SymPy from their textbook definitions.

Each profile is defined the way R. L. Norton, *Cam Design and Manufacturing Handbook* (2nd ed.,
Industrial Press, 2009, ch. 3) defines it, and everything else is derived here: a rise of
height 1 over ``x in [0, 1]`` (``x = t / duration``), at rest at both ends.

* cycloidal: ``s = x - sin(2 pi x)/(2 pi)``;  harmonic: ``s = (1 - cos(pi x))/2``;
* the 3-4-5 and 4-5-6-7 polynomials: the lowest-degree polynomials with ``s(0) = 0``,
  ``s(1) = 1`` and the first two (3-4-5) or three (4-5-6-7) derivatives zero at both ends,
  their coefficients solved for here;
* modified trapezoid, modified sine, trapezoid (constant acceleration): the acceleration's
  shape over the whole rise (Norton's segment boundaries: eighths; the sine half-periods), the
  peak ``Ca`` solved for from ``s(1) = 1`` after integrating twice from rest.

The segment forms are written over the full rise, five (modified trapezoid), three (modified
sine) or three (trapezoid) segments, not by the symmetry the core uses. Shares no code with
rrplane.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import NDArray

x = sp.Symbol("x", real=True)
Array = NDArray[np.float64]

NAMES: tuple[str, ...] = ("cycloidal", "harmonic", "poly345", "poly4567", "modified_trapezoid",
                          "modified_sine", "trapezoidal")

#: Norton's published peak velocity and acceleration coefficients, to the digits printed
#: (Cam Design and Manufacturing Handbook, table 3-2 and section 3.x; the trapezoid's from its
#: constant acceleration with a third of the rise accelerating).
PUBLISHED: dict[str, tuple[str, str]] = {
    "cycloidal": ("2.0000", "6.2832"),
    "harmonic": ("1.5708", "4.9348"),
    "poly345": ("1.8750", "5.7735"),
    "poly4567": ("2.1875", "7.5132"),
    "modified_trapezoid": ("2.0000", "4.8881"),
    "modified_sine": ("1.7596", "5.5280"),
    "trapezoidal": ("1.5", "4.5"),
}


@dataclass(frozen=True)
class Profile:
    """One profile: ``s``, ``s'``, ``s''`` as SymPy pieces ``[(expr, (x0, x1)), ...]``, and
    the exact peak coefficients ``Cv = max |s'|``, ``Ca = max |s''|`` with where they occur."""

    name: str
    pieces: tuple[tuple[sp.Expr, tuple[sp.Expr, sp.Expr]], ...]
    cv: sp.Expr
    ca: sp.Expr
    x_cv: sp.Expr
    x_ca: sp.Expr
    #: Interior joints (where the pieces meet) and whether s'' is continuous across them.
    joints: tuple[sp.Expr, ...]
    accel_continuous: bool

    def derivative(self, k: int) -> list[tuple[sp.Expr, tuple[sp.Expr, sp.Expr]]]:
        """The pieces of ``d^k s / dx^k``."""
        return [(sp.diff(e, x, k), iv) for e, iv in self.pieces]

    def numeric(self, k: int) -> Callable[[Array], Array]:
        """``d^k s/dx^k`` as a numpy function of ``x`` in [0, 1] (each piece on its interval)."""
        fs = [(sp.lambdify(x, e, "numpy"), float(a), float(b)) for e, (a, b) in self.derivative(k)]

        def f(xs: Array) -> Array:
            out = np.full(xs.shape, np.nan)
            for fn, a, b in fs:
                m = (xs >= a) & (xs <= b)
                out[m] = np.broadcast_to(fn(xs[m]), xs[m].shape)
            return out
        return f


def _from_acceleration(name: str, segments: list[tuple[sp.Expr, sp.Expr, sp.Expr]],
                       ca: sp.Symbol, continuous: bool) -> Profile:
    """Integrate an acceleration ``[(shape in x, x0, x1), ...]`` (times ``ca``) twice from
    rest at 0, then solve ``s(1) = 1`` for ``ca``."""
    pieces = []
    v0, s0 = sp.Integer(0), sp.Integer(0)
    for a, x0, x1 in segments:
        v = v0 + sp.integrate(ca * a, (x, x0, x))
        s = s0 + sp.integrate(v, (x, x0, x))
        pieces.append((s, (x0, x1)))
        v0, s0 = v.subs(x, x1), s.subs(x, x1)
    ca_value = sp.solve(sp.Eq(s0, 1), ca)[0]
    pieces = [(sp.simplify(e.subs(ca, ca_value)), iv) for e, iv in pieces]
    joints = tuple(iv[1] for _, iv in pieces[:-1])
    half = next(e for e, (a, b) in pieces if a <= sp.Rational(1, 2) <= b)
    cv = sp.simplify(sp.diff(half, x).subs(x, sp.Rational(1, 2)))
    # The acceleration's peak: the constant segment (or the sine's crest) at its first joint.
    x_ca = segments[0][2]
    return Profile(name, tuple(pieces), cv, sp.nsimplify(ca_value), sp.Rational(1, 2), x_ca,
                   joints, continuous)


def _polynomial(name: str, degree: int, zero_derivatives: int) -> Profile:
    """The polynomial of ``degree`` with s(0) = 0, s(1) = 1 and derivatives 1..zero_derivatives
    zero at both ends."""
    c = sp.symbols(f"c0:{degree + 1}")
    s = sum(ci * x**i for i, ci in enumerate(c))
    eqs = [s.subs(x, 0), s.subs(x, 1) - 1]
    for k in range(1, zero_derivatives + 1):
        eqs += [sp.diff(s, x, k).subs(x, 0), sp.diff(s, x, k).subs(x, 1)]
    s = sp.expand(s.subs(sp.solve(eqs, c)))
    a = sp.diff(s, x, 2)
    # The acceleration's extremes in (0, 1/2): roots of the jerk there (exact, real algebraic).
    roots = [r for r in sp.solve(sp.diff(s, x, 3), x)
             if r.is_real and 0 < r < sp.Rational(1, 2)]
    x_ca = max(roots, key=lambda r: abs(a.subs(x, r).evalf(50)))
    return Profile(name, ((s, (sp.Integer(0), sp.Integer(1))),),
                   sp.diff(s, x).subs(x, sp.Rational(1, 2)), sp.simplify(abs(a.subs(x, x_ca))),
                   sp.Rational(1, 2), x_ca, (), True)


THIRD = sp.Rational(1, 3)


@cache
def profile(name: str, accel_fraction: sp.Rational = THIRD) -> Profile:
    """The profile ``name`` (the trapezoid with its accelerating fraction, exact)."""
    zero, one, half, pi = sp.Integer(0), sp.Integer(1), sp.Rational(1, 2), sp.pi
    full = (zero, one)
    if name == "cycloidal":
        s = x - sp.sin(2 * pi * x) / (2 * pi)
        return Profile(name, ((s, full),), sp.Integer(2), 2 * pi, half, sp.Rational(1, 4), (),
                       True)
    if name == "harmonic":
        s = (1 - sp.cos(pi * x)) / 2
        return Profile(name, ((s, full),), pi / 2, pi**2 / 2, half, zero, (), True)
    if name == "poly345":
        return _polynomial(name, 5, 2)
    if name == "poly4567":
        return _polynomial(name, 7, 3)
    ca = sp.Symbol("Ca", positive=True)
    e = sp.Rational(1, 8)
    if name == "modified_trapezoid":
        # Sine ramp over the first eighth, constant to 3/8, a cosine through zero to 5/8,
        # constant -Ca to 7/8, a sine ramp back to zero at 1 (Norton fig. 3-x).
        k = 4 * pi
        segs = [(sp.sin(k * x), zero, e), (one, e, 3 * e),
                (sp.cos(k * (x - 3 * e)), 3 * e, 5 * e), (-one, 5 * e, 7 * e),
                (-sp.cos(k * (x - 7 * e)), 7 * e, one)]
        return _from_acceleration(name, segs, ca, True)
    if name == "modified_sine":
        # A quarter sine of period 1/2 to 1/8, a half cosine of period 3/2 to 7/8, a quarter
        # sine of period 1/2 back to zero.
        segs = [(sp.sin(4 * pi * x), zero, e), (sp.cos(4 * pi / 3 * (x - e)), e, 7 * e),
                (-sp.cos(4 * pi * (x - 7 * e)), 7 * e, one)]
        return _from_acceleration(name, segs, ca, True)
    if name == "trapezoidal":
        f = sp.Rational(accel_fraction)
        segs = [(one, zero, f), (zero, f, 1 - f), (-one, 1 - f, one)]
        p = _from_acceleration(name, segs, ca, False)
        return Profile(name, p.pieces, p.cv, p.ca, half, zero, p.joints, False)
    raise KeyError(name)
