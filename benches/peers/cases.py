"""The benchmark cases' parameters, computed here from first principles (not by rrplane):
the inertia coefficients of docs/theory.md §3.1, the platforms, the law, the sweep's grid and
its reductions."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Earth's gravitational parameter (m^3/s^2), eq. (22), and mean radius (m), as in rrplane.
MU_EARTH = 3.986004418e14
EARTH_RADIUS = 6371e3
#: The station's altitude (m).
ALTITUDE = 400e3

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Coeffs:
    """Inertia coefficients of docs/theory.md §3.1; arrays broadcast over a batch."""

    a11: Any
    a12: Any
    a22: Any
    k1: Any
    k2: Any


def coeffs(l1: Any, l2: Any, m1: Any, m2: Any) -> Coeffs:
    """Coefficients of two homogeneous bars: ``c = l/2``, ``J = m l^2/12``."""
    c1, c2 = 0.5 * l1, 0.5 * l2
    j1, j2 = m1 * l1**2 / 12.0, m2 * l2**2 / 12.0
    return Coeffs(
        a11=m1 * c1**2 + j1 + m2 * l1**2,
        a12=m2 * l1 * c2,
        a22=m2 * c2**2 + j2,
        k1=m1 * c1 + m2 * l1,
        k2=m2 * c2,
    )


@dataclass(frozen=True)
class Plat:
    """A platform: rate ``omega + omega_dot t``, hinge at ``radius``, field ``(gx, gy)``."""

    omega: float
    omega_dot: float
    radius: float
    gx: float
    gy: float


def station_plat(altitude: float = ALTITUDE) -> Plat:
    """The paper's station: orbital rate, uniform field ``mu/R^2`` toward the Earth."""
    r = EARTH_RADIUS + altitude
    return Plat(math.sqrt(MU_EARTH / r**3), 0.0, r, -MU_EARTH / r**2, 0.0)


#: The forward case: a platform turning at 0.5 rad/s, hinge 0.3 m off the axis, gravity in the
#: plane; the arm starts at rest 0.3 and 0.5 rad from hanging straight down, no motor torque.
FORWARD_PLAT = Plat(0.5, 0.0, 0.3, 0.0, -9.81)
FORWARD_Q0 = (-math.pi / 2 + 0.3, -math.pi / 2 + 0.5)
FORWARD_DQ0 = (0.0, 0.0)
FORWARD_SPAN = 10.0
#: The law of the inverse and sweep cases: A1 = 1, A2 = 2 (rad), w0 = 2 pi (period 1 s).
LAW = (1.0, 2.0, 2.0 * math.pi)


#: The sweep's reductions, per design, as rrcore defines them
#: (crates/rrcore/src/batch/reduce.rs): with
#: the motors' powers P1 = M1 phi1', P2 = M2 (phi2' - phi1') and trapezoids over t, peak |M_i|,
#: rms M_i = sqrt(int M_i^2 dt / span), peak |P_i|, work = int (|P1| + |P2|) dt and
#: net_work = int (P1 + P2) dt.
REDUCTIONS: tuple[str, ...] = (
    "M1_peak", "M2_peak", "M1_rms", "M2_rms", "P1_peak", "P2_peak", "work", "net_work",
)


@dataclass(frozen=True)
class SweepGrid:
    """The sweep's designs: ``A2`` x ``l2`` x ``m2`` (C order), station platform, 1000 times."""

    a2: FloatArray
    l2: FloatArray
    m2: FloatArray
    t: FloatArray

    @property
    def points(self) -> int:
        """Number of designs."""
        return self.a2.size * self.l2.size * self.m2.size

    def flat(self, n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The first ``n`` designs' (A2, l2, m2), flattened in C order."""
        i = np.arange(n)
        nl, nm = self.l2.size, self.m2.size
        return self.a2[i // (nl * nm)], self.l2[(i // nm) % nl], self.m2[i % nm]


def sweep_grid(points: int, samples: int) -> SweepGrid:
    """A grid of ``points`` designs (a multiple of 10^4: 100 lengths x 100 masses per A2)."""
    if points % 10_000:
        raise SystemExit(f"--sweep-points = {points}: must be a multiple of 10000")
    return SweepGrid(
        a2=np.linspace(0.5, 2.5, points // 10_000),
        l2=np.linspace(0.5, 1.5, 100),
        m2=np.linspace(0.5, 2.0, 100),
        t=np.linspace(0.0, 1.0, samples),
    )
