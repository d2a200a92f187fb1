"""The ``rrplane`` command line (also ``python -m rrplane``).

Commands: ``demo`` (peak torques of the paper's arm), ``paper`` (the paper's numerical
applications, its conclusions tested, its errata: see :mod:`rrplane.paper`), ``torques``
(inverse dynamics of one design to CSV, optionally plotted), ``simulate`` (forward dynamics of
one design under a torque source of :mod:`rrplane.model.sources`, to CSV, optionally plotted) and
``equations`` (the equations of motion derived by SymPy, see :mod:`rrplane.symbolic`).

Every error is one line on stderr, never a traceback: exit status 2 for a usage error or bad
input (a bad option, a parameter out of its domain, a bad configuration), 1 for a failure while
running (an integration that cannot proceed, an I/O error such as an unwritable or full
output, running out of memory, a corrupt store), 130 for Ctrl-C. Warnings (e.g.
:class:`rrplane.UnitsWarning`) are one line each too. Every file written goes through
:mod:`rrplane._io` (a temporary file beside the target, renamed into place when complete), so
a failure never leaves a truncated output. The commands stay thin: the dynamics run in
the Rust core through :func:`rrplane.inverse_dynamics` and :func:`rrplane.simulate`, reports are
built in :mod:`rrplane.paper` and figures are drawn by :mod:`rrplane.plot`.

Modules: :mod:`~rrplane.cli.options` (value types, the shared options read from the parameter
table, the ``*_from_args`` builders), :mod:`~rrplane.cli.output` (files and plot paths),
:mod:`~rrplane.cli.commands` (demo, paper, torques, equations), :mod:`~rrplane.cli.simulate`,
:mod:`~rrplane.cli.sweep`, :mod:`~rrplane.cli.app` (the parser, :func:`main`, exit statuses).
"""

from .app import COMMANDS, USAGE_ERRORS, build_parser, exit_status, main, run_command
from .options import (
    PLATFORMS,
    UsageError,
    add_arm_options,
    add_design_options,
    add_law_options,
    add_platform_options,
    add_time_options,
    arm_from_args,
    design_from_args,
    law_from_args,
    platform_from_args,
)
from .output import DEFAULT_PLOT_SUFFIX, plot_formats, plot_path
from .simulate import KD, KP, TORQUES, planned_platform_from_args

__all__ = [
    "COMMANDS", "DEFAULT_PLOT_SUFFIX", "KD", "KP", "PLATFORMS", "TORQUES", "USAGE_ERRORS",
    "UsageError", "add_arm_options", "add_design_options", "add_law_options",
    "add_platform_options", "add_time_options", "arm_from_args", "build_parser",
    "design_from_args", "exit_status", "law_from_args", "main",
    "planned_platform_from_args", "platform_from_args", "plot_formats", "plot_path",
    "run_command",
]
