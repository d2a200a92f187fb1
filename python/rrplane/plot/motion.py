"""Figures of the motion: the prescribed angles, rates and accelerations (:func:`plot_motion`)
and a simulated motion with its tracking errors (:func:`plot_simulation`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import ParameterError
from ..model import LAWS, AngleSeries, JointStates

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

    from ..dynamics.forward import SimulationResult
from .style import (
    BARS,
    QUANTITIES,
    _batch_index,
    _figure,
    _item_label,
    _legend,
    _named,
    _style,
    _styled,
    _suptitle,
)

# --------------------------------------------------------------------------------------------
# motion


def _states_and_times(
    item: Any, t: ArrayLike | None
) -> tuple[JointStates | AngleSeries, NDArray[np.float64]]:
    """The joint states and times of one series (JointStates + t, or an object with both)."""
    states: JointStates | AngleSeries
    times: ArrayLike | None
    if isinstance(item, LAWS):  # a law (Cycloidal, PointToPoint, SplineLaw): its states at t
        if t is None:
            raise ValueError("plot_motion: give the times t at which to plot the motion law")
        states = item.states(t)
        times = t
    elif isinstance(item, JointStates):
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
            f"plot_motion: expected rrplane.JointStates, a motion law, a SimulationResult or a "
            "result with .states and .t, "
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
    data : JointStates or Cycloidal or PointToPoint or SplineLaw or SimulationResult or mapping
        A :class:`rrplane.JointStates` or a motion law (with ``t``), a
        :class:`rrplane.SimulationResult`
        (angles and rates, at its own ``t``), an object with ``.states`` and ``.t``, or a
        mapping ``{label: any of these}`` for one line per case. States with batch axes draw
        one line per design. Series that are identical in every plotted quantity are drawn
        once, with one legend entry naming them (``all 5 cases (identical)``).
    t : array_like or None, optional
        Times of the samples (s), for JointStates and laws.
    quantities : str or sequence of str or None, optional
        ``"angles"``, ``"rates"``, ``"accelerations"`` or a sequence of them: one row each.
        Default: all three, or angles and rates when a series has no accelerations (a
        simulation result).
    title : str or None, optional
        Figure title.
    figsize : tuple of two float or None, optional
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
    # series identical in every plotted quantity (the same relative motion on several
    # platforms, by construction) are drawn once, with one legend entry naming them all
    groups: dict[bytes, tuple[list[str], Any, NDArray[np.float64], tuple[int, ...]]] = {}
    n_items = 0
    for label, states, times in series:
        for index in _batch_index(states.shape[:-1]):
            name = _item_label(label, index)
            name = name if name is not None else f"case {n_items + 1}"
            key = np.concatenate(
                [times] + [np.asarray(getattr(states, f"{QUANTITIES[q][0]}{b + 1}")[index],
                                      dtype=float).ravel() for q in rows for b in range(2)]
            ).tobytes()
            groups.setdefault(key, ([], states, times, index))[0].append(name)
            n_items += 1
    handles: list[Any] = []
    labels: list[str] = []
    for k, (names, states, times, index) in enumerate(groups.values()):
        for r, q in enumerate(rows):
            stem = QUANTITIES[q][0]
            for b in range(2):
                y = getattr(states, f"{stem}{b + 1}")[index]
                (line,) = axes[r, b].plot(times, y, **_style(k))
        if labelled:
            handles.append(line)
            if len(names) == 1:
                labels.append(names[0])
            elif len(names) == n_items:
                labels.append(f"all {n_items} cases (identical)")
            else:
                labels.append(", ".join(names) + " (identical)")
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
        _suptitle(fig, title)
    return fig


@_styled
def plot_simulation(
    result: SimulationResult,
    reference: JointStates | None = None,
    errors: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None,
    title: str | None = None,
) -> Figure:
    """The simulated angles, with the reference law's and the tracking errors when given.

    Parameters
    ----------
    result : SimulationResult
        The simulation (a single design).
    reference : JointStates or None, optional
        The reference motion at ``result.t``, drawn as a wide grey line under the
        simulated one (visible around it where the two agree).
    errors : tuple of two numpy.ndarray or None, optional
        Tracking errors ``(e1, e2)`` (rad) at ``result.t``, drawn in a second row.
    title : str or None, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        One column per bar; one row of angles, and one of errors when given.
    """
    nrows = 1 if errors is None else 2
    height = 2.4 * nrows + (0.5 if reference is not None else 0.0) + 0.3
    fig, axes = _figure(nrows, 2, (7.0, height), sharex="col")
    handles: list[Any] = []
    for b in range(2):
        ax = axes[0, b]
        lines = []
        if reference is not None:
            # wide and pale underneath: visible beside the simulation, and around it where
            # the arm tracks the law exactly
            lines += ax.plot(result.t, getattr(reference, f"phi{b + 1}"), color="0.7",
                             linewidth=4.0, solid_capstyle="butt")
        lines += ax.plot(result.t, getattr(result, f"phi{b + 1}"), **_style(0))
        ax.set_title(BARS[b])
        ax.set_ylabel(f"$\\varphi_{b + 1}$ (rad)")
        handles = lines
        if errors is not None:
            axes[1, b].plot(result.t, errors[b], color="C3")
            axes[1, b].axhline(0.0, color="0.3", linewidth=0.6)
            axes[1, b].set_ylabel(f"$e_{b + 1}$ (rad)")
        axes[nrows - 1, b].set_xlabel("t (s)")
    if reference is not None:
        _legend(fig, handles, ["reference (law)", "simulated"])
    if title:
        _suptitle(fig, title)
    return fig
