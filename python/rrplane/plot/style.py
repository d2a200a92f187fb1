"""The style every figure shares: rcParams, line styles, colours, labels, the figure and legend
helpers, and :func:`save`.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar, cast

import numpy as np
from numpy.typing import NDArray

from .. import parameters
from .._io import atomic_path

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure




#: The matplotlib rc parameters of every figure (applied by each plotting function).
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
#: Colour of each platform-frame term (keys: :data:`rrplane.TERM_NAMES`).
TERM_COLORS: dict[str, str] = {
    term.name: _PALETTE[i % len(_PALETTE)] for i, term in enumerate(parameters.TERMS)
}

#: Labels of the two bars.
BARS: tuple[str, str] = ("bar 1 (OA)", "bar 2 (AB)")
#: Labels of the two motors.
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


def _suptitle(fig: Any, title: str) -> None:
    """``fig.suptitle(title)`` with each line wrapped to the figure's width (a long title never
    runs off the canvas). ``fig`` may be a figure or a subfigure."""
    import textwrap

    size = float(STYLE["figure.titlesize"])
    width = fig.figure.get_figwidth()  # a subfigure's .figure is its root figure
    chars = max(20, int(width * 72 / (0.52 * size)))  # serif glyphs average ~0.52 em
    lines = [w for line in title.split("\n") for w in (textwrap.wrap(line, chars) or [""])]
    fig.suptitle("\n".join(lines))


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


def save(fig: Figure, path: Any, dpi: float = 150) -> None:
    """Write a figure (PNG, PDF, SVG by suffix) and close it.

    A path is written atomically (a temporary file beside it, renamed into place once
    complete: a failure leaves no truncated figure); a file object is written as it is.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or os.PathLike or file object
        Where to write it; a path's suffix chooses the format.
    dpi : float, optional
        Resolution (dots per inch).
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
