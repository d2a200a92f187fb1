"""The sweep's TOML configuration (format: docs/sweep.md), read against the parameter table.

:func:`load_config` reads a file, :func:`parse_config` a parsed document; the result is a
:class:`SweepConfig` whose :meth:`SweepConfig.run` calls :func:`rrplane.sweep`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import parameters
from .._params import MAX_COUNT
from ..dynamics.derivatives import DERIVATIVE_PARAMS
from ..dynamics.forward import METHODS
from ..errors import ConfigError, PlatformSpecError
from ..model import Arm, Law, Platform, build
from ..model.sources import Feedforward, Tracking
from .names import (
    DRIVE_REDUCTIONS,
    FORWARD_REDUCTIONS,
    GRID_NAMES,
    INVERSE_REDUCTIONS,
    LOAD_REDUCTIONS,
    SIZING_REDUCTIONS,
)
from .plan import law_kind
from .run import sweep
from .times import MOVE_END_PARAMETER

#: Defaults of [arm] and [motion]: the paper's arm and law (the parameter table's defaults).
DEFAULT_ARM: dict[str, float] = {k: parameters.BY_NAME[k].default  # type: ignore[misc]
                                 for k in ("l1", "l2", "m1", "m2")}
DEFAULT_MOTION: dict[str, float | str] = {
    k: parameters.BY_NAME[k].default  # type: ignore[misc]
    for k in parameters.names("motion")}
#: Default number of time samples.
DEFAULT_COUNT = 1001

_TOP_KEYS = ("dynamics", "frame", "reduce", "wrt", "chunk_size", "threads", "arm", "platform",
             "motion", "drives", "t", "grid", "forward")
_SIMULATE_KEYS = ("method", "rtol", "atol", "step", "max_step", "max_steps")
_FORWARD_KEYS = ("torque", "kp", "kd", "feedforward", "plan_arm", "plan_platform") + _SIMULATE_KEYS
_TORQUES = ("feedforward", "tracking", "none")
#: Old top-level keys, accepted one release with a DeprecationWarning (old -> new).
_RENAMED_TOP = {"kind": "dynamics", "reductions": "reduce"}


@dataclass
class SweepConfig:
    """A parsed configuration: the arguments of :func:`rrplane.sweep`.

    Parameters
    ----------
    arm : Arm
        The arm's fixed parameters.
    platform : Platform
        The platform's fixed parameters.
    motion : Cycloidal or PointToPoint or SplineLaw
        The law's fixed parameters (a SplineLaw when ``[motion]`` has ``coef1`` and
        ``coef2``).
    t : numpy.ndarray or None
        The times (s), 1-D; None (a ``[t]`` without ``stop``): each design over its own move.
    grid : dict of str to numpy.ndarray
        The swept parameters' values, in order.
    dynamics : {"inverse", "forward"}, optional
        What the sweep computes.
    frame : {"inertial", "platform"}, optional
        The formulation of an inverse sweep.
    reduce : list of str or None, optional
        The variables to keep (None: all of the kind's).
    chunk_size : int or None, optional
        Designs per chunk (None: the default).
    threads : int or None, optional
        Threads per chunk (None: all cores).
    torque : object, optional
        The torque source of a forward sweep.
    simulate_options : dict of str to object, optional
        The integrator's options of a forward sweep.
    wrt : list of str or None, optional
        The parameters of the reductions' gradients (None: none).
    samples : int or None, optional
        With ``t`` None: the samples of each design's move (``[t] count``).
    window : bool, optional
        Whether ``t`` may end before a design's move ends (``[t] window``).
    """

    arm: Arm
    platform: Platform
    motion: Law
    t: np.ndarray | None
    grid: dict[str, np.ndarray]
    dynamics: str = "inverse"
    frame: str = "inertial"
    reduce: list[str] | None = None
    chunk_size: int | None = None
    threads: int | None = None
    torque: Any = None
    simulate_options: dict[str, Any] = field(default_factory=dict)
    wrt: list[str] | None = None
    samples: int | None = None
    window: bool = False

    @property
    def kind(self) -> str:
        """Deprecated spelling of :attr:`dynamics` (one release, with a DeprecationWarning)."""
        warnings.warn("SweepConfig.kind is deprecated: write SweepConfig.dynamics (the old "
                      "spelling goes in the next release)", DeprecationWarning, stacklevel=2)
        return self.dynamics

    def run(self, **kwargs: Any) -> Any:
        """Run :func:`rrplane.sweep` with these arguments.

        Parameters
        ----------
        **kwargs
            More keywords of :func:`rrplane.sweep`: ``store``, ``client``, ``progress``.

        Returns
        -------
        xarray.Dataset
            The sweep's result.
        """
        extra: dict[str, Any] = {}
        if self.dynamics == "forward":
            extra = {"torque": self.torque, "simulate_options": self.simulate_options}
        if self.wrt:
            extra["wrt"] = self.wrt
        if self.t is None:
            extra["samples"] = self.samples
        if self.window:
            extra["window"] = True
        return sweep(self.arm, self.platform, self.motion, self.t, self.grid, frame=self.frame,
                     dynamics=self.dynamics, reduce=self.reduce, chunk_size=self.chunk_size,
                     threads=self.threads, **extra, **kwargs)


# --------------------------------------------------------------------------------------------
# parsing


class _Reader:
    """Typed access to the TOML document, with errors that say where."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, message: str) -> ConfigError:
        return ConfigError(f"{self.source}: {where}: {message}")

    def renamed(self, table: Mapping[str, Any], renames: Mapping[str, str],
                where: str) -> dict[str, Any]:
        """``table`` with its old keys (``renames``: old -> new) under their new names, each
        with a DeprecationWarning that names the new one (kept one release)."""
        out = dict(table)
        for old, new in renames.items():
            if old in out:
                if new in out:
                    raise self.fail(where, f"give {new!r} only ({old!r} is its old name)")
                warnings.warn(f"{self.source}: {where}: key {old!r} is deprecated: write "
                              f"{new!r} (the old key goes in the next release)",
                              DeprecationWarning, stacklevel=4)
                out[new] = out.pop(old)
        return out

    def table(self, doc: Mapping[str, Any], key: str, where: str,
              allowed: Sequence[str] | None) -> dict[str, Any]:
        value = doc.get(key, {})
        if not isinstance(value, Mapping):
            raise self.fail(where, f"expected a table, got {value!r}")
        if allowed is not None:
            self.keys(value, allowed, where)
        return dict(value)

    def keys(self, table: Mapping[str, Any], allowed: Sequence[str], where: str) -> None:
        for k in table:
            if k not in allowed:
                known = ", ".join(allowed) if allowed else "none"
                raise self.fail(where, f"unknown key {k!r} (known: {known})")

    def number(self, value: Any, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(where, f"expected a number, got {value!r}")
        v = float(value)
        if not math.isfinite(v):
            raise self.fail(where, f"{v} is not finite")
        return v

    def numbers(self, value: Any, where: str) -> list[float]:
        """A non-empty list of finite numbers (a spline's coefficients)."""
        if not isinstance(value, list) or not value:
            raise self.fail(where, f"expected a non-empty list of numbers, got {value!r}")
        return [self.number(x, where) for x in value]

    def integer(self, value: Any, where: str, least: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(where, f"expected an integer, got {value!r}")
        if value < least:
            raise self.fail(where, f"{value} is less than {least}")
        if value > MAX_COUNT:
            raise self.fail(where, f"{value} is too large (at most 2**40 = {MAX_COUNT})")
        return int(value)

    def choice(self, value: Any, where: str, choices: Sequence[str]) -> str:
        if value not in choices:
            raise self.fail(where, f"{value!r}: expected one of {', '.join(choices)}")
        return str(value)

    def arm(self, table: Mapping[str, Any], where: str, defaults: bool,
            drives: Mapping[str, Any] | None = None) -> Arm:
        self.keys(table, parameters.names("arm"), where)
        v = {**(DEFAULT_ARM if defaults else {}),
             **{k: self.number(x, f"{where} {k}") for k, x in table.items()}}
        for k in DEFAULT_ARM:
            if k not in v:
                raise self.fail(where, f"missing {k}")
        extra = {k: v[k] for k in parameters.names("arm")[4:] if k in v}
        return Arm(v["l1"], v["l2"], v["m1"], v["m2"], **extra,
                   drives=self.drives(drives or {}, "[drives]"))

    def drives(self, table: Mapping[str, Any], where: str) -> Any:
        """The arm's drives of a ``[drives]`` table (None when empty); limits may be inf."""
        self.keys(table, parameters.names("drive"), where)
        values: dict[str, float] = {}
        for k, x in table.items():
            if isinstance(x, bool) or not isinstance(x, (int, float)) or math.isnan(x):
                raise self.fail(f"{where} {k}", f"expected a number, got {x!r}")
            values[k] = float(x)
        return build.make_drives(values)

    def platform(self, table: Mapping[str, Any], where: str) -> Platform:
        table = self.renamed(table, parameters.RENAMED, where)
        kind = self.choice(table.get("kind", "fixed"), f"{where} kind", parameters.PLATFORM_KINDS)
        values: dict[str, Any] = {}
        for k, x in table.items():
            if k == "kind":
                continue
            if k not in parameters.platform_keys(kind):
                applies = ", ".join(parameters.platform_keys(kind)) or "no other key"
                raise self.fail(where, f"{k!r} does not apply to kind = {kind!r} "
                                       f"(it takes {applies})")
            if k == "gravity":
                if not isinstance(x, list) or len(x) != 2:
                    raise self.fail(f"{where} gravity", f"expected [gx, gy], got {x!r}")
                values[k] = tuple(self.number(g, f"{where} gravity") for g in x)
            elif k == "field":
                values[k] = self.choice(x, f"{where} field", parameters.STATION_FIELDS)
            else:
                values[k] = self.number(x, f"{where} {k}")
        try:
            return build.make_platform(kind, values)
        except PlatformSpecError as exc:
            raise self.fail(where, str(exc)) from None

    def axis(self, name: str, value: Any) -> np.ndarray:
        where = f"[grid] {name}"
        if name not in GRID_NAMES:
            raise self.fail("[grid]", f"unknown parameter {name!r} (known: "
                                      f"{', '.join(GRID_NAMES)})")
        choices = parameters.BY_NAME[name].choices
        if choices:  # a dimension of names (profile): a list of them
            if not isinstance(value, list) or not value:
                raise self.fail(where, f"expected a non-empty list of names (of "
                                       f"{', '.join(choices)}), got {value!r}")
            return np.array([self.choice(x, where, choices) for x in value])
        if isinstance(value, list):
            if not value:
                raise self.fail(where, "empty list")
            return np.array([self.number(x, where) for x in value])
        if isinstance(value, Mapping):
            self.keys(value, ("start", "stop", "num", "spacing"), where)
            for k in ("start", "stop", "num"):
                if k not in value:
                    raise self.fail(where, f"missing {k} (a range is {{start, stop, num}}, "
                                           "optionally spacing = \"linear\" or \"log\")")
            start = self.number(value["start"], f"{where} start")
            stop = self.number(value["stop"], f"{where} stop")
            num = self.integer(value["num"], f"{where} num", 1)
            spacing = self.choice(value.get("spacing", "linear"), f"{where} spacing",
                                  ("linear", "log"))
            if spacing == "log":
                if not (start > 0 and stop > 0):
                    raise self.fail(where, "spacing = \"log\" needs start > 0 and stop > 0")
                return np.geomspace(start, stop, num)
            return np.linspace(start, stop, num)
        raise self.fail(where, f"expected a list of numbers or a table {{start, stop, num}}, "
                               f"got {value!r}")


def parse_config(doc: Mapping[str, Any], source: str = "config") -> SweepConfig:
    """A sweep's configuration from a parsed TOML document (see docs/sweep.md).

    Parameters
    ----------
    doc : mapping of str to object
        The document, as :func:`tomllib.load` returns it.
    source : str, optional
        Its name in messages (the file's path).

    Returns
    -------
    SweepConfig
        The configuration.

    Raises
    ------
    ConfigError
        For an unknown table or key, a value of the wrong type, or a missing required key.
    """
    r = _Reader(source)
    doc = r.renamed(doc, _RENAMED_TOP, "top level")
    r.keys(doc, _TOP_KEYS, "top level")
    dynamics = r.choice(doc.get("dynamics", "inverse"), "dynamics", ("inverse", "forward"))
    frame = r.choice(doc.get("frame", "inertial"), "frame", ("inertial", "platform"))
    arm = r.arm(r.table(doc, "arm", "[arm]", None), "[arm]", defaults=True,
                drives=r.table(doc, "drives", "[drives]", None))
    platform = r.platform(r.table(doc, "platform", "[platform]", None), "[platform]")
    mt = r.table(doc, "motion", "[motion]", parameters.names("motion") + parameters.SPLINE_ONLY)
    mv = {k: (r.numbers(x, f"[motion] {k}") if k in parameters.SPLINE_ONLY
              else r.choice(x, f"[motion] {k}", parameters.BY_NAME[k].choices)
              if parameters.BY_NAME[k].choices else r.number(x, f"[motion] {k}"))
          for k, x in mt.items()}
    try:  # coef1 and coef2: a spline move; duration, profile or accel_fraction: point-to-point
        motion = build.make_law(mv)
    except PlatformSpecError as exc:
        raise r.fail("[motion]", str(exc)) from None

    # Without a stop each design is sampled over its own move (count samples from 0 to its
    # end, rrplane.grid.times): a fixed stop would cut the longer moves of a duration sweep.
    tt = r.table(doc, "t", "[t]", ("start", "stop", "count", "window"))
    count = r.integer(tt.get("count", DEFAULT_COUNT), "[t] count", 2)
    window = tt.get("window", False)
    if not isinstance(window, bool):
        raise r.fail("[t] window", f"expected true or false, got {window!r}")
    t: np.ndarray | None = None
    if "stop" in tt:
        start = r.number(tt.get("start", 0.0), "[t] start")
        stop = r.number(tt["stop"], "[t] stop")
        if not stop > start:
            raise r.fail("[t]", f"stop = {stop} must be greater than start = {start}")
        t = np.linspace(start, stop, count)
    elif "start" in tt or window:
        raise r.fail("[t]", "start and window need a stop (without one, each design is "
                            "sampled over its own move, from 0 to its end)")

    grid_table = r.table(doc, "grid", "[grid]", None)
    grid_table = r.renamed(grid_table, parameters.RENAMED, "[grid]")
    grid = {name: r.axis(name, value) for name, value in grid_table.items()}
    if t is None and MOVE_END_PARAMETER[law_kind(motion)] not in grid:
        t = np.linspace(0.0, float(motion.period), count)  # every design's move: one t

    reduce = None
    if "reduce" in doc:
        names = (INVERSE_REDUCTIONS + LOAD_REDUCTIONS + DRIVE_REDUCTIONS + SIZING_REDUCTIONS
                 if dynamics == "inverse"
                 else FORWARD_REDUCTIONS)
        red = doc["reduce"]
        if not isinstance(red, list) or not red:
            raise r.fail("reduce", f"expected a non-empty list of names, got {red!r}")
        reduce = [r.choice(x, "reduce", names) for x in red]
    wrt = None
    if "wrt" in doc:
        wrt = doc["wrt"]
        if not isinstance(wrt, list) or not wrt:
            raise r.fail("wrt", f"expected a non-empty list of parameter names, got {wrt!r}")
        wrt = [r.choice(x, "wrt", DERIVATIVE_PARAMS) for x in wrt]
    chunk_size = (None if "chunk_size" not in doc
                  else r.integer(doc["chunk_size"], "chunk_size", 1))
    threads = None if "threads" not in doc else r.integer(doc["threads"], "threads", 1)

    torque: Any = None
    options: dict[str, Any] = {}
    if "forward" in doc and dynamics != "forward":
        raise r.fail("[forward]", "only for dynamics = \"forward\"")
    if dynamics == "forward":
        ft = r.table(doc, "forward", "[forward]", _FORWARD_KEYS)
        which = r.choice(ft.get("torque", "feedforward"), "[forward] torque", _TORQUES)
        plan_arm = (r.arm(r.table(ft, "plan_arm", "[forward.plan_arm]", None),
                          "[forward.plan_arm]", defaults=False) if "plan_arm" in ft else None)
        plan_platform = (r.platform(r.table(ft, "plan_platform", "[forward.plan_platform]",
                                            None), "[forward.plan_platform]")
                         if "plan_platform" in ft else None)
        if which != "tracking":
            for k in ("kp", "kd", "feedforward"):
                if k in ft:
                    raise r.fail("[forward]", f"{k!r} applies to torque = \"tracking\" only")
        if which == "none" and (plan_arm is not None or plan_platform is not None):
            raise r.fail("[forward]", "plan_arm and plan_platform need a planned torque")
        if which == "feedforward":
            torque = Feedforward(motion, arm=plan_arm, platform=plan_platform)
        elif which == "tracking":
            for k in ("kp", "kd"):
                if k not in ft:
                    raise r.fail("[forward]", f"torque = \"tracking\" needs {k}")
            fb = ft.get("feedforward", True)
            if not isinstance(fb, bool):
                raise r.fail("[forward] feedforward", f"expected true or false, got {fb!r}")
            torque = Tracking(motion, r.number(ft["kp"], "[forward] kp"),
                              r.number(ft["kd"], "[forward] kd"), fb, arm=plan_arm,
                              platform=plan_platform)
        for k in _SIMULATE_KEYS:
            if k in ft:
                if k == "method":
                    options[k] = r.choice(ft[k], "[forward] method", METHODS)
                elif k == "max_steps":
                    options[k] = r.integer(ft[k], "[forward] max_steps", 1)
                else:
                    options[k] = r.number(ft[k], f"[forward] {k}")
    return SweepConfig(arm=arm, platform=platform, motion=motion, t=t, grid=grid, dynamics=dynamics,
                       frame=frame, reduce=reduce, chunk_size=chunk_size, threads=threads,
                       torque=torque, simulate_options=options, wrt=wrt,
                       samples=count if t is None else None, window=window)


def load_config(path: str | Path) -> SweepConfig:
    """Read and parse a sweep configuration file.

    Parameters
    ----------
    path : str or pathlib.Path
        The TOML file.

    Returns
    -------
    SweepConfig
        The configuration.

    Raises
    ------
    ConfigError
        For a file that is not valid TOML or not a valid configuration.
    OSError
        For a file that cannot be read.
    """
    import tomllib

    path = Path(path)
    with path.open("rb") as f:
        try:
            doc = tomllib.load(f)
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    return parse_config(doc, str(path))
