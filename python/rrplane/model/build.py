"""The one builder of each model object from values by the parameter table's names.

The Python API's keyword spellings, the TOML configuration and the command line all reach the
model objects through here: :func:`make_platform` maps a kind and its values onto the
:class:`~rrplane.Platform` constructors, :func:`make_law` values onto a law, :func:`make_drives`
onto a pair of :class:`~rrplane.Drive`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..errors import PlatformSpecError
from ..parameters import (
    BY_NAME,
    DRIVE_ROWS,
    PLATFORM_KINDS,
    POINT_TO_POINT_ONLY,
    PROFILES,
    ROTATING_OMEGA,
    SPLINE_ONLY,
    STATION_FIELDS,
    names,
    platform_keys,
    platform_names,
)
from .drive import Drive
from .laws import Cycloidal, PointToPoint
from .platform import Platform
from .spline import SplineLaw


def make_platform(kind: str, values: Mapping[str, Any], *, label: str = "general") -> Platform:
    """The platform of ``kind`` from values by table name (None or absent: the default).

    ``values`` may hold the field as ``gravity = (gx, gy)`` or as ``gravity_x``/``gravity_y``,
    and ``field`` (``"uniform"`` or ``"central"``) for a station. A key that does not apply to
    the kind raises :class:`PlatformSpecError` (the CLI and the TOML reader report it in their
    own words). Values are checked by the constructors (ParameterError).

    Parameters
    ----------
    kind : str
        One of :data:`PLATFORM_KINDS`.
    values : mapping of str to object
        The parameters by table name (None or absent: the default).
    label : str, optional
        The kind a ``general`` platform reports (a sweep rebuilds each design's platform
        from its columns through the general constructor, keeping the kind it was made as).

    Returns
    -------
    Platform
        The platform.

    Raises
    ------
    PlatformSpecError
        For an unknown kind, a key that does not apply to the kind, or a missing one.
    ParameterError
        For a value outside its domain.
    """
    if kind not in PLATFORM_KINDS:
        raise PlatformSpecError(f"platform kind {kind!r}: expected one of "
                                f"{', '.join(PLATFORM_KINDS)}")
    given = {k: v for k, v in values.items() if v is not None}
    if "gravity" in given:
        gx, gy = given.pop("gravity")
        given.update(gravity_x=gx, gravity_y=gy)
    allowed = set(platform_names(kind)) | ({"field"} if kind == "station" else set())
    for k in given:
        if k not in allowed:
            key = BY_NAME[k].key if k in BY_NAME else k
            raise PlatformSpecError(f"{key!r} does not apply to platform kind {kind!r} (it takes "
                                    f"{', '.join(platform_keys(kind)) or 'no other key'})")

    def get(name: str) -> Any:
        return given.get(name, BY_NAME[name].default)

    gravity = (get("gravity_x"), get("gravity_y"))
    if kind == "fixed":
        return Platform.fixed()
    if kind == "rotating":
        return Platform.rotating(given.get("omega", ROTATING_OMEGA))
    if kind == "spin-up":
        if "omega" not in given or "spin_duration" not in given:
            raise PlatformSpecError("platform kind 'spin-up' needs omega (the final rate) and "
                                    "spin_duration")
        return Platform.spin_up(given["omega"], given["spin_duration"], radius=get("radius"),
                                gravity=gravity, inertia=get("inertia"))
    if kind == "station":
        if "altitude" in given and "radius" in given:
            raise PlatformSpecError("give altitude or radius for a station, not both")
        field = given.get("field", "uniform")
        if field not in STATION_FIELDS:
            raise PlatformSpecError(f"field = {field!r}: expected one of "
                                    f"{', '.join(STATION_FIELDS)}")
        orbit = ({"radius": given["radius"]} if "radius" in given
                 else {"altitude": get("altitude")})
        return Platform.station(**orbit, mu=get("mu"), earth_radius=get("earth_radius"),
                                field=field)
    if kind == "free":
        if "inertia" not in given:
            raise PlatformSpecError("platform kind 'free' needs inertia (kg m^2, positive)")
        return Platform.free(given["inertia"], get("omega"), get("radius"), gravity)
    return Platform(get("omega"), get("radius"), gravity, omega_dot=get("omega_dot"),
                    spin_duration=get("spin_duration"), central_mu=get("central_mu"),
                    inertia=get("inertia"), kind=label)


def _profile_names(value: Any) -> Any:
    """Profile names from names or the core's codes (indices in :data:`PROFILES`)."""
    codes = np.asarray(value)
    if codes.dtype.kind in "UO":
        return value
    names = np.array(PROFILES, dtype=object)[codes.astype(int)]
    return names if np.ndim(names) else str(names)


def make_law(values: Mapping[str, Any]) -> Cycloidal | PointToPoint | SplineLaw:
    """The motion law of values by table name (None or absent: the default).

    ``coef1`` and ``coef2`` (both) make it a :class:`SplineLaw` (with ``A1 A2 duration phi10
    phi20``; ``omega0``, ``profile``, ``accel_fraction`` are then refused); else any of
    ``duration``, ``profile``, ``accel_fraction`` makes it a :class:`PointToPoint`
    (``omega0`` is then refused), else it is the paper's :class:`Cycloidal`.

    Parameters
    ----------
    values : mapping of str to object
        The motion's values by table name (``A1``, ``A2``, ``omega0``, ``duration``,
        ``profile``, ``accel_fraction``, ``phi10``, ``phi20``), and a spline's coefficient
        arrays ``coef1``, ``coef2``. ``profile`` is a name, an array of names, or the core's
        codes of them (a law's own columns, as a sweep's chunk holds them).

    Returns
    -------
    Cycloidal or PointToPoint or SplineLaw
        The law.

    Raises
    ------
    PlatformSpecError
        A wrong combination (the CLI and the TOML reader report it in their own words).
    ParameterError
        A bad value (checked by the constructors).
    """
    given = {k: v for k, v in values.items() if v is not None}

    def get(name: str) -> Any:
        return given.get(name, BY_NAME[name].default)

    pose = {"phi10": get("phi10"), "phi20": get("phi20")}
    if any(k in given for k in SPLINE_ONLY):
        missing = [k for k in SPLINE_ONLY if k not in given]
        if missing:
            raise PlatformSpecError(f"{missing[0]} missing: a spline law takes both coef1 and "
                                    "coef2 (the joints' B-spline coefficients)")
        other = [k for k in ("omega0", "profile", "accel_fraction") if k in given]
        if other:
            raise PlatformSpecError(f"{other[0]} is not a spline law's parameter; a spline "
                                    "move (coef1, coef2) takes A1, A2, duration, phi10, phi20")
        return SplineLaw(get("A1"), get("A2"), get("duration"), given["coef1"], given["coef2"],
                         **pose)
    if any(k in given for k in POINT_TO_POINT_ONLY):
        if "omega0" in given:
            raise PlatformSpecError("omega0 is the cycloidal law's; a point-to-point move "
                                    "(duration, profile, accel_fraction) takes duration instead")
        return PointToPoint(get("A1"), get("A2"), get("duration"),
                            profile=_profile_names(get("profile")),
                            accel_fraction=get("accel_fraction"), **pose)
    return Cycloidal(get("A1"), get("A2"), get("omega0"), **pose)


def make_drives(values: Mapping[str, Any]) -> tuple[Drive, Drive] | None:
    """The arm's two drives of values by table name (``gear1``, ..., ``torque_rms_max2``).

    Absent or None values take the table's defaults; no value at all gives None (no drive
    trains: ideal direct drives without rotors).

    Parameters
    ----------
    values : mapping of str to object
        Drive parameters by table name (other names are ignored).

    Returns
    -------
    tuple of Drive or None
        ``(d1, d2)`` for ``Arm(..., drives=...)``, or None.

    Raises
    ------
    ParameterError
        For a value outside its domain (named without the joint's number, as by
        :class:`rrplane.Drive`).
    """
    rows = names("drive")
    given = {k: v for k, v in values.items() if k in rows and v is not None}
    if not given:
        return None
    kw: list[dict[str, Any]] = [{f: given.get(f"{f}{i}", BY_NAME[f"{f}{i}"].default)
                                 for f, _, _, _ in DRIVE_ROWS} for i in (1, 2)]
    d1, d2 = Drive(**kw[0]), Drive(**kw[1])
    return d1, d2
