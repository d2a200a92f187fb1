"""The sweep plan: the names a grid may use, its axes and their validation, :func:`make_plan`.

A :class:`SweepPlan` holds everything a chunk needs as plain picklable values, so a Dask
worker can compute any chunk from the plan alone.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import parameters
from .._params import as_threads, as_times
from ..dynamics.inverse import FRAMES
from ..errors import ParameterError
from ..model import (
    EARTH_RADIUS,
    LAWS,
    MU_EARTH,
    Arm,
    JointStates,
    Law,
    Platform,
    SplineLaw,
)
from ..model.drive import drive_params
from ..model.sources import Feedforward, SampledTorque, Tracking
from .axes import _fixed_value, _grid_axes, _validate_axes
from .gradients import check_wrt, gradient_variables
from .names import (
    _LAW_CLASSES,
    _STATION_DERIVED,
    DRIVE_NAMES,
    DRIVE_REDUCTIONS,
    FORWARD_REDUCTIONS,
    INVERSE_REDUCTIONS,
    KINDS,
    LAW_NAMES,
    LOAD_REDUCTIONS,
    MOTION_NAMES,
    SIMULATE_OPTIONS,
    SIZING_REDUCTIONS,
)
from .times import check_times


class _Missing:
    def __repr__(self) -> str:
        return "<required with dynamics='forward'>"


_MISSING: Any = _Missing()


@dataclass(frozen=True, eq=False)
class SweepPlan:
    """The inputs of every chunk of one sweep: plain numbers, numpy arrays and model objects.

    Built by :func:`sweep` (through :func:`make_plan`); passed to :func:`run_chunk`
    (in-process or as a Dask task).

    Parameters
    ----------
    dynamics : {"inverse", "forward"}
        What the sweep computes.
    frame : {"inertial", "platform"}
        The formulation of an inverse sweep.
    names : tuple of str
        The swept names, one axis of the grid each.
    values : tuple of numpy.ndarray
        Their values, 1-D each.
    base : dict of str to float or None
        The fixed parameters by grid name (None: the homogeneous-bar default).
    platform_kind : str
        The kind of the base platform.
    t : numpy.ndarray or None
        The times (s) shared by every design, 1-D, read-only; None when each design is sampled
        over its own move (``samples``, ``per_design``).
    states : JointStates or None
        Explicit joint states shared by every design, or None for the law.
    torque : object
        The torque source of a forward sweep (None otherwise, or for free motion).
    options : dict of str to object
        The integrator's options of a forward sweep.
    variables : tuple of str
        The reductions kept.
    threads : int or None
        Threads per chunk (None: all cores).
    law_kind : {"cycloidal", "point_to_point", "spline"}, optional
        The law's kind (:data:`LAW_NAMES`).
    station : dict of str to object, optional
        A station's recipe without the orbit (see :meth:`orbit`).
    drives : bool, optional
        Whether the designs have drive trains (the arm's, or a swept drive parameter).
    wrt : tuple of str, optional
        The parameters of the gradients (``variables`` then ends with their ``d<var>_d<name>``
        variables, :mod:`rrplane.sweep.gradients`).
    coefficients : tuple of numpy.ndarray, optional
        A spline law's ``(coef1, coef2)``, shared by every design (empty for other laws).
    samples : int, optional
        With ``t`` None: the samples of each design's move, from 0 to its end (else 0).
    per_design : str, optional
        With ``t`` None (else ""): the swept parameter that sets each design's move's end
        (``omega0`` or ``duration``, :mod:`rrplane.grid.times`).
    """

    dynamics: str
    frame: str
    names: tuple[str, ...]
    values: tuple[NDArray[np.float64], ...]
    base: dict[str, float | None]
    platform_kind: str
    t: NDArray[np.float64] | None
    states: JointStates | None
    torque: Any
    options: dict[str, Any]
    variables: tuple[str, ...]
    threads: int | None
    #: The law's kind, a key of :data:`LAW_NAMES` (``"spline"`` for a SplineLaw).
    law_kind: str = "cycloidal"
    #: A station's recipe, from which each swept altitude's station is built.
    #:
    #: Its mu, earth_radius and field (:attr:`Platform.recipe` without the orbit); empty for
    #: other platforms.
    station: dict[str, Any] = field(default_factory=dict)
    #: Whether the designs have drive trains (the arm's, or a swept drive parameter).
    drives: bool = False
    #: The parameters of the gradients of the reductions (empty: none).
    wrt: tuple[str, ...] = ()
    #: A spline law's ``(coef1, coef2)``, shared by every design (empty for other laws).
    coefficients: tuple[NDArray[np.float64], ...] = ()
    #: With ``t`` None: the samples of each design's own move (0 when ``t`` is shared).
    samples: int = 0
    #: With ``t`` None: the swept parameter that sets each design's end ("": ``t`` shared).
    per_design: str = ""

    @property
    def n_times(self) -> int:
        """The samples of each design's series."""
        return self.t.size if self.t is not None else int(self.samples or 0)

    def orbit(self, altitude: Any) -> Platform:
        """The station at an altitude, built as the sweep's base station was.

        Parameters
        ----------
        altitude : float or array_like
            The altitude (m).

        Returns
        -------
        Platform
            The station.
        """
        return Platform.station(altitude=altitude, **self.station)

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the grid: one axis per swept name."""
        return tuple(v.size for v in self.values)

    @property
    def size(self) -> int:
        """Number of designs."""
        return math.prod(self.shape)


def law_kind(motion: Law) -> str:
    """The kind of a law (a key of :data:`LAW_NAMES`)."""
    return next(k for k, cls in _LAW_CLASSES.items() if isinstance(motion, cls))


def law_coefficients(motion: Law) -> tuple[NDArray[np.float64], ...]:
    """A law's fixed arrays: a SplineLaw's ``(coef1, coef2)``, else empty."""
    return (motion.coef1, motion.coef2) if isinstance(motion, SplineLaw) else ()


def _check_torque(torque: Any) -> None:
    if torque is None:
        return
    if isinstance(torque, (Feedforward, Tracking)):
        if not isinstance(torque.motion, LAWS):
            raise ParameterError(f"torque.motion = {torque.motion!r}: expected rrplane.Cycloidal, "
                                 "rrplane.PointToPoint or rrplane.SplineLaw")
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


def _same_law(a: Law, b: Law) -> bool:
    fixed = zip(law_coefficients(a), law_coefficients(b))
    return type(a) is type(b) and all(np.array_equal(np.asarray(x), np.asarray(y))
               for x, y in [*zip(a.params().values(), b.params().values()), *fixed])


def make_plan(
    arm: Arm,
    platform: Platform,
    motion: Law | JointStates | None,
    t: ArrayLike | None,
    grid: Mapping[str, ArrayLike],
    *,
    frame: str = "inertial",
    dynamics: str = "inverse",
    reduce: Sequence[str] | None = None,
    torque: Any = _MISSING,
    simulate_options: Mapping[str, Any] | None = None,
    threads: int | None = None,
    wrt: Sequence[str] | str | None = None,
    samples: int | None = None,
    window: bool = False,
) -> SweepPlan:
    """Validate the arguments of :func:`sweep` and gather them into a plan.

    Parameters
    ----------
    arm : Arm
        The fixed arm.
    platform : Platform
        The fixed platform.
    motion : Cycloidal, PointToPoint, SplineLaw, JointStates or None
        The fixed motion (None: a forward sweep's torque source's law).
    t : array_like or None
        The times (s), 1-D, at least two; None: each design over its own move.
    grid : mapping of str to array_like
        The swept names and their values.
    frame : {"inertial", "platform"}, optional
        The formulation of an inverse sweep.
    dynamics : {"inverse", "forward"}, optional
        What the sweep computes.
    reduce : sequence of str or None, optional
        The variables to keep (None: all of the kind's).
    torque : object, optional
        The torque source (required for, and only for, ``dynamics="forward"``).
    simulate_options : mapping of str to object or None, optional
        Keywords of :func:`rrplane.simulate` for a forward sweep.
    threads : int or None, optional
        Threads per chunk.
    wrt : sequence of str or str or None, optional
        Parameters of the reductions' gradients (:func:`rrplane.sweep`).
    samples : int or None, optional
        With ``t=None``: samples per design (:func:`rrplane.grid.times.check_times`).
    window : bool, optional
        Whether an explicit ``t`` may end before a design's move ends.

    Returns
    -------
    SweepPlan
        The plan.

    Raises
    ------
    ParameterError
        For any argument that does not fit: an unknown name or reduction, an empty or
        non-finite grid, a value outside its domain, a wrong type.
    """
    if dynamics not in KINDS:
        raise ParameterError(f"dynamics = {dynamics!r}: expected one of {', '.join(KINDS)}")
    if frame not in FRAMES:
        raise ParameterError(f"frame = {frame!r}: expected one of {', '.join(FRAMES)}")
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform")
    # The core's rule, checked before any store is created or any chunk runs; the reductions'
    # integrals need two samples. Ours: the caller's array is left as it is.
    if t is not None:
        t = as_times(t, check=True, min_len=2).copy()
        t.setflags(write=False)
    axes = _grid_axes(grid)
    if platform.kind == "free":
        raise ParameterError("platform: a free platform (Platform.free) cannot be swept yet; "
                             "its rate is a state the sweep's reductions do not carry (pass "
                             "array parameters to rrplane.simulate or inverse_dynamics instead)")
    is_station = platform.kind == "station"
    if "altitude" in axes and not is_station:
        raise ParameterError("grid['altitude']: only a station platform (Platform.station) "
                             "has an altitude")
    if is_station:
        clash = [k for k in _STATION_DERIVED if k in axes]
        if clash:
            raise ParameterError(
                f"grid[{clash[0]!r}]: a station's omega, radius and field follow from its "
                "altitude; sweep 'altitude', or use a general rrplane.Platform"
            )

    # the torque source and the motion law
    options: dict[str, Any] = {}
    if dynamics == "inverse":
        if torque is not _MISSING:
            raise ParameterError("torque: only dynamics='forward' takes a torque source")
        if simulate_options:
            raise ParameterError("simulate_options: only dynamics='forward' simulates")
        torque = None
    else:
        if torque is _MISSING:
            raise ParameterError(
                "dynamics='forward' needs torque= (Feedforward, Tracking, SampledTorque, or None "
                "for free motion)"
            )
        _check_torque(torque)
        law = getattr(torque, "motion", None)
        if motion is None:
            motion = law
        elif law is not None and (not isinstance(motion, LAWS)
                                  or not _same_law(law, motion)):
            raise ParameterError(
                "motion and torque.motion differ: with dynamics='forward' the reference of the "
                "angle errors is the torque source's law; pass the same law (or None)"
            )
        if not isinstance(motion, LAWS):
            raise ParameterError(f"motion = {motion!r}: dynamics='forward' needs a Cycloidal, "
                                 "PointToPoint or SplineLaw reference law (or a torque source "
                                 "that has one)")
        for key, value in dict(simulate_options or {}).items():
            if key not in SIMULATE_OPTIONS:
                raise ParameterError(f"simulate_options: unknown option {key!r}; known: "
                                     f"{', '.join(SIMULATE_OPTIONS)}")
            options[key] = value

    states = None
    if isinstance(motion, JointStates):
        if t is None:
            check_times(None, samples, window, law_kind=None, axes={}, base={}, wrt=None)
        assert t is not None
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
    elif not isinstance(motion, LAWS):
        raise ParameterError(f"motion = {motion!r}: expected rrplane.Cycloidal, "
                             "rrplane.PointToPoint, rrplane.SplineLaw or JointStates")
    kind_of_law = law_kind(motion) if isinstance(motion, LAWS) else "cycloidal"
    coefficients = law_coefficients(motion) if isinstance(motion, LAWS) else ()
    if states is None:
        others = [k for k in MOTION_NAMES if k in axes and k not in LAW_NAMES[kind_of_law]]
        if others:
            owners = " or ".join(f"rrplane.{_LAW_CLASSES[k].__name__}" for k, names
                                 in LAW_NAMES.items() if others[0] in names)
            raise ParameterError(
                f"grid[{others[0]!r}]: the motion is a {type(motion).__name__}, which has no "
                f"{others[0]} (it is a parameter of {owners})", name=others[0],
                value=axes[others[0]])

    # the fixed parameters
    swept = set(axes)
    if "altitude" in axes:
        swept |= set(_STATION_DERIVED)
    base: dict[str, float | None] = {}
    for k, v in arm.params().items():
        base[k] = None if k in swept else _fixed_value("arm", k, v)
    for k, v in platform.params().items():
        base[k] = None if k in swept else _fixed_value("platform", k, v)
    if isinstance(motion, LAWS):
        for k, v in motion.params().items():
            base[k] = None if k in swept else _fixed_value("motion", k, v)
    has_drives = arm.drives is not None or any(k in axes for k in DRIVE_NAMES)
    if has_drives:
        given: dict[str, Any] = drive_params(arm.drives) if arm.drives is not None else {}
        for k in DRIVE_NAMES:
            v = given.get(k, parameters.BY_NAME[k].default)
            base[k] = None if k in swept else _fixed_value("drives", k, v)
        if dynamics == "forward":
            raise ParameterError("drives: a forward sweep with drive trains is not available "
                                 "(simulate integrates the rotors under sampled joint torques "
                                 "only); sweep dynamics='inverse'")
    # A station remembers how it was built: each swept altitude's station is built the same way
    # (its mu, earth_radius and field), nothing is reverse-engineered from omega and radius.
    station: dict[str, Any] = {}
    if is_station:
        recipe = platform.recipe  # empty for Platform(..., kind="station") built by hand
        station = {"mu": recipe.get("mu", MU_EARTH),
                   "earth_radius": recipe.get("earth_radius", EARTH_RADIUS),
                   "field": recipe.get("field", "central" if float(np.max(
                       platform.central_mu)) > 0 else "uniform")}
    _validate_axes(axes, base, station, coefficients)
    t, samples, per_design = check_times(
        t, samples, window, law_kind=None if states is not None else kind_of_law, axes=axes,
        base=base, wrt=wrt)

    names = (INVERSE_REDUCTIONS + LOAD_REDUCTIONS + DRIVE_REDUCTIONS + SIZING_REDUCTIONS
             if dynamics == "inverse" else FORWARD_REDUCTIONS)
    if reduce is None:
        variables = INVERSE_REDUCTIONS if dynamics == "inverse" else FORWARD_REDUCTIONS
        if has_drives and dynamics == "inverse":
            variables = variables + DRIVE_REDUCTIONS
    else:
        if isinstance(reduce, str):
            reduce = [reduce]
        variables = tuple(reduce)
        for var in variables:
            if dynamics == "forward" and var in LOAD_REDUCTIONS:
                raise ParameterError(f"reduce: {var!r} is a reduction of the loads on the "
                                     "platform, which need prescribed motion: use "
                                     "dynamics='inverse'")
            if var not in names:
                raise ParameterError(f"reduce: unknown reduction {var!r} for "
                                     f"dynamics={dynamics!r}; known: {', '.join(names)}")
            if var in DRIVE_REDUCTIONS + SIZING_REDUCTIONS and not has_drives:
                raise ParameterError(f"reduce: {var!r} is a reduction of the drive trains; "
                                     "give the arm drives (Arm(..., drives=...)) or sweep a "
                                     "drive parameter")
            if var in LOAD_REDUCTIONS and has_drives:
                raise ParameterError(f"reduce: {var!r}: a sweep with drive trains does not "
                                     "reduce the loads on the platform yet; compute them with "
                                     "rrplane.inverse_dynamics(..., loads=True), which "
                                     "includes the rotors (docs/theory.md §15.8)")
            if var in SIZING_REDUCTIONS:
                if states is not None:
                    raise ParameterError("reduce: 'T_min' needs a motion law (Cycloidal, "
                                         "PointToPoint or SplineLaw), not explicit joint "
                                         "states")
                for k in ("omega_dot", "spin_duration"):
                    if k in axes or base.get(k):
                        raise ParameterError(f"reduce: 'T_min' needs a platform of constant "
                                             f"rate; {k} is given (the shortest move would "
                                             "depend on when it starts)")
        if not variables or len(set(variables)) != len(variables):
            raise ParameterError(f"reduce = {list(variables)!r}: give distinct names, at least one")
    wrt_names = check_wrt(wrt, dynamics=dynamics, drives=has_drives, platform=platform,
                          motion=motion, variables=variables)
    variables = variables + gradient_variables(variables, wrt_names)
    if per_design is not None:  # the times each design was sampled over end at its move's end
        variables = variables + ("t_stop",)
    threads = as_threads(threads)
    return SweepPlan(
        dynamics=dynamics, frame=frame, names=tuple(axes), values=tuple(axes.values()), base=base,
        platform_kind=platform.kind, t=t, states=states, torque=torque, options=options,
        variables=variables, threads=threads, station=station, law_kind=kind_of_law,
        drives=has_drives, wrt=wrt_names, coefficients=coefficients, samples=samples or 0,
        per_design=per_design or "",
    )


def default_chunk_size(plan: SweepPlan) -> int:
    """The designs per chunk when ``chunk_size`` is None.

    About 1/64 of the sweep, within 1024..65536 for ``dynamics="inverse"`` (no series are held) and
    at most about 2^21 / len(t) for ``dynamics="forward"`` (whose chunks hold the simulated
    series).

    Parameters
    ----------
    plan : SweepPlan
        The sweep.

    Returns
    -------
    int
        The chunk size.
    """
    n = plan.size
    if plan.dynamics == "inverse" and plan.drives:
        # The drives' pass holds the chunk's series (about ten of n * len(t) values).
        size = max(1, min(4096, 2**20 // plan.n_times, math.ceil(n / 64)))
    elif plan.dynamics == "inverse":
        size = min(65536, max(1024, math.ceil(n / 64)))
    else:
        size = max(1, min(1024, 2**21 // plan.n_times, math.ceil(n / 64)))
    return max(1, min(n, size))
