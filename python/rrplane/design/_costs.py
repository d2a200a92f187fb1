"""What a move costs beyond its objective (docs/theory.md §20.4): how far it swings past its
range, the torque jump where it leaves and reaches rest, the joints' and motors' peak speeds and
RMS torques; and the joint limits an optimal path keeps to.

The limits are linear constraints on the splines' control points: a uniform cubic B-spline
stays in the convex hull of its control points (its basis functions are non-negative and sum
to one), and both motor coordinates ``q1 = phi1`` and ``q2 = phi2 - phi1`` are such splines
on the same basis, so control points inside the limits keep the whole path inside them, at
every instant and not only at the samples.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Set
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..dynamics.inverse import inverse_dynamics
from ..errors import ParameterError
from ..model import JointStates, SplineLaw
from ..model.spline import rest_to_rest, rest_to_rest_jacobian

#: Dense samples per knot interval (and at least 16 intervals' worth) where a path's extremes
#: and peak speeds are looked for (a spline law's extremes are also found exactly).
DENSE_PER_INTERVAL = 64
#: How far past a limit (rad) a path may go: the optimizer's guarantee, checked densely.
LIMIT_TOL = 1e-9

Limits = tuple[tuple[float, float], tuple[float, float]]


def _bound(value: Any, where: str, default: float) -> float:
    """One bound of ``joint_limits``: a real number, or None / an infinity of the right sign
    for no bound."""
    if value is None:
        return default
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise ParameterError(f"joint_limits{where} = {value!r}: expected a number (rad) or None "
                             "for no bound", name="joint_limits", value=value)
    v = float(value)
    if math.isnan(v) or (math.isinf(v) and v != default):
        raise ParameterError(f"joint_limits{where} = {v}: expected a finite number (rad), or "
                             f"None (or {default}) for no bound", name="joint_limits", value=v)
    return v


def as_joint_limits(value: Any) -> Limits | None:
    """``joint_limits`` checked: two pairs ``(lo, hi)`` of the motor coordinates (rad), each
    bound a number or None (no bound), ``lo < hi``."""
    if value is None:
        return None
    shape = ("expected ((lo1, hi1), (lo2, hi2)) in the motors' coordinates q1 = phi1, "
             "q2 = phi2 - phi1 (rad; None for no bound)")
    if isinstance(value, (str, bytes, Mapping, Set)):
        raise ParameterError(f"joint_limits = {value!r}: {shape}", name="joint_limits",
                             value=value)
    try:
        pairs = [tuple(p) for p in value]
    except TypeError:
        pairs = []
    if len(pairs) != 2 or any(len(p) != 2 or isinstance(p, (str, bytes)) for p in pairs):
        raise ParameterError(f"joint_limits = {value!r}: {shape}", name="joint_limits",
                             value=value)
    out = []
    for j, (lo, hi) in enumerate(pairs):
        lo_f = _bound(lo, f"[{j}][0]", -math.inf)
        hi_f = _bound(hi, f"[{j}][1]", math.inf)
        if not lo_f < hi_f:
            raise ParameterError(f"joint_limits[{j}] = ({lo!r}, {hi!r}): q{j + 1}'s lower "
                                 "limit must be below its upper", name="joint_limits",
                                 value=(lo, hi))
        out.append((lo_f, hi_f))
    return out[0], out[1]


def check_ends(limits: Limits, start: tuple[float, float], amp: tuple[float, float]) -> None:
    """The move's start and end poses inside the limits, or a ParameterError naming them."""
    for where, (p1, p2) in (("start", start), ("end", (start[0] + amp[0], start[1] + amp[1]))):
        for j, q in enumerate((p1, p2 - p1)):
            lo, hi = limits[j]
            if not lo <= q <= hi:
                raise ParameterError(
                    f"joint_limits[{j}] = ({lo:g}, {hi:g}): the move's {where} pose has "
                    f"q{j + 1} = {q:.6g} rad outside them (q1 = phi1, q2 = phi2 - phi1)",
                    name="joint_limits", value=limits[j])


def limit_constraints(limits: Limits, amp: tuple[float, float], start: tuple[float, float],
                      knots: int, smooth: bool, vary_start: bool) -> tuple[NDArray[np.float64],
                                                                           NDArray[np.float64]]:
    """``(G, h)`` with ``G v + h >= 0`` keeping every control point of q1 and q2 inside the
    limits, for the design vector ``v = [free1, free2, (phi10, phi20)]``; each row in rad."""
    jac = rest_to_rest_jacobian(knots, smooth)
    n = jac.shape[1]
    base = rest_to_rest(np.zeros(n), knots, smooth)
    m = jac.shape[0]
    cols = 2 * n + (2 if vary_start else 0)
    # the control points of q_j are Q_j v + q_j0
    q1 = np.zeros((m, cols))
    q1[:, :n] = amp[0] * jac
    q1_0 = amp[0] * base + (0.0 if vary_start else start[0])
    q2 = np.zeros((m, cols))
    q2[:, n:2 * n] = amp[1] * jac
    q2[:, :n] -= amp[0] * jac
    q2_0 = (amp[1] - amp[0]) * base + (0.0 if vary_start else start[1] - start[0])
    if vary_start:
        q1[:, 2 * n] = 1.0
        q2[:, 2 * n] = -1.0
        q2[:, 2 * n + 1] = 1.0
    rows, consts = [], []
    for (lo, hi), a, a0 in ((limits[0], q1, q1_0), (limits[1], q2, q2_0)):
        if math.isfinite(lo):
            rows.append(a)
            consts.append(a0 - lo)
        if math.isfinite(hi):
            rows.append(-a)
            consts.append(hi - a0)
    if not rows:
        return np.zeros((0, cols)), np.zeros(0)
    return np.vstack(rows), np.concatenate(consts)


def feasible_start(g: NDArray[np.float64], h: NDArray[np.float64],
                   v0: NDArray[np.float64]) -> NDArray[np.float64] | None:
    """The point nearest ``v0`` (in the 1-norm) with ``G v + h >= 0``, or None if there is none
    (a linear program: ``v0`` itself when it is inside)."""
    if g.shape[0] == 0 or np.min(g @ v0 + h) >= 0:
        return v0
    from scipy.optimize import linprog

    n = v0.size
    # v = v0 + p - m, p, m >= 0; minimize sum(p + m) s.t. -G (p - m) <= G v0 + h
    cost = np.ones(2 * n)
    a_ub = np.hstack([-g, g])
    res = linprog(cost, A_ub=a_ub, b_ub=g @ v0 + h, bounds=(0, None), method="highs")
    if res.status != 0:
        return None
    v = v0 + res.x[:n] - res.x[n:]
    return v if np.min(g @ v + h) >= -1e-12 else None


def spline_range(coef: NDArray[np.float64]) -> tuple[float, float]:
    """The exact minimum and maximum over ``[0, 1]`` of the uniform cubic B-spline with these
    control points (per interval a cubic; its extremes at the ends or where its derivative, a
    quadratic, vanishes)."""
    c = np.asarray(coef, dtype=np.float64)
    p0, p1, p2, p3 = c[:-3], c[1:-2], c[2:-1], c[3:]
    a0 = (p0 + 4 * p1 + p2) / 6
    a1 = (p2 - p0) / 2
    a2 = (p0 - 2 * p1 + p2) / 2
    a3 = (-p0 + 3 * p1 - 3 * p2 + p3) / 6
    cands = [a0, a0 + a1 + a2 + a3]
    # roots of a1 + 2 a2 u + 3 a3 u^2 in [0, 1]
    qa, qb, qc = 3 * a3, 2 * a2, a1
    disc = qb * qb - 4 * qa * qc
    with np.errstate(divide="ignore", invalid="ignore"):
        sq = np.sqrt(np.maximum(disc, 0.0))
        big = np.abs(qa) > 1e-14 * (np.abs(qb) + np.abs(qc) + 1e-300)
        roots = [np.where(big, (-qb + sq) / (2 * qa), -qc / qb),
                 np.where(big, (-qb - sq) / (2 * qa), -qc / qb)]
    for u in roots:
        ok = np.isfinite(u) & (u >= 0) & (u <= 1) & (disc >= 0)
        uu = np.where(ok, u, 0.0)
        cands.append(np.where(ok, a0 + uu * (a1 + uu * (a2 + uu * a3)), a0))
    allc = np.concatenate(cands)
    return float(np.min(allc)), float(np.max(allc))


def linear(g: NDArray[np.float64], h: NDArray[np.float64]) -> list[dict[str, Any]]:
    """SLSQP's form of the linear constraints ``G x + h >= 0`` (none when there are none)."""
    if not h.size:
        return []
    return [{"type": "ineq", "fun": lambda x: g @ x + h, "jac": lambda x: g}]


def inside_start(g: NDArray[np.float64], h: NDArray[np.float64], v0: NDArray[np.float64],
            knots: int, smooth: bool, vary_start: bool) -> NDArray[np.float64]:
    """A start inside the joint limits' constraints: ``v0``, or the nearest point that is."""
    if not h.size or np.min(g @ v0 + h) >= 0:
        return v0
    if not v0.size:  # one admissible profile: the final check of its path decides
        return v0
    v = feasible_start(g, h, v0)
    if v is None:
        raise ParameterError(
            f"joint_limits: no rest-to-rest spline of {knots} intervals"
            f"{' (smooth)' if smooth else ''} has its control points inside them (the "
            "condition that keeps the whole path inside, docs/theory.md §20.4); a limit at a "
            "start or end angle forces a zero acceleration there: widen the limits, or give "
            "more knots", name="joint_limits", value=(knots, vary_start))
    return v


def dense_times(duration: float, knots: int) -> NDArray[np.float64]:
    """Times at which a path's extremes and peak speeds are looked for."""
    return np.linspace(0.0, duration, DENSE_PER_INTERVAL * max(knots, 16) + 1)


def _past(lo: float, hi: float, low: float, high: float) -> float:
    """How far ``[low, high]`` reaches beyond ``[lo, hi]`` (0 inside)."""
    return float(max(0.0, high - hi, lo - low))


def path_ranges(law: Any, dense: Any) -> dict[str, tuple[float, float]]:
    """The ranges of phi1, phi2 and q2 over the move: on the dense samples, and for a spline law
    its exact extremes too."""
    q2 = dense.phi2 - dense.phi1
    out = {k: (float(np.min(v)), float(np.max(v)))
           for k, v in (("phi1", dense.phi1), ("phi2", dense.phi2), ("q2", q2))}
    if isinstance(law, SplineLaw):
        a1, a2 = float(law.A1), float(law.A2)
        p10, p20 = float(law.phi10), float(law.phi20)
        c1, c2 = np.asarray(law.coef1, float), np.asarray(law.coef2, float)
        for k, coef, off in (("phi1", a1 * c1, p10), ("phi2", a2 * c2, p20),
                             ("q2", a2 * c2 - a1 * c1, p20 - p10)):
            lo, hi = spline_range(coef)
            out[k] = (min(out[k][0], off + lo), max(out[k][1], off + hi))
    return out


def costs(arm: Any, platform: Any, law: Any, t: NDArray[np.float64], knots: int,
          amp: tuple[float, float], limits: Limits | None,
          series: dict[str, NDArray[np.float64]], weights: NDArray[np.float64]
          ) -> dict[str, Any]:
    """A law's costs on the move (docs/theory.md §20.4): overshoot of phi1, phi2 and q2 (rad),
    the torque jumps at both ends (N m), peak joint speeds (rad/s), with drives the motors' peak
    speeds (rad/s) and RMS torques (N m), and with limits the largest excursion past them
    (rad). ``series`` are the law's torques at ``t`` (``M1 M2``, with drives ``tau1 tau2``),
    already computed for its objective, and ``weights`` the trapezoid weights of ``t``."""
    duration = float(t[-1])
    dense_t = dense_times(duration, knots)
    dense = law.states(dense_t)
    p10, p20 = float(law.phi10), float(law.phi20)
    ranges = path_ranges(law, dense)
    out: dict[str, Any] = {}
    for key, name, p0, a in (("overshoot1", "phi1", p10, amp[0]),
                             ("overshoot2", "phi2", p20, amp[1]),
                             ("overshoot_q2", "q2", p20 - p10, amp[1] - amp[0])):
        out[key] = _past(min(p0, p0 + a), max(p0, p0 + a), *ranges[name])
    out["qdot1_peak"] = float(np.max(np.abs(dense.dphi1)))
    out["qdot2_peak"] = float(np.max(np.abs(dense.dphi2 - dense.dphi1)))
    if limits is not None:
        out["limit_excess"] = max(_past(*limits[0], *ranges["phi1"]),
                                  _past(*limits[1], *ranges["q2"]))
    # The torque jump where the move leaves rest and where it reaches it: the move's torque
    # there (the law's one-sided accelerations) against the torque that holds the arm at rest
    # in the same pose at the same time; motor-side torques with drives.
    drives = arm.drives is not None
    k1, k2 = ("tau1", "tau2") if drives else ("M1", "M2")
    for name, i, pose in (("jump_start", 0, (p10, p20)),
                          ("jump_end", -1, (p10 + amp[0], p20 + amp[1]))):
        rest = JointStates(np.full(1, pose[0]), np.full(1, pose[1]), np.zeros(1), np.zeros(1),
                           np.zeros(1), np.zeros(1))
        held = inverse_dynamics(arm, platform, rest, t[[i]])
        out[name] = float(max(abs(float(series[k][i]) - float(getattr(held, k)[0]))
                              for k in (k1, k2)))
    if drives:
        rd = inverse_dynamics(arm, platform, law, dense_t)
        out["w1_peak"], out["w2_peak"] = (float(np.max(np.abs(np.asarray(w))))
                                          for w in (rd.w1, rd.w2))
        out["tau1_rms"], out["tau2_rms"] = (_rms(series[k], weights, duration)
                                            for k in ("tau1", "tau2"))
    return out


def _rms(x: NDArray[np.float64], w: NDArray[np.float64], duration: float) -> float:
    """``sqrt(int x^2 dt / duration)`` with the trapezoid weights ``w``, scaled by the peak so
    that finite samples (a friction of 1e200 N m) do not square past the float range."""
    peak = float(np.max(np.abs(x)))
    if peak == 0.0 or not math.isfinite(peak):
        return peak
    return peak * float(np.sqrt(w @ (x / peak) ** 2 / duration))
