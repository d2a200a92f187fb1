"""Checks of a drawn matplotlib Figure, on the figure's own data (display coordinates after
``fig.canvas.draw()``), shared by the figure tests.

Each check returns the list of problems it found (empty: the figure passes), so that a test
can both assert a clean figure and show that a broken one is caught. :func:`problems` runs
them all.

- :func:`overlapping_texts`: two visible texts (tick labels, axis labels, titles, annotations,
  legend entries) whose bounding boxes overlap;
- :func:`texts_on_lines`: an annotation (``ax.text``) drawn over a data line of its axes;
- :func:`covered_lines`: a legend box over a data line (the line's points, sampled every
  pixel, against the legend's window extent);
- :func:`invisible_legend_entries`: a legend entry whose handle is not a visible artist, or
  whose line in the axes is everywhere under the lines drawn over it;
- :func:`unlabelled_axes`: an axes with data whose x or y label is missing or names no unit
  in brackets or parentheses.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from itertools import combinations
from typing import Any

import numpy as np
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.text import Text

#: A unit in parentheses or brackets, e.g. "t (s)", "peak |M1| change (%)", "x [m]".
UNIT = re.compile(r"\([^()]+\)\s*$|\[[^\[\]]+\]\s*$|\([^()]*\([^()]*\)[^()]*\)\s*$")


def _renderer(fig: Any) -> Any:
    fig.canvas.draw()
    return fig.canvas.get_renderer()


def _drawn_ticklabels(ax: Any) -> Iterator[Text]:
    for axis in (ax.xaxis, ax.yaxis):
        if not axis.get_visible():
            continue
        for tick in axis._update_ticks():  # the ticks inside the view, as drawn
            for label in (tick.label1, tick.label2):
                if label.get_visible() and label.get_text().strip():
                    yield label


def texts(fig: Any) -> list[Text]:
    """Every visible, non-empty text the figure draws (tick labels inside the view only)."""
    out: list[Text] = []
    ticks: set[int] = set()
    for ax in fig.get_axes():
        for axis in (ax.xaxis, ax.yaxis):
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                ticks.update((id(tick.label1), id(tick.label2)))
        if ax.get_visible():
            out.extend(_drawn_ticklabels(ax))
    for t in fig.findobj(Text):
        if id(t) in ticks or not t.get_visible() or not t.get_text().strip():
            continue
        if t.axes is not None and not t.axes.get_visible():
            continue
        out.append(t)
    return out


def _box(t: Text, renderer: Any) -> Any:
    return t.get_window_extent(renderer)


def overlapping_texts(fig: Any, tol: float = 0.5) -> list[str]:
    """Pairs of drawn texts whose boxes overlap by more than ``tol`` pixels both ways."""
    renderer = _renderer(fig)
    items = [(t, _box(t, renderer)) for t in texts(fig)]
    bad = []
    for (a, ba), (b, bb) in combinations(items, 2):
        ox = min(ba.x1, bb.x1) - max(ba.x0, bb.x0)
        oy = min(ba.y1, bb.y1) - max(ba.y0, bb.y0)
        if ox > tol and oy > tol:
            bad.append(f"texts overlap: {a.get_text()!r} and {b.get_text()!r}")
    return bad


def _line_points(line: Line2D, step: float = 1.0) -> np.ndarray:
    """The line's drawn points in display coordinates, one every ``step`` pixels along it
    (markers only: the marker positions), clipped to its axes."""
    path = line.get_transform().transform_path(line.get_path())
    xy = np.asarray(path.vertices, dtype=float)
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if xy.shape[0] == 0:
        return xy
    if str(line.get_linestyle()) not in ("None", "none", "", " ") and xy.shape[0] > 1:
        pieces = [xy[:1]]
        for p, q in zip(xy[:-1], xy[1:]):
            n = max(1, int(np.ceil(np.hypot(*(q - p)) / step)))
            s = np.linspace(0.0, 1.0, n + 1)[1:, None]
            pieces.append(p + s * (q - p))
        xy = np.concatenate(pieces)
    if line.axes is not None:
        box = line.axes.bbox
        inside = (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) & \
            (xy[:, 1] <= box.y1)
        xy = xy[inside]
    return xy


def _data_lines(ax: Any) -> list[Line2D]:
    return [ln for ln in ax.get_lines() if ln.get_visible() and len(ln.get_xdata()) > 0]


def _legends(fig: Any) -> list[Legend]:
    return [lg for lg in fig.findobj(Legend) if lg.get_visible()]


def _inside(xy: np.ndarray, box: Any, pad: float) -> np.ndarray:
    return (xy[:, 0] > box.x0 + pad) & (xy[:, 0] < box.x1 - pad) & \
        (xy[:, 1] > box.y0 + pad) & (xy[:, 1] < box.y1 - pad)


def _lines_under(ax: Any, box: Any, pad: float) -> list[tuple[Line2D, int]]:
    """The data lines of ``ax`` with points inside ``box`` (less ``pad``), and how many."""
    counts = [(line, int(np.count_nonzero(_inside(_line_points(line), box, pad))))
              for line in _data_lines(ax)]
    return [(line, n) for line, n in counts if n]


def covered_lines(fig: Any, pad: float = 1.0) -> list[str]:
    """Legends whose box lies over points of a data line (of any axes)."""
    renderer = _renderer(fig)
    bad = []
    for lg in _legends(fig):
        box = lg.get_window_extent(renderer)
        for ax in fig.get_axes():
            for line, n in _lines_under(ax, box, pad):
                bad.append(f"legend {[t.get_text() for t in lg.get_texts()][:3]} covers "
                           f"{n} points of line {line.get_label()!r} in {ax.get_title()!r}")
    return bad


def texts_on_lines(fig: Any, pad: float = 0.5) -> list[str]:
    """Annotations (``ax.texts``) drawn over a point of a data line of their axes."""
    renderer = _renderer(fig)
    bad = []
    for ax in fig.get_axes():
        for t in ax.texts:
            if not t.get_visible() or not t.get_text().strip():
                continue
            box = _box(t, renderer)
            for line, n in _lines_under(ax, box, pad):
                bad.append(f"text {t.get_text()!r} lies on {n} points of line "
                           f"{line.get_label()!r}")
    return bad


def _drawn(handle: Any) -> bool:
    """A legend handle that shows something: visible, not transparent, a line or a marker."""
    if not handle.get_visible() or handle.get_alpha() == 0:
        return False
    if isinstance(handle, Line2D):
        line = str(handle.get_linestyle()) not in ("None", "none", "", " ") and \
            handle.get_linewidth() > 0
        marker = handle.get_marker() not in (None, "None", "none", "", " ") and \
            handle.get_markersize() > 0
        return line or marker
    return True


def _key(line: Line2D) -> tuple:
    from matplotlib.colors import to_rgba

    return (to_rgba(line.get_color()), str(line.get_linestyle()), str(line.get_marker()))


def _hidden(line: Line2D, over: list[Line2D], fraction: float) -> bool:
    """``line``'s points lie, but for ``fraction`` of them, within the half width of the
    lines drawn over it."""
    from scipy.spatial import cKDTree

    pts = _line_points(line)
    if pts.shape[0] == 0:
        return True
    free = np.ones(pts.shape[0], dtype=bool)
    dpi = line.figure.dpi
    own = 0.5 * line.get_linewidth() * dpi / 72
    for top in over:
        q = _line_points(top)
        if q.shape[0] == 0:
            continue
        marker = top.get_marker() not in (None, "None", "none", "", " ")
        width = max(top.get_linewidth(), top.get_markersize() * 0.5 if marker else 0.0)
        half = 0.5 * width * dpi / 72 + 0.5
        if half < own - 0.5:
            continue  # a thinner line on top leaves this one's edges showing
        dist, _ = cKDTree(q).query(pts[free], k=1)
        idx = np.flatnonzero(free)
        free[idx[dist <= half]] = False
    return np.count_nonzero(free) <= fraction * pts.shape[0]


def invisible_legend_entries(fig: Any, fraction: float = 0.02) -> list[str]:
    """Legend entries whose handle draws nothing, or whose curve (the data lines of the same
    colour and style) is everywhere (but ``fraction`` of its points) under later lines."""
    _renderer(fig)
    bad = []
    lines = [(ax, ln) for ax in fig.get_axes() for ln in _data_lines(ax)]
    for lg in _legends(fig):
        for handle, text in zip(lg.legend_handles, lg.get_texts()):
            label = text.get_text()
            if handle is None or not _drawn(handle):
                bad.append(f"legend entry {label!r}: its handle draws nothing")
                continue
            if not isinstance(handle, Line2D):
                continue
            same = [(ax, ln) for ax, ln in lines if _key(ln) == _key(handle)]
            if not same:
                continue  # a proxy artist (e.g. a style key) with no curve of its own
            visible = False
            for ax, ln in same:
                axlines = _data_lines(ax)
                k = axlines.index(ln)
                over = [o for j, o in enumerate(axlines) if o is not ln and (
                    o.get_zorder() > ln.get_zorder()
                    or (o.get_zorder() == ln.get_zorder() and j > k))]
                if not _hidden(ln, over, fraction):
                    visible = True
                    break
            if not visible:
                bad.append(f"legend entry {label!r}: its curve is hidden under other curves")
    return bad


def _has_data(ax: Any) -> bool:
    return bool(_data_lines(ax) or ax.collections or ax.images or ax.patches)


def _label(ax: Any, which: str) -> str:
    """The axis label that names ``ax``'s x or y axis: its own, one of an axes sharing that
    axis, or the (sub)figure's ``supxlabel``/``supylabel``."""
    own = getattr(ax, f"get_{which}label")()
    if own.strip():
        return own
    shared = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    for other in shared.get_siblings(ax):
        text = getattr(other, f"get_{which}label")()
        if text.strip():
            return text
    sup = getattr(ax.get_figure(root=False), f"_sup{which}label", None)
    return sup.get_text() if sup is not None else ""


def unlabelled_axes(fig: Any) -> list[str]:
    """Axes with data whose x or y label is missing or has no unit in () or []."""
    bad = []
    for ax in fig.get_axes():
        if not ax.get_visible() or not ax.axison or not _has_data(ax):
            continue
        bar = getattr(ax, "_colorbar", None)  # a colour bar names its long axis only
        sides = ("x", "y") if bar is None else (
            ("y",) if bar.orientation == "vertical" else ("x",))
        for which in sides:
            axis = ax.xaxis if which == "x" else ax.yaxis
            if not axis.get_visible():
                continue
            text = _label(ax, which)
            if not UNIT.search(text.strip()):
                bad.append(f"axes {ax.get_title()!r}: {which} label {text!r} names no unit "
                           "in () or []")
    return bad


CHECKS = (overlapping_texts, texts_on_lines, covered_lines, invisible_legend_entries,
          unlabelled_axes)


def problems(fig: Any) -> list[str]:
    """Every problem every check finds on ``fig``."""
    return [p for check in CHECKS for p in check(fig)]
