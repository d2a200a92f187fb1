"""The arm: two bars OA and AB with their lengths, masses, centres, inertias and payload."""

from __future__ import annotations

import os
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

    def to_urdf(self, path: str | os.PathLike[str] | None = None, *,
                name: str = "rrplane_arm") -> str:
        """The arm as a URDF robot: two revolute joints about z, its masses, centres, payload.

        Joint ``O`` (continuous, about +z at the origin of the fixed link ``platform``) turns
        link ``OA``; joint ``A`` (about +z at ``(l1, 0, 0)`` in OA's frame) turns ``AB``; link
        ``B``, fixed at ``(l2, 0, 0)`` on AB, is the payload (mass 0 without one). Each bar's
        inertial is its centre of mass ``(c, 0, 0)`` with ``izz = J`` and ``ixx = iyy = J/2``
        (a lamina in the xy plane: a valid 3-D inertia; planar motion sees ``izz`` only). The
        joint coordinates are ``q1 = phi1`` and ``q2 = phi2 - phi1``, so the joint torques are
        ``M1``, ``M2`` (Pinocchio's ``rnea`` gives rrplane's fixed-platform torques; a
        continuous joint's configuration there is ``(cos q, sin q)``). URDF has no gravity:
        give the tool the platform's in-plane field ``(gx, gy, 0)``. Defaults are
        written as their values; floats with ``repr``, so :meth:`from_urdf` reads every
        parameter back exactly.

        Parameters
        ----------
        path : str or os.PathLike or None, optional
            Also write the text to this file (atomically: complete or absent).
        name : str, optional
            The robot's name.

        Returns
        -------
        str
            The URDF document.

        Raises
        ------
        ParameterError
            If the arm is a batch of more than one design (the message names its shape), or
            has drive trains: URDF has no rotor inertia (armature) or gearbox; export
            ``dataclasses.replace(arm, drives=None)`` or use :meth:`to_mjcf`.
        OSError
            If ``path`` cannot be written.
        """
        from .interchange import to_urdf  # noqa: PLC0415

        return to_urdf(resolved(self), self.drives, path, name=name)

    def to_mjcf(self, path: str | os.PathLike[str] | None = None, *, name: str = "rrplane_arm",
                platform: Any = None) -> str:
        """The arm as a MuJoCo MJCF model: two hinges about z, the masses, payload and rotors.

        The bodies are :meth:`to_urdf`'s: ``OA`` with hinge ``O`` at the origin, ``AB`` with
        hinge ``A`` at ``(l1, 0, 0)``, body ``B`` fixed at ``(l2, 0, 0)`` with the payload;
        inertials at ``(c, 0, 0)`` with ``diaginertia = (izz/2, izz/2, izz)``. Capsule geoms
        show the bars and take no part (no contact, no mass); joints have no damping; the
        integrator is RK4. ``qfrc_inverse`` of ``mj_inverse`` is then ``(M1, M2)``.

        Drive trains (docs/theory.md §15) become exact terms on a platform at rest: the
        rotors' energy ``Jr1 (n1 q1')^2/2 + Jr2 (q1' + n2 q2')^2/2`` is the armature
        ``Jr1 n1^2 + Jr2 (1 - n2)`` of ``O`` and ``Jr2 n2 (n2 - 1)`` of ``A``, plus ``Jr2 n2``
        on AB's izz (where O's armature would be negative, OA's izz takes it). The gears and
        the drives' limits are not written otherwise (they do not change the joint torques).
        On a turning platform the rotors would also see its rate, which MJCF's fixed world has
        no place for.

        Parameters
        ----------
        path : str or os.PathLike or None, optional
            Also write the text to this file (atomically: complete or absent).
        name : str, optional
            The model's name.
        platform : Platform or None, optional
            A platform at rest (``omega = omega_dot = central_mu = 0``, not free), e.g.
            ``Platform(gravity=(0, -9.81))``: its in-plane gravity is written as
            ``<option gravity="gx gy 0">``. None: no gravity.

        Returns
        -------
        str
            The MJCF document.

        Raises
        ------
        ParameterError
            If the arm (or a drive, or the platform) is a batch of more than one design; if a
            drive has viscous or Coulomb friction or an efficiency below 1 (they act at the
            motor, through the gear, and change only the motor-side torques: MJCF's joint
            damping and friction would enter the dynamics); if ``gear2 < 1`` with a rotor (a
            negative armature) or joint O's share ``Jr1 n1^2 + Jr2 (1 - n2)`` is negative and
            leaves OA without a positive izz; if a mass or inertia is not above MuJoCo's floor
            (1e-15, e.g. ``J1 = 0``); if the platform turns, is free or has a central field.
        OSError
            If ``path`` cannot be written.
        """
        from .interchange import to_mjcf  # noqa: PLC0415

        return to_mjcf(resolved(self), self.drives, path, name=name, platform=platform)

    @classmethod
    def from_urdf(cls, text_or_path: str | os.PathLike[str]) -> Arm:
        """The arm of a URDF's planar two-revolute chain, as :meth:`to_urdf` writes it.

        The chain: a fixed root link; two revolute or continuous joints (any names) about +z
        with origins without rotation, the first at the root's origin, the second at
        ``(l1, 0, 0)`` on bar 1; each bar's centre of mass on its x axis, ``(c, 0, 0)``, its
        ``izz`` taken as ``J`` (``ixx``, ``iyy`` and the products are not seen by planar
        motion and are ignored); and a fixed tip link at ``(l2, 0, 0)`` on bar 2, whose mass
        (at its origin, none: 0) is the payload. Every value is read explicitly (a default
        becomes its value).

        Parameters
        ----------
        text_or_path : str or os.PathLike
            URDF text (a string starting with ``<``) or the path of a URDF file.

        Returns
        -------
        Arm
            The arm, without drive trains.

        Raises
        ------
        ParameterError
            If the document is not well-formed XML or not that chain (a prismatic or third
            moving joint, a joint or centre off the x axis, a tilted axis, an origin with a
            rotation, joint damping or friction, no tip link, ...): the message says what was
            found and where; or if a value read is outside the arm's domain.
        OSError
            If the file cannot be read.
        """
        from .interchange import from_urdf  # noqa: PLC0415

        return from_urdf(text_or_path, cls)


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
