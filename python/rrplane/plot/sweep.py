"""Figures of a parameter sweep's Dataset (:func:`plot_sweep`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover - typing only
    import xarray as xr
    from matplotlib.figure import Figure

from .style import STYLE, _figure, _legend, _place_labels, _style, _styled, _suptitle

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
    mark: Sequence[float] | None = None,
    label_marks: bool = True,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
) -> Figure:
    """Sweep results: ``y`` against ``x``, one line per ``hue`` value, one panel per ``col``.

    Parameters
    ----------
    dataset : xarray.Dataset
        An :class:`xarray.Dataset` (e.g. peak torques on a grid of parameters). Axis labels
        come from the ``long_name`` and ``units`` attributes of variables and coordinates.
    x : str
        Dimension along the horizontal axis.
    y : str or sequence of str
        Data variable, or several: one row of panels each.
    hue : str or None, optional
        Dimension drawn as one line per value (with a legend).
    col : str or None, optional
        Dimension drawn as one column of panels per value; the panel titles list every
        coordinate along it.
    sel : mapping or None, optional
        Values of the other dimensions, ``{dim: value}`` (nearest match). Dimensions of
        length 1 are dropped; any other dimension left over is an error.
    hline, vline : float or None, optional
        Horizontal / vertical reference lines (e.g. 1 for ratios, 0 for a signed rate).
    yscale, linthresh : str and float, optional
        ``"linear"``, ``"log"`` or ``"symlog"`` (linear within ``linthresh`` of 0,
        logarithmic beyond: small and large changes both visible).
    mark : sequence of float or None, optional
        Values of ``x`` to mark on every line with a dot and the line's value there (e.g. the
        rates a paper reports); each must be a value of the ``x`` coordinate.
    label_marks : bool, optional
        Write each marked value beside its dot (default), placed where it covers no line
        and no other label; False draws the dots only (a crowded figure).
    title : str or None, optional
        Figure title.
    figsize : tuple of two float or None, optional
        Inches; default 2.6 wide per column (at least 7) and 2.5 per row.

    Returns
    -------
    matplotlib.figure.Figure
        One row of panels per variable of ``y``, one column per value of ``col``.

    Raises
    ------
    TypeError
        If ``dataset`` is not an :class:`xarray.Dataset`.
    ValueError
        For a variable or dimension the dataset does not have, a dimension left undrawn, an
        unknown ``yscale``, or a ``mark`` that is not a value of ``x``.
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
    xs = ds[x].values
    marks = [] if mark is None else [float(v) for v in mark]
    at = []
    for v in marks:
        hit = np.flatnonzero(np.isclose(xs, v, rtol=1e-12, atol=0.0))
        if hit.size == 0:
            raise ValueError(f"plot_sweep: mark = {v!r} is not a value of {x!r}")
        at.append(int(hit[0]))
    ncols = ds.sizes[col] if col else 1
    nhue = ds.sizes[hue] if hue else 1
    height = 2.5 * len(ys) + (0.5 if hue else 0.0) + (0.3 if title else 0.0)
    size = figsize or (max(7.0, 2.6 * ncols), height)
    fig, axes = _figure(len(ys), ncols, size, sharex=True, sharey="row")
    handles: list[Any] = []
    labels: list[str] = []
    labels_at: list[tuple[Any, float, float, str, str]] = []
    for r, var in enumerate(ys):
        da = ds[var]
        for c in range(ncols):
            ax = axes[r, c]
            panel = da.isel({col: c}) if col else da
            for h in range(nhue):
                line_da = panel.isel({hue: h}) if hue else panel
                values = line_da.transpose(x).values
                (line,) = ax.plot(xs, values, **_style(h))
                units = da.attrs.get("units", "")
                for i in at:
                    ax.plot(xs[i], values[i], "o", color=line.get_color(), markersize=4)
                    if label_marks:
                        labels_at.append((ax, float(xs[i]), float(values[i]),
                                          f"{values[i]:+.2g}{' ' + units if units else ''}",
                                          line.get_color()))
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
        _suptitle(fig, title)
    # last: the labels go where the final layout leaves them clear of every line
    _place_labels(fig, labels_at, float(STYLE["xtick.labelsize"]) - 1.0)
    return fig
