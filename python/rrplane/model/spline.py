"""Spline motion laws (docs/theory.md §20): :class:`SplineLaw`, a rest-to-rest move whose
joints follow their own cubic-spline profiles, the law :func:`rrplane.optimize_motion` returns.

``phi_i(t) = phi_i0 + A_i s_i(t / duration)`` on ``0 <= t <= duration``, holding the start
pose before and the end pose after, like :class:`~rrplane.PointToPoint`; ``s_i`` is a cubic
spline on ``K`` uniform intervals of ``[0, 1]`` given by its ``K + 3`` B-spline coefficients,
with ``s(0) = 0``, ``s(1) = 1`` and zero rates at both ends (checked by the core). The laws
are evaluated in the core; this module names them, checks the parameters, and builds
coefficients from an optimizer's free variables (:func:`rest_to_rest`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import Param, as_array, as_count, as_param, shared_doc
from ..errors import ParameterError
from ._cache import ModelObject
from .laws import law_states, set_law, warn_if_degrees

#: The most uniform intervals a spline law may have.
MAX_KNOTS = 29


def _count(name: str, value: Any) -> int:
    """An integer count >= 1 (:func:`rrplane._params.as_count`), never None."""
    n = as_count(name, value)
    assert n is not None  # not optional
    return n


def _coefficients(name: str, value: ArrayLike) -> NDArray[np.float64]:
    c = np.array(as_array(name, value), dtype=np.float64)
    if c.ndim != 1:
        raise ParameterError(f"{name}: expected a 1-D array of K + 3 B-spline coefficients, got "
                             f"shape {c.shape}", name=name, value=value)
    c.setflags(write=False)
    return c


#: The profile's parameters that the spline helpers share (a ``shared_doc`` fragment).
_SPLINE_DOC: dict[str, str] = {
    "ends": """
        knots : int
            Uniform intervals ``K``.
        smooth : bool, optional
            Zero accelerations at both ends.
        """,
}


def free_count(knots: int, smooth: bool = False) -> int:
    """The number of free coefficients of one joint's rest-to-rest profile.

    Parameters
    ----------
    knots : int
        Uniform intervals ``K``, 1 to :data:`MAX_KNOTS` (at least 3 when ``smooth``).
    smooth : bool, optional
        Also zero accelerations at both ends.

    Returns
    -------
    int
        ``K - 1`` (``K - 3`` when smooth): the ``K + 3`` coefficients less two conditions at
        each end (``s`` and ``s'``; also ``s''`` when smooth).
    """
    return knots - 3 if smooth else knots - 1


@shared_doc(**_SPLINE_DOC)
def rest_to_rest(free: ArrayLike, knots: int, smooth: bool = False) -> NDArray[np.float64]:
    """The B-spline coefficients of a rest-to-rest profile from its free variables.

    The end conditions fix the coefficients next to each end (docs/theory.md §20.2): at the
    start ``c_1 = -c_0/2``, ``c_2 = c_0`` (``s(0) = s'(0) = 0``), at the end
    ``c_{K+1} = 1 - b/2``, ``c_{K+2} = c_K = 1 + b``; the free variables are ``c_0``, ``b``
    and the interior ``c_3 .. c_{K-1}``. With ``smooth`` also ``c_0 = b = 0``
    (``s''(0) = s''(1) = 0``). The map is affine and one-to-one onto the profiles, so an
    optimizer over the free variables searches every rest-to-rest cubic spline.

    Parameters
    ----------
    free : array_like
        ``free_count(knots, smooth)`` values: ``[c_0, b, c_3, ..., c_{K-1}]``, or without the
        first two when smooth.
    {ends}

    Returns
    -------
    numpy.ndarray
        The ``K + 3`` coefficients.

    Raises
    ------
    ParameterError
        If ``knots`` is outside 1 to :data:`MAX_KNOTS` (3 to it when smooth) or ``free`` has
        the wrong length.
    """
    knots = _count("knots", knots)
    least = 3 if smooth else 1
    if not least <= knots <= MAX_KNOTS:
        raise ParameterError(f"knots = {knots}: must lie in {least} to {MAX_KNOTS}"
                             + (" for a smooth profile (zero end accelerations)" if smooth
                                else ""), name="knots", value=knots)
    x = np.asarray(as_array("free", free), dtype=np.float64).reshape(-1)
    want = free_count(knots, smooth)
    if x.size != want:
        raise ParameterError(f"free: expected {want} values for knots = {knots}"
                             f"{' (smooth)' if smooth else ''}, got {x.size}", name="free",
                             value=x.size)
    if not smooth and knots == 1:  # the ends share every coefficient: one profile fits
        return np.array([2.0, -1.0, 2.0, -1.0])
    if not smooth and knots == 2:  # the ends share c_2: c_0 = c_2 = 1 + b, one free value
        a = x[0]
        return np.array([a, -a / 2, a, 1.5 - a / 2, a])
    a, b, inner = (0.0, 0.0, x) if smooth else (x[0], x[1], x[2:])
    c = np.empty(knots + 3)
    c[0], c[1], c[2] = a, -a / 2, a
    c[3:knots] = inner
    c[knots], c[knots + 1], c[knots + 2] = 1 + b, 1 - b / 2, 1 + b
    return c


@shared_doc(**_SPLINE_DOC)
def free_of(coef: ArrayLike, knots: int, smooth: bool = False) -> NDArray[np.float64]:
    """The free variables of a rest-to-rest profile's coefficients (:func:`rest_to_rest`'s
    inverse).

    Parameters
    ----------
    coef : array_like
        The ``K + 3`` coefficients.
    {ends}

    Returns
    -------
    numpy.ndarray
        ``free_count(knots, smooth)`` values.

    Raises
    ------
    ParameterError
        If the coefficients are not of that kind of profile (to 1e-9) or their count is not
        ``K + 3``.
    """
    c = np.asarray(as_array("coef", coef), dtype=np.float64).reshape(-1)
    if c.size != knots + 3:
        raise ParameterError(f"coef: {c.size} coefficients, expected {knots + 3} for knots = "
                             f"{knots}", name="coef", value=c.size)
    if smooth:
        x = c[3:knots]
    elif knots == 1:
        x = np.zeros(0)
    elif knots == 2:
        x = c[:1]
    else:
        x = np.concatenate([[c[0], c[knots] - 1.0], c[3:knots]])
    if not np.allclose(rest_to_rest(x, knots, smooth), c, rtol=0, atol=1e-9):
        kind = "rest-to-rest profile with zero end accelerations" if smooth else \
            "rest-to-rest profile"
        raise ParameterError(f"coef: not the coefficients of a {kind}", name="coef", value=c)
    return x


@shared_doc(**_SPLINE_DOC)
def rest_to_rest_jacobian(knots: int, smooth: bool = False) -> NDArray[np.float64]:
    """The constant Jacobian of :func:`rest_to_rest`: ``d c / d free``, ``(K + 3, n_free)``.

    Parameters
    ----------
    {ends}

    Returns
    -------
    numpy.ndarray
        The matrix ``Z`` with ``c(free) = c(0) + Z free``.
    """
    n = free_count(knots, smooth)
    base = rest_to_rest(np.zeros(n), knots, smooth)
    cols = [rest_to_rest(np.eye(n)[j], knots, smooth) - base for j in range(n)]
    return np.stack(cols, axis=1) if cols else np.zeros((knots + 3, 0))


def cubic_coefficients(knots: int) -> NDArray[np.float64]:
    """The coefficients of the profile ``s = 3 tau^2 - 2 tau^3`` (exact: a cubic is a spline).

    Its B-spline coefficients are the cubic's blossom at each basis function's three inner
    knots (docs/theory.md §20.1): a start for an optimizer and a check of the basis.

    Parameters
    ----------
    knots : int
        Uniform intervals ``K``.

    Returns
    -------
    numpy.ndarray
        The ``K + 3`` coefficients.
    """
    j = np.arange(knots + 3, dtype=np.float64)
    a, b, c = (j - 2) / knots, (j - 1) / knots, j / knots
    return (a * b + b * c + c * a) - 2 * a * b * c


def basis(knots: int, tau: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                               NDArray[np.float64]]:
    """The uniform cubic B-spline basis and its derivatives at ``tau``, from the core.

    Parameters
    ----------
    knots : int
        Uniform intervals ``K``, 1 to :data:`MAX_KNOTS`.
    tau : array_like
        1-D normalized times (finite; the profiles use ``[0, 1]``).

    Returns
    -------
    B, dB, ddB : numpy.ndarray
        Each ``(len(tau), K + 3)``: the basis functions and their first and second
        derivatives with respect to ``tau``.
    """
    knots = _count("knots", knots)
    x = np.ascontiguousarray(as_array("tau", tau), dtype=np.float64).reshape(-1)
    flat = _core.spline_basis(knots, x)
    return tuple(a.reshape(x.size, knots + 3) for a in flat)  # type: ignore[return-value]


@dataclass(frozen=True, eq=False, repr=False)
class SplineLaw(ModelObject):
    """A rest-to-rest move whose joints follow cubic-spline profiles (docs/theory.md §20).

    ``phi_i(t) = phi_i0 + A_i s_i(t / duration)`` on ``0 <= t <= duration``; before ``t = 0``
    the arm holds its start pose and after ``duration`` its end pose (rates and accelerations
    zero), as :class:`~rrplane.PointToPoint` does. ``s_i`` is the cubic spline on ``K`` uniform
    intervals of ``[0, 1]`` with B-spline coefficients ``coef_i``; it must satisfy
    ``s(0) = 0``, ``s(1) = 1``, ``s'(0) = s'(1) = 0`` (to 1e-9; :func:`rest_to_rest` builds
    such coefficients). A SplineLaw is a motion wherever one is taken: inverse dynamics,
    derivatives (``A1 A2 duration phi10 phi20``), feedforward and tracking torques, sweeps over
    its numeric parameters, plots and animations.

    Parameters
    ----------
    A1, A2 : float or array_like
        Amplitudes (rad): the turn of OA and AB over the move.
    duration : float or array_like
        Duration of the move (s), positive.
    coef1, coef2 : array_like
        The B-spline coefficients of OA's and AB's normalized profiles: ``K + 3`` each, the
        same count, shared by every design of the batch.
    phi10, phi20 : float or array_like, optional
        Start angles (rad, absolute from the platform's x axis).

    Raises
    ------
    ParameterError
        If a value is not finite, ``duration`` is not positive, the coefficient counts are
        outside 4 to 32 or differ, or a profile is not rest-to-rest (the message names the
        coefficient array and the end condition it misses).
    """

    COLUMNS: ClassVar[Callable[..., Any]] = _core.SplineColumns

    A1: Param
    A2: Param
    duration: Param
    coef1: NDArray[np.float64]
    coef2: NDArray[np.float64]
    phi10: Param
    phi20: Param

    def __init__(self, A1: ArrayLike, A2: ArrayLike, duration: ArrayLike,  # noqa: N803
                 coef1: ArrayLike, coef2: ArrayLike, *, phi10: ArrayLike = 0.0,
                 phi20: ArrayLike = 0.0) -> None:
        set_law(self, A1=as_param("A1", A1), A2=as_param("A2", A2),
                duration=as_param("duration", duration), coef1=_coefficients("coef1", coef1),
                coef2=_coefficients("coef2", coef2), phi10=as_param("phi10", phi10),
                phi20=as_param("phi20", phi20))
        warn_if_degrees(self)

    @property
    def knots(self) -> int:
        """The number of uniform intervals ``K`` of the profiles."""
        return int(self.coef1.size) - 3

    def params(self) -> dict[str, Param]:
        """The numeric parameters by name (the coefficients are not batched: see ``coef1``).

        Returns
        -------
        dict of str to float or numpy.ndarray
            ``A1 A2 duration phi10 phi20``.
        """
        return {"A1": self.A1, "A2": self.A2, "duration": self.duration, "phi10": self.phi10,
                "phi20": self.phi20}

    @property
    def period(self) -> Param:
        """Duration of the move (s): the same as ``duration`` (named as Cycloidal's)."""
        return self.duration

    def profiles(self, tau: ArrayLike) -> NDArray[np.float64]:
        """The normalized profiles and their derivatives at ``tau``.

        Parameters
        ----------
        tau : array_like
            1-D normalized times in ``[0, 1]``.

        Returns
        -------
        numpy.ndarray
            Shape ``(2, 3, len(tau))``: for each joint ``s``, ``ds/dtau``, ``d2s/dtau2``.
        """
        b = basis(self.knots, tau)
        return np.stack([np.stack([m @ c for m in b]) for c in (self.coef1, self.coef2)])

    states = law_states

    def with_params(self, **values: Any) -> SplineLaw:
        """The same profiles with some numeric parameters replaced.

        Parameters
        ----------
        **values
            Any of ``A1 A2 duration phi10 phi20``.

        Returns
        -------
        SplineLaw
            The new law.

        Raises
        ------
        ParameterError
            If a name is not one of the law's parameters.
        """
        unknown = sorted(set(values) - set(self.params()))
        if unknown:
            raise ParameterError(f"{unknown[0]}: not a SplineLaw parameter (known: "
                                 f"{', '.join(self.params())})", name=unknown[0],
                                 value=values[unknown[0]])
        p = {**self.params(), **values}
        return SplineLaw(p["A1"], p["A2"], p["duration"], self.coef1, self.coef2,
                         phi10=p["phi10"], phi20=p["phi20"])

    def _fixed_columns(self) -> dict[str, Any]:
        # the coefficient arrays are the law's own, not parameters of the batch
        return {"coef1": self.coef1, "coef2": self.coef2}

    def _shown(self) -> dict[str, Any]:
        return {**self.params(), "knots": self.knots}
