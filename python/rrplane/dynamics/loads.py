"""Loads on the platform: the wrench the arm exerts on its platform at the hinge O and the torque
the platform's drive must supply about its axis (docs/theory.md §12).

The numbers come from the Rust core (``rrplane._core.inverse_dynamics(..., loads=True)``), in
the same pass and by the same frame as the motor torques; this module only holds them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import as_array, renamed
from ..errors import NonFiniteError, ParameterError, ShapeError

__all__ = ["LOAD_NAMES", "LOAD_REDUCTIONS", "LoadTerm", "Loads"]

#: The loads, in the core's order: force at O (platform axes), torque about O, drive torque.
LOAD_NAMES: tuple[str, ...] = tuple(_core.LOAD_NAMES)
#: The sweep reductions of the loads (computed in the core, see :func:`rrplane.sweep`).
LOAD_REDUCTIONS: tuple[str, ...] = tuple(_core.LOAD_REDUCTIONS)


#: The platform-frame terms' old names, kept one release (old -> new).
RENAMED_TERMS: dict[str, str] = {"gradient": "central_field"}


class Terms(dict[str, Any]):
    """The platform-frame terms of a result by name (``rrplane.TERM_NAMES``): a plain dict,
    except that ``terms["gradient"]``, the old name of ``terms["central_field"]``, still reads
    it for one release, with a DeprecationWarning."""

    def __getitem__(self, key: str) -> Any:
        if key in RENAMED_TERMS:
            renamed(f"terms[{key!r}]", f"terms[{RENAMED_TERMS[key]!r}]")
            key = RENAMED_TERMS[key]
        return super().__getitem__(key)


@dataclass(frozen=True, eq=False)
class LoadTerm:
    """One physical effect's share of the loads, arrays of shape ``S + t.shape``.

    Parameters
    ----------
    Fx, Fy : numpy.ndarray
        The effect's share of the force at O along the platform's x and y axes (N).
    Mz, M0 : numpy.ndarray
        Its share of the torque about O and of the platform drive's torque (N m), as in
        :class:`Loads`.
    """

    Fx: NDArray[np.float64]
    Fy: NDArray[np.float64]
    Mz: NDArray[np.float64]
    M0: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Loads:
    """The loads the arm puts on its platform, arrays of shape ``S + t.shape``.

    Parameters
    ----------
    Fx, Fy : numpy.ndarray
        Force the arm exerts on the platform at the hinge O, along the platform's x and y axes
        (x is the axis the angles are measured from, pointing away from the rotation axis), N.
    Mz : numpy.ndarray
        Torque the arm exerts on the platform about O, N m. It is computed from the bars'
        momentum balance; for the ideal hinge with motor 1's stator on the platform it equals
        ``-M1``.
    M0 : numpy.ndarray
        Torque about the platform's rotation axis that the platform's drive must supply to keep
        the prescribed rate law with the arm on it, N m: the arm's share ``-(Mz + R Fy)`` plus
        the platform's own ``inertia * W'``. On a station the axis is the orbit's, through the
        Earth's centre: ``M0`` is then dominated by ``R Fy``, the tangential force times the
        orbit radius, the torque that would keep the orbital rate; the station's attitude
        disturbance is :meth:`about` its centre of mass.
    terms : dict of str to LoadTerm or None
        ``frame="platform"`` only: each effect's share (relative, transport, coriolis, euler,
        origin, gravity, central_field; ``rrplane.TERM_NAMES``), adding up to the totals. The
        platform's ``inertia * W'`` is in ``terms["euler"].M0``.
    """

    Fx: NDArray[np.float64]
    Fy: NDArray[np.float64]
    Mz: NDArray[np.float64]
    M0: NDArray[np.float64]
    terms: dict[str, LoadTerm] | None = None

    @property
    def F(self) -> NDArray[np.float64]:  # noqa: N802 (the physical symbol)
        """Magnitude of the force at O, ``hypot(Fx, Fy)`` (N)."""
        return np.hypot(self.Fx, self.Fy)

    def about(self, x: ArrayLike, y: ArrayLike) -> NDArray[np.float64]:
        """Torque of the arm's wrench about a point of the platform, N m.

        Parameters
        ----------
        x, y : float or array_like
            The point in platform coordinates relative to O (m): e.g. a mount point, or a
            station's centre of mass. They broadcast against the loads' shape ``S + t.shape``
            (a scalar, or an array with the times last).

        Returns
        -------
        numpy.ndarray
            ``Mz - x Fy + y Fx``: the moment about ``(x, y)`` of the force at O plus the torque
            about O, shape ``broadcast(S + t.shape, x, y)``.

        Raises
        ------
        ParameterError
            ``x`` or ``y`` not finite; ShapeError if they do not broadcast against the loads;
            NonFiniteError if the moment overflows (a point too far away for float64).
        """
        xa, ya = as_array("x", x), as_array("y", y)
        for name, v in (("x", xa), ("y", ya)):
            bad = np.flatnonzero(~np.isfinite(v.reshape(-1)))
            if bad.size:
                raise ParameterError(f"{name} = {v.reshape(-1)[bad[0]]} (at flat index "
                                     f"{bad[0]}): the point must be finite", name=name,
                                     value=float(v.reshape(-1)[bad[0]]))
        try:
            np.broadcast_shapes(self.Mz.shape, xa.shape, ya.shape)
        except ValueError:
            raise ShapeError(f"x {xa.shape}, y {ya.shape}: do not broadcast against the loads' "
                             f"shape {self.Mz.shape} (S + t.shape, times last)") from None
        with np.errstate(over="ignore", invalid="ignore"):
            out = self.Mz - xa * self.Fy + ya * self.Fx
        bad = np.flatnonzero(~np.isfinite(out.reshape(-1)))
        if bad.size:
            raise NonFiniteError(f"Loads.about: the moment about (x, y) overflows at flat "
                                 f"index {bad[0]} (x, y too large for float64)", name="about",
                                 value=float(out.reshape(-1)[bad[0]]), index=int(bad[0]))
        return np.asarray(out, dtype=np.float64)
