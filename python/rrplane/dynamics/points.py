"""Kinematics: where the arm's points are, and how fast they move, seen from the platform or
from the inertial frame (:func:`kinematics`).

The positions, velocities and accelerations of the hinge A, the tip B and the bars' centres
C1, C2 are computed in the core (docs/theory.md §6.1; the platform angle of §4.3).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import FRAMES, Default, as_choice, as_threads, renamed, renamed_keyword
from ..errors import ParameterError
from ..model import Arm, Cycloidal, Platform
from .inverse import Motion, _inputs

__all__ = ["POINTS", "Kinematics", "PointKinematics", "kinematics"]

#: The points of :class:`Kinematics`: hinge A, tip B, centres C1 (of OA) and C2 (of AB).
POINTS: tuple[str, ...] = ("A", "B", "C1", "C2")


@dataclass(frozen=True, eq=False)
class PointKinematics:
    """One point's position (m), velocity (m/s) and acceleration (m/s^2) over time.

    Parameters
    ----------
    x, y : numpy.ndarray
        Coordinates (m), shape ``S + t.shape``.
    vx, vy : numpy.ndarray
        Velocity (m/s), shape ``S + t.shape``.
    ax, ay : numpy.ndarray
        Acceleration (m/s^2), shape ``S + t.shape``.
    """

    x: NDArray[np.float64]
    y: NDArray[np.float64]
    vx: NDArray[np.float64]
    vy: NDArray[np.float64]
    ax: NDArray[np.float64]
    ay: NDArray[np.float64]

    @property
    def position(self) -> NDArray[np.float64]:
        """``(x, y)`` stacked on a last axis of 2 (m)."""
        return np.stack((self.x, self.y), axis=-1)


@dataclass(frozen=True, eq=False)
class Kinematics:
    """The arm's points over time (see :func:`kinematics`).

    Parameters
    ----------
    t : numpy.ndarray
        The times (s), shape ``(nt,)``.
    axes : str
        The axes the points are given in, ``"platform"`` or ``"inertial"`` (see
        :func:`kinematics`).
    theta : numpy.ndarray
        The platform's angle (rad, 0 at t = 0), shape ``S + t.shape``.
    A, B : PointKinematics
        The hinge A and the tip B.
    C1, C2 : PointKinematics
        The centres of mass of OA and AB.
    """

    t: NDArray[np.float64]
    axes: str
    theta: NDArray[np.float64]
    A: PointKinematics
    B: PointKinematics
    C1: PointKinematics
    C2: PointKinematics

    @property
    def frame(self) -> str:
        """Deprecated spelling of :attr:`axes` (one release, with a DeprecationWarning)."""
        renamed("Kinematics.frame", "Kinematics.axes")
        return self.axes

    def point(self, name: str) -> PointKinematics:
        """One point by its name.

        Parameters
        ----------
        name : str
            One of :data:`POINTS`.

        Returns
        -------
        PointKinematics
            The point.

        Raises
        ------
        ParameterError
            For a name not in :data:`POINTS`.
        """
        return cast(PointKinematics, getattr(self, as_choice("point", name, POINTS)))


#: ``axes``'s default (its identity tells a given ``axes=`` from the default).
_PLATFORM: Literal["platform", "inertial"] = Default("platform")  # type: ignore[assignment]


def kinematics(
    arm: Arm,
    platform: Platform,
    motion: Motion,
    t: ArrayLike,
    *,
    axes: Literal["platform", "inertial"] = _PLATFORM,
    threads: int | None = None,
    frame: str | None = None,
) -> Kinematics:
    """Positions, velocities and accelerations of A, B, C1 and C2 along ``motion``.

    Parameters
    ----------
    arm, platform : Arm, Platform
        The design(s); array parameters broadcast to a batch shape S.
    motion : Cycloidal, PointToPoint, SplineLaw or JointStates
        The joints' motion.
    t : array_like
        1-D array of times (s).
    axes : {"platform", "inertial"}
        ``"platform"``: coordinates relative to O in the platform's axes, velocities and
        accelerations as an observer on the platform sees them (the relative motion).
        ``"inertial"``: coordinates from the rotation axis in axes fixed in space (those of the
        platform at its angle 0), absolute velocities and accelerations.
    threads : int, optional
        Number of threads (default: all cores). Results do not depend on it.
    frame : str or None, optional
        Deprecated spelling of ``axes`` (one release, with a DeprecationWarning).

    Returns
    -------
    Kinematics
        ``A``, ``B``, ``C1``, ``C2`` (each with ``x, y`` in m, ``vx, vy`` in m/s, ``ax, ay`` in
        m/s^2, of shape ``S + t.shape``) and the platform angle ``theta`` (rad).

    Raises
    ------
    ParameterError
        A bad design, motion, time array or axes.
    """
    axes = cast(Literal["platform", "inertial"], as_choice(
        "axes", renamed_keyword("kinematics", "frame", "axes", frame, axes, _PLATFORM), FRAMES))
    free_theta = None
    if isinstance(platform, Platform) and platform.kind == "free":
        free_theta = _free_theta(arm, platform, motion, t, axes, threads)
    n, shape, arm_c, plat_c, motion_c, t = _inputs(arm, platform, motion, t)
    out = _core.kinematics((n, arm_c, plat_c, motion_c, t), frame=axes,
                           threads=as_threads(threads))
    full = shape + t.shape

    def point(name: str) -> PointKinematics:
        return PointKinematics(*(out[f"{name}.{q}"].reshape(full)
                                 for q in ("x", "y", "vx", "vy", "ax", "ay")))

    theta = out["theta"].reshape(full) if free_theta is None else free_theta
    return Kinematics(t=t, axes=axes, theta=theta,
                      A=point("A"), B=point("B"), C1=point("C1"), C2=point("C2"))


def _free_theta(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike, axes: str,
                threads: int | None) -> NDArray[np.float64]:
    """A free platform's angle along ``motion``: the core's per-sample platform state is the
    prescribed one (the initial rate held), which a free platform does not keep, so the angle
    comes from the free inverse dynamics (the rate integrated under the arm's reaction)."""
    from .inverse import inverse_dynamics

    if axes != "platform":
        raise ParameterError(f"axes = {axes!r}: on a free platform the kinematics are given "
                             "in the platform's axes only (the inertial positions need the "
                             "platform's rate, which the arm's motion changes: use "
                             "simulate(...) or inverse_dynamics(...), whose theta and omega "
                             "are the free platform's)")
    if not isinstance(motion, Cycloidal):
        raise ParameterError(f"motion = {motion!r}: on a free platform the kinematics need a "
                             "cycloidal law (rrplane.Cycloidal), whose platform angle is "
                             "integrated (PointToPoint and SplineLaw moves not yet); for "
                             "other motions use a prescribed platform (the relative kinematics "
                             "do not depend on it)")
    res = inverse_dynamics(arm, platform, motion, t, threads=threads)
    assert res.theta is not None  # a free platform's result always has it
    return np.asarray(res.theta, dtype=np.float64)
