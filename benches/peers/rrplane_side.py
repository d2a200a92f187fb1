"""rrplane's side of every benchmark: the calls being timed, prepared so that the model objects
are built outside them, and their results in the peers' layouts."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

import rrplane
from peers.cases import (
    ALTITUDE,
    FORWARD_DQ0,
    FORWARD_PLAT,
    FORWARD_Q0,
    LAW,
    REDUCTIONS,
    FloatArray,
    SweepGrid,
)
from rrplane import _core
from rrplane.dynamics.inverse import _inputs


def rr_inverse(t: FloatArray, threads: int | None) -> Callable[[], Any]:
    """rrplane's torques of the station case at ``t``, as a prepared call (the model objects
    are built outside it) returning the result (``.M1``, ``.M2``)."""
    arm, station = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform.station(altitude=ALTITUDE)
    law = rrplane.Cycloidal(*LAW)

    def run() -> Any:
        return rrplane.inverse_dynamics(arm, station, law, t, threads=threads)

    return run


def rr_simulate(
    m2: FloatArray, t: FloatArray, *, method: str, threads: int | None, tol: float | None = None
) -> Callable[[], Any]:
    """rrplane's free motion of the forward case, as a prepared call returning the result (see
    :func:`rr_states`)."""
    p = FORWARD_PLAT
    kw: dict[str, Any] = {"method": method, "threads": threads}
    if tol is not None:
        kw.update(rtol=tol, atol=tol)
    arm = rrplane.Arm(1.0, 1.0, 1.0, m2)
    plat = rrplane.Platform(p.omega, p.radius, (p.gx, p.gy), omega_dot=p.omega_dot)

    def run() -> Any:
        return rrplane.simulate(arm, plat, None, t, q0=FORWARD_Q0, dq0=FORWARD_DQ0, **kw)

    return run


def rr_states(res: Any) -> FloatArray:
    """A simulation's states as ``(t.size, 5, batch)``, like
    :func:`peers.numpy_peer.numpy_rk4` (the fifth row is the motor work)."""
    rows = [np.atleast_2d(getattr(res, k)) for k in ("phi1", "phi2", "dphi1", "dphi2", "work")]
    return np.stack(rows).transpose(2, 0, 1)  # (batch, T) each -> (T, 5, batch)


def rr_sweep(grid: SweepGrid, threads: int | None, client: Any = None) -> Callable[[], Any]:
    """``rrplane.sweep`` of every design of ``grid`` as a prepared call returning the labelled
    result (see :func:`sweep_reductions`): the swept names in the grid's C order (A2, l2, m2),
    the rest fixed; on a Dask ``client`` when one is given."""
    station = rrplane.Platform.station(altitude=ALTITUDE)
    axes = {"A2": grid.a2, "l2": grid.l2, "m2": grid.m2}
    arm, law = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Cycloidal(*LAW)

    def run() -> Any:
        return rrplane.sweep(arm, station, law, grid.t, axes, threads=threads, client=client)

    return run


def rr_core_reducer(grid: SweepGrid, threads: int | None) -> Callable[[], Any]:
    """The core's reducer ``rrplane._core.reduce_inverse`` over the same designs, called
    directly (timed for reference: the cost of the sweep without its Python layer)."""
    arm = rrplane.Arm(1.0, grid.l2[None, :, None], 1.0, grid.m2[None, None, :])
    law = rrplane.Cycloidal(LAW[0], grid.a2[:, None, None], LAW[2])
    station = rrplane.Platform.station(altitude=ALTITUDE)
    n, _, arm_c, plat_c, motion_c, t = _inputs(arm, station, law, grid.t)

    def run() -> Any:
        return _core.reduce_inverse((n, arm_c, plat_c, motion_c, t), "inertial", threads)

    return run


def sweep_reductions(res: Any) -> dict[str, FloatArray]:
    """The reductions of a sweep result (``rrplane.sweep``'s dataset or the core's dict), by
    name, flattened in C order."""
    return {name: np.asarray(res[name], dtype=float).reshape(-1) for name in REDUCTIONS}
