"""rrplane: dynamics of a planar rotation-rotation (two-bar) arm on a moving platform.

After R. A. Petre, I. Stroe, A. Craifaleanu, "Rotation-Rotation Mechanism moving with Respect
to a Plane", INCAS Bulletin 11(4), 2019. Angles are absolute (from the platform's x axis);
M1 is the motor at O (platform on OA), M2 the motor at A (OA on AB).

The package by layer, each importing only those below it (docs/architecture.md):
:mod:`rrplane.errors` and :mod:`rrplane.parameters` (the one parameter table) at the bottom,
then :mod:`rrplane.model` (Arm, Platform, the laws, Drive, the torque sources),
:mod:`rrplane.dynamics` (inverse and forward dynamics, loads, kinematics, derivatives),
:mod:`rrplane.design` (sizing, optimal motions, identification), :mod:`rrplane.grid`
(parameter sweeps and their stores), and at the top :mod:`rrplane.paper`, :mod:`rrplane.plot`
and :mod:`rrplane.cli`.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import sys
import warnings
from types import ModuleType
from typing import Any

from ._version import __version__
from .design import (
    BASE_NAMES,
    LIMIT_NAMES,
    OBJECTIVES,
    Identification,
    LawReport,
    OptimalMotion,
    Regressor,
    Sizing,
    base_parameters,
    identify,
    min_duration,
    optimize_motion,
    regressor,
)
from .dynamics import (
    DERIVATIVE_PARAMS,
    DRIVE_REDUCTIONS,
    LOAD_NAMES,
    LOAD_REDUCTIONS,
    TERM_NAMES,
    DriveReductions,
    Energy,
    Equivalence,
    Gradient,
    InverseResult,
    Kinematics,
    Loads,
    LoadTerm,
    PointKinematics,
    SimulationResult,
    TermTorques,
    bias_forces,
    drive_reductions,
    energy,
    equivalence,
    inverse_dynamics,
    kinematics,
    mass_matrix,
    simulate,
)
from .errors import (
    ConfigError,
    IntegrationError,
    InternalError,
    MissingDependencyError,
    NonFiniteError,
    ParameterError,
    PlatformSpecError,
    RrplaneError,
    ShapeError,
    SweepStoreError,
    UnitsWarning,
)
from .grid import open_sweep, sweep
from .model import (
    PROFILES,
    Arm,
    Cycloidal,
    Drive,
    Feedforward,
    JointStates,
    Platform,
    PlatformTorque,
    PointToPoint,
    SampledTorque,
    SplineLaw,
    Tracking,
)
from .parameters import EARTH_RADIUS, MU_EARTH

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
    "ConfigError",
    "Cycloidal",
    "Drive",
    "DriveReductions",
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
    "MissingDependencyError",
    "NonFiniteError",
    "OptimalMotion",
    "ParameterError",
    "Platform",
    "PlatformSpecError",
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

# ---------------------------------------------------------------------------------------------
# Old import paths, kept for one release: importing one warns (DeprecationWarning) and gives the
# module of the new layout. They are aliases resolved here, not files of their own. The old
# package ``rrplane.sweep`` has none: that name is the function :func:`sweep` again.

#: Each old module path and the module that replaces it.
MOVED_MODULES: dict[str, str] = {
    "rrplane.sweeps": "rrplane.grid",
    "rrplane.sweep_cli": "rrplane.cli.sweep",
    "rrplane.accessors": "rrplane.dynamics.accessors",
    "rrplane.derivatives": "rrplane.dynamics.derivatives",
    "rrplane.drives": "rrplane.dynamics.drives",
    "rrplane.forward": "rrplane.dynamics.forward",
    "rrplane.loads": "rrplane.dynamics.loads",
    "rrplane.identification": "rrplane.design.identification",
    "rrplane.optimize": "rrplane.design.optimize",
    "rrplane.sizing": "rrplane.design.sizing",
    "rrplane.presets": "rrplane.paper.presets",
}


#: Old module paths that were also scripts (``python -m OLD.PATH``) and the command of
#: ``rrplane`` that replaces each.
MOVED_COMMANDS: dict[str, str] = {"rrplane.sweep_cli": "sweep"}


class _MovedModule(importlib.abc.Loader):
    """Loads an old module path as the new module, with a DeprecationWarning naming it."""

    def __init__(self, new: str) -> None:
        self.new = new

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        warnings.warn(f"{spec.name} is deprecated: import {self.new} instead (the old path "
                      "goes in the next release)", DeprecationWarning, stacklevel=2)
        return importlib.import_module(self.new)

    def exec_module(self, module: ModuleType) -> None:
        """Nothing to run: the new module is already imported."""

    def get_code(self, fullname: str) -> Any:
        """The code ``python -m OLD.PATH`` runs (runpy asks for it): the command that replaces
        the old module's script, with a DeprecationWarning."""
        command = MOVED_COMMANDS.get(fullname)
        if command is None:
            return None
        source = ("import sys, warnings\n"
                  f"warnings.warn('python -m {fullname} is deprecated: run rrplane {command} "
                  "instead (the old path goes in the next release)', DeprecationWarning)\n"
                  "from rrplane.cli import main\n"
                  f"sys.exit(main([{command!r}, *sys.argv[1:]]))\n")
        return compile(source, fullname, "exec")


class _MovedFinder(importlib.abc.MetaPathFinder):
    """Finds the old module paths of :data:`MOVED_MODULES`."""

    def find_spec(self, fullname: str, path: Any = None,
                  target: Any = None) -> importlib.machinery.ModuleSpec | None:
        new = MOVED_MODULES.get(fullname)
        if new is None:
            return None
        return importlib.machinery.ModuleSpec(fullname, _MovedModule(new))


if not any(isinstance(f, _MovedFinder) for f in sys.meta_path):
    sys.meta_path.insert(0, _MovedFinder())
