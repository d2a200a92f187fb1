"""The derivation extended: the free platform's equations (its angle a coordinate) and the drive
trains' terms (rotor inertia, friction, efficiency)."""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import cast

import sympy as sp

from .lagrange import (
    _PARAMETERS,
    _REAL,
    J1,
    J2,
    R,
    W,
    _t,
    _unit,
    c1,
    c2,
    check_platform,
    ddphi1,
    ddphi2,
    dphi1,
    dphi2,
    dW,
    l1,
    l2,
    m1,
    m2,
    mp,
    phi1,
    phi2,
)

# ---- A free platform (docs/theory.md §13): the platform angle is a coordinate ----

Ip, gx0, gy0 = sp.symbols("Ip gx0 gy0", **_REAL)
#: The free platform's coordinates, rates and accelerations (theta, phi1, phi2).
FREE_STATE: tuple[sp.Symbol, ...] = sp.symbols(
    "theta phi1 phi2 W dphi1 dphi2 dW ddphi1 ddphi2", **_REAL)


@functools.cache
def derive_free() -> tuple[sp.Matrix, sp.Matrix]:
    """Lagrange's equations of the arm on a free platform, in the coordinates (theta, phi1, phi2).

    Derived from scratch in the inertial frame: the platform's kinetic energy
    ``Ip theta'^2 / 2`` plus the arm's, and a uniform field ``(gx0, gy0)`` fixed in inertial
    space (the platform's axes at ``theta = 0``).

    Returns
    -------
    M : sympy.Matrix
        The 3x3 mass matrix.
    b : sympy.Matrix
        The remaining terms (velocity and field), so that ``M q'' + b = (tau, M1 - M2, M2)``
        with ``tau`` the platform's drive. Both are expressions in :data:`FREE_STATE`
        (without the accelerations), ``R`` and the bar parameters.
    """
    th, q1, q2 = (sp.Function(n, **_REAL)(_t) for n in ("theta", "phi1", "phi2"))
    u1, u2 = _unit(th + q1), _unit(th + q2)
    r_o = R * _unit(th)
    r_c1, r_a = r_o + c1 * u1, r_o + l1 * u1
    r_c2, r_b = r_a + c2 * u2, r_a + l2 * u2

    def speed2(r: sp.Matrix) -> sp.Expr:
        v = r.diff(_t)
        return v.dot(v)

    kinetic = (Ip * th.diff(_t) ** 2 + m1 * speed2(r_c1) + J1 * (th + q1).diff(_t) ** 2
               + m2 * speed2(r_c2) + J2 * (th + q2).diff(_t) ** 2 + mp * speed2(r_b)) / 2
    g = sp.Matrix([gx0, gy0])
    lagrangian = kinetic + g.dot(m1 * r_c1 + m2 * r_c2 + mp * r_b)
    coords = (th, q1, q2)
    thetas, p1, p2, w, d1, d2, dw, dd1, dd2 = FREE_STATE
    subs2 = dict(zip((q.diff(_t, 2) for q in coords), (dw, dd1, dd2)))
    subs1 = dict(zip((q.diff(_t) for q in coords), (w, d1, d2)))
    subs0 = dict(zip(coords, (thetas, p1, p2)))
    rows = [(sp.diff(sp.diff(lagrangian, q.diff(_t)), _t) - sp.diff(lagrangian, q))
            .subs(subs2).subs(subs1).subs(subs0) for q in coords]
    acc = (dw, dd1, dd2)  # the rows are linear in the accelerations
    mass = sp.Matrix([[sp.diff(r, a) for a in acc] for r in rows])
    rest = sp.Matrix([r.subs({a: 0 for a in acc}) for r in rows])
    return mass, rest


@functools.cache
def free_equations() -> Callable[..., tuple[object, object]]:
    """The free platform's equations as a numerical function (see :func:`derive_free`).

    Returns
    -------
    callable
        ``f(theta, phi1, phi2, W, dphi1, dphi2, R, gx0, gy0, Ip, l1, l2, m1, m2, c1, c2, J1,
        J2, mp) -> (M, b)`` with numpy arrays.
    """
    mass, rest = derive_free()
    args = (*FREE_STATE[:6], R, gx0, gy0, Ip, *_PARAMETERS)
    return cast(Callable[..., tuple[object, object]],
                sp.lambdify(args, (mass, rest), modules="numpy"))


# Drive trains (docs/theory.md §15): gear ratios and rotor spin inertias.
n1, n2, Jr1, Jr2 = sp.symbols("n1 n2 Jr1 Jr2", **_REAL)


@functools.cache
def derive_drives(platform: str = "general") -> tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]:
    """The drive trains' rotors' share of the equations, from their own Lagrangian.

    Rotor 1 turns on the platform at ``n1 phi1'`` relative to its stator, rotor 2 on OA at
    ``n2 (phi2' - phi1')``; their kinetic energy is taken with their *absolute* rates,
    ``T = Jr1 (theta' + n1 phi1')^2 / 2 + Jr2 (theta' + phi1' + n2 (phi2' - phi1'))^2 / 2``
    (their masses belong to the bars). Lagrange's equations of ``T`` alone give the rotors'
    generalized forces, which add to the arm's (:func:`derive`).

    Parameters
    ----------
    platform : str
        One of :data:`PLATFORMS` (as :func:`derive`; only the platform's rate matters).

    Returns
    -------
    tuple
        ``(Q1, Q2, M1, M2)`` of the rotors, in ``ddphi1, ddphi2, dW`` and ``n1, n2, Jr1, Jr2``.

    Raises
    ------
    ValueError
        For an unknown ``platform``.
    """
    check_platform(platform)
    q1 = sp.Function("phi1", **_REAL)(_t)
    q2 = sp.Function("phi2", **_REAL)(_t)
    theta: sp.Expr
    if platform == "fixed":
        theta = sp.S.Zero
    elif platform in ("rotating", "station"):
        theta = W * _t
    else:
        theta = sp.Function("theta", **_REAL)(_t)
    rate = theta.diff(_t)
    r1 = rate + n1 * q1.diff(_t)
    r2 = rate + q1.diff(_t) + n2 * (q2.diff(_t) - q1.diff(_t))
    kinetic = (Jr1 * r1**2 + Jr2 * r2**2) / 2
    forces = [sp.diff(sp.diff(kinetic, q.diff(_t)), _t) - sp.diff(kinetic, q) for q in (q1, q2)]
    second: dict[sp.Expr, sp.Expr] = {q1.diff(_t, 2): ddphi1, q2.diff(_t, 2): ddphi2}
    first: dict[sp.Expr, sp.Expr] = {q1.diff(_t): dphi1, q2.diff(_t): dphi2}
    if platform == "general":
        second[theta.diff(_t, 2)] = dW
        first[theta.diff(_t)] = W
    out = [sp.expand(f.subs(second).subs(first).subs({q1: phi1, q2: phi2})) for f in forces]
    return out[0], out[1], sp.expand(out[0] + out[1]), out[1]


def rotor_energy() -> sp.Expr:
    """The rotors' kinetic energy with their absolute rates, in ``W``, ``dphi1``, ``dphi2``.

    Returns
    -------
    sympy.Expr
        ``Jr1 (W + n1 dphi1)^2 / 2 + Jr2 (W + dphi1 + n2 (dphi2 - dphi1))^2 / 2``.
    """
    return (Jr1 * (W + n1 * dphi1) ** 2 + Jr2 * (W + dphi1 + n2 * (dphi2 - dphi1)) ** 2) / 2
