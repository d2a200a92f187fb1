"""Numbers and text from the derived equations: evaluation at high precision (mpmath), the
contributions by effect, and the equations printed in text and LaTeX."""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import cast

import mpmath
import sympy as sp

from .lagrange import (
    _REAL,
    CONTRIBUTIONS,
    Equations,
    W,
    contributions,
    ddphi1,
    ddphi2,
    dphi1,
    dphi2,
    dW,
    gx,
    gy,
    mp,
    phi1,
    phi2,
)


@functools.cache
def _compiled(eq: Equations) -> tuple[tuple[str, ...], Callable[..., tuple[object, ...]]]:
    """Argument names and an mpmath function computing ``(M1, M2)`` then the contributions."""
    args = (*eq.state, *eq.platform_symbols, *eq.parameters)
    parts = contributions(eq)
    outputs = [eq.M1, eq.M2] + [e for name in CONTRIBUTIONS for e in parts[name]]
    fn = sp.lambdify(args, outputs, modules="mpmath")
    return tuple(a.name for a in args), fn


def _evaluate_all(eq: Equations, values: Mapping[str, float], dps: int) -> list[float]:
    """``[M1, M2, relative M1, relative M2, ...]`` evaluated under ``mpmath.workdps(dps)``."""
    names, fn = _compiled(eq)
    unknown = set(values) - set(names)
    if unknown:
        raise ValueError(
            f"unknown names for the {eq.platform!r} platform: {sorted(unknown)}; "
            f"expected a subset of {list(names)}"
        )
    with mpmath.workdps(dps):
        v = {k: mpmath.mpf(x) for k, x in values.items()}
        v.setdefault("mp", mpmath.mpf(0))
        for i in ("1", "2"):
            if "l" + i in v:
                v.setdefault("c" + i, v["l" + i] / 2)
                if "m" + i in v:
                    v.setdefault("J" + i, v["m" + i] * v["l" + i] ** 2 / 12)
        missing = [n for n in names if n not in v]
        if missing:
            raise KeyError(f"missing values for {missing}")
        return [float(cast(float, x)) for x in fn(*(v[n] for n in names))]


def evaluate(eq: Equations, values: Mapping[str, float], *, dps: int = 40) -> tuple[float, float]:
    """Evaluate the motor torques ``(M1, M2)`` at high precision.

    Parameters
    ----------
    eq : Equations
        Equations from :func:`derive`.
    values : mapping of str to float
        A value for every name in ``eq.symbols`` (SI units): the state ``phi1 phi2 dphi1
        dphi2 ddphi1 ddphi2``, the platform's symbols (e.g. ``W dW R gx gy`` for
        ``"general"``) and the bar parameters ``l1 l2 m1 m2``.  Defaults: ``mp = 0`` (no
        payload); ``c_i = l_i / 2`` and ``J_i = m_i l_i**2 / 12`` (homogeneous bar) when
        ``c_i`` or ``J_i`` is missing.  Each float is taken exactly (as an mpmath number).
    dps : int, optional
        Decimal digits of the mpmath working precision.

    Returns
    -------
    tuple of two float
        ``(M1, M2)`` (N m), each rounded once to a float.

    Raises
    ------
    KeyError
        If a required value is missing.
    ValueError
        If ``values`` has a name that these equations do not use.
    """
    out = _evaluate_all(eq, values, dps)
    return out[0], out[1]


def evaluate_contributions(
    eq: Equations, values: Mapping[str, float], *, dps: int = 40
) -> dict[str, tuple[float, float]]:
    """Evaluate the platform-frame contributions of :func:`contributions` at high precision.

    Parameters
    ----------
    eq : Equations
        Equations from :func:`derive`.
    values : mapping of str to float
        As for :func:`evaluate`.
    dps : int, optional
        Decimal digits of the mpmath working precision.

    Returns
    -------
    dict of str to tuple of two float
        ``{name: (M1 part, M2 part)}`` (N m) for every name in :data:`CONTRIBUTIONS`.

    Raises
    ------
    KeyError
        If a required value is missing.
    ValueError
        If ``values`` has a name that these equations do not use.
    """
    out = _evaluate_all(eq, values, dps)[2:]
    return {name: (out[2 * k], out[2 * k + 1]) for k, name in enumerate(CONTRIBUTIONS)}


# Display names.  SymPy prints "phidot_1" as a dotted phi with subscript 1, in text and in
# LaTeX; its text printer does not know "varphi", so the two printers get their own tables.
_NAMES: dict[sp.Symbol, str] = {
    phi1: "phi_1",
    phi2: "phi_2",
    dphi1: "phidot_1",
    dphi2: "phidot_2",
    ddphi1: "phiddot_1",
    ddphi2: "phiddot_2",
    W: "Omega",
    dW: "Omegadot",
    mp: "m_p",
    gx: "g_x",
    gy: "g_y",
}
_DISPLAY: dict[str, dict[sp.Symbol, sp.Symbol]] = {
    "text": {s: sp.Symbol(n, **_REAL) for s, n in _NAMES.items()},
    "latex": {s: sp.Symbol(n.replace("phi", "varphi"), **_REAL) for s, n in _NAMES.items()},
}


def _display(eq: Equations, name: str, kind: str) -> sp.Expr:
    """``eq.M1`` or ``eq.M2`` grouped by the accelerations, with display symbols."""
    expr = sp.collect(getattr(eq, name), [ddphi1, ddphi2, dW])
    return expr.xreplace(_DISPLAY[kind])


def pretty(eq: Equations, *, num_columns: int | None = None) -> str:
    """Human-readable (Unicode) text of the motor torques ``M1`` and ``M2``.

    Parameters
    ----------
    eq : Equations
        Equations from :func:`derive`.
    num_columns : int or None, optional
        Line width for wrapping (SymPy's default, 80, when ``None``).

    Returns
    -------
    str
        The two equations, with a heading line.
    """
    lines = [f"RR arm, {eq.platform} platform (angles absolute from the platform x axis)"]
    for name in ("M1", "M2"):
        relation = sp.Eq(
            sp.Symbol(name[0] + "_" + name[1]),
            _display(eq, name, "text"),
            evaluate=False,
        )
        lines.append(sp.pretty(relation, use_unicode=True, num_columns=num_columns))
    return "\n\n".join(lines)


def latex(eq: Equations) -> str:
    """LaTeX source (an ``aligned`` block) of the motor torques ``M1`` and ``M2``.

    Parameters
    ----------
    eq : Equations
        Equations from :func:`derive`.

    Returns
    -------
    str
        The LaTeX source.
    """
    rows = [f"M_{name[1]} &= {sp.latex(_display(eq, name, 'latex'))}" for name in ("M1", "M2")]
    return "\\begin{aligned}\n" + " \\\\\n".join(rows) + "\n\\end{aligned}"
