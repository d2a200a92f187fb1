"""Drive trains: a gearbox and a motor at each joint (docs/theory.md §15).

A :class:`Drive` is given to the arm as ``Arm(..., drives=(d1, d2))``: ``d1`` drives OA at O
(its stator on the platform), ``d2`` drives AB at A (its stator on OA). Each rotor's spin
inertia enters the dynamics with its absolute rate, so a rotating or spinning-up platform and
the first bar's motion load the rotors too; :func:`rrplane.inverse_dynamics` then returns the
motor-side torques ``tau1``, ``tau2`` and the rotors' speeds ``w1``, ``w2`` beside the joint
torques ``M1``, ``M2`` (which include the rotors).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import Param, as_param, broadcast_shape, column, size
from ..errors import ParameterError

__all__ = ["DRIVE_FIELDS", "Drive"]

#: The parameters of one drive, in order; the core's columns and the messages name them with
#: the joint's number appended (``gear1``, ``rotor_inertia2``, ...).
DRIVE_FIELDS: tuple[str, ...] = ("gear", "rotor_inertia", "viscous", "coulomb", "efficiency",
                                 "torque_max", "speed_max", "torque_rms_max")


class Drive:
    """One joint's drive train: gearbox, motor rotor, friction, efficiency and limits.

    Parameters
    ----------
    gear : array_like
        Motor turns per joint turn, ``n > 0`` (default 1: a direct drive).
    rotor_inertia : array_like
        The rotor's spin inertia about its axis (kg m^2, >= 0). Its mass is part of the bars'
        masses, not added here.
    viscous : array_like
        Viscous friction at the motor (N m s/rad, >= 0), times the rotor's speed.
    coulomb : array_like
        Coulomb friction at the motor (N m, >= 0), times the sign of the rotor's speed.
    efficiency : array_like
        The gearbox's efficiency, in (0, 1]: the motor supplies ``x / efficiency`` when it
        delivers power and ``x * efficiency`` when the load drives it.
    torque_max : array_like
        Peak motor torque (N m, > 0; ``inf``: no limit).
    speed_max : array_like
        Peak rotor speed relative to the stator (rad/s, > 0; ``inf``: no limit).
    torque_rms_max : array_like
        RMS motor torque over the motion (N m, > 0; ``inf``: no limit).

    Raises
    ------
    ParameterError
        A non-positive or non-finite gear, a negative inertia or friction, an efficiency
        outside (0, 1] or a non-positive limit, named with the joint-free parameter name.
    """

    def __init__(self, gear: ArrayLike = 1.0, rotor_inertia: ArrayLike = 0.0,
                 viscous: ArrayLike = 0.0, coulomb: ArrayLike = 0.0,
                 efficiency: ArrayLike = 1.0, torque_max: ArrayLike = math.inf,
                 speed_max: ArrayLike = math.inf,
                 torque_rms_max: ArrayLike = math.inf) -> None:
        given = dict(gear=gear, rotor_inertia=rotor_inertia, viscous=viscous, coulomb=coulomb,
                     efficiency=efficiency, torque_max=torque_max, speed_max=speed_max,
                     torque_rms_max=torque_rms_max)
        self._params: dict[str, Param] = {k: as_param(k, v) for k, v in given.items()}
        shape = self.shape
        cols = {f"{k}1": column(v, shape) for k, v in self._params.items()}
        try:
            _core.validate(size(shape), drives=cols)
        except ParameterError as e:
            # The core names the joint's column (gear1); a lone Drive has no joint yet.
            name = e.name[:-1] if e.name and e.name.endswith("1") else e.name
            raise ParameterError(str(e).replace(f"{e.name} = ", f"{name} = ", 1), name=name,
                                 value=e.value, index=e.index, reason=e.reason) from None

    def params(self) -> dict[str, Param]:
        """The parameters by name.

        Returns
        -------
        dict
            ``gear``, ``rotor_inertia``, ... (each a float or a read-only array).
        """
        return dict(self._params)

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape of the drive's parameters."""
        return broadcast_shape(self._params)

    def __getattr__(self, name: str) -> Param:
        params = self.__dict__.get("_params", {})
        if name in params:
            return params[name]
        raise AttributeError(name)

    def __repr__(self) -> str:
        parts = ", ".join(f"{k}={v!r}" if isinstance(v, float) else f"{k}=<array {np.shape(v)}>"
                          for k, v in self._params.items())
        return f"Drive({parts})"


def as_drives(drives: object) -> tuple[Drive, Drive] | None:
    """The pair of drives of an :class:`rrplane.Arm` (None: no drive trains).

    Raises
    ------
    ParameterError
        ``drives`` is not None nor a pair of :class:`Drive`.
    """
    if drives is None:
        return None
    pair: tuple[Any, ...] = ()
    if isinstance(drives, (Mapping, set, frozenset)):  # read by its keys, or in no fixed order
        raise ParameterError(f"drives = {drives!r}: expected a pair (Drive, Drive) as a tuple "
                             f"or list, not a {type(drives).__name__}", name="drives",
                             value=drives)
    if isinstance(drives, Iterable) and not isinstance(drives, (str, bytes)):
        pair = tuple(drives)
    if len(pair) != 2:
        raise ParameterError(f"drives = {drives!r}: expected a pair (Drive, Drive)",
                             name="drives", value=drives)
    d1, d2 = pair
    for i, d in enumerate((d1, d2)):
        if not isinstance(d, Drive):
            raise ParameterError(f"drives[{i}] = {d!r}: expected an rrplane.Drive",
                                 name="drives", value=d)
    return d1, d2


def drive_params(drives: tuple[Drive, Drive]) -> dict[str, Param]:
    """The two drives' parameters by their column names (``gear1``, ..., ``torque_rms_max2``)."""
    return {f"{k}{i}": v for i, d in enumerate(drives, 1) for k, v in d.params().items()}


def drive_columns(drives: tuple[Drive, Drive], shape: tuple[int, ...]) -> dict[str, NDArray]:
    """The core's drive columns broadcast to the batch shape ``shape``."""
    return {k: column(v, shape) for k, v in drive_params(drives).items()}
