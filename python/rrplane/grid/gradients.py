"""Gradients of a sweep's reductions: ``sweep(..., wrt=("m2", "omega"))`` (docs/theory.md §19).

For every kept reduction that has a gradient and every name of ``wrt`` the Dataset gains
``d<var>_d<name>``, e.g. ``dM1_rms_dm2`` (N m/kg), over the grid's dimensions. They are computed
in the Rust core beside the reductions, chunk by chunk (``rrplane._core.reduce_gradients``):
the derivative of each reduction's own formula with the same trapezoid weights, from the exact
per-sample derivatives of the dual-number kernel (docs/theory.md §16.1). A peak's gradient is
the derivative at the peak's sample (one-sided where the peak moves between samples); the flag
``nonfinite`` has none.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core, parameters
from ..dynamics.derivatives import as_wrt, check_applicable
from ..errors import ParameterError

#: The reductions that have a gradient (``nonfinite``, a flag, and the drives' reductions and
#: ``T_min`` of a sweep with drives, which refuses ``wrt``, have none).
GRADIENT_REDUCTIONS: tuple[str, ...] = (tuple(_core.GRADIENT_REDUCTIONS)
                                        + tuple(_core.LOAD_GRADIENT_REDUCTIONS))
#: The reductions whose gradient is the derivative at one sample (the peak's).
PEAK_REDUCTIONS: frozenset[str] = frozenset(v for v in GRADIENT_REDUCTIONS
                                            if v.endswith("_peak"))

__all__ = ["GRADIENT_REDUCTIONS", "PEAK_REDUCTIONS", "gradient_attrs", "gradient_name",
           "gradient_variables", "parse_gradient_name"]


def gradient_name(var: str, name: str) -> str:
    """The Dataset's name of a reduction's derivative.

    Parameters
    ----------
    var : str
        The reduction, e.g. ``"M1_rms"``.
    name : str
        The parameter, e.g. ``"m2"``.

    Returns
    -------
    str
        ``"d<var>_d<name>"``, e.g. ``"dM1_rms_dm2"``.
    """
    return f"d{var}_d{name}"


#: Every gradient variable's name mapped to its reduction and parameter.
_BY_NAME: dict[str, tuple[str, str]] = {
    gradient_name(v, p): (v, p) for v in GRADIENT_REDUCTIONS for p in _core.DERIVATIVE_PARAMS
}


def parse_gradient_name(variable: str) -> tuple[str, str] | None:
    """The reduction and parameter of a gradient variable's name (None for another name).

    Parameters
    ----------
    variable : str
        A data variable's name.

    Returns
    -------
    tuple of str or None
        ``(reduction, parameter)``, e.g. ``("M1_rms", "m2")`` for ``"dM1_rms_dm2"``.
    """
    return _BY_NAME.get(variable)


def _per(unit: str, denominator: str) -> str:
    if denominator in ("", "1"):
        return unit
    if " " in denominator or "/" in denominator:
        denominator = f"({denominator})"
    return f"{unit}/{denominator}"


def gradient_attrs(var: str, name: str, units: str) -> dict[str, str]:
    """The units and long name of ``d<var>_d<name>``.

    Parameters
    ----------
    var : str
        The reduction.
    name : str
        The parameter.
    units : str
        The reduction's units.

    Returns
    -------
    dict of str to str
        ``units`` (the reduction's per the parameter's, e.g. ``"N m/kg"``) and ``long_name``.
    """
    how = ("at the peak's sample: sgn(x) dx/d{p} there, one-sided where the peak moves "
           "between samples" if var in PEAK_REDUCTIONS
           else "exact: the derivative of the reduction's trapezoidal formula")
    return {"units": _per(units, parameters.unit(name)),
            "long_name": f"derivative of {var} with respect to {name} "
                         f"({how.format(p=name)}; docs/theory.md §19)"}


def gradient_variables(variables: Sequence[str], wrt: Sequence[str]) -> tuple[str, ...]:
    """The gradient variables ``d<var>_d<name>`` of the kept reductions.

    One for each reduction that has a gradient (in order), then each name of ``wrt`` (in
    order).

    Parameters
    ----------
    variables : sequence of str
        The reductions kept.
    wrt : sequence of str
        The parameter names.

    Returns
    -------
    tuple of str
        The names.
    """
    return tuple(gradient_name(v, p) for v in variables if v in GRADIENT_REDUCTIONS
                 for p in wrt)


def check_wrt(wrt: Any, *, dynamics: str, drives: bool, platform: Any, motion: Any,
              variables: Sequence[str]) -> tuple[str, ...]:
    """The checked names of a sweep's ``wrt`` (empty for None), or a refusal.

    Parameters
    ----------
    wrt : str or sequence of str or None
        The names, from :data:`rrplane.DERIVATIVE_PARAMS`.
    dynamics : str
        The sweep's dynamics ("inverse" or "forward").
    drives : bool
        Whether the designs have drive trains.
    platform : Platform
        The base platform.
    motion : Cycloidal, PointToPoint or JointStates
        The motion.
    variables : sequence of str
        The reductions kept.

    Returns
    -------
    tuple of str
        The names, in order.

    Raises
    ------
    ParameterError
        An unknown, repeated or inapplicable name (named), a forward sweep, a sweep with
        drive trains, or no kept reduction with a gradient.
    """
    if wrt is None:
        return ()
    names = as_wrt(wrt)
    if not names:
        return ()
    if dynamics != "inverse":
        raise ParameterError("wrt: a forward sweep has no gradients (its reductions come from "
                             "a numerical integration, which is not differentiated); sweep "
                             "dynamics='inverse'", name="wrt", value=list(names))
    if drives:
        raise ParameterError("wrt: a sweep with drive trains has no gradients (the rotors' "
                             "terms are not seeded in the derivative pass, docs/theory.md "
                             "§16.2); remove the drives or wrt", name="wrt", value=list(names))
    check_applicable(names, platform, motion)
    if not any(v in GRADIENT_REDUCTIONS for v in variables):
        raise ParameterError(f"wrt: none of the reductions {', '.join(variables)} has a "
                             f"gradient (those that do: {', '.join(GRADIENT_REDUCTIONS)})",
                             name="wrt", value=list(names))
    return names


def chunk_gradients(n: int, columns: tuple[Any, Any, Any], t: NDArray[np.float64],
                    wrt: Sequence[str], variables: Sequence[str], frame: str, loads: bool,
                    threads: int | None) -> dict[str, NDArray[np.float64]]:
    """The gradient variables of one chunk, by the core's gradient pass.

    Parameters
    ----------
    n : int
        The chunk's designs.
    columns : tuple
        The arm's, platform's and motion's core columns.
    t : numpy.ndarray
        The times (s).
    wrt : sequence of str
        The parameter names.
    variables : sequence of str
        The reductions kept.
    frame : str
        The formulation.
    loads : bool
        Whether the loads' reductions are kept.
    threads : int or None
        Threads in the core.

    Returns
    -------
    dict of str to numpy.ndarray
        ``d<var>_d<name>`` to ``n`` values each.
    """
    arm, platform, motion = columns
    out = _core.reduce_gradients((n, arm, platform, motion, t), list(wrt), frame=frame,
                                 loads=loads, threads=threads)
    return {gradient_name(v, p): np.asarray(out[f"{p}/{v}"], dtype=np.float64)
            for v in variables if v in GRADIENT_REDUCTIONS for p in wrt}
