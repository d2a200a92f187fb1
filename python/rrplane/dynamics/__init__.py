"""Dynamics: what the arm's motors must give, and how the arm moves.

:mod:`.inverse` (:func:`inverse_dynamics`, :func:`equivalence`: the torques of a prescribed
motion), :mod:`.forward` (:func:`simulate`: the motion under torque sources), :mod:`.loads`
(the reactions on the platform), :mod:`.points` (:func:`kinematics`: points of the arm in
the platform and inertial frames), :mod:`.derivatives` (exact derivatives of the torques by
dual numbers), :mod:`.accessors` (mass matrix, bias forces, energy), :mod:`.drives` (the
drives' reductions over time). Each imports only the model below it.
"""

from .accessors import Energy, bias_forces, energy, mass_matrix
from .derivatives import DERIVATIVE_PARAMS, Gradient
from .drives import DRIVE_REDUCTIONS, DriveReductions, drive_reductions
from .forward import SimulationResult, simulate
from .inverse import (
    TERM_NAMES,
    Equivalence,
    InverseResult,
    TermTorques,
    equivalence,
    inverse_dynamics,
)
from .loads import LOAD_NAMES, LOAD_REDUCTIONS, Loads, LoadTerm
from .points import Kinematics, PointKinematics, kinematics

__all__ = [
    "DERIVATIVE_PARAMS", "DRIVE_REDUCTIONS", "LOAD_NAMES", "LOAD_REDUCTIONS", "TERM_NAMES",
    "DriveReductions", "Energy", "Equivalence", "Gradient", "InverseResult", "Kinematics",
    "LoadTerm", "Loads",
    "PointKinematics", "SimulationResult", "TermTorques", "bias_forces", "drive_reductions",
    "energy", "equivalence", "inverse_dynamics", "kinematics", "mass_matrix", "simulate",
]
