"""The ``rrplane`` parser and :func:`main`: one-line errors and the exit statuses.

Exit status 2 for a usage error or bad input (a bad option, a parameter out of its domain, a bad
configuration), 1 for a failure while running (an integration that cannot proceed, an I/O
error, running out of memory, a corrupt store), 130 for Ctrl-C; every error is one line on
stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import Any, NoReturn

from ..errors import MissingDependencyError, ParameterError, RrplaneError, SweepStoreError
from .animate import _add_animate
from .commands import _add_demo, _add_equations, _add_paper, _add_torques
from .optimize import _add_optimize
from .options import UsageError, _one_line
from .simulate import _add_simulate
from .size import _add_size
from .sweep import add_parser as _add_sweep


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (status 2), without the usage, and
    that reads negative numbers in exponent notation (``--q0 -1e-3 0``) as values, not
    options (Python < 3.13 only recognises ``-1`` and ``-0.5``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$")

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {_one_line(message)} (see {self.prog} --help)\n")


#: Exit statuses: bad usage or input, a failure while running, Ctrl-C.
EXIT_USAGE, EXIT_FAILURE, EXIT_INTERRUPTED = 2, 1, 130
#: The exit statuses as every command's --help states them (docs/guide/cli.rst says the same).
EXIT_HELP = ("Exit status: 0 on success; 2 for a usage error or bad input (an option, a value, a "
             "configuration entry, a store that does not fit); 1 for a failure while running "
             "(an integration that cannot proceed, an I/O error, out of memory); 130 for "
             "Ctrl-C. Every error is one line on stderr.")


#: The subcommands, in the order of ``rrplane --help``: each adds its parser to the argparse
#: subparsers object it is given (its return value is ignored) and sets ``func``, called with
#: the parsed arguments and returning the exit status. To add one, append its adder here, e.g.
#: ``add_parser`` of :mod:`rrplane.sweep_cli`. They can reuse add_arm_options, add_law_options,
#: add_platform_options, add_time_options and the ``*_from_args`` helpers.
COMMANDS: tuple[Callable[[Any], object], ...] = (
    _add_demo,
    _add_paper,
    _add_torques,
    _add_simulate,
    _add_animate,
    _add_equations,
    _add_sweep,
    _add_size,
    _add_optimize,
)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand.

    Returns
    -------
    argparse.ArgumentParser
        The ``rrplane`` parser, with one subparser per command of :data:`COMMANDS`.
    """
    parser = _Parser(prog="rrplane",
                     description="Dynamics of a two-bar arm on a moving platform.")
    from .._version import __version__

    parser.add_argument("--version", action="version", version=f"rrplane {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in COMMANDS:
        add(sub)
    for p in (parser, *sub.choices.values()):
        p.epilog = EXIT_HELP
    return parser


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
    """The exit status of a command that raised an exception.

    Parameters
    ----------
    exc : BaseException
        What the command raised.

    Returns
    -------
    int
        130 for KeyboardInterrupt, 2 for :data:`USAGE_ERRORS`, 1 otherwise.
    """
    if isinstance(exc, KeyboardInterrupt):
        return EXIT_INTERRUPTED
    return EXIT_USAGE if isinstance(exc, USAGE_ERRORS) else EXIT_FAILURE


def run_command(command: str, call: Callable[[], int]) -> int:
    """Run a command, turning whatever it raises into one line on stderr and an exit status.

    Warnings are printed as one line each, each text once.

    Parameters
    ----------
    command : str
        The command's name, for the messages.
    call : callable
        Runs the command; returns its exit status.

    Returns
    -------
    int
        The status ``call`` returned, or :func:`exit_status` of what it raised.
    """
    shown: set[str] = set()

    def show(message: Warning | str, category: type[Warning], *_: Any, **__: Any) -> None:
        # once per text: the same check may warn from several places (the plan, each chunk)
        line = f"rrplane {command}: warning: {_one_line(message)}"
        if line not in shown:
            shown.add(line)
            print(line, file=sys.stderr)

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
    """Entry point of the ``rrplane`` command.

    Parameters
    ----------
    argv : sequence of str or None, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0, 2 for bad usage or input, 1 for a failure while running
        (integration, I/O, memory), 130 for Ctrl-C.
    """
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or a usage error already reported
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except KeyboardInterrupt:
        print("rrplane: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    return run_command(args.command, lambda: args.func(args))
