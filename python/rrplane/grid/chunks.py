"""Chunks of a sweep: the parameter columns of a chunk, computing it, and the grid's chunking.

:func:`run_chunk` calls the Rust core (``rrplane._core.reduce_inverse``) for ``dynamics="inverse"``
or :func:`rrplane.simulate` per design for ``dynamics="forward"``.
"""

from __future__ import annotations

import sys
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._core import (
    ArmColumns,
    LawColumns,
    PlatformColumns,
    PointToPointColumns,
    SplineColumns,
    StateColumns,
)
from .._params import shared_doc
from ..dynamics.forward import simulate
from ..errors import RrplaneError
from ..model import Arm, build
from ..model.sources import Feedforward, Tracking
from .gradients import chunk_gradients, parse_gradient_name
from .names import (
    _STATION_DERIVED,
    _SWEEP_DOC,
    ARM_NAMES,
    COEFFICIENT_NAMES,
    DRIVE_NAMES,
    LAW_NAMES,
    LOAD_REDUCTIONS,
    PLATFORM_NAMES,
    SIZING_REDUCTIONS,
)
from .plan import SweepPlan
from .times import design_times


def _design_values(plan: SweepPlan, start: int, stop: int,
                   designs: NDArray[np.intp] | None = None) -> dict[str, NDArray[np.float64]]:
    """The swept parameters of the designs ``start..stop`` (flat C-order indices), or of the
    flat indices ``designs`` when given."""
    if not plan.names:
        return {}
    index = np.unravel_index(np.arange(start, stop) if designs is None else designs, plan.shape)
    return {name: values[i] for name, values, i in zip(plan.names, plan.values, index)}


@shared_doc(**_SWEEP_DOC)
def chunk_columns(
    plan: SweepPlan, start: int, stop: int, designs: NDArray[np.intp] | None = None
) -> tuple[dict[str, NDArray[np.float64]], dict[str, NDArray[np.float64]],
           dict[str, NDArray[np.float64]] | StateColumns]:
    """Core columns (arm, platform, motion) of the designs ``start..stop``.

    Swept parameters are columns of length ``stop - start``, the others of length 1. On a station
    whose altitude is swept, omega, radius and the field are derived from it as
    :meth:`Platform.station` does.

    {designs}
    designs : numpy.ndarray, optional
        The designs' flat indices instead (a chunk's designs that share their times).

    Returns
    -------
    tuple
        The arm's and the platform's columns (dicts of float arrays by the core's names) and
        the motion's (a dict, or the shared ``StateColumns`` of explicit joint states).
    """
    swept = _design_values(plan, start, stop, designs)

    def col(name: str) -> NDArray[np.float64] | None:
        if name in swept:
            return swept[name]
        value = plan.base.get(name)
        return None if value is None else np.array([value])

    arm = {k: c for k in ARM_NAMES if (c := col(k)) is not None}
    if "altitude" in swept:
        # The station's constants come from Platform.station itself (one place for them).
        orbit = plan.orbit(swept["altitude"])
        platform = {k: np.atleast_1d(np.asarray(v, dtype=np.float64))
                    for k, v in orbit.params().items()}
        # Everything the altitude does not determine keeps its swept or fixed value.
        for k in PLATFORM_NAMES:
            if k not in _STATION_DERIVED and (c := col(k)) is not None:
                platform[k] = c
    else:
        platform = {k: c for k in PLATFORM_NAMES if (c := col(k)) is not None}
    motion: dict[str, NDArray[np.float64]] | StateColumns
    if plan.states is not None:
        motion = plan.states.columns((), plan.n_times)
    else:
        motion = {k: c for k in LAW_NAMES[plan.law_kind] if (c := col(k)) is not None}
    return arm, platform, motion


def task_threads(threads: int | None) -> int | None:
    """The core's thread count for a chunk: ``threads`` when given; inside a Dask worker, the
    worker's own thread count; otherwise None (all cores).

    Without this every task on a cluster would start a pool of all the machine's cores: two
    single-thread worker processes on two cores would run four compute threads. A worker's
    concurrent tasks share one pool of its size (the core caches pools by size), so a worker
    of k threads computes on k threads whatever the number of its tasks in flight.
    """
    if threads is not None:
        return threads
    distributed = sys.modules.get("distributed")  # never imported here for an in-process run
    if distributed is None:
        return None
    try:
        worker = distributed.get_worker()
    except ValueError:  # not inside a worker's task
        return None
    state = getattr(worker, "state", worker)
    nthreads = getattr(state, "nthreads", None)
    return int(nthreads) if nthreads else None


@shared_doc(**_SWEEP_DOC)
def run_chunk(plan: SweepPlan, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    """The reductions of the designs ``start..stop``: one array of ``stop - start`` per variable.

    A module-level function of picklable arguments, so it runs as a Dask task; the core releases
    the GIL, and on a worker it computes on the worker's threads (:func:`task_threads`). Errors
    name the designs of the chunk.

    {designs}

    Returns
    -------
    dict of str to numpy.ndarray
        One array of length ``stop - start`` per variable of the plan.

    Raises
    ------
    RrplaneError
        The core's error (same class and attributes), with the chunk's designs named.
    """
    threads = task_threads(plan.threads)
    try:
        if plan.t is None:
            out = _per_design_chunk(plan, start, stop, threads)
            return flag_nonfinite(out) if plan.dynamics == "inverse" else out
        if plan.dynamics == "inverse":
            return flag_nonfinite(_inverse_chunk(plan, start, stop, threads))
        return _forward_chunk(plan, start, stop, threads)
    except RrplaneError as exc:
        # The same error with the chunk's designs named, its attributes (name, value, index...)
        # kept.
        raise type(exc)(f"designs {start}..{stop - 1} of the sweep: {exc}",
                        **exc.fields()) from exc


def _per_design_chunk(plan: SweepPlan, start: int, stop: int,
                      threads: int | None) -> dict[str, NDArray[np.float64]]:
    """A chunk whose designs are each sampled over their own move: the designs that share the
    move's end share their times, and are computed together (one group per swept value)."""
    assert plan.per_design and plan.samples
    designs = np.arange(start, stop)
    value = _design_values(plan, start, stop)[plan.per_design]
    out = {v: np.empty(stop - start) for v in plan.variables}
    for v in np.unique(value):
        take = np.flatnonzero(value == v)
        group = replace(plan, t=design_times(plan.law_kind, float(v), plan.samples),
                        samples=0, per_design="",
                        variables=tuple(x for x in plan.variables if x != "t_stop"))
        compute = _inverse_chunk if plan.dynamics == "inverse" else _forward_chunk
        part = compute(group, start, stop, threads, designs[take])
        for k, x in part.items():
            out[k][take] = x
        assert group.t is not None
        out["t_stop"][take] = group.t[-1]
    return out


#: Reductions whose infinite value is a result, not an overflow (no finite limit; no duration
#: meets the limits): only their NaN marks a design non-finite.
INFINITE_OK: frozenset[str] = frozenset({"margin", "T_min"})


def flag_nonfinite(out: dict[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    """``out`` with ``nonfinite`` (when computed) also set for every design whose other
    reductions are not finite: the core flags non-finite samples, but a reduction can overflow
    from finite samples (the RMS of a Coulomb friction of 1e200 N m squares past the float
    range), and a design flagged finite must have finite reductions.

    Parameters
    ----------
    out : dict of str to numpy.ndarray
        A chunk's reductions, one array per variable.

    Returns
    -------
    dict of str to numpy.ndarray
        The same mapping, its ``nonfinite`` array updated in place.
    """
    flag = out.get("nonfinite")
    if flag is None:
        return out
    for k, v in out.items():
        if k != "nonfinite":
            bad = np.isnan(v) if k in INFINITE_OK else ~np.isfinite(v)
            flag[bad] = 1.0
    return out


#: The core's columns of any motion of a sweep.
Motion = StateColumns | LawColumns | PointToPointColumns | SplineColumns


def _law_columns(plan: SweepPlan, motion: dict[str, NDArray[np.float64]]) -> Motion:
    """The core's law columns of a chunk's motion parameters, by the plan's law kind.

    Parameters
    ----------
    plan : SweepPlan
        The sweep (its ``law_kind``, and a spline law's ``coefficients``).
    motion : dict of str to numpy.ndarray
        The law's parameters by the core's names (:func:`chunk_columns`).

    Returns
    -------
    rrplane._core.LawColumns or PointToPointColumns or SplineColumns
        The columns.
    """
    if plan.law_kind == "spline":
        coef1, coef2 = plan.coefficients
        return SplineColumns(**motion, coef1=coef1, coef2=coef2)
    if plan.law_kind == "point_to_point":
        return PointToPointColumns(**motion)
    return LawColumns(**motion)


def _inverse_chunk(plan: SweepPlan, start: int, stop: int, threads: int | None,
                   designs: NDArray[np.intp] | None = None) -> dict[str, NDArray[np.float64]]:
    arm, platform, motion = chunk_columns(plan, start, stop, designs)
    law = motion if isinstance(motion, StateColumns) else _law_columns(plan, motion)
    n = stop - start if designs is None else designs.size
    assert plan.t is not None  # a chunk of shared times (_per_design_chunk gives each its own)
    arm_c, platform_c = ArmColumns(**arm), PlatformColumns(**platform)
    if plan.drives:
        return _drives_chunk(plan, n, arm_c, platform_c, law,
                             drive_chunk_columns(plan, start, stop, designs), threads)
    # The loads are computed only when one of their reductions is asked for.
    loads = any(v in LOAD_REDUCTIONS for v in plan.variables)
    out = _core.reduce_inverse((n, arm_c, platform_c, law, plan.t), frame=plan.frame,
                               threads=threads, loads=loads, linear=linear_grid(plan.names))
    result = {v: np.asarray(out[v], dtype=np.float64) for v in plan.variables
              if parse_gradient_name(v) is None}
    if plan.wrt:
        # The gradients' own pass over the chunk (dual numbers, docs/theory.md §19): no series
        # held either.
        result.update(chunk_gradients(n, (arm_c, platform_c, law), plan.t, plan.wrt,
                                      tuple(result), plan.frame, loads, threads))
    return {v: result[v] for v in plan.variables}


def drive_chunk_columns(plan: SweepPlan, start: int, stop: int,
                        designs: NDArray[np.intp] | None = None
                        ) -> dict[str, NDArray[np.float64]]:
    """The drive columns (``gear1`` ...) of the designs ``start..stop``.

    Parameters
    ----------
    plan : SweepPlan
        The sweep (with drives).
    start, stop : int
        The chunk's first and past-the-last design.
    designs : numpy.ndarray, optional
        The designs' flat indices instead.

    Returns
    -------
    dict of str to numpy.ndarray
        Swept names as columns of ``stop - start`` values, the others of one.
    """
    swept = _design_values(plan, start, stop, designs)
    return {k: swept[k] if k in swept else np.array([plan.base[k]], dtype=np.float64)
            for k in DRIVE_NAMES}


def _drives_chunk(plan: SweepPlan, n: int, arm: ArmColumns, platform: PlatformColumns,
                  law: Motion,
                  drives: dict[str, NDArray[np.float64]],
                  threads: int | None) -> dict[str, NDArray[np.float64]]:
    """A chunk with drive trains: the joint torques with the rotors and the drives' series by
    the core's inverse dynamics, reduced by the core (the arm's reductions of the torques that
    include the rotors, the drives' reductions), and the shortest duration when asked for."""
    out: dict[str, NDArray[np.float64]] = {}
    assert plan.t is not None
    series_needed = any(v not in SIZING_REDUCTIONS for v in plan.variables)
    if series_needed:
        r = _core.inverse_dynamics((n, arm, platform, law, plan.t), frame=plan.frame,
                                   threads=threads, drives=drives)
        d1, d2 = _core.joint_states(n, law, plan.t)[2:4]
        if d1.size != r["M1"].size:  # joint states shared by every design
            d1, d2 = (np.ascontiguousarray(np.broadcast_to(x, (n, plan.t.size)).ravel())
                      for x in (d1, d2))
        out.update(_core.reduce_series(plan.t, r["M1"], r["M2"], d1, d2, threads=threads))
        out.update(_core.reduce_drives(plan.t, drives, r["tau1"], r["tau2"], r["w1"], r["w2"]))
    if "T_min" in plan.variables:
        assert not isinstance(law, StateColumns)  # the plan refuses T_min of joint states
        s = _core.min_duration(n, arm, platform, law, drives, threads=threads)
        out["T_min"] = np.asarray(s["duration"], dtype=np.float64)
    return {v: np.ascontiguousarray(out[v], dtype=np.float64) for v in plan.variables}


#: Grid names that enter the torques only through the base inertial parameters
#: (docs/theory.md §17): a grid of these alone shares its kinematics across designs.
LINEAR_NAMES = frozenset({"m1", "m2", "c1", "c2", "J1", "J2", "payload", "l2"})


def linear_grid(names: tuple[str, ...]) -> bool:
    """Whether a sweep over ``names`` takes the core's linear fast path (the regressor once,
    each design a dot product): decided by the grid, not per chunk, so that every chunk takes
    the same path and the results do not depend on the chunk size.

    Parameters
    ----------
    names : tuple of str
        The grid's names.

    Returns
    -------
    bool
        True when every name is in :data:`LINEAR_NAMES`.
    """
    return bool(names) and all(n in LINEAR_NAMES for n in names)


def _scalar_or_column(c: NDArray[np.float64]) -> float | NDArray[np.float64]:
    return float(c[0]) if c.size == 1 else c


def _forward_chunk(plan: SweepPlan, start: int, stop: int, threads: int | None,
                   designs: NDArray[np.intp] | None = None) -> dict[str, NDArray[np.float64]]:
    n = stop - start if designs is None else designs.size
    assert plan.t is not None
    arm_c, plat_c, mot_c = chunk_columns(plan, start, stop, designs)
    assert isinstance(mot_c, dict)  # a forward sweep follows a motion law, never joint states
    a = {k: _scalar_or_column(v) for k, v in arm_c.items()}
    arm = Arm(a.pop("l1"), a.pop("l2"), a.pop("m1"), a.pop("m2"), **a)
    p = {k: _scalar_or_column(v) for k, v in plat_c.items()}
    platform = build.make_platform("general", p, label=plan.platform_kind)
    m = {k: _scalar_or_column(v) for k, v in mot_c.items()}
    law = build.make_law({**m, **dict(zip(COEFFICIENT_NAMES, plan.coefficients))})
    torque = plan.torque
    if isinstance(torque, Feedforward):
        torque = Feedforward(law, arm=torque.arm, platform=torque.platform)
    elif isinstance(torque, Tracking):
        torque = Tracking(law, torque.kp, torque.kd, torque.feedforward, arm=torque.arm,
                          platform=torque.platform)
    ref = law.states(plan.t)
    options = dict(plan.options)
    options.setdefault("q0", (ref.phi1[..., 0], ref.phi2[..., 0]))
    options.setdefault("dq0", (ref.dphi1[..., 0], ref.dphi2[..., 0]))
    res = simulate(arm, platform, torque, plan.t, threads=threads, **options)

    def per_design(x: NDArray[np.float64]) -> NDArray[np.float64]:
        x = np.asarray(x, dtype=np.float64)
        return np.ascontiguousarray(np.broadcast_to(x.reshape(-1) if x.size > 1 else x, (n,)))

    out = {
        "phi1_err_peak": np.max(np.abs(res.phi1 - ref.phi1), axis=-1),
        "phi2_err_peak": np.max(np.abs(res.phi2 - ref.phi2), axis=-1),
        "phi1_final": res.phi1[..., -1],
        "phi2_final": res.phi2[..., -1],
        "dphi1_final": res.dphi1[..., -1],
        "dphi2_final": res.dphi2[..., -1],
    }
    return {v: per_design(out[v]) for v in plan.variables}
