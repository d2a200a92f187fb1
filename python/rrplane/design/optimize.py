"""Optimal motions (docs/theory.md §20.3): :func:`optimize_motion` finds the rest-to-rest move
of given amplitudes and duration whose spline profiles minimize peak torque, rms torque,
energy, the platform drive's angular impulse or the peak hinge force, and reports the same
objective for every textbook profile on the same move.

The torques and their derivatives with respect to the joint states come from the core (one
derivative pass per evaluation, six directions); the chain to the spline coefficients uses
the core's basis (:func:`rrplane.model.spline.basis`); the optimizer is SciPy's SLSQP (an
epigraph form for the peaks). Nothing is differenced.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._params import as_flag, as_real
from ..errors import NonFiniteError, ParameterError, UnitsWarning
from ..model import PROFILES, Arm, Platform, PointToPoint, SplineLaw
from ..model.spline import (
    MAX_KNOTS,
    _count,
    basis,
    rest_to_rest_jacobian,
)
from ._problem import (
    _free_of,
    _magnitude_grads,
    _magnitudes,
    _objective_value,
    _Problem,
    _series_of,
    _smooth_gradient,
    _start_free,
    _trapezoid,
    check_search_size,
)

__all__ = ["OBJECTIVES", "LawReport", "OptimalMotion", "optimize_motion"]

#: The objectives :func:`optimize_motion` minimizes (docs/theory.md §20.3).
OBJECTIVES: tuple[str, ...] = ("peak", "rms", "energy", "angular_impulse", "F_peak")
#: What it may vary: the profiles, and the start pose.
OVER: tuple[str, ...] = ("profile", "start")
#: Units of each objective.
OBJECTIVE_UNITS = {"peak": "N m", "rms": "N m", "energy": "N^2 m^2 s",
                   "angular_impulse": "N m s", "F_peak": "N"}
#: The smoothing of ``|M0|`` in the angular-impulse objective, relative to the start's peak.
_DELTA = 1e-3


@dataclass(frozen=True)
class LawReport:
    """One law's figures on the move: the objective and the joints' peak torques.

    Parameters
    ----------
    name : str
        ``"optimal"`` or the profile's name (:data:`rrplane.PROFILES`).
    objective : float
        The objective's value on the samples (its units in :data:`OBJECTIVE_UNITS`).
    M1_peak, M2_peak : float
        Peak ``|M1|``, ``|M2|`` on the samples (N m): the joint torques.
    tau1_peak, tau2_peak : float or None
        Peak motor-side torques (N m) when drives are given.
    """

    name: str
    objective: float
    M1_peak: float
    M2_peak: float
    tau1_peak: float | None = None
    tau2_peak: float | None = None


@dataclass(frozen=True)
class OptimalMotion:
    """The result of :func:`optimize_motion`.

    Parameters
    ----------
    law : SplineLaw
        The optimal move: a motion usable everywhere one is (inverse dynamics, Feedforward,
        Tracking, sweeps, plots).
    objective : str
        The objective minimized.
    value : float
        Its value for ``law`` on the samples: the best point the optimizer evaluated, so
        never above the start profile's.
    reports : dict of str to LawReport
        ``"optimal"`` and every textbook profile of :data:`rrplane.PROFILES` on the same move
        (amplitudes, duration, samples; the given start pose), with their objectives and peaks.
    t : numpy.ndarray
        The sample times (s).
    start : tuple of float
        The start pose the textbook profiles were given (rad): ``phi10``, ``phi20`` of the
        call (the optimal law's own start differs when ``over`` includes ``"start"``).
    success : bool
        SciPy's verdict.
    message : str
        SciPy's message.
    iterations : int
        Optimizer iterations.
    evaluations : int
        Core evaluations (each one value and derivative pass).
    arm : Arm or None
        The arm it was computed for (with its drives, if any).
    platform : Platform or None
        The platform it was computed for.
    """

    law: SplineLaw
    objective: str
    value: float
    reports: dict[str, LawReport]
    t: NDArray[np.float64] = field(repr=False)
    start: tuple[float, float] = (0.0, 0.0)
    success: bool = True
    message: str = ""
    iterations: int = 0
    evaluations: int = 0
    arm: Arm | None = field(default=None, repr=False)
    platform: Platform | None = field(default=None, repr=False)

    @property
    def best_textbook(self) -> str:
        """The name of the textbook profile with the lowest objective."""
        names = [k for k in self.reports if k != "optimal"]
        return min(names, key=lambda k: self.reports[k].objective)

    @property
    def improvement(self) -> float:
        """The optimal objective's gain over the best textbook profile's, as a fraction.

        0.1 means 10 % lower than the best textbook profile's objective.
        """
        best = self.reports[self.best_textbook].objective
        return float(1.0 - self.value / best) if best else 0.0

    def table(self) -> str:
        """The reports as a plain-text table, best first.

        Returns
        -------
        str
            One row per law: name, objective, peak ``|M1|``, peak ``|M2|`` (and the
            motor-side peaks).
        """
        units = OBJECTIVE_UNITS[self.objective]
        drives = self.reports["optimal"].tau1_peak is not None
        head = f"{'law':<20}{self.objective + ' (' + units + ')':>24}{'|M1| peak':>12}" \
               f"{'|M2| peak':>12}" + (f"{'|tau1| peak':>13}{'|tau2| peak':>13}" if drives
                                       else "")
        rows = [head]
        for r in sorted(self.reports.values(), key=lambda r: r.objective):
            row = f"{r.name:<20}{r.objective:>24.6g}{r.M1_peak:>12.5g}{r.M2_peak:>12.5g}"
            if drives:
                row += f"{r.tau1_peak:>13.5g}{r.tau2_peak:>13.5g}"
            rows.append(row)
        return "\n".join(rows)


def _check(arm: Any, platform: Any, objective: Any, over: Any, drives: Any) -> tuple[
        Arm, tuple[str, ...]]:
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm", name="arm", value=arm)
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform",
                             name="platform", value=platform)
    if np.any(np.asarray(platform.central_mu) != 0):
        raise ParameterError("platform: optimize_motion needs the derivatives of the torques, "
                             "which are not available through a central field's gravity "
                             "gradient; use Platform.station(..., field='uniform') (on the "
                             "command line --field uniform)", name="platform", value=platform)
    if platform.kind == "free":
        raise ParameterError("platform: optimize_motion needs a prescribed platform (a free "
                             "platform's rate is integrated, not a law)", name="platform",
                             value=platform)
    if objective not in OBJECTIVES:
        raise ParameterError(f"objective = {objective!r}: expected one of "
                             f"{', '.join(OBJECTIVES)}", name="objective", value=objective)
    names = (over,) if isinstance(over, str) else over
    if not isinstance(names, Iterable):
        raise ParameterError(f"over = {over!r}: expected a tuple of {', '.join(OVER)}",
                             name="over", value=over)
    names = tuple(names)
    if "profile" not in names or any(n not in OVER for n in names):
        raise ParameterError(f"over = {over!r}: expected ('profile',) or ('profile', 'start')",
                             name="over", value=over)
    shape = arm.shape or platform.shape
    if arm.shape != () or platform.shape != ():
        raise ParameterError(f"arm, platform: optimize_motion optimizes one design; got batch "
                             f"shape {shape}", name="arm", value=shape)
    if drives is not None:
        if arm.drives is not None:
            raise ParameterError("drives: the arm already has drives; give them once",
                                 name="drives", value=drives)
        arm = Arm(**{k: v for k, v in arm.params().items() if v is not None}, drives=drives)
    if arm.drives is not None:
        from ..model.drive import drive_params

        shape = np.broadcast_shapes(*(np.shape(v) for v in drive_params(arm.drives).values()))
        if shape != ():
            raise ParameterError(f"drives: optimize_motion optimizes one design; the drives have "
                                 f"batch shape {shape}", name="drives", value=shape)
    return arm, names


def optimize_motion(arm: Arm, platform: Platform, A1: float, A2: float,  # noqa: N803
                    duration: float, *, objective: str = "peak", drives: Any = None,
                    over: tuple[str, ...] = ("profile",), knots: int = 8, smooth: bool = False,
                    phi10: float = 0.0, phi20: float = 0.0, samples: int | None = None,
                    initial: SplineLaw | None = None, maxiter: int = 300,
                    tol: float = 1e-10) -> OptimalMotion:
    """The rest-to-rest move of given amplitudes and duration that minimizes an objective.

    Each joint's profile is a cubic spline on ``knots`` uniform intervals with ``s(0) = 0``,
    ``s(1) = 1`` and zero rates at both ends (``smooth=True`` also zeroes the accelerations);
    with ``over=("profile", "start")`` the start angles are optimized too. The objective is
    sampled at ``samples`` uniform times over the move (docs/theory.md §20.3):

    * ``"peak"``: the larger of peak ``|M1|`` and peak ``|M2|`` (N m), or of the motor-side
      torques ``tau1``, ``tau2`` when drives are given; minimized in epigraph form (a bound
      ``z`` and the constraints ``z >= +-M_j(t_m)``);
    * ``"rms"``: ``sqrt(1/T int (M1^2 + M2^2) dt)`` (N m);
    * ``"energy"``: ``int (M1^2 + M2^2) dt`` (N^2 m^2 s), the quadratic effort;
    * ``"angular_impulse"``: ``int |M0| dt`` (N m s), the angular impulse the platform's drive
      supplies in absolute value (``|M0|`` smoothed by 1e-3 of its start peak while
      optimizing; the value reported is the true one). Not the sweep's ``angular_impulse``,
      the signed ``int M0 dt``, which the end poses alone set on a platform turning at a
      constant rate (docs/theory.md §20.3);
    * ``"F_peak"``: the peak magnitude of the hinge force on the platform (N), epigraph form.

    Integrals use the trapezoidal rule on the samples. Gradients are exact: the core's
    derivatives of the torques (and loads) with respect to the joint states, chained with the
    spline basis. The optimizer is SciPy's SLSQP, started from the cubic ``3 tau^2 - 2 tau^3``
    (or ``initial``).

    Parameters
    ----------
    arm : Arm
        One design (no batch shape).
    platform : Platform
        A prescribed platform (not free); a station with the uniform field (derivatives through
        the central field's gradient are not available).
    A1, A2 : float
        Amplitudes of the move (rad).
    duration : float
        Duration of the move (s).
    objective : str, optional
        One of :data:`OBJECTIVES`.
    drives : tuple of two Drive, optional
        Drive trains: the peak, rms and energy objectives then use the motor-side torques.
    over : tuple of str, optional
        ``("profile",)`` or ``("profile", "start")``.
    knots : int, optional
        Uniform intervals of each profile, 1 to 29 (3 to 29 when smooth).
    smooth : bool, optional
        Zero accelerations at both ends.
    phi10, phi20 : float, optional
        The start angles (rad): fixed, or the optimizer's start with ``over`` including
        ``"start"``.
    samples : int, optional
        Sample count over the move, at least 2 per interval (default ``25 knots + 1``, so
        every knot is a sample).
    initial : SplineLaw, optional
        The profiles to start from (``knots`` intervals; admissible for ``smooth``).
    maxiter : int, optional
        The optimizer's iteration budget.
    tol : float, optional
        SLSQP's ``ftol`` on the objective scaled by its value at the start.

    Returns
    -------
    OptimalMotion
        The law, its objective, and the reports of every textbook profile on the same move.

    Raises
    ------
    ParameterError
        For an unknown objective or ``over``, a batched arm or platform, a free platform, a
        central field, or bad counts.
    """
    from scipy.optimize import minimize  # the optimizer: SciPy is a dependency of this call

    arm, over = _check(arm, platform, objective, over, drives)
    knots = _count("knots", knots)
    smooth = as_flag("smooth", smooth)
    least = 3 if smooth else 1
    if not least <= knots <= MAX_KNOTS:
        raise ParameterError(f"knots = {knots}: must lie in {least} to {MAX_KNOTS}",
                             name="knots", value=knots)
    amp = (float(as_real("A1", A1)), float(as_real("A2", A2)))  # type: ignore[arg-type]
    duration = float(as_real("duration", duration, positive=True))  # type: ignore[arg-type]
    start = (float(as_real("phi10", phi10)), float(as_real("phi20", phi20)))  # type: ignore[arg-type]
    n_samples = 25 * knots + 1 if samples is None else _count("samples", samples)
    if not 2 * knots + 1 <= n_samples <= 1_000_000:
        raise ParameterError(f"samples = {n_samples}: must lie in {2 * knots + 1} (two per "
                             "interval) to 1000000", name="samples", value=n_samples)
    check_search_size(objective, n_samples, knots, smooth, "start" in over)
    maxiter = _count("maxiter", maxiter)
    if maxiter > 100_000:
        raise ParameterError(f"maxiter = {maxiter}: at most 100000 (SLSQP's iteration count is "
                             "a 32-bit integer, and an evaluation is a core pass)",
                             name="maxiter", value=maxiter)
    tol = float(as_real("tol", tol, positive=True))  # type: ignore[arg-type]
    t = np.linspace(0.0, duration, n_samples)
    tau = t / duration
    vary_start = "start" in over
    problem = _Problem(arm=arm, platform=platform, amp=amp, duration=duration, start=start,
                       knots=knots, smooth=smooth, vary_start=vary_start, objective=objective,
                       t=t, weights=_trapezoid(t), basis=basis(knots, tau),
                       zmap=rest_to_rest_jacobian(knots, smooth))
    free = (np.concatenate([_start_free(knots, smooth)] * 2) if initial is None
            else _free_of(initial, knots, smooth))
    v0 = np.concatenate([free, list(start)]) if vary_start else free
    series0, _ = problem.evaluate(v0)
    if objective == "angular_impulse":
        peak_m0 = float(np.max(np.abs(series0["M0"])))
        # (any positive width serves where M0 vanishes: the objective is then zero)
        problem.delta = _DELTA * peak_m0 if peak_m0 > 1e-150 else 1.0
    scale = _objective_value(problem, series0, smoothed=True) or 1.0
    if not np.isfinite(scale):
        raise NonFiniteError(f"the start profile's {objective} is {scale}: the move is out of "
                             "the floating-point range (check duration and amplitudes)")
    cache: dict[bytes, tuple[Any, Any]] = {}
    # The best point evaluated (by the true objective): SLSQP's last iterate can be worse
    # than where it has been (a failed line search), and never worse than the start is kept.
    best: list[Any] = [_objective_value(problem, series0), v0]

    def at(v: NDArray[np.float64]) -> tuple[Any, Any]:
        key = v.tobytes()
        if key not in cache:
            cache.clear()
            cache[key] = problem.evaluate(v)
            value = _objective_value(problem, cache[key][0])
            if value < best[0]:
                best[:] = [value, v.copy()]
        return cache[key]

    nv = v0.size
    if nv == 0:  # one admissible profile (K = 1, or K = 3 with smooth): nothing to search
        res = _NoSearch()
    elif objective in ("peak", "F_peak"):
        # Epigraph: x = [v, z], minimize z (scaled) subject to z >= each sampled magnitude.
        def fun(x: NDArray[np.float64]) -> float:
            return float(x[-1])

        def jac(x: NDArray[np.float64]) -> NDArray[np.float64]:
            g = np.zeros_like(x)
            g[-1] = 1.0
            return g

        def cons(x: NDArray[np.float64]) -> NDArray[np.float64]:
            s, _ = at(x[:-1])
            return np.concatenate([x[-1] - m / scale for m in _magnitudes(s, objective)])

        def cons_jac(x: NDArray[np.float64]) -> NDArray[np.float64]:
            s, g = at(x[:-1])
            rows = [np.hstack([-d / scale, np.ones((d.shape[0], 1))])
                    for d in _magnitude_grads(s, g, objective)]
            return np.vstack(rows)

        x0 = np.concatenate([v0, [1.0]])
        res = minimize(fun, x0, jac=jac, method="SLSQP",
                       constraints=[{"type": "ineq", "fun": cons, "jac": cons_jac}],
                       options={"maxiter": maxiter, "ftol": tol})
        at(np.asarray(res.x[:nv], dtype=np.float64))
    else:
        def fun(x: NDArray[np.float64]) -> float:
            s, _ = at(x)
            return _objective_value(problem, s, smoothed=True) / scale

        def jac(x: NDArray[np.float64]) -> NDArray[np.float64]:
            s, g = at(x)
            return _smooth_gradient(problem, s, g) / scale

        res = minimize(fun, v0, jac=jac, method="SLSQP",
                       options={"maxiter": maxiter, "ftol": tol})
        at(np.asarray(res.x, dtype=np.float64))
    v = np.asarray(best[1], dtype=np.float64)
    law = problem.law(v)
    series, _ = at(v)
    value = _objective_value(problem, series)
    reports = {"optimal": _report("optimal", problem, series)}
    with warnings.catch_warnings():  # the amplitudes' UnitsWarning was given once, above
        warnings.simplefilter("ignore", UnitsWarning)
        for name in PROFILES:
            ptp = PointToPoint(amp[0], amp[1], duration, profile=name, phi10=start[0],
                               phi20=start[1])
            reports[name] = _report(name, problem, _series_of(problem, ptp))
    return OptimalMotion(law=law, objective=objective, value=value, reports=reports, t=t,
                         start=start, success=bool(res.success), message=str(res.message),
                         iterations=int(res.nit), evaluations=problem.evaluations, arm=arm,
                         platform=platform)


class _NoSearch:
    """SciPy's result where there is nothing to search."""

    success = True
    message = "one admissible profile: nothing to optimize"
    nit = 0


def _report(name: str, p: _Problem, s: dict[str, NDArray[np.float64]]) -> LawReport:
    m1, m2 = s["M1"], s["M2"]
    tau = ("tau1" in s) and (float(np.max(np.abs(s["tau1"]))),
                             float(np.max(np.abs(s["tau2"]))))
    return LawReport(name=name, objective=_objective_value(p, s),
                     M1_peak=float(np.max(np.abs(m1))), M2_peak=float(np.max(np.abs(m2))),
                     tau1_peak=tau[0] if tau else None, tau2_peak=tau[1] if tau else None)

