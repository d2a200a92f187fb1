"""Time laws written out: the paper's cycloidal motion law (1)-(2) and the platform's rate
law (a constant rate, a constant acceleration and the cycloidal spin-up).

Shares no code with rrplane's core: :meth:`Rate.platform` builds an ``rrplane.Platform`` only
to hand the same parameters to the code under test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from rrplane import Platform

Array = NDArray[np.float64]


def law_states(a1: float, a2: float, w0: float, t: Array) -> tuple[Array, ...]:
    """Eqs. (1)-(2), ``phi_i = A_i w0/(2 pi) (t - sin(w0 t)/w0)``: phi1, phi2, phi1', phi2',
    phi1'', phi2''."""
    out: list[Array] = []
    gs = [a * w0 / (2 * math.pi) for a in (a1, a2)]
    out += [g * (t - np.sin(w0 * t) / w0) for g in gs]
    out += [g * (1 - np.cos(w0 * t)) for g in gs]
    out += [g * w0 * np.sin(w0 * t) for g in gs]
    return tuple(out)


@dataclass(frozen=True)
class Rate:
    """A platform rate ``omega s(t) + omega_dot t`` (``duration = 0``: no spin-up).

    With ``tau = clamp(t/D, 0, 1)``: ``W(t) = omega s(tau) + omega_dot t``,
    ``s(tau) = tau - sin(2 pi tau)/(2 pi)``, ``W'(t) = omega s'(t) + omega_dot``,
    ``s'(t) = (1 - cos(2 pi tau))/D`` for ``0 < t < D``, else 0 (``D = 0``: s = 1).
    """

    omega: float
    duration: float = 0.0
    omega_dot: float = 0.0

    def w(self, t: Array) -> Array:
        """W(t) (rad/s)."""
        return self.omega * self._s(t) + self.omega_dot * t

    def wd(self, t: Array) -> Array:
        """W'(t) (rad/s^2)."""
        if self.duration == 0.0:
            ds = np.zeros_like(t)
        else:
            tau = np.clip(t / self.duration, 0.0, 1.0)
            ds = np.where((t > 0) & (t < self.duration),
                          (1.0 - np.cos(2 * np.pi * tau)) / self.duration, 0.0)
        return self.omega * ds + self.omega_dot

    def theta(self, t: Array) -> Array:
        """The platform angle, the integral of W from 0 (rad)."""
        d = self.duration
        if d == 0.0:
            base = self.omega * t
        else:
            tau = np.clip(t / d, 0.0, 1.0)
            inside = d * (tau**2 / 2 - (1 - np.cos(2 * np.pi * tau)) / (4 * np.pi**2))
            base = self.omega * (inside + np.maximum(t - d, 0.0))
        return base + self.omega_dot * t**2 / 2

    def _s(self, t: Array) -> Array:
        if self.duration == 0.0:
            return np.ones_like(t)
        tau = np.clip(t / self.duration, 0.0, 1.0)
        return tau - np.sin(2 * np.pi * tau) / (2 * np.pi)

    def platform(self, radius: float = 0.0, gravity: tuple[float, float] = (0.0, 0.0)
                 ) -> Platform:
        """The rrplane platform of this rate."""
        if self.omega_dot == 0.0 and self.duration > 0.0:
            return Platform.spin_up(self.omega, self.duration, radius=radius, gravity=gravity)
        return Platform(self.omega, radius, gravity, omega_dot=self.omega_dot,
                        spin_duration=self.duration)
