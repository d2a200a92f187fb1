"""Design tools built on the dynamics: sizing, optimal motions, identification.

:mod:`.sizing` (:func:`min_duration`: the shortest move the drives allow), :mod:`.optimize`
(:func:`optimize_motion`: a rest-to-rest spline minimizing a torque objective),
:mod:`.identification` (:func:`identify`: the base inertial parameters from measured torques).
"""

from .identification import (
    BASE_NAMES,
    Identification,
    Regressor,
    base_parameters,
    identify,
    regressor,
)
from .optimize import OBJECTIVES, LawReport, OptimalMotion, optimize_motion
from .sizing import LIMIT_NAMES, Sizing, min_duration

__all__ = [
    "BASE_NAMES", "LIMIT_NAMES", "OBJECTIVES", "Identification", "LawReport", "OptimalMotion",
    "Regressor", "Sizing", "base_parameters", "identify", "min_duration", "optimize_motion",
    "regressor",
]
