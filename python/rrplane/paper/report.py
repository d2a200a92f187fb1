""":func:`write_report`: every file ``rrplane paper --out DIR`` writes, and what it wrote."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._io import write_text
from ..dynamics.inverse import InverseResult, inverse_dynamics
from ..model import Platform
from . import figures, html
from .analysis import Findings, analyse, paper_thresholds, sampling_error, sweep
from .cases import (
    EQUIVALENCE_HEADER,
    PEAKS_HEADER,
    SWEEP_OMEGA0_FACTORS,
    TERMS_OMEGA,
    _peak,
    _write_csv,
    equivalence_rows,
    format_peaks,
    paper_cases,
    peak_rows,
)
from .conclusions import conclusions_markdown
from .errata import errata_evidence, errata_markdown
from .loads import LOADS_HEADER, load_results, load_rows, loads_figure, loads_markdown
from .presets import PAPER, PAPER_RATES, STATION_ALTITUDE, paper_arm, paper_law, paper_times

# --------------------------------------------------------------------------------------------
# the report


@dataclass
class Report:
    """What :func:`write_report` wrote: paths and the key numbers.

    Parameters
    ----------
    out : pathlib.Path
        The output directory.
    files : list of pathlib.Path
        The files written, in order.
    peaks : list of dict
        The rows of peaks.csv.
    equivalence : list of dict
        The rows of equivalence.csv.
    findings : Findings
        The numbers of conclusions.md.
    errata : dict of str to object
        The numbers of errata.md.
    loads : list of dict
        The rows of loads.csv.
    """

    out: Path
    files: list[Path]
    peaks: list[dict]
    equivalence: list[dict]
    findings: Findings
    errata: dict[str, Any]
    loads: list[dict]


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

    Parameters
    ----------
    out : str or pathlib.Path
        The output directory.
    omega0 : float, optional
        The law's frequency (rad/s).
    altitude : float, optional
        The station's altitude (m).
    samples : int, optional
        Time samples per period for the figures and tables.
    dpi : float, optional
        Figure resolution.
    terms_omega : float, optional
        Rate of the rotating platform whose terms fig8 shows (rad/s).
    echo : callable, optional
        Receives each progress line.

    Returns
    -------
    Report
        The paths written and the key numbers.
    """
    from .. import plot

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

    sub = f"A1 = {PAPER['A1']:g} rad, A2 = {PAPER['A2']:g} rad, ω0 = {omega0:.4g} rad/s"
    for name, fig in figures.motion_figures({c.label: law.states(t) for c in cases}, t, sub):
        figure(fig, name)
    results: dict[str, InverseResult] = {
        c.label: inverse_dynamics(arm, c.platform, law, t) for c in cases
    }
    figure(figures.torques_figure(results, sub), "fig7_torques.png")
    station = next(c for c in cases if c.key == "station")
    split = {
        f"rotating, ω = {terms_omega:g} rad/s": inverse_dynamics(
            arm, Platform.rotating(terms_omega), law, t, frame="platform"),
        f"station {altitude / 1e3:g} km": inverse_dynamics(
            arm, station.platform, law, t, frame="platform"),
    }
    figure(figures.terms_figure(split, sub), "fig8_terms.png")

    peaks = peak_rows(arm, cases, law, t)
    _write_csv(out / "peaks.csv", PEAKS_HEADER, peaks)
    wrote("peaks.csv")
    echo(format_peaks(peaks))
    eq = equivalence_rows(arm, cases, law, t)
    _write_csv(out / "equivalence.csv", EQUIVALENCE_HEADER, eq)
    wrote("equivalence.csv")

    ds = sweep(arm, omega0=tuple(k * omega0 for k in SWEEP_OMEGA0_FACTORS))
    findings = analyse(ds, paper_thresholds(arm, omega0), sampling_error(arm, omega0))
    figure(figures.conclusions_figure(ds, omega0, PAPER_RATES), "fig9_conclusions.png")
    figure(figures.conclusions_sweep_figure(ds, PAPER_RATES), "fig9b_conclusions_sweep.png")
    figure(figures.amplitudes_figure(ds, omega0, PAPER_RATES), "fig10_amplitudes.png")
    fixed = results[cases[0].label]
    st = results[station.label]
    vs_fixed = float(max(_peak(st.M1 - fixed.M1), _peak(st.M2 - fixed.M2)))
    scale = float(max(_peak(fixed.M1), _peak(fixed.M2)))
    ev = errata_evidence(arm, law, t, altitude)
    info = dict(altitude=altitude, omega=station.omega, vs_fixed=vs_fixed,
                vs_fixed_rel=vs_fixed / scale, origin_plus_gravity=ev["origin_plus_gravity"],
                field_peak=max(ev["gravity_peak"]))
    write_text(out / "conclusions.md", conclusions_markdown(findings, omega0, info))
    wrote("conclusions.md")
    write_text(out / "errata.md", errata_markdown(ev, omega0, altitude))
    wrote("errata.md")

    loaded = load_results(arm, cases, law, t)
    figure(loads_figure(loaded, sub), "fig11_loads.png")
    loads = load_rows(cases, loaded)
    _write_csv(out / "loads.csv", LOADS_HEADER, loads)
    wrote("loads.csv")
    write_text(out / "loads.md", loads_markdown(cases, loads, loaded, sub))
    wrote("loads.md")
    params = {
        "arm": (f"l1 = {arm.l1:g} m, l2 = {arm.l2:g} m, m1 = {arm.m1:g} kg, m2 = {arm.m2:g} kg "
                "(homogeneous bars)"),
        "law": (f"cycloidal (1)-(2): A1 = {PAPER['A1']:g} rad, A2 = {PAPER['A2']:g} rad, "
                f"ω0 = {omega0:.6g} rad/s (period {float(law.period):.6g} s)"),
        "samples": f"{samples} instants over one period",
        "platforms": "; ".join(c.label for c in cases),
        "station": f"altitude {altitude / 1e3:g} km, uniform field g_h (gradient neglected)",
        "terms (fig. 8)": f"rotating at ω = {terms_omega:g} rad/s and the station",
    }
    html.write_index(out, list(files), params)
    wrote("index.html")
    return Report(out=out, files=files, peaks=peaks, equivalence=eq, findings=findings,
                  errata=ev, loads=loads)
