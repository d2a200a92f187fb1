"""Figures of the RR arm's motion, torques and parameter sweeps, styled like a paper's.

Usable from a notebook::

    import rrplane, rrplane.plot as rp
    r = rrplane.inverse_dynamics(arm, platform, law, t, frame="platform")
    rp.plot_motion(law.states(t), t)
    rp.plot_torques(r, terms=True)

Every function returns a :class:`matplotlib.figure.Figure` laid out with matplotlib's
constrained layout (no overlapping labels) and draws nothing itself. Importing this module does
not import :mod:`matplotlib.pyplot` and does not choose a backend: a notebook keeps its own, and
the command line selects Agg before it plots. :mod:`xarray` is only needed by
:func:`plot_sweep` and is imported there.

Nothing here computes dynamics: states come from :meth:`rrplane.Cycloidal.states` (or a
simulation), torques and their terms from :func:`rrplane.inverse_dynamics`; this module only
draws them.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar, cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import parameters
from ._io import atomic_path
from .dynamics import TERM_NAMES, InverseResult
from .errors import ParameterError
from .model import AngleSeries, JointStates

if TYPE_CHECKING:  # pragma: no cover - typing only
    import xarray as xr
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "QUANTITIES",
    "STYLE",
    "TERM_COLORS",
    "TERM_LABELS",
    "plot_motion",
    "plot_sweep",
    "plot_torques",
]

#: rcParams of every figure made here: readable serif fonts, light grid, thin frames.
STYLE: dict[str, Any] = {
    "font.family": "serif",
    "font.size": 10.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 10.0,
    "xtick.labelsize": 9.0,
    "ytick.labelsize": 9.0,
    "legend.fontsize": 9.0,
    "figure.titlesize": 11.0,
    "mathtext.fontset": "dejavuserif",
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.6,
    "axes.linewidth": 0.8,
    "lines.linewidth": 1.5,
    "legend.frameon": False,
    "savefig.dpi": 150,
}

#: Line styles cycled with the colours, so that curves lying on top of each other stay visible.
LINESTYLES: tuple[Any, ...] = ("-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1, 1, 1)))

#: The three rows of :func:`plot_motion`: state attribute stem, symbol, units.
QUANTITIES: dict[str, tuple[str, str, str]] = {
    "angles": ("phi", r"\varphi", "rad"),
    "rates": ("dphi", r"\dot\varphi", "rad/s"),
    "accelerations": ("ddphi", r"\ddot\varphi", "rad/s$^2$"),
}

#: Legend labels of the platform-frame terms (from the table in :mod:`rrplane.parameters`).
TERM_LABELS: dict[str, str] = {term.name: term.label for term in parameters.TERMS}
#: Fixed colour of each term, the same in every figure (a colour per term of the table).
_PALETTE = ("#4c72b0", "#dd8452", "#55a868", "#8172b3", "#c44e52", "#937860", "#da8bc3",
            "#8c8c8c", "#ccb974", "#64b5cd")
TERM_COLORS: dict[str, str] = {
    term.name: _PALETTE[i % len(_PALETTE)] for i, term in enumerate(parameters.TERMS)
}

BARS: tuple[str, str] = ("bar 1 (OA)", "bar 2 (AB)")
MOTORS: tuple[str, str] = ("motor at O (platform on OA)", "motor at A (OA on AB)")


def _panel_title(b: int) -> str:
    return MOTORS[b]


F = TypeVar("F", bound=Callable[..., Any])


def _styled(fn: F) -> F:
    """Run a figure-making function inside :data:`STYLE`."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        import matplotlib

        with matplotlib.rc_context(cast(Any, STYLE)):
            return fn(*args, **kwargs)

    return wrapper  # type: ignore[return-value]


def _figure(
    nrows: int, ncols: int, figsize: tuple[float, float], **kwargs: Any
) -> tuple[Figure, NDArray[Any]]:
    """A constrained-layout figure and its axes as a 2-D array."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        nrows, ncols, figsize=figsize, layout="constrained", squeeze=False, **kwargs
    )
    return fig, axes


def _style(i: int) -> dict[str, Any]:
    """Colour and line style of the i-th series."""
    return {"color": f"C{i % 10}", "linestyle": LINESTYLES[i % len(LINESTYLES)]}


def _legend(fig: Figure, handles: Sequence[Any], labels: Sequence[str], ncols: int = 6) -> None:
    """One legend for the whole figure, below the panels (never over a curve), with as many
    columns as fit the figure's width."""
    if not labels:
        return
    size = float(STYLE["legend.fontsize"])
    entry = 0.45 + 0.55 * size / 72 * max(len(str(x)) for x in labels)  # inches per entry
    fit = max(1, int(fig.get_figwidth() // entry))
    fig.legend(handles, labels, loc="outside lower center", ncols=min(ncols, len(labels), fit))


def _batch_index(shape: tuple[int, ...]) -> Iterator[tuple[int, ...]]:
    return iter(np.ndindex(*shape)) if shape else iter([()])


def _item_label(base: str | None, index: tuple[int, ...]) -> str | None:
    if not index:
        return base
    idx = ", ".join(str(i) for i in index)
    return f"{base} [{idx}]" if base else f"[{idx}]"


def _named(data: Any, what: str) -> list[tuple[str | None, Any]]:
    """``[(label, item), ...]`` of a single item or a mapping of labelled items."""
    if isinstance(data, Mapping):
        if not data:
            raise ValueError(f"{what}: empty mapping")
        return [(str(k), v) for k, v in data.items()]
    return [(None, data)]


# --------------------------------------------------------------------------------------------
# motion


def _states_and_times(
    item: Any, t: ArrayLike | None
) -> tuple[JointStates | AngleSeries, NDArray[np.float64]]:
    """The joint states and times of one series (JointStates + t, or an object with both)."""
    states: JointStates | AngleSeries
    if isinstance(item, JointStates):
        states = item
        times = t
    elif isinstance(item, AngleSeries):  # a SimulationResult: angles and rates, with its t
        states = item
        times = getattr(item, "t", None) if t is None else t
    elif hasattr(item, "states"):
        states = item.states
        times = getattr(item, "t", None) if t is None else t
    else:
        raise TypeError(
            f"plot_motion: expected rrplane.JointStates, a SimulationResult or a result with "
            ".states and .t, "
            f"got {type(item).__name__}"
        )
    if times is None:
        raise ValueError("plot_motion: give the times t of the joint states")
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size != states.shape[-1]:
        raise ValueError(
            f"plot_motion: t has shape {times.shape}, the states have {states.shape[-1]} "
            "samples on their last axis"
        )
    return states, times


@_styled
def plot_motion(
    data: Any,
    t: ArrayLike | None = None,
    *,
    quantities: str | Sequence[str] | None = None,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """Angles, rates and accelerations of both bars against time.

    Parameters
    ----------
    data:
        A :class:`rrplane.JointStates` (with ``t``), a :class:`rrplane.SimulationResult`
        (angles and rates, at its own ``t``), an object with ``.states`` and ``.t``, or a
        mapping ``{label: any of these}`` for one line per case. States with batch axes draw
        one line per design.
    t:
        Times of the samples (s), for JointStates.
    quantities:
        ``"angles"``, ``"rates"``, ``"accelerations"`` or a sequence of them: one row each.
        Default: all three, or angles and rates when a series has no accelerations (a
        simulation result).
    title:
        Figure title.
    figsize:
        Inches; default 7 wide, 2.4 per row (plus the legend).

    Returns
    -------
    matplotlib.figure.Figure
        One row per quantity, one column per bar (bar 1 = OA, bar 2 = AB).
    """
    series = [(label, *_states_and_times(item, t)) for label, item in _named(data, "plot_motion")]
    has_acc = all(hasattr(s, "ddphi1") for _, s, _ in series)
    if quantities is None:
        quantities = tuple(QUANTITIES) if has_acc else ("angles", "rates")
    rows = [quantities] if isinstance(quantities, str) else list(quantities)
    for q in rows:
        if q not in QUANTITIES:
            known = ", ".join(QUANTITIES)
            raise ParameterError(f"plot_motion: quantity {q!r}; expected one of {known}")
    if "accelerations" in rows and not has_acc:
        raise ParameterError("plot_motion: quantities include 'accelerations', but a simulation "
                             "result has angles and rates only; plot quantities=('angles', "
                             "'rates')")
    labelled = len(series) > 1 or any(s.shape[:-1] for _, s, _ in series)
    height = 2.4 * len(rows) + (0.5 if labelled else 0.0) + (0.3 if title else 0.0)
    fig, axes = _figure(len(rows), 2, figsize or (7.0, height), sharex="col")
    handles: list[Any] = []
    labels: list[str] = []
    k = 0
    for label, states, times in series:
        for index in _batch_index(states.shape[:-1]):
            name = _item_label(label, index)
            for r, q in enumerate(rows):
                stem = QUANTITIES[q][0]
                for b in range(2):
                    y = getattr(states, f"{stem}{b + 1}")[index]
                    (line,) = axes[r, b].plot(times, y, **_style(k))
            if labelled:
                handles.append(line)
                labels.append(name if name is not None else f"case {k + 1}")
            k += 1
    for r, q in enumerate(rows):
        _, symbol, unit = QUANTITIES[q]
        for b in range(2):
            ax = axes[r, b]
            ax.set_ylabel(f"${symbol}_{b + 1}$ ({unit})")
            if r == 0:
                ax.set_title(BARS[b])
            if r == len(rows) - 1:
                ax.set_xlabel("t (s)")
    _legend(fig, handles, labels)
    if title:
        fig.suptitle(title)
    return fig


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


# --------------------------------------------------------------------------------------------
# sweeps


def _label(da: Any, fallback: str) -> str:
    """``long_name (units)`` of a DataArray or coordinate, from its attrs."""
    name = str(da.attrs.get("long_name", fallback))
    units = da.attrs.get("units")
    return f"{name} ({units})" if units else name


def _fmt(value: Any) -> str:
    v = value.item() if hasattr(value, "item") else value
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def _coord_text(ds: Any, dim: str, i: int) -> str:
    """``name = value units`` for every coordinate along ``dim`` at position i."""
    parts = []
    for name, coord in ds.coords.items():
        if coord.dims == (dim,):
            units = coord.attrs.get("units")
            value = _fmt(coord.values[i])
            label = coord.attrs.get("long_name", name)
            parts.append(f"{label} = {value}" + (f" {units}" if units else ""))
    return ", ".join(parts) if parts else f"{dim} = {i}"


@_styled
def plot_sweep(
    dataset: xr.Dataset,
    x: str,
    y: str | Sequence[str],
    hue: str | None = None,
    *,
    col: str | None = None,
    sel: Mapping[str, Any] | None = None,
    hline: float | None = None,
    vline: float | None = None,
    yscale: str = "linear",
    linthresh: float = 1.0,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """Sweep results: ``y`` against ``x``, one line per ``hue`` value, one panel per ``col``.

    Parameters
    ----------
    dataset:
        An :class:`xarray.Dataset` (e.g. peak torques on a grid of parameters). Axis labels
        come from the ``long_name`` and ``units`` attributes of variables and coordinates.
    x:
        Dimension along the horizontal axis.
    y:
        Data variable, or several: one row of panels each.
    hue:
        Dimension drawn as one line per value (with a legend).
    col:
        Dimension drawn as one column of panels per value; the panel titles list every
        coordinate along it.
    sel:
        Values of the other dimensions, ``{dim: value}`` (nearest match). Dimensions of
        length 1 are dropped; any other dimension left over is an error.
    hline, vline:
        Horizontal / vertical reference lines (e.g. 1 for ratios, 0 for a signed rate).
    yscale, linthresh:
        ``"linear"``, ``"log"`` or ``"symlog"`` (linear within ``linthresh`` of 0,
        logarithmic beyond: small and large changes both visible).
    title:
        Figure title.
    figsize:
        Inches; default 2.6 wide per column (at least 7) and 2.5 per row.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import xarray as xr

    if not isinstance(dataset, xr.Dataset):
        raise TypeError(f"plot_sweep: expected an xarray.Dataset, got {type(dataset).__name__}")
    ys = [y] if isinstance(y, str) else list(y)
    missing = [v for v in ys if v not in dataset.data_vars]
    if missing:
        have = ", ".join(map(str, dataset.data_vars))
        raise ValueError(f"plot_sweep: no variable {', '.join(missing)}; have {have}")
    ds = dataset[ys]
    if sel:
        ds = ds.sel(dict(sel), method="nearest")
    ds = ds.squeeze(drop=False)
    wanted = [d for d in (x, hue, col) if d is not None]
    for d in wanted:
        if d not in ds.dims:
            have = ", ".join(map(str, ds.dims))
            raise ValueError(f"plot_sweep: {d!r} is not a dimension; have {have}")
    if yscale not in ("linear", "log", "symlog"):
        raise ValueError(f"plot_sweep: yscale {yscale!r}; expected linear, log or symlog")
    if len(set(wanted)) != len(wanted):
        raise ValueError("plot_sweep: x, hue and col must be different dimensions")
    extra = sorted(str(d) for d in ds.dims if d not in wanted)
    if extra:
        raise ValueError(
            f"plot_sweep: dimension(s) {', '.join(extra)} are not drawn; "
            "fix them with sel={dim: value} or use them as hue or col"
        )
    ncols = ds.sizes[col] if col else 1
    nhue = ds.sizes[hue] if hue else 1
    height = 2.5 * len(ys) + (0.5 if hue else 0.0) + (0.3 if title else 0.0)
    size = figsize or (max(7.0, 2.6 * ncols), height)
    fig, axes = _figure(len(ys), ncols, size, sharex=True, sharey="row")
    xs = ds[x].values
    handles: list[Any] = []
    labels: list[str] = []
    for r, var in enumerate(ys):
        da = ds[var]
        for c in range(ncols):
            ax = axes[r, c]
            panel = da.isel({col: c}) if col else da
            for h in range(nhue):
                line_da = panel.isel({hue: h}) if hue else panel
                (line,) = ax.plot(xs, line_da.transpose(x).values, **_style(h))
                if hue and r == 0 and c == 0:
                    handles.append(line)
                    labels.append(_coord_text(ds, hue, h))
            if hline is not None:
                ax.axhline(hline, color="0.3", linewidth=0.8, linestyle="--")
            if vline is not None:
                ax.axvline(vline, color="0.3", linewidth=0.8, linestyle="--")
            if yscale == "symlog":
                ax.set_yscale("symlog", linthresh=linthresh)
            elif yscale != "linear":
                ax.set_yscale(yscale)
            if c == 0:
                ax.set_ylabel(_label(da, var))
            if r == 0 and col:
                ax.set_title(_coord_text(ds, col, c))
            if r == len(ys) - 1:
                ax.set_xlabel(_label(ds[x], x))
    _legend(fig, handles, labels, ncols=6)
    if title:
        fig.suptitle(title)
    return fig


def save(fig: Figure, path: Any, dpi: float = 150) -> None:
    """Write ``fig`` (PNG, PDF, SVG by suffix) at ``dpi`` and close it.

    A path is written atomically (a temporary file beside it, renamed into place once
    complete: a failure leaves no truncated figure); a file object is written as it is.
    """
    import matplotlib.pyplot as plt

    try:
        if isinstance(path, (str, os.PathLike)):
            fmt = Path(path).suffix[1:].lower() or None
            with atomic_path(path) as tmp:
                fig.savefig(tmp, dpi=dpi, format=fmt)
        else:
            fig.savefig(path, dpi=dpi)
    finally:
        plt.close(fig)

