"""Forward dynamics: how the arm moves under given motor torques.

The torque sources are descriptions, evaluated inside the Rust core at every integrator stage
(never a Python callback per step).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import (
    METHODS,
    Param,
    as_array,
    as_choice,
    as_count,
    as_param,
    as_real,
    as_threads,
    as_times,
    broadcast_shape,
    columns,
    simulate_keywords,
    size,
)
from ..errors import ParameterError
from ..model import LAWS, AngleSeries, Arm, Law, Platform
from ..model.sources import (
    Feedforward,
    PlatformTorque,
    SampledTorque,
    TorqueSource,
    Tracking,
    _drive,
    _drive_shape,
)
from ._out import out_arrays

#: A motion law: the paper's cycloidal law or a point-to-point move.

#: The solver's defaults, read from the core
#: (``rrcore::algorithm::integrate::Tolerances::default``).
DEFAULT_RTOL: float = _core.DEFAULT_RTOL
DEFAULT_ATOL: float = _core.DEFAULT_ATOL
DEFAULT_MAX_STEPS: int = _core.DEFAULT_MAX_STEPS
#: With no ``method`` named, :func:`simulate` takes DOP853 for ``rtol`` below this, else dopri5,
#: and dopri5 under a :class:`SampledTorque` (the core's rule,
#: ``rrcore::algorithm::integrate::DOP853_BELOW_RTOL``).
DOP853_BELOW_RTOL: float = _core.DOP853_BELOW_RTOL

Method = Literal["dopri5", "dop853", "rk4"]
__all__ = ["METHODS", "SimulationResult", "simulate"]
@dataclass(frozen=True, eq=False)
class SimulationResult(AngleSeries):
    """A simulated motion at the output times ``t``.

    ``phi1``, ``phi2`` (rad), ``dphi1``, ``dphi2`` (rad/s), the Jacobi integral ``H`` (J) and
    the cumulative motor work ``work`` (J) have shape ``S + t.shape``; ``accepted``,
    ``rejected`` (steps per trajectory) and ``evaluations`` (right-hand side evaluations per
    trajectory, SciPy's ``nfev``) have shape ``S``; ``method`` is the method that ran.

    Parameters
    ----------
    t : numpy.ndarray
        Output times (s), shape ``(nt,)``.
    phi1, phi2 : numpy.ndarray
        Absolute angles of OA and AB (rad), shape ``S + t.shape``.
    dphi1, dphi2 : numpy.ndarray
        Their rates (rad/s), shape ``S + t.shape``.
    H : numpy.ndarray
        The Jacobi integral (J), shape ``S + t.shape`` (docs/theory.md §9.3); on a free
        platform the total energy of platform and arm (kinetic plus the inertial field's
        potential).
    work : numpy.ndarray
        The motor work done since ``t[0]`` (J), shape ``S + t.shape`` (docs/theory.md §9.4);
        on a free platform with the platform drive's, so ``H - H[..., :1] == work``.
    accepted, rejected, evaluations : numpy.ndarray
        Integer steps accepted and rejected, and right-hand side evaluations, per trajectory,
        shape ``S``.
    method : str
        The integrator that ran, ``"dopri5"``, ``"dop853"`` or ``"rk4"``.
    theta, omega : numpy.ndarray or None
        On a free platform (:meth:`Platform.free`), the platform's angle (rad, 0 at
        ``t[0]``) and rate (rad/s), shape ``S + t.shape``; otherwise None.
    """

    t: NDArray[np.float64]
    phi1: NDArray[np.float64]
    phi2: NDArray[np.float64]
    dphi1: NDArray[np.float64]
    dphi2: NDArray[np.float64]
    H: NDArray[np.float64]
    work: NDArray[np.float64]
    accepted: NDArray[np.int64]
    rejected: NDArray[np.int64]
    evaluations: NDArray[np.int64]
    method: str
    theta: NDArray[np.float64] | None = None
    omega: NDArray[np.float64] | None = None


#: A plain result's ``__dict__`` (every field with its default, in ``__init__``'s order): the
#: fast path's results copy it, so they are indistinguishable from ``__init__``'s.
_core.register_simulate(SimulationResult, {f.name: None for f in fields(SimulationResult)})



def _drive_columns(drives: Any, shape: tuple[int, ...]) -> dict[str, Any]:
    from ..model.drive import drive_columns

    return drive_columns(drives, shape)


def _plan(torque: Feedforward | Tracking, arm: Arm, platform: Platform) -> tuple[Arm, Platform]:
    plan_arm = torque.arm if torque.arm is not None else arm
    plan_platform = torque.platform if torque.platform is not None else platform
    if not isinstance(plan_arm, Arm) or not isinstance(plan_platform, Platform):
        raise ParameterError("torque: arm and platform must be rrplane.Arm and rrplane.Platform")
    return plan_arm, plan_platform


class _Plan:
    """The parameters of a feedforward or tracking source: its law, the arm and platform it
    plans for, and the tracking gains (empty for feedforward)."""

    def __init__(self, law: Law, arm: Arm, platform: Platform,
                 gains: dict[str, Param]) -> None:
        self.law, self.arm, self.platform, self.gains = law, arm, platform, gains

    def labelled(self) -> dict[str, Param | None]:
        """Every parameter, labelled for broadcasting's messages (``law.A1``, ``kp``)."""
        return {
            **{f"law.{k}": v for k, v in self.law.params().items()},
            **{f"arm.{k}": v for k, v in self.arm.params().items()},
            **{f"platform.{k}": v for k, v in self.platform.params().items()},
            **self.gains,
        }

    def columns(self, shape: tuple[int, ...]) -> _core.TorqueColumns:
        """The core's columns of the source broadcast to the batch shape ``shape``."""
        gains = columns(self.gains, shape)
        return _core.TorqueColumns(law=self.law.columns(shape), arm=self.arm.columns(shape),
                                   platform=self.platform.columns(shape),
                                   kp=gains.get("kp"), kd=gains.get("kd"))


def _torque_parts(
    torque: TorqueSource, arm: Arm, platform: Platform
) -> tuple[str, _Plan | None, Law | None]:
    """(kind, the plan of a feedforward or tracking source, the motion law if any)."""
    if torque is None:
        return "zero", None, None
    if isinstance(torque, (Feedforward, Tracking)):
        if not isinstance(torque.motion, LAWS):
            raise ParameterError(f"torque.motion = {torque.motion!r}: expected rrplane.Cycloidal, "
                                 "rrplane.PointToPoint or rrplane.SplineLaw")
        plan_arm, plan_platform = _plan(torque, arm, platform)
        if isinstance(torque, Tracking):
            gains = {"kp": torque.kp, "kd": torque.kd}
            return "tracking", _Plan(torque.motion, plan_arm, plan_platform, gains), torque.motion
        return "feedforward", _Plan(torque.motion, plan_arm, plan_platform, {}), torque.motion
    if isinstance(torque, SampledTorque):
        return "sampled", None, None
    raise ParameterError(
        f"torque = {torque!r}: expected Feedforward, SampledTorque, Tracking or None"
    )


def _initial(
    name: str, value: ArrayLike | None, default: NDArray[np.float64] | None
) -> tuple[Param, Param]:
    if value is None:
        if default is None:
            return 0.0, 0.0
        return default[0], default[1]
    if isinstance(value, (str, bytes, np.ma.MaskedArray)):
        as_array(name, value)  # refused, with the reason (text would iterate as characters)
    if isinstance(value, np.ndarray):
        pair = list(value) if value.ndim > 0 else [value]
    else:
        try:
            pair = list(value)  # type: ignore[arg-type]
        except TypeError:
            pair = [value]
    if len(pair) != 2:
        raise ParameterError(f"{name} = {value!r}: expected a pair (phi1, phi2)")
    return as_param(f"{name}[0]", pair[0]), as_param(f"{name}[1]", pair[1])


def simulate(
    arm: Arm,
    platform: Platform,
    torque: TorqueSource,
    t: ArrayLike,
    *,
    q0: ArrayLike | None = None,
    dq0: ArrayLike | None = None,
    method: Method | None = None,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    step: float | None = None,
    max_step: float | None = None,
    max_steps: int = DEFAULT_MAX_STEPS,
    threads: int | None = None,
    output_every: int | None = None,
    platform_torque: ArrayLike | PlatformTorque | None = None,
    out: Any = None,
) -> SimulationResult:
    """Integrate the arm's motion under the motor torques of ``torque``.

    Parameters
    ----------
    arm : Arm
        The simulated design(s); array parameters broadcast to a batch shape S together with
        the torque source's parameters and the initial state.
    platform : Platform
        The platform the arm stands on.
    torque : Feedforward or SampledTorque or Tracking or None
        What drives the motors; None is free motion.
    t : array_like
        Output times, 1-D, strictly increasing (s). Integration starts at ``t[0]``. With
        ``output_every``, the times RK4 steps through, of which every ``output_every``-th is
        written.
    q0, dq0 : array_like or None, optional
        Initial angles (rad) and rates (rad/s) ``(phi1, phi2)``, each a number or an array.
        Default: the torque source's motion law at ``t[0]``, else rest at zero.
    method : {"dopri5", "dop853", "rk4"}, optional
        ``"dopri5"``: adaptive Dormand–Prince 5(4) with error control (``rtol``, ``atol``,
        ``max_step``, ``max_steps``) and dense output at ``t``; ``"dop853"``: Hairer's
        eighth-order pair with the same options and its seventh-order dense output;
        ``"rk4"``: classic RK4 with the spacing of ``t`` as its step, or ``step`` to refine
        it. Default: ``"dop853"`` for ``rtol`` below :data:`DOP853_BELOW_RTOL` (so with the
        default tolerances), else ``"dopri5"``; ``"dopri5"`` under a :class:`SampledTorque`
        (its interpolant is not smooth at the samples, where an eighth-order error estimate
        misjudges the steps).
    rtol, atol : float, optional
        Relative and absolute tolerances of the adaptive methods (default: the core's,
        :data:`DEFAULT_RTOL` and :data:`DEFAULT_ATOL`,
        ``rrcore::algorithm::integrate::Tolerances``).
    step : float or None, optional
        RK4's step (s), at most the spacing of ``t`` (default: that spacing).
    max_step : float or None, optional
        Largest adaptive step (s) (default: unbounded).
    max_steps : int, optional
        Step budget per trajectory (default :data:`DEFAULT_MAX_STEPS`, at most
        ``rrplane._core.MAX_STEPS``).
    threads : int or None, optional
        Number of threads (default: all cores); results do not depend on it.
    output_every : int or None, optional
        Write only ``t[::output_every]`` (the result's ``t``; the integration ends at its last
        time). RK4 still steps through every time of ``t`` (refined by ``step``), so 1000
        steps need not write 1000 rows and the rows written equal the full run's bitwise; the
        adaptive methods simply take ``t[::output_every]`` as their output times.
    platform_torque : float, array_like or PlatformTorque, optional
        Free platforms only: the torque of the platform's drive about its axis (N m), a
        number or an array broadcast over the batch (constant in time) or a
        :class:`PlatformTorque` (sampled). Default: none.
    out : SimulationResult, mapping or sequence of numpy.ndarray, optional
        Arrays to write the series into instead of new ones: a previous result of the same
        shape (its ``phi1 phi2 dphi1 dphi2 H work``, and ``theta omega`` on a free platform,
        are overwritten), a mapping of those names, or the arrays in that order; each float64,
        C-contiguous, writeable, of shape ``S + t[::output_every].shape``, distinct. A loop of
        calls then reuses its outputs. The result returned holds these arrays.

    Returns
    -------
    SimulationResult
        The motion at ``t``: angles, rates, Jacobi integral and work of shape ``S + t.shape``.

    Raises
    ------
    ParameterError
        Bad arguments (non-finite q0, non-increasing t, rtol <= 0, an ``out`` array that is
        not a writeable C-contiguous float64 array, ...).
    ShapeError
        Parameters that do not broadcast, or an ``out`` array not of the result's shape.
    IntegrationError
        Step size underflow, non-finite state or ``max_steps`` exceeded; names the batch index
        (flattened) and the time reached.

    Notes
    -----
    With drive trains (``Arm(..., drives=...)``, docs/theory.md §15) the rotors' inertia is
    integrated with the arm (their mass matrix and their terms in ``W'``) and ``H`` includes
    their share; friction and efficiency act on the motor side only and are not part of the
    equations of motion (``torque`` is then joint-side: a :class:`SampledTorque` or None).

    On a free platform (:meth:`Platform.free`) three coordinates are integrated (docs/theory.md
    §13) and the result has ``theta`` and ``omega``. Every torque source works on it: a
    :class:`Feedforward` needs the prescribed platform it was planned for (``platform=``, e.g.
    ``Platform.rotating(omega)``; its rate on a free platform is not known in advance); a
    :class:`Tracking` controller whose model platform is free (the default) uses the measured
    platform angle and rate and the free platform's inverse dynamics.
    """
    _refuse_unused(method, rtol, atol, step, max_step, t)
    # The binding's entry takes the model objects first: a plain call of one design under no
    # torque is integrated there whole and returned as the result; anything else comes back
    # None and takes the columns below.
    fast = _core.simulate(None, arm, platform, None, torque, (q0, dq0), t, method=method,
                          rtol=rtol, atol=atol, step=step, max_step=max_step,
                          max_steps=max_steps, threads=threads, output_every=output_every,
                          platform_torque=platform_torque, out=out)
    if fast is not None:
        return fast  # the binding built the result
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform")
    solver = simulate_keywords(dict(method=method, rtol=rtol, atol=atol, step=step,
                                    max_step=max_step, max_steps=max_steps))
    threads = as_threads(threads)
    every = as_count("output_every", output_every, least=1, optional=True) or 1
    t = as_times(t)
    if arm.drives is not None and isinstance(torque, (Feedforward, Tracking)):
        raise ParameterError(f"torque = {type(torque).__name__}: with drive trains simulate takes "
                             "a SampledTorque or None (the planned torques do not include the "
                             "rotors yet)", name="torque", value=torque)
    if arm.drives is not None and platform.kind == "free":
        raise ParameterError("drives: drive trains are not modelled on a free platform "
                             "(Platform.free) yet", name="drives", value=arm.drives)
    kind, plan, law = _torque_parts(torque, arm, platform)
    model_free = _check_free_plan(torque, plan, platform)
    parts = {} if plan is None else plan.labelled()
    default = None
    if law is not None:
        st = law.states(t[:1])
        default = np.stack([st.phi1[..., 0], st.phi2[..., 0], st.dphi1[..., 0], st.dphi2[..., 0]])
    p1, p2 = _initial("q0", q0, None if default is None else default[:2])
    d1, d2 = _initial("dq0", dq0, None if default is None else default[2:])
    initial = {"phi1": p1, "phi2": p2, "dphi1": d1, "dphi2": d2}
    shape_parts: dict[str, object] = {**arm.params(), **platform.params(), **parts, **initial,
                                      **_drive_shape(platform_torque)}
    if arm.drives is not None:
        from ..model.drive import drive_params

        shape_parts.update(drive_params(arm.drives))
    if isinstance(torque, SampledTorque):
        shape_parts["torque M1 (leading axes)"] = np.empty(torque.M1.shape[:-1])
        shape_parts["torque M2 (leading axes)"] = np.empty(torque.M2.shape[:-1])
    shape = broadcast_shape(shape_parts)  # type: ignore[arg-type]
    n = size(shape)
    if isinstance(torque, SampledTorque):
        nt = torque.t.size
        samples = {}
        for k in ("M1", "M2"):
            m = getattr(torque, k)
            samples[k] = (np.ascontiguousarray(m) if m.ndim == 1 else
                          np.ascontiguousarray(np.broadcast_to(m, shape + (nt,))).reshape(-1))
        torque_cols = _core.TorqueColumns(t=torque.t, M1=samples["M1"], M2=samples["M2"])
    else:
        torque_cols = _core.TorqueColumns() if plan is None else plan.columns(shape)
    names: tuple[str, ...] = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")
    if platform.kind == "free":
        names += ("theta", "omega")
    full = shape + t[::every].shape
    given = None if out is None else out_arrays(out, names, full, SimulationResult)
    res = _core.simulate(
        n, arm.columns(shape), platform.columns(shape), kind, torque_cols,
        _core.InitialColumns(**columns(initial, shape)), t, **solver,
        cubic=isinstance(torque, SampledTorque) and torque.interpolation == "cubic",
        feedforward=not isinstance(torque, Tracking) or torque.feedforward,
        threads=threads, free=platform.kind == "free", model_free=model_free, output_every=every,
        **_drive(platform_torque, platform, shape),
        drives=None if arm.drives is None else _drive_columns(arm.drives, shape),
        out=None if given is None else [a.reshape(-1) for a in given],
    )
    t = t[::every]
    series = ({k: res[k].reshape(full) for k in names} if given is None else
              dict(zip(names, given)))
    return SimulationResult(
        t=t, **series, accepted=res["accepted"].astype(np.int64).reshape(shape),
        rejected=res["rejected"].astype(np.int64).reshape(shape),
        evaluations=res["evaluations"].astype(np.int64).reshape(shape), method=res["method"],
    )


def _refuse_unused(method: Any, rtol: Any, atol: Any, step: Any, max_step: Any,
                   t: ArrayLike) -> None:
    """Refuse the solver options the chosen method would ignore (as the CLI does): ``step``
    with an adaptive method, tolerances and ``max_step`` with RK4, a step no interval of ``t``
    is long enough to use (RK4 steps at most the spacing of ``t``)."""
    if method is not None:  # named as such before any option is judged by it
        method = as_choice("method", method, METHODS)
    rk4 = method == "rk4"
    if step is not None and not rk4:
        raise ParameterError(f"step = {step!r}: applies to method='rk4' only (method = "
                             f"{method!r} is adaptive: give max_step or rtol/atol)", name="step",
                             value=step)
    if rk4:
        given = {"rtol": (rtol, DEFAULT_RTOL), "atol": (atol, DEFAULT_ATOL),
                 "max_step": (max_step, None)}
        for name, (value, default) in given.items():
            # an array is refused by its own check (simulate_keywords), not compared here
            if value is not default and not (np.ndim(value) == 0 and value == default):
                raise ParameterError(f"{name} = {value!r}: applies to the adaptive methods "
                                     "(dopri5, dop853) only; method='rk4' steps by the spacing "
                                     "of t or by step", name=name, value=value)
        if step is not None:
            h = as_real("step", step, positive=True)
            tt = as_times(t)
            widest = float(np.max(np.diff(tt))) if tt.size > 1 else 0.0
            if tt.size > 1 and h > widest:  # type: ignore[operator]
                raise ParameterError(f"step = {h:g} s: longer than every interval of t (the "
                                     f"longest is {widest:g} s), so RK4 would ignore it (it "
                                     "steps at most the spacing of t); omit step or give a "
                                     "smaller one", name="step", value=h)


def _check_free_plan(torque: TorqueSource, plan: _Plan | None, platform: Platform) -> bool:
    """Whether a tracking controller models a free platform; refuses the combinations a free
    platform cannot take (a feedforward planned for a free platform, a free model of a
    prescribed one)."""
    if plan is None:
        return False
    plan_free = plan.platform.kind == "free"
    if plan_free and platform.kind != "free":
        raise ParameterError("torque.platform is free (Platform.free) but the simulated "
                             f"platform is {platform.kind!r}: a controller's free model needs a "
                             "free platform")
    if plan_free and isinstance(torque, Feedforward):
        raise ParameterError(
            "Feedforward on a free platform: give the prescribed platform the torques were "
            "planned for (Feedforward(motion, platform=Platform.rotating(omega)), say); a free "
            "platform's rate is not known in advance. For torques that make the arm follow the "
            "law on the free platform use inverse_dynamics(arm, Platform.free(...), motion, t) "
            "with SampledTorque, or Tracking")
    return plan_free
