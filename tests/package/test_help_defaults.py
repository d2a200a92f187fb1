"""Help and docstrings say what the code does (issue 25, item 6).

Every default an option's ``--help`` states, for every command, is checked: an option of a
parameter of the table (``rrplane.parameters``) states the table's default and its platform
kinds' own (``--omega``: ``default 0; rotating: 1; spin-up: required``), and those kinds'
defaults are what :func:`rrplane.model.build.make_platform` does; another option states
argparse's default, or, when argparse leaves it None, the default of the API function the
command calls. A default stated in words (``one period of the law``) is listed here with what
it means. ``min_duration``'s docstring names every law it takes, and takes each.

Reference: the parameter table, argparse's defaults and the API's signatures (read, not
restated), and :func:`make_platform`'s platforms.
"""

from __future__ import annotations

import argparse
import copy
import inspect
import re

import numpy as np
import pytest

import rrplane
from rrplane import parameters
from rrplane.cli import build_parser
from rrplane.errors import PlatformSpecError
from rrplane.model.build import make_platform

#: Options that argparse leaves None whose default is the API function's keyword default.
API_DEFAULTS = {"rtol": (rrplane.simulate, "rtol"), "atol": (rrplane.simulate, "atol"),
                "max_steps": (rrplane.simulate, "max_steps"),
                "frame": (rrplane.inverse_dynamics, "frame")}
#: Defaults stated in words: option dest -> the stated text (what the command does instead).
IN_WORDS = {
    "t_end": "one period of the law",       # commands.py: the law's duration
    "max_step": "none",                     # simulate(max_step=None): no bound
    "step": "the sample spacing",           # simulate(step=None) with rk4
    "samples": "25 per interval + 1",       # optimize: optimize_motion's own rule
    "width": "80",                          # SymPy's default width (symbolic.pretty)
    "method": "dop853 for rtol < 1e-08, else dopri5",
    "scheduler": "in-process on all cores",
    "planned_on": "same",
}


def _subparsers() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return dict(sub.choices)  # type: ignore[arg-type]


def _number(text: str) -> float:
    """A stated number: ``1e-10``, ``400000``, or ``2 pi``."""
    m = re.fullmatch(r"([\d.e+-]+)?\s*pi", text.strip())
    if m:
        return float(m.group(1) or 1.0) * np.pi
    return float(text)


def _stated(help_text: str) -> str | None:
    """The default a help text states: ``(unit; default X)``, ``default X`` or ``X (default)``."""
    m = re.search(r"default:? ([^;)]+(?:; [\w-]+: [^;)]+)*)", help_text)
    if m:
        return m.group(1).strip()
    m = re.search(r"(\w+) \((?:the paper's, )?default\)", help_text)
    return m.group(1) if m else None


def _table_row(dest: str) -> parameters.Parameter | None:
    name = dest.removeprefix("planned_")
    return parameters.BY_NAME.get(name)


def test_every_stated_default_is_the_default() -> None:
    checked = 0
    for command, parser in _subparsers().items():
        design = parser.get_default("design") or {}
        for action in parser._actions:
            if not action.help or action.help is argparse.SUPPRESS:
                continue
            if action.dest in design:
                # size sets its design options' defaults to None, to tell a given option from
                # a default next to --config; what it applies otherwise is kept beside them
                action = copy.copy(action)
                action.default = design[action.dest][1]
            help_text = " ".join(action.help.split())
            where = f"rrplane {command} {'/'.join(action.option_strings)}"
            if action.dest == "platform" and command != "equations":
                rotating = re.search(r"rotating \([^)]*default ([\d.]+) rad/s\)", help_text)
                assert rotating, where
                assert _number(rotating.group(1)) == parameters.KIND_DEFAULTS["rotating"]["omega"]
                assert help_text.startswith("fixed (default)") and action.default == "fixed"
                checked += 2
                continue
            stated = _stated(help_text)
            if stated is None:
                continue
            row = _table_row(action.dest)
            if action.dest in ("field", "planned_field"):
                assert stated == "uniform", where  # make_platform's field default
                assert repr(make_platform("station", {})) == repr(
                    make_platform("station", {"field": "uniform"}))
            elif action.dest in ("gravity", "planned_gravity"):
                assert stated.split(";")[0] == "0 0", where
                assert (parameters.BY_NAME["gravity_x"].default,
                        parameters.BY_NAME["gravity_y"].default) == (0.0, 0.0)
            elif row is not None and row.default is None:
                # a derived default (``c1``: ``l1/2``): the table's description states it
                assert f"default {stated}" in row.description, (where, stated)
            elif row is not None and (
                    action.default is None or action.default == row.default):
                # the platform kinds' own defaults, as the table states them
                expected = parameters.describe_default(row.name).split("; ")
                assert stated.split("; ")[1:] == expected[1:], (where, stated)
                value = stated.split(";")[0]
                assert (value == row.default if isinstance(row.default, str)
                        else _number(value) == row.default), (where, stated)
            elif action.dest in IN_WORDS and action.default is None or (
                    command == "optimize" and action.dest == "samples"):
                assert stated.startswith(IN_WORDS[action.dest]), (where, stated)
            elif action.default is not None:
                expected = action.default
                assert (_number(stated.split(":")[0]) == expected
                        if isinstance(expected, int | float) else stated.startswith(expected)), (
                    where, stated, expected)
            else:
                func, keyword = API_DEFAULTS[action.dest]
                expected = inspect.signature(func).parameters[keyword].default
                assert (stated == expected if isinstance(expected, str)
                        else _number(stated) == expected), (where, stated, expected)
            checked += 1
    assert checked >= 200, checked  # every command's options, the shared ones included


def test_kind_defaults_are_what_make_platform_does() -> None:
    """KIND_DEFAULTS (stated in the help) against the platforms make_platform builds."""
    needs = {"spin-up": {"omega": 1.0, "spin_duration": 2.0}, "free": {"inertia": 3.0}}
    for kind in parameters.PLATFORM_KINDS:
        own = parameters.KIND_DEFAULTS.get(kind, {})
        given = needs.get(kind, {})
        platform = make_platform(kind, given)
        for name in parameters.platform_names(kind):
            if name in given or not hasattr(platform, name):
                continue
            expected = own.get(name, parameters.BY_NAME[name].default)
            if expected == "from altitude":
                expected = parameters.EARTH_RADIUS + parameters.BY_NAME["altitude"].default
            assert getattr(platform, name) == expected, (kind, name)
        for name, value in own.items():
            if value == parameters.REQUIRED:
                with pytest.raises(PlatformSpecError):
                    make_platform(kind, {k: v for k, v in given.items() if k != name})
    assert make_platform("rotating", {}).omega == parameters.ROTATING_OMEGA


def test_format_default_reads_back() -> None:
    for value in (0.0, 1.0, 400e3, parameters.MU_EARTH, 2 * np.pi, 1 / 3, float("inf")):
        assert float(parameters.format_default(value)) == value
    assert parameters.format_default(1.0) == "1"
    assert parameters.describe_default("omega") == "0; rotating: 1; spin-up: required"
    assert parameters.describe_default("c1") == ""


def test_min_duration_docstring_names_the_laws_it_takes() -> None:
    doc = inspect.getdoc(rrplane.min_duration) or ""
    law_type = re.search(r"^law : (.*)$", doc, re.M)
    assert law_type is not None
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=(rrplane.Drive(gear=100, torque_max=1.3),
                                                  rrplane.Drive(gear=50, torque_max=1.0)))
    laws = {"Cycloidal": rrplane.Cycloidal(1.0, 2.0, 2 * np.pi),
            "PointToPoint": rrplane.PointToPoint(1.0, 2.0, 1.0, profile="poly345"),
            "SplineLaw": rrplane.optimize_motion(arm, rrplane.Platform.fixed(), 1.0, 2.0, 1.0,
                                                 knots=4, objective="rms").law}
    for name, law in laws.items():
        assert name in law_type.group(1), name
        s = rrplane.min_duration(arm, rrplane.Platform.rotating(1.0), law, samples=201)
        assert np.isfinite(s.duration) and s.duration > 0, name
