"""The ``optimize`` command: the optimal rest-to-rest move (:func:`rrplane.optimize_motion`)."""

from __future__ import annotations

import argparse
import math
from typing import Any

from ..design.optimize import OBJECTIVE_UNITS, OBJECTIVES, optimize_motion
from .options import (
    _describe,
    add_design_options,
    design_from_args,
    samples,
    steps,
)
from .output import _check_plot, _write_plot


def optimize(args: argparse.Namespace) -> int:
    """Print the optimal law's objective against every textbook profile's (and plot)."""
    _check_plot(args)  # fail before the work, as every command does
    arm, platform, law = design_from_args(args)
    duration = float(law.period)  # a point-to-point move's duration, the cycloid's period
    over = ("profile", "start") if args.optimize_start else ("profile",)
    res = optimize_motion(arm, platform, float(law.A1), float(law.A2), duration,
                          objective=args.objective, over=over, knots=args.knots,
                          smooth=args.smooth, phi10=float(law.phi10), phi20=float(law.phi20),
                          samples=args.samples, maxiter=args.maxiter,
                          joint_limits=_limits(args.joint_limits))
    units = OBJECTIVE_UNITS[args.objective]
    print(f"{_describe(platform)}; move A1 = {float(law.A1):g} rad, A2 = {float(law.A2):g} rad "
          f"over {duration:g} s; {args.knots} intervals{' (smooth)' if args.smooth else ''}")
    print(f"optimal {args.objective}: {res.value:.6g} {units}, "
          f"{100 * res.improvement:.2f} % below the best textbook profile "
          f"({res.best_textbook}); SLSQP: {res.message} ({res.iterations} iterations)")
    if args.optimize_start:
        print(f"optimal start pose: phi10 = {float(res.law.phi10):.6g} rad, "
              f"phi20 = {float(res.law.phi20):.6g} rad")
    if args.joint_limits is not None:
        lo1, hi1, lo2, hi2 = (f"{b:g}" if b is not None else "none" for b in args.joint_limits)
        print(f"joint limits: q1 in [{lo1}, {hi1}] rad, q2 = phi2 - phi1 in [{lo2}, {hi2}] "
              f"rad; the optimum's largest excursion past them: "
              f"{res.reports['optimal'].limit_excess:.3g} rad (past_lim)")
    print(res.table())
    _write_plot(args, lambda plot: plot.plot_optimal(res))
    return 0


def _bound(text: str) -> float | None:
    """One bound of ``--joint-limits``: a number (rad), or ``none`` for no bound."""
    if text.strip().lower() in ("none", "-", ""):
        return None
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number (rad) or none, got {text!r}"
                                         ) from None
    if math.isnan(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    return value


def _limits(values: list[float | None] | None) -> Any:
    """``--joint-limits LO1 HI1 LO2 HI2`` as ``joint_limits`` (checked by optimize_motion)."""
    if values is None:
        return None
    return (values[0], values[1]), (values[2], values[3])


def _add_optimize(sub: Any) -> None:
    p = sub.add_parser(
        "optimize", help="the optimal rest-to-rest move, against every textbook profile",
        description="The rest-to-rest move of the given amplitudes (--A1, --A2) and duration "
                    "(--duration, or the cycloidal law's period 2 pi/omega0) whose cubic-spline "
                    "profiles minimize an objective on the platform (docs/theory.md §20.3); "
                    "prints its value and every textbook profile's on the same move, with the "
                    "joints' peak torques and what each move costs beyond its objective "
                    "(overshoot past the move's range, torque jumps at the ends, peak speeds; "
                    "docs/theory.md §20.4). Objectives and units: "
                    f"{', '.join(f'{k} ({v})' for k, v in OBJECTIVE_UNITS.items())}.")
    add_design_options(p)
    g = p.add_argument_group("optimization")
    g.add_argument("--objective", choices=OBJECTIVES, default="peak",
                   help="what to minimize (default peak: the larger of the peak abs(M1) and "
                        "abs(M2), or of the motor-side torques with drives)")
    g.add_argument("--knots", type=steps, default=8,
                   help="uniform intervals of each joint's spline (default 8)")
    g.add_argument("--smooth", action="store_true",
                   help="also zero the accelerations at both ends")
    g.add_argument("--optimize-start", action="store_true",
                   help="optimize the start pose too (--phi10, --phi20 are the first guess)")
    g.add_argument("--samples", type=samples, default=None,
                   help="samples of the move (default 25 per interval + 1)")
    g.add_argument("--maxiter", type=steps, default=300,
                   help="the optimizer's iteration budget (default 300)")
    g.add_argument("--joint-limits", type=_bound, nargs=4, default=None,
                   metavar=("LO1", "HI1", "LO2", "HI2"),
                   help="keep the path inside these limits of the motors' joint angles "
                        "q1 = phi1 and q2 = phi2 - phi1 (rad; 'none' for no bound, not -inf) at "
                        "every instant (docs/theory.md §20.4)")
    g.add_argument("--plot", metavar="PNG",
                   help="also draw the optimal and the textbook laws' torques and profiles")
    p.set_defaults(func=optimize)
