"""Independent SymPy derivation of the RR arm's equations of motion (the tests' oracle).

It shares no code with the numerical core: :mod:`.lagrange` writes the Lagrangian in the
inertial frame and applies Lagrange's equations (:func:`derive`, :func:`contributions`);
:mod:`.numeric` evaluates the equations at high precision and prints them (:func:`evaluate`,
:func:`pretty`, :func:`latex`); :mod:`.extensions` derives the free platform's equations and
the drive trains' terms. SymPy and mpmath are optional dependencies (extra ``symbolic``).
"""

# The symbols are re-exported too (expressions are built in them); __all__ lists the API.
# ruff: noqa: F401

from .extensions import (
    FREE_STATE,
    Ip,
    Jr1,
    Jr2,
    derive_drives,
    derive_free,
    free_equations,
    gx0,
    gy0,
    n1,
    n2,
    rotor_energy,
)
from .lagrange import (
    _PARAMETERS,
    _STATE,
    CONTRIBUTIONS,
    J1,
    J2,
    PLATFORMS,
    Equations,
    R,
    W,
    c1,
    c2,
    contributions,
    ddphi1,
    ddphi2,
    derive,
    dphi1,
    dphi2,
    dW,
    g_h,
    gx,
    gy,
    l1,
    l2,
    m1,
    m2,
    mp,
    phi1,
    phi2,
    sp,
)
from .numeric import evaluate, evaluate_contributions, latex, pretty

__all__ = [
    "CONTRIBUTIONS",
    "PLATFORMS",
    "Equations",
    "contributions",
    "derive",
    "derive_drives",
    "derive_free",
    "evaluate",
    "free_equations",
    "evaluate_contributions",
    "latex",
    "pretty",
    "rotor_energy",
]
