"""The arm: two bars OA and AB with their lengths, masses, centres, inertias and payload."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import Param, as_param, broadcast_shape, size
from ._cache import ModelObject, takes_fast


@dataclass(frozen=True, eq=False, repr=False)
class Arm(ModelObject):
    """Two bars OA (1) and AB (2): lengths (m), masses (kg), centres and inertias.

    ``c1``, ``c2`` are the distances of the centres of mass from the hinges O and A (default:
    homogeneous bar, ``l/2``); ``J1``, ``J2`` the inertias about the centres of mass (default
    ``m l^2 / 12``); ``payload`` is a point mass at B (kg, default 0), a load in the gripper.
    Every parameter is a number or an array; they broadcast to the arm's batch shape.

    Parameters
    ----------
    l1, l2 : float or array_like
        Lengths of OA and AB (m), positive.
    m1, m2 : float or array_like
        Masses of OA and AB (kg), positive.
    c1, c2 : float or array_like or None, optional
        Distances of the centres of mass from O and from A (m), in ``(0, l]`` (default
        ``l/2``).
    J1, J2 : float or array_like or None, optional
        Inertias about the centres of mass (kg m^2), non-negative (default ``m l^2 / 12``).
    payload : float or array_like or None, optional
        Point mass at B (kg), non-negative (default 0).
    drives : tuple of two Drive, optional
        The drive trains at O and A (:class:`rrplane.Drive`, docs/theory.md §15; default None:
        ideal direct drives without rotors): the rotors' inertias join the dynamics and
        inverse dynamics returns the motor-side torques and rotor speeds.

    Raises
    ------
    ParameterError
        If a value is outside its domain or not a number (docs/theory.md §3.1).
    """

    COLUMNS: ClassVar[Callable[..., Any]] = _core.ArmColumns

    l1: Param
    l2: Param
    m1: Param
    m2: Param
    c1: Param | None = None
    c2: Param | None = None
    J1: Param | None = None
    J2: Param | None = None
    payload: Param | None = None
    drives: Any = None

    def __init__(
        self,
        l1: ArrayLike,
        l2: ArrayLike,
        m1: ArrayLike,
        m2: ArrayLike,
        *,
        c1: ArrayLike | None = None,
        c2: ArrayLike | None = None,
        J1: ArrayLike | None = None,  # noqa: N803 (the paper's symbol)
        J2: ArrayLike | None = None,  # noqa: N803
        payload: ArrayLike | None = None,
        drives: Any = None,
    ) -> None:
        from .drive import as_drives, drive_params  # noqa: PLC0415

        object.__setattr__(self, "drives", as_drives(drives))
        given = dict(l1=l1, l2=l2, m1=m1, m2=m2, c1=c1, c2=c2, J1=J1, J2=J2, payload=payload)
        for name, value in given.items():
            optional = name not in ("l1", "l2", "m1", "m2")  # None: the homogeneous default
            object.__setattr__(self, name, None if value is None and optional
                               else as_param(name, cast(ArrayLike, value)))
        shape = self.shape
        _core.validate(size(shape), arm=self.columns(shape))
        if self.drives is not None:
            broadcast_shape({**self.params(), **drive_params(self.drives)})

    def params(self) -> dict[str, Param | None]:
        """The parameters by name.

        Returns
        -------
        dict of str to float or numpy.ndarray or None
            ``l1 l2 m1 m2 c1 c2 J1 J2 payload``; None is the homogeneous default.
        """
        names = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")
        return {k: getattr(self, k) for k in names}


def resolved(arm: Arm) -> dict[str, NDArray[np.float64]]:
    """The arm's nine parameters with the defaults filled in, by the core's rule.

    A centre left None is ``l / 2``, an inertia ``m * l * l / 12`` (homogeneous bar), the
    payload 0 (crates/rrcore/src/model/arm.rs, ``Arm::homogeneous``): the one place in the
    Python package that spells the defaults out.

    Parameters
    ----------
    arm : Arm
        The arm.

    Returns
    -------
    dict of str to numpy.ndarray
        ``l1 l2 m1 m2 c1 c2 J1 J2 payload``, each float64 of its own shape (not broadcast).
    """
    v = {k: np.asarray(p, dtype=float) for k, p in arm.params().items() if p is not None}
    for i in "12":
        length, m = v["l" + i], v["m" + i]
        v.setdefault("c" + i, 0.5 * length)
        v.setdefault("J" + i, m * length * length / 12.0)
    v.setdefault("payload", np.asarray(0.0))
    return {k: v[k] for k in arm.params()}


# The fast paths take an arm without drive trains (their terms are the general path's).
takes_fast(Arm, lambda arm: arm.drives is None)
