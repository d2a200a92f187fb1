"""The numbers behind the report: the conclusions sweep, its analysis into :class:`Findings`,
the thresholds at the paper's amplitudes, and the numerical evidence of the errata.

All dynamics come from :func:`rrplane.inverse_dynamics` (the Rust core); this module only
reduces (max |M|, differences, counts, extrema).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .._params import shared_doc
from .._version import __version__
from ..dynamics.inverse import inverse_dynamics
from ..model import Arm, Cycloidal, Platform
from .presets import _PAPER_DOC, PAPER, PAPER_RATES, paper_law

if TYPE_CHECKING:  # pragma: no cover - typing only
    import xarray as xr
from .cases import (
    REL_TOL,
    SWEEP_A1,
    SWEEP_A2,
    SWEEP_OMEGA,
    SWEEP_OMEGA0_FACTORS,
    SWEEP_SAMPLES,
    _peak,
)
from .findings import AmplitudeStat, Findings, RateStat, Threshold

# --------------------------------------------------------------------------------------------
# the conclusions sweep

#: The omega0 values of the conclusions sweep (rad/s).
_SWEEP_OMEGA0: tuple[float, ...] = tuple(x * PAPER["omega0"] for x in SWEEP_OMEGA0_FACTORS)


def sweep(
    arm: Arm,
    A1: NDArray[np.float64] = SWEEP_A1,  # noqa: N803 (the paper's symbol)
    A2: NDArray[np.float64] = SWEEP_A2,  # noqa: N803
    omega: NDArray[np.float64] = SWEEP_OMEGA,
    omega0: Sequence[float] = _SWEEP_OMEGA0,
    samples: int = SWEEP_SAMPLES,
) -> xr.Dataset:
    """Peak ``|M1|``, ``|M2|`` of the law (1)-(2) on a rotating platform over a parameter grid.

    One :func:`rrplane.inverse_dynamics` call per ``omega0`` (the law's period depends on it,
    and the times are shared by a batch): inside it A1, A2 and the platform rate broadcast to
    the batch shape ``(A1, A2, omega)``, sampled at ``samples`` instants over one period.

    Parameters
    ----------
    arm : Arm
        The arm (a single design).
    A1, A2 : numpy.ndarray, optional
        The amplitudes (rad), 1-D.
    omega : numpy.ndarray, optional
        The platform rates (rad/s), 1-D.
    omega0 : sequence of float, optional
        The law's frequencies (rad/s).
    samples : int, optional
        Time samples per period.

    Returns
    -------
    xarray.Dataset
        ``M1_peak``, ``M2_peak`` (N m) on dims ``(omega0, A1, A2, omega)``.
    """
    import xarray as xr

    a1 = np.asarray(A1, dtype=float)
    a2 = np.asarray(A2, dtype=float)
    w = np.asarray(omega, dtype=float)
    w0s = np.asarray(omega0, dtype=float)
    tau = np.linspace(0.0, 1.0, samples)
    shape = (w0s.size, a1.size, a2.size, w.size)
    p1 = np.empty(shape)
    p2 = np.empty(shape)
    platform = Platform.rotating(w)
    for i, w0 in enumerate(w0s):
        law = Cycloidal(a1[:, None, None], a2[None, :, None], w0)
        r = inverse_dynamics(arm, platform, law, tau * float(law.period))
        p1[i] = _peak(r.M1)
        p2[i] = _peak(r.M2)
    dims = ("omega0", "A1", "A2", "omega")
    return xr.Dataset(
        {
            "M1_peak": (dims, p1, {"long_name": r"peak $|M_1|$", "units": "N m"}),
            "M2_peak": (dims, p2, {"long_name": r"peak $|M_2|$", "units": "N m"}),
        },
        coords={
            "omega0": ("omega0", w0s, {"long_name": r"$\omega_0$", "units": "rad/s"}),
            "A1": ("A1", a1, {"long_name": "$A_1$", "units": "rad"}),
            "A2": ("A2", a2, {"long_name": "$A_2$", "units": "rad"}),
            "omega": ("omega", w, {"long_name": r"platform rate $\omega$", "units": "rad/s"}),
        },
        attrs={"samples_per_period": samples, "rrplane": __version__},
    )


def relative_to_fixed(ds: xr.Dataset) -> xr.Dataset:
    """Change of the peaks from their value on the fixed platform (omega = 0), in percent.

    Parameters
    ----------
    ds : xarray.Dataset
        A :func:`sweep` dataset (with ``omega = 0`` among its rates).

    Returns
    -------
    xarray.Dataset
        ``M1_peak``, ``M2_peak`` as changes (%), on the same dims.
    """
    out = 100.0 * (ds / ds.sel(omega=0.0) - 1.0)
    for k in ("M1", "M2"):
        out[f"{k}_peak"].attrs = {"long_name": rf"peak $|M_{k[1]}|$ change", "units": "%"}
    for name, coord in ds.coords.items():
        out[name].attrs = dict(coord.attrs)
    return out


def _drops(p: NDArray, axis: int) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """Steps along ``axis`` where ``p`` falls by more than REL_TOL, and the relative changes."""
    n = p.shape[axis]
    lo = np.take(p, np.arange(n - 1), axis=axis)
    hi = np.take(p, np.arange(1, n), axis=axis)
    scale = np.maximum(np.maximum(lo, hi), 1e-300)
    rel = (hi - lo) / scale
    return rel < -REL_TOL, rel


#: ``|omega|/omega0`` below which conclusions.md reports the largest change of the peaks.
SMALL_RATE = 0.1
#: How many times finer :func:`sampling_error` samples a period.
SAMPLING_FACTOR = 8


def _range(values: NDArray) -> tuple[float, float] | None:
    return (float(values.min()), float(values.max())) if values.size else None


def analyse(ds: xr.Dataset, thresholds: Sequence[Threshold] = (),
            sampling: float | None = None) -> Findings:
    """Test the paper's conclusions on a :func:`sweep` dataset (dims omega0, A1, A2, omega).

    The grid must hold the paper's amplitudes (A1 = 1 rad, A2 = 2 rad, each with a grid step
    above it) and rates (PAPER_RATES), as the default grid does. Only reductions of the peaks
    happen here (differences, ratios, counts, extrema). ``thresholds`` (from
    :func:`paper_thresholds`) and ``sampling`` (from :func:`sampling_error`) are stored as given.

    Parameters
    ----------
    ds : xarray.Dataset
        A :func:`sweep` dataset.
    thresholds : sequence of Threshold, optional
        From :func:`paper_thresholds`.
    sampling : float or None, optional
        From :func:`sampling_error`.

    Returns
    -------
    Findings
        The numbers of conclusions.md.
    """
    ds = ds.transpose("omega0", "A1", "A2", "omega")
    w0 = ds["omega0"].values
    a1 = ds["A1"].values
    a2 = ds["A2"].values
    w = ds["omega"].values
    grid = {"omega0": w0, "A1": a1, "A2": a2, "omega": w}
    f = Findings(grid=grid, samples=int(ds.attrs.get("samples_per_period", 0)),
                 designs=int(ds["M1_peak"].size), scaling_error=_scaling_error(ds),
                 thresholds=list(thresholds), sampling_error=sampling)
    ratio = np.abs(w)[None, :] / w0[:, None]  # (omega0, omega)
    regimes = {"fixed": w == 0, "co": w > 0, "counter": w < 0}
    off = ~np.isclose(a1[:, None], a2[None, :])  # (A1, A2): off the diagonal
    ratio_a = a2[None, :] / a1[:, None]
    for torque in ("M1", "M2"):
        p = ds[f"{torque}_peak"].values
        for along, axis in (("A1", 1), ("A2", 2)):
            drop, rel = _drops(p, axis)
            # coordinates of each step's upper end, and whether the step brings A1, A2 closer
            c1 = np.broadcast_to((a1[1:] if axis == 1 else a1)[None, :, None, None], drop.shape)
            c2 = np.broadcast_to((a2[1:] if axis == 2 else a2)[None, None, :, None], drop.shape)
            lo1 = np.broadcast_to((a1[:-1] if axis == 1 else a1)[None, :, None, None], drop.shape)
            lo2 = np.broadcast_to((a2[:-1] if axis == 2 else a2)[None, None, :, None], drop.shape)
            closer = np.abs(c2 - c1) < np.abs(lo2 - lo1) - 1e-12
            rat = np.broadcast_to(ratio[:, None, None, :], drop.shape)
            new = drop & ~drop[..., w == 0]  # drops where the fixed platform's step rises
            for regime, mask in regimes.items():
                d = drop[..., mask]
                r = rel[..., mask]
                f.amplitude.append(AmplitudeStat(
                    torque=torque, along=along, regime=regime, steps=int(d.size),
                    drops=int(d.sum()), closer=int((d & closer[..., mask]).sum()),
                    worst=float(r.min()) if r.size else 0.0,
                    A1_range=_range(c1[..., mask][d]), A2_range=_range(c2[..., mask][d]),
                    min_ratio=float(rat[..., mask][d].min()) if d.any() else None,
                    new_min_ratio=float(rat[..., mask][new[..., mask]].min())
                    if new[..., mask].any() else None,
                ))
        # the paper's ratio, A2 = 2 A1, both amplitudes growing together
        i1, i2 = _ratio_path(a1, a2)
        if i1.size >= 2:
            drop, rel = _drops(p[:, i1, i2, :], 1)
            f.ratio_path[torque] = (int(drop.size), int(drop.sum()), float(rel.min()))
        # one step up in either amplitude from the paper's (A1, A2), at the paper's rates
        j1 = int(np.flatnonzero(np.isclose(a1, PAPER["A1"]))[0])
        j2 = int(np.flatnonzero(np.isclose(a2, PAPER["A2"]))[0])
        f.paper_steps[torque] = []
        for x in PAPER_RATES:
            k = int(np.flatnonzero(np.isclose(w, x))[0])
            for i, y in enumerate(w0):
                here = p[i, j1, j2, k] * (1 - REL_TOL)
                for name, up in (("A1", p[i, j1 + 1, j2, k]), ("A2", p[i, j1, j2 + 1, k])):
                    if up < here:
                        f.paper_steps[torque].append((float(y), float(x), name))
        for sense, sel in (("co", w >= 0), ("counter", w <= 0)):
            order = np.argsort(np.abs(w[sel]))
            ws = np.abs(w[sel][order])
            q = p[..., sel][..., order]  # |omega| increasing from 0
            # a fall below the largest peak at any smaller |omega| breaks monotonicity
            drop = q < np.maximum.accumulate(q, axis=-1) * (1 - REL_TOL)
            change = q / q[..., :1] - 1.0
            below = change < -REL_TOL
            offd = np.broadcast_to(off[None], below.shape[:-1])
            dipping = below.any(-1) & offd
            last = np.where(below, ws, -np.inf).max(-1)  # last |omega| below the fixed value
            rec = (last / w0[:, None, None])[dipping]
            masked = np.where(offd[..., None], change, np.inf)
            ix = np.unravel_index(int(np.argmin(masked)), change.shape)
            ra = np.broadcast_to(ratio_a[None], offd.shape)
            f.rate.append(RateStat(
                torque=torque, sense=sense, combos=int(offd.sum()),
                monotone=int((~drop.any(-1) & offd).sum()), dipping=int(dipping.sum()),
                worst=float(masked.min()),
                worst_at=dict(omega0=float(w0[ix[0]]), A1=float(a1[ix[1]]), A2=float(a2[ix[2]]),
                              omega=float(ws[ix[3]]) * (1 if sense == "co" else -1)),
                recover=(float(rec.min()), float(np.median(rec)), float(rec.max()))
                if rec.size else None,
                unrecovered=int((below[..., -1] & offd).sum()),
                dip_ratio=_range(ra[dipping]),
                calm_ratio=_range(ra[offd & ~dipping]),
                end_change={float(x): (float(change[i, ..., -1][off].min()),
                                       float(change[i, ..., -1][off].max()))
                            for i, x in enumerate(w0)},
            ))
        small = np.broadcast_to(((ratio <= SMALL_RATE + 1e-12) & (w != 0))[:, None, None, :]
                                & off[None, :, :, None], p.shape)
        change = np.abs(p / p[..., w == 0] - 1.0)[small]
        f.small_rate[torque] = (float(np.median(change)), float(np.quantile(change, 0.9)),
                                float(change.max()))
        everywhere = np.abs(p / p[..., w == 0] - 1.0)
        ix = np.unravel_index(int(np.argmax(np.where(small, everywhere, -np.inf))), p.shape)
        f.small_rate_ratio[torque] = float(a2[ix[2]] / a1[ix[1]])
        if (~off).any():
            diagonal = float(everywhere[:, ~off, :].max())
            f.diagonal_change = max(diagonal, f.diagonal_change or 0.0)
    for x in w0:
        at = ds.sel(omega0=x, A1=PAPER["A1"], A2=PAPER["A2"])
        for rate in PAPER_RATES:
            row = dict(omega0=float(x), omega=rate)
            for torque in ("M1", "M2"):
                v = at[f"{torque}_peak"]
                row[torque] = float(v.sel(omega=rate))
                row[f"{torque}_change"] = float(v.sel(omega=rate) / v.sel(omega=0.0) - 1.0)
            f.paper_table.append(row)
    return f


@shared_doc(**_PAPER_DOC)
def paper_thresholds(arm: Arm, omega0: float, points: int = 801) -> list[Threshold]:
    """Where the peaks of the paper's motion sit below their fixed-platform values.

    On a fine grid ``|omega| <= omega0`` (one inverse_dynamics call over all the rates).

    Parameters
    ----------
    {omega0}
    points : int, optional
        Rates per sense of rotation, 0 included.

    Returns
    -------
    list of Threshold
        One per torque and sense.
    """
    w = np.linspace(-omega0, omega0, 2 * points - 1)
    w[points - 1] = 0.0
    law = paper_law(omega0)
    r = inverse_dynamics(arm, Platform.rotating(w), law,
                         np.linspace(0.0, float(law.period), SWEEP_SAMPLES))
    out = []
    for torque, m in (("M1", r.M1), ("M2", r.M2)):
        p = _peak(m)
        change = p / p[points - 1] - 1.0
        for sense, sel in (("co", w >= 0), ("counter", w <= 0)):
            ws, c = w[sel], change[sel]
            below = c < -REL_TOL
            k = int(np.argmin(c))
            out.append(Threshold(
                torque=torque, sense=sense,
                worst=float(min(c[k], 0.0)), worst_omega=float(ws[k]) if c[k] < 0 else 0.0,
                end_omega=float(np.abs(ws[below]).max()) if below.any() else None,
                step=float(w[1] - w[0]),
            ))
    return out


@shared_doc(**_PAPER_DOC)
def sampling_error(arm: Arm, omega0: float, samples: int = SWEEP_SAMPLES,
                   factor: int = SAMPLING_FACTOR) -> float:
    """How well a number of instants per period resolves a peak.

    The largest relative change of peak ``|M1|``, ``|M2|`` of the paper's motion on the
    platforms rotating at ±PAPER_RATES when the period is sampled ``factor`` times finer (the
    fine instants include the coarse ones).

    Parameters
    ----------
    {omega0}
    samples : int, optional
        Instants per period.
    factor : int, optional
        How many times finer the reference samples.

    Returns
    -------
    float
        The largest relative change (dimensionless).
    """
    w = np.array(sorted({*PAPER_RATES, *(-x for x in PAPER_RATES)}))
    law = paper_law(omega0)
    coarse = inverse_dynamics(arm, Platform.rotating(w), law,
                              np.linspace(0.0, float(law.period), samples))
    fine = inverse_dynamics(arm, Platform.rotating(w), law,
                            np.linspace(0.0, float(law.period), (samples - 1) * factor + 1))
    return float(max(np.max(np.abs(_peak(getattr(coarse, k)) / _peak(getattr(fine, k)) - 1.0))
                     for k in ("M1", "M2")))


def _first_rate(grid: dict[str, NDArray[np.float64]]) -> float:
    """The smallest nonzero |omega|/omega0 of the grid."""
    w = np.abs(grid["omega"])
    return float(w[w > 0].min() / grid["omega0"].max())


def _ratio_path(a1: NDArray, a2: NDArray) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Grid indices (i1, i2) with A2[i2] = 2 A1[i1]."""
    i1, i2 = [], []
    for i, x in enumerate(a1):
        j = np.flatnonzero(np.isclose(a2, 2 * x))
        if j.size:
            i1.append(i)
            i2.append(int(j[0]))
    return np.array(i1, dtype=np.intp), np.array(i2, dtype=np.intp)


def _scaling_error(ds: xr.Dataset) -> float:
    """Largest relative difference of peak/omega0^2 between omega0 values at equal omega/omega0."""
    w0 = ds["omega0"].values
    w = ds["omega"].values
    worst = 0.0
    for i in range(w0.size):
        for j in range(i + 1, w0.size):
            scale = w0[j] / w0[i]
            for kj, x in enumerate(w):
                ki = np.flatnonzero(np.isclose(w, x / scale, rtol=0, atol=1e-12))
                if not ki.size:
                    continue
                for torque in ("M1", "M2"):
                    v = ds[f"{torque}_peak"].values
                    a = v[i, :, :, ki[0]] / w0[i] ** 2
                    b = v[j, :, :, kj] / w0[j] ** 2
                    worst = max(worst, float(np.max(np.abs(a - b) / np.maximum(np.abs(a), 1e-300))))
    return worst
