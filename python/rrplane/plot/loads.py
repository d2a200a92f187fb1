"""Figures of the loads the arm puts on its platform (:func:`plot_loads`)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..dynamics.inverse import InverseResult
from ..errors import ParameterError
from .style import _figure, _legend, _named, _style, _styled, _suptitle

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

#: What :func:`plot_loads` can draw: attribute of ``result.loads``, axis label.
LOAD_PANELS: dict[str, str] = {
    "F": "|F| at O (N)",
    "Fx": "$F_x$ at O (N)",
    "Fy": "$F_y$ at O (N)",
    "Mz": "$M_z$ about O (N m)",
    "M0": "$M_0$, drive about the axis (N m)",
}


#: Two groups of cases whose peaks differ by more than this factor go to separate panels.
APART = 100.0


def _rows(q: str, values: list[Any], names: list[str], apart: bool) -> list[
        tuple[str, list[int], str]]:
    """The panels of quantity ``q``: one with every case, or (``apart``) the cases below and
    above the widest gap of their peaks, when that gap exceeds :data:`APART`."""
    every = list(range(len(values)))
    peaks = np.array([float(np.max(np.abs(v))) for v in values])
    order = np.argsort(peaks)
    if not apart or len(values) < 2 or peaks[order[0]] <= 0:
        return [(q, every, "")]
    gaps = peaks[order[1:]] / peaks[order[:-1]]
    cut = int(np.argmax(gaps))
    if gaps[cut] <= APART:
        return [(q, every, "")]
    small = sorted(int(i) for i in order[:cut + 1])
    large = sorted(int(i) for i in order[cut + 1:])
    ratio = peaks[order[cut + 1]] / peaks[order[cut]]
    return [(q, small, f"{q}: {', '.join(names[i] for i in small)}"),
            (q, large, f"{q}: {', '.join(names[i] for i in large)} (peak {ratio:.2g} times "
                       "larger: its own panel)")]


@_styled
def plot_loads(
    result: Any,
    quantities: Sequence[str] = ("F", "Mz", "M0"),
    *,
    symlog: Sequence[str] = (),
    apart: Sequence[str] = (),
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """The loads on the platform against time, one row per quantity, one line per case.

    Parameters
    ----------
    result : InverseResult or mapping of str to InverseResult
        Results computed with ``loads=True``, each for a single design.
    quantities : sequence of str
        Rows, from ``F`` (magnitude of the force at O), ``Fx``, ``Fy`` (N), ``Mz`` and ``M0``
        (N m).
    symlog : sequence of str
        Quantities drawn on a symmetric log scale (e.g. a station's ``M0``, some 1e6 times a
        turntable's).
    apart : sequence of str
        Quantities drawn in two panels when the cases' peaks differ by more than
        :data:`APART` across a gap (a station's ``M0`` against a turntable's): the smaller
        cases in one, the larger below, each on a linear scale where every curve is readable.
    title : str, optional
        Figure title.
    figsize : (float, float), optional
        Inches; default 7 wide, 2.3 per row.

    Returns
    -------
    matplotlib.figure.Figure
        One row per quantity, the cases' curves against time.
    """
    series = _named(result, "plot_loads")
    for q in (*quantities, *symlog, *apart):
        if q not in LOAD_PANELS:
            raise ParameterError(f"plot_loads: quantity {q!r}; expected one of "
                                 f"{', '.join(LOAD_PANELS)}")
    for label, r in series:
        if not isinstance(r, InverseResult):
            raise ParameterError(f"plot_loads: expected rrplane.InverseResult, got "
                                 f"{type(r).__name__}")
        if r.shape[:-1]:
            raise ParameterError(f"plot_loads: one design per result, got batch shape "
                                 f"{r.shape[:-1]}" + (f" ({label})" if label else ""))
    rows: list[tuple[str, list[int], str]] = []  # (quantity, cases drawn, panel title)
    for q in quantities:
        rows += _rows(q, [np.asarray(getattr(r.loads, q)) for _, r in series],
                      [str(label) for label, _ in series], q in apart)
    labelled = len(series) > 1
    height = 2.3 * len(rows) + (0.5 if labelled else 0.0) + (0.3 if title else 0.0)
    fig, axes = _figure(len(rows), 1, figsize or (7.0, height), sharex=True)
    first: dict[int, Any] = {}  # case -> its first line (the legend's handle)
    for k, (_, r) in enumerate(series):
        loads = r.loads  # raises a ParameterError naming loads=True when missing
        for i, (q, members, _) in enumerate(rows):
            if k in members:
                (line,) = axes[i, 0].plot(r.t, np.asarray(getattr(loads, q)), **_style(k))
                first.setdefault(k, line)
    for i, (q, _, heading) in enumerate(rows):
        axes[i, 0].set_ylabel(LOAD_PANELS[q])
        if heading:
            axes[i, 0].set_title(heading)
        if q in symlog:
            axes[i, 0].set_yscale("symlog")
    axes[-1, 0].set_xlabel("t (s)")
    handles = [first[k] for k in sorted(first)]
    if labelled:
        _legend(fig, handles, [str(label) for label, _ in series], ncols=3)
    if title:
        _suptitle(fig, title)
    return fig
