"""The motors' operating points against their limits (:func:`plot_operating_points`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..dynamics.inverse import InverseResult
from ..errors import ParameterError
from .style import _figure, _legend, _styled, _suptitle

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure


@_styled
def plot_operating_points(result: InverseResult, drives: Any, *, title: str | None = None,
                          figsize: tuple[float, float] = (9.0, 4.0)) -> Figure:
    """Each motor's torque-speed points over the move against its limits.

    One panel per drive: the points ``(w_i(t), tau_i(t))`` of an inverse-dynamics result with
    drive trains, the peak torque limit (``+-torque_max``, dashed), the RMS torque limit
    (``+-torque_rms_max``, dotted) and the speed limit (``+-speed_max``, dash-dotted), their
    values in the panel's title, one legend below both panels.

    Parameters
    ----------
    result : InverseResult
        A result of :func:`rrplane.inverse_dynamics` for an arm with drives (one design:
        ``tau1`` of shape ``t.shape``).
    drives : tuple of Drive
        The arm's two drives (their limits are drawn; infinite ones are left out).
    title : str or None, optional
        The figure's title.
    figsize : tuple of float, optional
        Width and height (inches).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        For a result without drive trains or of more than one design.
    """
    if result.tau1 is None or result.tau2 is None or result.w1 is None or result.w2 is None:
        raise ParameterError("result: has no motor torques (an arm without drives)",
                             name="result", value=None)
    if np.ndim(result.tau1) != 1:
        raise ParameterError(f"result: tau1 has shape {np.shape(result.tau1)}; plot one "
                             "design", name="result", value=np.shape(result.tau1))
    fig, axes = _figure(1, 2, figsize)
    series = ((result.w1, result.tau1), (result.w2, result.tau2))
    kinds = (("torque_max", "--", "h", "peak torque limit ±torque_max", "|τ| ≤ {:.3g} N m"),
             ("torque_rms_max", ":", "h", "RMS torque limit ±torque_rms_max",
              "RMS ≤ {:.3g} N m"),
             ("speed_max", "-.", "v", "speed limit ±speed_max", "|w| ≤ {:.3g} rad/s"))
    keys: dict[str, Any] = {}  # legend entry -> handle: one legend below both panels
    for i, (ax, (w, tau), d) in enumerate(zip(axes[0], series, drives), 1):
        (pts,) = ax.plot(w, tau, ".", markersize=2, color="C0")
        keys.setdefault("operating points (w, τ)", pts)
        values = []
        for name, style, how, entry, said in kinds:
            value = float(np.max(getattr(d, name)))
            if not np.isfinite(value):
                continue
            values.append(said.format(value))
            line = ax.axhline if how == "h" else ax.axvline
            keys.setdefault(entry, line(value, linestyle=style, color="C3"))
            line(-value, linestyle=style, color="C3")
        ax.set_xlabel(f"rotor {i} speed $w_{i}$ (rad/s)")
        ax.set_ylabel(f"motor {i} torque $\\tau_{i}$ (N m)")
        ax.set_title(f"drive {i}" + (": " + ", ".join(values) if values else ""),
                     fontsize="small")
    _legend(fig, list(keys.values()), list(keys), ncols=2)
    if title:
        _suptitle(fig, title)
    return fig
