"""The accessors of rigid-body libraries: the mass matrix (:func:`mass_matrix`), the bias
forces (:func:`bias_forces`) and the energies (:func:`energy`), computed in the core
(docs/theory.md §16.4) and batched over designs and times like :func:`rrplane.kinematics`.

The generalized coordinates are the absolute angles ``phi1``, ``phi2`` (from the platform's
x axis), with the generalized forces ``Q1 = M1 - M2``, ``Q2 = M2`` of the virtual work (5):
``M(phi) phi'' + h(phi, phi', t) = Q``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import as_array, as_threads, shared_doc
from ..errors import ParameterError, ShapeError
from ..model import Arm, JointStates, Platform
from .inverse import Motion, _inputs

__all__ = ["Energy", "bias_forces", "energy", "mass_matrix"]


@dataclass(frozen=True, eq=False)
class Energy:
    """The arm's energies along a motion (see :func:`energy`).

    Parameters
    ----------
    t : numpy.ndarray
        The times (s), shape ``(nt,)``.
    kinetic : numpy.ndarray
        Kinetic energy in the inertial frame (J), shape ``S + t.shape``.
    potential : numpy.ndarray
        The field's potential in the platform frame, zero at O (J), shape ``S + t.shape``.
    jacobi : numpy.ndarray
        The Jacobi integral (J), shape ``S + t.shape``: constant in free motion on a platform
        turning at a constant rate (docs/theory.md §9.3).
    """

    t: NDArray[np.float64]
    kinetic: NDArray[np.float64]
    potential: NDArray[np.float64]
    jacobi: NDArray[np.float64]


def _platform(platform: Platform) -> None:
    if isinstance(platform, Platform) and platform.kind == "free":
        raise ParameterError("platform: a free platform's rate is a state, not a law; the "
                             "accessors need a prescribed platform (Platform.rotating, "
                             "Platform.spin_up, Platform.station, ...)", name="platform",
                             value=platform)


def _states(state: Any, t: ArrayLike | None) -> tuple[Motion, ArrayLike]:
    """A motion and its times from a law, joint states or a simulation result."""
    if hasattr(state, "phi1") and hasattr(state, "dphi1") and hasattr(state, "H"):
        # A SimulationResult: its angles and rates at its own times.
        if t is not None:
            raise ParameterError("t: a simulation result carries its own times; give t=None",
                                 name="t", value=t)
        z = np.zeros_like(state.phi1)
        return JointStates(state.phi1, state.phi2, state.dphi1, state.dphi2, z, z), state.t
    if t is None:
        raise ParameterError(f"t = None: the times are needed with state = {state!r}",
                             name="t", value=None)
    return state, t


def _run(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike,
         threads: int | None) -> tuple[dict[str, NDArray[np.float64]], tuple[int, ...],
                                       NDArray[np.float64]]:
    _platform(platform)
    if isinstance(arm, Arm) and getattr(arm, "drives", None) is not None:
        # the rotors' inertia and their share of h and of the energy are not in these yet:
        # refused rather than returned without them
        raise ParameterError("arm: the accessors do not include drive trains yet (docs/theory.md "
                             "§16.4); give the arm without drives=", name="drives",
                             value=arm.drives)
    n, shape, arm_c, plat_c, motion_c, tt = _inputs(arm, platform, motion, t)
    out = _core.dynamics_accessors((n, arm_c, plat_c, motion_c, tt), threads=as_threads(threads))
    full = shape + tt.shape
    return {k: v.reshape(full) for k, v in out.items()}, full, tt


def _run_along(arm: Arm, platform: Platform, state: Any, t: ArrayLike | None,
               threads: int | None) -> tuple[dict[str, NDArray[np.float64]], NDArray[np.float64]]:
    """The core's outputs along a motion or a simulation result (:func:`_states`), and the
    times they are at."""
    motion, tt = _states(state, t)
    out, _, times = _run(arm, platform, motion, tt, threads)
    return out, times


def _with_rotors(arm: Arm, platform: Platform, states: JointStates, t: NDArray[np.float64],
                 threads: int | None) -> NDArray[np.float64]:
    """The mass matrix with the drives' rotors (docs/theory.md §15.2): the derivatives of the
    generalized forces ``Q1 = M1 - M2``, ``Q2 = M2`` with respect to the accelerations, from
    the core's dual numbers (the torques are affine in the accelerations, so these are exact
    and hold whatever the rates and the platform, which is checked and then set at rest)."""
    from .inverse import inverse_dynamics

    _platform(platform)
    # on a platform at rest without field: the mass matrix does not depend on the platform,
    # and a central field's gradient would refuse the derivatives
    r = inverse_dynamics(arm, Platform(), states, t, wrt=("ddphi1", "ddphi2"), threads=threads)
    assert r.grad is not None  # asked for
    g1, g2 = r.grad["ddphi1"], r.grad["ddphi2"]
    m = np.empty(np.shape(g1.M1) + (2, 2))
    m[..., 0, 0] = g1.M1 - g1.M2
    m[..., 0, 1] = g2.M1 - g2.M2
    m[..., 1, 0] = g1.M2
    m[..., 1, 1] = g2.M2
    return m


#: The times and threads of the accessors along a motion (a ``shared_doc`` fragment).
_ACCESSOR_DOC: dict[str, str] = {
    "times": """
        t : array_like, optional
            1-D array of times (s); None with a simulation result.
        threads : int, optional
            Number of threads (default: all cores).
        """,
}


def mass_matrix(arm: Arm, platform: Platform, phi1: ArrayLike, phi2: ArrayLike, *,
                threads: int | None = None) -> NDArray[np.float64]:
    """The mass matrix of the absolute angles at the poses ``(phi1, phi2)``.

    ``M = [[A11, A12 cos(phi2 - phi1)], [A12 cos(phi2 - phi1), A22]]`` (kg m^2), symmetric and
    positive definite, with the coefficients of docs/theory.md §3.1: the inertia the
    generalized forces ``Q1 = M1 - M2``, ``Q2 = M2`` see (docs/theory.md §16.4). It does not
    depend on the platform, whose rate and field enter the bias forces only. With drives on
    the arm the rotors' constant mass matrix ``M_r`` of docs/theory.md §15.2 is included
    (computed as the derivatives of the generalized forces with respect to the
    accelerations, from the core).

    Parameters
    ----------
    arm : Arm
        The arm(s); array parameters broadcast to a batch shape S.
    platform : Platform
        The platform (checked; a prescribed platform is required).
    phi1, phi2 : array_like
        Absolute angles of OA and AB (rad), broadcast together to a shape P; the last axis of
        P (if any) is the sample axis, its leading axes broadcast with S.
    threads : int, optional
        Number of threads (default: all cores).

    Returns
    -------
    numpy.ndarray
        Shape ``broadcast(S, P[:-1]) + P[-1:] + (2, 2)`` (kg m^2); for scalar angles
        ``S + (2, 2)``.

    Raises
    ------
    ParameterError
        A bad design, or angles that are not finite or do not broadcast (ShapeError).
    """
    a1 = as_array("phi1", phi1)
    a2 = as_array("phi2", phi2)
    try:
        a1, a2 = np.broadcast_arrays(a1, a2)
    except ValueError:
        raise ShapeError(f"phi1, phi2: shapes {a1.shape} and {a2.shape} do not broadcast",
                         name="phi2", value=a2.shape) from None
    if a1.size == 0:
        raise ShapeError("phi1, phi2: no angles given (empty arrays)", name="phi1",
                         value=a1.shape)
    scalar = a1.ndim == 0
    a1, a2 = np.atleast_1d(a1), np.atleast_1d(a2)
    z = np.zeros(a1.shape)
    states = JointStates(a1, a2, z, z, z, z)
    times = np.arange(a1.shape[-1], dtype=np.float64)
    if isinstance(arm, Arm) and arm.drives is not None:
        m = _with_rotors(arm, platform, states, times, threads)
        return m[..., 0, :, :] if scalar else m
    out, full, _ = _run(arm, platform, states, times, threads)
    m = np.empty(full + (2, 2))
    m[..., 0, 0] = out["M11"]
    m[..., 0, 1] = m[..., 1, 0] = out["M12"]
    m[..., 1, 1] = out["M22"]
    return m[..., 0, :, :] if scalar else m


@shared_doc(**_ACCESSOR_DOC)
def bias_forces(arm: Arm, platform: Platform, state: Any, t: ArrayLike | None = None, *,
                threads: int | None = None) -> NDArray[np.float64]:
    """The bias forces ``h``: everything but the mass-matrix term, ``M(phi) phi'' + h = Q``.

    ``h`` is the generalized force (N m, for the absolute angles: ``Q1 = M1 - M2``,
    ``Q2 = M2``) the joints need with zero joint acceleration at the given angles and rates:
    the relative centrifugal terms, the transport, Coriolis, Euler (the platform's rate change
    ``W'`` at each time) and origin forces and the field, all with the sign of a required
    force (docs/theory.md §16.4). Pinocchio's ``rnea(q, v, 0)`` with the platform's joint
    prescribed gives the same, mapped to ``(M1, M2) = (h1 + h2, h2)``.

    Parameters
    ----------
    arm, platform : Arm, Platform
        The design(s); array parameters broadcast to a batch shape S.
    state : Cycloidal, PointToPoint, SplineLaw, JointStates or SimulationResult
        The joints' motion (its accelerations are ignored); a simulation result gives its
        angles and rates at its own times.
    {times}

    Returns
    -------
    numpy.ndarray
        Shape ``S + t.shape + (2,)``: ``h1``, ``h2`` (N m).

    Raises
    ------
    ParameterError
        A bad design, motion or time array; a free platform.
    """
    out, _ = _run_along(arm, platform, state, t, threads)
    return np.stack((out["h1"], out["h2"]), axis=-1)


@shared_doc(**_ACCESSOR_DOC)
def energy(arm: Arm, platform: Platform, state: Any, t: ArrayLike | None = None, *,
           threads: int | None = None) -> Energy:
    """Kinetic and potential energy and the Jacobi integral along a motion.

    The kinetic energy is the arm's in the inertial frame (bars and payload, with the
    platform's rate at each time: for a station it includes the orbital motion); the potential
    is the field's in the platform frame, ``-K1 g.e1 - K2 g.e2`` (zero at O), plus the
    gravity gradient's with a central field; the Jacobi integral ``H`` is that of
    docs/theory.md §9.3 (with the gradient's potential), conserved in free motion at a constant
    rate. Formulas: docs/theory.md §16.4.

    Parameters
    ----------
    arm, platform : Arm, Platform
        The design(s); array parameters broadcast to a batch shape S.
    state : Cycloidal, PointToPoint, SplineLaw, JointStates or SimulationResult
        The joints' motion; a simulation result gives its angles and rates at its own times.
    {times}

    Returns
    -------
    Energy
        ``kinetic``, ``potential``, ``jacobi`` (J), each of shape ``S + t.shape``.

    Raises
    ------
    ParameterError
        A bad design, motion or time array; a free platform.
    """
    out, times = _run_along(arm, platform, state, t, threads)
    return Energy(t=times, kinetic=out["T"], potential=out["V"], jacobi=out["H"])
