"""The arm in motion: one frame as a figure (:func:`plot_arm`) and a GIF or MP4 of the whole
motion (:func:`animate`), with the motor torques drawn alongside.

The bars' positions come from :func:`rrplane.kinematics` (computed in the core); this module
only draws them. In the platform view the platform's axes stay put and the arm moves on them;
in the inertial view the platform's axes (and, with a hinge offset, O) turn with the platform's
angle. A tracking study draws the planned arm (``reference``) as a grey ghost behind the
simulated one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._io import atomic_path
from .._params import (
    FRAMES,
    Default,
    as_choice,
    as_count,
    as_real,
    as_times,
    renamed_keyword,
)
from ..errors import ParameterError
from ..model import LAWS, AngleSeries, Arm, JointStates, Law, Platform
from . import _frames
from . import style as checks
from .style import STYLE, _styled, _suptitle

if TYPE_CHECKING:  # pragma: no cover - typing only
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    from ..dynamics.inverse import InverseResult

__all__ = ["animate", "arm_animation", "plot_arm"]

#: Colours of the drawing: bars, hinges, the tip B, the planned (ghost) arm, platform axes.
COLORS: dict[str, str] = {"bar1": "#4c72b0", "bar2": "#dd8452", "hinge": "black",
                          "tip": "#d62728", "ghost": "0.65", "x1": "#c44e52", "y1": "#55a868"}
WRITERS: tuple[str, ...] = ("gif", "mp4")


@dataclass(frozen=True)
class _Track:
    """Positions over the frames of one arm: O, A, B (m, shape (frames, 2)) and theta."""

    o: NDArray[np.float64]
    a: NDArray[np.float64]
    b: NDArray[np.float64]
    theta: NDArray[np.float64]


def _states(motion: Any, t: NDArray[np.float64] | None) -> tuple[
        JointStates | Law, NDArray[np.float64], NDArray[np.float64] | None]:
    """The motion as something kinematics takes, its times, and a simulated platform angle."""
    if isinstance(motion, LAWS):
        if t is None:
            raise ParameterError("t: give the times of the animation (s) for a motion law")
        return motion, t, None
    if isinstance(motion, JointStates):
        if t is None:
            raise ParameterError("t: give the times of the joint states (s)")
        return motion, t, None
    if isinstance(motion, AngleSeries) and hasattr(motion, "t"):  # a SimulationResult
        times = np.asarray(motion.t, dtype=float) if t is None else t
        zeros = np.zeros_like(motion.phi1)
        states = JointStates(motion.phi1, motion.phi2, motion.dphi1, motion.dphi2, zeros, zeros)
        theta = getattr(motion, "theta", None)  # a free platform's simulated angle
        return states, times, None if theta is None else np.asarray(theta, dtype=float)
    raise ParameterError(f"motion = {type(motion).__name__}: expected rrplane.Cycloidal, "
                         "PointToPoint, SplineLaw, JointStates or a SimulationResult")


def _track(arm: Arm, platform: Platform, motion: Any, t: NDArray[np.float64] | None,
           frame: str) -> tuple[_Track, NDArray[np.float64]]:
    from ..dynamics.points import kinematics

    states, times, theta_sim = _states(motion, t)
    # a simulated free platform's angle is the simulation's; the relative kinematics do not
    # depend on the platform, so they are taken on a fixed one (a free platform's kinematics
    # accept a law only)
    on = Platform.fixed() if platform.kind == "free" and theta_sim is not None else platform
    k = kinematics(arm, on, states, times, axes="platform")
    if k.A.x.ndim != 1:
        raise ParameterError(f"animate: one design at a time; the arm, platform and motion "
                             f"broadcast to the batch shape {k.A.x.shape[:-1]}")
    theta = k.theta if theta_sim is None else theta_sim.reshape(k.theta.shape)
    a = np.stack((k.A.x, k.A.y), axis=-1)
    b = np.stack((k.B.x, k.B.y), axis=-1)
    o = np.zeros_like(a)
    if frame == "inertial":
        # the relative positions rotated by the platform's angle about the axis, O at R e1
        radius = float(np.broadcast_to(np.asarray(platform.radius, dtype=float), ()).item())
        c, s = np.cos(theta), np.sin(theta)

        def turn(p: NDArray[np.float64]) -> NDArray[np.float64]:
            x = radius + p[:, 0]
            return np.stack((c * x - s * p[:, 1], s * x + c * p[:, 1]), axis=-1)

        o, a, b = turn(o), turn(a), turn(b)
    return _Track(o, a, b, theta), times


def _frame_samples(n_times: int, frames: int | None) -> NDArray[np.intp]:
    count = n_times if frames is None else min(frames, n_times)
    return np.unique(np.linspace(0, n_times - 1, max(1, count)).round().astype(np.intp))


class _Drawing:
    """The figure of the animation and the artists each frame moves."""

    def __init__(self, arm: Arm, track: _Track, times: NDArray[np.float64], frame: str,
                 ghost: _Track | None, torques: InverseResult | None,
                 torque_label: str, title: str | None, figsize: tuple[float, float]) -> None:
        import matplotlib.pyplot as plt

        self.track, self.times, self.ghost, self.frame = track, times, ghost, frame
        with_trace = torques is not None
        self.fig = plt.figure(figsize=figsize, layout="constrained")
        if with_trace:
            grid = self.fig.add_gridspec(2, 2, width_ratios=(1.25, 1.0))
            self.ax = self.fig.add_subplot(grid[:, 0])
            self.tax = [self.fig.add_subplot(grid[0, 1]), self.fig.add_subplot(grid[1, 1])]
        else:
            self.ax = self.fig.add_subplot(1, 1, 1)
            self.tax = []
        ax = self.ax
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title("inertial frame (axis at the origin)" if frame == "inertial"
                     else "platform frame (O at the origin)", fontsize=STYLE["axes.titlesize"])
        pts = [track.o, track.a, track.b] + ([ghost.o, ghost.a, ghost.b] if ghost else [])
        allp = np.concatenate(pts)
        reach = float(arm_reach(arm))
        self.reach = reach
        # O travelling far beyond the arm's reach (a station's orbit): the view follows O
        span = float(np.max(np.ptp(track.o, axis=0)))
        self.follow = span > 4.0 * reach
        if self.follow:
            ax.set_title("inertial frame, following O (the axis is "
                         f"{np.hypot(*track.o[0]):.4g} m away)", fontsize=STYLE["axes.titlesize"])
        else:
            lo, hi = allp.min(axis=0), allp.max(axis=0)
            mid, half = (lo + hi) / 2, 0.5 * float(np.max(hi - lo)) + 0.12 * reach
            ax.set_xlim(mid[0] - half, mid[0] + half)
            ax.set_ylim(mid[1] - half, mid[1] + half)
        self.axis_len = 0.3 * reach
        if frame == "inertial":
            ax.plot([0.0], [0.0], marker="+", color="black", markersize=10, linestyle="none")
        (self.x1,) = ax.plot([], [], color=COLORS["x1"], linewidth=1.2)
        (self.y1,) = ax.plot([], [], color=COLORS["y1"], linewidth=1.2)
        if ghost is not None:
            (self.ghost_line,) = ax.plot([], [], color=COLORS["ghost"], linewidth=4.0,
                                         solid_capstyle="round", label="planned")
        (self.bar1,) = ax.plot([], [], color=COLORS["bar1"], linewidth=4.0,
                               solid_capstyle="round", label="OA")
        (self.bar2,) = ax.plot([], [], color=COLORS["bar2"], linewidth=4.0,
                               solid_capstyle="round", label="AB")
        (self.hinges,) = ax.plot([], [], "o", color=COLORS["hinge"], markersize=5)
        (self.tip,) = ax.plot([], [], "o", color=COLORS["tip"], markersize=6)
        (self.path,) = ax.plot([], [], color=COLORS["tip"], linewidth=0.8, alpha=0.5)
        ax.legend(loc="upper right", fontsize=STYLE["legend.fontsize"] - 1)
        self.clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top",
                             fontsize=STYLE["xtick.labelsize"],
                             bbox=dict(facecolor="white", alpha=0.8, linewidth=0))
        self.cursors = []
        if torques is not None:
            for b, (tax, m) in enumerate(zip(self.tax, (torques.M1, torques.M2))):
                tax.plot(torques.t, m, color=COLORS["bar1" if b == 0 else "bar2"])
                tax.axhline(0.0, color="0.3", linewidth=0.6)
                tax.set_ylabel(f"$M_{b + 1}$ (N m)")
                self.cursors.append(tax.axvline(float(times[0]), color="black", linewidth=0.8))
                tax.set_xlabel("t (s)")
            self.tax[0].set_title(torque_label, fontsize=STYLE["axes.titlesize"])
        if title:
            _suptitle(self.fig, title)

    def draw(self, j: int) -> list[Any]:
        """Move every artist to sample ``j``."""
        tr = self.track
        o, a, b = tr.o[j], tr.a[j], tr.b[j]
        if self.follow:
            half = 1.15 * self.reach
            self.ax.set_xlim(o[0] - half, o[0] + half)
            self.ax.set_ylim(o[1] - half, o[1] + half)
        self.bar1.set_data([o[0], a[0]], [o[1], a[1]])
        self.bar2.set_data([a[0], b[0]], [a[1], b[1]])
        self.hinges.set_data([o[0], a[0]], [o[1], a[1]])
        self.tip.set_data([b[0]], [b[1]])
        self.path.set_data(tr.b[: j + 1, 0], tr.b[: j + 1, 1])
        th = float(tr.theta[j]) if self.frame == "inertial" else 0.0
        e1 = np.array([np.cos(th), np.sin(th)]) * self.axis_len
        e2 = np.array([-np.sin(th), np.cos(th)]) * self.axis_len
        self.x1.set_data([o[0], o[0] + e1[0]], [o[1], o[1] + e1[1]])
        self.y1.set_data([o[0], o[0] + e2[0]], [o[1], o[1] + e2[1]])
        moved = [self.bar1, self.bar2, self.hinges, self.tip, self.path, self.x1, self.y1,
                 self.clock]
        if self.ghost is not None:
            g = self.ghost
            self.ghost_line.set_data([g.o[j, 0], g.a[j, 0], g.b[j, 0]],
                                     [g.o[j, 1], g.a[j, 1], g.b[j, 1]])
            moved.append(self.ghost_line)
        text = f"t = {self.times[j]:.3f} s"
        if self.frame == "inertial":
            text += f", platform at {np.degrees(th):.4g}°"
        self.clock.set_text(text)
        for c in self.cursors:
            c.set_xdata([float(self.times[j])] * 2)
            moved.append(c)
        return moved


def arm_reach(arm: Arm) -> float:
    """The largest l1 + l2 of the arm (m)."""
    return float(np.max(np.asarray(arm.l1, dtype=float) + np.asarray(arm.l2, dtype=float)))


def _prepare(arm: Arm, platform: Platform, motion: Any, t: ArrayLike | None, frame: str,
             reference: Any, torques: InverseResult | None | bool, title: str | None,
             figsize: tuple[float, float] | None) -> _Drawing:
    from ..dynamics.inverse import InverseResult, inverse_dynamics

    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm")
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform")
    frame = as_choice("axes", frame, FRAMES)
    times = None if t is None else as_times(t, "t")
    track, times = _track(arm, platform, motion, times, frame)
    ghost = None
    if reference is not None:
        if not isinstance(reference, (*LAWS, JointStates)):
            raise ParameterError(f"reference = {type(reference).__name__}: expected the "
                                 "planned motion (rrplane.Cycloidal, PointToPoint, "
                                 "SplineLaw or JointStates)")
        ghost, _ = _track(arm, platform, reference, times, frame)
    label = "motor torques"
    result: InverseResult | None = None
    if isinstance(torques, InverseResult):
        result = checks._torques_of(torques, times)
    elif torques is True or torques is None:
        law = motion if isinstance(motion, (*LAWS, JointStates)) else reference
        if law is not None:
            result = inverse_dynamics(arm, platform, law, times)
            label = "motor torques" if law is motion else "planned motor torques"
    elif torques is not False:
        raise ParameterError(f"torques = {torques!r}: expected an InverseResult, True or False")
    size = checks._check_figsize(figsize) or ((9.5, 4.6) if result is not None else (5.6, 5.0))
    return _Drawing(arm, track, times, frame, ghost, result, label, title, size)


#: ``axes``'s default (its identity tells a given ``axes=`` from the default).
_PLATFORM: Literal["platform", "inertial"] = Default("platform")  # type: ignore[assignment]


@_styled
def plot_arm(
    arm: Arm,
    platform: Platform,
    motion: Any,
    t: ArrayLike | None = None,
    *,
    at: float | None = None,
    axes: Literal["platform", "inertial"] = _PLATFORM,
    reference: Law | JointStates | None = None,
    torques: InverseResult | bool | None = None,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
    frame: str | None = None,
) -> Figure:
    """The arm drawn at one instant, as :func:`animate` shows it.

    The frame is the one at the sample nearest ``at``.

    Parameters
    ----------
    arm, platform : Arm, Platform
        One design (no batch axes).
    motion : Cycloidal, PointToPoint, SplineLaw, JointStates or SimulationResult
        The motion: a law or joint states (with ``t``), or a simulation (its own ``t``).
    t : array_like, optional
        Times (s) of a law or of joint states.
    at : float, optional
        The instant drawn (s); default the first sample.
    axes : {"platform", "inertial"}
        Seen from the platform (O at the origin, the platform's axes fixed) or from the
        inertial frame (the rotation axis at the origin, the platform turning).
    reference : Cycloidal, PointToPoint, SplineLaw or JointStates, optional
        A planned motion drawn as a grey arm behind (a tracking study).
    torques : InverseResult or bool, optional
        The torque traces beside the arm: default the inverse dynamics of the motion (or of
        ``reference`` for a simulation); False draws none.
    title : str, optional
        Figure title.
    figsize : (float, float), optional
        Inches.
    frame : str or None, optional
        Deprecated spelling of ``axes`` (one release, with a DeprecationWarning).

    Returns
    -------
    matplotlib.figure.Figure
        The arm on its platform, with the torque traces beside it.
    """
    axes = renamed_keyword("plot_arm", "frame", "axes", frame, axes, _PLATFORM)
    drawing = _prepare(arm, platform, motion, t, axes, reference, torques, title, figsize)
    drawing.draw(0 if at is None else checks._nearest_sample(drawing.times, at))
    return drawing.fig


@_styled
def animate(
    arm: Arm,
    platform: Platform,
    motion: Any,
    t: ArrayLike | None = None,
    *,
    axes: Literal["platform", "inertial"] = _PLATFORM,
    out: str | os.PathLike[str] = "arm.gif",
    reference: Law | JointStates | None = None,
    torques: InverseResult | bool | None = None,
    frames: int | None = 100,
    fps: int = 20,
    dpi: float = 110.0,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
    progress: bool = False,
    frame: str | None = None,
) -> Path:
    """Write the arm's motion as an animated GIF (Pillow) or MP4 (ffmpeg).

    Parameters
    ----------
    arm, platform : Arm, Platform
        One design (no batch axes), as for :func:`plot_arm`.
    motion : Cycloidal, PointToPoint, SplineLaw, JointStates or SimulationResult
        The motion, as for :func:`plot_arm`.
    t : array_like, optional
        Times (s) of a law or of joint states.
    axes : {"platform", "inertial"}
        The view, as for :func:`plot_arm`.
    out : str or path-like
        The file written; its suffix chooses the format: ``.gif`` (always available) or
        ``.mp4`` (needs ffmpeg: on the PATH, or from the ``imageio-ffmpeg`` package).
    reference : Cycloidal, PointToPoint, SplineLaw or JointStates, optional
        A planned motion drawn as a grey arm behind.
    torques : InverseResult or bool, optional
        The torque traces beside the arm, as for :func:`plot_arm`.
    frames : int, optional
        Number of frames, spread evenly over the samples (default 100; None: every sample).
    fps : int
        Frames per second of the file.
    dpi : float
        Pixels per inch: the frame is ``figsize * dpi`` pixels (default 110: 1045 x 506 with
        the torque traces).
    title : str, optional
        Figure title.
    figsize : (float, float), optional
        Inches.
    progress : bool, optional
        Show a progress bar over the frames on standard error (tqdm's when installed, else
        a counter); ``rrplane animate`` shows it.
    frame : str or None, optional
        Deprecated spelling of ``axes`` (one release, with a DeprecationWarning).

    Returns
    -------
    pathlib.Path
        The file written (atomically: a failure leaves no partial file). The figure is
        drawn once and each frame redraws only what moves (:mod:`rrplane.plot._frames`).

    Raises
    ------
    ParameterError
        A bad design, motion, frame, format or count.
    """
    import matplotlib.pyplot as plt

    axes = renamed_keyword("animate", "frame", "axes", frame, axes, _PLATFORM)
    path = checks._check_out_dir(Path(out))
    fmt = as_choice("out's suffix", path.suffix.lower().lstrip("."), WRITERS)
    fps = int(as_count("fps", fps, least=1) or 1)
    dpi = float(as_real("dpi", dpi, positive=True) or 0.0)
    if fmt == "mp4":
        _frames.ffmpeg()  # first: a missing ffmpeg fails before any figure exists
    drawing, order = _drawing(arm, platform, motion, t, axes, reference, torques, frames,
                              title, figsize, dpi)
    try:
        with atomic_path(path) as tmp:
            _frames.write(drawing.fig, drawing.draw, order, drawing.follow, Path(tmp), fmt,
                          fps, dpi, progress)
    finally:
        plt.close(drawing.fig)
    return path


def arm_animation(
    arm: Arm,
    platform: Platform,
    motion: Any,
    t: ArrayLike | None = None,
    *,
    axes: Literal["platform", "inertial"] = _PLATFORM,
    reference: Law | JointStates | None = None,
    torques: InverseResult | bool | None = None,
    frames: int | None = 100,
    fps: int = 20,
    title: str | None = None,
    figsize: tuple[float, float] | None = None,
    frame: str | None = None,
) -> FuncAnimation:
    """The arm's motion as a matplotlib animation, for a notebook or a gallery page.

    :func:`animate` writes the same animation to a file; this returns it unsaved, so that
    Jupyter (``anim.to_jshtml()``) or sphinx-gallery can embed it.

    Parameters
    ----------
    arm, platform : Arm, Platform
        One design (no batch axes), as for :func:`plot_arm`.
    motion : Cycloidal, PointToPoint, SplineLaw, JointStates or SimulationResult
        The motion, as for :func:`plot_arm`.
    t : array_like, optional
        Times (s) of a law or of joint states.
    axes : {"platform", "inertial"}
        The view, as for :func:`plot_arm`.
    reference : Cycloidal, PointToPoint, SplineLaw or JointStates, optional
        A planned motion drawn as a grey arm behind.
    torques : InverseResult or bool, optional
        The torque traces beside the arm, as for :func:`plot_arm`.
    frames : int, optional
        Number of frames, spread evenly over the samples (default 100; None: every sample).
    fps : int
        Frames per second when played.
    title : str, optional
        Figure title.
    figsize : (float, float), optional
        Inches.
    frame : str or None, optional
        Deprecated spelling of ``axes`` (one release, with a DeprecationWarning).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The animation; its figure stays open until the caller closes it.

    Raises
    ------
    ParameterError
        A bad design, motion, frame or count.
    """
    axes = renamed_keyword("arm_animation", "frame", "axes", frame, axes, _PLATFORM)
    return _animation(arm, platform, motion, t, axes, reference, torques, frames, fps, title,
                      figsize)[0]


def _drawing(arm: Arm, platform: Platform, motion: Any, t: ArrayLike | None, frame: str,
             reference: Any, torques: Any, frames: int | None, title: str | None,
             figsize: tuple[float, float] | None,
             dpi: float | None = None) -> tuple[_Drawing, NDArray[np.intp]]:
    """The drawing and the samples of its frames (checked arguments, frames chosen).

    With ``dpi`` the frame's pixel size is checked before anything is drawn.
    """
    import matplotlib.pyplot as plt

    count = None if frames is None else as_count("frames", frames, least=1)
    drawing = _prepare(arm, platform, motion, t, frame, reference, torques, title, figsize)
    if dpi is not None:
        # matplotlib's renderers fail obscurely (an IndexError, a huge allocation) on a frame
        # of under a pixel or of more than Agg's 2**16 pixels a side: refuse such a dpi here
        inches = drawing.fig.get_size_inches()
        if not (float(np.min(inches)) * dpi >= 32 and float(np.max(inches)) * dpi <= 2**15):
            plt.close(drawing.fig)
            raise ParameterError(f"dpi = {dpi!r}: the frame would be {inches[0] * dpi:.3g} x "
                                 f"{inches[1] * dpi:.3g} pixels; expected 32 to 32768 a side")
    return drawing, _frame_samples(drawing.times.size, count)


def _animation(arm: Arm, platform: Platform, motion: Any, t: ArrayLike | None, frame: str,
               reference: Any, torques: Any, frames: int | None, fps: int, title: str | None,
               figsize: tuple[float, float] | None) -> tuple[FuncAnimation, Figure]:
    """The matplotlib animation of :func:`arm_animation` and the figure it draws on."""
    from matplotlib.animation import FuncAnimation

    fps = int(as_count("fps", fps, least=1) or 1)
    drawing, order = _drawing(arm, platform, motion, t, frame, reference, torques, frames,
                              title, figsize)
    anim = FuncAnimation(drawing.fig, lambda k: drawing.draw(int(order[k])),
                         frames=len(order), interval=1000.0 / fps, blit=False, repeat=False)
    return anim, drawing.fig
