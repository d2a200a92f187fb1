"""The arm's inertial-frame kinetic energy and angular momentum about the platform's axis,
from the velocities of the bars' points (first principles: no coefficients, no closed form).

Velocities are in platform axes: ``v_O = W R e2``, bar i turning at ``W + phi_i'``, a bar
element at ``a`` along OA then ``b`` along AB. No field. Shares no code with rrplane.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from oracles.bars import Bars

Array = NDArray[np.float64]


def inertial_energy(d: Bars, radius: float, w: Array, phi1: Array, phi2: Array,
                    dphi1: Array, dphi2: Array) -> Array:
    """Kinetic energy in the inertial frame (no field): velocities in platform axes,
    ``v_O = W R e2``, bar i turning at ``W + phi_i'``."""
    l1, l2, m1, m2, c1, c2, j1, j2, mp = d.full()
    o1, o2 = w + dphi1, w + dphi2
    n1 = (-np.sin(phi1), np.cos(phi1))
    n2 = (-np.sin(phi2), np.cos(phi2))
    vo = (0.0, w * radius)

    def vel(a: float, b: float) -> tuple[Array, Array]:
        """Velocity of the point at a along OA, then b along AB."""
        return (vo[0] + a * o1 * n1[0] + b * o2 * n2[0], vo[1] + a * o1 * n1[1] + b * o2 * n2[1])

    def sq(v: tuple[Array, Array]) -> Array:
        return v[0] ** 2 + v[1] ** 2

    return 0.5 * (m1 * sq(vel(c1, 0.0)) + j1 * o1**2 + m2 * sq(vel(l1, c2)) + j2 * o2**2
                  + mp * sq(vel(l1, l2)))


def angular_momentum(d: Bars, radius: float, w: Array, phi1: Array, phi2: Array,
                     dphi1: Array, dphi2: Array) -> Array:
    """The arm's angular momentum about the rotation axis, inertial frame (platform axes)."""
    l1, l2, m1, m2, c1, c2, j1, j2, mp = d.full()
    o1, o2 = w + dphi1, w + dphi2
    e1, e2 = (np.cos(phi1), np.sin(phi1)), (np.cos(phi2), np.sin(phi2))
    n1, n2 = (-e1[1], e1[0]), (-e2[1], e2[0])

    def moment(m: float, a: float, b: float) -> Array:
        x = radius + a * e1[0] + b * e2[0]
        y = a * e1[1] + b * e2[1]
        vx = a * o1 * n1[0] + b * o2 * n2[0]
        vy = w * radius + a * o1 * n1[1] + b * o2 * n2[1]
        return m * (x * vy - y * vx)

    return (moment(m1, c1, 0.0) + j1 * o1 + moment(m2, l1, c2) + j2 * o2
            + moment(mp, l1, l2))
