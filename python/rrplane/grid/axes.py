"""The grid's axes: each swept parameter's values as a 1-D array, and their validation
against the base design (every value a valid design of the kind swept)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import parameters
from .._params import renamed
from ..errors import ParameterError
from ..model import (
    Arm,
    Platform,
    build,
    profile_codes,
)
from .names import (
    _LIMITS,
    ARM_NAMES,
    COEFFICIENT_NAMES,
    DRIVE_NAMES,
    GRID_NAMES,
    MOTION_NAMES,
    PLATFORM_NAMES,
)


def _grid_axes(grid: Mapping[str, ArrayLike]) -> dict[str, NDArray[np.float64]]:
    if not isinstance(grid, Mapping):
        raise ParameterError(f"grid = {grid!r}: expected a mapping of names to 1-D value arrays")
    axes: dict[str, NDArray[np.float64]] = {}
    for name, values in grid.items():
        if name in parameters.RENAMED:  # an old spelling, kept one release
            renamed(f"grid[{name!r}]", f"grid[{parameters.RENAMED[name]!r}]", stacklevel=5)
            name = parameters.RENAMED[name]
        if name in COEFFICIENT_NAMES:
            raise ParameterError(
                f"grid[{name!r}]: a SplineLaw's coefficients are fixed by the base law (every "
                "design shares its profiles); sweep A1 A2 duration phi10 phi20, or run one sweep "
                "per coefficient set", name=name, value=values)
        if name not in GRID_NAMES:
            raise ParameterError(
                f"grid: unknown parameter {name!r}; known: {', '.join(GRID_NAMES)}"
            )
        if name == "profile":
            # A dimension of names: held as the core's codes (indices in PROFILES), shown as
            # names in the Dataset (and kept with the store's coordinate).
            names = np.array(values, dtype=object).reshape(-1) if not isinstance(values, str) \
                else np.array([values], dtype=object)
            if names.size == 0:
                raise ParameterError(f"grid[{name!r}]: empty")
            arr = np.asarray(profile_codes(names, f"grid[{name!r}]"), dtype=np.float64)
            arr = arr.reshape(-1)
            arr.setflags(write=False)
            axes[name] = arr
            continue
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
        # A drive's limits may be inf (no limit); everything else is finite.
        ok = (np.isfinite(arr) | (arr == np.inf)) if name in _LIMITS else np.isfinite(arr)
        bad = np.flatnonzero(~ok)
        if bad.size:
            raise ParameterError(
                f"grid[{name!r}] = {arr[bad[0]]} (at index {bad[0]}): values must be finite"
                + (" or inf" if name in _LIMITS else "")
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


def _validate_axes(axes: dict[str, NDArray[np.float64]], base: dict[str, float | None],
                   station: Mapping[str, Any],
                   coefficients: tuple[NDArray[np.float64], ...] = ()) -> None:
    """Check each swept parameter's values by the model's rules, the others at their base value
    (swept ones at their first value); ``station`` is the base station's recipe,
    ``coefficients`` a spline law's."""
    first: dict[str, Any] = {**base, **{k: float(v[0]) for k, v in axes.items()}}
    if "altitude" in axes:
        orbit = Platform.station(altitude=first["altitude"], **station)
        first.update(omega=orbit.omega, radius=orbit.radius, gravity_x=orbit.gravity[0],
                     gravity_y=orbit.gravity[1])
    for name, values in axes.items():
        p = {**first, name: values}
        if name in ARM_NAMES:
            extra = {k: p[k] for k in ARM_NAMES[4:] if p.get(k) is not None}
            Arm(p["l1"], p["l2"], p["m1"], p["m2"], **extra)
        elif name == "altitude":
            Platform.station(altitude=values, **station)
        elif name in PLATFORM_NAMES:
            build.make_platform("general",
                                {k: p.get(k) for k in parameters.platform_names("general")})
        elif name in DRIVE_NAMES:
            build.make_drives({k: p.get(k) for k in DRIVE_NAMES} | {name: values})
        else:
            build.make_law({**{k: p.get(k) for k in MOTION_NAMES},
                            **dict(zip(COEFFICIENT_NAMES, coefficients))})
