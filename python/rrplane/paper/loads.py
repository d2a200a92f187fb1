"""The loads the paper's arm puts on its platform (docs/theory.md §12): loads.csv, loads.md and
fig11.

For each of the paper's cases (the fixed platform, the rotating platforms, the station) the
force at O, the torque about O, the drive's torque M0 and its angular impulse, with a statement
of what dominates each, every word chosen from the computed numbers. The loads come from
:func:`rrplane.inverse_dynamics` with ``loads=True`` (the Rust core); this module only reduces
(peaks, the trapezoid of M0 like the core's ``angular_impulse``) and formats.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..dynamics.inverse import TERM_NAMES, InverseResult, inverse_dynamics
from ..model import Arm, Cycloidal
from ..parameters import TERMS
from .cases import Case

#: Columns of loads.csv.
LOADS_HEADER: tuple[str, ...] = (
    "case", "omega", "F_peak", "Fx_peak", "Fy_peak", "Mz_peak", "M0_peak", "angular_impulse",
    "RFy_peak", "F_dominant", "F_dominant_share", "M0_dominant", "M0_dominant_share",
)
#: Two terms whose sum peaks below this fraction of each one's peak count as cancelling.
CANCEL = 1e-9
_LABEL = {t.name: t.label for t in TERMS}


def _peak(x: NDArray[np.float64]) -> float:
    return float(np.max(np.abs(x)))


def _dominant(parts: Mapping[str, NDArray[np.float64]],
              total: NDArray[np.float64]) -> tuple[str, float, list[tuple[str, str]]]:
    """The term whose peak is largest, after setting aside pairs of terms that cancel (their
    sum's peak below CANCEL of each), its peak over the total's, and the cancelling pairs.
    ``parts`` hold magnitudes over time (|F| of a term) or signed series (M0)."""
    peaks = {k: _peak(v) for k, v in parts.items() if _peak(v) > 0}
    order = sorted(peaks, key=peaks.get, reverse=True)  # type: ignore[arg-type]
    cancelled: list[tuple[str, str]] = []
    left = list(order)
    for i, a in enumerate(order):
        for b in order[i + 1:]:
            if a in left and b in left and parts[a].ndim == parts[b].ndim:
                s = _peak(parts[a] + parts[b])
                if s <= CANCEL * min(peaks[a], peaks[b]):
                    cancelled.append((a, b))
                    left.remove(a)
                    left.remove(b)
    if not left:
        return "", 0.0, cancelled
    top = left[0]
    scale = _peak(total)
    return top, peaks[top] / scale if scale > 0 else 0.0, cancelled


def load_results(arm: Arm, cases: Sequence[Case], law: Cycloidal,
                 t: NDArray[np.float64]) -> dict[str, InverseResult]:
    """The platform-frame results with loads of every case.

    Parameters
    ----------
    arm : Arm
        The paper's arm.
    cases : sequence of Case
        The platforms (:func:`paper_cases`).
    law : Cycloidal
        The paper's law.
    t : numpy.ndarray
        The sample times (s).

    Returns
    -------
    dict of str to InverseResult
        By case label, each with ``loads`` and its terms.
    """
    return {c.label: inverse_dynamics(arm, c.platform, law, t, frame="platform", loads=True)
            for c in cases}


def load_rows(cases: Sequence[Case], results: Mapping[str, InverseResult]) -> list[dict]:
    """The rows of loads.csv, one per case.

    Each row holds the peaks of the force's magnitude F (N), of ``abs(Fx)``, ``abs(Fy)``,
    ``abs(Mz)`` and ``abs(M0)`` (N m), the angular impulse int M0 dt (N m s, trapezoid), the
    peak of ``abs(R Fy)`` (the lever arm of the axis, N m) and the dominant term of the force
    and of M0 with its peak over the total's.

    Parameters
    ----------
    cases : sequence of Case
        The platforms.
    results : mapping of str to InverseResult
        :func:`load_results` of the cases, by case label.

    Returns
    -------
    list of dict
        One row per case, keyed by the CSV's column names.
    """
    rows = []
    for c in cases:
        lo = results[c.label].loads
        assert lo.terms is not None
        t = results[c.label].t
        radius = float(c.platform.radius)
        f_parts = {k: lo.terms[k].Fx + 1j * lo.terms[k].Fy for k in TERM_NAMES}
        f_top, f_share, _ = _dominant(f_parts, lo.F)
        m_top, m_share, _ = _dominant({k: lo.terms[k].M0 for k in TERM_NAMES}, lo.M0)
        rows.append(dict(
            case=c.key, omega=c.omega, F_peak=_peak(lo.F), Fx_peak=_peak(lo.Fx),
            Fy_peak=_peak(lo.Fy), Mz_peak=_peak(lo.Mz), M0_peak=_peak(lo.M0),
            angular_impulse=float(np.trapezoid(lo.M0, t)), RFy_peak=radius * _peak(lo.Fy),
            F_dominant=f_top, F_dominant_share=f_share, M0_dominant=m_top,
            M0_dominant_share=m_share,
        ))
    return rows


def _statement(c: Case, row: dict, result: InverseResult) -> str:
    """What dominates the loads of one case, in words chosen from the numbers."""
    lo = result.loads
    assert lo.terms is not None
    f_parts = {k: lo.terms[k].Fx + 1j * lo.terms[k].Fy for k in TERM_NAMES}
    _, _, cancelled = _dominant(f_parts, lo.F)
    words = []
    for a, b in cancelled:
        words.append(f"the {_LABEL[a]} and {_LABEL[b]} forces cancel (each peaks at "
                     f"{_peak(np.abs(f_parts[a])):.4g} N, their sum at "
                     f"{_peak(np.abs(f_parts[a] + f_parts[b])):.2g} N: the arm is weightless)")
    if row["F_dominant"]:
        words.append(f"the force at O is dominated by the {_LABEL[row['F_dominant']]} term "
                     f"(its peak is {100 * row['F_dominant_share']:.0f} % of the peak |F| = "
                     f"{row['F_peak']:.4g} N)")
    mz, rfy = row["Mz_peak"], row["RFy_peak"]
    if rfy > mz:
        words.append(f"M0 is dominated by the lever arm of the axis, R Fy (peak "
                     f"{rfy:.4g} N m against |Mz| = {mz:.4g} N m), so M0 follows the "
                     "tangential force at O")
    elif rfy == 0:
        words.append(f"the axis passes through O (R = 0), so M0 = -Mz: the drive holds the "
                     f"motor's reaction, peak {mz:.4g} N m")
    else:
        words.append(f"M0 is dominated by the torque about O (|Mz| peaks at {mz:.4g} N m, "
                     f"R Fy at {rfy:.4g} N m)")
    if row["M0_dominant"]:
        words.append(f"of the effects, {_LABEL[row['M0_dominant']]} dominates M0 "
                     f"({100 * row['M0_dominant_share']:.0f} % of its peak)")
    return f"- **{c.label}**: " + "; ".join(words) + "."


def loads_markdown(cases: Sequence[Case], rows: Sequence[dict],
                   results: Mapping[str, InverseResult], subtitle: str) -> str:
    """The page loads.md: the table of loads.csv and one computed statement per case.

    Parameters
    ----------
    cases : sequence of Case
        The platforms.
    rows : sequence of dict
        :func:`load_rows` of the cases.
    results : mapping of str to InverseResult
        :func:`load_results` of the cases, by case label.
    subtitle : str
        The arm and law's description in the page's first sentence.

    Returns
    -------
    str
        The Markdown page.
    """
    out = [
        "# Loads on the platform",
        "",
        f"The paper's arm and law ({subtitle}) on each of its platforms: the force the arm "
        "exerts on the platform at O (F, N), its torque about O (Mz, N m), the torque the "
        "platform's drive must supply about the rotation axis to keep the rate (M0, N m) and "
        "its angular impulse int M0 dt over the motion (N m s). docs/theory.md §12 defines "
        "them; on the station the axis is the Earth's centre. fig11_loads.png shows them "
        "against time (M0 in two panels: the station's is some 1e6 times the others).",
        "",
        "| case | ω (rad/s) | peak \\|F\\| (N) | peak \\|Mz\\| (N m) | peak \\|M0\\| (N m) | "
        "∫ M0 dt (N m s) |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(f"| {r['case']} | {r['omega']:.4g} | {r['F_peak']:.6g} | "
                   f"{r['Mz_peak']:.6g} | {r['M0_peak']:.6g} | {r['angular_impulse']:.6g} |")
    out += ["", "What dominates each case:", ""]
    out += [_statement(c, r, results[c.label]) for c, r in zip(cases, rows)]
    out.append("")
    return "\n".join(out)


def loads_figure(results: Mapping[str, InverseResult], subtitle: str) -> Any:
    """fig11: |F| at O, Mz and M0 against time, one line per case; M0 in two panels, the
    turntables' and the station's (its M0 is R Fy, some 1e6 times the others: on one scale
    it flattens them)."""
    from .. import plot

    return plot.plot_loads(results, ("F", "Mz", "M0"), apart=("M0",),
                           figsize=(8.0, 10.0),
                           title=f"Fig. 11: loads on the platform ({subtitle})")
