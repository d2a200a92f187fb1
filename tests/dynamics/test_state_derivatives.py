"""Derivatives of inverse dynamics with respect to explicit joint states
(``inverse_dynamics(arm, platform, JointStates(...), t, wrt=("phi1", ...))``,
docs/theory.md §18), against independent references:

* SymPy: the partial derivatives of the torques of the symbolic inertial-frame Lagrangian
  (``rrplane.symbolic.derive("general")``, no code shared with the core) with respect to the
  state symbols, evaluated in mpmath at 30 digits. Rule: ``|d_core - d_sympy| <= 1e-11 S``,
  S the largest ``|d_sympy|`` of that name and output over the samples plus 1e-11 of the
  torque scale over the state's scale (for derivatives that vanish identically).
* Central differences of the values with one Richardson step, ``(4 D(h/2) - D(h)) / 3``,
  ``h = 1e-3 max(max |x|, 1)``, the whole JointStates array of the name perturbed at once (a
  sample's torques depend on that sample's state only, so this is the Jacobian's diagonal):
  the same rule at 1e-7, for the torques and the loads.
* The mass matrix (``rrplane.mass_matrix``): the generalized forces ``Q1 = M1 - M2``,
  ``Q2 = M2`` are ``M(phi) phi'' + h(phi, phi', t)``, so ``dQ_i/dddphi_j = M_ij`` exactly,
  the cross terms included (``grad["ddphi2"].M1`` is ``dM1/dddphi2``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import rrplane
from oracles.differences import richardson
from rrplane import symbolic as S
from rrplane.model.spline import free_count, rest_to_rest

SYMPY_TOL = 1e-11
FD_TOL = 1e-7
FRAMES = ("inertial", "platform")
NAMES = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")
OUTPUTS = ("M1", "M2", "Fx", "Fy", "Mz", "M0")

ARM = rrplane.Arm(1.1, 0.8, 2.0, 0.9, c1=0.45, c2=0.35, J1=0.25, J2=0.06, payload=0.3)
T = np.array([0.05, 0.31, 0.62, 0.97, 1.36, 1.8, 2.21])
PLATFORMS: dict[str, rrplane.Platform] = {
    "fixed": rrplane.Platform.fixed(),
    "rotating": rrplane.Platform(0.7, omega_dot=-0.2, inertia=5.0, kind="rotating"),
    "station": rrplane.Platform.station(400e3),
    "general": rrplane.Platform(0.7, 1.3, (0.4, -9.81), omega_dot=-0.2, inertia=5.0),
    "spin-up": rrplane.Platform.spin_up(1.2, 1.1, radius=0.4, gravity=(0.0, -9.81)),
}


def states_at(t: np.ndarray, shift: float = 0.0) -> rrplane.JointStates:
    """Joint states that are no law's (each entry its own function of time)."""
    return rrplane.JointStates(0.3 + shift + 0.8 * np.sin(1.3 * t), -0.5 + 1.1 * np.cos(0.7 * t),
                               1.04 * np.cos(1.3 * t) - 0.2, -0.77 * np.sin(0.7 * t) + 0.4,
                               -1.352 * np.sin(1.3 * t) + 0.9, -0.539 * np.cos(0.7 * t) - 1.3)


def with_entry(x: rrplane.JointStates, name: str, value: np.ndarray) -> rrplane.JointStates:
    arrays = {n: getattr(x, n) for n in NAMES}
    arrays[name] = value
    return rrplane.JointStates(**arrays)


def check(label: str, got: np.ndarray, want: np.ndarray, floor: float, tol: float) -> float:
    """The normwise error of one derivative series over its bound; asserts the rule."""
    bound = float(np.max(np.abs(want))) + floor
    err = float(np.max(np.abs(got - want)))
    assert err <= tol * bound, f"{label}: {got} vs {want} (error {err:e}, bound {tol * bound:e})"
    return err / bound if bound > 0 else 0.0


def values(platform: rrplane.Platform, x: rrplane.JointStates, frame: str,
           arm: rrplane.Arm = ARM) -> np.ndarray:
    r = rrplane.inverse_dynamics(arm, platform, x, T, frame=frame, loads=True)
    assert r.loads is not None
    return np.stack([r.M1, r.M2, r.loads.Fx, r.loads.Fy, r.loads.Mz, r.loads.M0])


# ---- Central differences (Richardson) ----

@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("kind", list(PLATFORMS))
def test_state_derivatives_match_richardson_differences(kind: str, frame: str) -> None:
    platform, x = PLATFORMS[kind], states_at(T)
    res = rrplane.inverse_dynamics(ARM, platform, x, T, frame=frame, wrt=NAMES, loads=True)
    assert res.grad is not None and tuple(res.grad) == NAMES
    scale = float(np.max(np.abs(values(platform, x, frame))))
    for n in NAMES:
        base = getattr(x, n)
        step = max(float(np.max(np.abs(base))), 1.0)
        fd = richardson(lambda v, n=n: values(platform, with_entry(x, n, v), frame), base,
                        1e-3 * step)
        g = res.grad[n]
        assert g.loads is not None
        got = np.stack([g.M1, g.M2, g.loads.Fx, g.loads.Fy, g.loads.Mz, g.loads.M0])
        assert got.shape == (6, T.size)
        for o, out in enumerate(OUTPUTS):
            check(f"{kind} {frame} d{out}/d{n}", got[o], fd[o], scale / step, FD_TOL)


def test_the_frames_agree() -> None:
    x = states_at(T)
    for kind, platform in PLATFORMS.items():
        a, b = (rrplane.inverse_dynamics(ARM, platform, x, T, frame=f, wrt=NAMES, loads=True)
                for f in FRAMES)
        assert a.grad is not None and b.grad is not None
        for n in NAMES:
            ga, gb = a.grad[n], b.grad[n]
            assert ga.loads is not None and gb.loads is not None
            for out in OUTPUTS[:2]:
                u, v = getattr(ga, out), getattr(gb, out)
                np.testing.assert_allclose(u, v, rtol=0, atol=1e-10 * (np.max(np.abs(u)) + 1),
                                           err_msg=f"{kind} {n} {out}")
            for out in OUTPUTS[2:]:
                u, v = getattr(ga.loads, out), getattr(gb.loads, out)
                np.testing.assert_allclose(u, v, rtol=0, atol=1e-10 * (np.max(np.abs(u)) + 1),
                                           err_msg=f"{kind} {n} {out}")


# ---- SymPy ----

@functools.cache
def state_partials() -> Callable[..., list[object]]:
    """``dM_o/dx`` for the six state symbols x of the general equations, compiled for
    mpmath as a function of the state, the platform's ``W dW R gx gy`` and the arm."""
    eq = S.derive("general")
    exprs = [sp.diff(m, y) for m in (eq.M1, eq.M2) for y in S._STATE]
    args = (*S._STATE, S.W, S.dW, S.R, S.gx, S.gy, *S._PARAMETERS)
    return sp.lambdify(args, exprs, modules="mpmath", cse=True)


def sympy_state_derivatives(arm: dict[str, float], platform: dict[str, float],
                            x: rrplane.JointStates, t: np.ndarray) -> dict[str, np.ndarray]:
    """``d(M1, M2)/dx`` for the six names, shape ``(2, len(t))`` each. ``platform``: omega,
    omega_dot, radius, gx, gy of a platform whose rate is ``omega + omega_dot t``."""
    fn = state_partials()
    out = {n: np.zeros((2, t.size)) for n in NAMES}
    with mpmath.workdps(30):
        f = mpmath.mpf
        for j, tj in enumerate(t):
            w = f(platform["omega"]) + f(platform["omega_dot"]) * f(float(tj))
            state = [f(float(getattr(x, n)[..., j])) for n in NAMES]
            pl = [w, f(platform["omega_dot"]), f(platform["radius"]), f(platform["gx"]),
                  f(platform["gy"])]
            bars = [f(arm[k]) for k in ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "mp")]
            d = fn(*state, *pl, *bars)
            for k, n in enumerate(NAMES):
                for o in range(2):
                    out[n][o, j] = float(d[o * 6 + k])
    return out


def platform_values(p: rrplane.Platform) -> dict[str, float]:
    return dict(omega=float(p.omega), omega_dot=float(p.omega_dot), radius=float(p.radius),
                gx=float(p.gravity[0]), gy=float(p.gravity[1]))


ARM_VALUES = dict(l1=1.1, l2=0.8, m1=2.0, m2=0.9, c1=0.45, c2=0.35, J1=0.25, J2=0.06, mp=0.3)
SYMPY_KINDS = ("fixed", "rotating", "station", "general")


def sympy_check(arm: rrplane.Arm, arm_v: dict[str, float], platform: rrplane.Platform,
                x: rrplane.JointStates, t: np.ndarray, frame: str) -> float:
    """Asserts the SymPy rule for every name and torque; returns the largest relative error."""
    res = rrplane.inverse_dynamics(arm, platform, x, t, frame=frame, wrt=NAMES)
    assert res.grad is not None
    want = sympy_state_derivatives(arm_v, platform_values(platform), x, t)
    r = rrplane.inverse_dynamics(arm, platform, x, t)
    worst = 0.0
    for n in NAMES:
        step = max(float(np.max(np.abs(getattr(x, n)))), 1.0)
        floor = float(max(np.max(np.abs(r.M1)), np.max(np.abs(r.M2)))) / step
        for o, out in enumerate(("M1", "M2")):
            worst = max(worst, check(f"{frame} d{out}/d{n}", getattr(res.grad[n], out),
                                     want[n][o], floor, SYMPY_TOL))
    return worst


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("kind", SYMPY_KINDS)
def test_state_derivatives_match_sympy(kind: str, frame: str) -> None:
    sympy_check(ARM, ARM_VALUES, PLATFORMS[kind], states_at(T), T, frame)


@settings(max_examples=12, deadline=None)
@given(st.lists(st.floats(0.2, 2.0), min_size=4, max_size=4),
       st.lists(st.floats(0.05, 0.95), min_size=2, max_size=2),
       st.floats(0.0, 0.5),
       st.lists(st.floats(-2.0, 2.0), min_size=5, max_size=5),
       st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6),
       st.sampled_from(FRAMES))
def test_random_arms_platforms_and_states_match_sympy(
        bars: list[float], centres: list[float], payload: float, plat: list[float],
        state: list[float], frame: str) -> None:
    l1, l2, m1, m2 = bars
    c1, c2 = centres[0] * l1, centres[1] * l2
    j1, j2 = m1 * l1**2 / 10, m2 * l2**2 / 14
    arm = rrplane.Arm(l1, l2, m1, m2, c1=c1, c2=c2, J1=j1, J2=j2, payload=payload)
    arm_v = dict(l1=l1, l2=l2, m1=m1, m2=m2, c1=c1, c2=c2, J1=j1, J2=j2, mp=payload)
    omega, omega_dot, radius, gx, gy = plat
    platform = rrplane.Platform(omega, abs(radius), (4 * gx, 4 * gy), omega_dot=omega_dot)
    t = np.array([0.0, 0.4, 1.1])
    x = rrplane.JointStates(*(s + 0.3 * k * t for k, s in enumerate(state)))
    sympy_check(arm, arm_v, platform, x, t, frame)


# ---- The mass matrix ----

@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("kind", list(PLATFORMS))
def test_acceleration_derivatives_are_the_mass_matrix(kind: str, frame: str) -> None:
    platform, x = PLATFORMS[kind], states_at(T)
    res = rrplane.inverse_dynamics(ARM, platform, x, T, frame=frame, wrt=("ddphi1", "ddphi2"))
    assert res.grad is not None
    mm = rrplane.mass_matrix(ARM, platform, x.phi1, x.phi2)
    assert mm.shape == T.shape + (2, 2)
    for j, n in enumerate(("ddphi1", "ddphi2")):
        g = res.grad[n]
        q = (g.M1 - g.M2, g.M2)  # Q1 = M1 - M2, Q2 = M2
        for i in range(2):
            np.testing.assert_allclose(q[i], mm[:, i, j], rtol=1e-13, atol=1e-15,
                                       err_msg=f"{kind} {frame} dQ{i + 1}/d{n}")
    # The cross term's closed form: dQ1/dddphi2 = A12 cos(phi2 - phi1), A12 = m2 c2 l1 +
    # mp l1 l2 (docs/theory.md §3.1).
    a12 = 0.9 * 0.35 * 1.1 + 0.3 * 1.1 * 0.8
    g2 = res.grad["ddphi2"]
    np.testing.assert_allclose(g2.M1 - g2.M2, a12 * np.cos(x.phi2 - x.phi1), rtol=1e-13)


# ---- The interface ----

def test_mixed_with_parameters_and_batched() -> None:
    """State names mix with parameter names; a batch of designs over one states array gives
    each design its own derivatives; a parameter's derivative is the same asked alone."""
    arm = rrplane.Arm(1.0, 0.8, 2.0, np.array([0.5, 0.9, 1.4]))
    platform = rrplane.Platform(0.6, 0.5, (0.0, -9.81), omega_dot=0.1)
    x = states_at(T)
    res = rrplane.inverse_dynamics(arm, platform, x, T, wrt=("m2", "phi1", "ddphi2"),
                                   loads=True)
    assert res.grad is not None and tuple(res.grad) == ("m2", "phi1", "ddphi2")
    for g in res.grad.values():
        assert g.M1.shape == g.M2.shape == res.M1.shape == (3, T.size)
        assert g.loads is not None and g.loads.M0.shape == (3, T.size)
    alone = rrplane.inverse_dynamics(arm, platform, x, T, wrt="m2").grad
    assert alone is not None
    np.testing.assert_array_equal(res.grad["m2"].M1, alone["m2"].M1)
    # The torques are linear in m2 (the default c2, J2 follow it linearly).
    slope = (res.M1[2] - res.M1[1]) / 0.5
    np.testing.assert_allclose(res.grad["m2"].M1[1], slope, rtol=1e-11,
                               atol=1e-12 * np.max(np.abs(slope)))
    for b, m2 in enumerate((0.5, 0.9, 1.4)):
        one = rrplane.inverse_dynamics(rrplane.Arm(1.0, 0.8, 2.0, m2), platform, x, T,
                                       wrt=("phi1",)).grad
        assert one is not None
        np.testing.assert_allclose(res.grad["phi1"].M1[b], one["phi1"].M1, rtol=1e-15,
                                   atol=1e-15)
    # Per-design states (shape S + t.shape): each design's derivative is that of its states.
    xs = rrplane.JointStates(*(np.stack([getattr(states_at(T, s), n) for s in (0.0, 0.4, -0.7)])
                               for n in NAMES))
    many = rrplane.inverse_dynamics(arm, platform, xs, T, wrt="phi1").grad
    assert many is not None
    for b, s in enumerate((0.0, 0.4, -0.7)):
        one = rrplane.inverse_dynamics(rrplane.Arm(1.0, 0.8, 2.0, (0.5, 0.9, 1.4)[b]), platform,
                                       states_at(T, s), T, wrt="phi1").grad
        assert one is not None
        np.testing.assert_allclose(many["phi1"].M2[b], one["phi1"].M2, rtol=1e-15, atol=1e-15)


_SPLINE_C = rest_to_rest(np.linspace(0.1, 0.9, free_count(6)), 6)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("law", [rrplane.Cycloidal(0.8, 1.2, 2.0),
                                 rrplane.PointToPoint(0.8, 1.2, 2.0, profile="poly345"),
                                 rrplane.SplineLaw(0.8, 1.2, 2.0, _SPLINE_C, _SPLINE_C)])
def test_state_names_are_refused_on_a_law(law: object, name: str) -> None:
    with pytest.raises(rrplane.ParameterError, match=f"'{name}'.*explicit joint state") as e:
        rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(), law, T, wrt=("m2", name))
    assert e.value.name == "wrt" and e.value.value == name


def test_state_names_are_known_and_listed() -> None:
    assert set(NAMES) <= set(rrplane.DERIVATIVE_PARAMS)
    with pytest.raises(rrplane.ParameterError, match="ddphi2"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(), states_at(T), T, wrt="dddphi")
    with pytest.raises(rrplane.ParameterError, match="free platform"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.free(2.0), states_at(T), T, wrt="phi1")


def test_a_sample_depends_on_its_own_state_only() -> None:
    """The diagonal is the whole Jacobian: moving one sample's entry moves only that
    sample's torques (so the lead's chain rule over spline bases is complete)."""
    x = states_at(T)
    base = values(PLATFORMS["general"], x, "inertial")
    moved = x.phi2.copy()
    moved[3] += 1e-3
    diff = values(PLATFORMS["general"], with_entry(x, "phi2", moved), "inertial") - base
    assert np.all(diff[:, [0, 1, 2, 4, 5, 6]] == 0.0)
    assert np.all(np.abs(diff[:2, 3]) > 0)
