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
from .drive import DRIVE_FIELDS, Drive
from .laws import (
    AMPLITUDE_CEILING,
    DEFAULT_ACCEL_FRACTION,
    PROFILES,
    Cycloidal,
    PointToPoint,
    profile_codes,
)
from .motion import LAWS, Law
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
from .sources import Feedforward, PlatformTorque, SampledTorque, TorqueSource, Tracking
from .spline import SplineLaw
from .states import AngleSeries, JointStates

__all__ = [
    "AMPLITUDE_CEILING", "DEFAULT_ACCEL_FRACTION", "EARTH_RADIUS", "MU_EARTH", "MU_FLOOR",
    "ORBIT_FLOOR", "PLATFORM_KINDS", "PROFILES", "RADIUS_FLOOR", "STATION_FIELDS", "AngleSeries",
    "Arm", "Cycloidal", "DRIVE_FIELDS", "Drive", "Feedforward", "JointStates", "LAWS", "Law",
    "Platform", "PlatformTorque", "PointToPoint", "SampledTorque", "SplineLaw", "TorqueSource",
    "Tracking",
    "profile_codes",
]
