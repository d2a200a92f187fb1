"""The gravity gradient from first principles: an mpmath quadrature (40 digits) of the exact
central field minus the uniform one over each bar, with Earth-centred positions, and the
Hill-frame tidal potential as its leading order.

Each bar is a uniform rod with the bar's mass, centre and inertia (half-length
``a = sqrt(3 J/m)`` about the centre ``c``: the bar itself when it is homogeneous), the payload
a point mass at B. Shares no code with rrplane.
"""

from __future__ import annotations

import math
from typing import Any

import mpmath
import numpy as np
from numpy.typing import NDArray

from oracles.bars import Bars

Array = NDArray[np.float64]

DPS: int = 40
"""mpmath working precision (decimal digits)."""


def elements(bars: Bars) -> list[tuple[int, float, float, float]]:
    """The mass distribution: ``(bar, density or mass, s_lo, s_hi)`` along each bar
    (a uniform rod of half-length sqrt(3 J/m) about the centre; s_lo == s_hi: a point)."""
    _, l2, m1, m2, c1, c2, j1, j2, mp = bars.full()
    out = []
    for bar, (m, c, j) in enumerate(((m1, c1, j1), (m2, c2, j2)), start=1):
        a = math.sqrt(3.0 * j / m)
        out.append((bar, m / (2 * a) if a > 0 else m, c - a, c + a))
    if mp > 0:
        out.append((2, mp, l2, l2))
    return out
def field_excess(big_r: Any, m_u: Any, x: Any, y: Any) -> tuple[Any, Any, Any]:
    """At ``(x, y)`` in the platform's axes (``r = (R + x, y)`` from the body's centre, mpmath
    numbers): the field's acceleration minus the uniform one, ``a(r) - a_uniform`` with
    ``a(r) = -mu r/|r|^3`` and ``a_uniform = (-mu/R^2, 0)``, its two components, and ``|r|``."""
    rx = big_r + x
    dist = mpmath.sqrt(rx * rx + y * y)
    return -m_u * rx / dist**3 + m_u / big_r**2, -m_u * y / dist**3, dist


def mp_gradient(bars: Bars, radius: float, mu: float, phi1: float, phi2: float,
                dps: int = DPS) -> tuple[float, float, float]:
    """Generalized forces (Q1, Q2) (N m) and potential V (J) of the gravity gradient.

    ``Q_k = integral dm (a(r) - a_uniform) . d rho/d phi_k`` with ``a(r) = -mu r/|r|^3``,
    ``r = (R + x, y)`` from the body's centre and ``a_uniform = (-mu/R^2, 0)``;
    ``V = -mu integral dm (1/|r| - 1/R + x/R^2)`` (the exact potential minus its uniform part,
    zero for a point at O). Integrals by ``mpmath.quad`` at ``dps`` digits.
    """
    mpf = mpmath.mpf
    with mpmath.workdps(dps):
        big_r, m_u = mpf(radius), mpf(mu)
        e1 = (mpmath.cos(mpf(phi1)), mpmath.sin(mpf(phi1)))
        e2 = (mpmath.cos(mpf(phi2)), mpmath.sin(mpf(phi2)))
        n1, n2 = (-e1[1], e1[0]), (-e2[1], e2[0])
        l1 = mpf(bars.l1)
        a_pt = (l1 * e1[0], l1 * e1[1])

        def point(bar: int, s: object) -> tuple[object, object, object]:
            """Integrand per unit mass at distance s along ``bar``: (f.drho/dphi1, f.drho/dphi2,
            potential)."""
            if bar == 1:
                x, y = s * e1[0], s * e1[1]
                d1, d2 = (s * n1[0], s * n1[1]), (0, 0)
            else:
                x, y = a_pt[0] + s * e2[0], a_pt[1] + s * e2[1]
                d1, d2 = (l1 * n1[0], l1 * n1[1]), (s * n2[0], s * n2[1])
            fx, fy, dist = field_excess(big_r, m_u, x, y)
            v = -m_u * (1 / dist - 1 / big_r + x / big_r**2)
            return fx * d1[0] + fy * d1[1], fx * d2[0] + fy * d2[1], v

        q1 = q2 = v = mpf(0)
        for bar, rho, lo, hi in elements(bars):
            if lo == hi:
                f = point(bar, mpf(lo))
                q1, q2, v = q1 + rho * f[0], q2 + rho * f[1], v + rho * f[2]
                continue
            span = [mpf(lo), mpf(hi)]
            q1, q2, v = (total + mpf(rho) * mpmath.quad(lambda s, i=i, b=bar: point(b, s)[i], span)
                         for i, total in enumerate((q1, q2, v)))
        return float(q1), float(q2), float(v)


def mp_motor_torques(bars: Bars, radius: float, mu: float, phi1: Array,
                     phi2: Array) -> Array:
    """The motor torques that hold the arm against the gradient alone, shape (2, n):
    ``M2 = -Q2``, ``M1 = -(Q1 + Q2)`` (virtual work, eq. (5))."""
    out = np.empty((2, phi1.size))
    for k, (p1, p2) in enumerate(zip(phi1, phi2)):
        q1, q2, _ = mp_gradient(bars, radius, mu, float(p1), float(p2))
        out[:, k] = -(q1 + q2), -q2
    return out


def tidal_motor_torques(bars: Bars, radius: float, mu: float, phi1: Array,
                        phi2: Array) -> Array:
    """The same torques from the Hill-frame tidal potential
    ``V = -(W^2/2) sum dm (2 x^2 - y^2)``, ``W^2 = mu/R^3``: ``Q_k = -dV/dphi_k``.

    The integrands are quadratic in s, so 3-point Gauss-Legendre is exact.
    """
    w2 = mu / radius**3
    nodes, weights = np.polynomial.legendre.leggauss(3)
    c1, s1, c2, s2 = np.cos(phi1), np.sin(phi1), np.cos(phi2), np.sin(phi2)
    q1 = np.zeros_like(phi1)
    q2 = np.zeros_like(phi1)
    for bar, rho, lo, hi in elements(bars):
        if lo == hi:  # a point mass rho
            pts = [(lo, rho)]
        else:  # a rod of density rho
            half = (hi - lo) / 2
            pts = [(lo + half * (1 + x), rho * half * w) for x, w in zip(nodes, weights)]
        for s, dm in pts:
            if bar == 1:
                x, y = s * c1, s * s1
                x1, y1, x2, y2 = -s * s1, s * c1, 0.0 * s1, 0.0 * s1
            else:
                x, y = bars.l1 * c1 + s * c2, bars.l1 * s1 + s * s2
                x1, y1, x2, y2 = -bars.l1 * s1, bars.l1 * c1, -s * s2, s * c2
            q1 = q1 + w2 * dm * (2 * x * x1 - y * y1)
            q2 = q2 + w2 * dm * (2 * x * x2 - y * y2)
    return np.stack([-(q1 + q2), -q2])

