"""The regressor and identification: the motor torques are linear in the arm's inertial
parameters, ``M = Y pi`` (docs/theory.md §17).

:func:`regressor` returns ``Y`` for a motion on a platform (computed in the core), with the
base parameters ``pi = (A11, A22, K1, K2)`` (:data:`BASE_NAMES`, :func:`base_parameters`);
:func:`identify` estimates ``pi`` from measured torques by least squares, with its covariance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import as_array, as_real, as_threads
from ..dynamics.inverse import Motion, _inputs
from ..errors import NonFiniteError, ParameterError, ShapeError
from ..model import Arm, Platform
from ..model.arm import resolved

__all__ = ["BASE_NAMES", "Identification", "Regressor", "base_parameters", "identify",
           "regressor"]

#: Names of the base inertial parameters, the columns of the regressor (docs/theory.md §17):
#: ``A11`` and ``A22`` (kg m^2), ``K1`` and ``K2`` (kg m).
BASE_NAMES: tuple[str, ...] = tuple(_core.BASE_NAMES)


@dataclass(frozen=True, eq=False)
class Regressor:
    """The regressor of the motor torques in the base inertial parameters.

    ``M1 = Y[..., 0, :] @ pi`` and ``M2 = Y[..., 1, :] @ pi`` for the base parameters ``pi``
    of :data:`BASE_NAMES` (docs/theory.md §17).

    Parameters
    ----------
    t : numpy.ndarray
        The times (s), shape ``(nt,)``.
    Y : numpy.ndarray
        The regressor, shape ``S + t.shape + (2, 4)``: per sample, the rows of M1 and M2 (N m
        per unit of each base parameter of :data:`BASE_NAMES`).
    names : tuple of str
        The base parameters of the last axis, :data:`BASE_NAMES`.
    """

    t: NDArray[np.float64]
    Y: NDArray[np.float64]
    names: tuple[str, ...] = BASE_NAMES

    def torques(self, pi: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """The torques of base parameters ``pi``.

        Parameters
        ----------
        pi : array_like
            Base parameters, shape ``(4,)`` or broadcasting with ``S + (4,)``.

        Returns
        -------
        tuple of numpy.ndarray
            ``(M1, M2)`` (N m), shape ``S + t.shape``.
        """
        p = as_array("pi", pi)
        if p.shape[-1:] != (len(BASE_NAMES),):
            raise ShapeError(f"pi: expected a last axis of {len(BASE_NAMES)} base parameters "
                             f"({', '.join(BASE_NAMES)}), got shape {p.shape}")
        bad = np.flatnonzero(~np.isfinite(p))
        if bad.size:
            raise ParameterError(f"pi = {p.reshape(-1)[bad[0]]} (at flat index {bad[0]}): the "
                                 "base parameters must be finite", name="pi",
                                 value=float(p.reshape(-1)[bad[0]]), index=int(bad[0]))
        m = np.matmul(self.Y, p[..., None, :, None])[..., 0]  # S + (nt, 2)
        return m[..., 0], m[..., 1]


def base_parameters(arm: Arm) -> NDArray[np.float64]:
    """The base inertial parameters of an arm, ``(A11, A22, K1, K2)`` (docs/theory.md §17).

    ``A11 = m1 c1^2 + J1 + (m2 + mp) l1^2``, ``A22 = m2 c2^2 + J2 + mp l2^2``,
    ``K1 = m1 c1 + (m2 + mp) l1``, ``K2 = m2 c2 + mp l2`` with the arm's defaults
    (``c = l/2``, ``J = m l^2/12``, ``mp`` the payload, 0).

    Parameters
    ----------
    arm : Arm
        The arm.

    Returns
    -------
    numpy.ndarray
        Shape ``arm.shape + (4,)``, in the order of :data:`BASE_NAMES` (kg m^2, kg m^2, kg m,
        kg m).

    Raises
    ------
    ParameterError
        If ``arm`` is not an :class:`Arm`.
    """
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    v = resolved(arm)
    l1, l2, m1, m2, c1, c2, j1, j2, mp = (v[k] for k in ("l1", "l2", "m1", "m2", "c1", "c2",
                                                         "J1", "J2", "payload"))
    parts = np.broadcast_arrays(m1 * c1**2 + j1 + (m2 + mp) * l1**2,
                                m2 * c2**2 + j2 + mp * l2**2,
                                m1 * c1 + (m2 + mp) * l1,
                                m2 * c2 + mp * l2)
    return np.stack(parts, axis=-1)


def regressor(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike, *,
              threads: int | None = None) -> Regressor:
    """The regressor ``Y`` of the motor torques in the base inertial parameters.

    ``inverse_dynamics(arm, platform, motion, t)`` equals ``Y pi`` with
    ``pi = base_parameters(arm)`` (to rounding), for every arm of the same ``l1``: the
    kinematics and ``l1`` fix ``Y``, the masses, centres, inertias and payload only ``pi``
    (docs/theory.md §17).

    Parameters
    ----------
    arm : Arm
        The arm; only its lengths enter ``Y`` (``l1``; ``l2`` through the reach check), but
        every parameter must be valid.
    platform : Platform
        The platform, in a uniform field (a central field's gradient is not linear in ``pi``).
    motion : Cycloidal, PointToPoint, SplineLaw or JointStates
        The motion.
    t : array_like
        1-D array of times (s), finite and strictly increasing.
    threads : int or None, optional
        Number of threads (results do not depend on it).

    Returns
    -------
    Regressor
        ``Y`` of shape ``S + t.shape + (2, 4)``.

    Raises
    ------
    ParameterError
        If an argument is of the wrong type or outside its domain, the platform is free or has
        a central field, or the arm has drive trains.
    """
    if isinstance(platform, Platform) and platform.kind == "free":
        raise ParameterError("platform: the regressor is for a prescribed platform (a free "
                             "platform's motion depends on the arm's inertia)")
    if getattr(arm, "drives", None) is not None:
        # the rotors add their own inertial terms, which are not columns of Y yet
        raise ParameterError("arm: the regressor does not include drive trains yet; give the "
                             "arm without drives=", name="drives", value=arm.drives)
    n, shape, arm_c, plat_c, motion_c, tt = _inputs(arm, platform, motion, t)
    out = _core.regressor((n, arm_c, plat_c, motion_c, tt), threads=as_threads(threads))
    full = shape + tt.shape
    cols = [out[name].reshape(full) for name in _core.REGRESSOR_NAMES]
    y = np.stack(cols, axis=-1).reshape(full + (2, len(BASE_NAMES)))
    return Regressor(t=tt, Y=y)


@dataclass(frozen=True, eq=False)
class Identification:
    """Base inertial parameters estimated by least squares (see :func:`identify`).

    Parameters
    ----------
    params : numpy.ndarray
        The estimate of ``(A11, A22, K1, K2)``, shape ``(4,)``.
    covariance : numpy.ndarray
        Its covariance ``sigma^2 (Y^T Y)^-1``, shape ``(4, 4)``.
    sigma : float
        The torque noise's standard deviation used (N m): given, or estimated from the
        residuals.
    residuals : numpy.ndarray
        Measured minus fitted torques, shape ``(2, nt)`` (M1, M2).
    names : tuple of str
        :data:`BASE_NAMES`.
    """

    params: NDArray[np.float64]
    covariance: NDArray[np.float64]
    sigma: float
    residuals: NDArray[np.float64]
    names: tuple[str, ...] = BASE_NAMES

    @property
    def std(self) -> NDArray[np.float64]:
        """Standard errors of :attr:`params`, the square roots of the covariance's diagonal."""
        return np.sqrt(np.diag(self.covariance))

    def as_dict(self) -> dict[str, float]:
        """The estimate by name.

        Returns
        -------
        dict of str to float
            ``{"A11": ..., "A22": ..., "K1": ..., "K2": ...}``.
        """
        return {k: float(v) for k, v in zip(self.names, self.params)}


def identify(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike, M1: ArrayLike,  # noqa: N803
             M2: ArrayLike, *, sigma: float | None = None) -> Identification:  # noqa: N803
    """Estimate an arm's base inertial parameters from measured motor torques.

    Solves ``[M1; M2] = [Y1; Y2] pi`` by least squares (:func:`numpy.linalg.lstsq`), with
    ``Y`` the regressor of the known motion (:func:`regressor`). With independent torque
    errors of standard deviation ``sigma`` the estimate's covariance is
    ``sigma^2 (Y^T Y)^-1``. Only the base parameters are identifiable: ``m1``, ``c1`` and
    ``J1`` enter only as ``A11`` and ``K1``, and so on (docs/theory.md §17).

    Parameters
    ----------
    arm : Arm
        An arm of the measured one's lengths (its inertial parameters are not used).
    platform : Platform
        The platform, in a uniform field.
    motion : Cycloidal, PointToPoint, SplineLaw or JointStates
        The motion the torques were measured along (one design).
    t : array_like
        1-D array of the measurement times (s).
    M1, M2 : array_like
        The measured torques (N m), shape ``t.shape`` each.
    sigma : float, optional
        The torque errors' standard deviation (N m); default: estimated from the residuals
        (``sqrt(RSS / (2 nt - 4))``).

    Returns
    -------
    Identification
        The estimate, its covariance and residuals.

    Raises
    ------
    ParameterError
        If an argument is invalid, the motion does not excite every base parameter (``Y``
        rank deficient), or there are too few samples.
    ShapeError
        If the torques do not have the shape of ``t``, or the call is not of one design.
    """
    reg = regressor(arm, platform, motion, t)
    if reg.Y.ndim != 3:
        raise ShapeError(f"identify: one design expected (arm, platform and motion "
                         f"scalar), got a batch of shape {reg.Y.shape[:-3]}")
    nt = reg.t.size
    m = [as_array(name, v) for name, v in (("M1", M1), ("M2", M2))]
    for name, v in zip(("M1", "M2"), m):
        if v.shape != (nt,):
            raise ShapeError(f"{name}: expected shape {(nt,)} (that of t), got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ParameterError(f"{name}: the measured torques must be finite")
    k = len(BASE_NAMES)
    if 2 * nt <= k:
        raise ParameterError(f"t: {nt} samples give {2 * nt} equations; at least "
                             f"{k // 2 + 1} samples are needed for {k} parameters")
    a = np.concatenate([reg.Y[:, 0, :], reg.Y[:, 1, :]])
    b = np.concatenate(m)
    pi, _, rank, sv = np.linalg.lstsq(a, b, rcond=None)
    if rank < k:
        raise ParameterError(f"motion: the regressor has rank {rank} < {k}: the motion does not "
                             f"excite every base parameter ({', '.join(BASE_NAMES)}); use a "
                             "motion that moves both joints with varying speed")
    res = b - a @ pi
    if sigma is None:
        s = float(np.sqrt(res @ res / (2 * nt - k)))
    else:
        s = float(as_real("sigma", sigma, positive=True))  # type: ignore[arg-type]
    with np.errstate(over="ignore", invalid="ignore"):
        cov = s * (s * np.linalg.inv(a.T @ a))  # not s**2: a float's square may overflow
    if not np.all(np.isfinite(cov)):
        raise NonFiniteError(f"sigma = {s:g}: the covariance sigma^2 (Y^T Y)^-1 overflows the "
                             "floating-point range (give sigma in N m)", name="sigma", value=s)
    return Identification(params=pi, covariance=cov, sigma=s, residuals=res.reshape(2, nt))
