"""Parameter sweeps at scale: reductions in the core, labelled results, resumable stores, Dask.

:func:`sweep` evaluates the outer product of a grid of parameter values and reduces each design's
torques (``kind="inverse"``) or simulated motion (``kind="forward"``) over time to a few numbers,
returned as an :class:`xarray.Dataset` with one dimension per swept parameter.

How it runs. The grid's outer product is flattened in C order and cut into chunks of
``chunk_size`` consecutive designs. For each chunk the parameter columns are built with numpy
(swept parameters as columns of the chunk's length, the others as length-1 columns) and handed to
the Rust core, which computes the torques and reduces them while it goes
(``rrplane._core.reduce_inverse``): the time series are never materialized, so memory is bounded
by the chunk size whatever the grid's size. Each design is reduced by itself, in time order, so the
results do not depend on the chunking, the number of threads or the machine a chunk ran on.

* ``store``: a Zarr store (a directory). Each finished chunk is written at once, then marked
  done; a sweep restarted with the same arguments computes only the missing chunks. A store
  written by a different sweep raises :class:`SweepStoreError`. :func:`open_sweep` reads a store
  back as a Dataset.
* ``client``: a :class:`dask.distributed.Client`. Each missing chunk becomes one task
  (:func:`run_chunk`, fed plain numpy arrays); results are gathered as they complete and written
  to the store. A worker lost mid-sweep makes Dask run its tasks again elsewhere.

xarray, zarr, dask and tqdm are imported only when needed (``pip install 'rrplane[sweep]'``).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields, is_dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._params import as_threads, as_times
from .dynamics import FRAMES
from .errors import ParameterError, RrplaneError
from .forward import Feedforward, SampledTorque, Tracking, simulate
from .model import EARTH_RADIUS, MU_EARTH, Arm, Cycloidal, JointStates, Platform

if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

    from .forward import TorqueSource

#: Arm parameters that can be swept.
ARM_NAMES: tuple[str, ...] = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")
#: Platform parameters that can be swept (``altitude`` only on a station).
PLATFORM_NAMES: tuple[str, ...] = (
    "omega", "omega_dot", "radius", "gravity_x", "gravity_y", "spin_duration", "gradient_mu",
)
#: Motion-law parameters that can be swept.
MOTION_NAMES: tuple[str, ...] = ("A1", "A2", "omega0")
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
COORD_UNITS: dict[str, str] = {
    "l1": "m", "l2": "m", "m1": "kg", "m2": "kg", "c1": "m", "c2": "m",
    "J1": "kg m^2", "J2": "kg m^2", "omega": "rad/s", "omega_dot": "rad/s^2", "radius": "m",
    "gravity_x": "m/s^2", "gravity_y": "m/s^2", "altitude": "m", "A1": "rad", "A2": "rad",
    "omega0": "rad/s",
}

#: Version of the store layout (part of the fingerprint).
STORE_FORMAT = 1
_META = "rrplane_sweep"
_DONE = "_done"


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
           dict[str, NDArray[np.float64]]]:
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
                                 gravity="central" if central else "uniform")
        platform = {k: np.atleast_1d(np.asarray(v, dtype=np.float64))
                    for k, v in orbit.params().items()}
        for k in ("omega_dot", "spin_duration"):
            c = col(k)
            if c is not None:
                platform[k] = c
    else:
        platform = {k: c for k in PLATFORM_NAMES if (c := col(k)) is not None}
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
    out = _core.reduce_inverse(stop - start, arm, platform, motion, plan.t, frame=plan.frame,
                               threads=plan.threads)
    return {v: np.asarray(out[v], dtype=np.float64) for v in plan.variables}


def _scalar_or_column(c: NDArray[np.float64]) -> float | NDArray[np.float64]:
    return float(c[0]) if c.size == 1 else c


def _forward_chunk(plan: SweepPlan, start: int, stop: int) -> dict[str, NDArray[np.float64]]:
    n = stop - start
    arm_c, plat_c, mot_c = chunk_columns(plan, start, stop)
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
    return Platform(p["omega"], p["radius"], (p["gravity_x"], p["gravity_y"]),
                    omega_dot=p["omega_dot"], spin_duration=p.get("spin_duration") or 0.0,
                    gradient_mu=p.get("gradient_mu") or 0.0, kind=kind)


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
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:  # checked here too: before any store is created
        raise ParameterError(f"t = {t[bad[0]]} (at index {bad[0]}): times must be finite")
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
        for v in variables:
            if v not in names:
                raise ParameterError(f"reduce: unknown reduction {v!r} for kind={kind!r}; "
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
# the store


class _Store:
    """A Zarr group holding one flat float64 array per variable (length N, chunks of
    ``chunk_size``), the grid's coordinates, a 'done' flag per chunk and the metadata."""

    def __init__(self, group: Any, meta: dict[str, Any]) -> None:
        self.group = group
        self.meta = meta

    @classmethod
    def open(cls, store: Any, meta: dict[str, Any], plan: SweepPlan) -> _Store:
        zarr = _require("zarr")
        where = store
        if isinstance(store, (str, os.PathLike)):
            where = os.fspath(store)
            if os.path.exists(where) and not (os.path.isdir(where) and not os.listdir(where)):
                group = _open_existing(zarr, where, mode="r+")
                _check_meta(where, group.attrs.get(_META), meta)
                return cls._ready(group, meta, plan)
        else:
            try:
                group = zarr.open_group(store=where, mode="r+")
            except (FileNotFoundError, KeyError, zarr.errors.NodeNotFoundError):
                group = None
            if group is not None:
                _check_meta(repr(where), group.attrs.get(_META), meta)
                return cls._ready(group, meta, plan)
        group = zarr.open_group(store=where, mode="w-", attributes={_META: meta})
        return cls._ready(group, meta, plan)

    @classmethod
    def _ready(cls, group: Any, meta: dict[str, Any], plan: SweepPlan) -> _Store:
        """Create what is missing (a killed run may have stopped while creating the arrays)."""
        n, cs, n_chunks = meta["n"], meta["chunk_size"], meta["n_chunks"]
        present = set(group.array_keys())
        for v in meta["variables"]:
            if v not in present:
                group.create_array(v, shape=(n,), chunks=(cs,), dtype="float64",
                                   fill_value=np.nan, attributes=VARIABLES[v])
        if _DONE not in present:
            group.create_array(_DONE, shape=(n_chunks,), chunks=(1,), dtype="bool",
                               fill_value=False, compressors=None)
        coords = group.require_group("coords")
        have = set(coords.array_keys())
        for name, values in zip(plan.names, plan.values):
            if name not in have:
                coords.create_array(name, shape=values.shape, dtype="float64")
            coords[name][:] = values
        return cls(group, meta)

    def done(self) -> NDArray[np.bool_]:
        """One flag per chunk: its values are in the store."""
        return np.asarray(self.group[_DONE][:], dtype=bool)

    def read(self, variable: str) -> NDArray[np.float64]:
        """The whole flat array of one variable (NaN where not computed)."""
        return np.asarray(self.group[variable][:], dtype=np.float64)

    def write(self, i: int, start: int, stop: int, values: Mapping[str, NDArray]) -> None:
        """Write chunk ``i``'s values, then mark it done (a kill in between recomputes it)."""
        for v in self.meta["variables"]:
            self.group[v][start:stop] = values[v]
        self.group[_DONE][i] = True


def _open_existing(zarr: Any, where: str, mode: str) -> Any:
    try:
        return zarr.open_group(store=where, mode=mode)
    except Exception as exc:  # noqa: BLE001 - any failure means: not our store
        raise SweepStoreError(
            f"store {where}: exists and is not an rrplane sweep store ({type(exc).__name__}); "
            "give a new path or an empty directory"
        ) from None


def _check_meta(where: str, found: Any, meta: dict[str, Any]) -> None:
    if not isinstance(found, Mapping) or "fingerprint" not in found:
        raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store; give a "
                              "new path or an empty directory")
    if found["fingerprint"] == meta["fingerprint"]:
        return
    old = found.get("components", {})
    differ = [k for k, v in meta["components"].items() if old.get(k) != v]
    raise SweepStoreError(
        f"store {where} holds a different sweep (differs in: {', '.join(differ) or 'unknown'}); "
        "rerun with the same arguments to resume it, or give another store path"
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
    xr = _require("xarray")
    shape = tuple(v.size for v in values)
    data = {v: (tuple(names), flat[v].reshape(shape), dict(VARIABLES[v])) for v in variables}
    coords = {n: (n, np.asarray(v), {"units": COORD_UNITS[n]}) for n, v in zip(names, values)}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))


def open_sweep(store: Any) -> xr.Dataset:
    """Read a sweep store back as a Dataset (NaN for designs of chunks not yet computed;
    ``attrs["chunks_done"]`` says how many of how many chunks are in)."""
    zarr = _require("zarr")
    where = os.fspath(store) if isinstance(store, (str, os.PathLike)) else store
    group = (_open_existing(zarr, where, mode="r") if isinstance(where, str)
             else zarr.open_group(store=where, mode="r"))
    meta = group.attrs.get(_META)
    if not isinstance(meta, Mapping) or "fingerprint" not in meta:
        raise SweepStoreError(f"store {where}: not an rrplane sweep store")
    names = list(meta["names"])
    values = [np.asarray(group["coords"][n][:], dtype=np.float64) for n in names]
    flat = {v: np.asarray(group[v][:], dtype=np.float64) for v in meta["variables"]}
    done = np.asarray(group[_DONE][:], dtype=bool)
    attrs = {**meta["attrs"], "chunks_done": f"{int(done.sum())}/{done.size}"}
    return _dataset(names, values, meta["variables"], flat, attrs)


# --------------------------------------------------------------------------------------------
# running


OnResult = Callable[[int, Mapping[str, NDArray[np.float64]]], None]
Bounds = list[tuple[int, int]]


def _run_in_process(plan: SweepPlan, bounds: Bounds, todo: Sequence[int],
                    accept: OnResult) -> None:
    for i in todo:
        accept(i, run_chunk(plan, *bounds[i]))


def _run_on_client(client: Any, plan: SweepPlan, bounds: Bounds, todo: Sequence[int],
                   accept: OnResult) -> None:
    """One Dask task per chunk; results written as they complete; the rest cancelled on error."""
    distributed = _require("distributed")
    futures = {client.submit(run_chunk, plan, *bounds[i], pure=False): i for i in todo}
    try:
        for future, values in distributed.as_completed(list(futures), with_results=True):
            accept(futures.pop(future), values)
    finally:
        if futures:
            client.cancel(list(futures))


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
        Designs per chunk (default: :func:`default_chunk_size`); memory is O(chunk_size).
    store:
        A Zarr store (a directory path, or a zarr store object): chunks are written as they
        finish; rerunning with the same arguments resumes, computing only the missing chunks.
    client:
        A ``dask.distributed.Client``: chunks run as tasks on its workers. Default: in-process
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
        the package version.

    Raises
    ------
    ParameterError
        Unknown grid name, empty or non-finite values, bad fixed parameters or options.
    SweepStoreError
        ``store`` holds a different sweep, or is not a sweep store.
    MissingDependencyError
        xarray (always), zarr (``store``), dask (``client``) or tqdm (``progress``) missing.
    """
    _require("xarray")
    plan = make_plan(arm, platform, motion, t, grid, frame=frame, kind=kind, reduce=reduce,
                     torque=torque, simulate_options=simulate_options, threads=threads)
    n = plan.size
    if chunk_size is None:
        chunk_size = default_chunk_size(plan)
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) \
            or chunk_size < 1:
        raise ParameterError(f"chunk_size = {chunk_size!r}: expected a positive integer")
    chunk_size = int(min(chunk_size, n))
    bounds: Bounds = [(a, min(a + chunk_size, n)) for a in range(0, n, chunk_size)]
    attrs = dataset_attrs(plan, chunk_size)
    flat = {v: np.full(n, np.nan) for v in plan.variables}
    todo = list(range(len(bounds)))

    writer: _Store | None = None
    if store is not None:
        components = fingerprint_components(plan, chunk_size)
        meta = {
            "format": STORE_FORMAT, "fingerprint": _digest(components),
            "components": components, "names": list(plan.names),
            "shape": list(plan.shape), "n": n, "chunk_size": chunk_size,
            "n_chunks": len(bounds), "variables": list(plan.variables),
            "attrs": json.loads(json.dumps(attrs)),
        }
        writer = _Store.open(store, meta, plan)
        done = writer.done()
        if done.any():
            for v in plan.variables:
                flat[v][:] = writer.read(v)
        todo = [i for i in todo if not done[i]]

    def accept(i: int, values: Mapping[str, NDArray[np.float64]]) -> None:
        a, b = bounds[i]
        for v in plan.variables:
            flat[v][a:b] = values[v]
        if writer is not None:
            writer.write(i, a, b, values)
        if bar is not None:
            bar.update(1)

    bar = None
    if progress:
        tqdm = _require("tqdm")
        bar = tqdm.tqdm(total=len(bounds), initial=len(bounds) - len(todo), unit="chunk",
                        desc=f"rrplane sweep ({n} designs)")
    try:
        if client is None:
            _run_in_process(plan, bounds, todo, accept)
        else:
            _run_on_client(client, plan, bounds, todo, accept)
    finally:
        if bar is not None:
            bar.close()
    return _dataset(plan.names, plan.values, plan.variables, flat, attrs)
