"""The sweep's eight reductions of a design's time series, in plain numpy (the definitions of
docs/sweep.md and crates/rrcore/src/batch/reduce.rs, written out): with the motors' powers
``P1 = M1 phi1'``, ``P2 = M2 (phi2' - phi1')`` and trapezoids over t, the peaks of |M_i|, the
rms ``sqrt(int M_i^2 dt / span)``, the peaks of |P_i|, ``work = int (|P1| + |P2|) dt`` and
``net_work = int (P1 + P2) dt``.

Shares no code with rrplane: the series come from the caller (rrplane's own single-design calls,
which are the reference of the sweep tests).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def trapezoid(y: Array, t: Array) -> Array:
    """Trapezoidal rule over the last axis, each interval with its own width (plain numpy, no
    np.trapezoid needed)."""
    return np.sum(0.5 * (y[..., 1:] + y[..., :-1]) * np.diff(t), axis=-1)


def reductions(m1: Array, m2: Array, dphi1: Array, dphi2: Array, t: Array) -> dict[str, Array]:
    """The eight reductions over the last (time) axis of the torques and the joint rates."""
    p1, p2 = m1 * dphi1, m2 * (dphi2 - dphi1)
    span = t[-1] - t[0]
    return {
        "M1_peak": np.max(np.abs(m1), axis=-1),
        "M2_peak": np.max(np.abs(m2), axis=-1),
        "M1_rms": np.sqrt(trapezoid(m1**2, t) / span),
        "M2_rms": np.sqrt(trapezoid(m2**2, t) / span),
        "P1_peak": np.max(np.abs(p1), axis=-1),
        "P2_peak": np.max(np.abs(p2), axis=-1),
        "work": trapezoid(np.abs(p1) + np.abs(p2), t),
        "net_work": trapezoid(p1 + p2, t),
    }
