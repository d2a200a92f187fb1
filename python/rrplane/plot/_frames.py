"""Writing an animation's frames to a GIF or MP4 without redrawing the figure for each frame.

The figure is drawn once, with constrained layout, and its layout then frozen; what does not
move (axes, grid, labels, the torque curves) is kept as a background, and each frame restores
it and draws only the artists that move (blitting). A view that follows O redraws the whole
figure each frame (its limits move), still without the layout pass. The frames go to Pillow
(GIF) or to ffmpeg's standard input (MP4) as raw pixels.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ParameterError


def _progress(total: int, show: bool) -> tuple[Callable[[], None], Callable[[], None]]:
    """``(step, close)`` of a progress bar over ``total`` frames on standard error: tqdm's
    when installed, else a counter line; both do nothing when ``show`` is False."""
    if not show:
        return (lambda: None), (lambda: None)
    try:
        from tqdm import tqdm
    except ImportError:
        done = [0]

        def step() -> None:
            done[0] += 1
            sys.stderr.write(f"\rframes {done[0]}/{total}")
            sys.stderr.flush()

        def close() -> None:
            sys.stderr.write("\n")
            sys.stderr.flush()

        return step, close
    bar = tqdm(total=total, desc="frames", unit="frame", file=sys.stderr, leave=True)
    return (lambda: bar.update(1)), bar.close


def rendered(fig: Any, move: Callable[[int], Sequence[Any]], order: Any,
             follow: bool) -> Iterator[np.ndarray]:
    """The RGBA pixels (a view valid until the next frame) of each frame ``move(j)`` draws.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, at the frames' dpi.
    move : callable
        Moves the artists to sample ``j`` and returns those it moved.
    order : sequence of int
        The samples, one per frame.
    follow : bool
        The view's limits move with the frames: redraw the whole figure each frame.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    moving = list(move(int(order[0])))
    for artist in moving:
        artist.set_animated(not follow)
    canvas.draw()  # the layout, once; then frozen
    fig.set_layout_engine("none")
    background = None if follow else canvas.copy_from_bbox(fig.bbox)
    for j in order:
        moved = move(int(j))
        if background is None:
            canvas.draw()
        else:
            canvas.restore_region(background)
            for artist in moved:
                artist.axes.draw_artist(artist)
        yield np.asarray(canvas.buffer_rgba())


def write(fig: Any, move: Callable[[int], Sequence[Any]], order: Any, follow: bool,
          path: Path, fmt: str, fps: int, dpi: float, progress: bool) -> None:
    """Write the frames to ``path`` (a temporary name, renamed by the caller) as ``fmt``."""
    fig.set_dpi(dpi)
    step, close = _progress(len(order), progress)
    try:
        if fmt == "gif":
            _gif(rendered(fig, move, order, follow), path, fps, step)
        else:
            _mp4(fig, rendered(fig, move, order, follow), path, fps, dpi, step)
    finally:
        close()


def _gif(frames: Iterator[np.ndarray], path: Path, fps: int, step: Callable[[], None]) -> None:
    from PIL import Image

    images = []
    for rgba in frames:
        images.append(Image.fromarray(rgba[..., :3].copy()).quantize(
            colors=256, method=Image.Quantize.FASTOCTREE))
        step()
    images[0].save(path, format="GIF", save_all=True, append_images=images[1:],
                   duration=int(round(1000 / fps)), loop=0)


def _mp4(fig: Any, frames: Iterator[np.ndarray], path: Path, fps: int, dpi: float,
         step: Callable[[], None]) -> None:
    import subprocess

    import matplotlib

    first = next(frames)
    height, width = first.shape[:2]
    cmd = [str(matplotlib.rcParams["animation.ffmpeg_path"]), "-y", "-loglevel", "error",
           "-f", "rawvideo", "-vcodec", "rawvideo", "-s", f"{width}x{height}",
           "-pix_fmt", "rgba", "-framerate", str(fps), "-i", "pipe:0",
           "-vcodec", "libx264", "-pix_fmt", "yuv420p",
           "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-f", "mp4", str(path)]
    proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    assert proc.stdin is not None
    try:
        proc.stdin.write(first.tobytes())
        step()
        for rgba in frames:
            proc.stdin.write(rgba.tobytes())
            step()
    finally:
        proc.stdin.close()
        err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
        code = proc.wait()
    if code != 0:
        raise ParameterError(f"out: ffmpeg failed writing {path.name} ({err.strip()[:200]})")


def ffmpeg() -> None:
    """Point matplotlib at an ffmpeg: the PATH's, or imageio-ffmpeg's bundled binary."""
    import shutil

    import matplotlib

    if shutil.which(str(matplotlib.rcParams["animation.ffmpeg_path"])):
        return
    try:
        import imageio_ffmpeg  # type: ignore[import-untyped]
    except ImportError:
        raise ParameterError("out: writing .mp4 needs ffmpeg (on the PATH, or pip install "
                             "imageio-ffmpeg); .gif needs nothing more") from None
    matplotlib.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
