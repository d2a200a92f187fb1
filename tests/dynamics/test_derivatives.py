"""Exact derivatives of inverse dynamics (``inverse_dynamics(..., wrt=...)``, docs/theory.md
§16) against two independent references:

* SymPy: the partial derivatives of the torques of the symbolic inertial-frame Lagrangian
  (``rrplane.symbolic.derive("general")``, shares no code with the core) with respect to the
  state, the platform's rate and field and the bars' parameters, times the SymPy derivatives of
  the motion law and the platform's rate law with respect to the parameters (the chain rule,
  summed in mpmath at 30 digits). Rule: ``|d_core - d_sympy| <= 1e-11 S`` with S the largest
  ``|d_sympy|`` of that parameter and output over the case's samples (plus 1e-11 of the torque
  scale over the parameter's scale, for derivatives that vanish identically).
* Central differences of the values with one Richardson step, ``(4 D(h/2) - D(h)) / 3`` (error
  O(h^4)), ``h = 1e-3 max(|p|, 1)``: the same rule at 1e-7.

Cases: every parameter name applicable to the case, on every prescribed platform kind (fixed,
rotating, spin-up, station, general), for the cycloidal law and a point-to-point move (3-4-5
polynomial), in both frames. A free platform is refused (tests/fuzz).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import mpmath
import numpy as np
import pytest
import sympy as sp

import rrplane
from oracles.constants import EARTH_RADIUS, MU_EARTH
from oracles.differences import one_sided, richardson
from rrplane import symbolic as S

SYMPY_TOL = 1e-11
FD_TOL = 1e-7
KINDS = ("fixed", "rotating", "spin-up", "station", "general")
LAWS = ("cycloidal", "poly345")
FRAMES = ("inertial", "platform")
ARM_NAMES = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")
PLATFORM_NAMES = ("omega", "omega_dot", "radius", "gravity_x", "gravity_y", "spin_duration",
                  "inertia")

ARM = dict(l1=1.1, l2=0.8, m1=2.0, m2=0.9, c1=0.45, c2=0.35, J1=0.25, J2=0.06, payload=0.3)
PLATFORMS: dict[str, dict[str, float]] = {
    "fixed": {},
    "rotating": dict(omega=0.7),
    "spin-up": dict(omega=1.2, spin_duration=1.1, radius=0.4, gravity_y=-9.81),
    # The station's omega, radius and field are offsets (0) from those of its altitude.
    "station": dict(altitude=400e3),
    "general": dict(omega=0.7, omega_dot=-0.2, radius=1.3, gravity_x=0.4, gravity_y=-9.81),
}
LAW_VALUES = {
    "cycloidal": dict(A1=0.8, A2=-1.4, omega0=2.2, phi10=0.3, phi20=-0.5),
    "poly345": dict(A1=0.8, A2=-1.4, duration=2.5, phi10=0.3, phi20=-0.5),
}


def names_of(kind: str, law: str) -> tuple[str, ...]:
    extra = ("altitude",) if kind == "station" else ()
    return ARM_NAMES + PLATFORM_NAMES + extra + tuple(LAW_VALUES[law])


def values_of(kind: str, law: str) -> dict[str, float]:
    v = {n: 0.0 for n in names_of(kind, law)}
    v.update(ARM)
    v.update(PLATFORMS[kind])
    v.update(LAW_VALUES[law])
    v["inertia"] = 5.0
    return v


def times(law: str, v: dict[str, float]) -> np.ndarray:
    span = 2 * math.pi / v["omega0"] if law == "cycloidal" else v["duration"]
    # Away from the spin-up's end (1.1 s) by more than the differences' steps.
    return np.array([0.05, 0.31, 0.62, 0.97, 1.36, 1.8, 2.21]) * span / 2.5


def build(kind: str, law: str, v: dict[str, float], homogeneous: bool = False
          ) -> tuple[rrplane.Arm, rrplane.Platform, rrplane.Cycloidal | rrplane.PointToPoint]:
    if homogeneous:
        arm = rrplane.Arm(v["l1"], v["l2"], v["m1"], v["m2"], payload=v["payload"])
    else:
        arm = rrplane.Arm(**{k: v[k] for k in ARM_NAMES})
    omega, radius, gx = v["omega"], v["radius"], v["gravity_x"]
    if kind == "station":
        r = EARTH_RADIUS + v["altitude"]
        omega, radius, gx = (math.sqrt(MU_EARTH / r**3) + omega, r + radius,
                             -MU_EARTH / r**2 + gx)
    platform = rrplane.Platform(omega, radius, (gx, v["gravity_y"]), omega_dot=v["omega_dot"],
                                spin_duration=v["spin_duration"], inertia=v["inertia"],
                                kind=kind)
    if law == "cycloidal":
        motion: rrplane.Cycloidal | rrplane.PointToPoint = rrplane.Cycloidal(
            v["A1"], v["A2"], v["omega0"], phi10=v["phi10"], phi20=v["phi20"])
    else:
        motion = rrplane.PointToPoint(v["A1"], v["A2"], v["duration"], profile="poly345",
                                      phi10=v["phi10"], phi20=v["phi20"])
    return arm, platform, motion


# ---- The SymPy reference ----

_T = sp.Symbol("t", real=True)
_P = {n: sp.Symbol(f"p_{n}", real=True) for n in
      ARM_NAMES + PLATFORM_NAMES + ("altitude", "A1", "A2", "omega0", "duration", "phi10",
                                   "phi20")}
#: The symbols the torques of rrplane.symbolic are written in, besides the state.
_INNER = (S.W, S.dW, S.R, S.gx, S.gy, S.l1, S.l2, S.m1, S.m2, S.c1, S.c2, S.J1, S.J2, S.mp)


@functools.cache
def torque_partials() -> tuple[tuple[sp.Symbol, ...], Callable[..., list[object]]]:
    """``dM_o/dy`` for every input y of the general equations, compiled for mpmath."""
    eq = S.derive("general")
    ys = (*S._STATE, *_INNER)
    exprs = [sp.diff(m, y) for m in (eq.M1, eq.M2) for y in ys]
    return ys, sp.lambdify(ys, exprs, modules="mpmath", cse=True)


def inner_expressions(kind: str, law: str, after_spin: bool, homogeneous: bool
                      ) -> dict[sp.Symbol, sp.Expr]:
    """The torques' inputs as expressions of the time and the parameters."""
    p = _P
    t = _T
    two_pi = 2 * sp.pi
    if law == "cycloidal":
        w0 = p["omega0"]
        u, vv, a = t - sp.sin(w0 * t) / w0, 1 - sp.cos(w0 * t), w0 * sp.sin(w0 * t)
        g = [p["A1"] * w0 / two_pi, p["A2"] * w0 / two_pi]
        ang = [p["phi10"] + g[0] * u, p["phi20"] + g[1] * u]
        rates = [g[0] * vv, g[1] * vv]
        acc = [g[0] * a, g[1] * a]
    else:
        d = p["duration"]
        tau = t / d
        s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
        ang = [p["phi10"] + p["A1"] * s, p["phi20"] + p["A2"] * s]
        rates = [sp.diff(x, t) for x in ang]
        acc = [sp.diff(x, t) for x in rates]
    if kind == "spin-up" and not after_spin:
        tau = t / p["spin_duration"]
        s = tau - sp.sin(two_pi * tau) / two_pi
        w = p["omega"] * s + p["omega_dot"] * t
    else:
        w = p["omega"] + p["omega_dot"] * t
    radius, gx = p["radius"], p["gravity_x"]
    if kind == "station":
        r = EARTH_RADIUS + p["altitude"]
        w = sp.sqrt(MU_EARTH / r**3) + p["omega"] + p["omega_dot"] * t
        radius, gx = r + p["radius"], -MU_EARTH / r**2 + p["gravity_x"]
    arm: dict[sp.Symbol, sp.Expr] = {S.l1: p["l1"], S.l2: p["l2"], S.m1: p["m1"],
                                     S.m2: p["m2"], S.mp: p["payload"]}
    if homogeneous:
        arm.update({S.c1: p["l1"] / 2, S.c2: p["l2"] / 2, S.J1: p["m1"] * p["l1"]**2 / 12,
                    S.J2: p["m2"] * p["l2"]**2 / 12})
    else:
        arm.update({S.c1: p["c1"], S.c2: p["c2"], S.J1: p["J1"], S.J2: p["J2"]})
    return {S.phi1: ang[0], S.phi2: ang[1], S.dphi1: rates[0], S.dphi2: rates[1],
            S.ddphi1: acc[0], S.ddphi2: acc[1], S.W: w, S.dW: sp.diff(w, t), S.R: radius,
            S.gx: gx, S.gy: p["gravity_y"], **arm}


@functools.cache
def inner_jacobian(kind: str, law: str, after_spin: bool, homogeneous: bool,
                   names: tuple[str, ...]) -> Callable[..., list[object]]:
    """``(y, dy/dp)`` compiled for mpmath, as a function of ``(t, *p)``."""
    ys, _ = torque_partials()
    inner = inner_expressions(kind, law, after_spin, homogeneous)
    exprs = [inner[y] for y in ys] + [sp.diff(inner[y], _P[n]) for y in ys for n in names]
    return sp.lambdify((_T, *(_P[n] for n in _P)), exprs, modules="mpmath", cse=True)


def sympy_derivatives(kind: str, law: str, v: dict[str, float], t: np.ndarray,
                      homogeneous: bool = False) -> dict[str, np.ndarray]:
    """``d(M1, M2)/dp`` for every name of the case, shape ``(2, len(t))`` each."""
    names = names_of(kind, law)
    ys, partials = torque_partials()
    out = {n: np.zeros((2, t.size)) for n in names}
    with mpmath.workdps(30):
        args = [mpmath.mpf(v.get(n, 0.0)) for n in _P]
        for j, tj in enumerate(t):
            after = kind == "spin-up" and tj >= v["spin_duration"]
            fn = inner_jacobian(kind, law, after, homogeneous, names)
            vals = fn(mpmath.mpf(float(tj)), *args)
            y, dy = vals[: len(ys)], vals[len(ys):]
            dm = partials(*y)
            for k, n in enumerate(names):
                for o in range(2):
                    out[n][o, j] = float(sum(dm[o * len(ys) + i] * dy[i * len(names) + k]
                                             for i in range(len(ys))))
    return out


@functools.cache
def reference(kind: str, law: str) -> dict[str, np.ndarray]:
    """The SymPy derivatives of a case (shared by both frames)."""
    v = values_of(kind, law)
    return sympy_derivatives(kind, law, v, times(law, v))


def check(name: str, got: np.ndarray, want: np.ndarray, scale: float, tol: float) -> float:
    """The normwise error of one derivative series; asserts the rule of the module."""
    bound = np.max(np.abs(want)) + scale
    err = float(np.max(np.abs(got - want)))
    assert err <= tol * bound, f"{name}: {got} vs {want} (error {err:e}, bound {tol * bound:e})"
    return err / bound if bound > 0 else 0.0


def torque_scale(kind: str, law: str, v: dict[str, float], t: np.ndarray, name: str) -> float:
    """The floor of the rule for derivatives that vanish: the torques over the parameter's
    scale (that of its difference step)."""
    arm, platform, motion = build(kind, law, v)
    r = rrplane.inverse_dynamics(arm, platform, motion, t)
    return (float(max(np.max(np.abs(r.M1)), np.max(np.abs(r.M2))))
            / step_scale(kind, v, name))


CASES = [(k, law, f) for k in KINDS for law in LAWS for f in FRAMES]


def solved(kind: str, law: str, frame: str, loads: bool = False
           ) -> tuple[dict[str, float], np.ndarray, tuple[str, ...], rrplane.InverseResult]:
    """A case's values, times and parameter names, and its inverse dynamics with the
    derivatives with respect to those names (and the loads, on request)."""
    v = values_of(kind, law)
    t = times(law, v)
    names = names_of(kind, law)
    res = rrplane.inverse_dynamics(*build(kind, law, v), t, frame=frame, wrt=names, loads=loads)
    return v, t, names, res


@pytest.mark.parametrize(("kind", "law", "frame"), CASES)
def test_derivatives_match_sympy(kind: str, law: str, frame: str) -> None:
    v, t, names, res = solved(kind, law, frame)
    assert res.grad is not None and set(res.grad) == set(names)
    want = reference(kind, law)
    for n in names:
        floor = torque_scale(kind, law, v, t, n)
        check(f"{n} M1", res.grad[n].M1, want[n][0], floor, SYMPY_TOL)
        check(f"{n} M2", res.grad[n].M2, want[n][1], floor, SYMPY_TOL)


def test_homogeneous_defaults_follow_length_and_mass() -> None:
    """With c and J left to their defaults, d/dl1 includes dc1/dl1 = 1/2 and dJ1/dl1 =
    m1 l1/6 (the SymPy side substitutes c = l/2, J = m l^2/12 before differentiating)."""
    kind, law = "general", "cycloidal"
    v = values_of(kind, law)
    t = times(law, v)
    names = ("l1", "l2", "m1", "m2")
    arm, platform, motion = build(kind, law, v, homogeneous=True)
    res = rrplane.inverse_dynamics(arm, platform, motion, t, wrt=names)
    assert res.grad is not None
    want = sympy_derivatives(kind, law, v, t, homogeneous=True)
    for n in names:
        check(n, res.grad[n].M1, want[n][0], 0.0, SYMPY_TOL)
        check(n, res.grad[n].M2, want[n][1], 0.0, SYMPY_TOL)


def step_scale(kind: str, v: dict[str, float], name: str) -> float:
    """The scale of a parameter's difference step: its magnitude (at least 1), or for a
    station's offsets the quantity they offset (a step of 1e-3 m on a 6.8e6 m radius would
    leave only rounding in the difference)."""
    if kind == "station" and name in ("omega", "radius", "gravity_x", "gravity_y"):
        r = EARTH_RADIUS + v["altitude"]
        return {"omega": math.sqrt(MU_EARTH / r**3), "radius": r}.get(name, MU_EARTH / r**2)
    return max(abs(v[name]), 1.0)


@pytest.mark.parametrize(("kind", "law", "frame"), CASES)
def test_derivatives_match_richardson_differences(kind: str, law: str, frame: str) -> None:
    v, t, names, res = solved(kind, law, frame, loads=True)
    assert res.grad is not None
    for n in names:
        def values(x: float, n: str = n) -> np.ndarray:
            w = dict(v, **{n: x})
            r = rrplane.inverse_dynamics(*build(kind, law, w), t, frame=frame, loads=True)
            return np.stack([r.M1, r.M2, r.loads.Fx, r.loads.Fy, r.loads.Mz, r.loads.M0])

        h = 1e-3 * step_scale(kind, v, n)
        edge = v[n] == 0 and (n == "spin_duration" or (n == "radius" and kind != "station"))
        fd = (one_sided if edge else richardson)(values, v[n], h)
        g = res.grad[n]
        assert g.loads is not None
        got = np.stack([g.M1, g.M2, g.loads.Fx, g.loads.Fy, g.loads.Mz, g.loads.M0])
        floor = float(np.max(np.abs(values(v[n])))) / step_scale(kind, v, n)
        for o, out in enumerate(("M1", "M2", "Fx", "Fy", "Mz", "M0")):
            check(f"{n} {out}", got[o], fd[o], floor, FD_TOL)


def test_batched_gradients_have_the_values_shapes_and_match_single_designs() -> None:
    arm = rrplane.Arm(1.0, 0.8, np.array([1.0, 2.0, 3.0])[:, None], 0.5)
    platform = rrplane.Platform(omega=np.array([0.2, -0.4]), radius=0.5, gravity=(0.0, -9.81))
    law = rrplane.Cycloidal(0.8, 1.1, 2.0)
    t = np.linspace(0.0, 3.0, 11)
    res = rrplane.inverse_dynamics(arm, platform, law, t, wrt=("m1", "omega", "A1"))
    assert res.grad is not None
    for g in res.grad.values():
        assert g.M1.shape == g.M2.shape == res.M1.shape == (3, 2, 11)
    one = rrplane.inverse_dynamics(rrplane.Arm(1.0, 0.8, 3.0, 0.5),
                                   rrplane.Platform(omega=-0.4, radius=0.5, gravity=(0.0, -9.81)),
                                   law, t, wrt="omega")
    assert one.grad is not None
    np.testing.assert_array_equal(res.grad["omega"].M1[2, 1], one.grad["omega"].M1)
    # M is linear in m1 (c1 and J1 move with it): the derivative is the value's slope, exactly
    # the difference of designs 2 and 1 (closed form: the m1 terms).
    slope = res.M1[2] - res.M1[1]
    np.testing.assert_allclose(res.grad["m1"].M1[1], slope, rtol=1e-12,
                               atol=1e-12 * np.max(np.abs(slope)))


def test_many_directions_take_several_passes() -> None:
    """More than eight names run in passes of at most eight: each name's derivative is the
    same whatever it is asked with."""
    kind, law = "general", "cycloidal"
    v = values_of(kind, law)
    t = times(law, v)
    names = names_of(kind, law)
    assert len(names) > 8
    arm, platform, motion = build(kind, law, v)
    every = rrplane.inverse_dynamics(arm, platform, motion, t, wrt=names).grad
    assert every is not None
    for n in names[::5]:
        alone = rrplane.inverse_dynamics(arm, platform, motion, t, wrt=(n,)).grad
        assert alone is not None
        np.testing.assert_array_equal(every[n].M1, alone[n].M1)
        np.testing.assert_array_equal(every[n].M2, alone[n].M2)
