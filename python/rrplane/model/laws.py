"""The joints' motion laws (docs/theory.md §5 and §14): the paper's :class:`Cycloidal` and the
point-to-point moves of :class:`PointToPoint`.

:class:`Cycloidal` is the paper's law (1)-(2) from a start pose, continuing past one period as
the paper's formula does. :class:`PointToPoint` moves each joint from its start angle
``phi_i0`` by its amplitude ``A_i`` over ``duration`` along a normalized profile ``s(tau)``,
``tau = t / duration``: ``phi_i(t) = phi_i0 + A_i s(tau)``, and holds its end pose after. The
laws (their formulas, rates and accelerations) are evaluated in the core; this module only
names them, checks the parameters and hands them over.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import Param, as_param, as_times, size
from ..errors import ParameterError
from ..parameters import DEFAULT_ACCEL_FRACTION, PROFILES
from ._cache import ModelObject, takes_fast
from ._checks import units_warning
from .states import JointStates

#: Amplitudes of a motion law beyond two turns (rad) are taken for degrees (UnitsWarning).
AMPLITUDE_CEILING = 4 * math.pi


def warn_if_degrees(law: Any) -> None:
    """Warn (:class:`rrplane.UnitsWarning`) when an amplitude looks like degrees.

    An amplitude beyond :data:`AMPLITUDE_CEILING` (two turns) is most likely an angle in
    degrees; the warning points at the caller of the law's constructor.
    """
    for name in ("A1", "A2"):
        a = np.asarray(getattr(law, name)).reshape(-1)
        big = np.flatnonzero(np.abs(a) > AMPLITUDE_CEILING)
        if big.size:
            v = float(a[big[0]])
            # depth 4: this helper, units_warning's own frame, the constructor, its caller
            units_warning(f"{name} = {v:g} rad ({v / (2 * math.pi):.3g} turns): angles are in "
                          f"radians: did you mean {math.radians(v):.6g} rad ({v:g} degrees)?",
                          stacklevel=4)


def set_law(law: ModelObject, **fields: Any) -> None:
    """Set a frozen law's fields (each converted and checked already, in the order given), then
    check them together in the core.

    Parameters
    ----------
    law : Cycloidal, PointToPoint or SplineLaw
        The law being constructed.
    **fields
        Its fields by name.

    Raises
    ------
    ParameterError
        If the core rejects the fields together (a non-positive duration, ...).
    """
    for name, value in fields.items():
        object.__setattr__(law, name, value)
    shape = law.shape
    _core.validate(size(shape), motion=law.columns(shape))


# The ``states`` method of every motion law (``states = law_states`` in Cycloidal, PointToPoint
# and SplineLaw): the core evaluates the law from its columns.
def law_states(self: ModelObject, t: ArrayLike) -> JointStates:
    """Angles, rates and accelerations at the given times.

    Parameters
    ----------
    t : array_like
        1-D array of times (s).

    Returns
    -------
    JointStates
        Each array of shape ``S + t.shape`` (rad, rad/s, rad/s^2).
    """
    t = as_times(t)
    shape = self.shape
    flat = _core.joint_states(size(shape), self.columns(shape), t)
    return JointStates(*(a.reshape(shape + t.shape) for a in flat))


@dataclass(frozen=True, eq=False, repr=False)
class Cycloidal(ModelObject):
    """The paper's motion law, its equations (1)-(2), from a start pose.

    ``phi_i(t) = phi_i0 + A_i omega0/(2 pi) (t - sin(omega0 t)/omega0)``: each bar turns from
    its start angle ``phi_i0`` (rad, default 0) by ``A_i`` (rad) over one period
    ``2 pi / omega0`` (s), at rest at both ends, and keeps going past one period as the
    paper's formula does (:class:`rrplane.PointToPoint` holds its end pose instead). An
    amplitude beyond two turns (``|A_i| > 4 pi``, e.g. ``A1=90``) warns that it looks like
    degrees (:class:`rrplane.UnitsWarning`).

    Parameters
    ----------
    A1, A2 : float or array_like
        Amplitudes of OA and AB (rad).
    omega0 : float or array_like
        The law's frequency (rad/s), positive.
    phi10, phi20 : float or array_like, optional
        Start angles of OA and AB (rad).

    Raises
    ------
    ParameterError
        If a value is not finite or ``omega0`` is not positive.
    """

    COLUMNS: ClassVar[Callable[..., Any]] = _core.LawColumns

    A1: Param
    A2: Param
    omega0: Param
    phi10: Param
    phi20: Param

    def __init__(self, A1: ArrayLike, A2: ArrayLike, omega0: ArrayLike, *,  # noqa: N803
                 phi10: ArrayLike = 0.0, phi20: ArrayLike = 0.0) -> None:
        set_law(self, A1=as_param("A1", A1), A2=as_param("A2", A2),
                omega0=as_param("omega0", omega0), phi10=as_param("phi10", phi10),
                phi20=as_param("phi20", phi20))
        warn_if_degrees(self)

    def params(self) -> dict[str, Param]:
        """The parameters by name.

        Returns
        -------
        dict of str to float or numpy.ndarray
            ``A1 A2 omega0 phi10 phi20``.
        """
        return {"A1": self.A1, "A2": self.A2, "omega0": self.omega0, "phi10": self.phi10,
                "phi20": self.phi20}

    @property
    def period(self) -> Param:
        """Duration of the motion, ``2 pi / omega0`` (s)."""
        return 2.0 * math.pi / self.omega0

    states = law_states


def profile_codes(value: Any, name: str = "profile") -> Param:
    """The core's codes (indices in :data:`PROFILES`) of a profile name or an array of names.

    Parameters
    ----------
    value : str or array_like of str
        A profile name or an array of names.
    name : str, optional
        The parameter's name in error messages.

    Returns
    -------
    float or numpy.ndarray
        The codes, of the shape of ``value``.

    Raises
    ------
    ParameterError
        For anything but known names; the message lists the known ones.
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):  # a ragged list, an object numpy cannot read
        arr = np.empty(0)
    if arr.dtype.kind not in "UO" or arr.size == 0:
        raise ParameterError(f"{name} = {value!r}: expected a profile name (one of "
                             f"{', '.join(PROFILES)})")
    codes = np.empty(arr.shape, dtype=np.float64)
    for i, v in np.ndenumerate(arr):
        v = v.item() if isinstance(v, np.generic) else v  # 'cubic', not np.str_('cubic')
        if not isinstance(v, str) or v not in PROFILES:
            raise ParameterError(f"{name} = {v!r}: unknown profile; known: "
                                 f"{', '.join(PROFILES)}")
        codes[i] = PROFILES.index(v)
    return float(codes) if codes.ndim == 0 else codes


@dataclass(frozen=True, eq=False, repr=False)
class PointToPoint(ModelObject):
    """A point-to-point move along a normalized profile (docs/theory.md §14).

    ``phi_i(t) = phi_i0 + A_i s(t / duration)`` on ``0 <= t <= duration``; before ``t = 0``
    the arm holds its start pose and after ``duration`` its end pose (rates and accelerations
    zero). ``s`` is one of :data:`PROFILES`: ``"cycloidal"``, ``"harmonic"``, ``"poly345"``,
    ``"poly4567"``, ``"modified_trapezoid"``, ``"modified_sine"``, ``"trapezoidal"`` (constant
    acceleration over ``accel_fraction`` of the move, in (0, 1/2], then coasting, then the same
    deceleration).

    Parameters
    ----------
    A1, A2 : float or array_like
        Amplitudes (rad): the turn of OA and AB over the move.
    duration : float or array_like
        Duration of the move (s), positive.
    profile : str or array_like of str, optional
        A profile name, or an array of names (broadcast with the other parameters).
    phi10, phi20 : float or array_like, optional
        Start angles (rad, absolute from the platform's x axis).
    accel_fraction : float or array_like, optional
        The trapezoid's accelerating fraction, in (0, 1/2] (checked for every profile).

    Raises
    ------
    ParameterError
        If a value is not finite, ``duration`` is not positive, ``accel_fraction`` is outside
        (0, 1/2] or a profile name is unknown (the message lists the known ones).

    Notes
    -----
    Every numeric parameter is a float or an array; all broadcast to the batch shape S.
    """

    COLUMNS: ClassVar[Callable[..., Any]] = _core.PointToPointColumns

    A1: Param
    A2: Param
    duration: Param
    profile: str | NDArray[np.str_]
    phi10: Param
    phi20: Param
    accel_fraction: Param

    def __init__(self, A1: ArrayLike, A2: ArrayLike, duration: ArrayLike, *,  # noqa: N803
                 profile: str | ArrayLike = "cycloidal", phi10: ArrayLike = 0.0,
                 phi20: ArrayLike = 0.0,
                 accel_fraction: ArrayLike = DEFAULT_ACCEL_FRACTION) -> None:
        profile_codes(profile)
        # The law's own copy, read-only (the law is frozen, and one design's columns are
        # cached): never the caller's array, whose later writes would change the profile the
        # law shows but not the torques of its cached columns. One name (a 0-d array too) is
        # held as a str, as as_param holds a 0-d number as a float.
        names: str | NDArray[np.str_]
        if isinstance(profile, str):
            names = profile
        else:
            names = np.array(profile, dtype=str)
            if names.ndim == 0:
                names = str(names[()])
            else:
                names.setflags(write=False)
        set_law(self, A1=as_param("A1", A1), A2=as_param("A2", A2),
                duration=as_param("duration", duration), profile=names,
                phi10=as_param("phi10", phi10), phi20=as_param("phi20", phi20),
                accel_fraction=as_param("accel_fraction", accel_fraction))
        warn_if_degrees(self)

    def params(self) -> dict[str, Param]:
        """The parameters by name.

        Returns
        -------
        dict of str to float or numpy.ndarray
            ``A1 A2 duration profile accel_fraction phi10 phi20``, ``profile`` as the core's
            integer codes (see :func:`profile_codes`).
        """
        return {"A1": self.A1, "A2": self.A2, "duration": self.duration,
                "profile": profile_codes(self.profile), "accel_fraction": self.accel_fraction,
                "phi10": self.phi10, "phi20": self.phi20}

    @property
    def period(self) -> Param:
        """Duration of the move (s): the same as ``duration`` (named as Cycloidal's)."""
        return self.duration

    states = law_states

    def _shown(self) -> dict[str, Any]:
        return {**self.params(), "profile": self.profile}


takes_fast(Cycloidal)
takes_fast(PointToPoint)
