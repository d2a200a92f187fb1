"""The drives' reductions over time of an inverse-dynamics result (docs/theory.md §15)."""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import as_array, as_times, broadcast_shape
from ..errors import NonFiniteError, ParameterError, ShapeError
from ..model.drive import as_drives, drive_columns, drive_params

__all__ = ["DRIVE_REDUCTIONS", "DRIVE_UNITS", "DriveReductions", "drive_reductions"]

#: The drives' reductions over time, in the core's order.
DRIVE_REDUCTIONS: tuple[str, ...] = tuple(_core.DRIVE_REDUCTIONS)
#: Units and long names of the drives' outputs and reductions.
DRIVE_UNITS: dict[str, tuple[str, str]] = {
    "tau1": ("N m", "motor-side torque of drive 1"),
    "tau2": ("N m", "motor-side torque of drive 2"),
    "w1": ("rad/s", "rotor 1's speed relative to its stator"),
    "w2": ("rad/s", "rotor 2's speed relative to its stator"),
    "tau1_peak": ("N m", "peak |motor-side torque| of drive 1"),
    "tau2_peak": ("N m", "peak |motor-side torque| of drive 2"),
    "tau1_rms": ("N m", "RMS motor-side torque of drive 1"),
    "tau2_rms": ("N m", "RMS motor-side torque of drive 2"),
    "w1_peak": ("rad/s", "peak |rotor speed| of drive 1"),
    "w2_peak": ("rad/s", "peak |rotor speed| of drive 2"),
    "margin": ("1", "smallest ratio of a drive limit to its use (below 1: infeasible)"),
}



@dataclass(frozen=True, eq=False)
class DriveReductions:
    """The drives' reductions of an inverse-dynamics result (:func:`drive_reductions`).

    Each is an array of the result's batch shape ``S``.

    Parameters
    ----------
    tau1_peak, tau2_peak : numpy.ndarray
        Peak ``|motor-side torque|`` of each drive (N m).
    tau1_rms, tau2_rms : numpy.ndarray
        RMS motor-side torque of each drive over the result's times (N m).
    w1_peak, w2_peak : numpy.ndarray
        Peak ``|rotor speed|`` relative to the stator (rad/s).
    margin : numpy.ndarray
        The smallest ratio of a drive limit to its use (dimensionless; below 1: infeasible).
    """

    tau1_peak: NDArray[np.float64]
    tau2_peak: NDArray[np.float64]
    tau1_rms: NDArray[np.float64]
    tau2_rms: NDArray[np.float64]
    w1_peak: NDArray[np.float64]
    w2_peak: NDArray[np.float64]
    margin: NDArray[np.float64]

    def __getitem__(self, key: str) -> NDArray[np.float64]:
        """``reductions["margin"]``: the dict access of the old ``drive_reductions``, kept one
        release (DeprecationWarning); read the attribute."""
        if key not in DRIVE_REDUCTIONS:
            raise KeyError(key)
        warnings.warn(f"drive_reductions(...)[{key!r}] is deprecated: read the attribute "
                      f"(.{key}); the result is a DriveReductions, no longer a dict",
                      DeprecationWarning, stacklevel=2)
        return getattr(self, key)

    def as_dict(self) -> dict[str, NDArray[np.float64]]:
        """The reductions by name.

        Returns
        -------
        dict of str to numpy.ndarray
            Every reduction, in :data:`DRIVE_REDUCTIONS`' order.
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


def drive_reductions(result: Any, drives: Any = None, series: Any = None) -> DriveReductions:
    """The drives' reductions over time of an inverse-dynamics result, computed in the core.

    Parameters
    ----------
    result : InverseResult
        A result of :func:`rrplane.inverse_dynamics` for an arm with drive trains (its
        ``tau1``, ``tau2``, ``w1``, ``w2`` and ``drives``), with at least two times.
    drives, series : optional
        Deprecated: the old call ``drive_reductions(t, drives, series)`` with the times, the
        pair of drives and a mapping of ``tau1``, ``tau2``, ``w1``, ``w2`` still works one
        release, with a DeprecationWarning.

    Returns
    -------
    DriveReductions
        ``tau1_peak``, ``tau2_peak``, ``tau1_rms``, ``tau2_rms``, ``w1_peak``, ``w2_peak`` and
        ``margin``, each of the result's batch shape ``S``.

    Raises
    ------
    NonFiniteError
        A reduction overflows from finite series (e.g. the RMS of a Coulomb friction of
        1e200 N m): the error names it.
    ParameterError
        ``result`` is not an inverse-dynamics result with drives (the message says how to get
        one), or the old call's arguments are bad.
    """
    from .inverse import InverseResult

    if isinstance(result, InverseResult):
        if drives is not None or series is not None:
            raise ParameterError("drive_reductions(result): give the result only (its drives "
                                 "come with it)", name="drives", value=drives)
        if result.drives is None or result.tau1 is None:
            raise ParameterError("result: it has no drive trains; compute it with "
                                 "inverse_dynamics(Arm(..., drives=(Drive(...), Drive(...))), "
                                 "...)", name="result", value=result)
        return _reduce(result.t, result.drives,
                       {k: getattr(result, k) for k in ("tau1", "tau2", "w1", "w2")})
    if (drives is None and series is None) or hasattr(result, "__dataclass_fields__"):
        # not a result with drives, nor the times of the old call (a SimulationResult, ...)
        raise ParameterError(f"result = {type(result).__name__}: expected an InverseResult of "
                             "an arm with drives (rrplane.inverse_dynamics)", name="result",
                             value=result)
    warnings.warn("drive_reductions(t, drives, series) is deprecated: write "
                  "drive_reductions(result) with the InverseResult of an arm with drives (the "
                  "old call goes in the next release)", DeprecationWarning, stacklevel=2)
    return _reduce(result, drives, series)


def _reduce(t: ArrayLike, drives: Any, series: Any) -> DriveReductions:
    """The reductions of the series ``tau1 tau2 w1 w2`` over ``t`` under ``drives``."""
    pair = as_drives(drives)
    if pair is None:
        raise ParameterError("drives = None: expected a pair (Drive, Drive)", name="drives",
                             value=None)
    tt = as_times(t)
    if not isinstance(series, Mapping):
        raise ParameterError(f"series = {type(series).__name__}: expected a mapping of tau1, "
                             "tau2, w1, w2 (an InverseResult's arrays)", name="series",
                             value=series)
    missing = [k for k in ("tau1", "tau2", "w1", "w2") if k not in series]
    if missing:
        raise ParameterError(f"series: missing {', '.join(missing)} (expected tau1, tau2, w1, "
                             "w2 of an inverse-dynamics result with drives)", name="series",
                             value=missing[0])
    arrays = {k: as_array(k, series[k]) for k in ("tau1", "tau2", "w1", "w2")}
    lead = arrays["tau1"].shape[:-1]
    for k, a in arrays.items():
        if a.shape != lead + tt.shape:
            raise ShapeError(f"{k}: expected shape {lead + tt.shape} (S + t.shape, the shape "
                             f"of tau1 with the times last), got {a.shape}", name=k,
                             value=a.shape)
    joint = broadcast_shape({**drive_params(pair), "tau1 (leading axes)": np.empty(lead)})
    if joint != lead:
        raise ShapeError(f"drives: their parameters of batch shape {joint} do not fit the "
                         f"series' batch shape {lead}", name="drives", value=joint)
    drives = pair
    flat = {k: np.ascontiguousarray(a).ravel() for k, a in arrays.items()}
    for k, a in flat.items():
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:  # a NaN or inf series would reduce to NaN margins presented as results
            raise ParameterError(f"{k} = {a[bad[0]]} (at flat index {bad[0]}): the series must "
                                 "be finite", name=k, value=float(a[bad[0]]))
    out = _core.reduce_drives(tt, drive_columns(drives, lead), flat["tau1"], flat["tau2"],
                              flat["w1"], flat["w2"])
    for k in DRIVE_REDUCTIONS:
        v = np.asarray(out[k]).reshape(-1)
        # finite series, so a non-finite reduction is an overflow (an RMS's squares beyond the
        # float range); only the margin is infinite by meaning (no finite limit, or no use)
        bad = np.flatnonzero(np.isnan(v) if k == "margin" else ~np.isfinite(v))
        if bad.size:
            i = int(bad[0])
            raise NonFiniteError(
                f"{k} = {v[i]} ({DRIVE_UNITS[k][1]}) at flat index {i}: it overflows the "
                "floating-point range although the series are finite (some drive parameter, "
                "e.g. coulomb or viscous, is extreme)", name=k, value=float(v[i]), index=i)
    return DriveReductions(**{k: np.asarray(out[k]).reshape(lead) for k in DRIVE_REDUCTIONS})
