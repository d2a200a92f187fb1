"""The paper's parameters, and its platforms built from a kind (one construction for all users).

The numerical application of the paper (section 3): the arm, the law (1)-(2), the platform
rates and the station's altitude. The demo, the paper's report, the command line's defaults and
the tests read them here. Every platform built from a kind and values goes through
:func:`rrplane.build.make_platform`; :func:`paper_platforms` is the paper's list of them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from .._params import shared_doc
from ..model import MU_EARTH, Arm, Cycloidal, Platform
from ..model.build import make_platform

#: The paper's numerical application (section 3). The paper does not print omega0; 2 pi rad/s
#: (a motion of one second) is rrplane's default.
PAPER: dict[str, float] = dict(
    A1=1.0, A2=2.0, l1=1.0, l2=1.0, m1=1.0, m2=1.0, omega0=2 * math.pi
)
#: Platform rates of the paper's cases (rad/s); 0 is the fixed platform.
PAPER_RATES: tuple[float, ...] = (0.0, 0.5, 1.0, 2.0)
#: Altitude of the paper's space station (m).
STATION_ALTITUDE = 400e3
#: The sidereal day (s) and the geostationary radius (m): the circular orbit of that period.
SIDEREAL_DAY = 86164.0905
#: The geostationary radius (m): the circular orbit whose period is the sidereal day.
GEO_RADIUS = (MU_EARTH * (SIDEREAL_DAY / (2 * math.pi)) ** 2) ** (1 / 3)


#: The parameters that the report's functions share, documented once (``shared_doc``'s
#: fragments, by name).
_PAPER_DOC: dict[str, str] = {
    "platforms": """
        Parameters
        ----------
        altitude : float, optional
            The station's altitude (m).
        rates : sequence of float, optional
            The platform rates (rad/s).
        """,
    "rows": """
        Parameters
        ----------
        arm : Arm
            The arm.
        cases : sequence of Case
            The cases.
        law : Cycloidal
            The law.
        t : numpy.ndarray
            The times (s), 1-D.
        """,
    "design": """
        Parameters
        ----------
        arm : Arm
            The arm.
        law : Cycloidal
            The law.
        t : numpy.ndarray
            The times (s), 1-D.
        altitude : float
            The station's altitude (m).
        """,
    "omega0": """
        arm : Arm
            The arm.
        omega0 : float
            The law's frequency (rad/s).
        """,
}


def paper_arm() -> Arm:
    """The paper's arm: two homogeneous bars, 1 m and 1 kg each.

    Returns
    -------
    Arm
        The arm.
    """
    return Arm(PAPER["l1"], PAPER["l2"], PAPER["m1"], PAPER["m2"])


def paper_law(omega0: float = PAPER["omega0"]) -> Cycloidal:
    """The paper's law (1)-(2) with A1 = 1 rad, A2 = 2 rad.

    Parameters
    ----------
    omega0 : float, optional
        The law's frequency (rad/s; default 2 pi).

    Returns
    -------
    Cycloidal
        The law.
    """
    return Cycloidal(PAPER["A1"], PAPER["A2"], omega0)


def paper_times(law: Cycloidal, samples: int) -> NDArray[np.float64]:
    """Evenly spaced instants over one period of a law.

    Parameters
    ----------
    law : Cycloidal
        The law (a single one).
    samples : int
        The number of instants.

    Returns
    -------
    numpy.ndarray
        Times from 0 to the period (s), shape ``(samples,)``.
    """
    return np.linspace(0.0, float(law.period), samples)


def rotating_or_fixed(omega: float) -> Platform:
    """The fixed platform for a rate of 0, else the platform rotating at that rate.

    Parameters
    ----------
    omega : float
        The rate (rad/s).

    Returns
    -------
    Platform
        Of kind ``"fixed"`` or ``"rotating"``.
    """
    if omega == 0:
        return make_platform("fixed", {})
    return make_platform("rotating", {"omega": omega})


def station(altitude: float = STATION_ALTITUDE) -> Platform:
    """The station on a circular orbit, with the uniform field and the Earth's constants.

    Parameters
    ----------
    altitude : float, optional
        The orbit's altitude (m).

    Returns
    -------
    Platform
        Of kind ``"station"``.
    """
    return make_platform("station", {"altitude": altitude})


@shared_doc(**_PAPER_DOC)
def paper_platforms(altitude: float = STATION_ALTITUDE,
                    rates: Sequence[float] = PAPER_RATES) -> list[tuple[str, Platform]]:
    """The paper's platforms: one per rate (fixed for 0), and the station.

    {platforms}

    Returns
    -------
    list of tuple of str and Platform
        ``(kind, platform)`` pairs, in order.
    """
    out = [("fixed" if w == 0 else "rotating", rotating_or_fixed(w)) for w in rates]
    out.append(("station", station(altitude)))
    return out
