"""The labelled result: variable and coordinate attributes, the Dataset, :func:`open_sweep`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .._params import as_flag, shared_doc
from ..model import EARTH_RADIUS, PROFILES
from ..model.sources import Feedforward, SampledTorque

if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

from .names import _SWEEP_DOC
from .optional import _require
from .plan import SweepPlan
from .store import REFERENCES, _coord_attrs, _Store, _variable_attrs

# the Dataset


def _describe_torque(torque: Any) -> str:
    if torque is None:
        return "none (free motion)"
    if isinstance(torque, SampledTorque):
        return f"SampledTorque ({torque.interpolation}, {torque.t.size} samples)"
    arm = "the simulated arm" if torque.arm is None else repr(torque.arm)
    platform = "the simulated platform" if torque.platform is None else repr(torque.platform)
    if isinstance(torque, Feedforward):
        return f"Feedforward planned for {arm} on {platform}"
    kp, kd = (float(np.asarray(g).reshape(-1)[0]) for g in (torque.kp, torque.kd))
    return (f"Tracking kp={kp!r} kd={kd!r} feedforward={torque.feedforward} planned for {arm} "
            f"on {platform}")


def _attr_value(v: Any) -> str | int | float | list[float]:
    """An attribute value that JSON and netCDF can hold."""
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)) and not isinstance(v, (bool, np.bool_)):
        return int(v)
    try:
        values = [float(x) for x in np.asarray(v, dtype=np.float64).ravel()]
    except (TypeError, ValueError):
        return repr(v)
    return values[0] if len(values) == 1 else values


@shared_doc(**_SWEEP_DOC)
def dataset_attrs(plan: SweepPlan, chunk_size: int) -> dict[str, Any]:
    """The attributes of a sweep's result.

    {chunking}

    Returns
    -------
    dict of str to object
        The fixed parameters, t's range and size, kind, frame, torque, version.
    """
    from .._version import __version__

    attrs: dict[str, Any] = {
        "title": f"rrplane sweep ({plan.dynamics} dynamics)",
        "source": "rrplane.sweep: two-link robot arm on a moving platform",
        "references": REFERENCES,
        "kind": plan.dynamics,
    }
    if plan.dynamics == "inverse":
        attrs["frame"] = plan.frame
    attrs["swept"] = " ".join(plan.names)
    attrs["platform_kind"] = plan.platform_kind
    for k, v in plan.base.items():
        if v is not None:
            attrs[k] = PROFILES[int(v)] if k == "profile" else v
    if plan.states is None:
        attrs["law"] = plan.law_kind
    if plan.coefficients:  # a spline law's profiles: the store says what law made it
        attrs["knots"] = int(plan.coefficients[0].size) - 3
        attrs["coef1"] = _attr_value(plan.coefficients[0])
        attrs["coef2"] = _attr_value(plan.coefficients[1])
    if plan.platform_kind == "station" and "altitude" not in plan.names:
        radius = plan.base.get("radius")
        if radius is not None:
            attrs["altitude"] = radius - EARTH_RADIUS
    if plan.states is not None:
        attrs["motion"] = "explicit joint states"
    if plan.t is not None:
        attrs.update(t_start=float(plan.t[0]), t_stop=float(plan.t[-1]), t_size=int(plan.t.size))
    else:  # each design over its own move: its times end at its t_stop (a data variable)
        attrs.update(t_start=0.0, t_size=int(plan.n_times),
                     times=f"per design: {plan.n_times} samples from 0 to t_stop, the end of "
                           f"its move (set by {plan.per_design})")
    if plan.dynamics == "forward":
        attrs["torque"] = _describe_torque(plan.torque)
        attrs["reference"] = "the torque source's motion law, with the swept law parameters"
        for k, v in plan.options.items():
            if v is not None:
                attrs[f"simulate_{k}"] = _attr_value(v)
    attrs["chunk_size"] = chunk_size
    attrs["rrplane_version"] = __version__
    return attrs


def _coordinate(name: str, values: NDArray[np.float64]) -> np.ndarray:
    """A coordinate as shown: ``profile``'s codes (as held and stored) as the profiles' names."""
    if name == "profile":
        return np.array([PROFILES[int(c)] for c in np.asarray(values).reshape(-1)])
    return np.asarray(values)


def _dataset(names: Sequence[str], values: Sequence[NDArray[np.float64]],
             variables: Sequence[str], flat: Mapping[str, NDArray[np.float64]],
             attrs: Mapping[str, Any]) -> xr.Dataset:
    """An in-memory Dataset from the flat (C-order) results."""
    xr = _require("xarray")
    shape = tuple(v.size for v in values)
    data = {v: (tuple(names), flat[v].reshape(shape), _variable_attrs(v)) for v in variables}
    coords = {n: (n, _coordinate(n, v), _coord_attrs(n)) for n, v in zip(names, values)}
    return xr.Dataset(data, coords=coords, attrs=dict(attrs))


def open_sweep(store: Any, *, verify: bool = True) -> xr.Dataset:
    """Read a sweep store back as a lazy Dataset (dask arrays backed by the store's chunks).

    Designs of chunks not computed yet are NaN; ``attrs["chunks_done"]`` says how many of how
    many chunks are in (a chunk counts when it is flagged done and every variable's chunk file
    exists).

    Parameters
    ----------
    store : str or os.PathLike or zarr store
        The store's directory, or a zarr store object.
    verify : bool, optional
        Also read every chunk file once (one at a time) to verify its checksum and that it is
        the file this sweep wrote in that place, so that a corrupt or misplaced chunk is
        reported here rather than read as another design's numbers. The metadata
        of every array is always checked against what :func:`sweep` writes.

    Returns
    -------
    xarray.Dataset
        The sweep's variables as dask arrays, with its coordinates and attributes.

    Raises
    ------
    SweepStoreError
        Not a sweep store, a store of another format, edited metadata, deleted arrays, or (with
        ``verify``) a chunk that fails its checksum, is in the wrong place (copied, swapped,
        linked, from another variable or sweep) or is marked done but missing.
    """
    verify = as_flag("verify", verify)
    opened = _Store.open_existing(store)
    if verify:
        opened.done(decode=True, lost_ok=False)
    return opened.dataset(chunks_done=True)
