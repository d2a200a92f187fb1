"""Parameter sweeps at scale: reductions in the core, labelled results, resumable stores, Dask.

:func:`sweep` evaluates the outer product of a grid of parameter values and reduces each design's
torques (``kind="inverse"``) or simulated motion (``kind="forward"``) over time to a few numbers,
returned as an :class:`xarray.Dataset` with one dimension per swept parameter.

How it runs. The grid's outer product is flattened in C order and cut into chunks of at most
``chunk_size`` consecutive designs, each a block of whole trailing rows of the grid
(:func:`grid_chunking`). For each chunk the parameter columns are built with numpy
(swept parameters as columns of the chunk's length, the others as length-1 columns) and handed to
the Rust core, which computes the torques and reduces them while it goes
(``rrplane._core.reduce_inverse``): the time series are never materialized, so memory is bounded
by the chunk size whatever the grid's size. Each design is reduced by itself, in time order, so the
results do not depend on the chunking, the number of threads or the machine a chunk ran on.

* ``store``: a Zarr v3 store (a directory) that ``xarray.open_zarr`` reads: N-d arrays with
  dimension names, coordinates, attributes, consolidated metadata, a crc32c checksum on every
  chunk (layout: "the store" below). Each finished chunk is written at once, then marked done;
  nothing of the grid's size is held in memory. A sweep restarted with the same arguments
  checks the metadata, trusts a chunk only if it is flagged done, exists and passes its
  checksum, and computes the rest. A store written by a different sweep, with edited metadata
  or a corrupt chunk raises :class:`SweepStoreError`. :func:`open_sweep` reads a store back as
  a lazy Dataset.
* ``client``: a :class:`dask.distributed.Client`. Each missing chunk becomes one task
  (:func:`run_chunk`, fed plain numpy arrays), a bounded number in flight; results are gathered
  as they complete and written to the store. A worker lost mid-sweep makes Dask run its tasks
  again elsewhere.

xarray, zarr, dask and tqdm are imported only when needed (``pip install 'rrplane[sweep]'``).
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields, is_dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core, parameters
from ._core import ArmColumns, LawColumns, PlatformColumns, StateColumns
from ._params import as_threads, as_times, check_sweep_keywords
from .dynamics import FRAMES
from .errors import ParameterError, RrplaneError
from .forward import Feedforward, SampledTorque, Tracking, simulate
from .model import EARTH_RADIUS, MU_EARTH, Arm, Cycloidal, JointStates, Platform

if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

    from .forward import TorqueSource

#: Arm parameters that can be swept (the parameter table's, see :mod:`rrplane.parameters`).
ARM_NAMES: tuple[str, ...] = parameters.names("arm", sweepable=True)
#: Platform parameters that can be swept (``altitude`` only on a station).
PLATFORM_NAMES: tuple[str, ...] = tuple(
    n for n in parameters.names("platform", sweepable=True) if n != "altitude"
)
#: Motion-law parameters that can be swept.
MOTION_NAMES: tuple[str, ...] = parameters.names("motion", sweepable=True)
#: Every name a grid may use.
GRID_NAMES: tuple[str, ...] = ARM_NAMES + PLATFORM_NAMES + ("altitude",) + MOTION_NAMES
#: The station's parameters that follow from its altitude.
_STATION_DERIVED: tuple[str, ...] = ("omega", "radius", "gravity_x", "gravity_y")

#: Reductions of ``kind="inverse"`` (computed in the Rust core).
INVERSE_REDUCTIONS: tuple[str, ...] = tuple(_core.REDUCTIONS)
#: Reductions of ``kind="forward"`` (computed with numpy per chunk).
FORWARD_REDUCTIONS: tuple[str, ...] = (
    "phi1_err_peak", "phi2_err_peak", "phi1_final", "phi2_final", "dphi1_final", "dphi2_final",
)
KINDS: tuple[str, ...] = ("inverse", "forward")
#: Keyword arguments of :func:`rrplane.simulate` that ``simulate_options`` may set.
SIMULATE_OPTIONS: tuple[str, ...] = (
    "method", "rtol", "atol", "step", "max_step", "max_steps", "q0", "dq0",
)

#: Units and descriptions of the data variables.
VARIABLES: dict[str, dict[str, str]] = {
    "M1_peak": {"units": "N m", "long_name": "max over t of |M1|"},
    "M2_peak": {"units": "N m", "long_name": "max over t of |M2|"},
    "M1_rms": {"units": "N m", "long_name": "sqrt(int M1^2 dt / (t[-1] - t[0]))"},
    "M2_rms": {"units": "N m", "long_name": "sqrt(int M2^2 dt / (t[-1] - t[0]))"},
    "P1_peak": {"units": "W", "long_name": "max over t of |P1|, P1 = M1 dphi1"},
    "P2_peak": {"units": "W", "long_name": "max over t of |P2|, P2 = M2 (dphi2 - dphi1)"},
    "work": {"units": "J", "long_name": "int (|P1| + |P2|) dt (trapezoidal rule)"},
    "net_work": {"units": "J", "long_name": "int (P1 + P2) dt (trapezoidal rule)"},
    "nonfinite": {"units": "1", "long_name": "1 if any torque or power sample is not finite"},
    "phi1_err_peak": {"units": "rad", "long_name": "max over t of |phi1 - phi1_ref|"},
    "phi2_err_peak": {"units": "rad", "long_name": "max over t of |phi2 - phi2_ref|"},
    "phi1_final": {"units": "rad", "long_name": "phi1 at t[-1]"},
    "phi2_final": {"units": "rad", "long_name": "phi2 at t[-1]"},
    "dphi1_final": {"units": "rad/s", "long_name": "dphi1 at t[-1]"},
    "dphi2_final": {"units": "rad/s", "long_name": "dphi2 at t[-1]"},
}
#: Units of the grid's coordinates.
COORD_UNITS: dict[str, str] = {n: parameters.unit(n) for n in GRID_NAMES}

#: Version of the store layout (part of the fingerprint). 2: N-d arrays with dimension names,
#: crc32c checksums, metadata in ``_sweep`` (format 1 stores are refused).
STORE_FORMAT = 2
_META = "rrplane_sweep"


class SweepStoreError(RrplaneError, ValueError):
    """A store that cannot be used: written by a different sweep, or not a sweep store."""


class MissingDependencyError(RrplaneError, ImportError):
    """An optional dependency of sweeps (xarray, zarr, dask, tqdm) is not installed."""


class _Missing:
    def __repr__(self) -> str:
        return "<required with kind='forward'>"


_MISSING: Any = _Missing()


def _require(module: str) -> Any:
    """Import an optional dependency, or raise MissingDependencyError saying how to get it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependencyError(
            f"rrplane.sweep needs {module.split('.')[0]} (pip install 'rrplane[sweep]'): {exc}"
        ) from exc


# --------------------------------------------------------------------------------------------
# the plan: everything a chunk needs, as plain picklable values


@dataclass(frozen=True, eq=False)
class SweepPlan:
    """The inputs of every chunk of one sweep: plain numbers, numpy arrays and model objects.

    Built by :func:`sweep`; passed to :func:`run_chunk` (in-process or as a Dask task).
    """

    kind: str
    frame: str
    names: tuple[str, ...]
    values: tuple[NDArray[np.float64], ...]
    base: dict[str, float | None]
    platform_kind: str
    t: NDArray[np.float64]
    states: JointStates | None
    torque: Any
    options: dict[str, Any]
    variables: tuple[str, ...]
    threads: int | None

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the grid: one axis per swept name."""
        return tuple(v.size for v in self.values)

    @property
    def size(self) -> int:
        """Number of designs."""
        return math.prod(self.shape)


def _design_values(plan: SweepPlan, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    """The swept parameters of the designs ``start..stop`` (flat C-order indices)."""
    if not plan.names:
        return {}
    index = np.unravel_index(np.arange(start, stop), plan.shape)
    return {name: values[i] for name, values, i in zip(plan.names, plan.values, index)}


def chunk_columns(
    plan: SweepPlan, start: int, stop: int
) -> tuple[dict[str, NDArray[np.float64]], dict[str, NDArray[np.float64]],
           dict[str, NDArray[np.float64]] | StateColumns]:
    """Core columns (arm, platform, motion) of the designs ``start..stop``.

    Swept parameters are columns of length ``stop - start``, the others of length 1. On a station
    whose altitude is swept, omega, radius and the field are derived from it as
    :meth:`Platform.station` does.
    """
    swept = _design_values(plan, start, stop)

    def col(name: str) -> NDArray[np.float64] | None:
        if name in swept:
            return swept[name]
        value = plan.base.get(name)
        return None if value is None else np.array([value])

    arm = {k: c for k in ARM_NAMES if (c := col(k)) is not None}
    if "altitude" in swept:
        # The station's constants come from Platform.station itself (one place for them).
        central = (plan.base.get("gradient_mu") or 0.0) > 0.0
        orbit = Platform.station(altitude=swept["altitude"],
                                 field="central" if central else "uniform")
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
        motion = plan.states.columns((), plan.t.size)
    else:
        motion = {k: c for k in MOTION_NAMES if (c := col(k)) is not None}
    return arm, platform, motion


def run_chunk(plan: SweepPlan, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    """The reductions of the designs ``start..stop``: one array of ``stop - start`` per variable.

    A module-level function of picklable arguments, so it runs as a Dask task; the core releases
    the GIL. Errors name the designs of the chunk.
    """
    try:
        if plan.kind == "inverse":
            return _inverse_chunk(plan, start, stop)
        return _forward_chunk(plan, start, stop)
    except RrplaneError as exc:
        raise type(exc)(f"designs {start}..{stop - 1} of the sweep: {exc}") from exc


def _inverse_chunk(plan: SweepPlan, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    arm, platform, motion = chunk_columns(plan, start, stop)
    law = motion if isinstance(motion, StateColumns) else LawColumns(**motion)
    out = _core.reduce_inverse(stop - start, ArmColumns(**arm), PlatformColumns(**platform), law,
                               plan.t, frame=plan.frame, threads=plan.threads)
    return {v: np.asarray(out[v], dtype=np.float64) for v in plan.variables}


def _scalar_or_column(c: NDArray[np.float64]) -> float | NDArray[np.float64]:
    return float(c[0]) if c.size == 1 else c


def _forward_chunk(plan: SweepPlan, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    n = stop - start
    arm_c, plat_c, mot_c = chunk_columns(plan, start, stop)
    assert isinstance(mot_c, dict)  # a forward sweep follows a motion law, never joint states
    a = {k: _scalar_or_column(v) for k, v in arm_c.items()}
    arm = Arm(a.pop("l1"), a.pop("l2"), a.pop("m1"), a.pop("m2"), **a)
    p = {k: _scalar_or_column(v) for k, v in plat_c.items()}
    platform = _platform(p, kind=plan.platform_kind)
    m = {k: _scalar_or_column(v) for k, v in mot_c.items()}
    law = Cycloidal(m["A1"], m["A2"], m["omega0"])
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
    res = simulate(arm, platform, torque, plan.t, threads=plan.threads, **options)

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


# --------------------------------------------------------------------------------------------
# validation


def _grid_axes(grid: Mapping[str, ArrayLike]) -> dict[str, NDArray[np.float64]]:
    if not isinstance(grid, Mapping):
        raise ParameterError(f"grid = {grid!r}: expected a mapping of names to 1-D value arrays")
    axes: dict[str, NDArray[np.float64]] = {}
    for name, values in grid.items():
        if name not in GRID_NAMES:
            raise ParameterError(
                f"grid: unknown parameter {name!r}; known: {', '.join(GRID_NAMES)}"
            )
        try:
            arr = np.array(values, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ParameterError(
                f"grid[{name!r}] = {values!r}: expected a 1-D array of numbers"
            ) from exc
        if arr.ndim != 1:
            raise ParameterError(f"grid[{name!r}]: expected a 1-D array, got shape {arr.shape}")
        if arr.size == 0:
            raise ParameterError(f"grid[{name!r}]: empty")
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise ParameterError(
                f"grid[{name!r}] = {arr[bad[0]]} (at index {bad[0]}): values must be finite"
            )
        arr.setflags(write=False)
        axes[name] = arr
    return axes


def _fixed_value(owner: str, name: str, value: Any) -> float | None:
    """A non-swept parameter as a float (None: the core's default); arrays must hold one value."""
    if value is None:
        return None
    arr = np.asarray(value, dtype=np.float64)
    if arr.size != 1:
        raise ParameterError(
            f"{owner}.{name} has shape {arr.shape}: a sweep's fixed parameters are single "
            f"values; put the values to sweep in grid[{name!r}]"
        )
    return float(arr.reshape(-1)[0])


def _validate_axes(axes: dict[str, NDArray[np.float64]], base: dict[str, float | None]) -> None:
    """Check each swept parameter's values by the model's rules, the others at their base value
    (swept ones at their first value)."""
    first: dict[str, Any] = {**base, **{k: float(v[0]) for k, v in axes.items()}}
    if "altitude" in axes:
        orbit = Platform.station(altitude=first["altitude"])
        first.update(omega=orbit.omega, radius=orbit.radius, gravity_x=orbit.gravity[0],
                     gravity_y=orbit.gravity[1])
    for name, values in axes.items():
        p = {**first, name: values}
        if name in ARM_NAMES:
            extra = {k: p[k] for k in ARM_NAMES[4:] if p.get(k) is not None}
            Arm(p["l1"], p["l2"], p["m1"], p["m2"], **extra)
        elif name == "altitude":
            Platform.station(altitude=values)
        elif name in PLATFORM_NAMES:
            _platform(p)
        else:
            Cycloidal(p["A1"], p["A2"], p["omega0"])


def _platform(p: dict[str, Any], kind: str = "general") -> Platform:
    """A Platform from parameters by the core's names."""
    def get(name: str) -> Any:  # a missing or None value is the table's default
        value = p.get(name)
        return parameters.BY_NAME[name].default if value is None else value

    return Platform(get("omega"), get("radius"), (get("gravity_x"), get("gravity_y")),
                    omega_dot=get("omega_dot"), spin_duration=get("spin_duration"),
                    gradient_mu=get("gradient_mu"), kind=kind)


def _check_torque(torque: Any) -> None:
    if torque is None:
        return
    if isinstance(torque, (Feedforward, Tracking)):
        if not isinstance(torque.motion, Cycloidal):
            raise ParameterError(f"torque.motion = {torque.motion!r}: expected rrplane.Cycloidal")
        for what in ("arm", "platform"):
            obj = getattr(torque, what)
            if obj is not None:
                for k, v in obj.params().items():
                    _fixed_value(f"torque.{what}", k, v)
        if isinstance(torque, Tracking):
            _fixed_value("torque", "kp", torque.kp)
            _fixed_value("torque", "kd", torque.kd)
        return
    if isinstance(torque, SampledTorque):
        if torque.M1.ndim != 1 or torque.M2.ndim != 1:
            raise ParameterError("torque: a sweep's SampledTorque must be shared by every "
                                 "design (M1, M2 of shape t.shape)")
        return
    raise ParameterError(
        f"torque = {torque!r}: expected Feedforward, SampledTorque, Tracking or None"
    )


def _same_law(a: Cycloidal, b: Cycloidal) -> bool:
    return all(np.array_equal(np.asarray(x), np.asarray(y))
               for x, y in zip(a.params().values(), b.params().values()))


def make_plan(
    arm: Arm,
    platform: Platform,
    motion: Cycloidal | JointStates | None,
    t: ArrayLike,
    grid: Mapping[str, ArrayLike],
    *,
    frame: str = "inertial",
    kind: str = "inverse",
    reduce: Sequence[str] | None = None,
    torque: Any = _MISSING,
    simulate_options: Mapping[str, Any] | None = None,
    threads: int | None = None,
) -> SweepPlan:
    """Validate the arguments of :func:`sweep` and gather them into a :class:`SweepPlan`."""
    if kind not in KINDS:
        raise ParameterError(f"kind = {kind!r}: expected one of {', '.join(KINDS)}")
    if frame not in FRAMES:
        raise ParameterError(f"frame = {frame!r}: expected one of {', '.join(FRAMES)}")
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform")
    t = as_times(t).copy()  # ours: the caller's array is left as it is
    # Checked here too (the core's rule and message, as simulate gives them): before any store
    # is created or any chunk runs.
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise ParameterError(f"t = {t[bad[0]]} (at index {bad[0]}): times must be finite")
    back = np.flatnonzero(np.diff(t) <= 0.0)
    if back.size:
        j = int(back[0]) + 1
        value = np.format_float_positional(t[j], trim="-")  # as the core prints it
        raise ParameterError(f"t = {value} (at index {j}): times must be strictly increasing")
    t.setflags(write=False)
    axes = _grid_axes(grid)
    station = platform.kind == "station"
    if "altitude" in axes and not station:
        raise ParameterError("grid['altitude']: only a station platform (Platform.station) "
                             "has an altitude")
    if station:
        clash = [k for k in _STATION_DERIVED if k in axes]
        if clash:
            raise ParameterError(
                f"grid[{clash[0]!r}]: a station's omega, radius and field follow from its "
                "altitude; sweep 'altitude', or use a general rrplane.Platform"
            )

    # the torque source and the motion law
    options: dict[str, Any] = {}
    if kind == "inverse":
        if torque is not _MISSING:
            raise ParameterError("torque: only kind='forward' takes a torque source")
        if simulate_options:
            raise ParameterError("simulate_options: only kind='forward' simulates")
        torque = None
    else:
        if torque is _MISSING:
            raise ParameterError(
                "kind='forward' needs torque= (Feedforward, Tracking, SampledTorque, or None for "
                "free motion)"
            )
        _check_torque(torque)
        law = getattr(torque, "motion", None)
        if motion is None:
            motion = law
        elif law is not None and (not isinstance(motion, Cycloidal) or not _same_law(law, motion)):
            raise ParameterError(
                "motion and torque.motion differ: with kind='forward' the reference of the "
                "angle errors is the torque source's law; pass the same Cycloidal (or None)"
            )
        if not isinstance(motion, Cycloidal):
            raise ParameterError(f"motion = {motion!r}: kind='forward' needs a Cycloidal "
                                 "reference law (or a torque source that has one)")
        for key, value in dict(simulate_options or {}).items():
            if key not in SIMULATE_OPTIONS:
                raise ParameterError(f"simulate_options: unknown option {key!r}; known: "
                                     f"{', '.join(SIMULATE_OPTIONS)}")
            options[key] = value

    states = None
    if isinstance(motion, JointStates):
        if len(motion.shape) != 1:
            raise ParameterError(f"motion: joint states of shape {motion.shape}: a sweep needs "
                                 "states shared by every design (shape t.shape)")
        if motion.shape[0] != t.size:
            raise ParameterError(f"motion: joint states have {motion.shape[0]} samples, "
                                 f"t has {t.size}")
        clash = [k for k in MOTION_NAMES if k in axes]
        if clash:
            raise ParameterError(f"grid[{clash[0]!r}]: explicit joint states have no law to sweep")
        states = motion
    elif not isinstance(motion, Cycloidal):
        raise ParameterError(f"motion = {motion!r}: expected rrplane.Cycloidal or JointStates")

    # the fixed parameters
    swept = set(axes)
    if "altitude" in axes:
        swept |= set(_STATION_DERIVED)
    base: dict[str, float | None] = {}
    for k, v in arm.params().items():
        base[k] = None if k in swept else _fixed_value("arm", k, v)
    for k, v in platform.params().items():
        base[k] = None if k in swept else _fixed_value("platform", k, v)
    if isinstance(motion, Cycloidal):
        for k, v in motion.params().items():
            base[k] = None if k in swept else _fixed_value("motion", k, v)
    if "altitude" in axes:
        w, r = (float(np.asarray(x).reshape(-1)[0]) for x in (platform.omega, platform.radius))
        if not math.isclose(w * w * r**3, MU_EARTH, rel_tol=1e-9):
            raise ParameterError("grid['altitude']: the base station must orbit the Earth "
                                 "(Platform.station with the default mu)")
    _validate_axes(axes, base)

    names = INVERSE_REDUCTIONS if kind == "inverse" else FORWARD_REDUCTIONS
    if reduce is None:
        variables = names
    else:
        if isinstance(reduce, str):
            reduce = [reduce]
        variables = tuple(reduce)
        for var in variables:
            if var not in names:
                raise ParameterError(f"reduce: unknown reduction {var!r} for kind={kind!r}; "
                                     f"known: {', '.join(names)}")
        if not variables or len(set(variables)) != len(variables):
            raise ParameterError(f"reduce = {list(variables)!r}: give distinct names, at least one")
    threads = as_threads(threads)
    return SweepPlan(
        kind=kind, frame=frame, names=tuple(axes), values=tuple(axes.values()), base=base,
        platform_kind=platform.kind, t=t, states=states, torque=torque, options=options,
        variables=variables, threads=threads,
    )


def default_chunk_size(plan: SweepPlan) -> int:
    """Designs per chunk when ``chunk_size`` is None: about 1/64 of the sweep, within
    1024..65536 for ``kind="inverse"`` (no series are held) and at most about 2^21 / len(t)
    for ``kind="forward"`` (whose chunks hold the simulated series)."""
    n = plan.size
    if plan.kind == "inverse":
        size = min(65536, max(1024, math.ceil(n / 64)))
    else:
        size = max(1, min(1024, 2**21 // plan.t.size, math.ceil(n / 64)))
    return max(1, min(n, size))


# --------------------------------------------------------------------------------------------
# fingerprints: a store belongs to one sweep


def _feed(h: Any, obj: Any) -> None:
    """Feed a canonical, type-tagged encoding of ``obj`` into the hash ``h``."""
    if obj is None or isinstance(obj, _Missing):
        h.update(b"N;")
    elif isinstance(obj, (bool, np.bool_)):
        h.update(b"b%d;" % int(obj))
    elif isinstance(obj, (int, np.integer)):
        h.update(b"i%d;" % int(obj))
    elif isinstance(obj, (float, np.floating)):
        h.update(b"f" + float(obj).hex().encode() + b";")
    elif isinstance(obj, str):
        data = obj.encode()
        h.update(b"s%d:" % len(data) + data)
    elif isinstance(obj, np.ndarray):
        arr = np.ascontiguousarray(obj)
        h.update(f"a{arr.dtype.str}{arr.shape}:".encode() + arr.tobytes())
    elif isinstance(obj, Mapping):
        h.update(b"d%d{" % len(obj))
        for k in sorted(obj, key=str):
            _feed(h, str(k))
            _feed(h, obj[k])
        h.update(b"}")
    elif isinstance(obj, (list, tuple)):
        h.update(b"l%d[" % len(obj))
        for x in obj:
            _feed(h, x)
        h.update(b"]")
    elif is_dataclass(obj) and not isinstance(obj, type):
        _feed(h, type(obj).__qualname__)
        _feed(h, {f.name: getattr(obj, f.name) for f in fields(obj)})
    else:
        raise ParameterError(f"cannot fingerprint {obj!r} for the store")


def _digest(obj: Any) -> str:
    h = hashlib.sha256()
    _feed(h, obj)
    return h.hexdigest()


def fingerprint_components(plan: SweepPlan, chunk_size: int) -> dict[str, str]:
    """Digests of each group of arguments; the store's fingerprint is the digest of them all."""
    from . import __version__

    return {
        "format": str(STORE_FORMAT),
        "version": __version__,
        "kind": plan.kind,
        "frame": plan.frame,
        "grid": _digest({"names": plan.names, "values": plan.values}),
        "fixed parameters": _digest({"base": plan.base, "platform": plan.platform_kind,
                                     "states": plan.states}),
        "t": _digest(plan.t),
        "torque": _digest(plan.torque),
        "simulate_options": _digest(plan.options),
        "reduce": ",".join(plan.variables),
        "chunk_size": str(chunk_size),
    }


# --------------------------------------------------------------------------------------------
# the chunking: one sweep chunk is one block of whole trailing rows of the grid


@dataclass(frozen=True)
class Chunking:
    """How a grid of ``shape`` is cut into chunks: each chunk is one zarr chunk of the N-d arrays.

    A chunk fixes the indices of the axes before ``axis`` (one value each), takes a range of
    ``chunks[axis]`` values of ``axis`` (shorter at its end) and every value of the axes after
    it. In the C-order flattening of the grid a chunk is a contiguous range of designs, and the
    chunks follow each other in order, so :func:`run_chunk` still gets ``start..stop``.
    """

    shape: tuple[int, ...]
    chunks: tuple[int, ...]
    axis: int

    @property
    def per_axis(self) -> int:
        """Chunks along ``axis``."""
        return 1 if not self.shape else -(-self.shape[self.axis] // self.chunks[self.axis])

    @property
    def n_chunks(self) -> int:
        """Number of chunks."""
        return math.prod(self.shape[: max(self.axis, 0)]) * self.per_axis

    def _split(self, i: int) -> tuple[int, int, int]:
        """Chunk ``i`` as (leading flat index, range start and stop along ``axis``)."""
        lead, q = divmod(i, self.per_axis)
        c = self.chunks[self.axis]
        return lead, q * c, min((q + 1) * c, self.shape[self.axis])

    def bounds(self, i: int) -> tuple[int, int]:
        """Flat design indices ``start, stop`` of chunk ``i``."""
        if not self.shape:
            return 0, 1
        lead, lo, hi = self._split(i)
        trailing = math.prod(self.shape[self.axis + 1:])
        base = lead * self.shape[self.axis] * trailing
        return base + lo * trailing, base + hi * trailing

    def block(self, i: int) -> tuple[slice, ...]:
        """Chunk ``i`` as slices of the N-d arrays."""
        if not self.shape:
            return ()
        lead, lo, hi = self._split(i)
        index = np.unravel_index(lead, self.shape[: self.axis]) if self.axis else ()
        return (tuple(slice(int(k), int(k) + 1) for k in index) + (slice(lo, hi),)
                + tuple(slice(0, s) for s in self.shape[self.axis + 1:]))

    def key(self, i: int) -> str:
        """Chunk ``i``'s key in a zarr v3 array (default chunk key encoding)."""
        if not self.shape:
            return "c"
        lead, q = divmod(i, self.per_axis)
        index = []
        for size in reversed(self.shape[: self.axis]):  # plain ints: called per chunk
            lead, k = divmod(lead, size)
            index.append(k)
        index.reverse()
        index += [q] + [0] * (len(self.shape) - self.axis - 1)
        return "c/" + "/".join(map(str, index))


def grid_chunking(shape: tuple[int, ...], chunk_size: int) -> Chunking:
    """The chunks of at most ``chunk_size`` designs: whole trailing rows of the grid.

    The first axis whose trailing rows (the product of the later axes' sizes) fit in
    ``chunk_size`` is split into equal pieces of at most ``chunk_size // rows`` values.
    """
    if not shape:
        return Chunking((), (), -1)
    rows = [math.prod(shape[j + 1:]) for j in range(len(shape))]
    axis = next(j for j in range(len(shape)) if rows[j] <= chunk_size)
    most = min(shape[axis], chunk_size // rows[axis])
    pieces = -(-shape[axis] // most)
    c = -(-shape[axis] // pieces)  # balanced: no sliver at the end
    return Chunking(tuple(shape), (1,) * axis + (c,) + tuple(shape[axis + 1:]), axis)


# --------------------------------------------------------------------------------------------
# the store
#
# Layout (zarr v3, STORE_FORMAT 2), readable by xarray.open_zarr:
#   zarr.json            the group; attributes = the Dataset's attributes; consolidated metadata
#   <variable>/          float64, the grid's shape, dimension_names = the swept names, one zarr
#                        chunk per sweep chunk; attributes units, long_name
#   <name>/              float64 1-D coordinate of each swept name, dimension_names = [name]
#   _sweep/zarr.json     a group (ignored by xarray); attribute rrplane_sweep = the metadata
#   _sweep/done/         bool, one flag per sweep chunk
# Every array's codecs end with crc32c, so a changed byte in any chunk is detected.

#: The paper whose model rrplane implements (the Dataset's ``references``).
REFERENCES = "https://doi.org/10.13111/2066-8201.2019.11.4.11"
_SWEEP = "_sweep"
_DONE = "_sweep/done"
#: Done flags per zarr chunk of ``_sweep/done`` (each write replaces one small file atomically).
_DONE_CHUNK = 1024
_WRITE_EMPTY = {"write_empty_chunks": True}  # a chunk of all NaN is still a file: it was written


def _variable_attrs(v: str) -> dict[str, str]:
    """Units and long name of a data variable (a generic entry for a reduction not listed)."""
    return dict(VARIABLES.get(v, {"long_name": f"{v} (reduction of the Rust core)"}))


def _coord_attrs(name: str) -> dict[str, str]:
    """Units and long name of a swept parameter's coordinate."""
    attrs = {"long_name": f"swept parameter {name}"}
    if name in COORD_UNITS:
        attrs["units"] = COORD_UNITS[name]
    return attrs


def _codecs(zarr: Any) -> list[Any]:
    """Compression, then a crc32c checksum as the last bytes-to-bytes codec."""
    return [zarr.codecs.ZstdCodec(level=3), zarr.codecs.Crc32cCodec()]


def _sync(coro: Any) -> Any:
    from zarr.core.sync import sync

    return sync(coro)


def _get(store: Any, key: str) -> bytes | None:
    from zarr.core.buffer import default_buffer_prototype

    buf = _sync(store.get(key, prototype=default_buffer_prototype()))
    return None if buf is None else buf.to_bytes()


def _set(store: Any, key: str, data: bytes) -> None:
    from zarr.core.buffer import default_buffer_prototype

    _sync(store.set(key, default_buffer_prototype().buffer.from_bytes(data)))


def _get_many(store: Any, keys: Sequence[str]) -> list[bytes | None]:
    """Several values read concurrently (one round trip to zarr's event loop)."""
    import asyncio

    from zarr.core.buffer import default_buffer_prototype

    prototype = default_buffer_prototype()

    async def fetch() -> list[Any]:
        return await asyncio.gather(*(store.get(k, prototype=prototype) for k in keys))

    return [None if b is None else b.to_bytes() for b in _sync(fetch())]


def _keys(store: Any, prefix: str) -> set[str]:
    async def collect() -> set[str]:
        return {k async for k in store.list_prefix(prefix)}

    return _sync(collect())


def _json(store: Any, key: str, where: str) -> Any:
    """The JSON document ``key`` of the store (None if absent); SweepStoreError if unreadable."""
    data = _get(store, key)
    if data is None:
        return None
    try:
        doc = json.loads(data)
    except ValueError:
        doc = None
    if not isinstance(doc, dict):
        raise SweepStoreError(
            f"store {where}: {key} is not a JSON object (damaged or edited); delete the store "
            "and rerun the sweep"
        )
    return doc


def _expected_documents(meta: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """A copy of :func:`_documents` for ``meta`` (cached: built by zarr in memory)."""
    return json.loads(_documents(json.dumps(meta, sort_keys=True)))


@functools.lru_cache(maxsize=8)
def _documents(meta_json: str) -> str:
    """Every node's zarr.json as this version writes it for ``meta``: created in memory by zarr
    itself, so the comparison with a store covers every field (dtype, fill value, endianness,
    shape, chunks, codecs, dimension names, attributes)."""
    zarr = _require("zarr")
    meta = json.loads(meta_json)
    mem = zarr.storage.MemoryStore()
    root = zarr.open_group(store=mem, mode="w", zarr_format=3, attributes=dict(meta["attrs"]))
    names = list(meta["names"])
    for v in meta["variables"]:
        root.create_array(v, shape=tuple(meta["shape"]), chunks=tuple(meta["chunk_shape"]),
                          dtype="float64", fill_value=np.nan, compressors=_codecs(zarr),
                          dimension_names=names or None, attributes=_variable_attrs(v))
    for name, size in zip(names, meta["shape"]):
        root.create_array(name, shape=(size,), chunks=(size,), dtype="float64",
                          fill_value=np.nan, compressors=_codecs(zarr), dimension_names=[name],
                          attributes=_coord_attrs(name))
    group = root.create_group(_SWEEP, attributes={_META: dict(meta)})
    n_chunks = meta["n_chunks"]
    group.create_array("done", shape=(n_chunks,), chunks=(min(n_chunks, _DONE_CHUNK),),
                       dtype="bool", fill_value=False, compressors=[zarr.codecs.Crc32cCodec()])
    docs = {}
    for key in sorted(_keys(mem, "")):
        if key.endswith("zarr.json"):
            docs[key[: -len("zarr.json")].rstrip("/")] = json.loads(_get(mem, key) or b"")
    return json.dumps(docs)


def _differences(found: Mapping[str, Any], want: Mapping[str, Any]) -> str:
    keys = sorted(set(found) | set(want))
    return ", ".join(k for k in keys if found.get(k) != want.get(k))


def _store_object(zarr: Any, store: Any, read_only: bool) -> tuple[Any, str]:
    """A zarr Store for ``store`` (a path or a zarr store) and how to name it in messages."""
    if isinstance(store, (str, os.PathLike)):
        where = os.fspath(store)
        return zarr.storage.LocalStore(where, read_only=read_only), where
    if isinstance(store, zarr.abc.store.Store):
        return store, repr(store)
    raise ParameterError(f"store = {store!r}: expected a directory path or a zarr store")


def _read_meta(store: Any, where: str) -> dict[str, Any] | None:
    """The sweep metadata of an existing store (None if the store is empty); SweepStoreError if
    it is not a sweep store of this format."""
    root = _json(store, "zarr.json", where)
    if root is None:
        if _keys(store, ""):
            raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store; give "
                                  "a new path or an empty directory")
        return None
    attrs = root.get("attributes") if isinstance(root, Mapping) else None
    old = attrs.get(_META) if isinstance(attrs, Mapping) else None
    if isinstance(old, Mapping):
        raise SweepStoreError(
            f"store {where}: written by an older rrplane (store format {old.get('format', 1)}); "
            f"this version reads and writes format {STORE_FORMAT} only: delete the store (or "
            "give another path) and rerun the sweep"
        )
    doc = _json(store, f"{_SWEEP}/zarr.json", where)
    meta = doc.get("attributes", {}).get(_META) if isinstance(doc, Mapping) else None
    if not isinstance(meta, Mapping) or "fingerprint" not in meta:
        raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store (no "
                              f"{_SWEEP}/zarr.json metadata); give a new path or an empty "
                              "directory")
    if meta.get("format") != STORE_FORMAT:
        raise SweepStoreError(
            f"store {where}: store format {meta.get('format')!r}; this version reads and writes "
            f"format {STORE_FORMAT} only: delete the store (or give another path) and rerun"
        )
    want = {k: v for k, v in meta.items() if k != "checksum"}
    try:
        ok = meta.get("checksum") == _digest(want)
    except ParameterError:
        ok = False
    if not ok:
        raise SweepStoreError(f"store {where}: its metadata ({_SWEEP}/zarr.json) was edited "
                              "(checksum mismatch); delete the store and rerun the sweep")
    return dict(meta)


def _check_documents(store: Any, where: str, docs: Mapping[str, dict[str, Any]],
                     consolidated: bool) -> list[str]:
    """Compare every node's metadata with what the sweep writes; the nodes that are missing.

    Root: only the attributes and kind are compared (its consolidated metadata is checked
    entry by entry when ``consolidated``).
    """
    missing = []
    root = _json(store, "zarr.json", where) or {}
    entries = (root.get("consolidated_metadata") or {}).get("metadata") if consolidated else None

    def bare(doc: Any) -> Any:  # a group's copy of its children is not its metadata
        if isinstance(doc, Mapping):
            return {k: v for k, v in doc.items() if k != "consolidated_metadata"}
        return doc

    for path, want in docs.items():
        key = f"{path}/zarr.json" if path else "zarr.json"
        found = bare(root if not path else _json(store, key, where))
        if found is None:
            missing.append(path)
            continue
        if found != want:
            what = _differences(found, want) if isinstance(found, Mapping) else "not a mapping"
            raise SweepStoreError(
                f"store {where}: the metadata of {path or 'the group'!r} ({key}) differs from "
                f"what this sweep writes (in: {what}); it was edited: delete the store and rerun "
                "the sweep"
            )
        if isinstance(entries, Mapping) and path and bare(entries.get(path)) != want:
            raise SweepStoreError(
                f"store {where}: the consolidated metadata (zarr.json) of {path!r} differs from "
                "its own zarr.json; delete the store and rerun the sweep"
            )
    return missing


def _corrupt(where: str, path: str, key: str, what: str,
             problem: BaseException | str) -> SweepStoreError:
    if isinstance(problem, BaseException):
        problem = f"{type(problem).__name__}: {problem}"
    return SweepStoreError(
        f"store {where}: {what} {path}/{key} is corrupt ({problem}); delete "
        f"that chunk file (or the whole store) and rerun the sweep to recompute it"
    )


class _Store:
    """A sweep's zarr v3 store (see the layout above): verified when opened, written chunk by
    chunk, read back lazily."""

    def __init__(self, store: Any, where: str, meta: dict[str, Any], chunking: Chunking) -> None:
        zarr = _require("zarr")
        self.store, self.where, self.meta, self.chunking = store, where, meta, chunking
        self._arrays: dict[str, Any] = {}
        try:
            self.group = zarr.open_group(store=store, mode="r" if store.read_only else "r+",
                                         zarr_format=3, use_consolidated=False)
        except Exception as exc:  # noqa: BLE001 - checked documents: anything else is damage
            raise SweepStoreError(f"store {where}: cannot be opened ({type(exc).__name__}: "
                                  f"{exc}); delete the store and rerun the sweep") from None

    def _array(self, path: str) -> Any:
        """The array ``path``, opened once (writes keep chunks of all NaN as files)."""
        if path not in self._arrays:
            self._arrays[path] = self.group[path].with_config(_WRITE_EMPTY)
        return self._arrays[path]

    @classmethod
    def open(cls, store: Any, meta: dict[str, Any], chunking: Chunking,
             plan: SweepPlan) -> _Store:
        """Create the store, or check an existing one (same sweep, unchanged metadata) and
        recreate the nodes that were deleted."""
        zarr = _require("zarr")
        obj, where = _store_object(zarr, store, read_only=False)
        if isinstance(store, (str, os.PathLike)) and os.path.exists(where) \
                and not os.path.isdir(where):
            raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store (a "
                                  "file); give a new path or an empty directory")
        docs = _expected_documents(meta)
        try:
            found = _read_meta(obj, where)
            if found is not None:
                _check_meta(where, found, meta)
                missing = _check_documents(obj, where, docs, consolidated=False)
            else:
                missing = list(docs)
            # The root without consolidated metadata while we write (rewritten at the end),
            # then every missing node as this version writes it.
            for path in dict.fromkeys(["", *missing]):
                key = f"{path}/zarr.json" if path else "zarr.json"
                _set(obj, key, json.dumps(docs[path]).encode())
            self = cls(obj, where, meta, chunking)
            for name, values in zip(plan.names, plan.values):
                self._array(name)[:] = values  # cheap, and repairs a damaged coordinate
        except (RrplaneError, OSError):
            raise
        except Exception as exc:  # noqa: BLE001 - zarr, numcodecs, JSON: wrap them
            raise SweepStoreError(f"store {where}: unusable ({type(exc).__name__}: {exc}); "
                                  "delete the store and rerun the sweep") from None
        return self

    @classmethod
    def open_existing(cls, store: Any) -> _Store:
        """Open a finished or partial store read-only after checking its metadata."""
        zarr = _require("zarr")
        obj, where = _store_object(zarr, store, read_only=True)
        if isinstance(store, (str, os.PathLike)) and not os.path.isdir(where):
            raise SweepStoreError(f"store {where}: no such directory")
        try:
            meta = _read_meta(obj, where)
            if meta is None:
                raise SweepStoreError(f"store {where}: empty, not an rrplane sweep store")
            docs = _expected_documents(meta)
            missing = _check_documents(obj, where, docs, consolidated=True)
            lost = [p for p in missing if p != _DONE]
            if lost:
                raise SweepStoreError(f"store {where}: {', '.join(map(repr, lost))} deleted; "
                                      "rerun the sweep with the same arguments to recompute")
            chunking = Chunking(tuple(meta["shape"]), tuple(meta["chunk_shape"]),
                                int(meta["axis"]))
            self = cls(obj, where, meta, chunking)
            values = [self.coordinate(n) for n in meta["names"]]
            if _digest({"names": tuple(meta["names"]), "values": tuple(values)}) \
                    != meta["components"]["grid"]:
                raise SweepStoreError(f"store {where}: the coordinates differ from the sweep's "
                                      "grid (edited); delete the store and rerun the sweep")
        except (RrplaneError, OSError):
            raise
        except Exception as exc:  # noqa: BLE001 - zarr, numcodecs, JSON: wrap them
            raise SweepStoreError(f"store {where}: unusable ({type(exc).__name__}: {exc}); "
                                  "delete the store and rerun the sweep") from None
        return self

    def coordinate(self, name: str) -> NDArray[np.float64]:
        """A swept parameter's values as stored."""
        try:
            return np.asarray(self._array(name)[:], dtype=np.float64)
        except Exception as exc:  # noqa: BLE001 - a checksum or decoding failure
            raise _corrupt(self.where, name, "c/0", "the coordinate", exc) from None

    def flags(self) -> NDArray[np.bool_]:
        """The done flag of every chunk, as stored."""
        if not _sync(self.store.exists(f"{_DONE}/zarr.json")):
            return np.zeros(self.chunking.n_chunks, dtype=bool)
        try:
            return np.asarray(self._array(_DONE)[:], dtype=bool)
        except Exception as exc:  # noqa: BLE001 - a checksum or decoding failure
            raise SweepStoreError(
                f"store {self.where}: the done flags ({_DONE}) are corrupt ({type(exc).__name__}:"
                f" {exc}); delete the folder {_DONE} and rerun the sweep (every chunk is then "
                "recomputed), or delete the store"
            ) from None

    def done(self, decode: bool = True) -> NDArray[np.bool_]:
        """One flag per chunk: its values are in the store, in every variable.

        A chunk counts as done when it is flagged and each variable's chunk file exists; with
        ``decode`` each such file is also read (its checksum verified), one chunk at a time.
        A file that does not decode raises SweepStoreError naming it.
        """
        done = self.flags()
        ch = self.chunking
        flagged = [int(i) for i in np.flatnonzero(done)]
        keys = [ch.key(i) for i in flagged]
        for v in self.meta["variables"]:
            present = _keys(self.store, f"{v}/c")
            for i, key in zip(flagged, keys):
                if f"{v}/{key}" not in present:
                    done[i] = False
        if decode:
            self._verify([(v, int(i)) for v in self.meta["variables"]
                          for i in np.flatnonzero(done)])
        return done

    def _verify(self, chunks: Sequence[tuple[str, int]]) -> None:
        """Check the crc32c checksum of each chunk file (the last 4 bytes, little-endian, of
        the crc32c of the rest: the zarr v3 crc32c codec), read in batches of about 32 MiB."""
        import google_crc32c

        ch = self.chunking
        per_batch = max(1, 2**25 // (8 * max(1, math.prod(ch.chunks))))
        for first in range(0, len(chunks), per_batch):
            batch = chunks[first:first + per_batch]
            keys = [f"{v}/{ch.key(i)}" for v, i in batch]
            for (v, i), data in zip(batch, _get_many(self.store, keys)):
                if data is None:
                    problem = "the file disappeared while it was read"
                elif len(data) < 4:
                    problem = f"{len(data)} bytes, shorter than its checksum"
                elif google_crc32c.value(data[:-4]) != int.from_bytes(data[-4:], "little"):
                    problem = "crc32c checksum mismatch"
                else:
                    continue
                a, b = ch.bounds(i)
                raise _corrupt(self.where, v, ch.key(i),
                               f"chunk {i} (designs {a}..{b - 1}) of variable", problem)

    def write(self, i: int, values: Mapping[str, NDArray[np.float64]]) -> None:
        """Write chunk ``i``'s values, then mark it done (a kill in between recomputes it)."""
        block = self.chunking.block(i)
        shape = tuple(s.stop - s.start for s in block)
        try:
            import asyncio

            arrays = [(self._array(v).async_array, np.asarray(values[v]).reshape(shape))
                      for v in self.meta["variables"]]

            flags = self._array(_DONE).async_array

            async def chunk() -> None:
                # the variables at once (compression runs concurrently), then the flag
                await asyncio.gather(*(a.setitem(block, x) for a, x in arrays))
                await flags.setitem(i, True)

            _sync(chunk())
        except (RrplaneError, OSError):
            raise
        except Exception as exc:  # noqa: BLE001 - zarr, numcodecs: wrap them
            raise SweepStoreError(
                f"store {self.where}: writing chunk {i} failed ({type(exc).__name__}: {exc}); "
                "delete the store and rerun the sweep"
            ) from None

    def consolidate(self) -> None:
        """Consolidated metadata in the root zarr.json, for readers such as xarray."""
        zarr = _require("zarr")
        import warnings

        with warnings.catch_warnings():
            # "not part of the zarr v3 specification yet": xarray reads it, and so do we
            warnings.simplefilter("ignore")
            zarr.consolidate_metadata(self.store, zarr_format=3)

    def dataset(self, chunks_done: bool) -> xr.Dataset:
        """The store as a lazy Dataset (dask arrays backed by the zarr chunks)."""
        xr = _require("xarray")
        root = _json(self.store, "zarr.json", self.where) or {}
        try:
            import dask  # noqa: F401
            chunks: Any = {}
        except ImportError:  # lazily indexed arrays instead
            chunks = None
        try:
            ds = xr.open_zarr(self.store, consolidated="consolidated_metadata" in root,
                              zarr_format=3, chunks=chunks)
        except Exception as exc:  # noqa: BLE001 - zarr, xarray: wrap them
            raise SweepStoreError(f"store {self.where}: xarray cannot open it "
                                  f"({type(exc).__name__}: {exc}); delete the store and rerun "
                                  "the sweep") from None
        ds = ds[list(self.meta["variables"])]
        attrs = dict(self.meta["attrs"])
        if chunks_done:
            done = self.done(decode=False)
            attrs["chunks_done"] = f"{int(done.sum())}/{done.size}"
        ds.attrs = attrs
        return ds


def _check_meta(where: str, found: Mapping[str, Any], meta: dict[str, Any]) -> None:
    if found["fingerprint"] != meta["fingerprint"]:
        old = found.get("components", {})
        differ = [k for k, v in meta["components"].items() if old.get(k) != v]
        raise SweepStoreError(
            f"store {where} holds a different sweep (differs in: "
            f"{', '.join(differ) or 'unknown'}); rerun with the same arguments to resume it, or "
            "give another store path"
        )
    if dict(found) != meta:
        raise SweepStoreError(
            f"store {where}: its metadata ({_SWEEP}/zarr.json) differs from this sweep's (in: "
            f"{_differences(found, meta)}) although the fingerprint matches: delete the store "
            "and rerun the sweep"
        )


# --------------------------------------------------------------------------------------------
# the Dataset


def _describe_torque(torque: Any) -> str:
    if torque is None:
        return "none (free motion)"
    if isinstance(torque, SampledTorque):
        return f"SampledTorque ({torque.kind}, {torque.t.size} samples)"
    arm = "the simulated arm" if torque.arm is None else repr(torque.arm)
    platform = "the simulated platform" if torque.platform is None else repr(torque.platform)
    if isinstance(torque, Feedforward):
        return f"Feedforward planned for {arm} on {platform}"
    kp, kd = (float(np.asarray(g).reshape(-1)[0]) for g in (torque.kp, torque.kd))
    return (f"Tracking kp={kp!r} kd={kd!r} feedforward={torque.feedforward} planned for {arm} "
            f"on {platform}")


def _attr_value(v: Any) -> str | int | float | list[float]:
    """An attribute value that JSON and netCDF can hold."""
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_)):
        return int(v)
    try:
        values = [float(x) for x in np.asarray(v, dtype=np.float64).ravel()]
    except (TypeError, ValueError):
        return repr(v)
    return values[0] if len(values) == 1 else values


def dataset_attrs(plan: SweepPlan, chunk_size: int) -> dict[str, Any]:
    """Attributes of the result: the fixed parameters, t's range and size, frame, version."""
    from . import __version__

    attrs: dict[str, Any] = {
        "title": f"rrplane sweep ({plan.kind} dynamics)",
        "source": "rrplane.sweep: two-link robot arm on a moving platform",
        "references": REFERENCES,
        "kind": plan.kind,
    }
    if plan.kind == "inverse":
        attrs["frame"] = plan.frame
    attrs["swept"] = " ".join(plan.names)
    attrs["platform_kind"] = plan.platform_kind
    for k, v in plan.base.items():
        if v is not None:
            attrs[k] = v
    if plan.platform_kind == "station" and "altitude" not in plan.names:
        radius = plan.base.get("radius")
        if radius is not None:
            attrs["altitude"] = radius - EARTH_RADIUS
    if plan.states is not None:
        attrs["motion"] = "explicit joint states"
    attrs.update(t_start=float(plan.t[0]), t_stop=float(plan.t[-1]), t_size=int(plan.t.size))
    if plan.kind == "forward":
        attrs["torque"] = _describe_torque(plan.torque)
        attrs["reference"] = "the torque source's motion law (Cycloidal), swept A1 A2 omega0"
        for k, v in plan.options.items():
            if v is not None:
                attrs[f"simulate_{k}"] = _attr_value(v)
    attrs["chunk_size"] = chunk_size
    attrs["rrplane_version"] = __version__
    return attrs


def _dataset(names: Sequence[str], values: Sequence[NDArray[np.float64]],
             variables: Sequence[str], flat: Mapping[str, NDArray[np.float64]],
             attrs: Mapping[str, Any]) -> xr.Dataset:
    """An in-memory Dataset from the flat (C-order) results."""
    xr = _require("xarray")
    shape = tuple(v.size for v in values)
    data = {v: (tuple(names), flat[v].reshape(shape), _variable_attrs(v)) for v in variables}
    coords = {n: (n, np.asarray(v), _coord_attrs(n)) for n, v in zip(names, values)}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))


def open_sweep(store: Any, *, verify: bool = True) -> xr.Dataset:
    """Read a sweep store back as a lazy Dataset (dask arrays backed by the store's chunks).

    Designs of chunks not computed yet are NaN; ``attrs["chunks_done"]`` says how many of how
    many chunks are in (a chunk counts when it is flagged done and every variable's chunk file
    exists).

    Parameters
    ----------
    store:
        The store's directory, or a zarr store object.
    verify:
        Also read every done chunk once (one at a time) to verify its checksum, so that a
        corrupt chunk is reported here rather than when the lazy arrays are read. The metadata
        of every array is always checked against what :func:`sweep` writes.

    Raises
    ------
    SweepStoreError
        Not a sweep store, a store of another format, edited metadata, deleted arrays, or (with
        ``verify``) a chunk that fails its checksum.
    """
    opened = _Store.open_existing(store)
    if verify:
        opened.done(decode=True)
    return opened.dataset(chunks_done=True)


# --------------------------------------------------------------------------------------------
# running


OnResult = Callable[[int, Mapping[str, NDArray[np.float64]]], None]


def _run_in_process(plan: SweepPlan, chunking: Chunking, todo: Sequence[int],
                    accept: OnResult) -> None:
    for i in todo:
        accept(i, run_chunk(plan, *chunking.bounds(i)))


def _check_client(client: Any) -> None:
    if client is not None and not callable(getattr(client, "submit", None)):
        raise ParameterError(f"client = {client!r}: expected a dask.distributed.Client (or None "
                             "to run in-process)")


def _run_on_client(client: Any, plan: SweepPlan, chunking: Chunking, todo: Sequence[int],
                   accept: OnResult) -> None:
    """One Dask task per chunk, a bounded number in flight (so results never pile up in this
    process); results written as they complete; the rest cancelled on error."""
    distributed = _require("distributed")
    try:
        slots = sum(client.nthreads().values())
    except Exception:  # noqa: BLE001 - a client without workers' info: a fixed window
        slots = 2
    window = max(4, 2 * slots)
    pending = iter(todo)
    futures: dict[Any, int] = {}
    queue = distributed.as_completed(with_results=True)

    def submit() -> None:
        i = next(pending, None)
        if i is not None:
            future = client.submit(run_chunk, plan, *chunking.bounds(i), pure=False)
            futures[future] = i
            queue.add(future)

    try:
        for _ in range(window):
            submit()
        for future, values in queue:
            accept(futures.pop(future), values)
            submit()
    finally:
        if futures:
            client.cancel(list(futures))


def _available_memory() -> int | None:
    """Bytes this process can still allocate, as far as Linux tells (None: unknown)."""
    limits = []
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    limits.append(int(line.split()[1]) * 1024)
    except (OSError, ValueError, IndexError):
        pass
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
        if soft != resource.RLIM_INFINITY:
            with open("/proc/self/statm", encoding="ascii") as f:
                used = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
            limits.append(soft - used)
    except (ImportError, OSError, ValueError, IndexError):
        pass
    return min(limits) if limits else None


def _in_memory_result(n: int, variables: Sequence[str]) -> dict[str, NDArray[np.float64]]:
    """NaN-filled result arrays, after checking that they fit."""
    need = 8 * n * len(variables)
    message = (f"the sweep's result needs {need} bytes ({need / 2**30:.3g} GiB: {n} designs x "
               f"{len(variables)} variables x 8 bytes) in memory, more than is available; pass "
               "store= (a directory) to stream it to a Zarr store chunk by chunk, or sweep "
               "fewer designs")
    available = _available_memory()
    if available is not None and need > available:
        raise MemoryError(message)
    try:
        return {v: np.full(n, np.nan) for v in variables}
    except MemoryError:
        raise MemoryError(message) from None


def sweep(
    arm: Arm,
    platform: Platform,
    motion: Cycloidal | JointStates | None,
    t: ArrayLike,
    grid: Mapping[str, ArrayLike],
    *,
    frame: str = "inertial",
    kind: str = "inverse",
    reduce: Sequence[str] | None = None,
    chunk_size: int | None = None,
    store: str | os.PathLike[str] | Any | None = None,
    client: Any = None,
    progress: bool = False,
    torque: TorqueSource = _MISSING,
    simulate_options: Mapping[str, Any] | None = None,
    threads: int | None = None,
) -> xr.Dataset:
    """Reduce the dynamics of every design of a grid's outer product to a labelled Dataset.

    Parameters
    ----------
    arm, platform, motion:
        The values of everything not swept (single values). ``motion`` is a
        :class:`Cycloidal` law, or (``kind="inverse"``) explicit :class:`JointStates` of shape
        ``t.shape`` shared by every design; with ``kind="forward"`` it may be None (the torque
        source's law).
    t:
        1-D array of times (s), shared by every design.
    grid:
        Parameter names mapped to 1-D arrays of finite values; the sweep is their outer
        product, with one dimension per name in this order. Names: ``l1 l2 m1 m2 c1 c2 J1 J2``
        (arm), ``omega omega_dot radius gravity_x gravity_y`` (platform; on a station
        ``altitude`` instead, which re-derives omega, radius and the field as
        :meth:`Platform.station` does), ``A1 A2 omega0`` (the law).
    frame:
        ``"inertial"`` or ``"platform"``: the formulation of the torques (``kind="inverse"``).
    kind:
        ``"inverse"``: the motor torques of ``motion``, reduced in the Rust core to
        ``M1_peak M2_peak`` (max |M|), ``M1_rms M2_rms`` (sqrt(int M^2 dt / (t[-1] - t[0]))),
        ``P1_peak P2_peak`` (max |P|, with the motor powers P1 = M1 dphi1 and
        P2 = M2 (dphi2 - dphi1)), ``work`` (int (|P1| + |P2|) dt) and ``net_work``
        (int (P1 + P2) dt), integrals by the trapezoidal rule over ``t``.
        ``"forward"``: :func:`rrplane.simulate` under ``torque`` from the reference law's state
        at ``t[0]``, reduced per chunk to ``phi1_err_peak phi2_err_peak``
        (max over t of |phi_i - phi_i_ref|, the reference being the torque source's law with
        the swept A1 A2 omega0) and the final state ``phi1_final phi2_final dphi1_final
        dphi2_final`` at ``t[-1]``.
    reduce:
        The variables to keep (default: all of the kind's).
    chunk_size:
        At most this many designs per chunk (default: :func:`default_chunk_size`); memory is
        O(chunk_size). A chunk is a block of whole trailing rows of the grid (see
        :func:`grid_chunking`), which is also one zarr chunk of the store's arrays.
    store:
        A Zarr store (a directory path, or a zarr store object): chunks are written as they
        finish and nothing of the grid's size is held in memory; rerunning with the same
        arguments resumes, computing only the chunks that are missing (after checking the
        metadata and the checksum of every chunk it keeps).
    client:
        A ``dask.distributed.Client`` (anything with ``submit``): chunks run as tasks on
        its workers. Default: in-process
        on all cores.
    progress:
        Show a tqdm progress bar over chunks.
    torque:
        ``kind="forward"`` only (required there): :class:`Feedforward`, :class:`Tracking`,
        :class:`SampledTorque` (shared by every design) or None (free motion). A Feedforward
        or Tracking source's law is replaced by the swept law; its ``arm`` and ``platform``
        (if given) stay fixed, e.g. torques planned for a fixed platform applied across omega.
    simulate_options:
        ``kind="forward"`` only: keyword arguments of :func:`rrplane.simulate` (method, rtol,
        atol, step, max_step, max_steps, q0, dq0).
    threads:
        Threads per chunk in the core (default: all cores); results do not depend on it.

    Returns
    -------
    xarray.Dataset
        One data variable per reduction, of the grid's shape, with the grid's values as
        coordinates; attributes record the fixed parameters, t's range and size, the frame and
        the package version. With ``store`` it is the store's lazy Dataset (dask arrays backed
        by its chunks), without it an in-memory one.

    Raises
    ------
    ParameterError
        Unknown grid name, empty or non-finite values, times not strictly increasing, bad
        fixed parameters or options, a ``client`` that is not a Dask client.
    SweepStoreError
        ``store`` holds a different sweep, is not a sweep store (or of an older format), has
        edited metadata or a corrupt chunk (the message names it and says what to do).
    MemoryError
        Without ``store``, the result (8 bytes per design and variable) does not fit in memory.
    MissingDependencyError
        xarray (always), zarr (``store``), dask (``client``) or tqdm (``progress``) missing.
    """
    _require("xarray")
    check_sweep_keywords(grid, frame=frame, kind=kind, reduce=reduce, chunk_size=chunk_size,
                         progress=progress, simulate_options=simulate_options, threads=threads)
    _check_client(client)
    plan = make_plan(arm, platform, motion, t, grid, frame=frame, kind=kind, reduce=reduce,
                     torque=torque, simulate_options=simulate_options, threads=threads)
    n = plan.size
    if chunk_size is None:
        chunk_size = default_chunk_size(plan)
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) \
            or chunk_size < 1:
        raise ParameterError(f"chunk_size = {chunk_size!r}: expected a positive integer")
    chunk_size = int(min(chunk_size, n))
    chunking = grid_chunking(plan.shape, chunk_size)
    attrs = dataset_attrs(plan, chunk_size)
    todo = list(range(chunking.n_chunks))

    writer: _Store | None = None
    flat: dict[str, NDArray[np.float64]] = {}
    if store is not None:
        components = fingerprint_components(plan, chunk_size)
        meta: dict[str, Any] = {
            "format": STORE_FORMAT, "fingerprint": _digest(components),
            "components": components, "names": list(plan.names),
            "shape": list(plan.shape), "n": n, "chunk_size": chunk_size,
            "chunk_shape": list(chunking.chunks), "axis": chunking.axis,
            "n_chunks": chunking.n_chunks, "variables": list(plan.variables),
            "attrs": attrs,
        }
        meta = json.loads(json.dumps(meta))
        meta["checksum"] = _digest(meta)
        writer = _Store.open(store, meta, chunking, plan)
        done = writer.done(decode=True)
        todo = [i for i in todo if not done[i]]
    else:
        flat = _in_memory_result(n, plan.variables)

    def accept(i: int, values: Mapping[str, NDArray[np.float64]]) -> None:
        if writer is not None:
            writer.write(i, values)
        else:
            a, b = chunking.bounds(i)
            for v in plan.variables:
                flat[v][a:b] = values[v]
        if bar is not None:
            bar.update(1)

    bar = None
    if progress:
        tqdm = _require("tqdm")
        bar = tqdm.tqdm(total=chunking.n_chunks, initial=chunking.n_chunks - len(todo),
                        unit="chunk", desc=f"rrplane sweep ({n} designs)")
    try:
        if client is None:
            _run_in_process(plan, chunking, todo, accept)
        else:
            _run_on_client(client, plan, chunking, todo, accept)
    finally:
        if bar is not None:
            bar.close()
    if writer is not None:
        writer.consolidate()
        return writer.dataset(chunks_done=False)
    return _dataset(plan.names, plan.values, plan.variables, flat, attrs)
