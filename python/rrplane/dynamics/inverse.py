"""Inverse dynamics: the motor torques a prescribed motion needs."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import FRAMES, as_choice, as_flag, as_threads, as_times, broadcast_shape, size
from ..errors import ParameterError
from ..model import LAWS, Arm, Cycloidal, Drive, JointStates, Law, Platform, PointToPoint
from ..model._cache import one_design
from ._out import out_arrays
from .derivatives import Gradient, as_wrt, check_applicable, gradients
from .loads import LOAD_NAMES, Loads, LoadTerm, Terms

Frame = Literal["inertial", "platform"]
Motion = Law | JointStates
__all__ = ["FRAMES", "TERM_NAMES", "Equivalence", "InverseResult", "TermTorques", "equivalence",
           "inverse_dynamics"]
#: Names of the platform-frame contributions (docs/theory.md §7.4).
TERM_NAMES: tuple[str, ...] = tuple(_core.TERM_NAMES)


@dataclass(frozen=True, eq=False)
class TermTorques:
    """One physical effect's contribution to the motor torques (N m), shape ``S + t.shape``.

    Parameters
    ----------
    M1, M2 : numpy.ndarray
        Contributions to the torques of the motors at O and at A (N m), shape ``S + t.shape``.
    """

    M1: NDArray[np.float64]
    M2: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class InverseResult:
    """Motor torques of a prescribed motion.

    ``M1`` is the torque of the motor at O (platform on OA), ``M2`` of the motor at A (OA on
    AB), both of shape ``S + t.shape``. With ``frame="platform"``, ``terms`` maps each term of
    the platform-frame formulation (relative, transport, coriolis, euler, origin, gravity) to its
    contribution; the contributions add up to ``M1`` and ``M2``. With ``loads=True``,
    :attr:`loads` holds the loads on the platform (:class:`rrplane.Loads`). On a free platform
    (:meth:`Platform.free`), ``theta`` and ``omega`` are the platform's angle and rate as it
    turns freely under the arm's motion; otherwise None.

    Parameters
    ----------
    t : numpy.ndarray
        The times (s), shape ``(nt,)``.
    M1, M2 : numpy.ndarray
        Torques of the motors at O and at A (N m), shape ``S + t.shape``.
    frame : str
        The formulation, ``"inertial"`` or ``"platform"``.
    terms : dict of str to TermTorques, or None
        With ``frame="platform"``, each term's contribution, keyed by :data:`TERM_NAMES`
        (docs/theory.md §7.4); None otherwise.
    theta, omega : numpy.ndarray or None
        A free platform's angle (rad, 0 at ``t[0]``) and rate (rad/s), shape ``S + t.shape``.
    computed_loads : Loads or None
        The loads when computed (read them as :attr:`loads`).
    grad : dict of str to Gradient or None
        With ``wrt``: the derivatives of ``M1``, ``M2`` (and of the loads) with respect to each
        named parameter (docs/theory.md §16); None otherwise.
    tau1, tau2 : numpy.ndarray or None
        With drive trains (``Arm(..., drives=(d1, d2))``, docs/theory.md §15), the motor-side
        torques (N m), shape ``S + t.shape``; ``M1``, ``M2`` then include the rotors' inertia
        (in the platform frame within the ``relative`` and ``euler`` terms). None otherwise.
    w1, w2 : numpy.ndarray or None
        With drive trains, the rotors' speeds relative to their stators (rad/s), shape
        ``S + t.shape``; None otherwise.
    drives : (Drive, Drive) or None
        With drive trains, the arm's drives these were computed with (their limits give
        :func:`rrplane.drive_reductions`'s margin); None otherwise.
    """

    t: NDArray[np.float64]
    M1: NDArray[np.float64]
    M2: NDArray[np.float64]
    frame: str
    terms: dict[str, TermTorques] | None = None
    theta: NDArray[np.float64] | None = None
    omega: NDArray[np.float64] | None = None
    computed_loads: Loads | None = None
    grad: dict[str, Gradient] | None = None
    tau1: NDArray[np.float64] | None = None
    tau2: NDArray[np.float64] | None = None
    w1: NDArray[np.float64] | None = None
    w2: NDArray[np.float64] | None = None
    drives: tuple[Drive, Drive] | None = None

    @property
    def loads(self) -> Loads:
        """The loads on the platform (:class:`rrplane.Loads`).

        Raises
        ------
        ParameterError
            The result was computed without ``loads=True``.
        """
        if self.computed_loads is None:
            raise ParameterError("loads = False: this result has no loads; call "
                                 "inverse_dynamics(..., loads=True)")
        return self.computed_loads

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the torque arrays, ``S + t.shape``."""
        return self.M1.shape


@dataclass(frozen=True)
class Equivalence:
    """Largest difference between the inertial and platform-frame torques.

    Parameters
    ----------
    M1_max_abs, M2_max_abs : float
        Largest absolute difference of each motor's torque (N m).
    max_abs : float
        The larger of the two (N m).
    max_rel : float
        ``max_abs`` over ``torque_scale`` (dimensionless).
    torque_scale : float
        Largest absolute torque of the inertial formulation (N m).
    """

    M1_max_abs: float
    M2_max_abs: float
    max_abs: float
    max_rel: float
    torque_scale: float


def _check_frame(frame: str) -> Frame:
    return cast(Frame, as_choice("frame", frame, FRAMES))


def _inputs(
    arm: Arm, platform: Platform, motion: Motion, t: ArrayLike
) -> tuple[int, tuple[int, ...], _core.ArmColumns, _core.PlatformColumns,
           _core.LawColumns | _core.PointToPointColumns | _core.SplineColumns
           | _core.StateColumns, NDArray[np.float64]]:
    """Validated, flattened inputs of a batch call: (n, S, arm, platform, motion columns, t)."""
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform")
    t = as_times(t)
    parts = {**arm.params(), **platform.params()}
    if arm.drives is not None:
        from ..model.drive import drive_params

        parts.update(drive_params(arm.drives))
    motion_cols: _core.LawColumns | _core.PointToPointColumns | _core.SplineColumns \
        | _core.StateColumns
    if isinstance(motion, LAWS):
        parts.update(motion.params())
        shape = broadcast_shape(parts)
        motion_cols = motion.columns(shape)
    elif isinstance(motion, JointStates):
        lead = motion.shape[:-1]
        shape = broadcast_shape({**parts, "joint states (leading axes)": np.empty(lead)})
        motion_cols = motion.columns(shape, t.size)
    else:
        raise ParameterError(f"motion = {motion!r}: expected rrplane.Cycloidal, "
                             "rrplane.PointToPoint, rrplane.SplineLaw or JointStates")
    return (
        size(shape),
        shape,
        arm.columns(shape),
        platform.columns(shape),
        motion_cols,
        t,
    )


def inverse_dynamics(
    arm: Arm,
    platform: Platform,
    motion: Motion,
    t: ArrayLike,
    *,
    frame: Frame = "inertial",
    threads: int | None = None,
    loads: bool = False,
    platform_torque: Any = None,
    wrt: Any = None,
    out: Any = None,
) -> InverseResult:
    """Motor torques M1, M2 that make the arm follow ``motion`` on ``platform``.

    Parameters
    ----------
    arm : Arm
        The arm; array parameters broadcast with the others to a batch shape S.
    platform : Platform
        The platform the arm stands on.
    motion : Cycloidal, PointToPoint, SplineLaw or JointStates
        A motion law or explicit joint states.
    t : array_like
        1-D array of times (s), finite and strictly increasing.
    frame : {"inertial", "platform"}, optional
        ``"inertial"``: Lagrange's equations in the inertial frame (the paper's (6), (11),
        (28)); ``"platform"``: relative equations in the platform frame with generalized
        transport, Coriolis, Euler, origin and field forces ((20), (33)), whose contributions
        are returned in ``terms``.
    threads : int or None, optional
        Number of threads (default: all cores, or ``RAYON_NUM_THREADS``). Results do not depend
        on it.
    loads : bool, optional
        Also compute the loads on the platform (``result.loads``: the force and torque the arm
        exerts at O and the drive's torque M0, docs/theory.md §12), by the same frame; with
        ``frame="platform"`` split by term too.
    platform_torque : float, array_like or PlatformTorque, optional
        Free platforms only: the platform drive's torque about the axis (N m), a number or
        array (constant) or a :class:`rrplane.PlatformTorque`, as for :func:`rrplane.simulate`.
    wrt : str or sequence of str, optional
        Parameters to differentiate with respect to, from
        :data:`rrplane.DERIVATIVE_PARAMS` (e.g. ``("m2", "omega", "A1")``): ``result.grad[name]``
        then holds the exact derivatives of ``M1``, ``M2`` (and with ``loads=True`` of the
        loads), same shapes as the values, computed in the core by dual numbers (docs/theory.md
        §16). A homogeneous bar's default centre and inertia follow its length and mass. On
        explicit joint states the names ``phi1 phi2 dphi1 dphi2 ddphi1 ddphi2`` give at every
        sample the derivatives with respect to that sample's own state entry (rad, rad/s,
        rad/s^2; docs/theory.md §18); they are refused on a motion law.
    out : InverseResult or tuple of two numpy.ndarray, optional
        Arrays to write ``M1`` and ``M2`` into instead of new ones: a previous result of the
        same shape (its ``M1``, ``M2`` are overwritten) or a pair ``(M1, M2)``, each float64,
        C-contiguous, writeable, of shape ``S + t.shape``, distinct. A loop of calls then
        reuses its outputs (no fresh pages to fault in). The result returned holds these
        arrays. Not with a free platform.

    Returns
    -------
    InverseResult
        ``M1``, ``M2`` of shape ``S + t.shape`` (N m); ``loads`` with ``loads=True``;
        ``theta``, ``omega`` on a free platform; ``grad`` with ``wrt``.

    Raises
    ------
    ParameterError
        If an argument is of the wrong type, a parameter is outside its domain, the times
        are not increasing, a flag is not a bool (``loads`` must be True or False), or an
        ``out`` array is not a writeable C-contiguous float64 array.
    ShapeError
        If the parameters do not broadcast, or an ``out`` array's shape is not
        ``S + t.shape``.
    NonFiniteError
        If a torque comes out infinite or NaN.

    Notes
    -----
    On a free platform (:meth:`Platform.free`) the platform turns under the arm's reaction:
    its state (angle, and the total angular momentum about the axis, from which the rate
    follows at every instant) is integrated along the motion, which must then be a law
    (:class:`Cycloidal`), and the result carries ``theta`` and ``omega`` (docs/theory.md
    §13.4). Only ``frame="inertial"`` is available there.
    """
    if wrt is None and platform_torque is None:
        # The binding's entry takes the model objects first: a plain call of one design (every
        # other option at its default, a few samples) is computed there whole and returned as
        # the result; anything else comes back None and takes the columns below.
        # (positional: frame, terms, threads, loads, drives, out; keywords cost a tenth of
        # the call)
        fast = _core.inverse_dynamics((None, arm, platform, motion, t), frame, None, threads,
                                      loads, None, out)
        if fast is not None:
            return fast  # the binding built the result
    return _inverse_general(arm, platform, motion, t, frame, threads, loads, platform_torque,
                            wrt, out)


def _inverse_general(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike, frame: Any,
                     threads: int | None, loads: Any, platform_torque: Any, wrt: Any,
                     out: Any) -> InverseResult:
    """:func:`inverse_dynamics` by the columns (every call but the small path's; a function of
    its own so that the small call does not pay for this one's closure cells)."""
    frame = _check_frame(frame)
    with_loads = as_flag("loads", loads)
    names = as_wrt(wrt) if wrt is not None else ()
    drives = arm.drives if isinstance(arm, Arm) else None
    if names and isinstance(platform, Platform):
        check_applicable(names, platform, motion, drives)
    if drives is not None and isinstance(platform, Platform) and platform.kind == "free":
        raise ParameterError("drives: drive trains are not modelled on a free platform "
                             "(Platform.free) yet; use a prescribed platform", name="drives",
                             value=drives)
    if isinstance(platform, Platform) and platform.kind == "free":
        if with_loads:
            raise ParameterError("loads = True: the loads are not computed on a free platform "
                                 "(Platform.free); use a prescribed platform of the same "
                                 "rate law")
        if out is not None:
            raise ParameterError("out: not available on a free platform (Platform.free)")
        return _inverse_free(arm, platform, motion, t, frame, threads, platform_torque)
    if platform_torque is not None:
        raise ParameterError("platform_torque: only a free platform (Platform.free) takes a "
                             "platform torque")
    n, shape, arm_c, plat_c, motion_c, t = _inputs(arm, platform, motion, t)
    drive_c = None
    if drives is not None:
        from ..model.drive import drive_columns

        drive_c = drive_columns(drives, shape)
    full = shape + t.shape
    given = None if out is None else _out_pair(out, full)
    flat = None if given is None else (given[0].reshape(-1), given[1].reshape(-1))
    res = _core.inverse_dynamics(
        (n, arm_c, plat_c, motion_c, t), frame=frame, terms=frame == "platform",
        threads=as_threads(threads), loads=with_loads, drives=drive_c, out=flat,
    )

    def get(key: str) -> NDArray[np.float64]:
        if given is not None and key in ("M1", "M2"):
            return given[0] if key == "M1" else given[1]
        return res[key].reshape(full)

    terms = None
    if frame == "platform":
        terms = Terms({k: TermTorques(get(f"{k}.M1"), get(f"{k}.M2")) for k in TERM_NAMES})
    computed = None
    if with_loads:
        load_terms = None
        if frame == "platform":
            load_terms = Terms({k: LoadTerm(*[get(f"{k}.{q}") for q in LOAD_NAMES])
                                for k in TERM_NAMES})
        fx, fy, mz, m0 = (get(q) for q in LOAD_NAMES)
        computed = Loads(fx, fy, mz, m0, terms=load_terms)
    extra: dict[str, Any] = {}
    if drives is not None:
        extra = {k: get(k) for k in ("tau1", "tau2", "w1", "w2")} | {"drives": drives}
    grad = (gradients(n, shape, (arm_c, plat_c, motion_c), t, names, frame, with_loads, threads,
                      drive_c) if names else None)
    return InverseResult(t=t, M1=get("M1"), M2=get("M2"), frame=frame, terms=terms,
                         computed_loads=computed, grad=grad, **extra)


def _out_pair(out: Any, shape: tuple[int, ...]) -> tuple[NDArray[np.float64],
                                                         NDArray[np.float64]]:
    """The ``(M1, M2)`` arrays of ``out=``, checked (rrplane._out)."""
    m1, m2 = out_arrays(out, ("M1", "M2"), shape, InverseResult)
    return m1, m2


#: The ``__dict__`` of a plain inertial result: every field with its default (``t``, ``M1``,
#: ``M2`` replaced per call), in the order ``__init__`` sets them, so that the result the
#: binding's small path makes from it is indistinguishable from one made by ``__init__``.
_PLAIN = {f.name: None for f in fields(InverseResult)} | {"frame": "inertial"}
# The small path's model classes (exactly these; not SplineLaw, which has no one-design cache),
# the cache's builder, called on an object's first small call, and the result.
_core.register_inverse(Arm, Platform, (Cycloidal, PointToPoint), one_design, InverseResult,
                       _PLAIN)


def _inverse_free(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike, frame: str,
                  threads: int | None, platform_torque: Any) -> InverseResult:
    """:func:`inverse_dynamics` on a free platform (see there)."""
    from ..model.sources import _drive, _drive_shape

    if frame != "inertial":
        raise ParameterError(f"frame = {frame!r}: a free platform's inverse dynamics is "
                             "computed in the inertial frame only (frame='inertial')")
    if not isinstance(motion, Cycloidal):
        raise ParameterError(f"motion = {motion!r}: on a free platform the motion must be a law "
                             "(rrplane.Cycloidal; PointToPoint and SplineLaw moves not yet): "
                             "the platform's rate is integrated between the output times",
                             name="motion", value=motion)
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    t = as_times(t)
    shape = broadcast_shape({**arm.params(), **platform.params(), **motion.params(),
                             **_drive_shape(platform_torque)})
    out = _core.inverse_free((size(shape), arm.columns(shape), platform.columns(shape),
                             motion.columns(shape), t), threads=as_threads(threads),
                             **_drive(platform_torque, platform, shape))
    full = shape + t.shape
    return InverseResult(t=t, M1=out["M1"].reshape(full), M2=out["M2"].reshape(full),
                         frame="inertial", theta=out["theta"].reshape(full),
                         omega=out["omega"].reshape(full))


def equivalence(arm: Arm, platform: Platform, motion: Motion, t: ArrayLike) -> Equivalence:
    """How far apart the two formulations are.

    The paper's "the two methods lead to identical results", measured: the torques of
    :func:`inverse_dynamics` with ``frame="inertial"`` and ``frame="platform"`` compared.

    Parameters
    ----------
    arm : Arm
        The arm.
    platform : Platform
        The platform.
    motion : Cycloidal or JointStates
        The motion.
    t : array_like
        1-D array of times (s).

    Returns
    -------
    Equivalence
        The largest differences; ``max_rel`` is ``max_abs`` over the largest ``|torque|``.
    """
    a = inverse_dynamics(arm, platform, motion, t, frame="inertial")
    b = inverse_dynamics(arm, platform, motion, t, frame="platform")
    d1 = float(np.max(np.abs(a.M1 - b.M1)))
    d2 = float(np.max(np.abs(a.M2 - b.M2)))
    scale = float(max(np.max(np.abs(a.M1)), np.max(np.abs(a.M2))))
    worst = max(d1, d2)
    return Equivalence(d1, d2, worst, worst / scale if scale > 0 else worst, scale)
