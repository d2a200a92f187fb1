"""The commands ``demo``, ``paper``, ``torques`` and ``equations``: their parsers and what they do.

The dynamics run in the core through :func:`rrplane.inverse_dynamics`; reports are built in
:mod:`rrplane.paper` and figures are drawn by :mod:`rrplane.plot`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, cast

import numpy as np

from ..dynamics.inverse import FRAMES, TERM_NAMES, Frame, inverse_dynamics
from ..paper.presets import (
    PAPER,
    STATION_ALTITUDE,
    paper_arm,
    paper_law,
    paper_platforms,
    paper_times,
)
from .options import (
    PLATFORMS,
    UsageError,
    _describe,
    add_design_options,
    add_time_options,
    columns,
    describe_law,
    design_from_args,
    dpi,
    nonnegative,
    positive,
    samples,
)
from .output import _check_outputs, _times, _use_agg, _write_csv, _write_plot


def demo(args: argparse.Namespace) -> int:
    """Peak ``|M1|``, ``|M2|`` for the paper's arm on the fixed, rotating and station platforms."""
    arm, law = paper_arm(), paper_law(args.omega0)
    t = paper_times(law, args.samples)
    labels = {"fixed": "fixed", "station": f"station {STATION_ALTITUDE / 1e3:g} km"}
    cases = [(labels.get(kind, f"rotating {float(p.omega):g} rad/s"), p)
             for kind, p in paper_platforms()]
    print("paper's arm: A1 = 1 rad, A2 = 2 rad, l = 1 m, m = 1 kg, "
          f"omega0 = {args.omega0:.6g} rad/s")
    print(f"{'case':<22}{'omega (rad/s)':>16}{'peak |M1| (N m)':>18}{'peak |M2| (N m)':>18}")
    for name, platform in cases:
        r = inverse_dynamics(arm, platform, law, t)
        print(
            f"{name:<22}{float(platform.omega):>16.6g}"
            f"{np.max(np.abs(r.M1)):>18.6f}{np.max(np.abs(r.M2)):>18.6f}"
        )
    return 0


def paper(args: argparse.Namespace) -> int:
    """Write the paper's figures, tables, tested conclusions and errata into --out."""
    import importlib.util

    for module in ("matplotlib", "xarray"):
        if importlib.util.find_spec(module) is None:
            raise UsageError(f"needs {module} (pip install {module})")
    from .. import paper as report

    _use_agg()
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {out}: exists and is not a directory")
    report.write_report(out, omega0=args.omega0, altitude=args.altitude, samples=args.samples,
                        dpi=args.dpi)
    return 0


def torques(args: argparse.Namespace) -> int:
    """Motor torques of one design over time, to CSV (and optionally a figure)."""
    frame = args.frame
    if args.terms and frame == "inertial":
        raise UsageError("--terms needs --frame platform (the terms are the platform-frame "
                         "formulation's)")
    if args.terms:
        frame = "platform"
    frame = frame or "inertial"
    _check_outputs(args)
    arm, platform, law = design_from_args(args)
    t = _times(args, law)
    r = inverse_dynamics(arm, platform, law, t, frame=cast(Frame, frame))
    names = ["t", "M1", "M2"]
    cols = [r.t, r.M1, r.M2]
    if r.theta is not None and r.omega is not None:  # a free platform's angle and rate
        names += ["theta", "omega"]
        cols += [r.theta, r.omega]
    if r.tau1 is not None and r.tau2 is not None and r.w1 is not None and r.w2 is not None:
        names += ["tau1", "tau2", "w1", "w2"]  # drive trains: motor torques, rotor speeds
        cols += [r.tau1, r.tau2, r.w1, r.w2]
    if args.terms and r.terms is not None:
        for k in TERM_NAMES:
            names += [f"{k}_M1", f"{k}_M2"]
            cols += [r.terms[k].M1, r.terms[k].M2]
    where = _write_csv(args.out, names, cols)
    print(f"wrote {where} ({t.size} samples, {frame} frame; "
          f"peak |M1| = {np.max(np.abs(r.M1)):.6g} N m, peak |M2| = "
          f"{np.max(np.abs(r.M2)):.6g} N m)", file=sys.stderr if args.out == "-" else sys.stdout)
    _write_plot(args, lambda plot: plot.plot_torques(
        r, terms=args.terms, title=f"{_describe(platform)}; {describe_law(law)}"))
    return 0


def equations(args: argparse.Namespace) -> int:
    """Print the equations of motion derived symbolically by SymPy (rrplane.symbolic)."""
    try:
        from .. import symbolic
    except ImportError as exc:
        missing = getattr(exc, "name", None) or "sympy"
        if missing.startswith("rrplane"):
            raise UsageError(f"rrplane.symbolic is not available: {exc}") from None
        raise UsageError(f"needs {missing} (pip install 'rrplane[symbolic]')") from None
    eq = symbolic.derive(args.platform)
    if args.latex:
        print(symbolic.latex(eq))
    else:
        print(symbolic.pretty(eq, num_columns=args.width))
    return 0


def _add_demo(sub: Any) -> None:
    p = sub.add_parser("demo", help="peak motor torques of the paper's arm on each platform",
                       description=demo.__doc__)
    p.add_argument("--omega0", type=positive, default=PAPER["omega0"],
                   help="law frequency (rad/s; default 2 pi)")
    p.add_argument("--samples", type=samples, default=2001,
                   help="time samples over one period (default 2001)")
    p.set_defaults(func=demo)


def _add_paper(sub: Any) -> None:
    p = sub.add_parser(
        "paper", help="reproduce the paper's numerical applications and test its conclusions",
        description="Write, into --out: fig4_angles.png, fig5_rates.png, "
                    "fig6_accelerations.png, fig7_torques.png (the paper's Figs. 4-7), "
                    "fig8_terms.png (torques split by term), peaks.csv, equivalence.csv, "
                    "conclusions.md with fig9_conclusions.png, fig9b_conclusions_sweep.png and "
                    "fig10_amplitudes.png (the paper's conclusions tested on a sweep) and "
                    "errata.md (the corrections, with numbers).")
    p.add_argument("--out", default="rrplane-paper", metavar="DIR",
                   help="output directory, created if missing (default rrplane-paper)")
    p.add_argument("--omega0", type=positive, default=PAPER["omega0"], metavar="RAD/S",
                   help="law frequency; the paper does not print it (rad/s; default 2 pi)")
    p.add_argument("--altitude", type=nonnegative, default=STATION_ALTITUDE, metavar="M",
                   help=f"station altitude (m; default {STATION_ALTITUDE:g})")
    p.add_argument("--samples", type=samples, default=2001,
                   help="time samples over one period for Figs. 4-8 and the tables "
                        "(default 2001)")
    p.add_argument("--dpi", type=dpi, default=150,
                   help="figure resolution (1 to 1200 dpi; default 150)")
    p.set_defaults(func=paper)


def _add_torques(sub: Any) -> None:
    p = sub.add_parser("torques", help="motor torques of one design to CSV (and a figure)",
                       description="Inverse dynamics of the law (1)-(2) for one arm on one "
                                   "platform: columns t, M1, M2 (N m), and with --terms the "
                                   "platform-frame contributions <term>_M1, <term>_M2 for "
                                   f"{', '.join(TERM_NAMES)}.")
    add_design_options(p)
    g = p.add_argument_group("output")
    add_time_options(g)
    g.add_argument("--frame", choices=FRAMES,
                   help="formulation: inertial (default) or platform (relative equations with "
                        "generalized inertial forces)")
    g.add_argument("--terms", action="store_true",
                   help="add the platform-frame contributions (implies --frame platform)")
    g.add_argument("--out", required=True, metavar="CSV",
                   help="CSV file to write ('-': standard output)")
    g.add_argument("--plot", metavar="PNG",
                   help="also draw the torques (PNG, PDF, SVG, ... by the suffix; .png is "
                        "added to a name without one)")
    p.set_defaults(func=torques)


def _add_equations(sub: Any) -> None:
    p = sub.add_parser("equations", help="equations of motion derived by SymPy",
                       description="The motor torques M1, M2 derived symbolically from the "
                                   "inertial-frame Lagrangian (needs SymPy: pip install "
                                   "'rrplane[symbolic]').")
    p.add_argument("--platform", choices=PLATFORMS, default="general",
                   help="which platform's equations (default general)")
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text")
    p.add_argument("--width", type=columns, default=None, metavar="COLUMNS",
                   help="line width of the text output (default 80)")
    p.set_defaults(func=equations)
