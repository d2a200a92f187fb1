"""The sampled problem of :func:`rrplane.optimize_motion` (docs/theory.md §20.3): the design
vector's spline law, the objective's series and their exact derivatives (from the core's joint
state derivatives chained through the spline basis), and the starting point."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..dynamics.inverse import inverse_dynamics
from ..errors import ParameterError
from ..model import Arm, Platform, SplineLaw
from ..model.spline import (
    basis,
    cubic_coefficients,
    free_count,
    free_of,
    rest_to_rest,
    rest_to_rest_jacobian,
)

#: The objectives :func:`rrplane.optimize_motion` minimizes (docs/theory.md §20.3).
OBJECTIVES: tuple[str, ...] = ("peak", "rms", "energy", "angular_impulse", "F_peak")
#: What it may vary: the profiles, and the start pose.
OVER: tuple[str, ...] = ("profile", "start")

#: The joint states the core differentiates by.
_STATES = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")


def check_call(arm: Any, platform: Any, objective: Any, over: Any, drives: Any) -> tuple[
        Arm, tuple[str, ...]]:
    """The models, objective and ``over`` of :func:`rrplane.optimize_motion` checked; the arm
    with its drives."""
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


@dataclass
class _Problem:
    """The sampled problem: fixed inputs, the basis, and the map from the design vector."""

    arm: Arm
    platform: Platform
    amp: tuple[float, float]
    duration: float
    start: tuple[float, float]
    knots: int
    smooth: bool
    vary_start: bool
    objective: str
    t: NDArray[np.float64]
    weights: NDArray[np.float64]
    basis: tuple[NDArray[np.float64], ...]
    zmap: NDArray[np.float64]
    delta: float = 0.0
    evaluations: int = 0

    @property
    def n_free(self) -> int:
        return free_count(self.knots, self.smooth)

    def law(self, v: NDArray[np.float64]) -> SplineLaw:
        n = self.n_free
        c1, c2 = (rest_to_rest(v[j * n:(j + 1) * n], self.knots, self.smooth) for j in (0, 1))
        p0 = (v[2 * n], v[2 * n + 1]) if self.vary_start else self.start
        return SplineLaw(self.amp[0], self.amp[1], self.duration, c1, c2, phi10=p0[0],
                         phi20=p0[1])

    def evaluate(self, v: NDArray[np.float64]) -> tuple[dict[str, NDArray[np.float64]],
                                                         dict[str, NDArray[np.float64]]]:
        """The objective's series at the samples and their derivatives by the design vector
        (each ``(n_samples, n_vars)``)."""
        self.evaluations += 1
        law = self.law(v)
        states = law.states(self.t)
        needs_loads = self.objective in ("angular_impulse", "F_peak")
        res = inverse_dynamics(self.arm, self.platform, states, self.t, loads=needs_loads,
                               wrt=_STATES)
        assert res.grad is not None  # asked for
        drives = self.arm.drives is not None
        names = ("tau1", "tau2", "M1", "M2") if drives else ("M1", "M2")
        series = {k: np.asarray(getattr(res, k)) for k in names}
        if needs_loads:
            loads = res.loads
            series.update(Fx=loads.Fx, Fy=loads.Fy, M0=loads.M0)
        b, db, ddb = self.basis
        n = self.n_free
        cols = 2 * n + (2 if self.vary_start else 0)
        grads = {}
        for k in series:
            g = np.zeros((self.t.size, cols))
            for i in (0, 1):
                d = [_grad_of(res.grad[s], k) for s in (f"phi{i + 1}", f"dphi{i + 1}",
                                                         f"ddphi{i + 1}")]
                a, tt = self.amp[i], self.duration
                dc = a * (d[0][:, None] * b + d[1][:, None] * db / tt
                          + d[2][:, None] * ddb / (tt * tt))
                g[:, i * n:(i + 1) * n] = dc @ self.zmap
                if self.vary_start:
                    g[:, 2 * n + i] = d[0]
            grads[k] = g
        return series, grads


#: The largest SLSQP subproblem of an epigraph objective (constraints times variables): SciPy
#: solves each in one C call that holds the interpreter (about 4e-6 s per unit on a busy
#: 2-core machine), so a larger one would leave Ctrl-C unanswered for seconds.
EPIGRAPH_BUDGET = 200_000


def check_search_size(objective: str, samples: int, knots: int, smooth: bool,
                      vary_start: bool) -> None:
    """Refuse an epigraph search (``peak``, ``F_peak``: two constraints per sample) whose
    subproblem would run for seconds in one uninterruptible SciPy call.

    Parameters
    ----------
    objective : str
        The objective.
    samples, knots : int
        The samples of the move and the spline's intervals.
    smooth, vary_start : bool
        The profile's options (they set the number of variables).

    Raises
    ------
    ParameterError
        ``samples`` too many for the objective (the message gives the most it takes).
    """
    if objective not in ("peak", "F_peak"):
        return
    n = 2 * free_count(knots, smooth) + (2 if vary_start else 0) + 1
    most = EPIGRAPH_BUDGET // (2 * n)
    if samples > most:
        raise ParameterError(
            f"samples = {samples}: objective={objective!r} with {knots} knots takes at most "
            f"{most} samples (its SLSQP subproblem has 2 constraints per sample and {n} "
            "variables, solved by SciPy in one call that does not answer Ctrl-C: it would run "
            "for seconds); give fewer samples or knots, or objective='rms'", name="samples",
            value=samples)


def _grad_of(gradient: Any, name: str) -> NDArray[np.float64]:
    """One output's derivative from a :class:`rrplane.Gradient` (loads by their names)."""
    if name in ("Fx", "Fy", "M0"):
        return np.asarray(getattr(gradient.loads, name))
    value = getattr(gradient, name, None)
    if value is None:
        raise ParameterError(f"drives: the derivatives of {name} are not available",
                             name="drives", value=name)
    return np.asarray(value)


def _objective_value(p: _Problem, series: dict[str, NDArray[np.float64]],
                     smoothed: bool = False) -> float:
    """The objective of sampled series (the true one, or the smoothed form minimized)."""
    j1, j2 = (series["tau1"], series["tau2"]) if "tau1" in series else (series["M1"],
                                                                          series["M2"])
    w = p.weights
    if p.objective == "peak":
        return float(max(np.max(np.abs(j1)), np.max(np.abs(j2))))
    if p.objective == "F_peak":
        return float(np.max(np.hypot(series["Fx"], series["Fy"])))
    if p.objective == "energy":
        return float(w @ (j1 ** 2 + j2 ** 2))
    if p.objective == "rms":
        return float(np.sqrt(w @ (j1 ** 2 + j2 ** 2) / p.duration))
    m0 = series["M0"]
    if smoothed:
        return float(w @ (np.sqrt(m0 ** 2 + p.delta ** 2) - p.delta))
    return float(w @ np.abs(m0))


def _smooth_gradient(p: _Problem, series: dict[str, NDArray[np.float64]],
                     grads: dict[str, NDArray[np.float64]]) -> NDArray[np.float64]:
    """The gradient of a smooth objective (rms, energy, angular_impulse) by the design."""
    k1, k2 = ("tau1", "tau2") if "tau1" in series else ("M1", "M2")
    w = p.weights
    if p.objective in ("energy", "rms"):
        e = w @ (series[k1] ** 2 + series[k2] ** 2)
        de = 2 * ((w * series[k1]) @ grads[k1] + (w * series[k2]) @ grads[k2])
        if p.objective == "energy":
            return np.asarray(de)
        rms = np.sqrt(e / p.duration)
        return np.asarray(de / (2 * p.duration * rms)) if rms > 0 else np.zeros_like(de)
    m0 = series["M0"]
    return np.asarray((w * m0 / np.sqrt(m0 ** 2 + p.delta ** 2)) @ grads["M0"])


def _trapezoid(t: NDArray[np.float64]) -> NDArray[np.float64]:
    w = np.zeros_like(t)
    h = np.diff(t)
    w[:-1] += h / 2
    w[1:] += h / 2
    return w


def _start_free(knots: int, smooth: bool) -> NDArray[np.float64]:
    """The start profile's free variables: the cubic ``3 tau^2 - 2 tau^3`` (exact), or with
    ``smooth`` the least-squares fit of the 3-4-5 polynomial in the admissible space."""
    if not smooth:
        return free_of(cubic_coefficients(knots), knots)
    n = free_count(knots, smooth)
    tau = np.linspace(0.0, 1.0, 20 * knots + 1)
    b = basis(knots, tau)[0]
    z = rest_to_rest_jacobian(knots, smooth)
    base = rest_to_rest(np.zeros(n), knots, smooth)
    target = 10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5
    fit = np.linalg.lstsq(b @ z, target - b @ base, rcond=None)[0]
    return np.asarray(fit, dtype=np.float64)


def _free_of(law: SplineLaw, knots: int, smooth: bool) -> NDArray[np.float64]:
    """The free variables of an initial law's profiles (which must be admissible)."""
    if not isinstance(law, SplineLaw):
        raise ParameterError(f"initial = {law!r}: expected a rrplane.SplineLaw", name="initial",
                             value=law)
    if law.knots != knots:
        raise ParameterError(f"initial: a SplineLaw of {law.knots} intervals, expected knots = "
                             f"{knots}", name="initial", value=law.knots)
    out = []
    for name, c in (("coef1", law.coef1), ("coef2", law.coef2)):
        try:
            out.append(free_of(c, knots, smooth))
        except ParameterError as exc:
            raise ParameterError(f"initial.{name}: {exc}", name=f"initial.{name}",
                                 value=c) from None
    return np.concatenate(out)


def _magnitudes(s: dict[str, NDArray[np.float64]], objective: str) -> list[NDArray[np.float64]]:
    """The sampled magnitudes an epigraph bounds: +-M1, +-M2 (or tau), or |F|."""
    if objective == "F_peak":
        return [np.hypot(s["Fx"], s["Fy"])]
    k1, k2 = ("tau1", "tau2") if "tau1" in s else ("M1", "M2")
    return [s[k1], -s[k1], s[k2], -s[k2]]


def _magnitude_grads(s: dict[str, NDArray[np.float64]], g: dict[str, NDArray[np.float64]],
                     objective: str) -> list[NDArray[np.float64]]:
    """The derivatives of :func:`_magnitudes` by the design vector."""
    if objective == "F_peak":
        f = np.maximum(np.hypot(s["Fx"], s["Fy"]), 1e-300)
        return [(s["Fx"] / f)[:, None] * g["Fx"] + (s["Fy"] / f)[:, None] * g["Fy"]]
    k1, k2 = ("tau1", "tau2") if "tau1" in s else ("M1", "M2")
    return [g[k1], -g[k1], g[k2], -g[k2]]


def _series_of(p: _Problem, law: Any) -> dict[str, NDArray[np.float64]]:
    """A law's sampled series on the problem's samples (no derivatives)."""
    loads = p.objective in ("angular_impulse", "F_peak")
    res = inverse_dynamics(p.arm, p.platform, law, p.t, loads=loads)
    names = ("tau1", "tau2", "M1", "M2") if p.arm.drives is not None else ("M1", "M2")
    out = {k: np.asarray(getattr(res, k)) for k in names}
    if loads:
        out.update(Fx=res.loads.Fx, Fy=res.loads.Fy, M0=res.loads.M0)
    return out
