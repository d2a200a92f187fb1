"""rrplane: dynamics of a planar rotation-rotation (two-bar) arm on a moving platform.

After R. A. Petre, I. Stroe, A. Craifaleanu, "Rotation-Rotation Mechanism moving with Respect
to a Plane", INCAS Bulletin 11(4), 2019. Angles are absolute (from the platform's x axis);
M1 is the motor at O (platform on OA), M2 the motor at A (OA on AB).
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

from .accessors import Energy, bias_forces, energy, mass_matrix
from .derivatives import DERIVATIVE_PARAMS, Gradient
from .drives import DRIVE_REDUCTIONS, Drive, drive_reductions
from .dynamics import (
    TERM_NAMES,
    Equivalence,
    InverseResult,
    TermTorques,
    equivalence,
    inverse_dynamics,
)
from .errors import (
    IntegrationError,
    InternalError,
    NonFiniteError,
    ParameterError,
    RrplaneError,
    ShapeError,
    UnitsWarning,
)
from .forward import (
    Feedforward,
    PlatformTorque,
    SampledTorque,
    SimulationResult,
    Tracking,
    simulate,
)
from .identification import (
    BASE_NAMES,
    Identification,
    Regressor,
    base_parameters,
    identify,
    regressor,
)
from .kinematics import Kinematics, PointKinematics, kinematics
from .loads import LOAD_NAMES, LOAD_REDUCTIONS, Loads, LoadTerm
from .model import (
    EARTH_RADIUS,
    MU_EARTH,
    PROFILES,
    Arm,
    Cycloidal,
    JointStates,
    Platform,
    PointToPoint,
    SplineLaw,
)
from .optimize import OBJECTIVES, LawReport, OptimalMotion, optimize_motion
from .sizing import LIMIT_NAMES, Sizing, min_duration
from .sweep import SweepStoreError, open_sweep, sweep

try:
    __version__ = version("rrplane")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

__all__ = [
    "BASE_NAMES",
    "DERIVATIVE_PARAMS",
    "DRIVE_REDUCTIONS",
    "EARTH_RADIUS",
    "LIMIT_NAMES",
    "LOAD_NAMES",
    "LOAD_REDUCTIONS",
    "MU_EARTH",
    "OBJECTIVES",
    "PROFILES",
    "TERM_NAMES",
    "Arm",
    "Cycloidal",
    "Drive",
    "Energy",
    "Equivalence",
    "Feedforward",
    "Gradient",
    "Identification",
    "IntegrationError",
    "InternalError",
    "InverseResult",
    "JointStates",
    "Kinematics",
    "LoadTerm",
    "LawReport",
    "Loads",
    "NonFiniteError",
    "OptimalMotion",
    "ParameterError",
    "Platform",
    "PlatformTorque",
    "PointKinematics",
    "PointToPoint",
    "SplineLaw",
    "Regressor",
    "RrplaneError",
    "SampledTorque",
    "ShapeError",
    "SweepStoreError",
    "SimulationResult",
    "Sizing",
    "TermTorques",
    "Tracking",
    "UnitsWarning",
    "__version__",
    "base_parameters",
    "bias_forces",
    "drive_reductions",
    "energy",
    "equivalence",
    "identify",
    "inverse_dynamics",
    "kinematics",
    "mass_matrix",
    "min_duration",
    "optimize_motion",
    "open_sweep",
    "regressor",
    "simulate",
    "sweep",
]
