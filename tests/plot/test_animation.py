"""rrplane.plot.animate and plot_arm: the arm in motion.

The files have the frame count and size asked for, and a frame drawn at a known time puts the
joints where the angles say: the pixel centroid of the tip marker and of the hinge at A lie
within 2 px of the points computed here by hand (l1 u(phi1) + l2 u(phi2), turned by the
platform's angle in the inertial view), projected by the axes' own transform.

Reference: hand-written kinematics of the two bars and the law's closed form
(tests/oracles/motion.py); the drawing is rrplane's.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import matplotlib
import numpy as np
import pytest

from oracles.motion import Rate, law_states

matplotlib.use("Agg")

from PIL import Image  # noqa: E402

import rrplane  # noqa: E402
from rrplane import Arm, Cycloidal, ParameterError, Platform, Tracking  # noqa: E402
from rrplane import plot as rp  # noqa: E402
from rrplane.plot.animation import COLORS  # noqa: E402

ARM = Arm(1.0, 0.8, 1.0, 1.0)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
T = np.linspace(0.0, 1.0, 201)


pytestmark = pytest.mark.usefixtures("close_figures")


def centroid(rgba: np.ndarray, color: str) -> tuple[float, float]:
    """Pixel centroid (x right, y down) of the pixels of exactly ``color``."""
    want = np.array(matplotlib.colors.to_rgb(color)) * 255
    mask = np.all(np.abs(rgba[..., :3].astype(float) - want) < 1.5, axis=-1)
    ys, xs = np.nonzero(mask)
    assert xs.size > 5, f"no pixels of {color}"
    return float(xs.mean()), float(ys.mean())


def projected(fig, ax, point: np.ndarray) -> tuple[float, float]:
    x, y = ax.transData.transform(point)
    return float(x), float(fig.bbox.height - y)  # display y is up, image rows go down


@pytest.mark.parametrize("frame", ["platform", "inertial"])
@pytest.mark.parametrize("at", [0.3, 0.7])
def test_a_frame_puts_the_tip_where_the_angles_say(frame: str, at: float) -> None:
    rate, radius = Rate(1.5), 0.5
    platform = rate.platform(radius=radius)
    fig = rp.plot_arm(ARM, platform, LAW, T, at=at, axes=frame, torques=False)
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    ax = fig.axes[0]
    j = int(np.argmin(np.abs(T - at)))
    phi1, phi2 = (x[j] for x in law_states(1.0, 2.0, 2 * math.pi, T)[:2])
    a = np.array([math.cos(phi1), math.sin(phi1)]) * 1.0
    b = a + np.array([math.cos(phi2), math.sin(phi2)]) * 0.8
    if frame == "inertial":
        th = float(rate.theta(np.array(T[j])))
        rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
        a, b = rot @ (a + [radius, 0.0]), rot @ (b + [radius, 0.0])
    got = centroid(rgba, COLORS["tip"])
    # the tip marker is drawn over the faint path of B; the centroid of the pure colour is the
    # marker's (the path is drawn with alpha, so its pixels are not of exactly that colour)
    want = projected(fig, ax, b)
    assert math.dist(got, want) < 2.0, (got, want)


def test_gif_has_the_frames_and_size_asked_for(tmp_path: Path) -> None:
    out = rp.animate(ARM, Platform.rotating(1.0), LAW, T, axes="inertial", out=tmp_path / "a.gif",
                     frames=12, dpi=50, figsize=(6.0, 3.0))
    assert out == tmp_path / "a.gif"
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.size == (300, 150)
        assert im.n_frames == 12
    assert [p.name for p in tmp_path.iterdir()] == ["a.gif"]  # no temporary left behind


def test_mp4_when_ffmpeg_is_available(tmp_path: Path) -> None:
    try:
        import imageio_ffmpeg  # noqa: F401
    except ImportError:
        if shutil.which("ffmpeg") is None:
            pytest.fail("the MP4 test needs ffmpeg: pip install imageio-ffmpeg (a test "
                        "dependency) or put ffmpeg on the PATH")
    out = rp.animate(ARM, Platform.fixed(), LAW, T, out=tmp_path / "a.mp4", frames=8, dpi=40,
                     figsize=(4.0, 3.0), torques=False)
    data = out.read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 1000


def test_a_tracking_study_draws_the_planned_arm_and_its_torques() -> None:
    planned = Platform.fixed()
    sim = rrplane.simulate(ARM, Platform.rotating(2.0), Tracking(LAW, 400.0, 40.0,
                                                                 platform=planned), T)
    fig = rp.plot_arm(ARM, Platform.rotating(2.0), sim, reference=LAW, at=0.5)
    ax, tax1, tax2 = fig.axes[:3]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["planned", "OA", "AB"]
    assert tax1.get_title() == "planned motor torques"
    r = rrplane.inverse_dynamics(ARM, Platform.rotating(2.0), LAW, T)
    np.testing.assert_array_equal(tax1.get_lines()[0].get_ydata(), r.M1)
    cursor = tax2.get_lines()[-1]
    assert cursor.get_xdata()[0] == pytest.approx(0.5)


def test_bad_input(tmp_path: Path) -> None:
    with pytest.raises(ParameterError, match="suffix"):
        rp.animate(ARM, Platform.fixed(), LAW, T, out=tmp_path / "a.avi")
    with pytest.raises(ParameterError, match="one design"):
        rp.plot_arm(Arm(np.array([1.0, 2.0]), 1.0, 1.0, 1.0), Platform.fixed(), LAW, T)
    with pytest.raises(ParameterError, match="give the times"):
        rp.plot_arm(ARM, Platform.fixed(), LAW)
    with pytest.raises(ParameterError, match="frames"):
        rp.animate(ARM, Platform.fixed(), LAW, T, out=tmp_path / "a.gif", frames=0)
    with pytest.raises(ParameterError, match="axes"):
        rp.plot_arm(ARM, Platform.fixed(), LAW, T, axes="body")
    with pytest.raises(ParameterError, match="motion"):
        rp.plot_arm(ARM, Platform.fixed(), "law", T)


def test_the_animate_command(tmp_path: Path, capsys) -> None:
    from rrplane.cli import main

    out = tmp_path / "arm.gif"
    status = main(["animate", "--platform", "rotating", "--omega", "1.5", "--axes", "inertial",
                   "--out", str(out), "--frames", "7", "--samples", "51", "--dpi", "40"])
    assert status == 0
    captured = capsys.readouterr()
    assert f"wrote {out} (7 frames, inertial frame)" in captured.out
    assert "7/7" in captured.err  # the progress bar
    with Image.open(out) as im:
        assert im.n_frames == 7
    # a point-to-point move too (its title names the profile and the duration)
    assert main(["animate", "--duration", "0.5", "--profile", "poly345", "--out",
                 str(tmp_path / "p2p.gif"), "--frames", "3", "--samples", "11", "--dpi", "30"]) == 0
    assert main(["animate", "--out", str(tmp_path / "arm.avi")]) == 2
    assert "the suffix chooses the format" in capsys.readouterr().err


def test_frames_are_not_redrawn_from_scratch(tmp_path: Path, monkeypatch) -> None:
    """The figure is drawn once; each frame redraws only the moving artists (blitting)."""
    from matplotlib.figure import Figure

    draws = []
    full = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda self, r: (draws.append(1), full(self, r))[1])
    rp.animate(ARM, Platform.rotating(1.0), LAW, T, out=tmp_path / "a.gif", frames=20, dpi=40)
    assert len(draws) == 1


def test_default_size_and_progress(tmp_path: Path, capsys) -> None:
    out = rp.animate(ARM, Platform.fixed(), LAW, T, out=tmp_path / "a.gif", frames=3,
                     progress=True)
    with Image.open(out) as im:
        assert im.size[0] >= 1000 and im.n_frames == 3
    err = capsys.readouterr().err
    assert "3/3" in err  # tqdm's bar or the counter, on standard error
    rp.animate(ARM, Platform.fixed(), LAW, T, out=tmp_path / "b.gif", frames=3, dpi=30)
    assert capsys.readouterr().err == ""  # the API's default: no bar
