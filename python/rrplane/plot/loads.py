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


@_styled
def plot_loads(
    result: Any,
    quantities: Sequence[str] = ("F", "Mz", "M0"),
    *,
    symlog: Sequence[str] = (),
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
    for q in (*quantities, *symlog):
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
    rows = list(quantities)
    labelled = len(series) > 1
    height = 2.3 * len(rows) + (0.5 if labelled else 0.0) + (0.3 if title else 0.0)
    fig, axes = _figure(len(rows), 1, figsize or (7.0, height), sharex=True)
    handles: list[Any] = []
    for k, (_, r) in enumerate(series):
        loads = r.loads  # raises a ParameterError naming loads=True when missing
        for i, q in enumerate(rows):
            (line,) = axes[i, 0].plot(r.t, np.asarray(getattr(loads, q)), **_style(k))
        handles.append(line)
    for i, q in enumerate(rows):
        axes[i, 0].set_ylabel(LOAD_PANELS[q])
        if q in symlog:
            axes[i, 0].set_yscale("symlog")
    axes[-1, 0].set_xlabel("t (s)")
    if labelled:
        _legend(fig, handles, [str(label) for label, _ in series], ncols=3)
    if title:
        _suptitle(fig, title)
    return fig
