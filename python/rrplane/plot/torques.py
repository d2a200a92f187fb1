"""Figures of the motor torques, optionally split into the platform-frame terms."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..dynamics import TERM_NAMES, InverseResult

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

from .style import (
    STYLE,
    TERM_COLORS,
    TERM_LABELS,
    _batch_index,
    _figure,
    _item_label,
    _legend,
    _named,
    _panel_title,
    _style,
    _styled,
)

# --------------------------------------------------------------------------------------------
# torques


def _results(result: Any) -> list[tuple[str | None, InverseResult]]:
    out = _named(result, "plot_torques")
    for _, r in out:
        if not isinstance(r, InverseResult):
            raise TypeError(
                f"plot_torques: expected rrplane.InverseResult, got {type(r).__name__}"
            )
    return out


def _stack(ax: Axes, t: NDArray[np.float64], parts: dict[str, NDArray[np.float64]]) -> None:
    """Signed stacked areas: positive parts stacked up from 0, negative parts down from 0."""
    up = np.zeros_like(t)
    down = np.zeros_like(t)
    for name, y in parts.items():
        pos = np.clip(y, 0.0, None)
        neg = np.clip(y, None, 0.0)
        color = TERM_COLORS[name]
        ax.fill_between(t, up, up + pos, color=color, alpha=0.75, linewidth=0)
        ax.fill_between(t, down, down + neg, color=color, alpha=0.75, linewidth=0)
        up = up + pos
        down = down + neg


@_styled
def plot_torques(
    result: Any,
    terms: bool = False,
    *,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """Motor torques M1 (at O) and M2 (at A) against time.

    Parameters
    ----------
    result:
        An :class:`rrplane.InverseResult` or a mapping ``{label: result}`` (one line per case;
        batch results draw one line per design).
    terms:
        Split each torque into the platform-frame contributions (relative, transport,
        Coriolis, Euler, origin, field), stacked: positive contributions above zero, negative
        ones below, the total as a black line. Needs results computed with
        ``frame="platform"``, each for a single design; one row per result. Terms that vanish
        in every result are left out.
    title:
        Figure title.
    figsize:
        Inches; default 7 wide, 2.6 per row (plus the legend).

    Returns
    -------
    matplotlib.figure.Figure
        One column per motor.
    """
    series = _results(result)
    if not terms:
        labelled = len(series) > 1 or any(r.shape[:-1] for _, r in series)
        height = 2.8 + (0.5 if labelled else 0.0) + (0.3 if title else 0.0)
        fig, axes = _figure(1, 2, figsize or (7.0, height), sharex=True)
        handles: list[Any] = []
        labels: list[str] = []
        k = 0
        for label, r in series:
            for index in _batch_index(r.shape[:-1]):
                for b, m in enumerate((r.M1, r.M2)):
                    (line,) = axes[0, b].plot(r.t, m[index], **_style(k))
                if labelled:
                    handles.append(line)
                    name = _item_label(label, index)
                    labels.append(name if name is not None else f"case {k + 1}")
                k += 1
        for b in range(2):
            axes[0, b].set_title(_panel_title(b))
            axes[0, b].set_ylabel(f"$M_{b + 1}$ (N m)")
            axes[0, b].set_xlabel("t (s)")
        _legend(fig, handles, labels)
    else:
        for label, r in series:
            where = f" ({label})" if label else ""
            if r.terms is None:
                raise ValueError(
                    f"plot_torques: terms=True needs a result computed with frame='platform'{where}"
                )
            if r.shape[:-1]:
                raise ValueError(
                    f"plot_torques: terms=True draws one design per row, got batch shape "
                    f"{r.shape[:-1]}{where}"
                )
        shown = [
            k for k in TERM_NAMES
            if any(np.any(getattr((r.terms or {})[k], m) != 0)
                   for _, r in series for m in ("M1", "M2"))
        ]
        import matplotlib.pyplot as plt

        height = 2.8 * len(series) + 0.5 + (0.3 if title else 0.0)
        fig = plt.figure(figsize=figsize or (7.0, height), layout="constrained")
        rows = fig.subfigures(len(series), 1, squeeze=False)[:, 0]
        for row, (label, r) in enumerate(series):
            axes = rows[row].subplots(1, 2, sharex=True, squeeze=False)
            if label:
                rows[row].suptitle(label)
            for b, key in enumerate(("M1", "M2")):
                ax = axes[0, b]
                _stack(ax, r.t, {k: getattr((r.terms or {})[k], key) for k in shown})
                ax.plot(r.t, getattr(r, key), color="black", linewidth=1.3)
                ax.axhline(0.0, color="0.3", linewidth=0.6)
                ax.set_ylabel(f"$M_{b + 1}$ (N m)")
                ax.set_title(_panel_title(b), fontsize=STYLE["xtick.labelsize"])
                ax.set_xlabel("t (s)")
        from matplotlib.lines import Line2D
        from matplotlib.patches import Patch

        handles = [Patch(color=TERM_COLORS[k], alpha=0.75) for k in shown]
        handles.append(Line2D([], [], color="black", linewidth=1.3))
        _legend(fig, handles, [TERM_LABELS[k] for k in shown] + ["total"], ncols=7)
    if title:
        fig.suptitle(title)
    return fig
