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


#: A term whose peak is below this fraction of its panel's largest is named, not drawn.
NEGLIGIBLE = 1e-3

#: Curves closer than this fraction of the panel's range everywhere are drawn as one.
SAME_CURVE = 2e-3


def _one_curve(items: list[tuple[str | None, Any, Any, Any]]) -> list[
        tuple[list[tuple[int, str | None]], Any, Any, Any, float]]:
    """Group the series ``(name, t, M1, M2)`` whose torques lie within :data:`SAME_CURVE` of
    both panels' ranges of an earlier one: ``(numbered names, t, M1, M2, largest deviation)``
    per curve drawn. A curve drawn over another that close would hide it; one line with one
    legend entry naming both (and how far apart they are) shows what the figure can."""
    ranges = [max((float(np.ptp(m)) for it in items for m in [np.asarray(it[b + 2])]),
                  default=0.0) for b in range(2)]
    groups: list[tuple[list[tuple[int, str | None]], Any, Any, Any, float]] = []
    for i, (name, t, m1, m2) in enumerate(items):
        for g, (names, t0, a1, a2, dev) in enumerate(groups):
            if np.shape(t) != np.shape(t0) or not np.array_equal(t, t0):
                continue
            d = (float(np.max(np.abs(m1 - a1))), float(np.max(np.abs(m2 - a2))))
            if d[0] <= SAME_CURVE * ranges[0] and d[1] <= SAME_CURVE * ranges[1]:
                names.append((i, name))
                groups[g] = (names, t0, a1, a2, max(dev, *d))
                break
        else:
            groups.append(([(i, name)], t, m1, m2, 0.0))
    return groups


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
        batch results draw one line per design). Cases within 0.2 % of the panels' ranges of
        an earlier one everywhere (:data:`SAME_CURVE`) are drawn as its curve, one legend
        entry naming them all and their largest difference.
    terms : bool, optional
        Split each torque into the platform-frame contributions (relative, transport,
        Coriolis, Euler, origin, field, field gradient): one coloured line per term, the total
        as a black line; two terms that nearly cancel (see :func:`cancelling_pairs`) are
        named in a note on the panel, and so is a term below 0.1 % of the panel's largest
        (:data:`NEGLIGIBLE`; drawn, it would lie hidden on the zero line). Needs results
        computed with ``frame="platform"``, each for a single design; one row per result.
        Terms that vanish in every result are left out.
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
        items = [(_item_label(label, index), r.t, r.M1[index], r.M2[index])
                 for label, r in series for index in _batch_index(r.shape[:-1])]
        for k, (names, t, m1, m2, dev) in enumerate(_one_curve(items)):
            for b, m in enumerate((m1, m2)):
                (line,) = axes[0, b].plot(t, m, **_style(k))
            if labelled:
                handles.append(line)
                named = [n if n is not None else f"case {i + 1}" for i, n in names]
                labels.append(named[0] if len(named) == 1 else ", ".join(named) + (
                    " (identical)" if dev == 0 else f" (one curve: within {dev:.2g} N m)"))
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
        drawn: set[str] = set()
        for row, (label, r) in enumerate(series):
            axes = rows[row].subplots(1, 2, sharex=True, squeeze=False)
            if label:
                rows[row].suptitle(label)
            cancel: dict[tuple[str, str], list[tuple[str, float, float]]] = {}
            tiny: dict[str, float] = {}
            for b, key in enumerate(("M1", "M2")):
                ax = axes[0, b]
                parts = {k: getattr((r.terms or {})[k], key) for k in shown}
                peaks = {k: float(np.max(np.abs(v))) for k, v in parts.items()}
                top = max([float(np.max(np.abs(getattr(r, key)))), *peaks.values()])
                # one line per term: a signed stacked area would draw kinks where a term
                # changes sign, and hide which term is which; the total underneath, wider,
                # so that a term equal to it stays visible on top. A term below
                # NEGLIGIBLE of the panel's largest would lie on the zero line under the
                # others: it is named in the heading instead
                ax.plot(r.t, getattr(r, key), color="black", linewidth=3.4, zorder=1.5)
                for name, y in parts.items():
                    if peaks[name] < NEGLIGIBLE * top:
                        tiny[name] = max(tiny.get(name, 0.0), peaks[name])
                        continue
                    drawn.add(name)
                    ax.plot(r.t, y, color=TERM_COLORS[name], linewidth=1.1, zorder=2)
                ax.axhline(0.0, color="0.3", linewidth=0.6)
                ax.set_ylabel(f"$M_{b + 1}$ (N m)")
                ax.set_title(_panel_title(b), fontsize=STYLE["xtick.labelsize"])
                ax.set_xlabel("t (s)")
                for one, other, small, both in cancelling_pairs(parts):
                    cancel.setdefault((one, other), []).append((key, small, both))
            notes = []
            if cancel:
                notes.append("; ".join(
                    f"{a} and {b} cancel (" + "; ".join(
                        f"{m}: each peaks at {peak:.3g} N m, their sum at {both:.2g} N m"
                        for m, peak, both in where) + ")"
                    for (a, b), where in cancel.items()))
            zero = [k for k, v in tiny.items() if v == 0]
            if zero:
                notes.append("zero here: " + ", ".join(zero))
            if len(zero) < len(tiny):
                notes.append("not drawn where below 0.1 % of the largest: " + ", ".join(
                    f"{k} (peak {v:.2g} N m)" for k, v in tiny.items() if v > 0))
            if notes:
                _suptitle(rows[row], "\n".join(([label] if label else []) + notes))
        from matplotlib.lines import Line2D

        legend = [k for k in shown if k in drawn]
        handles = [Line2D([], [], color=TERM_COLORS[k], linewidth=1.1) for k in legend]
        handles.append(Line2D([], [], color="black", linewidth=3.4))
        _legend(fig, handles, [term_legend(k) for k in legend] + ["total"], ncols=7)
    if title:
        _suptitle(fig, title)
    return fig
