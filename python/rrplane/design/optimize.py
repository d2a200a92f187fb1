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
from ._costs import (
    LIMIT_TOL,
    Limits,
    as_joint_limits,
    check_ends,
    costs,
    inside_start,
    limit_constraints,
    linear,
)
from ._problem import (
    OBJECTIVES,
    _free_of,
    _magnitude_grads,
    _magnitudes,
    _objective_value,
    _Problem,
    _series_of,
    _smooth_gradient,
    _start_free,
    _trapezoid,
    check_call,
    check_search_size,
)

__all__ = ["OBJECTIVES", "LawReport", "OptimalMotion", "optimize_motion"]

#: Units of each objective.
OBJECTIVE_UNITS = {"peak": "N m", "rms": "N m", "energy": "N^2 m^2 s",
                   "angular_impulse": "N m s", "F_peak": "N"}
#: The smoothing of ``|M0|`` in the angular-impulse objective, relative to the start's peak.
_DELTA = 1e-3
#: How far (rad) a control point may sit past a joint limit at a point kept as the best: SLSQP
#: satisfies its linear constraints to rounding, far inside the 1e-9 rad guaranteed.
_SLACK = 1e-11


@dataclass(frozen=True)
class LawReport:
    """One law's figures on the move: objective, peak torques and costs (docs/theory.md §20.4).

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
    overshoot1, overshoot2 : float
        How far ``phi1``, ``phi2`` go beyond the closed interval between their start and end
        angles (rad; 0 when the path stays inside).
    overshoot_q2 : float
        The same for the second motor's joint angle ``q2 = phi2 - phi1`` (rad).
    jump_start, jump_end : float
        The torque step where the move leaves rest and where it reaches it: the larger over
        the two joints of ``|M_j - M_j,rest|`` at ``t = 0`` and ``t = T`` against the torque
        holding the same pose at rest (N m; the motor-side ``tau`` with drives). 0 for a move
        with zero end accelerations.
    qdot1_peak, qdot2_peak : float
        Peak ``|q1'|``, ``|q2'|`` (rad/s), the joint speeds (``q2' = phi2' - phi1'``).
    w1_peak, w2_peak : float or None
        Peak motor speeds ``|w1|``, ``|w2|`` (rad/s) when drives are given.
    tau1_rms, tau2_rms : float or None
        RMS motor-side torques over the move (N m) when drives are given.
    limit_excess : float or None
        With ``joint_limits``: how far the path goes past them (rad; 0 inside).
    """

    name: str
    objective: float
    M1_peak: float
    M2_peak: float
    tau1_peak: float | None = None
    tau2_peak: float | None = None
    overshoot1: float = 0.0
    overshoot2: float = 0.0
    overshoot_q2: float = 0.0
    jump_start: float = 0.0
    jump_end: float = 0.0
    qdot1_peak: float = 0.0
    qdot2_peak: float = 0.0
    w1_peak: float | None = None
    w2_peak: float | None = None
    tau1_rms: float | None = None
    tau2_rms: float | None = None
    limit_excess: float | None = None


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
    joint_limits : tuple of two (lo, hi) pairs or None
        The joint limits the path was kept inside (rad; ``-inf``, ``inf`` for no bound), in
        the motors' coordinates ``q1 = phi1``, ``q2 = phi2 - phi1``.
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
    joint_limits: Limits | None = None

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
            One row per law (the optimum and every textbook profile): the objective, peak
            ``|M1|``, ``|M2|``, the overshoots of ``phi1``, ``phi2``, ``q2``, the torque
            jumps at start and end, peak joint speeds, with drives the motor-side peak and RMS
            torques and peak motor speeds, and with joint limits the excursion past them
            (docs/theory.md §20.4); a second header line gives the units.
        """
        drives = self.reports["optimal"].tau1_peak is not None
        limits = self.reports["optimal"].limit_excess is not None
        cols = [(self.objective, OBJECTIVE_UNITS[self.objective], "objective"),
                ("|M1|pk", "N m", "M1_peak"), ("|M2|pk", "N m", "M2_peak")]
        if drives:
            cols += [("|tau1|pk", "N m", "tau1_peak"), ("|tau2|pk", "N m", "tau2_peak"),
                     ("tau1rms", "N m", "tau1_rms"), ("tau2rms", "N m", "tau2_rms")]
        jump = "N m"
        cols += [("over1", "rad", "overshoot1"), ("over2", "rad", "overshoot2"),
                 ("over_q2", "rad", "overshoot_q2"), ("jump0", jump, "jump_start"),
                 ("jumpT", jump, "jump_end"), ("|q1'|pk", "rad/s", "qdot1_peak"),
                 ("|q2'|pk", "rad/s", "qdot2_peak")]
        if drives:
            cols += [("|w1|pk", "rad/s", "w1_peak"), ("|w2|pk", "rad/s", "w2_peak")]
        if limits:
            cols += [("past_lim", "rad", "limit_excess")]
        # every cell after a space: a wide value (1.875e+300) never runs into its neighbour
        width = [max(11, len(h) + 1, len(u) + 3) for h, u, _ in cols]
        rows = ["law".ljust(20) + "".join(" " + h.rjust(w) for (h, _, _), w in zip(cols, width)),
                "".ljust(20) + "".join(" " + f"({u})".rjust(w)
                                       for (_, u, _), w in zip(cols, width))]
        for r in sorted(self.reports.values(), key=lambda r: r.objective):
            rows.append(r.name.ljust(20) + "".join(
                " " + f"{getattr(r, k):.5g}".rjust(w) for (_, _, k), w in zip(cols, width)))
        return "\n".join(rows)


def optimize_motion(arm: Arm, platform: Platform, A1: float, A2: float,  # noqa: N803
                    duration: float, *, objective: str = "peak", drives: Any = None,
                    over: tuple[str, ...] = ("profile",), knots: int = 8, smooth: bool = False,
                    phi10: float = 0.0, phi20: float = 0.0, samples: int | None = None,
                    initial: SplineLaw | None = None, maxiter: int = 300,
                    tol: float = 1e-10, joint_limits: Any = None) -> OptimalMotion:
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
    joint_limits : tuple of two (lo, hi) pairs, optional
        Limits of the motors' joint angles ``((lo1, hi1), (lo2, hi2))`` (rad), in the joint
        coordinates ``q1 = phi1``, ``q2 = phi2 - phi1`` (as URDF limits are); None for a bound
        means none. The path is kept inside at every instant, not only at the samples (to
        1e-9 rad), by linear constraints on the splines' control points (their convex hull,
        docs/theory.md §20.4); the start and end poses must lie inside (and the given start
        pose with ``over`` including ``"start"``).

    Returns
    -------
    OptimalMotion
        The law, its objective, and the reports of every textbook profile on the same move.

    Raises
    ------
    ParameterError
        For an unknown objective or ``over``, a batched arm or platform, a free platform, a
        central field, bad counts, or joint limits that are malformed, exclude the start or
        end pose, or leave no spline of ``knots`` intervals provably inside.
    """
    from scipy.optimize import minimize  # the optimizer: SciPy is a dependency of this call

    arm, over = check_call(arm, platform, objective, over, drives)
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
    limits = as_joint_limits(joint_limits)
    if limits is not None:
        check_ends(limits, start, amp)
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
    g_lim, h_lim = (limit_constraints(limits, amp, start, knots, smooth, vary_start)
                    if limits is not None else (np.zeros((0, v0.size)), np.zeros(0)))
    v0 = inside_start(g_lim, h_lim, v0, knots, smooth, vary_start)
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
            inside = not h_lim.size or np.min(g_lim @ v + h_lim) >= -_SLACK
            if value < best[0] and inside:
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
        g_x = np.hstack([g_lim, np.zeros((g_lim.shape[0], 1))])
        res = minimize(fun, x0, jac=jac, method="SLSQP",
                       constraints=[{"type": "ineq", "fun": cons, "jac": cons_jac},
                                    *linear(g_x, h_lim)],
                       options={"maxiter": maxiter, "ftol": tol})
        at(np.asarray(res.x[:nv], dtype=np.float64))
    else:
        def fun(x: NDArray[np.float64]) -> float:
            s, _ = at(x)
            return _objective_value(problem, s, smoothed=True) / scale

        def jac(x: NDArray[np.float64]) -> NDArray[np.float64]:
            s, g = at(x)
            return _smooth_gradient(problem, s, g) / scale

        res = minimize(fun, v0, jac=jac, method="SLSQP", constraints=linear(g_lim, h_lim),
                       options={"maxiter": maxiter, "ftol": tol})
        at(np.asarray(res.x, dtype=np.float64))
    v = np.asarray(best[1], dtype=np.float64)
    law = problem.law(v)
    series, _ = at(v)
    value = _objective_value(problem, series)
    reports = {"optimal": _report("optimal", problem, series, law, limits)}
    excess = reports["optimal"].limit_excess
    if excess is not None and excess > LIMIT_TOL:  # outside: nothing admissible was found
        what = (f"the one admissible profile of {knots} intervals" if nv == 0
                else "the best path the search found")
        raise ParameterError(f"joint_limits: {what} goes {excess:.3g} rad past them; widen "
                             "them or give more knots", name="joint_limits", value=limits)
    with warnings.catch_warnings():  # the amplitudes' UnitsWarning was given once, above
        warnings.simplefilter("ignore", UnitsWarning)
        for name in PROFILES:
            ptp = PointToPoint(amp[0], amp[1], duration, profile=name, phi10=start[0],
                               phi20=start[1])
            reports[name] = _report(name, problem, _series_of(problem, ptp), ptp, limits)
    return OptimalMotion(law=law, objective=objective, value=value, reports=reports, t=t,
                         start=start, success=bool(res.success), message=str(res.message),
                         iterations=int(res.nit), evaluations=problem.evaluations, arm=arm,
                         platform=platform, joint_limits=limits)


class _NoSearch:
    """SciPy's result where there is nothing to search."""

    success = True
    message = "one admissible profile: nothing to optimize"
    nit = 0


def _report(name: str, p: _Problem, s: dict[str, NDArray[np.float64]], law: Any,
            limits: Limits | None) -> LawReport:
    m1, m2 = s["M1"], s["M2"]
    tau = ("tau1" in s) and (float(np.max(np.abs(s["tau1"]))),
                             float(np.max(np.abs(s["tau2"]))))
    return LawReport(name=name, objective=_objective_value(p, s),
                     M1_peak=float(np.max(np.abs(m1))), M2_peak=float(np.max(np.abs(m2))),
                     tau1_peak=tau[0] if tau else None, tau2_peak=tau[1] if tau else None,
                     **costs(p.arm, p.platform, law, p.t, p.knots, p.amp, limits, s, p.weights))
