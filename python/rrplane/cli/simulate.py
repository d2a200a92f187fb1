"""The ``simulate`` command: forward dynamics of one design under a torque source, to CSV."""

from __future__ import annotations

import argparse
import sys
from typing import Any

import numpy as np

from .. import parameters
from ..dynamics.forward import (
    DEFAULT_ATOL,
    DEFAULT_MAX_STEPS,
    DEFAULT_RTOL,
    DOP853_BELOW_RTOL,
    METHODS,
    simulate,
)
from ..model import JointStates, Law, Platform
from ..model.sources import Feedforward, TorqueSource, Tracking
from .options import (
    _PLATFORM_OPTIONS,
    PLATFORMS,
    UsageError,
    _add_platform_option,
    _describe,
    _platform,
    add_design_options,
    add_time_options,
    design_from_args,
    finite,
    nonnegative,
    positive,
    steps,
)
from .output import _check_outputs, _times, _write_csv, _write_plot

#: Torque sources of ``simulate --torque``.
TORQUES: tuple[str, ...] = ("feedforward", "zero", "tracking")
#: Default gains of ``--torque tracking`` (1/s^2, 1/s): critically damped at 10 rad/s.
KP, KD = 100.0, 20.0


def planned_platform_from_args(args: argparse.Namespace, platform: Platform) -> Platform | None:
    """The platform of --planned-on and its --planned-* options (None: the simulated one).

    Options left out default to the simulated platform's when both have the same kind; a
    rotating or general planned platform otherwise takes the simulated platform's rate (a
    rotating one 1 rad/s when the simulated platform is fixed).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    platform : Platform
        The simulated platform.

    Returns
    -------
    Platform or None
        The platform the torques are planned for, None for the simulated one.

    Raises
    ------
    UsageError
        For a ``--planned-*`` option without ``--planned-on``, or one that does not apply.
    """
    given = {k: getattr(args, f"planned_{k}") for k in _PLATFORM_OPTIONS}
    kind = args.planned_on
    if kind == "same":
        for name, value in given.items():
            if value is not None:
                raise UsageError(f"--planned-{name.replace('_', '-')} needs --planned-on "
                                 f"({', '.join(PLATFORMS)})")
        return None
    values = dict(given)
    if kind == args.platform:
        station_given = kind == "station" and any(given[k] is not None
                                                  for k in ("altitude", "radius"))
        if not station_given:
            for name in parameters.platform_keys(kind):
                if values[name] is None:
                    values[name] = getattr(args, name)
    elif kind in ("rotating", "general") and values["omega"] is None and args.platform != "fixed":
        values["omega"] = float(platform.omega)
    return _platform(kind, values, flags="--planned-", what="--planned-on")


def _torque_from_args(
    args: argparse.Namespace, law: Law, platform: Platform
) -> tuple[TorqueSource, str]:
    """The torque source of --torque, --planned-on, --kp, --kd and a text describing it."""
    if args.torque != "tracking":
        for flag in ("kp", "kd"):
            if getattr(args, flag) is not None:
                raise UsageError(f"--{flag} applies to --torque tracking only")
    if args.torque == "zero":
        if args.planned_on != "same":
            raise UsageError("--planned-on does not apply to --torque zero (no torques planned)")
        planned_platform_from_args(args, platform)  # reject stray --planned-* options
        return None, "zero torque (free motion)"
    planned = planned_platform_from_args(args, platform)
    plan = "" if planned is None else f", planned for the {_describe(planned)}"
    if args.torque == "feedforward":
        return Feedforward(law, platform=planned), f"feedforward torques{plan}"
    kp = KP if args.kp is None else args.kp
    kd = KD if args.kd is None else args.kd
    return (Tracking(law, kp, kd, platform=planned),
            f"tracking (kp = {kp:g} 1/s², kd = {kd:g} 1/s){plan}")


def _solver_from_args(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`rrplane.simulate` given by --method and its options."""
    adaptive = ("rtol", "atol", "max_step", "max_steps")
    rk4 = args.method == "rk4"
    for name in ("step", *adaptive):
        if getattr(args, name) is not None and rk4 != (name == "step"):
            which = "rk4" if name == "step" else "dopri5 or dop853"
            raise UsageError(f"--{name.replace('_', '-')} applies to --method {which} only")
    return {name: getattr(args, name) for name in (("step",) if rk4 else adaptive)
            if getattr(args, name) is not None}


def _initial_from_args(
    args: argparse.Namespace, law: Law, t: np.ndarray
) -> tuple[tuple[float, float], tuple[float, float]]:
    """(q0, dq0): --q0 and --dq0, each by default the law's state at the first time."""
    start = law.states(t[:1])
    q0 = args.q0 or (float(start.phi1[0]), float(start.phi2[0]))
    dq0 = args.dq0 or (float(start.dphi1[0]), float(start.dphi2[0]))
    return (q0[0], q0[1]), (dq0[0], dq0[1])


def simulate_command(args: argparse.Namespace) -> int:
    """Forward dynamics of one design under a torque source, to CSV (and optionally a figure)."""
    _check_outputs(args)
    arm, platform, law = design_from_args(args)
    torque, told = _torque_from_args(args, law, platform)
    solver = _solver_from_args(args)
    t = _times(args, law)
    q0, dq0 = _initial_from_args(args, law, t)
    r = simulate(arm, platform, torque, t, q0=q0, dq0=dq0, method=args.method, **solver)
    names = ["t", "phi1", "phi2", "dphi1", "dphi2", "H", "work"]
    cols = [r.t, r.phi1, r.phi2, r.dphi1, r.dphi2, r.H, r.work]
    if r.theta is not None and r.omega is not None:  # a free platform's angle and rate
        names += ["theta", "omega"]
        cols += [r.theta, r.omega]
    reference: JointStates | None = None
    errors: tuple[np.ndarray, np.ndarray] | None = None
    if torque is not None:  # a law: the reference motion, and how far the arm is from it
        reference = law.states(t)
        errors = (reference.phi1 - r.phi1, reference.phi2 - r.phi2)
        names += ["phi1_ref", "phi2_ref", "e1", "e2"]
        cols += [reference.phi1, reference.phi2, *errors]
    where = _write_csv(args.out, names, cols)
    if errors is not None:
        how = (f"peak |e1| = {np.max(np.abs(errors[0])):.6g} rad, "
               f"peak |e2| = {np.max(np.abs(errors[1])):.6g} rad")
    else:
        how = "free motion"
    print(f"wrote {where} ({t.size} samples, {args.torque}; {how}; {int(r.accepted)} steps, "
          f"{int(r.rejected)} rejected)", file=sys.stderr if args.out == "-" else sys.stdout)
    _write_plot(args, lambda plot: plot.plot_simulation(r, reference, errors,
                                                        f"{_describe(platform)}; {told}"))
    return 0


def _add_simulate(sub: Any) -> None:
    p = sub.add_parser(
        "simulate", help="forward dynamics of one design under motor torques, to CSV",
        description="Integrate the motion of one arm on one platform under the motor torques "
                    "of --torque: feedforward (the inverse dynamics of the law (1)-(2), planned "
                    "for the simulated platform or, with --planned-on, for another one), zero "
                    "(free motion) or tracking (computed torque about the law with gains --kp, "
                    "--kd). Columns t, phi1, phi2 (rad), dphi1, dphi2 (rad/s), H (Jacobi "
                    "integral, J), work (cumulative motor work, J) and, for feedforward and "
                    "tracking, phi1_ref, phi2_ref (the law) and e1, e2 (reference minus "
                    "simulated, rad). The arm starts on the law at t = 0 unless --q0, --dq0 "
                    "say otherwise.")
    add_design_options(p)
    g = p.add_argument_group("torques")
    g.add_argument("--torque", choices=TORQUES, default="feedforward",
                   help="torque source (default feedforward)")
    g.add_argument("--planned-on", choices=(*PLATFORMS, "same"), default="same",
                   metavar="{" + ",".join((*PLATFORMS, "same")) + "}",
                   help="apply the torques planned for this platform (default same: the "
                        "simulated one), with the --planned-* options; options left out take "
                        "the simulated platform's when the kinds match, and a rotating or "
                        "general planned platform takes the simulated platform's rate "
                        "(rotating: 1 rad/s if the simulated platform is fixed)")
    for key in _PLATFORM_OPTIONS:
        _add_platform_option(g, key, prefix="planned-", what="planned platform: ")
    g.add_argument("--kp", type=nonnegative, metavar="1/S2",
                   help=f"tracking: proportional gain (default {KP:g})")
    g.add_argument("--kd", type=nonnegative, metavar="1/S",
                   help=f"tracking: derivative gain (default {KD:g})")
    g = p.add_argument_group("initial state (default: the law at t = 0)")
    g.add_argument("--q0", type=finite, nargs=2, metavar=("PHI1", "PHI2"),
                   help="initial absolute angles (rad)")
    g.add_argument("--dq0", type=finite, nargs=2, metavar=("DPHI1", "DPHI2"),
                   help="initial rates (rad/s)")
    g = p.add_argument_group("integrator")
    g.add_argument("--method", choices=METHODS, default=None,
                   help="dopri5 (adaptive Dormand-Prince 5(4)), dop853 (adaptive, 8th order) "
                        f"or rk4 (fixed steps: the sample spacing, or --step); default dop853 "
                        f"for rtol < {DOP853_BELOW_RTOL:g}, else dopri5")
    g.add_argument("--rtol", type=positive,
                   help=f"dopri5, dop853: relative tolerance (default {DEFAULT_RTOL:g})")
    g.add_argument("--atol", type=positive,
                   help=f"dopri5, dop853: absolute tolerance (default {DEFAULT_ATOL:g})")
    g.add_argument("--max-step", type=positive, metavar="S",
                   help="dopri5, dop853: largest step (s; default none)")
    g.add_argument("--max-steps", type=steps, metavar="N",
                   help="dopri5, dop853: most steps before giving up (default "
                        f"{DEFAULT_MAX_STEPS})")
    g.add_argument("--step", type=positive, metavar="S",
                   help="rk4: largest step (s; default the sample spacing)")
    g = p.add_argument_group("output")
    add_time_options(g)
    g.add_argument("--out", required=True, metavar="CSV",
                   help="CSV file to write ('-': standard output)")
    g.add_argument("--plot", metavar="PNG",
                   help="also draw the angles and tracking errors (PNG, PDF, SVG, ... by the "
                        "suffix; .png is added to a name without one)")
    p.set_defaults(func=simulate_command)
