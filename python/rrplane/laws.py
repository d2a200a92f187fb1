"""Point-to-point motion laws: :class:`PointToPoint` (docs/theory.md §14).

Each joint moves from its start angle ``phi_i0`` by its amplitude ``A_i`` over ``duration``
along a normalized profile ``s(tau)``, ``tau = t / duration``: ``phi_i(t) = phi_i0 + A_i
s(tau)``. The profiles (their formulas, rates and accelerations) are evaluated in the core;
this module only names them, checks the parameters and hands them over.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._params import Param, as_param, as_times, broadcast_shape, columns, size
from ._small import columns_of_one, without_cache
from .errors import ParameterError
from .model import AMPLITUDE_CEILING, JointStates, _repr, _units_warning

#: The profiles' names, in the order of the core's codes (``_core.PROFILES``).
PROFILES: tuple[str, ...] = tuple(_core.PROFILES)
#: The trapezoid's default accelerating fraction.
DEFAULT_ACCEL_FRACTION = 1.0 / 3.0


def profile_codes(value: Any, name: str = "profile") -> Param:
    """The core's codes (indices in :data:`PROFILES`) of a profile name or an array of names.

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


@dataclass(frozen=True, eq=False)
class PointToPoint:
    """A point-to-point move along a normalized profile (docs/theory.md §14).

    ``phi_i(t) = phi_i0 + A_i s(t / duration)`` on ``0 <= t <= duration``; before ``t = 0``
    the arm holds its start pose and after ``duration`` its end pose (rates and accelerations
    zero). ``s`` is one of :data:`PROFILES`: ``"cycloidal"``, ``"harmonic"``, ``"poly345"``,
    ``"poly4567"``, ``"modified_trapezoid"``, ``"modified_sine"``, ``"trapezoidal"`` (constant
    acceleration over ``accel_fraction`` of the move, in (0, 1/2], then coasting, then the same
    deceleration).

    Parameters
    ----------
    A1, A2:
        Amplitudes (rad): the turn of OA and AB over the move.
    duration:
        Duration of the move (s), positive.
    profile:
        A profile name, or an array of names (broadcast with the other parameters).
    phi10, phi20:
        Start angles (rad, absolute from the platform's x axis).
    accel_fraction:
        The trapezoid's accelerating fraction, in (0, 1/2] (checked for every profile).

    Every numeric parameter is a float or an array; all broadcast to the batch shape S.
    """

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
        names = profile if isinstance(profile, str) else np.asarray(profile, dtype=str)
        object.__setattr__(self, "A1", as_param("A1", A1))
        object.__setattr__(self, "A2", as_param("A2", A2))
        object.__setattr__(self, "duration", as_param("duration", duration))
        object.__setattr__(self, "profile", names)
        object.__setattr__(self, "phi10", as_param("phi10", phi10))
        object.__setattr__(self, "phi20", as_param("phi20", phi20))
        object.__setattr__(self, "accel_fraction", as_param("accel_fraction", accel_fraction))
        shape = self.shape
        _core.validate(size(shape), motion=self.columns(shape))
        for name in ("A1", "A2"):
            a = np.asarray(getattr(self, name)).reshape(-1)
            big = np.flatnonzero(np.abs(a) > AMPLITUDE_CEILING)
            if big.size:
                v = float(a[big[0]])
                _units_warning(f"{name} = {v:g} rad ({v / (2 * math.pi):.3g} turns): angles are "
                               f"in radians: did you mean {math.radians(v):.6g} rad "
                               f"({v:g} degrees)?")

    def params(self) -> dict[str, Param]:
        """The parameters by name (``profile`` as the core's codes, see :func:`profile_codes`)."""
        return {"A1": self.A1, "A2": self.A2, "duration": self.duration,
                "profile": profile_codes(self.profile), "accel_fraction": self.accel_fraction,
                "phi10": self.phi10, "phi20": self.phi20}

    def columns(self, shape: tuple[int, ...]) -> _core.PointToPointColumns:
        """The core's columns of the law broadcast to the batch shape ``shape``."""
        if shape == ():  # one design: made once (the object is frozen)
            return columns_of_one(
                self, lambda: _core.PointToPointColumns(**columns(self.params(), ())))
        return _core.PointToPointColumns(**columns(self.params(), shape))

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape of the law's parameters."""
        return broadcast_shape(self.params())

    @property
    def period(self) -> Param:
        """Duration of the move (s): the same as ``duration`` (named as Cycloidal's)."""
        return self.duration

    def states(self, t: ArrayLike) -> JointStates:
        """Angles, rates and accelerations at the times ``t``, each of shape ``S + t.shape``."""
        t = as_times(t)
        shape = self.shape
        flat = _core.joint_states(size(shape), self.columns(shape), t)
        return JointStates(*(a.reshape(shape + t.shape) for a in flat))

    def __getstate__(self) -> dict[str, Any]:
        # Pickled and copied without the fast path's cached columns (rrplane._small).
        return without_cache(self.__dict__)

    def __repr__(self) -> str:
        return _repr(self, {**self.params(), "profile": self.profile})
