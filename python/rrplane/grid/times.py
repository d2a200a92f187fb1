"""The times of a sweep: where each design's move ends, the check that an explicit ``t`` covers
every move, and the times of each design when the sweep samples each over its own move.

A reduction named for a move (``M1_peak``, ``work``, ...) must cover the move: a ``t`` that
ends before a design's move ends would reduce part of it, silently. So an explicit ``t`` must
start at or before 0 and end at or after the longest move of the grid, unless the caller asks
for a window (``window=True``); ``t=None`` samples each design over its own move, ``samples``
times from 0 to the move's end (docs/sweep.md, "Times").
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from .._params import as_count, as_flag
from ..errors import ParameterError

#: The law parameter that sets the end of each law's move (a Cycloidal's period 2 pi/omega0).
MOVE_END_PARAMETER: dict[str, str] = {"cycloidal": "omega0", "point_to_point": "duration",
                                      "spline": "duration"}
#: Default number of samples of each design's move with ``t=None``.
DEFAULT_SAMPLES = 1001
#: Most samples per design (8 bytes each, per series of a chunk).
MAX_SAMPLES = 100_000_000
#: Relative slack on a move's end: ``t[-1]`` from ``np.linspace(0, D, n)`` may round below D.
END_SLACK = 1e-12


def move_ends(law_kind: str, value: NDArray[np.float64]) -> NDArray[np.float64]:
    """The end (s) of the moves whose :data:`MOVE_END_PARAMETER` takes ``value``.

    Parameters
    ----------
    law_kind : {"cycloidal", "point_to_point", "spline"}
        The law's kind.
    value : numpy.ndarray
        The parameter's values (``omega0`` in rad/s, or ``duration`` in s).

    Returns
    -------
    numpy.ndarray
        The moves' ends (s), one per value.
    """
    v = np.asarray(value, dtype=np.float64)
    return 2.0 * math.pi / v if law_kind == "cycloidal" else v


def check_times(t: NDArray[np.float64] | None, samples: object, window: object, *,
                law_kind: str | None, axes: Mapping[str, NDArray[np.float64]],
                base: Mapping[str, float | None], wrt: Sequence[str] | str | None,
                ) -> tuple[NDArray[np.float64] | None, int | None, str | None]:
    """The times of a sweep, checked: ``(t, samples, swept)``.

    Parameters
    ----------
    t : numpy.ndarray or None
        The caller's times (checked 1-D, increasing), or None for each design's own move.
    samples : object
        With ``t=None``: samples per design (default :data:`DEFAULT_SAMPLES`); else None.
    window : object
        Whether an explicit ``t`` may cover part of a move (a bool).
    law_kind : str or None
        The law's kind, or None for explicit joint states (no move to cover).
    axes : mapping of str to numpy.ndarray
        The grid's axes.
    base : mapping of str to float or None
        The fixed parameters (the move's end parameter when it is not swept).
    wrt : object
        The gradients' parameter names asked for (None or names).

    Returns
    -------
    tuple
        ``t`` (shared times; None when each design has its own), ``samples`` (per design,
        with ``t`` None) and the swept parameter that sets each design's times (or None).

    Raises
    ------
    ParameterError
        ``t`` ends before (or starts after) a design's move and ``window`` is False (the
        designs named); ``t`` and ``samples`` both given; ``t=None`` for explicit joint states;
        a gradient with respect to the parameter that sets each design's times.
    """
    window = as_flag("window", window)
    if t is not None:
        if samples is not None:
            raise ParameterError(f"samples = {samples!r}: give t (the same times for every "
                                 "design) or samples (each design over its own move), not both",
                                 name="samples", value=samples)
        if law_kind is None or window:
            return t, None, None
        name = MOVE_END_PARAMETER[law_kind]
        values = axes.get(name)
        given = np.atleast_1d(values if values is not None else np.asarray(base[name]))
        ends = move_ends(law_kind, given)
        late = given[ends * (1.0 - END_SLACK) > t[-1]]
        if t[0] > 0.0:
            raise ParameterError(
                f"t starts at {t[0]:g} s, after the moves start (t = 0): the reductions would "
                "miss their beginning; start t at 0, give t=None (each design over its own "
                "move), or window=True to reduce over t as given", name="t", value=float(t[0]))
        if late.size:
            shown = ", ".join(f"{v:g}" for v in late[:5]) + (", ..." if late.size > 5 else "")
            raise ParameterError(
                f"t ends at {t[-1]:g} s, before the moves of the designs with {name} = {shown} "
                f"end (the longest at {float(np.max(ends)):g} s): their reductions would cover "
                "part of the move; extend t, give t=None (each design over its own move, "
                "samples=...), or window=True to reduce over t as given", name="t",
                value=float(t[-1]))
        return t, None, None
    if law_kind is None:
        raise ParameterError("t = None: explicit joint states need their times t (only a "
                             "motion law has a move to sample)", name="t", value=None)
    if window:
        raise ParameterError("window = True: a window is a t given explicitly; with t=None "
                             "each design is sampled over its whole move", name="window",
                             value=True)
    count = as_count("samples", DEFAULT_SAMPLES if samples is None else samples, least=2,
                     most=MAX_SAMPLES)
    assert count is not None
    name = MOVE_END_PARAMETER[law_kind]
    # Swept or not, with t=None the times stretch with this parameter, which the core's
    # gradient (at fixed times) does not follow: refused in both cases.
    names = [wrt] if isinstance(wrt, str) else list(wrt or ())
    if name in names:
        raise ParameterError(
            f"wrt: {name!r} sets each design's times with t=None, and the gradient of a "
            "reduction over a move that stretches with it is not computed; give an explicit t "
            "covering every move for the gradient at fixed times", name="wrt", value=name)
    if name not in axes:  # one move for every design: one shared t
        end = float(move_ends(law_kind, np.asarray(base[name])))
        shared = np.linspace(0.0, end, count)
        shared.setflags(write=False)
        return shared, None, None
    return None, count, name


def design_times(law_kind: str, value: float, samples: int) -> NDArray[np.float64]:
    """The times of one design sampled over its own move: ``samples`` from 0 to its end.

    Parameters
    ----------
    law_kind : str
        The law's kind.
    value : float
        The design's :data:`MOVE_END_PARAMETER`.
    samples : int
        The number of samples.

    Returns
    -------
    numpy.ndarray
        The times (s), read-only.
    """
    t = np.linspace(0.0, float(move_ends(law_kind, np.asarray(value))), samples)
    t.setflags(write=False)
    return t
