"""Constants shared by the tests: the paper's arm and law, the station, the agreement rules
and the standard platforms (raw parameters, see :class:`oracles.closed_form.Plat`).

Plain numbers only; nothing here is computed by rrplane.
"""

from __future__ import annotations

import math

import numpy as np

from oracles.bars import Bars
from oracles.closed_form import Plat

MU_EARTH: float = 3.986004418e14
"""Earth's gravitational parameter mu (m^3/s^2), eq. (22) of the paper."""
EARTH_RADIUS: float = 6371e3
"""Mean Earth radius (m) used for the station."""
STATION_ALTITUDE: float = 400e3
"""Altitude of the paper's station (m); R = 6371 km + h."""
GEO_ALTITUDE: float = 35786e3
"""Altitude of the geostationary orbit (m), the higher station of the Pinocchio tests."""
R_LEO: float = EARTH_RADIUS + STATION_ALTITUDE
"""The paper's station, 400 km up (m)."""
R_GEO: float = (MU_EARTH * (86164.0905 / (2.0 * math.pi)) ** 2) ** (1.0 / 3.0)
"""Geostationary radius (m): the circular orbit whose period is one sidereal day."""

EPS: float = float(np.finfo(np.float64).eps)
FRAMES: tuple[str, str] = ("inertial", "platform")
"""rrplane's two formulations of the inverse dynamics."""

PIN_REL_TOL: float = 1e-10
"""Pinocchio agreement, relative to the largest |M| of a case (tests/dynamics/test_pinocchio.py)."""
SYMPY_REL_TOL: float = 1e-12
"""SymPy agreement, relative to the largest |M| of a case
(tests/dynamics/test_symbolic_oracle.py)."""
PAPER_REL_TOL: float = 1e-12
"""Agreement with the paper's printed systems, relative to the largest |M| of a sample set."""
STATION_ERROR_FACTOR: float = 2.0
"""Multiplier c of eps v^2 m in Pinocchio's station allowance
(:func:`oracles.pinocchio_chain.station_allowance`)."""

PAPER_ARM: Bars = Bars(1.0, 1.0, 1.0, 1.0)
"""The paper's arm: two homogeneous bars of 1 m and 1 kg."""
LAW: tuple[float, float, float] = (1.0, 2.0, 2.0 * math.pi)
"""The paper's law (A1, A2, omega0): 1 rad and 2 rad over one second."""

GENERAL_BARS: Bars = Bars(1.0, 0.8, 2.0, 1.0, c1=0.4, c2=0.5, j1=0.1, j2=0.03)
"""A non-homogeneous arm (general centres and inertias exercise every coefficient formula)."""
GENERAL: Plat = Plat(w=1.3, r=2.0, gx=0.7, gy=-9.81)
"""The standard general platform: rate, radius and field all nonzero."""
