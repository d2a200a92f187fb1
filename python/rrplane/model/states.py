"""Explicit joint states: angles, rates and accelerations sampled at the times of a call."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import as_param
from ..errors import ParameterError


class AngleSeries:
    """Shared views of objects holding ``phi1``, ``phi2``, ``dphi1``, ``dphi2`` arrays.

    The base of :class:`JointStates` and of the simulation's result: ``angles`` and ``rates``
    stack the two bars on a leading axis of 2.
    """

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
