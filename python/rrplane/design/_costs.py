"""What a move costs beyond its objective (docs/theory.md §20.3): how far it swings past its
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
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._params import as_real
from ..dynamics.inverse import inverse_dynamics
from ..errors import ParameterError
from ..model import JointStates
from ..model.spline import rest_to_rest, rest_to_rest_jacobian

#: Dense samples per knot interval (and at least this many in all) where a path's extremes are
#: looked for: the spline between them is a cubic that moves far less than the tolerance.
DENSE_PER_INTERVAL = 64


def as_joint_limits(value: Any) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """``joint_limits`` checked: two pairs ``(lo, hi)`` of the motor coordinates (rad), each
    bound a number or None (no bound), ``lo < hi``."""
    if value is None:
        return None
    try:
        pairs = [tuple(p) for p in value]
    except TypeError:
        pairs = []
    if len(pairs) != 2 or any(len(p) != 2 for p in pairs) or isinstance(value, (str, bytes)):
        raise ParameterError(f"joint_limits = {value!r}: expected ((lo1, hi1), (lo2, hi2)) in "
                             "the motors' coordinates q1 = phi1, q2 = phi2 - phi1 (rad; None "
                             "for no bound)", name="joint_limits", value=value)
    out = []
    for j, (lo, hi) in enumerate(pairs, 1):
        lo_f = -math.inf if lo is None else as_real(f"joint_limits[{j - 1}][0]", lo)
        hi_f = math.inf if hi is None else as_real(f"joint_limits[{j - 1}][1]", hi)
        assert lo_f is not None and hi_f is not None
        if math.isnan(lo_f) or math.isnan(hi_f) or not lo_f < hi_f:
            raise ParameterError(f"joint_limits[{j - 1}] = ({lo!r}, {hi!r}): q{j}'s lower "
                                 "limit must be below its upper", name="joint_limits",
                                 value=(lo, hi))
        out.append((float(lo_f), float(hi_f)))
    return out[0], out[1]


def check_ends(limits: tuple[tuple[float, float], tuple[float, float]],
               start: tuple[float, float], amp: tuple[float, float]) -> None:
    """The move's start and end poses inside the limits, or a ParameterError naming them."""
    for where, (p1, p2) in (("start", start), ("end", (start[0] + amp[0], start[1] + amp[1]))):
        for j, q in enumerate((p1, p2 - p1), 1):
            lo, hi = limits[j - 1]
            if not lo <= q <= hi:
                raise ParameterError(
                    f"joint_limits[{j - 1}] = ({lo:g}, {hi:g}): the move's {where} has q{j} = "
                    f"{q:.6g} rad outside them (q1 = phi1, q2 = phi2 - phi1)",
                    name="joint_limits", value=limits[j - 1])


def limit_constraints(limits: tuple[tuple[float, float], tuple[float, float]],
                      amp: tuple[float, float], start: tuple[float, float], knots: int,
                      smooth: bool, vary_start: bool) -> tuple[NDArray[np.float64],
                                                               NDArray[np.float64]]:
    """``(G, h)`` with ``G v + h >= 0`` keeping every control point of q1 and q2 inside the
    limits, for the design vector ``v = [free1, free2, (phi10, phi20)]``."""
    jac = rest_to_rest_jacobian(knots, smooth)
    n = jac.shape[1]
    base = rest_to_rest(np.zeros(n), knots, smooth)
    m = jac.shape[0]
    cols = 2 * n + (2 if vary_start else 0)
    # q_k = Q v + q0 per control point k, for q1 and q2
    q1 = np.zeros((m, cols))
    q1[:, :n] = amp[0] * jac
    q1_0 = amp[0] * base + (0.0 if vary_start else start[0])
    q2 = np.zeros((m, cols))
    q2[:, n:2 * n] = amp[1] * jac
    q2[:, :n] -= amp[0] * jac
    q2_0 = (amp[1] - amp[0]) * base + (0.0 if vary_start else start[1] - start[0])
    if vary_start:
        q1[:, 2 * n] = 1.0
        q2[:, 2 * n] -= 1.0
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


def dense_times(duration: float, knots: int) -> NDArray[np.float64]:
    """Times at which a path's extremes are looked for."""
    return np.linspace(0.0, duration, DENSE_PER_INTERVAL * max(knots, 16) + 1)


def costs(arm: Any, platform: Any, law: Any, t: NDArray[np.float64], knots: int,
          amp: tuple[float, float], start: tuple[float, float],
          limits: tuple[tuple[float, float], tuple[float, float]] | None) -> dict[str, Any]:
    """A law's costs on the move: overshoot (rad), the torque jumps at both ends (N m), peak
    joint speeds (rad/s), with drives the motors' peak speeds (rad/s) and RMS torques (N m),
    and with limits the largest excursion past them (rad)."""
    dense = law.states(dense_times(float(t[-1]), knots))
    phi0 = getattr(law, "phi10", start[0]), getattr(law, "phi20", start[1])
    out: dict[str, Any] = {}
    for j, (p, a, p0) in enumerate(((dense.phi1, amp[0], phi0[0]),
                                    (dense.phi2, amp[1], phi0[1])), 1):
        lo, hi = min(p0, p0 + a), max(p0, p0 + a)
        out[f"overshoot{j}"] = float(max(0.0, np.max(p) - hi, lo - np.min(p)))
    q = (dense.phi1, dense.phi2 - dense.phi1)
    qdot = (dense.dphi1, dense.dphi2 - dense.dphi1)
    out["qdot1_peak"], out["qdot2_peak"] = (float(np.max(np.abs(v))) for v in qdot)
    if limits is not None:
        out["limit_excess"] = float(max(
            max(0.0, float(np.max(qj)) - hi, lo - float(np.min(qj)))
            for qj, (lo, hi) in zip(q, limits)))
    # The torque jump where the move leaves rest and where it reaches it: the move's torque
    # there against the torque that holds the arm at rest in the same pose at the same time.
    r = inverse_dynamics(arm, platform, law, t)
    end = (float(phi0[0] + amp[0]), float(phi0[1] + amp[1]))
    for name, i, pose in (("jump_start", 0, (float(phi0[0]), float(phi0[1]))),
                          ("jump_end", -1, end)):
        rest = JointStates(pose[0], pose[1], 0.0, 0.0, 0.0, 0.0)
        held = inverse_dynamics(arm, platform, rest, t[i:i + 1] if i == 0 else t[-1:])
        out[name] = float(max(abs(float(r.M1[i]) - float(held.M1[0])),
                              abs(float(r.M2[i]) - float(held.M2[0]))))
    if r.w1 is not None and r.w2 is not None and r.tau1 is not None and r.tau2 is not None:
        out["w1_peak"], out["w2_peak"] = (float(np.max(np.abs(w))) for w in (r.w1, r.w2))
        span = float(t[-1] - t[0])
        out["tau1_rms"], out["tau2_rms"] = (
            float(np.sqrt(np.trapezoid(x ** 2, t) / span)) for x in (r.tau1, r.tau2))
    return out
