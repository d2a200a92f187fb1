"""The drives' reductions over time of an inverse-dynamics result (docs/theory.md §15)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from .._params import as_array, as_times, broadcast_shape
from ..errors import ParameterError, ShapeError
from ..model.drive import Drive, as_drives, drive_columns, drive_params

__all__ = ["DRIVE_REDUCTIONS", "DRIVE_UNITS", "drive_reductions"]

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



def drive_reductions(t: ArrayLike, drives: tuple[Drive, Drive],
                     series: Mapping[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    """The drives' reductions over time of an inverse-dynamics result, computed in the core.

    Parameters
    ----------
    t : array_like
        The result's times (s), at least two.
    drives : tuple of Drive
        The arm's two drives (their limits give ``margin``).
    series : mapping
        ``tau1``, ``tau2``, ``w1``, ``w2`` of shape ``S + t.shape``.

    Returns
    -------
    dict
        ``tau1_peak``, ``tau2_peak``, ``tau1_rms``, ``tau2_rms``, ``w1_peak``, ``w2_peak`` and
        ``margin`` (the smallest ratio of a limit to its use; below 1: infeasible), shape S.
    """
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
    return {k: np.asarray(out[k]).reshape(lead) for k in DRIVE_REDUCTIONS}
