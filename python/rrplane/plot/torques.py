"""Figures of the motor torques, optionally split into the platform-frame terms."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..dynamics.inverse import TERM_NAMES, InverseResult

if TYPE_CHECKING:  # pragma: no cover - typing only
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
    _suptitle,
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


def term_legend(name: str) -> str:
    """A term's legend entry: its name in the API (``result.terms[name]``), with the table's
    label beside it where that says more (``gravity (field)``)."""
    label = TERM_LABELS[name]
    return name if label.lower() == name else f"{name} ({label})"


#: Two terms "cancel" when each peaks at least this many times higher than their sum does.
CANCEL_RATIO = 20.0


def cancelling_pairs(parts: dict[str, NDArray[np.float64]]) -> list[tuple[str, str, float, float]]:
    """Pairs of terms that nearly cancel: ``(a, b, peak of the smaller, peak of the sum)``.

    A pair counts when each term's peak |value| is at least :data:`CANCEL_RATIO` times the peak
    of their sum, and the smaller of the two is at least a tenth of the largest term's peak (so
    two tiny terms are not reported). The station's origin and field terms are the case in
    point: each is as large as the torque, their sum is a millionth of it.
    """
    peaks = {k: float(np.max(np.abs(v))) for k, v in parts.items()}
    largest = max(peaks.values(), default=0.0)
    names = list(parts)
    out = []
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            small = min(peaks[a], peaks[b])
            both = float(np.max(np.abs(parts[a] + parts[b])))
            if small > 0.1 * largest and small >= CANCEL_RATIO * both:
                out.append((a, b, small, both))
    return out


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
    result : InverseResult or mapping of str to InverseResult
        An :class:`rrplane.InverseResult` or a mapping ``{label: result}`` (one line per case;
        batch results draw one line per design).
    terms : bool, optional
        Split each torque into the platform-frame contributions (relative, transport,
        Coriolis, Euler, origin, field, field gradient): one coloured line per term, the total
        as a black line; two terms that nearly cancel (see :func:`cancelling_pairs`) are
        named in a note on the panel. Needs results computed with ``frame="platform"``, each
        for a single design; one row per result. Terms that vanish in every result are left
        out.
    title : str or None, optional
        Figure title.
    figsize : tuple of two float or None, optional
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
            cancel: dict[tuple[str, str], list[tuple[str, float, float]]] = {}
            for b, key in enumerate(("M1", "M2")):
                ax = axes[0, b]
                parts = {k: getattr((r.terms or {})[k], key) for k in shown}
                # one line per term: a signed stacked area would draw kinks where a term
                # changes sign, and hide which term is which; the total underneath, wider,
                # so that a term equal to it stays visible on top
                ax.plot(r.t, getattr(r, key), color="black", linewidth=2.4, zorder=1.5)
                for name, y in parts.items():
                    ax.plot(r.t, y, color=TERM_COLORS[name], linewidth=1.1, zorder=2)
                ax.axhline(0.0, color="0.3", linewidth=0.6)
                ax.set_ylabel(f"$M_{b + 1}$ (N m)")
                ax.set_title(_panel_title(b), fontsize=STYLE["xtick.labelsize"])
                ax.set_xlabel("t (s)")
                for one, other, small, both in cancelling_pairs(parts):
                    cancel.setdefault((one, other), []).append((key, small, both))
            if cancel:
                said = "; ".join(
                    f"{a} and {b} cancel (" + "; ".join(
                        f"{m}: each peaks at {small:.3g} N m, their sum at {both:.2g} N m"
                        for m, small, both in where) + ")"
                    for (a, b), where in cancel.items())
                heading = f"{label}\n{said}" if label else said
                _suptitle(rows[row], heading)
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], color=TERM_COLORS[k], linewidth=1.1) for k in shown]
        handles.append(Line2D([], [], color="black", linewidth=2.4))
        _legend(fig, handles, [term_legend(k) for k in shown] + ["total"], ncols=7)
    if title:
        _suptitle(fig, title)
    return fig
