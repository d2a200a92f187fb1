"""Exact derivatives of the motor torques and the loads with respect to the parameters of
the arm, the platform and the motion law, or to explicit joint states' entries
(``inverse_dynamics(..., wrt=...)``, docs/theory.md §16 and §18).

The core runs its own kernels on forward-mode dual numbers (docs/theory.md §16.1): one pass
carries up to eight directions, so the derivatives are exact to rounding (nothing is
differenced) and cost about ``1 + k`` value passes for ``k`` parameters.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._params import as_threads
from ..errors import ParameterError
from ..model import Cycloidal, JointStates, Platform, PointToPoint, SplineLaw
from .loads import Loads

__all__ = ["DERIVATIVE_PARAMS", "Gradient"]

#: The parameters ``wrt`` may name: the arm's (``l1 l2 m1 m2 c1 c2 J1 J2 payload``), the
#: platform's (``omega omega_dot radius gravity_x gravity_y spin_duration inertia``, and a
#: station's ``altitude``), the motion law's (``A1 A2 omega0 duration phi10 phi20``) and, on
#: explicit joint states (:class:`rrplane.JointStates`), the states' entries ``phi1 phi2 dphi1
#: dphi2 ddphi1 ddphi2`` (rad, rad/s, rad/s^2): ``grad["phi1"].M1`` is then, at every sample,
#: the derivative of that sample's ``M1`` with respect to that sample's own ``phi1`` (the
#: Jacobian's diagonal; a sample's torques depend on its own state only, docs/theory.md §18),
#: and, on an arm with drives, the drives' ``gear rotor_inertia viscous coulomb efficiency``
#: of joint 1 or 2 (``gear1`` ... ``efficiency2``, docs/theory.md §18.2).
DERIVATIVE_PARAMS: tuple[str, ...] = tuple(_core.DERIVATIVE_PARAMS)
_LAW = ("A1", "A2", "omega0", "duration", "phi10", "phi20")
#: The explicit joint states' names (docs/theory.md §18).
_STATES = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")
#: The drive parameters with a derivative, and those refused with the reason.
_DRIVE = tuple(f"{f}{j}" for f in ("gear", "rotor_inertia", "viscous", "coulomb", "efficiency")
               for j in (1, 2))
_DRIVE_LIMITS = tuple(f"{f}{j}" for f in ("torque_max", "speed_max", "torque_rms_max")
                      for j in (1, 2))


@dataclass(frozen=True, eq=False)
class Gradient:
    """The derivatives of a result's outputs with respect to one parameter.

    Parameters
    ----------
    M1, M2 : numpy.ndarray
        ``dM1/dp``, ``dM2/dp`` (N m per unit of the parameter p), shape ``S + t.shape``, the
        joint-side torques (with drives: the rotors included). For a
        joint state's name (e.g. ``"ddphi2"``) each sample's derivative with respect to that
        sample's own entry: ``grad["ddphi2"].M1`` is ``dM1/dddphi2`` (kg m^2), a cross term.
    loads : Loads or None
        With ``loads=True``: ``dFx/dp``, ``dFy/dp``, ``dMz/dp``, ``dM0/dp`` (no terms).
    tau1, tau2 : numpy.ndarray or None
        On an arm with drives: ``dtau1/dp``, ``dtau2/dp``, the motor-side torques'
        derivatives (N m per unit of p), shape ``S + t.shape``; None without drives
        (docs/theory.md §18.2).
    """

    M1: NDArray[np.float64]
    M2: NDArray[np.float64]
    loads: Loads | None = None
    tau1: NDArray[np.float64] | None = None
    tau2: NDArray[np.float64] | None = None


def as_wrt(wrt: Any) -> tuple[str, ...]:
    """The parameter names of a ``wrt`` argument, checked.

    Parameters
    ----------
    wrt : str or iterable of str
        One name or several, from :data:`DERIVATIVE_PARAMS`.

    Returns
    -------
    tuple of str
        The names, in order.

    Raises
    ------
    ParameterError
        An unknown or repeated name, or a value that is not a name (the message lists the
        known names).
    """
    names = (wrt,) if isinstance(wrt, str) else wrt
    if isinstance(names, (Mapping, set, frozenset)):
        # a dict would be read by its keys, a set in no fixed order: say which names, in order
        raise ParameterError(f"wrt = {wrt!r}: expected a parameter name or a list or tuple of "
                             f"them, not a {type(wrt).__name__}", name="wrt", value=wrt)
    if not isinstance(names, Iterable):
        raise ParameterError(f"wrt = {wrt!r}: expected a parameter name or a sequence of "
                             f"them, from {', '.join(DERIVATIVE_PARAMS)}", name="wrt",
                             value=wrt)
    out: list[str] = []
    for n in names:
        if isinstance(n, str) and n in _DRIVE_LIMITS:
            raise ParameterError(f"wrt = {n!r}: {n} is a drive's limit; it does not enter the "
                                 "torques (compare it with the result's peaks instead)",
                                 name="wrt", value=n)
        if not isinstance(n, str) or n not in DERIVATIVE_PARAMS:
            raise ParameterError(f"wrt = {n!r}: not a parameter with a derivative; the known "
                                 f"ones are {', '.join(DERIVATIVE_PARAMS)}", name="wrt",
                                 value=n)
        if n in out:
            raise ParameterError(f"wrt = {n!r}: named twice", name="wrt", value=n)
        out.append(n)
    return tuple(out)


def check_applicable(names: tuple[str, ...], platform: Platform, motion: Any,
                     drives: Any = None) -> None:
    """Refuses a name the call has no such parameter for (a law's on explicit joint states,
    a joint state's on a law, ``duration`` of the cycloidal law, ``omega0`` of a
    point-to-point move, ``altitude`` off a station, a drive's without drives), and a central
    field (its gradient is not differentiated).

    Parameters
    ----------
    names : tuple of str
        Checked names (:func:`as_wrt`).
    platform : Platform
        The platform.
    motion : Cycloidal, PointToPoint, SplineLaw or JointStates
        The motion.
    drives : tuple of two Drive or None, optional
        The arm's drives (a drive parameter is refused without them).

    Raises
    ------
    ParameterError
        Naming the parameter and why.
    """
    for n in names:
        why = None
        if n in _LAW and isinstance(motion, JointStates):
            why = "is a motion law's parameter; explicit joint states have none"
        elif n in _STATES and not isinstance(motion, JointStates):
            why = ("is an explicit joint state's entry; a motion law's states are functions "
                   "of its parameters (differentiate with respect to those, e.g. A1, "
                   "omega0), or pass the law's states as rrplane.JointStates")
        elif n == "duration" and isinstance(motion, Cycloidal):
            why = "is a point-to-point move's; the cycloidal law has omega0 instead"
        elif n == "omega0" and isinstance(motion, (PointToPoint, SplineLaw)):
            why = ("is the cycloidal law's; a point-to-point or spline move has a duration "
                   "instead")
        elif n in _DRIVE and drives is None:
            why = "is a drive train's parameter; the arm has no drives (Arm(..., drives=...))"
        elif n == "altitude" and platform.kind != "station":
            why = f"is a station's parameter; this platform is of kind {platform.kind!r}"
        if why:
            raise ParameterError(f"wrt = {n!r}: {n} {why}", name="wrt", value=n)
    if platform.kind == "free":
        raise ParameterError("wrt: derivatives are not available on a free platform (its "
                             "rate is integrated, not a law)", name="wrt", value=names)
    if np.any(np.asarray(platform.central_mu) != 0):
        raise ParameterError("wrt: derivatives through a central field's gravity gradient are "
                             "not available; use Platform.station(..., field='uniform')",
                             name="wrt", value=names)


def gradients(n: int, shape: tuple[int, ...], columns: tuple[Any, Any, Any],
              t: NDArray[np.float64], names: tuple[str, ...], frame: str, loads: bool,
              threads: int | None, drives: dict[str, NDArray[np.float64]] | None = None
              ) -> dict[str, Gradient]:
    """The core's derivative pass on prepared columns (see :func:`rrplane.inverse_dynamics`).

    Parameters
    ----------
    n : int
        Number of designs.
    shape : tuple of int
        The batch shape S.
    columns : tuple
        The arm's, platform's and motion's core columns.
    t : numpy.ndarray
        The times (s).
    names : tuple of str
        Checked parameter names.
    frame : str
        ``"inertial"`` or ``"platform"``.
    loads : bool
        Also the loads' derivatives.
    threads : int or None
        Number of threads.
    drives : dict of str to numpy.ndarray or None, optional
        The drives' core columns (:func:`rrplane.drives.drive_columns`): the torques then
        include the rotors and each Gradient has ``tau1``, ``tau2``.

    Returns
    -------
    dict of str to Gradient
        One entry per name.
    """
    arm_c, plat_c, motion_c = columns
    out = _core.inverse_derivatives((n, arm_c, plat_c, motion_c, t), list(names), frame=frame,
                                    loads=loads, threads=as_threads(threads), drives=drives)
    full = shape + t.shape

    def get(name: str, q: str) -> NDArray[np.float64]:
        return np.asarray(out[f"{name}/{q}"]).reshape(full)

    result = {}
    for name in names:
        ld = (Loads(get(name, "Fx"), get(name, "Fy"), get(name, "Mz"), get(name, "M0"))
              if loads else None)
        taus = ((get(name, "tau1"), get(name, "tau2")) if drives is not None else (None, None))
        result[name] = Gradient(M1=get(name, "M1"), M2=get(name, "M2"), loads=ld,
                                tau1=taus[0], tau2=taus[1])
    return result
