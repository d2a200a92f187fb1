"""Options shared by the commands: value types, and the arm, platform, law and time options
read from the parameter table (:mod:`rrplane.parameters`), with the ``*_from_args`` builders.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import Any

from .. import parameters
from .._params import MAX_COUNT, shared_doc
from ..errors import PlatformSpecError
from ..model import Arm, Law, Platform, PointToPoint, SplineLaw, build

#: Platform kinds of ``--platform``.
PLATFORMS: tuple[str, ...] = parameters.PLATFORM_KINDS


class UsageError(Exception):
    """A bad combination of options (reported like an argparse error: one line, status 2)."""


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


def _not_nan(text: str) -> float:
    """A number that may be inf (a drive's limit), never NaN."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if math.isnan(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not a number")
    return value

positive = _number("a positive number", lambda v: v > 0)
#: A figure's resolution: from 1 dpi to 1200 dpi (beyond, a figure exceeds the 2**16 pixels a
#: side that matplotlib draws, or the memory of most machines).
dpi = _number("a resolution from 1 to 1200 dpi", lambda v: 1 <= v <= 1200)
nonnegative = _number("a number >= 0", lambda v: v >= 0)


def _integer(least: int, what: str) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"{value} is {what}")
        if value > MAX_COUNT:
            raise argparse.ArgumentTypeError(f"{value} is too large (at most 2**40 = "
                                             f"{MAX_COUNT})")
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
    default = parameters.describe_default(name)
    return f"{row.description} ({row.unit}{'; default ' + default if default else ''})"


#: The parameters the option helpers share (``shared_doc``'s fragments).
_PARSER_DOC: dict[str, str] = {
    "parser": """
        Parameters
        ----------
        p : argparse.ArgumentParser
            The (sub)command's parser.
        """,
    "args": """
        Parameters
        ----------
        args : argparse.Namespace
            The parsed command line.
        """,
}


def _add_number_option(g: Any, name: str, kind: Callable[[str], float], default: Any) -> None:
    """The numeric option of a parameter of the table: its flag, ``dest`` the parameter's name,
    its unit as the metavar, its description and default as the help."""
    row = parameters.BY_NAME[name]
    g.add_argument(row.option, dest=name, type=kind, default=default,
                   metavar=row.unit.upper().replace(" ", ""), help=_help(name))


@shared_doc(**_PARSER_DOC)
def add_arm_options(p: argparse.ArgumentParser) -> None:
    """Add the arm's options to a parser.

    ``--l1 --l2 --m1 --m2`` (default: the paper's) and ``--c1 --c2 --J1 --J2 --payload``.

    {parser}
    """
    g = p.add_argument_group("arm")
    for name in parameters.names("arm"):
        _add_number_option(g, name, finite, parameters.BY_NAME[name].default)
    d = p.add_argument_group("drive trains (docs/theory.md §15; any of them gives the arm both "
                             "drives, the others at their defaults)")
    for name in parameters.names("drive"):
        _add_number_option(d, name, _not_nan, None)


@shared_doc(**_PARSER_DOC)
def add_law_options(p: argparse.ArgumentParser) -> None:
    """Add the motion law's options to a parser.

    ``--A1 --A2 --omega0 --phi10 --phi20`` (the law (1)-(2); default: the paper's), or a
    point-to-point move with ``--duration --profile --accel-fraction`` (docs/theory.md §14).
    Only the amplitudes get their default here: the others stay None when not given, so that
    :func:`law_from_args` can tell which law was asked for.

    {parser}
    """
    g = p.add_argument_group("motion law: (1)-(2), or point-to-point with --duration")
    for name in parameters.names("motion"):
        row = parameters.BY_NAME[name]
        default = row.default if name in ("A1", "A2") else None
        if row.choices:
            g.add_argument(row.option, dest=name, choices=row.choices, default=None,
                           help=_help(name))
            continue
        _add_number_option(g, name, finite, default)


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
    for old in (o for o, n in parameters.RENAMED.items() if n == key):
        g.add_argument(f"--{prefix}{old.replace('_', '-')}", dest=dest, type=finite,
                       action=Renamed, new=flag, help=argparse.SUPPRESS)


class Renamed(argparse.Action):
    """An option's old spelling (``parameters.RENAMED``): stores the value under the new
    option's name and says on stderr which option to write instead (kept one release)."""

    def __init__(self, *args: Any, new: str, **kwargs: Any) -> None:
        self.new = new
        super().__init__(*args, **kwargs)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: Any, option_string: str | None = None) -> None:
        print(f"{parser.prog}: warning: {option_string} is deprecated: write {self.new} (the "
              "old option goes in the next release)", file=sys.stderr)
        setattr(namespace, self.dest, values)


@shared_doc(**_PARSER_DOC)
def add_platform_options(p: argparse.ArgumentParser) -> None:
    """Add ``--platform`` and the options of each kind to a parser.

    Which options apply to which kind is checked by :func:`platform_from_args`.

    {parser}
    """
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
        return build.make_platform(kind, values)
    except PlatformSpecError as exc:
        raise UsageError(str(exc)) from None


@shared_doc(**_PARSER_DOC)
def platform_from_args(args: argparse.Namespace) -> Platform:
    """The platform of ``--platform`` and its options.

    {args}

    Returns
    -------
    Platform
        The platform.

    Raises
    ------
    UsageError
        For an option that does not apply to the kind, or a kind's missing option.
    """
    return _platform(args.platform, {k: getattr(args, k) for k in _PLATFORM_OPTIONS})


@shared_doc(**_PARSER_DOC)
def arm_from_args(args: argparse.Namespace) -> Arm:
    """The arm of ``--l1 --l2 --m1 --m2`` and the optional ``--c1 --c2 --J1 --J2 --payload``.

    Any drive option (``--gear1`` ... ``--torque-rms-max2``) gives the arm both drives.

    {args}

    Returns
    -------
    Arm
        The arm.
    """
    v = {k: getattr(args, k) for k in parameters.names("arm")}
    drives = build.make_drives({k: getattr(args, k, None)
                                     for k in parameters.names("drive")})
    return Arm(v.pop("l1"), v.pop("l2"), v.pop("m1"), v.pop("m2"), **v, drives=drives)


def law_from_args(args: argparse.Namespace) -> Law:
    """The law of the command line's motion options.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line: ``--A1 --A2 --omega0 --phi10 --phi20``, or the point-to-point
        move of ``--duration --profile --accel-fraction`` (with the amplitudes and start
        angles).

    Returns
    -------
    Cycloidal or PointToPoint
        The law.

    Raises
    ------
    UsageError
        If ``--omega0`` is given with a point-to-point move.
    """
    try:
        return build.make_law({k: getattr(args, k) for k in parameters.names("motion")})
    except PlatformSpecError as exc:
        raise UsageError("--omega0 is the cycloidal law's: a point-to-point move (--duration, "
                         "--profile, --accel-fraction) takes --duration instead") from exc


@shared_doc(**_PARSER_DOC)
def add_design_options(p: argparse.ArgumentParser) -> None:
    """Add the options of one design to a parser: the platform's, the law's, then the arm's.

    Every command that computes one design takes these three groups, in this order (the order
    of its ``--help``).

    {parser}
    """
    add_platform_options(p)
    add_law_options(p)
    add_arm_options(p)


@shared_doc(**_PARSER_DOC)
def design_from_args(args: argparse.Namespace) -> tuple[Arm, Platform, Law]:
    """The design of :func:`add_design_options`' options.

    Built in the order arm, platform, law: the first bad option is the one reported.

    {args}

    Returns
    -------
    tuple of Arm, Platform and Law
        ``(arm, platform, law)``, from :func:`arm_from_args`, :func:`platform_from_args` and
        :func:`law_from_args`.

    Raises
    ------
    UsageError
        As those raise it.
    """
    arm = arm_from_args(args)
    platform = platform_from_args(args)
    return arm, platform, law_from_args(args)


def describe_law(law: Law) -> str:
    """A short text naming a scalar law, for figure titles.

    Parameters
    ----------
    law : Cycloidal or PointToPoint
        The law (scalar parameters).

    Returns
    -------
    str
        E.g. ``A1 = 1 rad, A2 = 2 rad, ω0 = 6.283 rad/s``.
    """
    amp = f"A1 = {float(law.A1):g} rad, A2 = {float(law.A2):g} rad"
    if isinstance(law, PointToPoint):
        return f"{law.profile} move, {amp}, over {float(law.duration):.4g} s"
    if isinstance(law, SplineLaw):
        return f"spline move ({law.knots} intervals), {amp}, over {float(law.duration):.4g} s"
    return f"{amp}, ω0 = {float(law.omega0):.4g} rad/s"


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


def add_time_options(g: Any) -> None:
    """Add ``--t-end`` and ``--samples`` to a parser or an argument group.

    Parameters
    ----------
    g : argparse.ArgumentParser or argparse._ArgumentGroup
        Where to add them.
    """
    g.add_argument("--t-end", type=positive, metavar="S",
                   help="end of the time span (s; default one period of the law)")
    g.add_argument("--samples", type=samples, default=1001,
                   help="number of time samples from 0 to --t-end (default 1001)")
