"""Figures of the RR arm's motion, torques and parameter sweeps, styled like a paper's.

Usable from a notebook::

    import rrplane, rrplane.plot as rp
    r = rrplane.inverse_dynamics(arm, platform, law, t, frame="platform")
    rp.plot_motion(law.states(t), t)
    rp.plot_torques(r, terms=True)

Every function but :func:`animate` (which writes a GIF or MP4 and returns its path) returns a
:class:`matplotlib.figure.Figure` laid out with matplotlib's
constrained layout (no overlapping labels) and draws nothing itself. Importing this package does
not import :mod:`matplotlib.pyplot` and does not choose a backend: a notebook keeps its own, and
the command line selects Agg before it plots. :mod:`xarray` is only needed by
:func:`plot_sweep` and is imported there.

Nothing here computes dynamics: states come from :meth:`rrplane.Cycloidal.states` (or a
simulation), torques and their terms from :func:`rrplane.inverse_dynamics`; this module only
draws them.

Modules: :mod:`~rrplane.plot.style` (the shared style, :func:`save`),
:mod:`~rrplane.plot.motion` (:func:`plot_motion`, :func:`plot_simulation`),
:mod:`~rrplane.plot.torques` (:func:`plot_torques`), :mod:`~rrplane.plot.sweep`
(:func:`plot_sweep`), :mod:`~rrplane.plot.drives` (:func:`plot_operating_points`),
:mod:`~rrplane.plot.optimal` (:func:`plot_optimal`),
:mod:`~rrplane.plot.animation` (:func:`plot_arm`, :func:`animate`,
:func:`arm_animation`: the arm in motion, positions from :func:`rrplane.kinematics`).
"""

from .animation import animate, arm_animation, plot_arm
from .drives import plot_operating_points
from .loads import plot_loads
from .motion import plot_motion, plot_simulation
from .optimal import plot_optimal
from .style import (
    BARS,
    LINESTYLES,
    MOTORS,
    QUANTITIES,
    STYLE,
    TERM_COLORS,
    TERM_LABELS,
    save,
)
from .sweep import plot_sweep
from .torques import plot_torques

__all__ = [
    "BARS",
    "LINESTYLES",
    "MOTORS",
    "QUANTITIES",
    "STYLE",
    "TERM_COLORS",
    "TERM_LABELS",
    "animate",
    "arm_animation",
    "plot_arm",
    "plot_loads",
    "plot_motion",
    "plot_operating_points",
    "plot_optimal",
    "plot_simulation",
    "plot_sweep",
    "plot_torques",
    "save",
]
