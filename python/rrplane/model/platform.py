"""The platform the arm stands on: its rate law, the hinge's offset from the axis, the field,
and the constructors of the paper's platforms (fixed, rotating, spin-up, station, free)."""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, ClassVar, cast

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from .._params import Param, as_choice, as_param, renamed, renamed_keyword, size
from ..errors import ParameterError
from ..parameters import EARTH_RADIUS, MU_EARTH, PLATFORM_KINDS, STATION_FIELDS
from ._cache import ModelObject, takes_fast, without_cache
from ._checks import check_all, positive_scalar, units_warning

#: Below this altitude (m) no orbit lasts (the Karman line, 100 km): a station altitude in
#: (0, ORBIT_FLOOR) is taken for kilometres given as metres and warned about (UnitsWarning).
ORBIT_FLOOR = 100e3
#: A body smaller than this radius (m) is taken for kilometres given as metres and warned
#: about (UnitsWarning).
RADIUS_FLOOR = 100e3
#: A body with a gravitational parameter below this (m^3/s^2) is taken for one given in
#: km^3/s^2 and warned about (UnitsWarning).
MU_FLOOR = 1e9
#: ``central_mu``'s default: a uniform field.
_NO_FIELD = 0.0


@dataclass(frozen=True, eq=False, repr=False)
class Platform(ModelObject):
    """The platform the arm stands on.

    It rotates at ``omega + omega_dot t`` (rad/s) about an axis normal to the plane; the hinge O
    is at distance ``radius`` (m) from the axis, on the platform's x axis pointing away from it;
    ``gravity = (gx, gy)`` is a uniform field fixed in the platform frame (m/s^2), e.g.
    ``(0, -9.81)`` for an arm working in a vertical plane on the ground.

    ``spin_duration = D > 0`` makes the rate spin up from rest to ``omega`` over ``D`` seconds
    along the cycloidal law, ``omega (tau - sin(2 pi tau)/(2 pi))`` with ``tau = t/D`` (see
    :meth:`spin_up`), then hold it. ``central_mu > 0`` replaces the uniform field by the exact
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
    central_mu : float or array_like, optional
        Gravitational parameter of the exact central field's body (m^3/s^2); 0 for a uniform
        field.
    inertia : float or array_like, optional
        The platform's own moment of inertia about its axis (kg m^2), non-negative.
    kind : str, optional
        The label of the constructor (one of ``PLATFORM_KINDS``).
    gradient_mu : float or array_like or None, optional
        Deprecated spelling of ``central_mu`` (one release, with a DeprecationWarning).

    Raises
    ------
    ParameterError
        If a value is outside its domain (docs/theory.md §4).
    """

    COLUMNS: ClassVar[Callable[..., Any]] = _core.PlatformColumns

    omega: Param = 0.0
    radius: Param = 0.0
    gravity: tuple[Param, Param] = (0.0, 0.0)
    omega_dot: Param = 0.0
    spin_duration: Param = 0.0
    central_mu: Param = 0.0
    inertia: Param = 0.0
    kind: str = field(default="general", compare=False)
    #: How the platform was built: the preset's own arguments (read-only).
    #:
    #: A station's altitude or radius, mu, earth_radius and field; a spin-up's omega_final,
    #: duration, radius and gravity; a rotating platform's omega; empty for a general platform.
    #: Not an argument of the constructor, so ``dataclasses.replace`` builds a platform of the
    #: new values with an empty recipe (it is no longer the preset's).
    recipe: Mapping[str, Any] = field(default_factory=dict, compare=False, init=False)

    def __init__(
        self,
        omega: ArrayLike = 0.0,
        radius: ArrayLike = 0.0,
        gravity: tuple[ArrayLike, ArrayLike] = (0.0, 0.0),
        *,
        omega_dot: ArrayLike = 0.0,
        spin_duration: ArrayLike = 0.0,
        central_mu: ArrayLike = _NO_FIELD,
        inertia: ArrayLike = 0.0,
        kind: str = "general",
        gradient_mu: ArrayLike | None = None,
    ) -> None:
        central_mu = renamed_keyword("Platform", "gradient_mu", "central_mu", gradient_mu,
                                     central_mu, _NO_FIELD)
        try:
            gx, gy = gravity
        except (TypeError, ValueError):
            raise ParameterError(f"gravity = {gravity!r}: expected a pair (gx, gy)") from None
        object.__setattr__(self, "omega", as_param("omega", omega))
        object.__setattr__(self, "radius", as_param("radius", radius))
        object.__setattr__(self, "gravity", (as_param("gravity_x", gx), as_param("gravity_y", gy)))
        object.__setattr__(self, "omega_dot", as_param("omega_dot", omega_dot))
        object.__setattr__(self, "spin_duration", as_param("spin_duration", spin_duration))
        object.__setattr__(self, "central_mu", as_param("central_mu", central_mu))
        object.__setattr__(self, "inertia", as_param("inertia", inertia))
        object.__setattr__(self, "kind", as_choice("kind", kind, PLATFORM_KINDS))
        object.__setattr__(self, "recipe", MappingProxyType({}))
        shape = self.shape
        _core.validate(size(shape), platform=self.columns(shape))
        if self.kind == "free":
            check_free(self)

    @property
    def gradient_mu(self) -> Param:
        """Deprecated spelling of :attr:`central_mu` (one release, with a DeprecationWarning)."""
        renamed("Platform.gradient_mu", "Platform.central_mu")
        return self.central_mu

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
        check_all("duration", d, np.isfinite(d) & (d > 0), "must be positive and finite")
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
        (docs/theory.md §4.6). ``gravity="central"`` is the old spelling of ``field="central"``:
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
        mu = positive_scalar("mu", mu)
        earth_radius = positive_scalar("earth_radius", earth_radius)
        if mu < MU_FLOOR:
            units_warning(f"mu = {mu:g} m^3/s^2: mu is in m^3/s^2: did you mean {mu * 1e9:g} "
                           "m^3/s^2 (km^3/s^2 given)?")
        if earth_radius < RADIUS_FLOOR:
            units_warning(f"earth_radius = {earth_radius:g} m: earth_radius is in metres: did "
                           f"you mean {earth_radius * 1000:g} m?")
        if (altitude is None) == (radius is None):
            raise ParameterError("station: give exactly one of altitude or radius")
        if altitude is not None:
            h = np.asarray(as_param("altitude", altitude))
            check_all("altitude", h, np.isfinite(h) & (h >= 0), "below the Earth's surface")
            low = np.flatnonzero((h > 0) & (h < ORBIT_FLOOR))
            if low.size:
                a = float(h.reshape(-1)[low[0]])
                units_warning(f"altitude = {a:g} m: altitude is in metres: did you mean "
                               f"{a * 1000:g} m? (no orbit lasts below {ORBIT_FLOOR / 1e3:g} km)")
            r = earth_radius + h
        else:
            r = np.asarray(as_param("radius", cast(ArrayLike, radius)))
            check_all("radius", r, np.isfinite(r) & (r >= earth_radius),
                       "below the Earth's surface (radius < earth_radius)")
        omega = np.sqrt(mu / r**3)
        g_h = mu / r**2
        p = cls(omega=omega, radius=r, gravity=(-g_h, 0.0), kind="station",
                central_mu=mu if field == "central" else 0.0)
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
        """A free platform (docs/theory.md §13): its rate is a state, not prescribed.

        The platform is a body of moment of inertia ``inertia`` about its axis, whose rate is
        started at ``omega`` and then driven only by the arm's reaction, the field and an
        optional platform torque (``simulate(..., platform_torque=...)``). The field is
        **fixed in inertial space**, given in the platform's axes at the start (theta = 0): as
        the platform turns, the field turns in its axes and exerts a torque about the axis (a
        wheel in a vertical plane). The platform's own centre of mass is on the axis.
        ``simulate`` then returns the platform's angle ``theta`` (0 at ``t[0]``) and rate
        ``omega``; ``inverse_dynamics`` gives the motor torques of a prescribed arm motion with
        the platform turning freely.

        Parameters
        ----------
        inertia : float or array_like
            The platform's moment of inertia about its axis (kg m^2), positive.
        omega : float or array_like, optional
            The platform's rate at ``t[0]`` (rad/s).
        radius : float or array_like, optional
            Distance of O from the axis (m).
        gravity : tuple of two float or array_like, optional
            ``(gx, gy)``: the uniform field at the start, in the platform's axes (m/s^2).

        Returns
        -------
        Platform
            A platform of kind ``"free"``.

        Raises
        ------
        ParameterError
            ``inertia`` not positive and finite: with no inertia the platform's rate is
            undetermined when the hinge is on the axis (the 3x3 mass matrix is singular).
        """
        p = cls(omega=omega, radius=radius, gravity=gravity, inertia=inertia, kind="free")
        return p._built(inertia=p.inertia, omega=p.omega, radius=p.radius, gravity=p.gravity)

    def params(self) -> dict[str, Param]:
        """The parameters by the core's names.

        Returns
        -------
        dict of str to float or numpy.ndarray
            ``omega omega_dot radius gravity_x gravity_y spin_duration central_mu``.
        """
        return {
            "omega": self.omega,
            "omega_dot": self.omega_dot,
            "radius": self.radius,
            "gravity_x": self.gravity[0],
            "gravity_y": self.gravity[1],
            "spin_duration": self.spin_duration,
            "central_mu": self.central_mu,
            "inertia": self.inertia,
        }

    def __getstate__(self) -> dict[str, Any]:
        # Pickled and copied without the fast path's caches (rrplane.model._cache), and with the
        # recipe as a plain dict (a mappingproxy does not pickle).
        state = without_cache(self.__dict__)
        if isinstance(state.get("recipe"), MappingProxyType):
            state["recipe"] = dict(state["recipe"])
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        if isinstance(state.get("recipe"), dict):
            state = {**state, "recipe": MappingProxyType(state["recipe"])}
        if "gradient_mu" in state:  # pickled before the rename to central_mu
            state = {("central_mu" if k == "gradient_mu" else k): v for k, v in state.items()}
        # Called on a live object too: its caches of the old state must go (rrplane.model._cache).
        self.__dict__.clear()
        self.__dict__.update(without_cache(state))

    def _shown(self) -> dict[str, Any]:
        return {"kind": self.kind, **self.params()}


def check_free(p: Platform) -> None:
    """A free platform: a positive inertia, and nothing that fixes or presumes its rate."""
    ip = np.asarray(p.inertia)
    check_all("inertia", ip, np.isfinite(ip) & (ip > 0),
               "a free platform needs a positive, finite inertia (with none its rate is "
               "undetermined when the hinge is on the axis)")
    for name, why in (("omega_dot", "a rate law"), ("spin_duration", "a spin-up law"),
                      ("central_mu", "a central field, which presumes the orbital rate")):
        v = np.asarray(getattr(p, name))
        check_all(name, v, v == 0, f"a free platform's rate is a state: it cannot take {why} "
                   "(use Platform(...) or the preset for a prescribed rate)")


# The fast paths take a prescribed platform (a free one's rate follows the arm).
takes_fast(Platform, lambda platform: platform.kind != "free")
