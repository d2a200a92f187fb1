"""The command ``animate``: the arm of one design moving through the law (1)-(2), written as a
GIF or MP4 by :func:`rrplane.plot.animate` (the drawing is the plot module's)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .options import (
    Renamed,
    UsageError,
    _describe,
    add_design_options,
    add_time_options,
    describe_law,
    design_from_args,
    dpi,
    samples,
)
from .output import _check_dir, _times, _use_agg

FRAMES = ("platform", "inertial")


def animate(args: argparse.Namespace) -> int:
    """Write the animation of the arm to --out."""
    out = Path(args.out)
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise UsageError(f"--out {args.out}: the suffix chooses the format, .gif or .mp4")
    _check_dir(out, "--out")
    arm, platform, law = design_from_args(args)
    t = _times(args, law)
    _use_agg()
    from .. import plot

    # the law's own description: --omega0 is None unless given (a point-to-point move has none)
    title = f"{_describe(platform)}; {describe_law(law)}"
    where = plot.animate(arm, platform, law, t, axes=args.axes, out=out, frames=args.frames,
                         fps=args.fps, dpi=args.dpi, title=title,
                         torques=not args.no_torques, progress=True)
    count = min(args.frames, t.size)
    print(f"wrote {where} ({count} frames, {args.axes} frame)")
    return 0


def _add_animate(sub: Any) -> None:
    p = sub.add_parser("animate", help="the arm in motion, as a GIF or MP4",
                       description="Draws the arm of one design following the law (1)-(2) on "
                                   "one platform, with the motor torques beside it, frame by "
                                   "frame into a GIF (always available) or an MP4 (needs "
                                   "ffmpeg, e.g. pip install imageio-ffmpeg).")
    add_design_options(p)
    g = p.add_argument_group("output")
    add_time_options(g)
    g.add_argument("--axes", choices=FRAMES, default="platform",
                   help="seen from the platform (default) or from the inertial frame, where "
                        "the platform turns")
    g.add_argument("--frame", dest="axes", choices=FRAMES, action=Renamed, new="--axes",
                   help=argparse.SUPPRESS)
    g.add_argument("--out", default="arm.gif", metavar="FILE",
                   help="the file written, .gif or .mp4 (default arm.gif)")
    g.add_argument("--frames", type=samples, default=100,
                   help="number of frames, spread over the samples (default 100)")
    g.add_argument("--fps", type=samples, default=20, help="frames per second (default 20)")
    g.add_argument("--dpi", type=dpi, default=110.0,
                   help="pixels per inch of the frames (1 to 1200; default 110: 1045 x 506 "
                        "pixels with the torques)")
    g.add_argument("--no-torques", action="store_true",
                   help="draw the arm only, without the torque traces")
    p.set_defaults(func=animate)
