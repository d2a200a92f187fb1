"""The ``rrplane`` command line (also ``python -m rrplane``).

Commands: ``demo`` (peak torques of the paper's arm), ``paper`` (the paper's numerical
applications, its conclusions tested, its errata: see :mod:`rrplane.paper`), ``torques``
(inverse dynamics of one design to CSV, optionally plotted), ``simulate`` (forward dynamics of
one design under a torque source of :mod:`rrplane.forward`, to CSV, optionally plotted) and
``equations`` (the equations of motion derived by SymPy, see :mod:`rrplane.symbolic`).

Every error is one line on stderr, never a traceback: exit status 2 for a usage error or bad
input (a bad option, a parameter out of its domain, a bad configuration), 1 for a failure while
running (an integration that cannot proceed, an I/O error such as an unwritable or full
output, running out of memory, a corrupt store), 130 for Ctrl-C. Warnings (e.g.
:class:`rrplane.UnitsWarning`) are one line each too. Every file written goes through
:mod:`rrplane._io` (a temporary file beside the target, renamed into place when complete), so
a failure never leaves a truncated output. This module stays thin: the dynamics run in
the Rust core through :func:`rrplane.inverse_dynamics` and :func:`rrplane.simulate`, reports are
built in :mod:`rrplane.paper` and figures in :mod:`rrplane.plot`.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn, cast

import numpy as np

from . import parameters
from ._io import atomic_open, probe_writable
from .dynamics import FRAMES, TERM_NAMES, Frame, inverse_dynamics
from .errors import ParameterError, RrplaneError
from .forward import (
    DEFAULT_ATOL,
    DEFAULT_MAX_STEPS,
    DEFAULT_RTOL,
    METHODS,
    Feedforward,
    SimulationResult,
    TorqueSource,
    Tracking,
    simulate,
)
from .model import Arm, Cycloidal, JointStates, Platform
from .paper import PAPER, STATION_ALTITUDE
from .sweep_cli import add_parser as _add_sweep
from .sweeps import MissingDependencyError, SweepStoreError

#: Platform kinds of ``--platform``.
PLATFORMS: tuple[str, ...] = parameters.PLATFORM_KINDS


class UsageError(Exception):
    """A bad combination of options (reported like an argparse error: one line, status 2)."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (status 2), without the usage, and
    that reads negative numbers in exponent notation (``--q0 -1e-3 0``) as values, not
    options (Python < 3.13 only recognises ``-1`` and ``-0.5``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {_one_line(message)} (see {self.prog} --help)\n")


def _one_line(text: object) -> str:
    return " ".join(str(text).split())


# --------------------------------------------------------------------------------------------
# value types


def _number(kind: str, test: Callable[[float], bool]) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not (math.isfinite(value) and test(value)):
            raise argparse.ArgumentTypeError(f"{text!r} is not {kind}")
        return value

    return parse


finite = _number("a finite number", lambda v: True)
positive = _number("a positive number", lambda v: v > 0)
nonnegative = _number("a number >= 0", lambda v: v >= 0)


def _integer(least: int, what: str) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"{value} is {what}")
        return value

    return parse


samples = _integer(2, "fewer than 2 samples")
columns = _integer(20, "too narrow (at least 20 columns)")
steps = _integer(1, "fewer than 1 step")


# --------------------------------------------------------------------------------------------
# shared options (the arm, the platform, the law): reusable by `simulate` and `sweep`


def _help(name: str) -> str:
    """The help text of a parameter's option, from the parameter table."""
    row = parameters.BY_NAME[name]
    default = "" if row.default is None else f"; default {row.default:g}"
    return f"{row.description} ({row.unit}{default})"


def add_arm_options(p: argparse.ArgumentParser) -> None:
    """--l1 --l2 --m1 --m2 (default: the paper's) and --c1 --c2 --J1 --J2 --payload."""
    g = p.add_argument_group("arm")
    for name in parameters.names("arm"):
        row = parameters.BY_NAME[name]
        g.add_argument(row.option, dest=name, type=finite, default=row.default,
                       metavar=row.unit.upper().replace(" ", ""), help=_help(name))


def add_law_options(p: argparse.ArgumentParser) -> None:
    """--A1 --A2 --omega0 (the law (1)-(2); default: the paper's)."""
    g = p.add_argument_group("motion law (1)-(2)")
    for name in parameters.names("motion"):
        row = parameters.BY_NAME[name]
        g.add_argument(row.option, dest=name, type=finite, default=row.default,
                       metavar=row.unit.upper(), help=_help(name))


#: The options of the platforms, by TOML key (``--omega-dot`` is ``omega_dot``): every
#: platform parameter of the parameter table, and a station's ``field``.
_PLATFORM_OPTIONS: tuple[str, ...] = tuple(dict.fromkeys(
    k for kind in parameters.PLATFORM_KINDS for k in parameters.platform_keys(kind)))


def _add_platform_option(g: Any, key: str, prefix: str = "", what: str = "") -> None:
    """One platform option, --{prefix}{key}, described by the parameter table."""
    flag = f"--{prefix}{key.replace('_', '-')}"
    dest = f"{prefix.replace('-', '_')}{key}"
    if key == "field":
        g.add_argument(flag, dest=dest, choices=parameters.STATION_FIELDS,
                       help=f"{what}station field: uniform (the paper's, default) or central "
                            "(exact central field, with the gravity gradient)")
        return
    if key == "gravity":
        g.add_argument(flag, dest=dest, type=finite, nargs=2, metavar=("GX", "GY"),
                       help=f"{what}uniform field fixed in the platform frame (m/s^2; "
                            f"default 0 0; {', '.join(parameters.BY_NAME['gravity_x'].kinds)})")
        return
    row = parameters.BY_NAME[key]
    g.add_argument(flag, dest=dest, type=finite, metavar=row.unit.upper().replace(" ", ""),
                   help=f"{what}{_help(key)}; applies to {', '.join(row.kinds)}")


def add_platform_options(p: argparse.ArgumentParser) -> None:
    """--platform and the options of each kind (checked by :func:`platform_from_args`)."""
    g = p.add_argument_group("platform")
    g.add_argument("--platform", choices=PLATFORMS, default="fixed",
                   help="fixed (default), rotating (rate --omega about O, default "
                        f"{parameters.ROTATING_OMEGA:g} rad/s), spin-up (from rest to --omega "
                        "over --spin-duration), station (circular orbit at --altitude or "
                        "--radius, --field uniform or central) or general (every option)")
    for key in _PLATFORM_OPTIONS:
        _add_platform_option(g, key)


def _platform(kind: str, values: dict[str, Any], flags: str = "--",
              what: str = "--platform") -> Platform:
    """The platform of kind ``kind`` with the options ``values`` (None: the kind's default).

    ``flags`` prefixes the option names and ``what`` names the kind's option in messages.
    """
    for name in _PLATFORM_OPTIONS:
        if values.get(name) is not None and name not in parameters.platform_keys(kind):
            flag = flags + name.replace("_", "-")
            raise UsageError(f"{flag} does not apply to {what} {kind}")
    if kind == "station" and values.get("altitude") is not None \
            and values.get("radius") is not None:
        raise UsageError(f"give {flags}altitude or {flags}radius for the station, not both")
    if kind == "spin-up":
        for name in ("omega", "spin_duration"):
            if values.get(name) is None:
                raise UsageError(f"{what} spin-up needs {flags}{name.replace('_', '-')}")
    try:
        return parameters.make_platform(kind, values)
    except parameters.PlatformSpecError as exc:
        raise UsageError(str(exc)) from None


def platform_from_args(args: argparse.Namespace) -> Platform:
    """The platform of --platform and its options; UsageError for options that do not apply."""
    return _platform(args.platform, {k: getattr(args, k) for k in _PLATFORM_OPTIONS})


def arm_from_args(args: argparse.Namespace) -> Arm:
    """The arm of --l1 --l2 --m1 --m2 and the optional --c1 --c2 --J1 --J2 --payload."""
    v = {k: getattr(args, k) for k in parameters.names("arm")}
    return Arm(v.pop("l1"), v.pop("l2"), v.pop("m1"), v.pop("m2"), **v)


def law_from_args(args: argparse.Namespace) -> Cycloidal:
    """The law of --A1 --A2 --omega0."""
    return Cycloidal(args.A1, args.A2, args.omega0)


def _describe(platform: Platform) -> str:
    """A short text naming a scalar platform, for figure titles."""
    w = float(platform.omega)
    if platform.kind == "fixed":
        return "fixed platform"
    if platform.kind == "rotating":
        return f"rotating platform, ω = {w:g} rad/s"
    if platform.kind == "station":
        return f"station, orbit radius {float(platform.radius) / 1e3:.6g} km (ω = {w:.3g} rad/s)"
    gx, gy = (float(g) for g in platform.gravity)
    return (f"platform ω = {w:g} rad/s, ω' = {float(platform.omega_dot):g} rad/s², "
            f"R = {float(platform.radius):g} m, g = ({gx:g}, {gy:g}) m/s²")


def _use_agg() -> None:
    """Plot without a display: the command line only writes files."""
    import matplotlib

    matplotlib.use("Agg")


#: The suffix ``--plot`` adds to a name that has none.
DEFAULT_PLOT_SUFFIX = ".png"


def _check_dir(path: Path, option: str) -> None:
    if not path.parent.is_dir():
        raise UsageError(f"{option} {path}: directory {path.parent} does not exist")
    if path.is_dir():
        raise UsageError(f"{option} {path}: is a directory (give a file name)")
    probe_writable(path)  # an unwritable directory fails now (OSError: status 1), not at the end


def plot_formats() -> dict[str, str]:
    """The figure formats matplotlib can write, by suffix (without the dot)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return dict(FigureCanvasBase.get_supported_filetypes())


def plot_path(text: str) -> Path:
    """The file ``--plot`` writes: ``text``, with ``.png`` added when it has no suffix;
    UsageError for a suffix matplotlib cannot write (checked before any work starts)."""
    import importlib.util

    if importlib.util.find_spec("matplotlib") is None:
        raise UsageError("--plot needs matplotlib (pip install matplotlib)")
    path = Path(text)
    if not path.name or path.name in (".", "..") or text.endswith(("/", os.sep, ".")):
        raise UsageError(f"--plot {text!r}: expected a file name (with a suffix such as .png, "
                         "or none for .png)")
    if not path.suffix:
        path = path.with_name(path.name + DEFAULT_PLOT_SUFFIX)
    formats = plot_formats()
    if path.suffix[1:].lower() not in formats:
        raise UsageError(f"--plot {text}: matplotlib cannot write {path.suffix!r} files; "
                         f"use one of {', '.join('.' + k for k in sorted(formats))}")
    return path


def _check_outputs(args: argparse.Namespace) -> None:
    """Fail early (before computing) when --out or --plot cannot be written: a missing or
    unwritable directory, a directory in the file's place, a figure format matplotlib does not
    have. ``args.plot`` becomes the path actually written (``.png`` added if it had no
    suffix)."""
    if args.plot is not None:
        args.plot = str(plot_path(args.plot))
        _check_dir(Path(args.plot), "--plot")
    if args.out != "-":
        _check_dir(Path(args.out), "--out")
        if args.plot is not None and Path(args.plot).resolve() == Path(args.out).resolve():
            raise UsageError(f"--out and --plot are the same file: {args.out}")


def _times(args: argparse.Namespace, law: Cycloidal) -> np.ndarray:
    """--samples times from 0 to --t-end (default: one period of the law)."""
    t_end = float(law.period) if args.t_end is None else args.t_end
    return np.linspace(0.0, t_end, args.samples)


def _write_csv(out: str, names: Sequence[str], cols: Sequence[np.ndarray]) -> str:
    """Write the columns with a header line to the file ``out`` ('-': standard output), every
    number with 17 significant digits (read back exactly); returns where it went."""
    table = np.column_stack(cols)
    options: dict[str, Any] = dict(delimiter=",", header=",".join(names), comments="",
                                   fmt="%.17g")
    if out == "-":
        np.savetxt(sys.stdout, table, **options)
        return "stdout"
    with atomic_open(out, "w", newline="") as f:  # a failure leaves no truncated CSV
        np.savetxt(f, table, **options)
    return out


# --------------------------------------------------------------------------------------------
# commands


def demo(args: argparse.Namespace) -> int:
    """Peak |M1|, |M2| for the paper's arm on the fixed, rotating and station platforms."""
    arm = Arm(PAPER["l1"], PAPER["l2"], PAPER["m1"], PAPER["m2"])
    law = Cycloidal(PAPER["A1"], PAPER["A2"], args.omega0)
    t = np.linspace(0.0, float(law.period), args.samples)
    cases = [("fixed", Platform.fixed())]
    cases += [(f"rotating {w:g} rad/s", Platform.rotating(w)) for w in (0.5, 1.0, 2.0)]
    cases.append(("station 400 km", Platform.station(400e3)))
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
    from . import paper as report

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
    arm = arm_from_args(args)
    platform = platform_from_args(args)
    law = law_from_args(args)
    t = _times(args, law)
    r = inverse_dynamics(arm, platform, law, t, frame=cast(Frame, frame))
    names = ["t", "M1", "M2"]
    cols = [r.t, r.M1, r.M2]
    if args.terms and r.terms is not None:
        for k in TERM_NAMES:
            names += [f"{k}_M1", f"{k}_M2"]
            cols += [r.terms[k].M1, r.terms[k].M2]
    where = _write_csv(args.out, names, cols)
    print(f"wrote {where} ({t.size} samples, {frame} frame; "
          f"peak |M1| = {np.max(np.abs(r.M1)):.6g} N m, peak |M2| = "
          f"{np.max(np.abs(r.M2)):.6g} N m)", file=sys.stderr if args.out == "-" else sys.stdout)
    if args.plot is not None:
        _use_agg()
        from . import plot

        title = (f"{_describe(platform)}; A1 = {args.A1:g} rad, A2 = {args.A2:g} rad, "
                 f"ω0 = {args.omega0:.4g} rad/s")
        plot.save(plot.plot_torques(r, terms=args.terms, title=title), args.plot)
        print(f"wrote {args.plot}")
    return 0


#: Torque sources of ``simulate --torque``.
TORQUES: tuple[str, ...] = ("feedforward", "zero", "tracking")
#: Default gains of ``--torque tracking`` (1/s^2, 1/s): critically damped at 10 rad/s.
KP, KD = 100.0, 20.0


def planned_platform_from_args(args: argparse.Namespace, platform: Platform) -> Platform | None:
    """The platform of --planned-on and its --planned-* options (None: the simulated one).

    Options left out default to the simulated platform's when both have the same kind; a
    rotating or general planned platform otherwise takes the simulated platform's rate (a
    rotating one 1 rad/s when the simulated platform is fixed).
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
    args: argparse.Namespace, law: Cycloidal, platform: Platform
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
    only = {"rk4": ("step",), "dopri5": ("rtol", "atol", "max_step", "max_steps")}
    for method, names in only.items():
        for name in names:
            if getattr(args, name) is not None and args.method != method:
                raise UsageError(f"--{name.replace('_', '-')} applies to --method {method} only")
    return {name: getattr(args, name) for name in only[args.method]
            if getattr(args, name) is not None}


def _initial_from_args(
    args: argparse.Namespace, law: Cycloidal, t: np.ndarray
) -> tuple[tuple[float, float], tuple[float, float]]:
    """(q0, dq0): --q0 and --dq0, each by default the law's state at the first time."""
    start = law.states(t[:1])
    q0 = args.q0 or (float(start.phi1[0]), float(start.phi2[0]))
    dq0 = args.dq0 or (float(start.dphi1[0]), float(start.dphi2[0]))
    return (q0[0], q0[1]), (dq0[0], dq0[1])


def _plot_simulation(
    result: SimulationResult,
    reference: JointStates | None,
    errors: tuple[np.ndarray, np.ndarray] | None,
    title: str,
) -> Any:
    """The figure of ``simulate --plot``: the simulated angles (with the reference law when
    there is one) and, below, the tracking errors, one column per bar, in plot.py's style."""
    import matplotlib

    from . import plot

    with matplotlib.rc_context(cast(Any, plot.STYLE)):
        nrows = 1 if errors is None else 2
        height = 2.4 * nrows + (0.5 if reference is not None else 0.0) + 0.3
        fig, axes = plot._figure(nrows, 2, (7.0, height), sharex="col")
        handles: list[Any] = []
        for b in range(2):
            ax = axes[0, b]
            lines = []
            if reference is not None:
                lines += ax.plot(result.t, getattr(reference, f"phi{b + 1}"), color="0.45",
                                 linestyle="--", linewidth=1.2)
            lines += ax.plot(result.t, getattr(result, f"phi{b + 1}"), **plot._style(0))
            ax.set_title(plot.BARS[b])
            ax.set_ylabel(f"$\\varphi_{b + 1}$ (rad)")
            handles = lines
            if errors is not None:
                axes[1, b].plot(result.t, errors[b], color="C3")
                axes[1, b].axhline(0.0, color="0.3", linewidth=0.6)
                axes[1, b].set_ylabel(f"$e_{b + 1}$ (rad)")
            axes[nrows - 1, b].set_xlabel("t (s)")
        if reference is not None:
            plot._legend(fig, handles, ["reference (law)", "simulated"])
        fig.suptitle(title)
    return fig


def simulate_command(args: argparse.Namespace) -> int:
    """Forward dynamics of one design under a torque source, to CSV (and optionally a figure)."""
    _check_outputs(args)
    arm = arm_from_args(args)
    platform = platform_from_args(args)
    law = law_from_args(args)
    torque, told = _torque_from_args(args, law, platform)
    solver = _solver_from_args(args)
    t = _times(args, law)
    q0, dq0 = _initial_from_args(args, law, t)
    r = simulate(arm, platform, torque, t, q0=q0, dq0=dq0, method=args.method, **solver)
    names = ["t", "phi1", "phi2", "dphi1", "dphi2", "H", "work"]
    cols = [r.t, r.phi1, r.phi2, r.dphi1, r.dphi2, r.H, r.work]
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
    if args.plot is not None:
        _use_agg()
        from . import plot

        title = f"{_describe(platform)}; {told}"
        plot.save(_plot_simulation(r, reference, errors, title), args.plot)
        print(f"wrote {args.plot}")
    return 0


def equations(args: argparse.Namespace) -> int:
    """Print the equations of motion derived symbolically by SymPy (rrplane.symbolic)."""
    try:
        from . import symbolic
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


# --------------------------------------------------------------------------------------------
# the parser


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
                    "conclusions.md with fig9_conclusions.png (the paper's conclusions tested "
                    "on a sweep) and errata.md (the corrections, with numbers).")
    p.add_argument("--out", default="rrplane-paper", metavar="DIR",
                   help="output directory, created if missing (default rrplane-paper)")
    p.add_argument("--omega0", type=positive, default=PAPER["omega0"], metavar="RAD/S",
                   help="law frequency; the paper does not print it (rad/s; default 2 pi)")
    p.add_argument("--altitude", type=nonnegative, default=STATION_ALTITUDE, metavar="M",
                   help=f"station altitude (m; default {STATION_ALTITUDE:g})")
    p.add_argument("--samples", type=samples, default=2001,
                   help="time samples over one period for Figs. 4-8 and the tables "
                        "(default 2001)")
    p.add_argument("--dpi", type=positive, default=150, help="figure resolution (default 150)")
    p.set_defaults(func=paper)


def add_time_options(g: Any) -> None:
    """--t-end --samples (to a parser or an argument group; read by :func:`_times`)."""
    g.add_argument("--t-end", type=positive, metavar="S",
                   help="end of the time span (s; default one period of the law)")
    g.add_argument("--samples", type=samples, default=1001,
                   help="number of time samples from 0 to --t-end (default 1001)")


def _add_torques(sub: Any) -> None:
    p = sub.add_parser("torques", help="motor torques of one design to CSV (and a figure)",
                       description="Inverse dynamics of the law (1)-(2) for one arm on one "
                                   "platform: columns t, M1, M2 (N m), and with --terms the "
                                   "platform-frame contributions <term>_M1, <term>_M2 for "
                                   f"{', '.join(TERM_NAMES)}.")
    add_platform_options(p)
    add_law_options(p)
    add_arm_options(p)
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
    add_platform_options(p)
    add_law_options(p)
    add_arm_options(p)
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
    g.add_argument("--method", choices=METHODS, default="dopri5",
                   help="dopri5 (default: adaptive Dormand-Prince 5(4)) or rk4 (fixed steps: "
                        "the sample spacing, or --step)")
    g.add_argument("--rtol", type=positive,
                   help=f"dopri5: relative tolerance (default {DEFAULT_RTOL:g})")
    g.add_argument("--atol", type=positive,
                   help=f"dopri5: absolute tolerance (default {DEFAULT_ATOL:g})")
    g.add_argument("--max-step", type=positive, metavar="S",
                   help="dopri5: largest step (s; default none)")
    g.add_argument("--max-steps", type=steps, metavar="N",
                   help=f"dopri5: most steps before giving up (default {DEFAULT_MAX_STEPS})")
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


#: The subcommands, in the order of ``rrplane --help``: each adds its parser to the argparse
#: subparsers object it is given (its return value is ignored) and sets ``func``, called with
#: the parsed arguments and returning the exit status. To add one, append its adder here, e.g.
#: ``add_parser`` of :mod:`rrplane.sweep_cli`. They can reuse add_arm_options, add_law_options,
#: add_platform_options, add_time_options and the *_from_args helpers.
COMMANDS: tuple[Callable[[Any], object], ...] = (
    _add_demo,
    _add_paper,
    _add_torques,
    _add_simulate,
    _add_equations,
    _add_sweep,
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = _Parser(prog="rrplane",
                     description="Dynamics of a two-bar arm on a moving platform.")
    from . import __version__

    parser.add_argument("--version", action="version", version=f"rrplane {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in COMMANDS:
        add(sub)
    return parser


#: Exit statuses: bad usage or input, a failure while running, Ctrl-C.
EXIT_USAGE, EXIT_FAILURE, EXIT_INTERRUPTED = 2, 1, 130
#: Errors that mean: the command line or its input is wrong (exit status 2).
#: A SweepStoreError counts as one: the store given with --out does not fit the sweep (another
#: sweep's, or damaged): the message says what to do with it.
USAGE_ERRORS: tuple[type[BaseException], ...] = (UsageError, ParameterError,
                                                 MissingDependencyError, SweepStoreError)


def _describe_error(exc: BaseException) -> str:
    """One line saying what went wrong, for any exception."""
    if isinstance(exc, MemoryError):
        detail = _one_line(exc)
        return "out of memory" + (f": {detail}" if detail else "") + \
            " (try fewer samples or a smaller batch)"
    if isinstance(exc, (RrplaneError, UsageError)):
        return _one_line(exc)
    if isinstance(exc, OSError):
        if exc.filename is not None and exc.strerror:
            return f"{exc.filename}: {exc.strerror}"
        return _one_line(exc) or type(exc).__name__
    return (f"internal error: {type(exc).__name__}: {_one_line(exc)} "
            "(please report it with the command line)")


def exit_status(exc: BaseException) -> int:
    """The exit status of a command that raised ``exc``."""
    if isinstance(exc, KeyboardInterrupt):
        return EXIT_INTERRUPTED
    return EXIT_USAGE if isinstance(exc, USAGE_ERRORS) else EXIT_FAILURE


def run_command(command: str, call: Callable[[], int]) -> int:
    """Run ``call`` and turn whatever it raises into one line on stderr and an exit status
    (see :func:`exit_status`); warnings are printed as one line each."""
    def show(message: Warning | str, category: type[Warning], *_: Any, **__: Any) -> None:
        print(f"rrplane {command}: warning: {_one_line(message)}", file=sys.stderr)

    with warnings.catch_warnings():  # the filters stay the user's; only the format changes
        warnings.showwarning = show
        try:
            return int(call())
        except BrokenPipeError:  # e.g. `rrplane equations | head`: stop quietly
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            return EXIT_FAILURE
        except KeyboardInterrupt:
            print(f"rrplane {command}: interrupted", file=sys.stderr)
            return EXIT_INTERRUPTED
        except Exception as exc:  # noqa: BLE001 (every failure is one line, never a traceback)
            print(f"rrplane {command}: error: {_describe_error(exc)}", file=sys.stderr)
            return exit_status(exc)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status: 0, 2 for bad usage or input, 1 for a failure
    while running (integration, I/O, memory), 130 for Ctrl-C."""
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error already reported
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except KeyboardInterrupt:
        print("rrplane: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    return run_command(args.command, lambda: args.func(args))
