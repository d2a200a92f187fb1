"""The ``size`` command: the shortest move the drives allow (:func:`rrplane.min_duration`)."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..design.sizing import LIMIT_NAMES, LIMIT_UNITS, min_duration
from ..dynamics.inverse import inverse_dynamics
from ..model import Law
from .options import (
    UsageError,
    _describe,
    add_design_options,
    describe_law,
    design_from_args,
    samples,
)
from .output import _check_plot, _write_plot
from .sweep import read_config


def size(args: argparse.Namespace) -> int:
    """Print the shortest duration, the binding limit and the margins (and plot, on request)."""
    _check_plot(args)  # fail before the work, as every command does
    law: Law
    # The design's options default to None here, so that one given with --config is seen
    # (and refused: the file gives the design) rather than dropped.
    # (``args.design``: dest -> (flag, default) of each, kept on the parser by _add_size)
    design: dict[str, tuple[str, Any]] = args.design
    given = [dest for dest in design if getattr(args, dest) is not None]
    if args.config is not None:
        if given:
            flags = ", ".join(design[dest][0] for dest in given)
            raise UsageError(f"{flags}: not with --config (the file gives the arm, platform, "
                             "motion and drives): set them in the file, or drop --config")
        cfg = read_config(args.config)
        if cfg.grid:
            raise UsageError(f"--config {args.config}: its [grid] ({', '.join(cfg.grid)}) does "
                             "not apply: size answers for one design (remove the [grid] "
                             "table, or run rrplane sweep)")
        arm, platform, law = cfg.arm, cfg.platform, cfg.motion
    else:
        for dest, (_, default) in design.items():
            if getattr(args, dest) is None:
                setattr(args, dest, default)
        arm, platform, law = design_from_args(args)
    if arm.drives is None:
        raise UsageError("no drives: give --gear1 ... --torque-rms-max2 (or a [drives] table "
                         "with --config)")
    s = min_duration(arm, platform, law, samples=args.samples)
    duration = float(s.duration)
    print(f"{_describe(platform)}; {describe_law(law)}")
    what = "period 2 pi/omega0" if law.__class__.__name__ == "Cycloidal" else "duration"
    print(f"shortest {what}: {duration:.10g} s (binding: {s.binding.item()})")
    print(f"{'limit':<18}{'margin (limit / use)':>22}")
    for name in LIMIT_NAMES:
        m = float(s.margins[name])
        print(f"{name:<18}{m:>22.6g}")

    def draw(plot: Any) -> Any:
        r = inverse_dynamics(arm, platform, s.law, np.linspace(0.0, duration, args.samples))
        title = (f"{_describe(platform)}; shortest {what} {duration:.4g} s "
                 f"(binding {s.binding.item()})")
        return plot.plot_operating_points(r, arm.drives, title=title)

    _write_plot(args, draw)
    return 0


def _add_size(sub: Any) -> None:
    p = sub.add_parser(
        "size", help="shortest move the drive trains allow (torque, speed and RMS limits)",
        description="The shortest duration (a point-to-point move's --duration, the cycloidal "
                    "law's period 2 pi/omega0) for which both motors stay within torque_max, "
                    "speed_max and torque_rms_max on the platform (docs/theory.md §15.7); "
                    "prints it, the binding limit and each limit's margin (limit / use). "
                    f"Units: {', '.join(f'{k} {v}' for k, v in LIMIT_UNITS.items())}.")
    add_design_options(p)
    # The options that give the design (refused with --config) default to None, with their own
    # defaults kept beside them for size() to apply: the parser carries both.
    design = {a.dest: (a.option_strings[0], a.default) for a in p._actions
              if a.option_strings and a.dest != "help"}
    p.set_defaults(design=design, **dict.fromkeys(design))
    g = p.add_argument_group("sizing")
    g.add_argument("--config", metavar="TOML",
                   help="read [arm], [platform], [motion] and [drives] from a TOML file "
                        "(docs/sweep.md) instead of the options")
    g.add_argument("--samples", type=samples, default=1001,
                   help="samples of the move (default 1001)")
    g.add_argument("--plot", metavar="PNG",
                   help="also draw each motor's torque-speed points at the shortest duration "
                        "against its limits")
    p.set_defaults(func=size)
