"""The closed forms of docs/theory.md, written once: the inertial-frame generalized forces
(§6.3), the platform-frame relative equations and inertial forces T, C, E, O, G (§7.2), the
relative kinetic energy, the angular momentum about O and the Jacobi integral H (§9.3).

Each formula is plain arithmetic on its arguments, with ``sin`` and ``cos`` passed in (numpy's
by default): the same function serves numpy arrays, ``mpmath`` numbers (``sin=mpmath.sin``) and
SymPy symbols (``sin=sympy.sin``). Coefficients ``k`` are ``(A11, A12, A22, K1, K2)``
(:func:`oracles.bars.coefficients`), joint states ``st`` are ``(phi1, phi2, phi1', phi2',
phi1'', phi2'')`` with absolute angles from the platform's x axis, rates relative to it.

Shares no code with rrplane's core: :meth:`Plat.platform` builds an ``rrplane.Platform`` only
to hand the same parameters to the code under test, and :meth:`Plat.of` reads a platform's
parameters back.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from oracles.bars import Bars
from oracles.motion import Rate, law_states
from rrplane import Platform

Array = NDArray[np.float64]
Fn = Callable[[Any], Any]
Pair = tuple[Any, Any]


@dataclass(frozen=True)
class Plat:
    """A platform's raw parameters: rate W = w s(t) + wd t (s = 1, or the cycloidal spin-up
    over ``spin`` seconds, :class:`oracles.motion.Rate`), hinge radius R, uniform field
    (gx, gy) in the platform frame."""

    w: float = 0.0
    r: float = 0.0
    gx: float = 0.0
    gy: float = 0.0
    wd: float = 0.0
    spin: float = 0.0

    def platform(self) -> Platform:
        """The same platform as an rrplane.Platform."""
        return Platform(omega=self.w, radius=self.r, gravity=(self.gx, self.gy),
                        omega_dot=self.wd, spin_duration=self.spin)

    def rate(self, t: float) -> tuple[float, float]:
        """W(t) and W'(t) at one time."""
        rate, at = Rate(self.w, self.spin, self.wd), np.array([t])
        return float(rate.w(at)[0]), float(rate.wd(at)[0])

    @classmethod
    def of(cls, p: Platform) -> Plat:
        """The raw parameters of a (scalar) rrplane.Platform."""
        return cls(float(p.omega), float(p.radius), float(p.gravity[0]), float(p.gravity[1]),
                   float(p.omega_dot))


def torques(q: Pair) -> Pair:
    """Eq. (5), virtual work: the motor torques (M1, M2) of the generalized forces
    Q1 = M1 - M2, Q2 = M2."""
    return q[0] + q[1], q[1]


def inertial_forces(k: tuple, w: Any, wd: Any, r: Any, gx: Any, gy: Any, st: tuple, *,
                    sin: Fn = np.sin, cos: Fn = np.cos) -> Pair:
    """docs/theory.md §6.3: the generalized forces (Q1, Q2) that make the joints follow
    ``st`` on a platform turning at W = ``w`` (W' = ``wd``), O at ``r`` from the axis, in the
    platform-frame field (gx, gy)."""
    a11, a12, a22, k1, k2 = k
    p1, p2, d1, d2, dd1, dd2 = st
    s, c = sin(p2 - p1), cos(p2 - p1)
    q1 = (a11 * dd1 + a12 * c * dd2 - a12 * s * (d2 + w) ** 2
          + k1 * r * w**2 * sin(p1) + k1 * r * wd * cos(p1)
          + wd * (a11 + a12 * c) - k1 * (-gx * sin(p1) + gy * cos(p1)))
    q2 = (a12 * c * dd1 + a22 * dd2 + a12 * s * (d1 + w) ** 2
          + k2 * r * w**2 * sin(p2) + k2 * r * wd * cos(p2)
          + wd * (a12 * c + a22) - k2 * (-gx * sin(p2) + gy * cos(p2)))
    return q1, q2


def relative_lhs(k: tuple, st: tuple, *, sin: Fn = np.sin, cos: Fn = np.cos) -> Pair:
    """docs/theory.md §7.2: the left-hand sides of the relative Lagrange equations (those of a
    fixed platform)."""
    a11, a12, a22, _, _ = k
    p1, p2, d1, d2, dd1, dd2 = st
    s, c = sin(p2 - p1), cos(p2 - p1)
    return (a11 * dd1 + a12 * c * dd2 - a12 * s * d2**2,
            a12 * c * dd1 + a22 * dd2 + a12 * s * d1**2)


def platform_forces(k: tuple, w: Any, wd: Any, r: Any, gx: Any, gy: Any, st: tuple, *,
                    sin: Fn = np.sin, cos: Fn = np.cos) -> dict[str, Pair]:
    """docs/theory.md §7.2: the generalized inertial forces on the right-hand side of the
    relative equations, by name: transport, coriolis, euler, origin, gravity (the uniform
    field)."""
    a11, a12, a22, k1, k2 = k
    p1, p2, d1, d2 = st[:4]
    s, c = sin(p2 - p1), cos(p2 - p1)
    return {
        "transport": (a12 * w**2 * s, -a12 * w**2 * s),
        "coriolis": (2 * a12 * w * d2 * s, -2 * a12 * w * d1 * s),
        "euler": (-wd * (a11 + a12 * c), -wd * (a12 * c + a22)),
        "origin": (-k1 * r * (w**2 * sin(p1) + wd * cos(p1)),
                   -k2 * r * (w**2 * sin(p2) + wd * cos(p2))),
        "gravity": (k1 * (-gx * sin(p1) + gy * cos(p1)), k2 * (-gx * sin(p2) + gy * cos(p2))),
    }


def kinetic(k: tuple, phi1: Any, phi2: Any, dphi1: Any, dphi2: Any, *, cos: Fn = np.cos) -> Any:
    """The relative kinetic energy T_rel."""
    a11, a12, a22, _, _ = k
    c = cos(phi2 - phi1)
    return (a11 * dphi1**2 + 2 * a12 * c * dphi1 * dphi2 + a22 * dphi2**2) / 2


def momentum(k: tuple, phi1: Any, phi2: Any, dphi1: Any, dphi2: Any, *,
             cos: Fn = np.cos) -> Any:
    """The angular momentum about O on a fixed platform."""
    a11, a12, a22, _, _ = k
    c = cos(phi2 - phi1)
    return (a11 + a12 * c) * dphi1 + (a12 * c + a22) * dphi2


def jacobi_parts(k: tuple, w: Any, r: Any, gx: Any, gy: Any, phi1: Any, phi2: Any, dphi1: Any,
                 dphi2: Any, *, sin: Fn = np.sin, cos: Fn = np.cos) -> list[Any]:
    """docs/theory.md §9.3, constant W: the five terms of the Jacobi integral H, whose sum is
    H: T_rel, -W^2 J_O / 2, -W^2 R (K1 cos phi1 + K2 cos phi2) and the field's potentials of
    the two bars."""
    a11, a12, a22, k1, k2 = k
    c = cos(phi2 - phi1)
    c1, s1, c2, s2 = cos(phi1), sin(phi1), cos(phi2), sin(phi2)
    j_o = a11 + a22 + 2 * a12 * c
    return [kinetic(k, phi1, phi2, dphi1, dphi2, cos=cos), -(w**2) * j_o / 2,
            -(w**2) * r * (k1 * c1 + k2 * c2), -k1 * (gx * c1 + gy * s1),
            -k2 * (gx * c2 + gy * s2)]


def jacobi(k: tuple, w: Any, r: Any, gx: Any, gy: Any, phi1: Any, phi2: Any, dphi1: Any,
           dphi2: Any, *, sin: Fn = np.sin, cos: Fn = np.cos) -> Any:
    """The Jacobi integral H of docs/theory.md §9.3, constant W."""
    parts = jacobi_parts(k, w, r, gx, gy, phi1, phi2, dphi1, dphi2, sin=sin, cos=cos)
    return parts[0] + parts[1] + parts[2] + parts[3] + parts[4]


# --------------------------------------------------------------------------------------------
# Numeric conveniences (numpy)
# --------------------------------------------------------------------------------------------


def inertial_torques(b: Bars, p: Plat, law: tuple[float, float, float], t: Array
                     ) -> tuple[Array, Array]:
    """Motor torques M1, M2 of the law (1)-(2) by the inertial-frame closed form (§6.3), the
    rate W = p.w + p.wd t."""
    st = law_states(*law, t)
    return torques(inertial_forces(b.coefficients(), p.w + p.wd * t, p.wd, p.r, p.gx, p.gy, st))


def mass_matrix(k: tuple, phi1: float, phi2: float) -> Array:
    """The relative mass matrix ``[[A11, A12 c], [A12 c, A22]]``, c = cos(phi2 - phi1)."""
    a11, a12, a22, _, _ = k
    c = math.cos(phi2 - phi1)
    return np.array([[a11, a12 * c], [a12 * c, a22]])


def lagrange(k: tuple, p: Plat, t: float, phi: Array, dphi: Array) -> tuple[Array, Array]:
    """Mass matrix and bias forces of ``Q = M(phi) phi'' + h`` (generalized forces of the
    relative angles), from Lagrange's equations in the inertial frame.

    Absolute bar angles ``theta_i = phi_i + Theta``, ``Theta' = W``; O at ``R e(Theta)``. With
    the coefficients A, K of the bars (oracles.bars) the kinetic energy is
    ``T = (total mass) R^2 W^2 / 2 + R W (K1 theta1' cos phi1 + K2 theta2' cos phi2)
    + A11 theta1'^2 / 2 + A12 cos(phi2 - phi1) theta1' theta2' + A22 theta2'^2 / 2`` and the
    field's potential ``V = -K1 (gx cos phi1 + gy sin phi1) - K2 (gx cos phi2 + gy sin phi2)``
    (plus a function of t). ``d/dt dT/dphi_i' - dT/dphi_i + dV/dphi_i`` works out to
    ``h1 = W'(A11 + A12 c) - A12 s (phi2' + W)^2 + K1 R (W^2 s1 + W' c1)
    - K1 (gy c1 - gx s1)``, ``h2 = W'(A12 c + A22) + A12 s (phi1' + W)^2
    + K2 R (W^2 s2 + W' c2) - K2 (gy c2 - gx s2)``, ``s, c`` of ``phi2 - phi1``.

    That is the inertial closed form (§6.3) at zero accelerations, at the rate W(t), W'(t) of
    ``p``.
    """
    w, wd = p.rate(t)
    st = (phi[0], phi[1], dphi[0], dphi[1], 0.0, 0.0)
    h = inertial_forces(k, w, wd, p.r, p.gx, p.gy, st, sin=math.sin, cos=math.cos)
    return mass_matrix(k, phi[0], phi[1]), np.array(h)


def platform_rhs(t: float, y: Array, b: Bars, p: Plat, m1: float, m2: float) -> Array:
    """The platform-frame equations (20), (33) generalized, solved for the accelerations:
    ``M(phi) phi'' = Q + T + C + E + O + G - (velocity terms of the left side)``, for the
    state ``y = (phi1, phi2, phi1', phi2')`` under the motor torques m1, m2."""
    p1, p2, d1, d2 = y
    k = b.coefficients()
    st = (p1, p2, d1, d2, 0.0, 0.0)
    lhs = relative_lhs(k, st, sin=math.sin, cos=math.cos)  # the velocity terms alone
    forces = platform_forces(k, p.w + p.wd * t, p.wd, p.r, p.gx, p.gy, st, sin=math.sin,
                             cos=math.cos)
    q = (m1 - m2, m2)
    rhs = [q[i] - lhs[i] + sum(f[i] for f in forces.values()) for i in (0, 1)]
    acc = np.linalg.solve(mass_matrix(k, p1, p2), rhs)
    return np.array([d1, d2, acc[0], acc[1]])
