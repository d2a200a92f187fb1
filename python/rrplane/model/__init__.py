"""Model objects: the arm, the platform, the motion laws and explicit joint states.

One room each: :mod:`.arm` (:class:`Arm`), :mod:`.platform` (:class:`Platform` and its
constructors), :mod:`.laws` (:class:`Cycloidal`, :class:`PointToPoint` and the profiles),
:mod:`.spline` (:class:`SplineLaw`), :mod:`.states` (:class:`JointStates`), :mod:`._checks`
(the checks they share). :data:`LAWS` is the tuple of the law classes (a motion law is any of
them) and :data:`Law` their union, for annotations.

Each numeric parameter is a float or an array; all parameters of a call broadcast together
(numpy's rules) to a batch shape S. Parameters are validated at construction by the core's own
rules, so a bad value fails where it is written.
"""

from .arm import Arm
from .laws import (
    AMPLITUDE_CEILING,
    DEFAULT_ACCEL_FRACTION,
    PROFILES,
    Cycloidal,
    PointToPoint,
    profile_codes,
)
from .platform import (
    EARTH_RADIUS,
    MU_EARTH,
    MU_FLOOR,
    ORBIT_FLOOR,
    PLATFORM_KINDS,
    RADIUS_FLOOR,
    STATION_FIELDS,
    Platform,
)
from .spline import SplineLaw
from .states import AngleSeries, JointStates

#: The motion-law classes: a law is an instance of one of them (``isinstance(x, LAWS)``).
LAWS = (Cycloidal, PointToPoint, SplineLaw)
#: A motion law, for annotations.
Law = Cycloidal | PointToPoint | SplineLaw

__all__ = [
    "AMPLITUDE_CEILING", "DEFAULT_ACCEL_FRACTION", "EARTH_RADIUS", "MU_EARTH", "MU_FLOOR",
    "ORBIT_FLOOR", "PLATFORM_KINDS", "PROFILES", "RADIUS_FLOOR", "STATION_FIELDS", "AngleSeries",
    "Arm", "Cycloidal", "JointStates", "LAWS", "Law", "Platform", "PointToPoint", "SplineLaw",
    "profile_codes",
]
