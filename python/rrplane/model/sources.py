"""Torque sources: what drives the arm in :func:`rrplane.simulate`, and a free platform's drive.

Each source is a description (a law to follow, sampled torques, gains), evaluated inside the
Rust core at every integrator stage (never a Python callback per step).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._params import (
    Default,
    Param,
    as_choice,
    as_flag,
    as_param,
    as_times,
    columns,
    renamed,
    renamed_keyword,
    shared_doc,
)
from ..errors import ParameterError
from .arm import Arm
from .motion import LAWS, Law
from .platform import Platform

#: The interpolations of :class:`SampledTorque` and :class:`PlatformTorque`.
INTERPOLATIONS: tuple[str, ...] = ("linear", "cubic")
#: Old name of :data:`INTERPOLATIONS`.
SAMPLED_KINDS = INTERPOLATIONS
#: ``interpolation``'s default (its identity tells a given ``interpolation=`` from the default).
_LINEAR = Default("linear")


class _Interpolated:
    """The deprecated ``kind`` attribute of the sampled sources (now ``interpolation``)."""

    interpolation: str

    @property
    def kind(self) -> str:
        """Deprecated spelling of :attr:`interpolation` (one release, with a DeprecationWarning)."""
        renamed(f"{type(self).__name__}.kind", f"{type(self).__name__}.interpolation")
        return self.interpolation


def _check_plan(motion: object, arm: object, platform: object) -> None:
    """The law and the optional planning arm and platform of Feedforward and Tracking."""
    if not isinstance(motion, LAWS):
        raise ParameterError(f"motion = {motion!r}: expected rrplane.Cycloidal, "
                             "rrplane.PointToPoint or rrplane.SplineLaw")
    if arm is not None and not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected None or an rrplane.Arm")
    if arm is not None and arm.drives is not None:
        # The plan's torques are the bars' (the core's feedforward and computed-torque model
        # have no rotors): planned for an arm with drives they would silently leave the
        # rotors' inertia out, so refused like a simulated arm with drives.
        raise ParameterError("arm: the planned torques do not include drive trains yet; give "
                             "the planning arm without drives= (or simulate the arm with "
                             "drives under a SampledTorque of inverse_dynamics' M1, M2)",
                             name="arm", value=arm.drives)
    if platform is not None and not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected None or an rrplane.Platform")


#: The interpolation of the sampled torque sources (a ``shared_doc`` fragment).
_SAMPLED_DOC: dict[str, str] = {
    "interpolation": """
        interpolation : {"linear", "cubic"}, optional
            The interpolation between samples.
        kind : str or None, optional
            Deprecated spelling of ``interpolation`` (one release, with a DeprecationWarning).
        """,
}


@dataclass(frozen=True, eq=False)
class Feedforward:
    """The inverse-dynamics torques of ``motion``, planned for ``arm`` and ``platform``.

    Leave ``arm`` or ``platform`` as None to plan for the simulated ones; give another to apply,
    say, torques planned for a fixed platform to an arm on a rotating one or on the station.

    Parameters
    ----------
    motion : Cycloidal
        The planned motion law.
    arm : Arm or None, optional
        The arm the torques are planned for (default: the simulated one).
    platform : Platform or None, optional
        The platform the torques are planned for (default: the simulated one).

    Raises
    ------
    ParameterError
        If ``motion`` is not a :class:`Cycloidal`, or ``arm`` / ``platform`` of the wrong type.
    """

    motion: Law
    arm: Arm | None = None
    platform: Platform | None = None

    def __post_init__(self) -> None:
        _check_plan(self.motion, self.arm, self.platform)


@shared_doc(**_SAMPLED_DOC)
@dataclass(frozen=True, eq=False)
class SampledTorque(_Interpolated):
    """Motor torques sampled at increasing times: ``M1``, ``M2`` of shape ``S + t.shape``.

    ``S`` may be empty: torques of shape ``t.shape`` are shared by every design.

    Interpolated linearly (``interpolation="cubic"``: cubic Hermite with Catmull-Rom slopes)
    and held constant outside the samples.

    Parameters
    ----------
    t : array_like
        Sample times (s), 1-D, finite and strictly increasing.
    M1, M2 : array_like
        Torques of the motors at O and at A (N m), shape ``t.shape`` or ``S + t.shape``.
    {interpolation}

    Raises
    ------
    ParameterError
        If the times are not increasing, a torque is not finite, or the last axis of a torque
        does not have ``t.size`` samples.
    """

    t: NDArray[np.float64]
    M1: NDArray[np.float64]
    M2: NDArray[np.float64]
    interpolation: str = "linear"

    def __init__(self, t: ArrayLike, M1: ArrayLike, M2: ArrayLike,  # noqa: N803
                 interpolation: str = _LINEAR, *, kind: str | None = None) -> None:
        interpolation = renamed_keyword("SampledTorque", "kind", "interpolation", kind,
                                        interpolation, _LINEAR)
        ts = as_times(t, "torque t", check=True)
        m1 = np.atleast_1d(as_param("M1", M1))
        m2 = np.atleast_1d(as_param("M2", M2))
        for name, m in (("M1", m1), ("M2", m2)):
            if m.shape[-1] != ts.size:
                raise ParameterError(
                    f"{name} has {m.shape[-1]} samples on its last axis, t has {ts.size}"
                )
        interpolation = as_choice("interpolation", interpolation, INTERPOLATIONS)
        for k, v in (("t", ts), ("M1", m1), ("M2", m2), ("interpolation", interpolation)):
            object.__setattr__(self, k, v)


@dataclass(frozen=True, eq=False)
class Tracking:
    """Computed-torque control about the reference ``motion``.

    The textbook law, ``M = Mhat(phi) (phi_ref'' + kd e' + kp e) + hhat(phi, phi', t)`` with
    ``e = phi_ref - phi`` (absolute angles): the motor torques (M1, M2) are the inverse dynamics
    of the controller's model at the actual state ``(phi, phi')`` and time, with the commanded
    acceleration ``a = phi_ref'' + kd e' + kp e``. ``Mhat`` is the model's mass matrix and
    ``hhat`` everything else (Coriolis-centrifugal, transport, Euler, origin and field terms,
    the gravity gradient of a central field). The model is ``arm`` and ``platform`` (default:
    the simulated ones); the simulated arm enters only through its state. With an exact model
    the error obeys ``e'' + kd e' + kp e = 0`` from any initial error.

    ``feedforward=False`` drops the reference acceleration from ``a``
    (``M = Mhat(phi) (kd e' + kp e) + hhat``, the model's compensation kept): with an exact
    model ``e'' + kd e' + kp e = phi_ref''``, a lag of about ``phi_ref'' / kp``.

    Parameters
    ----------
    motion : Cycloidal
        The reference law.
    kp, kd : float or array_like
        Proportional (1/s^2) and derivative (1/s) gains; arrays broadcast over the batch.
    feedforward : bool, optional
        Include ``phi_ref''`` in the commanded acceleration (default True).
    arm, platform : Arm or Platform or None, optional
        The controller's model (default: the simulated arm and platform).

    Raises
    ------
    ParameterError
        If a gain is not finite, or an argument is of the wrong type.
    """

    motion: Law
    kp: Param
    kd: Param
    feedforward: bool = True
    arm: Arm | None = None
    platform: Platform | None = None

    def __init__(
        self,
        motion: Law,
        kp: ArrayLike,
        kd: ArrayLike,
        feedforward: bool = True,
        *,
        arm: Arm | None = None,
        platform: Platform | None = None,
    ) -> None:
        _check_plan(motion, arm, platform)
        gains = {"kp": as_param("kp", kp), "kd": as_param("kd", kd)}
        for name, g in gains.items():  # the core's rule, at construction: where it is written
            bad = np.flatnonzero(~np.isfinite(np.asarray(g).reshape(-1)))
            if bad.size:
                raise ParameterError(f"{name} = {np.asarray(g).reshape(-1)[bad[0]]}"
                                     f"{f' (at index {bad[0]})' if np.ndim(g) else ''}: "
                                     "gains must be finite")
        for k, v in (("motion", motion), *gains.items(),
                     ("feedforward", as_flag("feedforward", feedforward)), ("arm", arm),
                     ("platform", platform)):
            object.__setattr__(self, k, v)


#: What drives the arm in :func:`simulate`: a torque source, or None for free motion.
TorqueSource = Feedforward | SampledTorque | Tracking | None


@shared_doc(**_SAMPLED_DOC)
@dataclass(frozen=True, eq=False)
class PlatformTorque(_Interpolated):
    """A torque about the axis applied to a free platform by its drive, sampled in time.

    Interpolated linearly (``interpolation="cubic"``: cubic Hermite with Catmull-Rom slopes)
    and held constant outside the samples; evaluated inside the core at every stage. A constant
    torque is given to :func:`simulate` as a number (or an array broadcast over the batch) instead.

    Parameters
    ----------
    t : array_like
        Strictly increasing sample times (s), 1-D.
    M0 : array_like
        The torque about the platform's axis (N m), shape ``t.shape`` or ``S + t.shape``.
    {interpolation}

    Raises
    ------
    ParameterError
        If ``t`` is not strictly increasing and finite, ``M0`` is not finite or its last axis
        does not match ``t``, or ``interpolation`` is unknown.
    """

    t: NDArray[np.float64]
    M0: NDArray[np.float64]
    interpolation: str = "linear"

    def __init__(self, t: ArrayLike, M0: ArrayLike, interpolation: str = _LINEAR,  # noqa: N803
                 *, kind: str | None = None) -> None:
        interpolation = renamed_keyword("PlatformTorque", "kind", "interpolation", kind,
                                        interpolation, _LINEAR)
        ts = as_times(t, "platform_torque t", check=True)
        m0 = np.atleast_1d(as_param("M0", M0))
        if m0.shape[-1] != ts.size:
            raise ParameterError(f"M0 has {m0.shape[-1]} samples on its last axis, t has "
                                 f"{ts.size}")
        bad = np.flatnonzero(~np.isfinite(m0.reshape(-1)))
        if bad.size:
            raise ParameterError(f"M0 = {m0.reshape(-1)[bad[0]]} (at flat index {bad[0]}): "
                                 "platform torques must be finite")
        for k, v in (("t", ts), ("M0", m0), ("interpolation",
                     as_choice("interpolation", interpolation, INTERPOLATIONS))):
            object.__setattr__(self, k, v)


def _drive(platform_torque: ArrayLike | PlatformTorque | None, platform: Platform,
           shape: tuple[int, ...]) -> dict[str, Any]:
    """The binding's keywords of a free platform's drive, broadcast to the batch ``shape``."""
    if platform_torque is None:
        return {}
    if platform.kind != "free":
        raise ParameterError(f"platform_torque: only a free platform (Platform.free) takes a "
                             f"platform torque; this platform is {platform.kind!r} (its rate is "
                             "prescribed)")
    if isinstance(platform_torque, PlatformTorque):
        m0 = platform_torque.M0
        flat = (np.ascontiguousarray(m0) if m0.ndim == 1 else np.ascontiguousarray(
            np.broadcast_to(m0, shape + (platform_torque.t.size,))).reshape(-1))
        return {"platform_torque": flat, "platform_torque_t": platform_torque.t,
                "platform_torque_cubic": platform_torque.interpolation == "cubic"}
    value = as_param("platform_torque", platform_torque)
    bad = np.flatnonzero(~np.isfinite(np.asarray(value).reshape(-1)))
    if bad.size:
        raise ParameterError(f"platform_torque = {np.asarray(value).reshape(-1)[bad[0]]}: must "
                             "be finite")
    return {"platform_torque": columns({"platform_torque": value}, shape)["platform_torque"]}


def _drive_shape(platform_torque: ArrayLike | PlatformTorque | None) -> dict[str, Any]:
    """The drive's leading axes, for broadcasting with the other parameters."""
    if platform_torque is None:
        return {}
    if isinstance(platform_torque, PlatformTorque):
        return {"platform_torque M0 (leading axes)": np.empty(platform_torque.M0.shape[:-1])}
    return {"platform_torque": as_param("platform_torque", platform_torque)}


