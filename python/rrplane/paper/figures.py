"""The report's figures (Figs. 4-9), each drawn by a function of :mod:`rrplane.plot`.

Each function takes computed results and returns a matplotlib Figure; :func:`write_report`
saves them. Matplotlib and xarray are imported when a figure is drawn.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

from numpy.typing import NDArray

from ..dynamics import InverseResult
from ..model import JointStates
from .analysis import relative_to_fixed
from .cases import AMPLITUDE_PAIRS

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


def conclusions_figure(ds: xr.Dataset) -> Any:
    """Fig. 9: the change of the peaks from the fixed platform against the rate, one column per
    (A1, A2) of AMPLITUDE_PAIRS, one line per omega0 (a cut through the conclusions sweep)."""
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
                           linthresh=1.0,
                           title="Fig. 9: change of the peak torques from the fixed platform "
                                 "against the platform rate\n(symmetric log scale, linear "
                                 "within ±1 %)")
