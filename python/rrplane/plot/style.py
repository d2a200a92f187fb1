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
from .._params import as_real
from ..errors import ParameterError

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
        nrows, ncols, figsize=_check_figsize(figsize), layout="constrained", squeeze=False, **kwargs
    )
    return fig, axes


def _style(i: int) -> dict[str, Any]:
    """Colour and line style of the i-th series."""
    return {"color": f"C{i % 10}", "linestyle": LINESTYLES[i % len(LINESTYLES)]}


def _suptitle(fig: Any, title: str) -> None:
    """``fig.suptitle(title)`` with each line wrapped to the figure's width (a long title never
    runs off the canvas). ``fig`` may be a figure or a subfigure."""
    import textwrap

    _check_title(title)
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
            with atomic_path(_check_out_dir(Path(path), "path")) as tmp:
                fig.savefig(tmp, dpi=dpi, format=fmt)
        else:
            fig.savefig(path, dpi=dpi)
    finally:
        plt.close(fig)


def _line_pixels(ax: Any) -> NDArray[np.float64]:
    """The display points of every visible line of ``ax``, one per pixel along each line."""
    out = [np.empty((0, 2))]
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        xy = line.get_transform().transform_path(line.get_path()).vertices
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if xy.shape[0] > 1 and str(line.get_linestyle()) not in ("None", "none", "", " "):
            seg = np.diff(xy, axis=0)
            # a point per pixel, at most a few axes' perimeters per segment (a huge finite
            # value far off the axes must not ask for billions of points)
            most = 4.0 * (ax.bbox.width + ax.bbox.height) + 1.0
            n = np.clip(np.ceil(np.hypot(seg[:, 0], seg[:, 1])), 1.0, most).astype(int)
            s = np.concatenate([np.arange(k) / k for k in n])
            start = np.repeat(xy[:-1], n, axis=0)
            xy = np.concatenate([start + s[:, None] * np.repeat(seg, n, axis=0), xy[-1:]])
        out.append(xy)
    return np.concatenate(out)


#: Offsets (points) and alignments tried, nearest first, for a value written beside its dot.
_PLACES = [(dx * k, dy * k, ha, va) for k in (1, 2, 3.2)
           for dx, dy, ha, va in ((5, 4, "left", "bottom"), (5, -4, "left", "top"),
                                  (-5, 4, "right", "bottom"), (-5, -4, "right", "top"),
                                  (0, 7, "center", "bottom"), (0, -7, "center", "top"))]


def _place_labels(fig: Any, marks: Sequence[tuple[Any, float, float, str, str]],
                  fontsize: float) -> None:
    """Write each ``(axes, x, y, text, colour)`` beside its point (data coordinates) at the
    nearest place where its box covers no line of its axes, no other label and stays inside
    the axes (the best place found when none is free). Draws the figure once, for the final
    layout; the labels are kept out of the layout, so that it does not move after."""
    if not marks:
        return
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pixels = {id(ax): _line_pixels(ax) for ax, *_ in marks}
    placed: list[Any] = []
    for ax, x, y, text, color in marks:
        pts, frame = pixels[id(ax)], ax.bbox
        best: tuple[float, Any] | None = None
        for dx, dy, ha, va in _PLACES:
            ann = ax.annotate(text, (x, y), textcoords="offset points", xytext=(dx, dy),
                              ha=ha, va=va, fontsize=fontsize, color=color)
            ann.set_in_layout(False)
            box = ann.get_window_extent(renderer).padded(1.0)
            on_lines = np.count_nonzero((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1)
                                        & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1))
            clash = sum(box.overlaps(b) for b in placed)
            out = not (frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0
                       and box.y1 <= frame.y1)
            score = on_lines + 1000.0 * (clash + out)
            if best is None or score < best[0]:
                if best is not None:
                    best[1].remove()
                best = (score, ann)
            else:
                ann.remove()
            if score == 0:
                break
        assert best is not None
        placed.append(best[1].get_window_extent(renderer))


def _check_figsize(figsize: Any) -> tuple[float, float] | None:
    """``figsize`` as a pair of positive finite inches, or None (matplotlib would fail deep in
    its layout, or write an empty image, on ``(0, 1)``)."""
    if figsize is None:
        return None
    try:
        w, h = figsize
    except (TypeError, ValueError):
        raise ParameterError(f"figsize = {figsize!r}: expected a pair (width, height) in "
                             "inches", name="figsize", value=figsize) from None
    pair = (as_real("figsize[0]", w), as_real("figsize[1]", h))
    if not all(v is not None and 0.5 <= v <= 200.0 for v in pair):
        raise ParameterError(f"figsize = {figsize!r}: each side must lie in 0.5 to 200 inches",
                             name="figsize", value=figsize)
    return pair  # type: ignore[return-value]


def _check_title(title: Any) -> str | None:
    """``title`` as text, or None (a number or a list is refused, not drawn as its repr)."""
    if title is not None and not isinstance(title, str):
        raise ParameterError(f"title = {title!r}: expected a str, got a {type(title).__name__}",
                             name="title", value=title)
    return title


def _check_out_dir(path: Path, name: str = "out") -> Path:
    """``path``, if its folder exists (else the error would name a hidden temporary file)."""
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ParameterError(f"{name} = {str(path)!r}: the folder {str(folder)!r} does not "
                             "exist", name=name, value=str(path))
    return path


def _nearest_sample(times: NDArray[np.float64], at: Any) -> int:
    """The index of the sample nearest ``at``, which must lie within ``times``."""
    when = float(as_real("at", at))  # type: ignore[arg-type]
    lo, hi = float(times[0]), float(times[-1])
    if not lo - 1e-9 * (hi - lo) <= when <= hi + 1e-9 * (hi - lo):
        raise ParameterError(f"at = {when:g} s: outside the motion's times {lo:g} to {hi:g} s",
                             name="at", value=when)
    return int(np.argmin(np.abs(times - when)))


def _torques_of(result: Any, times: NDArray[np.float64]) -> Any:
    """``result`` (an InverseResult), if it is one design's torques at the times drawn."""
    rt = np.asarray(result.t, dtype=np.float64)
    span = float(times[-1] - times[0]) or 1.0
    if np.ndim(result.M1) != 1:
        raise ParameterError(f"torques: M1 of shape {np.shape(result.M1)}: expected one "
                             "design's torques (no batch axes)", name="torques", value=result)
    if rt.shape != times.shape or not np.allclose(rt, times, rtol=0.0, atol=1e-12 * span):
        raise ParameterError(f"torques: their times ({rt.size} from {rt[0]:g} to {rt[-1]:g} s) "
                             f"are not the motion's ({times.size} from {times[0]:g} to "
                             f"{times[-1]:g} s): compute them with inverse_dynamics over the "
                             "same t", name="torques", value=result)
    return result
