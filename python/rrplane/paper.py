"""The paper's numerical applications (section 3), its conclusions tested, and its errata.

:func:`write_report` produces everything ``rrplane paper --out DIR`` writes: the curves of the
paper's Figs. 4-7, the torque split into the platform-frame terms (fig8), the peak torques
(peaks.csv), the agreement of the two formulations (equivalence.csv), a parameter sweep that tests
the paper's two numerical conclusions (conclusions.md, fig9) and the numerical evidence for the
errata of docs/theory.md §11 (errata.md), with the size of the gravity gradient the paper neglects
on its station (errata.md, "Gravity gradient").

All dynamics come from :func:`rrplane.inverse_dynamics` and :meth:`rrplane.Cycloidal.states`
(the Rust core); this module only reduces (max |M|, differences of returned torques), formats
and plots. Matplotlib and xarray are imported only where they are needed.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from . import __version__
from ._io import atomic_open, write_text
from .dynamics import InverseResult, equivalence, inverse_dynamics
from .model import MU_EARTH, Arm, Cycloidal, JointStates, Platform

if TYPE_CHECKING:  # pragma: no cover - typing only
    import xarray as xr

__all__ = [
    "AMPLITUDE_PAIRS",
    "GEO_RADIUS",
    "OUTPUTS",
    "PAPER",
    "PAPER_RATES",
    "STATION_ALTITUDE",
    "Case",
    "Report",
    "equivalence_rows",
    "errata_evidence",
    "gradient_rows",
    "paper_arm",
    "paper_cases",
    "paper_law",
    "paper_times",
    "peak_rows",
    "sweep",
    "write_report",
]

#: The paper's numerical application (section 3). The paper does not print omega0; 2 pi rad/s
#: (a motion of one second) is rrplane's default.
PAPER: dict[str, float] = dict(
    A1=1.0, A2=2.0, l1=1.0, l2=1.0, m1=1.0, m2=1.0, omega0=2 * math.pi
)
#: Platform rates of the paper's cases (rad/s); 0 is the fixed platform.
PAPER_RATES: tuple[float, ...] = (0.0, 0.5, 1.0, 2.0)
#: Altitude of the paper's space station (m).
STATION_ALTITUDE = 400e3
#: Rate of the rotating platform whose torque terms fig8 shows (rad/s).
TERMS_OMEGA = 2.0
#: The sidereal day (s) and the geostationary radius (m): the circular orbit of that period.
SIDEREAL_DAY = 86164.0905
GEO_RADIUS = (MU_EARTH * (SIDEREAL_DAY / (2 * math.pi)) ** 2) ** (1 / 3)

#: The conclusions sweep: amplitudes (rad), platform rates (rad/s), omega0 as multiples of the
#: paper's, time samples per period, and the relative drop that counts as a decrease.
SWEEP_A1: NDArray[np.float64] = np.asarray(0.25 * np.arange(1, 13), dtype=np.float64)
SWEEP_A2: NDArray[np.float64] = np.asarray(0.25 * np.arange(1, 17), dtype=np.float64)
SWEEP_OMEGA: NDArray[np.float64] = np.asarray(0.125 * np.arange(-32, 33), dtype=np.float64)
SWEEP_OMEGA0_FACTORS: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0)
_SWEEP_OMEGA0: tuple[float, ...] = tuple(x * PAPER["omega0"] for x in SWEEP_OMEGA0_FACTORS)
SWEEP_SAMPLES = 801
REL_TOL = 1e-4
#: (A1, A2) pairs (rad) of fig9's columns.
AMPLITUDE_PAIRS: tuple[tuple[float, float], ...] = ((0.5, 1.0), (1.0, 2.0), (2.0, 4.0), (2.0, 1.0))

#: Every file write_report produces, in order.
OUTPUTS: tuple[str, ...] = (
    "fig4_angles.png",
    "fig5_rates.png",
    "fig6_accelerations.png",
    "fig7_torques.png",
    "fig8_terms.png",
    "peaks.csv",
    "equivalence.csv",
    "fig9_conclusions.png",
    "conclusions.md",
    "errata.md",
)
PEAKS_HEADER: tuple[str, ...] = ("case", "omega", "M1_peak", "M2_peak")
EQUIVALENCE_HEADER: tuple[str, ...] = (
    "case",
    "omega",
    "inertial_vs_platform_M1",
    "inertial_vs_platform_M2",
    "inertial_vs_platform_rel",
    "vs_rotating_same_omega_M1",
    "vs_rotating_same_omega_M2",
)


@dataclass(frozen=True)
class Case:
    """One platform case of the paper: ``key`` is fixed, rotating or station."""

    key: str
    label: str
    platform: Platform

    @property
    def omega(self) -> float:
        """The platform's rate (rad/s); the orbital rate for the station."""
        return float(self.platform.omega)


def paper_arm() -> Arm:
    """The paper's arm: two homogeneous bars, 1 m and 1 kg each."""
    return Arm(PAPER["l1"], PAPER["l2"], PAPER["m1"], PAPER["m2"])


def paper_law(omega0: float = PAPER["omega0"]) -> Cycloidal:
    """The paper's law (1)-(2) with A1 = 1 rad, A2 = 2 rad."""
    return Cycloidal(PAPER["A1"], PAPER["A2"], omega0)


def paper_times(law: Cycloidal, samples: int) -> NDArray[np.float64]:
    """``samples`` instants over one period of ``law``."""
    return np.linspace(0.0, float(law.period), samples)


def paper_cases(
    altitude: float = STATION_ALTITUDE, rates: Sequence[float] = PAPER_RATES
) -> list[Case]:
    """Fixed platform (rate 0), rotating platforms at the other ``rates``, the station."""
    cases = []
    for w in rates:
        if w == 0:
            cases.append(Case("fixed", "fixed (ω = 0)", Platform.fixed()))
        else:
            cases.append(Case("rotating", f"rotating, ω = {w:g} rad/s", Platform.rotating(w)))
    station = Platform.station(altitude)
    label = f"station {altitude / 1e3:g} km (ω = {float(station.omega):.3g} rad/s)"
    cases.append(Case("station", label, station))
    return cases


def _peak(m: NDArray[np.float64], axis: int = -1) -> Any:
    return np.max(np.abs(m), axis=axis)


def peak_rows(arm: Arm, cases: Sequence[Case], law: Cycloidal, t: NDArray) -> list[dict]:
    """peaks.csv: ``case, omega, M1_peak, M2_peak`` (max over t of |M|, N m) per case."""
    rows = []
    for c in cases:
        r = inverse_dynamics(arm, c.platform, law, t)
        rows.append(dict(case=c.key, omega=c.omega, M1_peak=float(_peak(r.M1)),
                         M2_peak=float(_peak(r.M2))))
    return rows


def equivalence_rows(arm: Arm, cases: Sequence[Case], law: Cycloidal, t: NDArray) -> list[dict]:
    """equivalence.csv, per case: the largest |inertial - platform-frame| torque differences
    (N m, and relative to the largest torque), and the largest |case - Platform.rotating(omega)|
    at the case's own rate (N m; for the station this is the weightlessness check, for the fixed
    platform a check against rotating(0); a rotating case is its own reference, so 0)."""
    rows = []
    for c in cases:
        e = equivalence(arm, c.platform, law, t)
        r = inverse_dynamics(arm, c.platform, law, t)
        ref = inverse_dynamics(arm, Platform.rotating(c.omega), law, t)
        rows.append(dict(
            case=c.key,
            omega=c.omega,
            inertial_vs_platform_M1=e.M1_max_abs,
            inertial_vs_platform_M2=e.M2_max_abs,
            inertial_vs_platform_rel=e.max_rel,
            vs_rotating_same_omega_M1=float(_peak(r.M1 - ref.M1)),
            vs_rotating_same_omega_M2=float(_peak(r.M2 - ref.M2)),
        ))
    return rows


def _write_csv(path: Path, header: Sequence[str], rows: Sequence[dict]) -> None:
    with atomic_open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in rows:
            w.writerow([repr(v) if isinstance(v, float) else v for v in (row[h] for h in header)])


def format_peaks(rows: Sequence[dict]) -> str:
    """The peak table as printed by ``rrplane paper``."""
    lines = [f"{'case':<10}{'omega (rad/s)':>16}{'M1_peak (N m)':>17}{'M2_peak (N m)':>17}"]
    for r in rows:
        lines.append(f"{r['case']:<10}{r['omega']:>16.6g}{r['M1_peak']:>17.6f}"
                     f"{r['M2_peak']:>17.6f}")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# the conclusions sweep


def sweep(
    arm: Arm,
    A1: NDArray[np.float64] = SWEEP_A1,  # noqa: N803 (the paper's symbol)
    A2: NDArray[np.float64] = SWEEP_A2,  # noqa: N803
    omega: NDArray[np.float64] = SWEEP_OMEGA,
    omega0: Sequence[float] = _SWEEP_OMEGA0,
    samples: int = SWEEP_SAMPLES,
) -> xr.Dataset:
    """Peak |M1|, |M2| of the law (1)-(2) on a rotating platform over a parameter grid.

    One :func:`rrplane.inverse_dynamics` call per ``omega0`` (the law's period depends on it,
    and the times are shared by a batch): inside it A1, A2 and the platform rate broadcast to
    the batch shape ``(A1, A2, omega)``, sampled at ``samples`` instants over one period.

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
    """Change of the peaks from their value on the fixed platform (omega = 0), in percent."""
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


@dataclass
class AmplitudeStat:
    """Decreases of one peak torque as one amplitude grows by a grid step, in one regime
    (``fixed``: omega = 0; ``co``: omega > 0; ``counter``: omega < 0)."""

    torque: str
    along: str
    regime: str
    steps: int
    drops: int
    closer: int  # drops whose step brings A1 and A2 closer together
    worst: float  # most negative relative change of a step
    A1_range: tuple[float, float] | None
    A2_range: tuple[float, float] | None
    min_ratio: float | None  # smallest |omega|/omega0 with a drop
    new_min_ratio: float | None  # the same, for steps that do not drop on the fixed platform

    @property
    def fraction(self) -> float:
        """Share of the steps that decrease."""
        return self.drops / self.steps if self.steps else 0.0


@dataclass
class RateStat:
    """How one peak torque changes as |omega| grows from 0, for one sense of rotation, over the
    (omega0, A1, A2) combinations off the diagonal A1 = A2 (where the platform has no effect)."""

    torque: str
    sense: str  # "co" (omega > 0) or "counter" (omega < 0)
    combos: int
    monotone: int  # combos that never decrease as |omega| grows
    dipping: int  # combos that fall below the fixed-platform value somewhere
    worst: float  # most negative peak/peak(0) - 1
    worst_at: dict[str, float]
    recover: tuple[float, float, float] | None  # min, median, max |omega|/omega0 ending the dips
    unrecovered: int  # dipping combos still below the fixed value at the grid's largest |omega|
    dip_ratio: tuple[float, float] | None  # range of A2/A1 of the dipping combos
    calm_ratio: tuple[float, float] | None  # range of A2/A1 of the others
    end_change: dict[float, tuple[float, float]]  # omega0 -> change range at the largest |omega|


@dataclass
class Threshold:
    """At the paper's amplitudes, on a fine grid of rates: where a peak torque sits below its
    fixed-platform value."""

    torque: str
    sense: str
    worst: float  # most negative change (0 if none)
    worst_omega: float
    end_omega: float | None  # |omega| beyond which the peak stays above the fixed value


@dataclass
class Findings:
    """Numbers of conclusions.md."""

    grid: dict[str, NDArray[np.float64]]
    samples: int
    designs: int
    scaling_error: float
    amplitude: list[AmplitudeStat] = field(default_factory=list)
    ratio_path: dict[str, tuple[int, int, float]] = field(default_factory=dict)
    paper_steps: dict[str, list[tuple[float, float, str]]] = field(default_factory=dict)
    rate: list[RateStat] = field(default_factory=list)
    paper_table: list[dict[str, float]] = field(default_factory=list)
    thresholds: list[Threshold] = field(default_factory=list)
    # |change| of the peaks for |omega|/omega0 <= SMALL_RATE: median, 90th percentile, max
    small_rate: dict[str, tuple[float, float, float]] = field(default_factory=dict)


#: |omega|/omega0 below which conclusions.md reports the largest change of the peaks.
SMALL_RATE = 0.1


def _range(values: NDArray) -> tuple[float, float] | None:
    return (float(values.min()), float(values.max())) if values.size else None


def analyse(ds: xr.Dataset, thresholds: Sequence[Threshold] = ()) -> Findings:
    """Test the paper's conclusions on a :func:`sweep` dataset (dims omega0, A1, A2, omega).

    The grid must hold the paper's amplitudes (A1 = 1 rad, A2 = 2 rad, each with a grid step
    above it) and rates (PAPER_RATES), as the default grid does. Only reductions of the peaks
    happen here (differences, ratios, counts, extrema).
    """
    ds = ds.transpose("omega0", "A1", "A2", "omega")
    w0 = ds["omega0"].values
    a1 = ds["A1"].values
    a2 = ds["A2"].values
    w = ds["omega"].values
    grid = {"omega0": w0, "A1": a1, "A2": a2, "omega": w}
    f = Findings(grid=grid, samples=int(ds.attrs.get("samples_per_period", 0)),
                 designs=int(ds["M1_peak"].size), scaling_error=_scaling_error(ds),
                 thresholds=list(thresholds))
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


def paper_thresholds(arm: Arm, omega0: float, points: int = 801) -> list[Threshold]:
    """Where the peaks of the paper's motion sit below their fixed-platform values, on a fine
    grid |omega| <= omega0 (one inverse_dynamics call over all the rates)."""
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
            ))
    return out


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


# --------------------------------------------------------------------------------------------
# errata evidence


def errata_evidence(arm: Arm, law: Cycloidal, t: NDArray, altitude: float) -> dict[str, Any]:
    """Numbers of errata.md, all from inverse_dynamics (platform frame, with terms).

    * D2 of (27): the printed D2 = m2 g_h l2 doubles bar 2's field force, which only enters
      the phi2 equation, so it adds the field's contribution to M2 once more, to M1 and to
      M2: dM1 = dM2 = terms['gravity'].M2. Cross-checked by a second route: the field term of
      an arm whose bar 2 has its centre at B (c2 = l2, so K2 = m2 l2 = printed D2 / g_h),
      minus the field term of the homogeneous arm. Linearity of the field term is checked
      with the station's field doubled.
    * A22 of (6), (11): reading A22 phi''_12 for A22 phi2'' changes Q2 (hence M1 and M2) by
      -A22 phi1''. The API gives A22 phi1'' as the M2 of an auxiliary state (angles and rates
      0, phi1'' = 0, phi2'' = the law's phi1''), where M2 = Q2 = A22 phi2''.
    * B2 of (30): with B2 = K2 R the origin and field terms cancel on the station.
    * Angles/motors: the generalized force of phi1 is Q1 = M1 - M2, not M1.
    """
    station = Platform.station(altitude)
    r = inverse_dynamics(arm, station, law, t, frame="platform")
    assert r.terms is not None
    g = (r.terms or {})["gravity"]
    o = (r.terms or {})["origin"]
    # route 1: bar 2's share of the field term, once more
    d1 = (g.M2, g.M2)
    # route 2: an arm whose bar 2 has K2 = m2 l2 (centre at B), same bar 1
    arm_b = Arm(arm.l1, arm.l2, arm.m1, arm.m2, c1=arm.c1, c2=arm.l2, J1=arm.J1, J2=arm.J2)
    gb = (inverse_dynamics(arm_b, station, law, t, frame="platform").terms or {})["gravity"]
    d2 = (gb.M1 - g.M1, gb.M2 - g.M2)
    # linearity: the same station with its field doubled
    doubled = Platform(station.omega, station.radius,
                       (2 * station.gravity[0], 2 * station.gravity[1]), kind="general")
    g2 = (inverse_dynamics(arm, doubled, law, t, frame="platform").terms or {})["gravity"]
    rotating = inverse_dynamics(arm, Platform.rotating(float(station.omega)), law, t)
    printed = (r.M1 + d1[0], r.M2 + d1[1])
    fixed = inverse_dynamics(arm, Platform.fixed(), law, t)
    st = law.states(t)
    zero = np.zeros_like(t)
    aux = inverse_dynamics(arm, Platform.fixed(),
                           JointStates(zero, zero, zero, zero, zero, st.ddphi1), t)
    return {
        "g_h": float(-station.gravity[0]),
        "omega_orbit": float(station.omega),
        "radius": float(station.radius),
        "M1_peak": float(_peak(r.M1)),
        "M2_peak": float(_peak(r.M2)),
        "d2_dM1": float(_peak(d1[0])),
        "d2_dM2": float(_peak(d1[1])),
        "d2_routes": float(max(_peak(d1[0] - d2[0]), _peak(d1[1] - d2[1]))),
        "d2_linearity": float(max(_peak(g2.M1 - 2 * g.M1), _peak(g2.M2 - 2 * g.M2))),
        "d2_printed_vs_rotating": float(max(_peak(printed[0] - rotating.M1),
                                            _peak(printed[1] - rotating.M2))),
        "d2_printed_M2_peak": float(_peak(printed[1])),
        "corrected_vs_rotating": float(max(_peak(r.M1 - rotating.M1), _peak(r.M2 - rotating.M2))),
        "origin_peak": (float(_peak(o.M1)), float(_peak(o.M2))),
        "gravity_peak": (float(_peak(g.M1)), float(_peak(g.M2))),
        "origin_plus_gravity": float(max(_peak(o.M1 + g.M1), _peak(o.M2 + g.M2))),
        "a22_dM": float(_peak(aux.M2)),
        "a22_aux_M1_minus_M2": float(_peak(aux.M1 - aux.M2)),
        "fixed_M1_peak": float(_peak(fixed.M1)),
        "fixed_M2_peak": float(_peak(fixed.M2)),
        "q1_peak": float(_peak(fixed.M1 - fixed.M2)),
        "q1_error": float(_peak(fixed.M2)),
        "equivalence_rel": float(equivalence(arm, station, law, t).max_rel),
        "gradient": gradient_rows(arm, law, t, altitude),
    }


def gradient_rows(arm: Arm, law: Cycloidal, t: NDArray, altitude: float) -> list[dict]:
    """The gravity gradient the paper neglects (section 2.3), at ``altitude`` and on the
    geostationary orbit: per orbit its peak contribution to M1 and M2 (``terms['gradient']`` of
    the station with the exact central field, platform frame), the peak |M1|, |M2| of that
    station, and the ratios of the two (``M1_ratio = M1_gradient / M1_peak``)."""
    rows = []
    for label, where in ((f"{altitude / 1e3:g} km", dict(altitude=altitude)),
                         ("geostationary", dict(radius=GEO_RADIUS))):
        station = Platform.station(**where, field="central")
        r = inverse_dynamics(arm, station, law, t, frame="platform")
        assert r.terms is not None
        g = r.terms["gradient"]
        row: dict[str, Any] = dict(orbit=label, radius=float(station.radius),
                                   omega=float(station.omega))
        for k in ("M1", "M2"):
            row[f"{k}_gradient"] = float(_peak(getattr(g, k)))
            row[f"{k}_peak"] = float(_peak(getattr(r, k)))
            row[f"{k}_ratio"] = row[f"{k}_gradient"] / row[f"{k}_peak"]
        rows.append(row)
    return rows


# --------------------------------------------------------------------------------------------
# markdown


def _pct(x: float) -> str:
    return f"{100 * x:+.2f} %"


def _share(n: int, total: int) -> str:
    return f"{n}/{total} ({100 * n / total:.1f} %)" if total else "0/0"


def _rng(r: tuple[float, float] | None, unit: str = "") -> str:
    if r is None:
        return "-"
    u = f" {unit}" if unit else ""
    return f"{r[0]:.3g}{u}" if r[0] == r[1] else f"{r[0]:.3g}-{r[1]:.3g}{u}"


def _and(items: Sequence[str]) -> str:
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


_REGIME = {
    "fixed": "fixed platform (ω = 0)",
    "co": "ω > 0 (with the arm)",
    "counter": "ω < 0 (against the arm)",
}


def conclusions_markdown(f: Findings, omega0: float, station: dict[str, float]) -> str:
    """conclusions.md from :func:`analyse`'s findings (every number is computed)."""
    g = f.grid
    wmax = float(np.abs(g["omega"]).max())
    w0s = ", ".join(f"{x:.4g}" for x in g["omega0"])
    amp = {(s.torque, s.along, s.regime): s for s in f.amplitude}
    rate = {(s.torque, s.sense): s for s in f.rate}
    thr = {(t.torque, t.sense): t for t in f.thresholds}
    out = [
        "# The paper's conclusions, tested",
        "",
        "Section 3 of Petre, Stroe, Craifaleanu (INCAS Bulletin 11(4), 2019) plots the motor "
        "torques of the arm for A1 = 1 rad, A2 = 2 rad and a few platform rates, and concludes "
        "that the torques grow with the amplitudes of the motion and \"generally\" with the "
        "platform's rate. This file tests both statements on a parameter sweep; it was "
        f"generated by `rrplane paper` (rrplane {__version__}), and fig9_conclusions.png shows "
        "a cut through the sweep.",
        "",
        "## Method",
        "",
        "- Arm and law: the paper's (l1 = l2 = 1 m, m1 = m2 = 1 kg, homogeneous bars; law "
        "(1)-(2)), on a rotating platform (hinge on the axis, no field).",
        f"- Grid: A1 = {g['A1'][0]:g}...{g['A1'][-1]:g} rad, A2 = {g['A2'][0]:g}..."
        f"{g['A2'][-1]:g} rad (steps of {g['A1'][1] - g['A1'][0]:g} rad), platform rate "
        f"ω = {g['omega'][0]:g}...{g['omega'][-1]:g} rad/s (steps of "
        f"{g['omega'][1] - g['omega'][0]:g} rad/s), ω0 = {w0s} rad/s "
        f"({', '.join(f'{x:g}' for x in SWEEP_OMEGA0_FACTORS)} times the report's "
        f"ω0 = {omega0:.4g} rad/s): {f.designs} designs. Both amplitudes are positive, so "
        "ω > 0 turns the platform with the arm's motion and ω < 0 against it; the paper's "
        "rates are all ≥ 0.",
        f"- Peak torque: the maximum over one period of |M1| or |M2|, sampled at {f.samples} "
        "instants (t in units of the law's period); one `inverse_dynamics` call per ω0 "
        "evaluates the whole A1 × A2 × ω grid.",
        f"- A change counts as a decrease when the peak falls by more than {100 * REL_TOL:g} % "
        "(the time sampling resolves a peak to about 1e-5). On the diagonal A1 = A2 the bars "
        "keep φ2 − φ1 = 0 and the platform has no effect at all (the transport and Coriolis "
        "terms carry sin(φ2 − φ1)); the statistics over ω leave the diagonal out.",
        "",
        "## Scaling: only ω/ω0 matters",
        "",
        "With t measured in periods, φ'' and φ'² scale as ω0², the Coriolis term as ω ω0 and "
        "the transport term as ω²: every torque is ω0² times a function of (A1, A2, ω/ω0). "
        "The sweep bears it out: at equal ω/ω0, peak/ω0² agrees between the ω0 values to "
        f"{f.scaling_error:.1e} (relative; the ω0 values differ by powers of two, so even the "
        "rounding scales). \"The platform's rate\" is thus only meaningful relative to the "
        f"law's frequency: at ω0 = {omega0:.4g} rad/s the paper's rates ω ≤ "
        f"{max(PAPER_RATES):g} rad/s are ω/ω0 ≤ {max(PAPER_RATES) / omega0:.3g}. The paper "
        "does not print ω0, so its figures cannot be matched quantitatively.",
        "",
        "## Conclusion 1: \"the torques grow with the amplitudes\"",
        "",
        "Grid steps (one amplitude raised by one step, all else fixed) where the peak "
        "decreases:",
        "",
        "| peak | raised | " + " | ".join(_REGIME[k] for k in ("fixed", "co", "counter"))
        + " | smallest \\|ω\\|/ω0 of a decrease the fixed platform does not have |",
        "|---|---|---|---|---|---|",
    ]
    for torque in ("M1", "M2"):
        for along in ("A1", "A2"):
            cells = [_share(amp[(torque, along, r)].drops, amp[(torque, along, r)].steps)
                     for r in ("fixed", "co", "counter")]
            maybe = [amp[(torque, along, r)].new_min_ratio for r in ("co", "counter")]
            ratios = [x for x in maybe if x is not None]
            first = f"{min(ratios):.3g}" if ratios else "none"
            out.append(f"| \\|{torque}\\| | {along} | " + " | ".join(cells) + f" | {first} |")
    out += ["", "Where it holds:", ""]
    fixed_ok = [f"peak |{t}| against {a}" for t in ("M1", "M2") for a in ("A1", "A2")
                if amp[(t, a, "fixed")].drops == 0]
    if fixed_ok:
        out.append(f"- On the fixed platform: {_and(fixed_ok)}, at every step of the grid.")
    for torque, (_, drops, _) in f.ratio_path.items():
        if drops == 0:
            out.append(f"- Along the paper's ratio A2 = 2 A1 (both amplitudes together), peak "
                       f"|{torque}| never decreases, for every ω and ω0 of the grid.")
    nsteps = 2 * len(PAPER_RATES) * g["omega0"].size
    exceptions = [(t, c) for t, cases in f.paper_steps.items() for c in cases]
    ok = [t for t, cases in f.paper_steps.items() if not cases]
    if ok:
        out.append(f"- From the paper's own amplitudes (1 rad, 2 rad), one step up in either "
                   f"amplitude raises peak {_and([f'|{t}|' for t in ok])} at each of the "
                   "paper's rates and every ω0 of the grid"
                   + (" (exceptions below)." if exceptions else "."))
    rot = [s for s in f.amplitude if s.regime != "fixed"]
    first_rate = _first_rate(g)
    for s in rot:
        if s.new_min_ratio is None and s.regime == "co":
            other = amp[(s.torque, s.along, "counter")]
            if other.new_min_ratio is None:
                out.append(f"- On rotating platforms, peak |{s.torque}| against {s.along} has "
                           "no decrease the fixed platform does not have.")
    late = [(s.torque, s.along, s.new_min_ratio) for s in rot
            if s.regime == "co" and s.new_min_ratio is not None]
    for torque, along, x in late:
        y = amp[(torque, along, "counter")].new_min_ratio
        x = min(x, y) if y is not None else x
        if x > first_rate * (1 + 1e-9):
            out.append(f"- On rotating platforms, peak |{torque}| against {along} keeps the "
                       f"fixed platform's behaviour while |ω|/ω0 < {x:.3g}.")
    out += ["", "Where it fails:", ""]
    for torque, (w0, x, name) in exceptions:
        passed = nsteps - sum(1 for e in exceptions if e[0] == torque)
        out.append(f"- From the paper's amplitudes, raising {name} by one step lowers peak "
                   f"|{torque}| at ω0 = {w0:.4g} rad/s, ω = {x:g} rad/s (ω/ω0 = {x / w0:.3g}); "
                   f"the paper's (A1, A2) pass {passed} of {nsteps} such tests for |{torque}|.")
    for torque, along, x in late:
        y = amp[(torque, along, "counter")].new_min_ratio
        x = min(x, y) if y is not None else x
        if x <= first_rate * (1 + 1e-9):
            out.append(f"- On rotating platforms, peak |{torque}| against {along} has decreases "
                       "the fixed platform does not have from the smallest rate of the grid on "
                       f"(|ω|/ω0 = {x:.3g}), next to the fixed platform's own.")
    for s in f.amplitude:
        if s.regime != "fixed" or not s.drops:
            continue
        out.append(
            f"- On the fixed platform, peak |{s.torque}| falls as {s.along} grows in "
            f"{_share(s.drops, s.steps)} of the steps, by up to {-100 * s.worst:.1f} % a step, "
            f"at A1 = {_rng(s.A1_range, 'rad')}, A2 = {_rng(s.A2_range, 'rad')}; "
            f"{s.closer} of these {s.drops} steps bring A1 and A2 closer."
            + (" There |M2| is dominated by the velocity coupling A12 sin(φ2 − φ1) φ1'², "
               "which shrinks with |φ2 − φ1|." if (s.torque, s.along) == ("M2", "A2") else ""))
    ndrop = sum(s.drops for s in rot)
    nclose = sum(s.closer for s in rot)
    nstep = sum(s.steps for s in rot)
    if ndrop:
        worst = min(rot, key=lambda s: s.worst)
        out.append(
            f"- On rotating platforms, {_share(ndrop, nstep)} of the steps decrease a peak "
            f"(by up to {-100 * worst.worst:.0f} % a step: peak |{worst.torque}| against "
            f"{worst.along}); {_share(nclose, ndrop)} of these decreases are steps that bring "
            "A1 and A2 closer, which shrinks the transport and Coriolis terms (they carry "
            "sin(φ2 − φ1)).")
    for torque, (steps, drops, path_worst) in f.ratio_path.items():
        if drops:
            out.append(f"- Along A2 = 2 A1, peak |{torque}| decreases in {_share(drops, steps)} "
                       f"of the steps (worst {_pct(path_worst)}).")
    out += [
        "",
        "## Conclusion 2: \"the torques grow generally with the platform's rate\"",
        "",
        "At the paper's amplitudes (A1 = 1 rad, A2 = 2 rad) and rates, for each ω0 (change "
        "relative to the fixed platform):",
        "",
        "| ω0 (rad/s) | ω (rad/s) | ω/ω0 | peak \\|M1\\| (N m) | change | peak \\|M2\\| (N m) "
        "| change |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in f.paper_table:
        out.append(f"| {row['omega0']:.4g} | {row['omega']:g} | "
                   f"{row['omega'] / row['omega0']:.3g} | {row['M1']:.4f} | "
                   f"{_pct(row['M1_change'])} | {row['M2']:.4f} | {_pct(row['M2_change'])} |")
    out.append("")
    if f.thresholds:
        out.append(f"On a finer grid of rates (|ω| ≤ ω0, steps of ω0/800) at the paper's "
                   f"amplitudes and ω0 = {omega0:.4g} rad/s:")
        out.append("")
        for t in f.thresholds:
            side = "with the arm (ω > 0)" if t.sense == "co" else "against the arm (ω < 0)"
            if t.end_omega is None:
                out.append(f"- peak |{t.torque}|, {side}: never below its fixed-platform value.")
            else:
                out.append(
                    f"- peak |{t.torque}|, {side}: below its fixed-platform value up to "
                    f"|ω| = {t.end_omega:.4g} rad/s (|ω|/ω0 = {t.end_omega / omega0:.3g}), "
                    f"lowest {_pct(t.worst)} at ω = {t.worst_omega:.4g} rad/s.")
        out.append("")
    out += [
        "Over the whole grid, as |ω| grows from 0 (one (A1, A2, ω0) combination per case, "
        "A1 ≠ A2):",
        "",
        "| peak | platform turning | grows monotonically | dips below the fixed value | "
        "A2/A1 of the dipping cases | of the others | largest dip | dips end by "
        "\\|ω\\|/ω0 (min / median / max) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for rs in f.rate:
        rec = "-" if rs.recover is None else " / ".join(f"{x:.3g}" for x in rs.recover)
        if rs.unrecovered:
            rec += f"; {rs.unrecovered} not ended by \\|ω\\| = {wmax:g} rad/s"
        at = rs.worst_at
        worst_text = (f"{_pct(rs.worst)} (A1 = {at['A1']:g}, A2 = {at['A2']:g}, ω0 = "
                      f"{at['omega0']:.4g}, ω = {at['omega']:g})" if rs.worst < -REL_TOL
                      else "none")
        out.append(f"| \\|{rs.torque}\\| | {_REGIME[rs.sense]} | "
                   f"{_share(rs.monotone, rs.combos)} | "
                   f"{_share(rs.dipping, rs.combos)} | {_rng(rs.dip_ratio)} | "
                   f"{_rng(rs.calm_ratio)} | {worst_text} | {rec} |")
    out.append("")
    out.append(
        f"For 0 < |ω|/ω0 ≤ {SMALL_RATE:g} (A1 ≠ A2) the peaks change from their fixed-platform "
        "values by (median / 90th percentile / largest) "
        + _and([f"{100 * v[0]:.2g} / {100 * v[1]:.2g} / {100 * v[2]:.3g} % (|{k}|)"
                for k, v in f.small_rate.items()])
        + "; the largest changes sit at extreme amplitude ratios (A2/A1 far from 1)."
        + f" At the grid's largest rate, |ω| = {wmax:g} rad/s, "
        "peak |M2| (with the arm) changes by "
        + _and([f"{_pct(lo)} to {_pct(hi)} for ω0 = {x:.4g}"
                for x, (lo, hi) in rate[("M2", "co")].end_change.items()]) + ".")
    out += [
        "",
        "## The station",
        "",
        f"The orbital rate at {station['altitude'] / 1e3:g} km is {station['omega']:.4g} rad/s, "
        f"ω/ω0 = {station['omega'] / omega0:.2g}: the station's torques differ from the fixed "
        f"platform's by at most {station['vs_fixed']:.2e} N m "
        f"({100 * station['vs_fixed_rel']:.1e} % of the largest torque). The field and the "
        "acceleration of O cancel (weightlessness; see errata.md), so the statements about "
        "ω are immaterial on the station.",
        "",
        "## Verdict",
        "",
    ]
    out += [f"- {b}" for b in _verdict(f, omega0, amp, rate, thr)]
    out.append("")
    return "\n".join(out)


def _verdict(
    f: Findings,
    omega0: float,
    amp: dict[tuple[str, str, str], AmplitudeStat],
    rate: dict[tuple[str, str], RateStat],
    thr: dict[tuple[str, str], Threshold],
) -> list[str]:
    """The verdict bullets, each from the numbers."""
    fixed_ok = [f"|{t}| against {a}" for t in ("M1", "M2") for a in ("A1", "A2")
                if amp[(t, a, "fixed")].drops == 0]
    fixed_bad = [amp[(t, a, "fixed")] for t in ("M1", "M2") for a in ("A1", "A2")
                 if amp[(t, a, "fixed")].drops]
    rot = [s for s in f.amplitude if s.regime != "fixed"]
    text = "*The torques grow with the amplitudes* holds on the fixed platform for peak "
    text += _and(fixed_ok) if fixed_ok else "no torque"
    if fixed_bad:
        text += "; it fails for " + _and([
            f"peak |{s.torque}| against {s.along} at A1 = {_rng(s.A1_range, 'rad')}, "
            f"A2 = {_rng(s.A2_range, 'rad')}" for s in fixed_bad])
    shares = [100 * s.fraction for s in rot]
    text += (f". On a rotating platform {min(shares):.0f}-{max(shares):.0f} % of the steps "
             "(depending on the torque, the amplitude and the sense of rotation) go the other "
             "way, mostly where the step brings A1 and A2 closer.")
    n_exc = sum(len(v) for v in f.paper_steps.values())
    n_all = 2 * len(PAPER_RATES) * f.grid["omega0"].size * len(f.paper_steps)
    text += (f" At the paper's own amplitudes and rates it holds in {n_all - n_exc} of "
             f"{n_all} one-step tests (both torques, every ω0)")
    if n_exc:
        least = min(w / y for cases in f.paper_steps.values() for y, w, _ in cases)
        text += f"; the exceptions occur only at ω/ω0 ≥ {least:.2g}"
    text += "."
    bullets = [text]
    co1, co2 = rate[("M1", "co")], rate[("M2", "co")]
    cn1, cn2 = rate[("M1", "counter")], rate[("M2", "counter")]
    text = (f"*The torques grow generally with the platform's rate* holds for the motor at A "
            f"when the platform turns with the arm (peak |M2| grows monotonically in "
            f"{_share(co2.monotone, co2.combos)} of the cases")
    text += (f"; the others dip by at most {-100 * co2.worst:.2f} %)" if co2.worst < -REL_TOL
             else ")")
    text += (f", but not for the motor at O: peak |M1| first falls below its fixed-platform "
             f"value in {_share(co1.dipping, co1.combos)} of the cases (by up to "
             f"{-100 * co1.worst:.1f} %)")
    if co1.recover:
        text += (f" and grows past it only beyond |ω|/ω0 ≈ {co1.recover[1]:.2g} (median; "
                 f"{co1.recover[0]:.2g}-{co1.recover[2]:.2g})")
    t1 = thr.get(("M1", "co"))
    if t1 is not None and t1.end_omega is not None:
        below = [x for x in PAPER_RATES if 0 < x <= t1.end_omega]
        text += (f". With the paper's amplitudes and ω0 = {omega0:.4g} rad/s, peak |M1| stays "
                 f"below the fixed-platform value up to ω = {t1.end_omega:.3g} rad/s")
        if below:
            text += (", i.e. at " + ("all" if len(below) == len(PAPER_RATES) - 1 else "some")
                     + " of the paper's rates (" + ", ".join(f"{x:g}" for x in below)
                     + " rad/s): the conclusion fails for M1 in the paper's own example")
    bullets.append(text + ".")
    bullets.append(
        f"Against the arm (ω < 0) the roles swap: peak |M2| dips in "
        f"{_share(cn2.dipping, cn2.combos)} of the cases, by up to {-100 * cn2.worst:.0f} %, "
        f"while peak |M1| grows monotonically in {_share(cn1.monotone, cn1.combos)}. The "
        "sense of rotation matters because the Coriolis term is odd in ω; the paper only "
        "looks at ω > 0.")
    med = max(v[0] for v in f.small_rate.values())
    bullets.append(
        "What holds on the whole grid: the rotating platform's effect on the peaks is set by "
        "ω/ω0 alone, it vanishes for A1 = A2, and its sign depends on the motor, on the sense of "
        f"rotation and on A2/A1; for |ω|/ω0 ≤ {SMALL_RATE:g} it is typically small (median "
        f"{100 * med:.2g} %) but can reach {100 * max(v[2] for v in f.small_rate.values()):.0f} "
        "% at extreme amplitude ratios.")
    return bullets


def errata_markdown(ev: dict[str, Any], omega0: float, altitude: float) -> str:
    """errata.md from :func:`errata_evidence`."""
    p = ev
    return "\n".join([
        "# Errata of the paper, with numerical evidence",
        "",
        f"Generated by `rrplane paper` (rrplane {__version__}) for the paper's arm and law "
        f"(A1 = 1 rad, A2 = 2 rad, ω0 = {omega0:.4g} rad/s, l = 1 m, m = 1 kg) and the station "
        f"at {altitude / 1e3:g} km (R = {p['radius']:.6g} m, orbital rate "
        f"{p['omega_orbit']:.6g} rad/s, g_h = {p['g_h']:.6g} m/s²). docs/theory.md §11 lists the "
        "corrections; rrplane's core follows the corrected forms. Every number below comes "
        "from `rrplane.inverse_dynamics` (the platform-frame terms); Python only takes "
        "differences and maxima of what it returns.",
        "",
        "## 1. (27): D2 = m2 g_h l2 / 2, not m2 g_h l2",
        "",
        "The centre of AB is at l2/2, so the field's generalized force on φ2 is "
        "−K2 g_h sin φ2 with K2 = m2 l2/2. The printed D2 = m2 g_h l2 doubles it. That force "
        "enters only the φ2 equation (Q2), and M2 = Q2, M1 = Q1 + Q2, so the printed D2 adds "
        "bar 2's field contribution once more to both motors: ΔM1 = ΔM2 = "
        "`terms['gravity'].M2` (the field term is linear in the field, and its M2 column is "
        "bar 2's share alone).",
        "",
        "What was computed (the API cannot double D2 alone, so the error is built from the term "
        "table):",
        "",
        f"- route 1, `terms['gravity'].M2` of the station: peak |ΔM1| = {p['d2_dM1']:.6f} N m, "
        f"peak |ΔM2| = {p['d2_dM2']:.6f} N m (= K2 g_h, as sin φ2 reaches 1 while φ2 runs to "
        "2 rad);",
        "- route 2, the field term of an arm whose bar 2 has its centre at B (c2 = l2, so "
        "K2 = m2 l2 = printed D2/g_h, bar 1 unchanged) minus that of the homogeneous arm: it "
        f"agrees with route 1 to {p['d2_routes']:.1e} N m;",
        f"- linearity: the station with its field doubled gives twice the field term, to "
        f"{p['d2_linearity']:.1e} N m.",
        "",
        f"The station's correct peaks are |M1| = {p['M1_peak']:.6f} N m, |M2| = "
        f"{p['M2_peak']:.6f} N m; the printed D2 would give peak |M2| = "
        f"{p['d2_printed_M2_peak']:.6f} N m, an error of {p['d2_dM2']:.4f} N m "
        f"({100 * p['d2_dM2'] / p['M2_peak']:.0f} % of the true peak |M2|, "
        f"{100 * p['d2_dM1'] / p['M1_peak']:.0f} % of |M1|). It also breaks the paper's own "
        "conclusion that (28) reduces to (11): the corrected station torques equal those of a "
        "platform rotating at the orbital rate to "
        f"{p['corrected_vs_rotating']:.1e} N m, the printed ones differ by "
        f"{p['d2_printed_vs_rotating']:.4f} N m.",
        "",
        "## 2. (30) is labelled B1; it defines B2 = m2 R l2 / 2",
        "",
        "B2 = K2 R is bar 2's coefficient of the origin's acceleration. With it, the origin "
        "and field terms cancel on the station (g_h = ω² R): their peaks are "
        f"{p['origin_peak'][0]:.4f} / {p['origin_peak'][1]:.4f} N m (origin, M1 / M2) and "
        f"{p['gravity_peak'][0]:.4f} / {p['gravity_peak'][1]:.4f} N m (field), their sum "
        f"is at most {p['origin_plus_gravity']:.1e} N m. The label has no numerical effect "
        "once read as B2.",
        "",
        "## 3. (6) and (11): A22 φ''12 reads A22 φ2''",
        "",
        "With absolute angles the mass-matrix entry A22 multiplies φ2''. Reading the relative "
        "acceleration φ2'' − φ1'' instead changes Q2 by −A22 φ1'', hence M1 and M2 by the "
        "same amount. The API gives A22 φ1'' as the M2 of an auxiliary joint state (angles "
        "and rates 0, φ1'' = 0, φ2'' = the law's φ1''), for which M2 = Q2 = A22 φ2'' (and "
        f"Q1 = M1 − M2 = A12 φ2'', peak {p['a22_aux_M1_minus_M2']:.4f} N m, not affected): "
        f"the misprint would cost {p['a22_dM']:.4f} N m on both motors, "
        f"{100 * p['a22_dM'] / p['fixed_M2_peak']:.0f} % of the fixed platform's peak |M2| "
        f"({p['fixed_M2_peak']:.4f} N m).",
        "",
        "## 4. (23): the second line is δ2 L*/δφ2",
        "",
        "A label; no numerical effect.",
        "",
        "## 5. Absolute angles; the motor at A acts on the relative angle",
        "",
        "φ1, φ2 are measured from the platform's x axis. By virtual work (5) the generalized "
        "forces are Q1 = M1 − M2, Q2 = M2. Taking the motor torque at O for Q1 would be wrong "
        f"by M2: on the fixed platform peak |M1| = {p['fixed_M1_peak']:.4f} N m while peak "
        f"|Q1| = {p['q1_peak']:.4f} N m, an error of up to {p['q1_error']:.4f} N m.",
        "",
        "## The two formulations",
        "",
        "The inertial-frame equations and the platform-frame equations with generalized "
        "inertial forces are separate code paths in the core; on the station they agree to "
        f"{p['equivalence_rel']:.1e} of the largest torque (equivalence.csv: every case) — the "
        "paper's \"the two methods lead to identical results\", measured.",
        "",
        *_gradient_section(p["gradient"]),
    ])


def _gradient_section(rows: Sequence[dict]) -> list[str]:
    """errata.md's section on the gravity gradient, from :func:`gradient_rows`."""
    out = [
        "## Gravity gradient (neglected in section 2.3)",
        "",
        "The paper's station field is uniform, g_h = μ/R² toward the Earth over the whole arm. "
        "The exact central field −μ r/|r|³ on every element of each bar "
        "(`Platform.station(..., gravity=\"central\")`) adds the gravity gradient: to leading "
        "order the tidal torques of Hill's frame, of order 3 ω² J. Its contribution to the "
        "motor torques over the paper's motion is `terms['gradient']` of that station "
        "(platform frame); peak |M| is the station's with the central field, and the ratio is "
        "peak |ΔM| / peak |M| per motor.",
        "",
        "| orbit | R (km) | ω (rad/s) | peak \\|ΔM1\\| (N m) | peak \\|ΔM2\\| (N m) | "
        "peak \\|M1\\| (N m) | peak \\|M2\\| (N m) | ratio M1 | ratio M2 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(f"| {r['orbit']} | {r['radius'] / 1e3:.6g} | {r['omega']:.4g} | "
                   f"{r['M1_gradient']:.3e} | {r['M2_gradient']:.3e} | {r['M1_peak']:.6f} | "
                   f"{r['M2_peak']:.6f} | {r['M1_ratio']:.2e} | {r['M2_ratio']:.2e} |")
    worst = max(max(r["M1_ratio"], r["M2_ratio"]) for r in rows)
    out += [
        "",
        f"The neglected term is at most {worst:.1e} of the torques here: for this arm and "
        "motion the paper's uniform field is an excellent approximation. The gradient scales "
        "like ω² = μ/R³ times the arm's inertia, so its share grows for slower motions (whose "
        "torques fall like ω0²) and for larger arms; unlike the uniform field it does not "
        "cancel against the acceleration of O.",
        "",
    ]
    return out


# --------------------------------------------------------------------------------------------
# the report


@dataclass
class Report:
    """What :func:`write_report` wrote: paths and the key numbers."""

    out: Path
    files: list[Path]
    peaks: list[dict]
    equivalence: list[dict]
    findings: Findings
    errata: dict[str, Any]


def write_report(
    out: str | Path,
    *,
    omega0: float = PAPER["omega0"],
    altitude: float = STATION_ALTITUDE,
    samples: int = 2001,
    dpi: float = 150,
    terms_omega: float = TERMS_OMEGA,
    echo: Callable[[str], None] = print,
) -> Report:
    """Write every file of ``rrplane paper`` into ``out`` (created if missing).

    Prints (through ``echo``) one progress line per file and the peak table. Needs
    matplotlib (with a backend chosen by the caller) and xarray.
    """
    from . import plot

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    arm = paper_arm()
    law = paper_law(omega0)
    t = paper_times(law, samples)
    cases = paper_cases(altitude)
    files: list[Path] = []

    def wrote(name: str) -> Path:
        path = out / name
        files.append(path)
        echo(f"wrote {path}")
        return path

    def figure(fig: Any, name: str) -> None:
        path = out / name
        plot.save(fig, path, dpi=dpi)
        wrote(name)

    states = {c.label: law.states(t) for c in cases}
    sub = f"A1 = 1 rad, A2 = 2 rad, ω0 = {omega0:.4g} rad/s"
    same = "the prescribed motion relative to the platform is the same in every case"
    for name, q, what in (("fig4_angles.png", "angles", "angles"),
                          ("fig5_rates.png", "rates", "angular rates"),
                          ("fig6_accelerations.png", "accelerations", "angular accelerations")):
        n = name[3]
        figure(plot.plot_motion(states, t, quantities=q,
                                title=f"Fig. {n}: {what} ({sub})\n{same}"), name)
    results: dict[str, InverseResult] = {
        c.label: inverse_dynamics(arm, c.platform, law, t) for c in cases
    }
    figure(plot.plot_torques(results, title=f"Fig. 7: motor torques ({sub})"),
           "fig7_torques.png")
    station = next(c for c in cases if c.key == "station")
    split = {
        f"rotating, ω = {terms_omega:g} rad/s": inverse_dynamics(
            arm, Platform.rotating(terms_omega), law, t, frame="platform"),
        f"station {altitude / 1e3:g} km": inverse_dynamics(
            arm, station.platform, law, t, frame="platform"),
    }
    figure(plot.plot_torques(split, terms=True,
                             title=f"Fig. 8: motor torques split by effect ({sub})"),
           "fig8_terms.png")

    peaks = peak_rows(arm, cases, law, t)
    _write_csv(out / "peaks.csv", PEAKS_HEADER, peaks)
    wrote("peaks.csv")
    echo(format_peaks(peaks))
    eq = equivalence_rows(arm, cases, law, t)
    _write_csv(out / "equivalence.csv", EQUIVALENCE_HEADER, eq)
    wrote("equivalence.csv")

    import xarray as xr

    ds = sweep(arm, omega0=tuple(k * omega0 for k in SWEEP_OMEGA0_FACTORS))
    findings = analyse(ds, paper_thresholds(arm, omega0))
    rel = relative_to_fixed(ds)
    a1s, a2s = zip(*AMPLITUDE_PAIRS)
    pairs = rel.sel(A1=xr.DataArray(list(a1s), dims="amplitudes"),
                    A2=xr.DataArray(list(a2s), dims="amplitudes"))
    for name in ("A1", "A2"):
        pairs[name].attrs = dict(ds[name].attrs)
    figure(plot.plot_sweep(pairs, x="omega", y=["M1_peak", "M2_peak"], hue="omega0",
                           col="amplitudes", hline=0.0, vline=0.0, yscale="symlog",
                           linthresh=1.0,
                           title="Fig. 9: change of the peak torques from the fixed platform "
                                 "against the platform rate\n(symmetric log scale, linear "
                                 "within ±1 %)"),
           "fig9_conclusions.png")
    fixed = results[cases[0].label]
    st = results[station.label]
    vs_fixed = float(max(_peak(st.M1 - fixed.M1), _peak(st.M2 - fixed.M2)))
    scale = float(max(_peak(fixed.M1), _peak(fixed.M2)))
    info = dict(altitude=altitude, omega=station.omega, vs_fixed=vs_fixed,
                vs_fixed_rel=vs_fixed / scale)
    write_text(out / "conclusions.md", conclusions_markdown(findings, omega0, info))
    wrote("conclusions.md")
    ev = errata_evidence(arm, law, t, altitude)
    write_text(out / "errata.md", errata_markdown(ev, omega0, altitude))
    wrote("errata.md")
    return Report(out=out, files=files, peaks=peaks, equivalence=eq, findings=findings,
                  errata=ev)
