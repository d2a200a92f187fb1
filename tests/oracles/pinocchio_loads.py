"""Independent references for the loads on the platform (docs/theory.md §12).

* :func:`pinocchio_loads`: Pinocchio's RNEA on the chain of :mod:`oracles.pinocchio_chain`
  (platform joint, hinge O at R along the platform's x axis, hinge A), with the platform's
  motion prescribed and, for its inertia ``Ip``, a platform body of that moment of inertia on
  the platform joint. The drive's torque ``M0`` is the platform joint's torque. The force and
  torque at O come from the spatial force the hinge O transmits from the platform to the arm
  (``data.f`` of joint O, expressed in that joint's frame, whose origin is O), rotated into the
  platform's axes by the joint's placement ``data.liMi``: the arm's force on the platform is
  its opposite.
* :func:`mp_gradient_wrench`: the gravity gradient's force on the arm and its moment about O by
  mpmath quadrature (40 digits) with Earth-centred positions (the mass distribution of
  :func:`oracles.gradient.elements`).

Shares no code with rrplane.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from oracles.bars import Bars
from oracles.gradient import DPS, elements, field_excess
from oracles.pinocchio_chain import build_model

Array = NDArray[np.float64]


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pinocchio_loads(bars: Bars, radius: float, inertia: float, gx: float, gy: float,
                    theta: Array, w: Array, wd: Array, phi1: Array, phi2: Array, dphi1: Array,
                    dphi2: Array, ddphi1: Array, ddphi2: Array) -> Array:
    """``(Fx, Fy, Mz, M0)`` at each sample, shape ``(4, n)``, from RNEA.

    ``theta``, ``w``, ``wd`` are the platform's angle, rate and angular acceleration at the
    samples; ``(gx, gy)`` a uniform field fixed in the platform frame (set per sample as the
    inertial vector ``Rz(theta) g``); angles are absolute from the platform's x axis.
    """
    l1, l2, m1, m2, c1, c2, j1, j2, mp = bars.full()
    model = build_model(l1, l2, m1, m2, c1, c2, j1, j2, radius, payload=mp)
    if inertia > 0.0:
        # A massless body with the platform's moment of inertia about the axis (z); the other
        # two moments keep the inertia tensor physical and never enter planar motion.
        model.appendBodyToJoint(
            1, pin.Inertia(0.0, np.zeros(3), np.diag([inertia, inertia, inertia])),
            pin.SE3.Identity())
    data = model.createData()
    out = np.empty((4, np.size(phi1)))
    for k in range(out.shape[1]):
        model.gravity = pin.Motion(_rz(float(theta[k])) @ np.array([gx, gy, 0.0]), np.zeros(3))
        q = np.array([theta[k], phi1[k], phi2[k] - phi1[k]])
        v = np.array([w[k], dphi1[k], dphi2[k] - dphi1[k]])
        a = np.array([wd[k], ddphi1[k], ddphi2[k] - ddphi1[k]])
        tau = pin.rnea(model, data, q, v, a)
        rot = data.liMi[2].rotation  # joint O's frame in the platform body's axes
        f = data.f[2]  # platform on the arm, at O, in joint O's frame
        lin, ang = rot @ f.linear, rot @ f.angular
        out[:, k] = -lin[0], -lin[1], -ang[2], tau[0]
    return out


def mp_gradient_wrench(bars: Bars, radius: float, mu: float, phi1: float,
                       phi2: float, dps: int = DPS) -> tuple[float, float, float]:
    """The gravity gradient's force ``(Fx, Fy)`` (N) on the arm and its moment ``Mz`` about O
    (N m): ``integral dm (a(r) - a_uniform)`` and ``integral rho x dm (a(r) - a_uniform)`` with
    ``a(r) = -mu r/|r|^3``, ``r = (R + x, y)`` from the body's centre, ``a_uniform =
    (-mu/R^2, 0)``; integrals by ``mpmath.quad`` at ``dps`` digits."""
    mpf = mpmath.mpf
    with mpmath.workdps(dps):
        big_r, m_u = mpf(radius), mpf(mu)
        e1 = (mpmath.cos(mpf(phi1)), mpmath.sin(mpf(phi1)))
        e2 = (mpmath.cos(mpf(phi2)), mpmath.sin(mpf(phi2)))
        l1 = mpf(bars.l1)

        def point(bar: int, s: object) -> tuple[object, object, object]:
            if bar == 1:
                x, y = s * e1[0], s * e1[1]
            else:
                x, y = l1 * e1[0] + s * e2[0], l1 * e1[1] + s * e2[1]
            fx, fy, _ = field_excess(big_r, m_u, x, y)
            return fx, fy, x * fy - y * fx

        total = [mpf(0), mpf(0), mpf(0)]
        for bar, rho, lo, hi in elements(bars):
            if lo == hi:
                f = point(bar, mpf(lo))
                total = [t + rho * fi for t, fi in zip(total, f)]
                continue
            span = [mpf(lo), mpf(hi)]
            total = [t + mpf(rho) * mpmath.quad(lambda s, i=i, b=bar: point(b, s)[i], span)
                     for i, t in enumerate(total)]
        return float(total[0]), float(total[1]), float(total[2])
