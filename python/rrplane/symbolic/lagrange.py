"""Independent SymPy derivation of the RR arm's equations of motion: the Lagrangian and
:func:`derive` (the test oracle).

This module shares no code with the numerical core.  It writes the positions of the bar
centres (and of an optional payload point mass at B) in the *inertial* frame, forms the
Lagrangian ``L = T - V`` there, applies Lagrange's equations to the absolute angles
``phi1``, ``phi2`` (measured from the platform's x axis) and returns the generalized forces
``Q1``, ``Q2`` and the motor torques ``M2 = Q2``, ``M1 = Q1 + Q2`` (virtual work, eq. (5)).

Kinematics (inertial frame, origin on the rotation axis):

* platform angle ``theta(t)`` with ``theta' = W``; platform axes
  ``e1 = (cos theta, sin theta)``, ``e2 = (-sin theta, cos theta)``;
* hinge ``O = R e1``; bar OA at inertial angle ``theta + phi1``, bar AB at ``theta + phi2``;
* centre of OA at ``O + c1 u1``, hinge ``A = O + l1 u1``, centre of AB at ``A + c2 u2``,
  payload ``B = A + l2 u2`` with ``u_i = (cos(theta + phi_i), sin(theta + phi_i))``;
* ``T = sum (m |v_C|^2 + J (theta' + phi_i')^2) / 2 + mp |v_B|^2 / 2``;
* uniform field fixed in the platform frame, ``g = gx e1 + gy e2`` (it rotates with the
  platform), ``V = -sum m g . r_C``.

SymPy is an optional dependency of :mod:`rrplane` (extra ``symbolic``); it is imported here
only.  Numerical evaluation goes through mpmath at high precision (:func:`evaluate`), so the
space station's lever arms (``R`` about 6.8e6 m) cost no digits: no Earth-centred position is
ever formed in floating point.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

try:
    import mpmath  # noqa: F401 (the numbers need it: fail here, with the fix)
    import sympy as sp
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError(
        "rrplane.symbolic needs SymPy and mpmath: pip install 'rrplane[symbolic]'"
    ) from exc


#: Platform kinds accepted by :func:`derive`.
PLATFORMS: tuple[str, ...] = ("fixed", "rotating", "station", "general")

_REAL = {"real": True}

# Bar and payload parameters.
l1, l2, m1, m2, c1, c2, J1, J2, mp = sp.symbols("l1 l2 m1 m2 c1 c2 J1 J2 mp", **_REAL)
# Joint state: absolute angles from the platform x axis and their derivatives.
phi1, phi2, dphi1, dphi2, ddphi1, ddphi2 = sp.symbols(
    "phi1 phi2 dphi1 dphi2 ddphi1 ddphi2", **_REAL
)
# Platform: rate W = theta', its derivative dW = W', hinge distance R, field (gx, gy) or g_h.
W, dW, R, gx, gy, g_h = sp.symbols("W dW R gx gy g_h", **_REAL)
_t = sp.Symbol("t", **_REAL)
_theta = sp.Symbol("theta", **_REAL)

_PARAMETERS: tuple[sp.Symbol, ...] = (l1, l2, m1, m2, c1, c2, J1, J2, mp)
_STATE: tuple[sp.Symbol, ...] = (phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)
# The kinematic quantities in which the equations are polynomials.
_KINEMATIC = (ddphi1, ddphi2, dW, dphi1, dphi2, W, R, gx, gy, g_h)
_PLATFORM_SYMBOLS: dict[str, tuple[sp.Symbol, ...]] = {
    "fixed": (),
    "rotating": (W,),
    "station": (W, R, g_h),
    "general": (W, dW, R, gx, gy),
}


@dataclass(frozen=True)
class Equations:
    """Equations of motion of the RR arm for one kind of platform.

    Parameters
    ----------
    platform : str
        One of :data:`PLATFORMS`.
    Q1 : sympy.Expr
        Generalized force conjugate to ``phi1`` (equals ``M1 - M2``), N m.
    Q2 : sympy.Expr
        Generalized force conjugate to ``phi2`` (equals ``M2``), N m.
    M1 : sympy.Expr
        Motor torque of the platform on OA, at O (N m).
    M2 : sympy.Expr
        Motor torque of OA on AB, at A (N m).
    state : tuple of sympy.Symbol
        ``(phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)``.
    platform_symbols : tuple of sympy.Symbol
        The platform's inputs: ``()`` (fixed), ``(W,)`` (rotating), ``(W, R, g_h)``
        (station), ``(W, dW, R, gx, gy)`` (general).
    parameters : tuple of sympy.Symbol
        ``(l1, l2, m1, m2, c1, c2, J1, J2, mp)``.
    """

    platform: str
    Q1: sp.Expr
    Q2: sp.Expr
    M1: sp.Expr
    M2: sp.Expr
    state: tuple[sp.Symbol, ...]
    platform_symbols: tuple[sp.Symbol, ...]
    parameters: tuple[sp.Symbol, ...]

    @property
    def symbols(self) -> dict[str, sp.Symbol]:
        """All input symbols of these equations, by name (state, platform, parameters)."""
        return {s.name: s for s in (*self.state, *self.platform_symbols, *self.parameters)}


def check_platform(platform: str) -> None:
    """Refuse a platform kind that is not one of :data:`PLATFORMS` (ValueError naming them)."""
    if platform not in PLATFORMS:
        raise ValueError(f"platform must be one of {PLATFORMS}, got {platform!r}")


def _unit(angle: sp.Expr) -> sp.Matrix:
    """Unit vector at ``angle`` from the inertial x axis."""
    return sp.Matrix([sp.cos(angle), sp.sin(angle)])


def _generalized_forces(platform: str) -> tuple[sp.Expr, sp.Expr]:
    """Lagrange's equations ``d/dt dL/dphi_k' - dL/dphi_k`` in the inertial frame.

    Returns the raw (unsimplified) ``Q1``, ``Q2`` with time derivatives replaced by the state
    symbols.  The platform angle ``theta`` may still appear inside the trigonometric
    functions; :func:`_tidy` eliminates it.
    """
    q1 = sp.Function("phi1", **_REAL)(_t)
    q2 = sp.Function("phi2", **_REAL)(_t)
    if platform == "fixed":
        theta: sp.Expr = sp.S.Zero
        radius: sp.Expr = sp.S.Zero
        field: tuple[sp.Expr, sp.Expr] = (sp.S.Zero, sp.S.Zero)
    elif platform == "rotating":
        theta, radius, field = W * _t, sp.S.Zero, (sp.S.Zero, sp.S.Zero)
    elif platform == "station":
        theta, radius, field = W * _t, R, (-g_h, sp.S.Zero)
    elif platform == "general":
        theta, radius, field = sp.Function("theta", **_REAL)(_t), R, (gx, gy)
    else:  # pragma: no cover - guarded by derive()
        raise ValueError(f"platform must be one of {PLATFORMS}, got {platform!r}")

    e1 = _unit(theta)
    e2 = sp.Matrix([-sp.sin(theta), sp.cos(theta)])
    u1 = _unit(theta + q1)
    u2 = _unit(theta + q2)
    r_o = radius * e1
    r_c1 = r_o + c1 * u1
    r_a = r_o + l1 * u1
    r_c2 = r_a + c2 * u2
    r_b = r_a + l2 * u2

    def speed2(r: sp.Matrix) -> sp.Expr:
        v = r.diff(_t)
        return v.dot(v)

    w1 = sp.diff(theta + q1, _t)  # inertial angular velocity of OA
    w2 = sp.diff(theta + q2, _t)  # inertial angular velocity of AB
    kinetic = (
        m1 * speed2(r_c1) + J1 * w1**2 + m2 * speed2(r_c2) + J2 * w2**2 + mp * speed2(r_b)
    ) / 2
    g_inertial = field[0] * e1 + field[1] * e2
    potential = -(m1 * g_inertial.dot(r_c1) + m2 * g_inertial.dot(r_c2) + mp * g_inertial.dot(r_b))
    lagrangian = kinetic - potential

    forces = [
        sp.diff(sp.diff(lagrangian, q.diff(_t)), _t) - sp.diff(lagrangian, q) for q in (q1, q2)
    ]
    # Replace derivatives, highest order first, then the functions themselves.
    second = {q1.diff(_t, 2): ddphi1, q2.diff(_t, 2): ddphi2}
    first = {q1.diff(_t): dphi1, q2.diff(_t): dphi2}
    zeroth: dict[sp.Expr, sp.Expr] = {q1: phi1, q2: phi2}
    if platform == "general":
        second[theta.diff(_t, 2)] = dW
        first[theta.diff(_t)] = W
        zeroth[theta] = _theta
    out = []
    for f in forces:
        f = f.subs(second).subs(first).subs(zeroth)
        if platform in ("rotating", "station"):
            f = f.subs(W * _t, _theta)
        out.append(f)
    return out[0], out[1]


_ANGLES = (_theta, phi1, phi2)
_Z = sp.symbols("z_theta z_1 z_2")  # z = exp(i angle), for the exact elimination of theta


def _harmonics(coefficient: sp.Expr) -> sp.Expr:
    """Rewrite a trigonometric polynomial in ``theta``, ``phi1``, ``phi2`` exactly.

    Every sine and cosine is written with ``z = exp(i angle)``; the expansion is then a
    Laurent polynomial in the three ``z``, in which the platform angle must cancel exactly
    (rotational invariance: checked, not assumed).  Each remaining pair of harmonics
    ``exp(+-i psi)`` with ``psi = a phi1 + b phi2`` is turned back into ``cos psi``,
    ``sin psi``.  This is polynomial arithmetic only, so it is fast and needs no heuristic
    trigonometric simplification.
    """
    to_z: dict[sp.Expr, sp.Expr] = {}
    for angle, z in zip(_ANGLES, _Z):
        to_z[sp.cos(angle)] = (z + 1 / z) / 2
        to_z[sp.sin(angle)] = (z - 1 / z) / (2 * sp.I)
    laurent = sp.expand(sp.expand_trig(coefficient).xreplace(to_z))
    by_power: dict[tuple[int, int, int], sp.Expr] = {}
    for term in sp.Add.make_args(laurent):
        powers = term.as_powers_dict()
        k0, k1, k2 = (int(powers.pop(z, 0)) for z in _Z)
        key = (k0, k1, k2)
        rest = sp.Mul(*(b**e for b, e in powers.items()))
        by_power[key] = by_power.get(key, sp.S.Zero) + rest
    if any(key[0] != 0 for key in by_power):
        raise RuntimeError("the platform angle did not cancel from the equations")
    result = by_power.pop((0, 0, 0), sp.S.Zero)
    while by_power:
        key, plus = by_power.popitem()
        minus = by_power.pop((0, -key[1], -key[2]), sp.S.Zero)
        # plus exp(i psi) + minus exp(-i psi) = (plus + minus) cos psi + i (plus - minus) sin psi
        psi = key[1] * phi1 + key[2] * phi2
        result += (plus + minus) * sp.cos(psi) + sp.I * (plus - minus) * sp.sin(psi)
    result = sp.expand(result)
    if result.has(sp.I):
        raise RuntimeError("equations are not real after the harmonic rewrite")
    return result


def _tidy(expr: sp.Expr) -> sp.Expr:
    """Simplify ``expr`` as a polynomial in the kinematic quantities.

    The expression is expanded into monomials of the state and platform quantities; each
    coefficient (a trigonometric polynomial in ``theta``, ``phi1``, ``phi2``) is rewritten by
    :func:`_harmonics` and factored on its own.
    """
    gens = _KINEMATIC
    poly = sp.Poly(sp.expand(expr), *gens)
    terms = []
    for monomial, coefficient in poly.terms():
        simple = sp.collect(
            _harmonics(coefficient),
            [sp.sin(phi1), sp.cos(phi1), sp.sin(phi2), sp.cos(phi2)],
            func=sp.factor,
        )
        terms.append(simple * sp.Mul(*(g**k for g, k in zip(gens, monomial))))
    result = sp.Add(*terms)
    leftover = result.free_symbols & {_theta, _t, *_Z}
    if leftover:
        raise RuntimeError(f"platform angle did not cancel from the equations: {leftover}")
    return result


@functools.cache
def derive(platform: str = "general") -> Equations:
    """Derive the motor torques of the RR arm from the inertial-frame Lagrangian.

    Parameters
    ----------
    platform : {"fixed", "rotating", "station", "general"}, optional
        ``"fixed"`` (``W = 0``, ``R = 0``, no field), ``"rotating"`` (constant ``W``,
        ``R = 0``, no field), ``"station"`` (constant ``W``, hinge at distance ``R``, uniform
        field ``g = (-g_h, 0)`` toward the Earth, gradient neglected; ``g_h = W**2 R`` gives
        weightlessness) or ``"general"`` (``W(t)`` with ``W' = dW``, ``R``, field
        ``(gx, gy)`` fixed in the platform frame).

    Returns
    -------
    Equations
        The equations (cached: a second call costs nothing).

    Raises
    ------
    ValueError
        For an unknown ``platform``.
    """
    check_platform(platform)
    raw1, raw2 = _generalized_forces(platform)
    q1, q2 = _tidy(raw1), _tidy(raw2)
    return Equations(
        platform=platform,
        Q1=q1,
        Q2=q2,
        M1=_tidy(q1 + q2),
        M2=q2,
        state=_STATE,
        platform_symbols=_PLATFORM_SYMBOLS[platform],
        parameters=_PARAMETERS,
    )


#: Names of the platform-frame contributions, in the order of :func:`contributions`.
CONTRIBUTIONS: tuple[str, ...] = (
    "relative",
    "transport",
    "coriolis",
    "euler",
    "origin",
    "gravity",
)


def _kind(monomial: dict[sp.Symbol, int]) -> str:
    """Which platform-frame contribution a monomial of the kinematic quantities belongs to."""
    if monomial.get(gx) or monomial.get(gy) or monomial.get(g_h):
        return "gravity"
    if monomial.get(R):
        return "origin"  # -m a_O: W^2 R and W' R
    if monomial.get(dW):
        return "euler"
    w = monomial.get(W, 0)
    rates = monomial.get(dphi1, 0) + monomial.get(dphi2, 0)
    if w == 1 and rates == 1:
        return "coriolis"
    if w == 2 and rates == 0:
        return "transport"
    if w == 0:
        return "relative"
    raise RuntimeError(f"unexpected term in the equations: {monomial}")


def contributions(eq: Equations) -> dict[str, tuple[sp.Expr, sp.Expr]]:
    """Split ``(M1, M2)`` into the platform-frame contributions, by their monomials.

    The inertial-frame result is a polynomial in the kinematic quantities; sorting its
    monomials gives the terms of the relative (non-inertial) formulation as contributions to
    the motor torques: ``relative`` (no platform quantity), ``transport`` (``W**2``),
    ``coriolis`` (``W phi_k'``), ``euler`` (``W'``), ``origin`` (``R``: the acceleration of O)
    and ``gravity`` (the field).  The six contributions sum to ``(M1, M2)``.

    Parameters
    ----------
    eq : Equations
        Equations from :func:`derive`.

    Returns
    -------
    dict of str to tuple of two sympy.Expr
        ``{name: (M1 part, M2 part)}`` for every name in :data:`CONTRIBUTIONS` (zero where a
        platform lacks the quantity).
    """
    parts = {name: [sp.S.Zero, sp.S.Zero] for name in CONTRIBUTIONS}
    for index, expr in enumerate((eq.M1, eq.M2)):
        poly = sp.Poly(sp.expand(expr), *_KINEMATIC)
        for powers, coefficient in poly.terms():
            monomial = dict(zip(_KINEMATIC, powers))
            term = coefficient * sp.Mul(*(g**k for g, k in monomial.items()))
            parts[_kind(monomial)][index] += term
    return {name: (p[0], p[1]) for name, p in parts.items()}
