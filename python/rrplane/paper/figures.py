"""The report's figures (Figs. 4-9), each drawn by a function of :mod:`rrplane.plot`.

Each function takes computed results and returns a matplotlib Figure; :func:`write_report`
saves them. Matplotlib and xarray are imported when a figure is drawn.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..dynamics.inverse import InverseResult
from ..model import JointStates
from .analysis import relative_to_fixed
from .cases import AMPLITUDE_PAIRS
from .presets import PAPER

if TYPE_CHECKING:  # pragma: no cover - typing only
    import xarray as xr

#: Figs. 4-6: file name, the quantities plotted, their name in the title.
MOTION_FIGURES: tuple[tuple[str, str, str], ...] = (
    ("fig4_angles.png", "angles", "angles"),
    ("fig5_rates.png", "rates", "angular rates"),
    ("fig6_accelerations.png", "accelerations", "angular accelerations"),
)


def motion_figures(states: Mapping[str, JointStates], t: NDArray,
                   subtitle: str) -> Iterator[tuple[str, Any]]:
    """Figs. 4-6, one at a time as ``(file name, figure)``: angles, rates, accelerations."""
    from .. import plot

    same = "the prescribed motion relative to the platform is the same in every case"
    for name, q, what in MOTION_FIGURES:
        n = name[3]
        yield name, plot.plot_motion(states, t, quantities=q,
                                     title=f"Fig. {n}: {what} ({subtitle})\n{same}")


def torques_figure(results: Mapping[str, InverseResult], subtitle: str) -> Any:
    """Fig. 7: the motor torques of each case."""
    from .. import plot

    return plot.plot_torques(results, title=f"Fig. 7: motor torques ({subtitle})")


def terms_figure(split: Mapping[str, InverseResult], subtitle: str) -> Any:
    """Fig. 8: the motor torques split into the platform-frame terms."""
    from .. import plot

    return plot.plot_torques(split, terms=True,
                             title=f"Fig. 8: motor torques split by effect ({subtitle})")


def conclusions_figure(ds: xr.Dataset, omega0: float, rates: Sequence[float]) -> Any:
    """Fig. 9: the change of the peaks from the fixed platform against the rate at the paper's
    amplitudes and the report's ``omega0``, on a linear scale (the changes at the paper's rates
    are fractions of a percent to a few percent), the paper's ``rates`` marked with their
    values."""
    from .. import plot

    rel = relative_to_fixed(ds).sel(omega0=omega0, A1=PAPER["A1"], A2=PAPER["A2"],
                                    method="nearest")
    marks = [r for r in rates if r != 0.0]
    return plot.plot_sweep(rel, x="omega", y=["M1_peak", "M2_peak"], hline=0.0, vline=0.0,
                           mark=marks, figsize=(7.0, 5.6),
                           title=f"Fig. 9: change of the peak torques from the fixed platform "
                                 f"against the platform rate, at the paper's amplitudes "
                                 f"(A1 = {PAPER['A1']:g} rad, A2 = {PAPER['A2']:g} rad) and "
                                 f"ω0 = {omega0:.4g} rad/s; dots: the paper's rates "
                                 f"{', '.join(f'{r:g}' for r in marks)} rad/s")


def conclusions_sweep_figure(ds: xr.Dataset, rates: Sequence[float]) -> Any:
    """Fig. 9b: the same change over every omega0 of the conclusions sweep, one column per
    (A1, A2) of AMPLITUDE_PAIRS, one line per omega0; a symmetric log scale, as the changes
    range from a fraction of a percent to a thousand percent. The paper's rates are dots
    without their values (four lines a panel would pile the values on each other; Fig. 9 and
    conclusions.md give them)."""
    import xarray as xr

    from .. import plot

    rel = relative_to_fixed(ds)
    a1s, a2s = zip(*AMPLITUDE_PAIRS)
    pairs = rel.sel(A1=xr.DataArray(list(a1s), dims="amplitudes"),
                    A2=xr.DataArray(list(a2s), dims="amplitudes"))
    for name in ("A1", "A2"):
        pairs[name].attrs = dict(ds[name].attrs)
    return plot.plot_sweep(pairs, x="omega", y=["M1_peak", "M2_peak"], hue="omega0",
                           col="amplitudes", hline=0.0, vline=0.0, yscale="symlog",
                           linthresh=1.0, mark=[r for r in rates if r != 0.0],
                           label_marks=False,
                           title="Fig. 9b: change of the peak torques from the fixed platform "
                                 "against the platform rate, over the whole sweep (symmetric "
                                 "log scale, linear within ±1 %; dots: the paper's rates, "
                                 "their values at the paper's amplitudes in Fig. 9 and "
                                 "conclusions.md)")


def amplitudes_figure(ds: xr.Dataset, omega0: float, rates: Sequence[float]) -> Any:
    """Fig. 10: the peak torques against A2 for a few A1 (one line each), on the fixed
    platform and the fastest of the paper's ``rates`` (one column each), at ``omega0``: the
    amplitude conclusion ("the torques grow with the amplitudes") and where it fails."""
    from .. import plot

    a1 = [v for v in (0.5, 1.0, 2.0, 3.0) if np.any(np.isclose(ds["A1"].values, v))]
    cut = ds.sel(omega0=omega0, method="nearest").sel(A1=a1, omega=[0.0, max(rates)])
    return plot.plot_sweep(cut, x="A2", y=["M1_peak", "M2_peak"], hue="A1", col="omega",
                           title=f"Fig. 10: peak torques against the amplitude A2, one line per "
                                 f"A1, on the fixed platform and at the paper's fastest rate "
                                 f"(ω0 = {omega0:.4g} rad/s)")
