"""The optimal motion against the textbook profiles (:func:`plot_optimal`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..dynamics.inverse import inverse_dynamics
from ..errors import ParameterError
from .style import _figure, _legend, _style, _styled, _suptitle

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.figure import Figure

    from ..design.optimize import OptimalMotion


@_styled
def plot_optimal(result: OptimalMotion, *, title: str | None = None,
                 figsize: tuple[float, float] = (10.0, 9.5)) -> Figure:
    """The torques of an optimal motion and of every textbook profile on the same move.

    Top row: ``M1(t)`` and ``M2(t)`` (N m), or the motor-side ``tau1``, ``tau2`` when the arm
    has drives, of the optimal law (thick) and of each profile of :data:`rrplane.PROFILES`
    (thin); middle row: the normalized profiles ``s_1``, ``s_2`` of the optimal law against the
    textbook ones; bottom row: the motors' joint angles ``q1 = phi1``, ``q2 = phi2 - phi1``
    (rad) with the move's range (dotted) and the joint limits (dashed red) if any. One legend
    below the panels gives each law's objective and what its move costs (docs/theory.md
    §20.4): the overshoots of ``phi1``, ``phi2``, ``q2``, the larger torque jump at the ends
    and the peak joint speeds.

    Parameters
    ----------
    result : OptimalMotion
        A result of :func:`rrplane.optimize_motion` (it carries its arm and platform).
    title : str or None, optional
        The figure's title (default: the objective and the gain over the best profile).
    figsize : tuple of float, optional
        Width and height (inches).

    Returns
    -------
    matplotlib.figure.Figure
        The figure.

    Raises
    ------
    ParameterError
        If ``result`` is not an :class:`~rrplane.optimize.OptimalMotion`.
    """
    from ..design.optimize import OBJECTIVE_UNITS, OptimalMotion
    from ..model import PointToPoint

    if not isinstance(result, OptimalMotion) or result.arm is None or result.platform is None:
        raise ParameterError(f"result = {type(result).__name__}: expected the OptimalMotion of "
                             "rrplane.optimize_motion", name="result", value=result)
    arm, platform = result.arm, result.platform
    law = result.law
    t = result.t
    drives = arm.drives is not None
    keys = ("tau1", "tau2") if drives else ("M1", "M2")
    fig, axes = _figure(3, 2, figsize)
    units = OBJECTIVE_UNITS[result.objective]
    tau = t / float(law.duration)
    handles: list[Any] = []
    labels: list[str] = []
    for n, (name, rep) in enumerate(result.reports.items()):
        motion: Any = law if name == "optimal" else PointToPoint(
            law.A1, law.A2, law.duration, profile=name, phi10=result.start[0],
            phi20=result.start[1])
        r = inverse_dynamics(arm, platform, motion, t)
        best = name == "optimal"
        # one colour and style per law in every row, so that one legend (below the panels,
        # never over a curve) names them all, with what each move costs
        style = dict(lw=2.4 if best else 0.9, alpha=1.0 if best else 0.75,
                     zorder=3 if best else 2,
                     **({"color": "k", "linestyle": "-"} if best else _style(n)))
        for j, key in enumerate(keys):
            (line,) = axes[0, j].plot(t, np.asarray(getattr(r, key)), **style)
        handles.append(line)
        if best:
            prof = law.profiles(tau)
            for j in (0, 1):
                axes[1, j].plot(tau, prof[j][0], **style)
        else:
            st = (motion.states(t).phi1, motion.states(t).phi2)
            for j, a in enumerate((law.A1, law.A2)):
                if float(a) != 0:
                    s = (np.asarray(st[j]) - result.start[j]) / float(a)
                    axes[1, j].plot(tau, s, **style)
        path = motion.states(t)
        labels.append(f"{name}: {result.objective} {rep.objective:.4g} {units}; over "
                      f"{_small(rep.overshoot1)}/{_small(rep.overshoot2)}/"
                      f"{_small(rep.overshoot_q2)} rad, jump "
                      f"{_small(max(rep.jump_start, rep.jump_end))} N m, |q'| "
                      f"{rep.qdot1_peak:.3g}/{rep.qdot2_peak:.3g} rad/s")
        for j, q in enumerate((path.phi1, np.asarray(path.phi2) - np.asarray(path.phi1))):
            axes[2, j].plot(t, np.asarray(q), **style)
    p0 = (float(law.phi10), float(law.phi20))
    ends = ((p0[0], p0[0] + float(law.A1)),
            (p0[1] - p0[0], p0[1] - p0[0] + float(law.A2) - float(law.A1)))
    for j in (0, 1):
        for v in ends[j]:
            axes[2, j].axhline(v, color="0.4", lw=0.8, ls=":", zorder=1)
        if result.joint_limits is not None:
            for v in result.joint_limits[j]:
                if np.isfinite(v):
                    axes[2, j].axhline(v, color="tab:red", lw=1.2, ls="--", zorder=1)
        axes[2, j].set_xlabel("t (s)")
        axes[2, j].set_ylabel(f"q{j + 1} (rad)")
    for j, key in enumerate(keys):
        axes[0, j].set_xlabel("t (s)")
        axes[0, j].set_ylabel(f"{key} (N m)")
        axes[1, j].set_xlabel("τ = t / duration (1)")
        axes[1, j].set_ylabel(f"$s_{j + 1}$, normalized profile (1)")
    # the costs: overshoot of phi1/phi2/q2, the larger end jump, the peak joint speeds
    _legend(fig, handles, labels, ncols=2)
    if title is None:
        title = (f"optimal motion ({result.objective}): {100 * result.improvement:.1f} % below "
                 f"the best textbook profile ({result.best_textbook})")
    _suptitle(fig, title)
    return fig


def _small(x: float) -> str:
    """A cost for a legend: 3 digits, rounding (below 1e-12) shown as 0."""
    return "0" if abs(x) < 1e-12 else f"{x:.3g}"
