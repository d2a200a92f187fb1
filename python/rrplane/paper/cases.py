"""The paper's cases (section 3): platforms, peak torques, agreement of the formulations.

The paper's arm, law and rates are :mod:`rrplane.presets`; this module builds the cases and the
rows of peaks.csv and equivalence.csv, and names the report's files and the sweep's grid.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._io import atomic_open
from .._params import shared_doc
from ..dynamics.inverse import equivalence, inverse_dynamics
from ..model import Arm, Cycloidal, Platform
from .presets import _PAPER_DOC, PAPER_RATES, STATION_ALTITUDE, paper_platforms

#: Rate of the rotating platform whose torque terms fig8 shows (rad/s).
TERMS_OMEGA = 2.0


#: The conclusions sweep: amplitudes (rad), platform rates (rad/s), omega0 as multiples of the
#: paper's, time samples per period, and the relative drop that counts as a decrease.
SWEEP_A1: NDArray[np.float64] = np.asarray(0.25 * np.arange(1, 13), dtype=np.float64)
#: The conclusions sweep's amplitudes A2 (rad).
SWEEP_A2: NDArray[np.float64] = np.asarray(0.25 * np.arange(1, 17), dtype=np.float64)
#: The conclusions sweep's platform rates (rad/s).
SWEEP_OMEGA: NDArray[np.float64] = np.asarray(0.125 * np.arange(-32, 33), dtype=np.float64)
#: The conclusions sweep's law frequencies, as multiples of the paper's omega0.
SWEEP_OMEGA0_FACTORS: tuple[float, ...] = (0.25, 0.5, 1.0, 2.0)
#: Time samples per period in the conclusions sweep.
SWEEP_SAMPLES = 801
#: The relative drop of a peak torque that counts as a decrease in the conclusions.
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
    "fig9b_conclusions_sweep.png",
    "fig10_amplitudes.png",
    "conclusions.md",
    "errata.md",
    "fig11_loads.png",
    "loads.csv",
    "loads.md",
    "index.html",
)
#: Columns of peaks.csv (units in the written header).
PEAKS_HEADER: tuple[str, ...] = ("case", "omega", "M1_peak", "M2_peak")
#: Columns of equivalence.csv (units in the written header).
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
    """One platform case of the paper.

    Parameters
    ----------
    key : str
        ``"fixed"``, ``"rotating"`` or ``"station"``.
    label : str
        Its label in figures.
    platform : Platform
        The platform.
    """

    key: str
    label: str
    platform: Platform

    @property
    def omega(self) -> float:
        """The platform's rate (rad/s); the orbital rate for the station."""
        return float(self.platform.omega)


@shared_doc(**_PAPER_DOC)
def paper_cases(
    altitude: float = STATION_ALTITUDE, rates: Sequence[float] = PAPER_RATES
) -> list[Case]:
    """The paper's cases: the fixed platform, rotating platforms at the other rates, the station.

    {platforms}

    Returns
    -------
    list of Case
        The cases, in order.
    """
    labels = {"fixed": lambda p: "fixed (ω = 0)",
              "rotating": lambda p: f"rotating, ω = {float(p.omega):g} rad/s",
              "station": lambda p: (f"station {altitude / 1e3:g} km "
                                    f"(ω = {float(p.omega):.3g} rad/s)")}
    return [Case(kind, labels[kind](p), p) for kind, p in paper_platforms(altitude, rates)]


def _peak(m: NDArray[np.float64], axis: int = -1) -> Any:
    return np.max(np.abs(m), axis=axis)


@shared_doc(**_PAPER_DOC)
def peak_rows(arm: Arm, cases: Sequence[Case], law: Cycloidal, t: NDArray) -> list[dict]:
    """The rows of peaks.csv: ``case, omega, M1_peak, M2_peak`` per case.

    {rows}

    Returns
    -------
    list of dict
        One row per case; the peaks are ``max over t of |M|`` (N m), omega in rad/s.
    """
    rows = []
    for c in cases:
        r = inverse_dynamics(arm, c.platform, law, t)
        rows.append(dict(case=c.key, omega=c.omega, M1_peak=float(_peak(r.M1)),
                         M2_peak=float(_peak(r.M2))))
    return rows


@shared_doc(**_PAPER_DOC)
def equivalence_rows(arm: Arm, cases: Sequence[Case], law: Cycloidal, t: NDArray) -> list[dict]:
    """The rows of equivalence.csv, one per case.

    The largest ``|inertial - platform-frame|`` torque differences (N m, and relative to the
    largest torque), and the largest ``|case - Platform.rotating(omega)|`` at the case's own
    rate (N m; for the station this is the weightlessness check, for the fixed platform a
    check against rotating(0); a rotating case is its own reference, so 0).

    {rows}

    Returns
    -------
    list of dict
        One row per case, keyed by :data:`EQUIVALENCE_HEADER`.
    """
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


#: Units of the report's CSV columns: each header is written ``name (units)``.
COLUMN_UNITS: dict[str, str] = {
    "omega": "rad/s",
    "M1_peak": "N m",
    "M2_peak": "N m",
    "inertial_vs_platform_M1": "N m",
    "inertial_vs_platform_M2": "N m",
    "inertial_vs_platform_rel": "1",
    "vs_rotating_same_omega_M1": "N m",
    "vs_rotating_same_omega_M2": "N m",
    "F_peak": "N",
    "Fx_peak": "N",
    "Fy_peak": "N",
    "Mz_peak": "N m",
    "M0_peak": "N m",
    "RFy_peak": "N m",
    "angular_impulse": "N m s",
    "F_dominant_share": "1",
    "M0_dominant_share": "1",
}


def csv_header(names: Sequence[str]) -> list[str]:
    """The CSV header of ``names``: ``name (units)`` where the column has units."""
    return [f"{h} ({COLUMN_UNITS[h]})" if h in COLUMN_UNITS else h for h in names]


def _write_csv(path: Path, header: Sequence[str], rows: Sequence[dict]) -> None:
    with atomic_open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(csv_header(header))
        for row in rows:
            # full precision (repr reads back exactly); a negative zero is written as 0.0
            w.writerow([repr(v + 0.0) if isinstance(v, float) else v
                        for v in (row[h] for h in header)])


def format_peaks(rows: Sequence[dict]) -> str:
    """The peak table as printed by ``rrplane paper``.

    Parameters
    ----------
    rows : sequence of dict
        From :func:`peak_rows`.

    Returns
    -------
    str
        The table, one case a line.
    """
    lines = [f"{'case':<10}{'omega (rad/s)':>16}{'M1_peak (N m)':>17}{'M2_peak (N m)':>17}"]
    for r in rows:
        lines.append(f"{r['case']:<10}{r['omega']:>16.6g}{r['M1_peak']:>17.6f}"
                     f"{r['M2_peak']:>17.6f}")
    return "\n".join(lines)
