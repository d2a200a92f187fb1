"""The numpy peer: the closed form of the inverse dynamics (docs/theory.md §6.3), a batched
RK4 of the platform-frame equations (§7.2), the Jacobi integral (§9.3) that checks it, and the
sweep's reductions chunk by chunk."""

from __future__ import annotations

from typing import Any

import numpy as np

from peers.cases import LAW, REDUCTIONS, Coeffs, FloatArray, Plat, SweepGrid, coeffs, station_plat


def numpy_law(
    a1: Any, a2: Any, w0: Any, t: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The cycloidal law (1)-(2): phi1, phi2, dphi1, dphi2, ddphi1, ddphi2 at ``t``."""
    sw, cw = np.sin(w0 * t), np.cos(w0 * t)
    g1, g2 = a1 * w0 / (2 * np.pi), a2 * w0 / (2 * np.pi)
    u, v = t - sw / w0, 1.0 - cw
    return g1 * u, g2 * u, g1 * v, g2 * v, g1 * w0 * sw, g2 * w0 * sw


def numpy_torques(
    k: Coeffs, p: Plat, law: tuple[Any, Any, Any], t: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Inertial-frame closed form: (M1, M2, dphi1, dphi2) of the law at ``t`` (broadcasting)."""
    phi1, phi2, d1, d2, dd1, dd2 = numpy_law(*law, t)
    s1, c1, s2, c2 = np.sin(phi1), np.cos(phi1), np.sin(phi2), np.cos(phi2)
    s, c = s2 * c1 - c2 * s1, c2 * c1 + s2 * s1
    w = p.omega + p.omega_dot * t
    a12c, a12s = k.a12 * c, k.a12 * s
    th1, th2 = d1 + w, d2 + w
    w2r, wdr = w * w * p.radius, p.omega_dot * p.radius
    q1 = (k.a11 * dd1 + a12c * dd2 - a12s * th2 * th2 + k.k1 * (w2r * s1 + wdr * c1)
          + p.omega_dot * (k.a11 + a12c) - k.k1 * (p.gy * c1 - p.gx * s1))
    q2 = (a12c * dd1 + k.a22 * dd2 + a12s * th1 * th1 + k.k2 * (w2r * s2 + wdr * c2)
          + p.omega_dot * (a12c + k.a22) - k.k2 * (p.gy * c2 - p.gx * s2))
    return q1 + q2, q2, d1, d2


def numpy_inverse(
    k: Coeffs, p: Plat, t: FloatArray, m1: FloatArray, m2: FloatArray, chunk: int = 1 << 16
) -> None:
    """Motor torques of the law at every time ``t`` into ``m1``, ``m2``, chunk by chunk (chunks
    that stay in cache are numpy's fastest way through 10^7 samples)."""
    for i in range(0, t.size, chunk):
        sl = slice(i, i + chunk)
        m1[sl], m2[sl], _, _ = numpy_torques(k, p, LAW, t[sl])


def numpy_rhs(k: Coeffs, p: Plat, t: float, y: FloatArray) -> FloatArray:
    """The free arm's ``y' = f(t, y)`` over a batch, ``y = [phi1, phi2, phi1', phi2', work]``
    (rows), by the platform-frame equations: relative terms plus transport, Coriolis, Euler,
    origin and field forces, then the 2x2 system ``[[A11, A12 c], [A12 c, A22]] phi'' = Q - bias``
    by Cramer's rule. No motor torque (Q = 0), so the work rate is zero."""
    phi1, phi2, d1, d2 = y[0], y[1], y[2], y[3]
    s1, c1, s2, c2 = np.sin(phi1), np.cos(phi1), np.sin(phi2), np.cos(phi2)
    s, c = s2 * c1 - c2 * s1, c2 * c1 + s2 * s1
    w, wd = p.omega + p.omega_dot * t, p.omega_dot
    a12c, a12s = k.a12 * c, k.a12 * s
    w2 = w * w
    # Generalized forces on the right: T + C + E + O + G minus the relative velocity terms.
    f1 = (a12s * w2 + 2.0 * a12s * w * d2 - wd * (k.a11 + a12c)
          - k.k1 * p.radius * (w2 * s1 + wd * c1) + k.k1 * (p.gy * c1 - p.gx * s1)
          + a12s * d2 * d2)
    f2 = (-a12s * w2 - 2.0 * a12s * w * d1 - wd * (a12c + k.a22)
          - k.k2 * p.radius * (w2 * s2 + wd * c2) + k.k2 * (p.gy * c2 - p.gx * s2)
          - a12s * d1 * d1)
    det = k.a11 * k.a22 - a12c * a12c
    out = np.empty_like(y)
    out[0], out[1] = d1, d2
    out[2] = (k.a22 * f1 - a12c * f2) / det
    out[3] = (k.a11 * f2 - a12c * f1) / det
    out[4] = 0.0
    return out


def numpy_rk4(k: Coeffs, p: Plat, y0: FloatArray, t: FloatArray) -> FloatArray:
    """Classic RK4 over the output times ``t`` (one step per interval) of a batch: returns the
    states at every time, shape ``(t.size, 5, batch)``."""
    out = np.empty((t.size,) + y0.shape)
    y = out[0] = y0
    for j in range(t.size - 1):
        tj, h = t[j], t[j + 1] - t[j]
        k1 = numpy_rhs(k, p, tj, y)
        k2 = numpy_rhs(k, p, tj + 0.5 * h, y + (0.5 * h) * k1)
        k3 = numpy_rhs(k, p, tj + 0.5 * h, y + (0.5 * h) * k2)
        k4 = numpy_rhs(k, p, tj + h, y + h * k3)
        y = out[j + 1] = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return out


def jacobi(k: Coeffs, p: Plat, y: FloatArray) -> FloatArray:
    """The Jacobi integral H of docs/theory.md §9.3 (constant in free motion at constant W)."""
    phi1, phi2, d1, d2 = y[..., 0, :], y[..., 1, :], y[..., 2, :], y[..., 3, :]
    c = np.cos(phi2 - phi1)
    t_rel = 0.5 * (k.a11 * d1**2 + 2 * k.a12 * c * d1 * d2 + k.a22 * d2**2)
    w2 = p.omega**2
    return (t_rel - 0.5 * w2 * (k.a11 + k.a22 + 2 * k.a12 * c)
            - w2 * p.radius * (k.k1 * np.cos(phi1) + k.k2 * np.cos(phi2))
            - k.k1 * (p.gx * np.cos(phi1) + p.gy * np.sin(phi1))
            - k.k2 * (p.gx * np.cos(phi2) + p.gy * np.sin(phi2)))


def numpy_sweep(grid: SweepGrid, n: int, chunk: int = 64) -> dict[str, FloatArray]:
    """The reductions of the first ``n`` designs, ``chunk`` designs at a time."""
    a2, l2, m2 = grid.flat(n)
    p = station_plat()
    t = grid.t
    half_dt = 0.5 * np.diff(t)
    span = t[-1] - t[0]

    def trapezoid(f: FloatArray) -> FloatArray:
        return ((f[:, 1:] + f[:, :-1]) * half_dt).sum(axis=1)

    out = {name: np.empty(n) for name in REDUCTIONS}
    for i in range(0, n, chunk):
        sl = slice(i, min(i + chunk, n))
        # Designs down, times across.
        k = coeffs(1.0, l2[sl, None], 1.0, m2[sl, None])
        m1, mm2, d1, d2 = numpy_torques(k, p, (LAW[0], a2[sl, None], LAW[2]), t)
        p1, p2 = m1 * d1, mm2 * (d2 - d1)
        out["M1_peak"][sl] = np.abs(m1).max(axis=1)
        out["M2_peak"][sl] = np.abs(mm2).max(axis=1)
        out["M1_rms"][sl] = np.sqrt(trapezoid(m1 * m1) / span)
        out["M2_rms"][sl] = np.sqrt(trapezoid(mm2 * mm2) / span)
        out["P1_peak"][sl] = np.abs(p1).max(axis=1)
        out["P2_peak"][sl] = np.abs(p2).max(axis=1)
        out["work"][sl] = trapezoid(np.abs(p1) + np.abs(p2))
        out["net_work"][sl] = trapezoid(p1 + p2)
    return out
