"""The paper's numerical applications (section 3), its conclusions tested, and its errata.

:func:`write_report` produces everything ``rrplane paper --out DIR`` writes: the curves of the
paper's Figs. 4-7, the torque split into the platform-frame terms (fig8), the peak torques
(peaks.csv), the agreement of the two formulations (equivalence.csv), a parameter sweep that tests
the paper's two numerical conclusions (conclusions.md, fig9) and the numerical evidence for the
errata of docs/theory.md §11 (errata.md), with the size of the gravity gradient the paper neglects
on its station (errata.md, "Gravity gradient"), and the loads the arm puts on each platform
(fig10, loads.csv, loads.md; docs/theory.md §12).

All dynamics come from :func:`rrplane.inverse_dynamics` and :meth:`rrplane.Cycloidal.states`
(the Rust core); this package only reduces (``max |M|``, differences of returned torques), formats
and plots. Matplotlib and xarray are imported only where they are needed.

Modules: :mod:`~rrplane.paper.cases` (the cases, peaks.csv, equivalence.csv),
:mod:`~rrplane.paper.analysis` (the conclusions sweep and its analysis),
:mod:`~rrplane.paper.findings` (what it found, :class:`Findings`),
:mod:`~rrplane.paper.conclusions` (conclusions.md), :mod:`~rrplane.paper.errata` (errata.md and
its evidence), :mod:`~rrplane.paper.figures` (the figures, drawn by :mod:`rrplane.plot`),
:mod:`~rrplane.paper.loads` (the loads on the platform), :mod:`~rrplane.paper.report`
(:func:`write_report`).
The paper's parameters are :mod:`rrplane.presets`.
"""

from .analysis import (
    SMALL_RATE,
    AmplitudeStat,
    Findings,
    RateStat,
    Threshold,
    analyse,
    paper_thresholds,
    relative_to_fixed,
    sampling_error,
    sweep,
)
from .cases import (
    AMPLITUDE_PAIRS,
    EQUIVALENCE_HEADER,
    OUTPUTS,
    PEAKS_HEADER,
    REL_TOL,
    SWEEP_A1,
    SWEEP_A2,
    SWEEP_OMEGA,
    SWEEP_OMEGA0_FACTORS,
    SWEEP_SAMPLES,
    TERMS_OMEGA,
    Case,
    equivalence_rows,
    format_peaks,
    paper_cases,
    peak_rows,
)
from .conclusions import conclusions_markdown
from .errata import errata_evidence, errata_markdown, gradient_rows
from .loads import LOADS_HEADER, load_results, load_rows, loads_markdown
from .presets import (
    GEO_RADIUS,
    PAPER,
    PAPER_RATES,
    SIDEREAL_DAY,
    STATION_ALTITUDE,
    paper_arm,
    paper_law,
    paper_times,
)
from .report import Report, write_report

__all__ = [
    "AMPLITUDE_PAIRS",
    "EQUIVALENCE_HEADER",
    "GEO_RADIUS",
    "LOADS_HEADER",
    "OUTPUTS",
    "PAPER",
    "PAPER_RATES",
    "PEAKS_HEADER",
    "REL_TOL",
    "SIDEREAL_DAY",
    "SMALL_RATE",
    "STATION_ALTITUDE",
    "SWEEP_A1",
    "SWEEP_A2",
    "SWEEP_OMEGA",
    "SWEEP_OMEGA0_FACTORS",
    "SWEEP_SAMPLES",
    "TERMS_OMEGA",
    "AmplitudeStat",
    "Case",
    "Findings",
    "RateStat",
    "Report",
    "Threshold",
    "analyse",
    "sampling_error",
    "conclusions_markdown",
    "equivalence_rows",
    "errata_evidence",
    "errata_markdown",
    "format_peaks",
    "gradient_rows",
    "load_results",
    "load_rows",
    "loads_markdown",
    "paper_arm",
    "paper_cases",
    "paper_law",
    "paper_thresholds",
    "paper_times",
    "peak_rows",
    "relative_to_fixed",
    "sweep",
    "write_report",
]
