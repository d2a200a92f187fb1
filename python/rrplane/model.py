"""Model objects: the arm, the platform and the motion law.

Each numeric parameter is a float or an array; all parameters of a call broadcast together
(numpy's rules) to a batch shape S. Parameters are validated at construction by the core's own
rules, so a bad value fails where it is written.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from ._params import (
    Param,
    as_choice,
    as_param,
    as_real,
    as_times,
    broadcast_shape,
    columns,
    size,
)
from ._small import columns_of_one, without_cache
from .errors import ParameterError, UnitsWarning

#: Earth's gravitational parameter, eq. (22) of the paper (m^3/s^2).
MU_EARTH = 3.986004418e14
#: Mean Earth radius (m).
EARTH_RADIUS = 6371e3
#: Below this altitude (m) no orbit lasts (the Karman line, 100 km): a station altitude in
#: (0, ORBIT_FLOOR) is taken for kilometres given as metres and warned about (UnitsWarning).
ORBIT_FLOOR = 100e3
#: A body smaller than this radius (m), or with a gravitational parameter below MU_FLOOR
#: (m^3/s^2), is taken for kilometres given as metres and warned about (UnitsWarning).
RADIUS_FLOOR = 100e3
MU_FLOOR = 1e9
#: Amplitudes of the motion law beyond two turns (rad) are taken for degrees (UnitsWarning).
AMPLITUDE_CEILING = 4 * math.pi
#: The kinds of Platform (labels of the constructors).
PLATFORM_KINDS: tuple[str, ...] = ("general", "fixed", "rotating", "spin-up", "station", "free")
#: Field models of a station: the paper's uniform field, or the central field with its gradient.
STATION_FIELDS: tuple[str, ...] = ("uniform", "central")


@dataclass(frozen=True, eq=False)
class Arm:
    """Two bars OA (1) and AB (2): lengths (m), masses (kg), centres and inertias.

    ``c1``, ``c2`` are the distances of the centres of mass from the hinges O and A (default:
    homogeneous bar, ``l/2``); ``J1``, ``J2`` the inertias about the centres of mass (default
    ``m l^2 / 12``); ``payload`` is a point mass at B (kg, default 0), a load in the gripper.
    Every parameter is a number or an array; they broadcast to the arm's batch shape.

    Parameters
    ----------
    l1, l2 : float or array_like
        Lengths of OA and AB (m), positive.
    m1, m2 : float or array_like
        Masses of OA and AB (kg), positive.
    c1, c2 : float or array_like or None, optional
        Distances of the centres of mass from O and from A (m), in ``(0, l]`` (default
        ``l/2``).
    J1, J2 : float or array_like or None, optional
        Inertias about the centres of mass (kg m^2), non-negative (default ``m l^2 / 12``).
    payload : float or array_like or None, optional
        Point mass at B (kg), non-negative (default 0).

    Raises
    ------
    ParameterError
        If a value is outside its domain or not a number (docs/theory.md §3.1).
    """

    l1: Param
    l2: Param
    m1: Param
    m2: Param
    c1: Param | None = None
    c2: Param | None = None
    J1: Param | None = None
    J2: Param | None = None
    payload: Param | None = None

    def __init__(
        self,
        l1: ArrayLike,
        l2: ArrayLike,
        m1: ArrayLike,
        m2: ArrayLike,
        *,
        c1: ArrayLike | None = None,
        c2: ArrayLike | None = None,
        J1: ArrayLike | None = None,  # noqa: N803 (the paper's symbol)
        J2: ArrayLike | None = None,  # noqa: N803
        payload: ArrayLike | None = None,
    ) -> None:
        given = dict(l1=l1, l2=l2, m1=m1, m2=m2, c1=c1, c2=c2, J1=J1, J2=J2, payload=payload)
        for name, value in given.items():
            optional = name not in ("l1", "l2", "m1", "m2")  # None: the homogeneous default
            object.__setattr__(self, name, None if value is None and optional
                               else as_param(name, cast(ArrayLike, value)))
        shape = self.shape
        _core.validate(size(shape), arm=self.columns(shape))

    def params(self) -> dict[str, Param | None]:
        """The parameters by name.

        Returns
        -------
        dict of str to float or numpy.ndarray or None
            ``l1 l2 m1 m2 c1 c2 J1 J2 payload``; None is the homogeneous default.
        """
        names = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")
        return {k: getattr(self, k) for k in names}

    def columns(self, shape: tuple[int, ...]) -> _core.ArmColumns:
        """The core's columns of the arm broadcast to a batch shape.

        Parameters
        ----------
        shape : tuple of int
            The batch shape S of the call.

        Returns
        -------
        rrplane._core.ArmColumns
            Flat columns of length ``prod(S)`` (or 1 for a parameter shared by all).
        """
        if shape == ():  # one design: made once (the object is frozen)
            return columns_of_one(self, lambda: _core.ArmColumns(**columns(self.params(), ())))
        return _core.ArmColumns(**columns(self.params(), shape))

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape of the arm's parameters."""
        return broadcast_shape(self.params())

    def __getstate__(self) -> dict[str, Any]:
        # Pickled and copied without the fast path's cached columns (rrplane._small).
        return without_cache(self.__dict__)

    def __repr__(self) -> str:
        return _repr(self, self.params())


@dataclass(frozen=True, eq=False)
class Platform:
    """The platform the arm stands on.

    It rotates at ``omega + omega_dot t`` (rad/s) about an axis normal to the plane; the hinge O
    is at distance ``radius`` (m) from the axis, on the platform's x axis pointing away from it;
    ``gravity = (gx, gy)`` is a uniform field fixed in the platform frame (m/s^2), e.g.
    ``(0, -9.81)`` for an arm working in a vertical plane on the ground.

    ``spin_duration = D > 0`` makes the rate spin up from rest to ``omega`` over ``D`` seconds
    along the cycloidal law, ``omega (tau - sin(2 pi tau)/(2 pi))`` with ``tau = t/D`` (see
    :meth:`spin_up`), then hold it. ``gradient_mu > 0`` replaces the uniform field by the exact
    central field of a body with that gravitational parameter, at distance ``radius`` from O
    (``gravity`` is then its uniform part; see :meth:`station` with ``field="central"``).
    ``inertia`` (kg m^2, >= 0, default 0) is the platform's own moment of inertia about its
    axis: the drive's torque ``M0`` of the loads on the platform includes ``inertia W'``
    (``inverse_dynamics(..., loads=True)``, docs/theory.md §12). A platform of kind ``"free"``
    (:meth:`free`) has no rate law: its rate is a state, started at ``omega`` and set by the
    arm's reaction (docs/theory.md §13).

    Parameters
    ----------
    omega : float or array_like, optional
        Rate at t = 0 (rad/s; spin-up: the final rate; free: the initial rate).
    radius : float or array_like, optional
        Distance of O from the rotation axis (m), non-negative.
    gravity : tuple of two float or array_like, optional
        Uniform field ``(gx, gy)`` in platform axes (m/s^2).
    omega_dot : float or array_like, optional
        Constant angular acceleration (rad/s^2).
    spin_duration : float or array_like, optional
        Duration D of a spin-up (s); 0 for none.
    gradient_mu : float or array_like, optional
        Gravitational parameter of a central field (m^3/s^2); 0 for a uniform field.
    inertia : float or array_like, optional
        The platform's own moment of inertia about its axis (kg m^2), non-negative.
    kind : str, optional
        The label of the constructor (one of ``PLATFORM_KINDS``).

    Raises
    ------
    ParameterError
        If a value is outside its domain (docs/theory.md §4).
    """

    omega: Param = 0.0
    radius: Param = 0.0
    gravity: tuple[Param, Param] = (0.0, 0.0)
    omega_dot: Param = 0.0
    spin_duration: Param = 0.0
    gradient_mu: Param = 0.0
    inertia: Param = 0.0
    kind: str = field(default="general", compare=False)
    #: How the platform was built: the preset's own arguments (read-only).
    #:
    #: A station's altitude or radius, mu, earth_radius and field; a spin-up's omega_final,
    #: duration, radius and gravity; a rotating platform's omega; empty for a general platform.
    recipe: Mapping[str, Any] = field(default_factory=dict, compare=False)

    def __init__(
        self,
        omega: ArrayLike = 0.0,
        radius: ArrayLike = 0.0,
        gravity: tuple[ArrayLike, ArrayLike] = (0.0, 0.0),
        *,
        omega_dot: ArrayLike = 0.0,
        spin_duration: ArrayLike = 0.0,
        gradient_mu: ArrayLike = 0.0,
        inertia: ArrayLike = 0.0,
        kind: str = "general",
    ) -> None:
        try:
            gx, gy = gravity
        except (TypeError, ValueError):
            raise ParameterError(f"gravity = {gravity!r}: expected a pair (gx, gy)") from None
        object.__setattr__(self, "omega", as_param("omega", omega))
        object.__setattr__(self, "radius", as_param("radius", radius))
        object.__setattr__(self, "gravity", (as_param("gravity_x", gx), as_param("gravity_y", gy)))
        object.__setattr__(self, "omega_dot", as_param("omega_dot", omega_dot))
        object.__setattr__(self, "spin_duration", as_param("spin_duration", spin_duration))
        object.__setattr__(self, "gradient_mu", as_param("gradient_mu", gradient_mu))
        object.__setattr__(self, "inertia", as_param("inertia", inertia))
        object.__setattr__(self, "kind", as_choice("kind", kind, PLATFORM_KINDS))
        object.__setattr__(self, "recipe", MappingProxyType({}))
        shape = self.shape
        _core.validate(size(shape), platform=self.columns(shape))
        if self.kind == "free":
            _check_free(self)

    def _built(self, **recipe: Any) -> Platform:
        """This platform, remembering the preset's arguments (see :attr:`recipe`)."""
        object.__setattr__(self, "recipe", MappingProxyType(recipe))
        return self

    @classmethod
    def fixed(cls) -> Platform:
        """A platform at rest with no field (the arm moves in a horizontal plane), section 2.1.

        Returns
        -------
        Platform
            Of kind ``"fixed"``.
        """
        return cls(kind="fixed")

    @classmethod
    def rotating(cls, omega: ArrayLike) -> Platform:
        """A platform turning at a constant rate about O, no field (section 2.2).

        Parameters
        ----------
        omega : float or array_like
            The rate (rad/s).

        Returns
        -------
        Platform
            Of kind ``"rotating"``.
        """
        p = cls(omega=omega, kind="rotating")
        return p._built(omega=p.omega)

    @classmethod
    def spin_up(
        cls,
        omega_final: ArrayLike,
        duration: ArrayLike,
        *,
        radius: ArrayLike = 0.0,
        gravity: tuple[ArrayLike, ArrayLike] = (0.0, 0.0),
        inertia: ArrayLike = 0.0,
    ) -> Platform:
        """A platform that spins up from rest at t = 0, then turns at a constant rate.

        The rate follows the cycloidal law (zero angular acceleration at both ends,
        docs/theory.md §4.2).

        Parameters
        ----------
        omega_final : float or array_like
            The final rate (rad/s).
        duration : float or array_like
            The spin-up's duration (s), positive.
        radius : float or array_like, optional
            Distance of O from the rotation axis (m).
        gravity : tuple of two float or array_like, optional
            Uniform field ``(gx, gy)`` in platform axes (m/s^2).
        inertia : float or array_like, optional
            The platform's own moment of inertia about its axis (kg m^2), which the drive's
            torque ``M0`` of the loads includes.

        Returns
        -------
        Platform
            Of kind ``"spin-up"``.

        Raises
        ------
        ParameterError
            If ``duration`` is not positive and finite.
        """
        omega_final = as_param("omega_final", omega_final)
        d = np.asarray(as_param("duration", duration))
        _check_all("duration", d, np.isfinite(d) & (d > 0), "must be positive and finite")
        p = cls(omega=omega_final, radius=radius, gravity=gravity, spin_duration=duration,
                inertia=inertia, kind="spin-up")
        return p._built(omega_final=p.omega, duration=p.spin_duration, radius=p.radius,
                        gravity=p.gravity, inertia=p.inertia)

    @classmethod
    def station(
        cls,
        altitude: ArrayLike | None = None,
        *,
        radius: ArrayLike | None = None,
        mu: float = MU_EARTH,
        earth_radius: float = EARTH_RADIUS,
        field: str = "uniform",
        gravity: str | None = None,
    ) -> Platform:
        """A space station on a circular orbit (section 2.3).

        Give the ``altitude`` above the Earth's surface (m) or the orbit ``radius`` (m). The
        platform turns at the orbital rate ``sqrt(mu / R^3)``, with O at distance R from the
        Earth's centre, and carries the paper's uniform field ``g_h = mu / R^2`` toward the
        Earth, ``gravity = (-g_h, 0)`` (gravity gradient neglected). ``field="central"`` keeps
        the gradient: the exact central field ``-mu r/|r|^3`` on every element of each bar
        (docs/theory.md §4.6). ``field="central"`` is the old spelling of ``field="central"``:
        still accepted, with a DeprecationWarning.

        The platform remembers these arguments in :attr:`recipe` (``altitude`` or ``radius``,
        ``mu``, ``earth_radius``, ``field``), so a sweep over altitudes rebuilds each station
        from them.

        Warns (:class:`rrplane.UnitsWarning`) when a value looks like kilometres: an altitude
        between 0 and 100 km (``ORBIT_FLOOR``: no orbit lasts below the Karman line, so
        ``altitude=400`` is taken for 400 km), an ``earth_radius`` below 100 km or a ``mu``
        below 1e9 m^3/s^2 (Earth's is 3.986e14; in km^3/s^2 it reads 3.986e5).

        Parameters
        ----------
        altitude : float or array_like or None, optional
            Altitude above the Earth's surface (m).
        radius : float or array_like or None, optional
            Orbit radius (m), instead of ``altitude``.
        mu : float, optional
            Gravitational parameter (m^3/s^2).
        earth_radius : float, optional
            The Earth's radius (m).
        field : {"uniform", "central"}, optional
            The paper's uniform field, or the exact central field.
        gravity : str or None, optional
            Deprecated spelling of ``field``.

        Returns
        -------
        Platform
            Of kind ``"station"``.

        Raises
        ------
        ParameterError
            If both or neither of ``altitude`` and ``radius`` are given, or a value is out of
            its domain (below the Earth's surface, not positive).
        """
        if gravity is not None:
            warnings.warn("Platform.station(gravity=...) is deprecated: write field=... (gravity "
                          "is the field vector everywhere else)", DeprecationWarning, stacklevel=2)
            field = as_choice("gravity", gravity, STATION_FIELDS)
        field = as_choice("field", field, STATION_FIELDS)
        mu = _positive_scalar("mu", mu)
        earth_radius = _positive_scalar("earth_radius", earth_radius)
        if mu < MU_FLOOR:
            _units_warning(f"mu = {mu:g} m^3/s^2: mu is in m^3/s^2: did you mean {mu * 1e9:g} "
                           "m^3/s^2 (km^3/s^2 given)?")
        if earth_radius < RADIUS_FLOOR:
            _units_warning(f"earth_radius = {earth_radius:g} m: earth_radius is in metres: did "
                           f"you mean {earth_radius * 1000:g} m?")
        if (altitude is None) == (radius is None):
            raise ParameterError("station: give exactly one of altitude or radius")
        if altitude is not None:
            h = np.asarray(as_param("altitude", altitude))
            _check_all("altitude", h, np.isfinite(h) & (h >= 0), "below the Earth's surface")
            low = np.flatnonzero((h > 0) & (h < ORBIT_FLOOR))
            if low.size:
                a = float(h.reshape(-1)[low[0]])
                _units_warning(f"altitude = {a:g} m: altitude is in metres: did you mean "
                               f"{a * 1000:g} m? (no orbit lasts below {ORBIT_FLOOR / 1e3:g} km)")
            r = earth_radius + h
        else:
            r = np.asarray(as_param("radius", cast(ArrayLike, radius)))
            _check_all("radius", r, np.isfinite(r) & (r >= earth_radius),
                       "below the Earth's surface (radius < earth_radius)")
        omega = np.sqrt(mu / r**3)
        g_h = mu / r**2
        p = cls(omega=omega, radius=r, gravity=(-g_h, 0.0), kind="station",
                gradient_mu=mu if field == "central" else 0.0)
        orbit = ({"altitude": as_param("altitude", altitude)} if altitude is not None
                 else {"radius": p.radius})
        return p._built(**orbit, mu=mu, earth_radius=earth_radius, field=field)

    @classmethod
    def free(
        cls,
        inertia: ArrayLike,
        omega: ArrayLike = 0.0,
        radius: ArrayLike = 0.0,
        gravity: tuple[ArrayLike, ArrayLike] = (0.0, 0.0),
    ) -> Platform:
        """A free platform (docs/theory.md §13): a body of moment of inertia ``inertia``
        (kg m^2, positive) about its axis, whose rate is not prescribed but a state, started at
        ``omega`` (rad/s) and driven only by the arm's reaction, the field and an optional
        platform torque (``simulate(..., platform_torque=...)``). O is at ``radius`` (m) from
        the axis. ``gravity = (gx, gy)`` (m/s^2) is a uniform field **fixed in inertial
        space**, given in the platform's axes at the start (theta = 0): as the platform turns,
        the field turns in its axes and exerts a torque about the axis (a wheel in a vertical
        plane). The platform's own centre of mass is on the axis.

        ``simulate`` then returns the platform's angle ``theta`` (0 at ``t[0]``) and rate
        ``omega``; ``inverse_dynamics`` gives the motor torques of a prescribed arm motion with
        the platform turning freely.

        Raises
        ------
        ParameterError
            ``inertia`` not positive and finite: with no inertia the platform's rate is
            undetermined when the hinge is on the axis (the 3x3 mass matrix is singular).
        """
        p = cls(omega=omega, radius=radius, gravity=gravity, inertia=inertia, kind="free")
        return p._built(inertia=p.inertia, omega=p.omega, radius=p.radius, gravity=p.gravity)

    def columns(self, shape: tuple[int, ...]) -> _core.PlatformColumns:
        """The core's columns of the platform broadcast to a batch shape.

        Parameters
        ----------
        shape : tuple of int
            The batch shape S of the call.

        Returns
        -------
        rrplane._core.PlatformColumns
            Flat columns of length ``prod(S)`` (or 1 for a parameter shared by all).
        """
        if shape == ():  # one design: made once (the object is frozen)
            return columns_of_one(self, lambda: _core.PlatformColumns(**columns(self.params(), ())))
        return _core.PlatformColumns(**columns(self.params(), shape))

    def params(self) -> dict[str, Param]:
        """The parameters by the core's names.

        Returns
        -------
        dict of str to float or numpy.ndarray
            ``omega omega_dot radius gravity_x gravity_y spin_duration gradient_mu``.
        """
        return {
            "omega": self.omega,
            "omega_dot": self.omega_dot,
            "radius": self.radius,
            "gravity_x": self.gravity[0],
            "gravity_y": self.gravity[1],
            "spin_duration": self.spin_duration,
            "gradient_mu": self.gradient_mu,
            "inertia": self.inertia,
        }

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape of the platform's parameters."""
        return broadcast_shape(self.params())

    def __getstate__(self) -> dict[str, Any]:
        # Pickled and copied without the fast path's cached columns (rrplane._small), and
        # with the recipe as a plain dict (a mappingproxy does not pickle).
        state = without_cache(self.__dict__)
        if isinstance(state.get("recipe"), MappingProxyType):
            state["recipe"] = dict(state["recipe"])
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        if isinstance(state.get("recipe"), dict):
            state = {**state, "recipe": MappingProxyType(state["recipe"])}
        self.__dict__.update(state)

    def __repr__(self) -> str:
        return _repr(self, {"kind": self.kind, **self.params()})


class AngleSeries:
    """Shared views of objects holding ``phi1``, ``phi2``, ``dphi1``, ``dphi2`` arrays."""

    phi1: NDArray[np.float64]
    phi2: NDArray[np.float64]
    dphi1: NDArray[np.float64]
    dphi2: NDArray[np.float64]

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of each array (the times last)."""
        return self.phi1.shape

    @property
    def angles(self) -> NDArray[np.float64]:
        """``(phi1, phi2)`` stacked on a leading axis of 2."""
        return np.stack([self.phi1, self.phi2])

    @property
    def rates(self) -> NDArray[np.float64]:
        """``(dphi1, dphi2)`` stacked on a leading axis of 2."""
        return np.stack([self.dphi1, self.dphi2])


@dataclass(frozen=True, eq=False)
class JointStates(AngleSeries):
    """Explicit joint states: absolute angles (rad), rates (rad/s), accelerations (rad/s^2).

    Each array has the times as its last axis: shape ``t.shape`` (shared by every design) or
    ``S + t.shape``.

    Parameters
    ----------
    phi1, phi2 : array_like
        Absolute angles of OA and AB (rad).
    dphi1, dphi2 : array_like
        Their rates (rad/s).
    ddphi1, ddphi2 : array_like
        Their accelerations (rad/s^2).

    Raises
    ------
    ParameterError
        If a value is not finite or the arrays differ in shape.
    """

    phi1: NDArray[np.float64]
    phi2: NDArray[np.float64]
    dphi1: NDArray[np.float64]
    dphi2: NDArray[np.float64]
    ddphi1: NDArray[np.float64]
    ddphi2: NDArray[np.float64]

    NAMES = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")

    def __init__(
        self,
        phi1: ArrayLike,
        phi2: ArrayLike,
        dphi1: ArrayLike,
        dphi2: ArrayLike,
        ddphi1: ArrayLike,
        ddphi2: ArrayLike,
    ) -> None:
        arrays = {}
        for name, value in zip(self.NAMES, (phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)):
            arr = np.atleast_1d(as_param(name, value))
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise ParameterError(f"{name} = {arr.reshape(-1)[bad[0]]} (at flat index "
                                     f"{bad[0]}): joint states must be finite")
            arrays[name] = arr
        shapes = {a.shape for a in arrays.values()}
        if len(shapes) != 1:
            raise ParameterError(
                "joint states must all have one shape, got "
                + ", ".join(f"{k} {v.shape}" for k, v in arrays.items())
            )
        for name, arr in arrays.items():
            object.__setattr__(self, name, arr)

    @property
    def accelerations(self) -> NDArray[np.float64]:
        """``(ddphi1, ddphi2)`` stacked on a leading axis of 2."""
        return np.stack([self.ddphi1, self.ddphi2])

    def __iter__(self) -> Iterator[NDArray[np.float64]]:
        """``angles, rates, accelerations = states``."""
        return iter((self.angles, self.rates, self.accelerations))

    def columns(self, shape: tuple[int, ...], nt: int) -> _core.StateColumns:
        """Flat columns for the core.

        Parameters
        ----------
        shape : tuple of int
            The batch shape S of the call.
        nt : int
            The number of time samples.

        Returns
        -------
        rrplane._core.StateColumns
            Columns of length ``nt`` if shared, else ``prod(S) * nt``.

        Raises
        ------
        ParameterError
            If the last axis does not have ``nt`` samples.
        """
        if self.shape[-1] != nt:
            raise ParameterError(
                f"joint states have {self.shape[-1]} samples on their last axis, t has {nt}"
            )
        if len(self.shape) == 1:
            return _core.StateColumns(
                **{k: np.ascontiguousarray(getattr(self, k)) for k in self.NAMES})
        full = shape + (nt,)
        return _core.StateColumns(**{
            k: np.ascontiguousarray(np.broadcast_to(getattr(self, k), full)).reshape(-1)
            for k in self.NAMES
        })

    def __repr__(self) -> str:
        return f"JointStates(shape={self.shape})"


@dataclass(frozen=True, eq=False)
class Cycloidal:
    """The paper's motion law, its equations (1)-(2), from a start pose.

    ``phi_i(t) = phi_i0 + A_i omega0/(2 pi) (t - sin(omega0 t)/omega0)``: each bar turns from
    its start angle ``phi_i0`` (rad, default 0) by ``A_i`` (rad) over one period
    ``2 pi / omega0`` (s), at rest at both ends, and keeps going past one period as the
    paper's formula does (:class:`rrplane.PointToPoint` holds its end pose instead). An
    amplitude beyond two turns (``|A_i| > 4 pi``, e.g. ``A1=90``) warns that it looks like
    degrees (:class:`rrplane.UnitsWarning`).

    Parameters
    ----------
    A1, A2 : float or array_like
        Amplitudes of OA and AB (rad).
    omega0 : float or array_like
        The law's frequency (rad/s), positive.
    phi10, phi20 : float or array_like, optional
        Start angles of OA and AB (rad).

    Raises
    ------
    ParameterError
        If a value is not finite or ``omega0`` is not positive.
    """

    A1: Param
    A2: Param
    omega0: Param
    phi10: Param
    phi20: Param

    def __init__(self, A1: ArrayLike, A2: ArrayLike, omega0: ArrayLike, *,  # noqa: N803
                 phi10: ArrayLike = 0.0, phi20: ArrayLike = 0.0) -> None:
        object.__setattr__(self, "A1", as_param("A1", A1))
        object.__setattr__(self, "A2", as_param("A2", A2))
        object.__setattr__(self, "omega0", as_param("omega0", omega0))
        object.__setattr__(self, "phi10", as_param("phi10", phi10))
        object.__setattr__(self, "phi20", as_param("phi20", phi20))
        shape = self.shape
        _core.validate(size(shape), motion=self.columns(shape))
        for name in ("A1", "A2"):
            a = np.abs(np.asarray(getattr(self, name)))
            big = np.flatnonzero(a > AMPLITUDE_CEILING)
            if big.size:
                v = float(np.asarray(getattr(self, name)).reshape(-1)[big[0]])
                _units_warning(f"{name} = {v:g} rad ({v / (2 * math.pi):.3g} turns): angles are "
                               f"in radians: did you mean {math.radians(v):.6g} rad "
                               f"({v:g} degrees)?")

    def params(self) -> dict[str, Param]:
        """The parameters by name.

        Returns
        -------
        dict of str to float or numpy.ndarray
            ``A1 A2 omega0 phi10 phi20``.
        """
        return {"A1": self.A1, "A2": self.A2, "omega0": self.omega0, "phi10": self.phi10,
                "phi20": self.phi20}

    def columns(self, shape: tuple[int, ...]) -> _core.LawColumns:
        """The core's columns of the law broadcast to a batch shape.

        Parameters
        ----------
        shape : tuple of int
            The batch shape S of the call.

        Returns
        -------
        rrplane._core.LawColumns
            Flat columns of length ``prod(S)`` (or 1 for a parameter shared by all).
        """
        if shape == ():  # one design: made once (the object is frozen)
            return columns_of_one(self, lambda: _core.LawColumns(**columns(self.params(), ())))
        return _core.LawColumns(**columns(self.params(), shape))

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape of the law's parameters."""
        return broadcast_shape(self.params())

    @property
    def period(self) -> Param:
        """Duration of the motion, ``2 pi / omega0`` (s)."""
        return 2.0 * math.pi / self.omega0

    def states(self, t: ArrayLike) -> JointStates:
        """Angles, rates and accelerations at the given times.

        Parameters
        ----------
        t : array_like
            1-D array of times (s).

        Returns
        -------
        JointStates
            Each array of shape ``S + t.shape`` (rad, rad/s, rad/s^2).
        """
        t = as_times(t)
        shape = self.shape
        flat = _core.joint_states(size(shape), self.columns(shape), t)
        return JointStates(*(a.reshape(shape + t.shape) for a in flat))

    def __getstate__(self) -> dict[str, Any]:
        # Pickled and copied without the fast path's cached columns (rrplane._small).
        return without_cache(self.__dict__)

    def __repr__(self) -> str:
        return _repr(self, self.params())


def _check_free(p: Platform) -> None:
    """A free platform: a positive inertia, and nothing that fixes or presumes its rate."""
    ip = np.asarray(p.inertia)
    _check_all("inertia", ip, np.isfinite(ip) & (ip > 0),
               "a free platform needs a positive, finite inertia (with none its rate is "
               "undetermined when the hinge is on the axis)")
    for name, why in (("omega_dot", "a rate law"), ("spin_duration", "a spin-up law"),
                      ("gradient_mu", "a central field, which presumes the orbital rate")):
        v = np.asarray(getattr(p, name))
        _check_all(name, v, v == 0, f"a free platform's rate is a state: it cannot take {why} "
                   "(use Platform(...) or the preset for a prescribed rate)")


def _positive_scalar(name: str, value: float) -> float:
    v = as_real(name, value)
    assert v is not None
    if not v > 0:
        raise ParameterError(f"{name} = {v}: must be positive and finite")
    return v


def _units_warning(message: str) -> None:
    # stacklevel 3: the caller of the public constructor (this helper, then the constructor)
    warnings.warn(message, UnitsWarning, stacklevel=3)


def _check_all(name: str, values: np.ndarray, ok: np.ndarray, what: str) -> None:
    if not np.all(ok):
        i = int(np.flatnonzero(~ok.reshape(-1))[0])
        raise ParameterError(f"{name} = {values.reshape(-1)[i]}: {what}")


def _repr(obj: object, params: Mapping[str, object]) -> str:
    def fmt(v: object) -> str:
        return f"array{v.shape}" if isinstance(v, np.ndarray) else repr(v)

    inner = ", ".join(f"{k}={fmt(v)}" for k, v in params.items() if v is not None)
    return f"{type(obj).__name__}({inner})"
