"""The files a command writes: plot formats and paths, checks before running, CSV.

Every file goes through :mod:`rrplane._io` (a temporary file renamed into place when complete).
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .._io import atomic_open, probe_writable
from ..model import Law
from .options import UsageError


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
    """The figure formats matplotlib can write.

    Returns
    -------
    dict of str to str
        A description of each format, by suffix (without the dot).
    """
    from matplotlib.backend_bases import FigureCanvasBase

    return dict(FigureCanvasBase.get_supported_filetypes())


def plot_path(text: str) -> Path:
    """The file ``--plot`` writes: ``text``, with ``.png`` added when it has no suffix.

    Parameters
    ----------
    text : str
        The value of ``--plot``.

    Returns
    -------
    pathlib.Path
        The file to write.

    Raises
    ------
    UsageError
        For a suffix matplotlib cannot write (checked before any work starts), a name that is
        not a file's, or a missing matplotlib.
    """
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


def _check_plot(args: argparse.Namespace) -> None:
    """Fail early (before computing) when --plot, if given, cannot be written; ``args.plot``
    becomes the path actually written (``.png`` added if it had no suffix)."""
    if args.plot is not None:
        args.plot = str(plot_path(args.plot))
        _check_dir(Path(args.plot), "--plot")


def _write_plot(args: argparse.Namespace, draw: Callable[[Any], Any]) -> None:
    """Write the figure to --plot, if given, and say so.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line (``args.plot`` checked already by :func:`_check_plot`).
    draw : callable
        Draws the figure, given the :mod:`rrplane.plot` module (imported only here, after
        choosing the display-less Agg backend).
    """
    if args.plot is None:
        return
    _use_agg()
    from .. import plot

    plot.save(draw(plot), args.plot)
    print(f"wrote {args.plot}")


def _check_outputs(args: argparse.Namespace) -> None:
    """Fail early (before computing) when --out or --plot cannot be written: a missing or
    unwritable directory, a directory in the file's place, a figure format matplotlib does not
    have. ``args.plot`` becomes the path actually written (``.png`` added if it had no
    suffix)."""
    _check_plot(args)
    if args.out != "-":
        _check_dir(Path(args.out), "--out")
        if args.plot is not None and Path(args.plot).resolve() == Path(args.out).resolve():
            raise UsageError(f"--out and --plot are the same file: {args.out}")


def _times(args: argparse.Namespace, law: Law) -> np.ndarray:
    """--samples times from 0 to --t-end (default: one period of the law)."""
    t_end = float(law.period) if args.t_end is None else args.t_end
    return np.linspace(0.0, t_end, args.samples)


#: Units of the columns the commands write (``name (unit)`` in the header); a term's
#: ``<term>_M1`` / ``<term>_M2`` is a torque (N m).
CSV_UNITS: dict[str, str] = {
    "t": "s", "M1": "N m", "M2": "N m", "theta": "rad", "omega": "rad/s",
    "tau1": "N m", "tau2": "N m", "w1": "rad/s", "w2": "rad/s",
    "phi1": "rad", "phi2": "rad", "dphi1": "rad/s", "dphi2": "rad/s", "H": "J", "work": "J",
    "phi1_ref": "rad", "phi2_ref": "rad", "e1": "rad", "e2": "rad",
}


def csv_unit(name: str) -> str:
    """The unit of a column the commands write (a KeyError for a column without one)."""
    if name.endswith(("_M1", "_M2")):
        return "N m"
    return CSV_UNITS[name]


def _write_csv(out: str, names: Sequence[str], cols: Sequence[np.ndarray]) -> str:
    """Write the columns with a header line ``name (unit)`` to the file ``out`` ('-': standard
    output), every number with 17 significant digits (read back exactly; a negative zero
    written as 0); returns where it went."""
    table = np.column_stack(cols) + 0.0  # -0.0 + 0.0 is +0.0: no "-0" field
    header = ",".join(f"{n} ({csv_unit(n)})" for n in names)
    options: dict[str, Any] = dict(delimiter=",", header=header, comments="",
                                   fmt="%.17g")
    if out == "-":
        np.savetxt(sys.stdout, table, **options)
        return "stdout"
    with atomic_open(out, "w", newline="") as f:  # a failure leaves no truncated CSV
        np.savetxt(f, table, **options)
    return out
