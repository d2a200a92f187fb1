"""The SciPy peer: the free arm's right-hand side for ``solve_ivp`` (DOP853)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from peers.cases import Coeffs, FloatArray, Plat


def scipy_rhs(k: Coeffs, p: Plat) -> Callable[[float, FloatArray], FloatArray]:
    """The free arm's right-hand side for solve_ivp: scalar math (the fastest way for one
    trajectory in Python), the same platform-frame equations as :func:`numpy_rhs`."""
    a11, a12, a22, k1, k2 = k.a11, k.a12, k.a22, k.k1, k.k2
    om, wd, r, gx, gy = p.omega, p.omega_dot, p.radius, p.gx, p.gy
    sin, cos = math.sin, math.cos

    def f(t: float, y: FloatArray) -> FloatArray:
        phi1, phi2, d1, d2 = y[0], y[1], y[2], y[3]
        s1, c1, s2, c2 = sin(phi1), cos(phi1), sin(phi2), cos(phi2)
        s, c = s2 * c1 - c2 * s1, c2 * c1 + s2 * s1
        w = om + wd * t
        w2 = w * w
        a12c, a12s = a12 * c, a12 * s
        f1 = (a12s * w2 + 2.0 * a12s * w * d2 - wd * (a11 + a12c)
              - k1 * r * (w2 * s1 + wd * c1) + k1 * (gy * c1 - gx * s1) + a12s * d2 * d2)
        f2 = (-a12s * w2 - 2.0 * a12s * w * d1 - wd * (a12c + a22)
              - k2 * r * (w2 * s2 + wd * c2) + k2 * (gy * c2 - gx * s2) - a12s * d1 * d1)
        det = a11 * a22 - a12c * a12c
        return np.array([d1, d2, (a22 * f1 - a12c * f2) / det, (a11 * f2 - a12c * f1) / det, 0.0])

    return f
