"""The computed-torque law of ``rrplane.Tracking``, against closed forms and an independent SciPy
simulation of the closed loop.

The law: ``M = Mhat(phi) a + hhat(phi, phi', t)``, ``a = phi_ref'' + kd e' + kp e``,
``e = phi_ref - phi``, with the mass matrix ``Mhat`` and the bias ``hhat`` of the controller's own
model (its ``arm`` and ``platform``) at the actual state. With an exact model the arm's
``M(phi) phi'' + h = Mhat a + hhat`` gives ``phi'' = a``, so the error obeys the linear
``e'' + kd e' + kp e = 0`` whatever the platform and the initial error (``feedforward=False``
drops ``phi_ref''`` from ``a``: then ``e'' + kd e' + kp e = phi_ref''``). With a mismatched model
nothing cancels, and the closed loop is integrated here from scratch with SciPy: the arm's
Lagrange equations are those of tests/oracles/closed_form.py (``lagrange``), independent of the
core. The law and the rate law are tests/oracles' too.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from oracles.bars import Bars
from oracles.closed_form import Plat, lagrange
from oracles.constants import LAW
from oracles.motion import law_states
from rrplane import Cycloidal, Platform, Tracking, simulate

Array = NDArray[np.float64]

T = np.linspace(0.0, 1.0, 101)
#: A general arm: off-centre masses, own inertias and a payload (every coefficient exercised).
ARM = Bars(1.0, 0.8, 2.0, 1.0, c1=0.4, c2=0.5, j1=0.1, j2=0.03, payload=0.2)
#: A small central body (mu in m^3/s^2) at 3 m from O: its gravity gradient is of order one.
MU, R_CENTRAL = 50.0, 3.0
PLATFORMS = {
    "fixed": Platform.fixed(),
    "rotating": Platform.rotating(1.5),
    "station": Platform.station(400e3),
    "general": Platform(1.3, 2.0, (0.7, -9.81), omega_dot=0.4),
    "spin-up": Platform.spin_up(2.0, 0.6, radius=1.0, gravity=(0.3, -2.0)),
    "central": Platform(math.sqrt(MU / R_CENTRAL**3), R_CENTRAL, (-MU / R_CENTRAL**2, 0.0),
                        central_mu=MU),
}
#: (kp, kd): underdamped (zeta = 0.2), critically damped (kd^2 = 4 kp exactly), overdamped.
GAINS = np.array([[100.0, 4.0], [400.0, 40.0], [100.0, 50.0]])
#: Initial errors (e1, e2, e1', e2') about the reference, which starts at rest at phi = 0.
ERRORS = np.array([[0.3, -0.2, 1.0, -2.0], [-0.5, 0.4, 0.0, 3.0]])
#: dopri5 settings of the comparisons (the integrator's own error stays well below 1e-8).
TIGHT = dict(rtol=1e-12, atol=1e-13)


def reference(t: Array) -> tuple[Array, Array, Array]:
    """The law (1)-(2): per angle (shape 2 + t.shape) the angle, rate and acceleration."""
    p1, p2, d1, d2, a1, a2 = law_states(*LAW, t)
    return np.stack([p1, p2]), np.stack([d1, d2]), np.stack([a1, a2])


def homogeneous(e0: Array, v0: Array, kp: Array, kd: Array, t: Array) -> tuple[Array, Array]:
    """Solution of ``e'' + kd e' + kp e = 0``, ``e(0) = e0``, ``e'(0) = v0``, and its rate.

    With ``alpha = kd/2`` and ``beta^2 = alpha^2 - kp``: ``e = exp(-alpha t) (e0 C + k S)``,
    ``k = v0 + alpha e0``, where ``C = cosh(beta t)`` and ``S = sinh(beta t)/beta`` when
    overdamped, ``cos``/``sin`` of ``sqrt(-beta^2) t`` when underdamped, and ``C = 1``, ``S = t``
    when critically damped (``C' = beta^2 S``, ``S' = C`` in every case).
    """
    alpha = kd / 2
    beta2 = alpha**2 - kp
    b = np.sqrt(np.abs(beta2))
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(beta2 > 0, np.cosh(b * t), np.where(beta2 < 0, np.cos(b * t), 1.0))
        s = np.where(beta2 > 0, np.sinh(b * t) / b, np.where(beta2 < 0, np.sin(b * t) / b, t))
    k = v0 + alpha * e0
    decay = np.exp(-alpha * t)
    e = decay * (e0 * c + k * s)
    de = decay * (-alpha * (e0 * c + k * s) + e0 * beta2 * s + k * c)
    return e, de


def forced(e0: Array, v0: Array, kp: Array, kd: Array, t: Array) -> tuple[Array, Array]:
    """Solution of ``e'' + kd e' + kp e = phi_ref'' = g w0 sin(w0 t)`` (per angle, axis 0 of
    ``e0``): the steady oscillation ``Im(Z exp(i w0 t))``, ``Z = g w0 / (kp - w0^2 + i kd w0)``,
    plus the free solution that meets the initial error."""
    a1, a2, w0 = LAW
    g = np.array([a1, a2]).reshape((2,) + (1,) * (np.ndim(e0) - 1)) * w0 / (2 * math.pi)
    z = g * w0 / (kp - w0**2 + 1j * kd * w0)
    zt = z[..., None] * np.exp(1j * w0 * t)
    ep, dep = zt.imag, (1j * w0 * zt).imag
    eh, deh = homogeneous(e0[..., None] - ep[..., :1], v0[..., None] - dep[..., :1],
                          kp[..., None], kd[..., None], t)
    return ep + eh, dep + deh


def run_exact(platform: Platform, feedforward: bool = True, **options: object
              ) -> tuple[Array, Array, Array, Array]:
    """Simulate the exact-model controller over GAINS x ERRORS (batch shape (3, 2)); the
    simulated errors e, e' and the closed forms, each of shape (2 angles, 3, 2, T)."""
    kp, kd = GAINS[:, :1], GAINS[:, 1:]
    e0, v0 = ERRORS[None, :, :2], ERRORS[None, :, 2:]
    r = simulate(ARM.arm(), platform, Tracking(Cycloidal(*LAW), kp, kd, feedforward), T,
                 q0=(-e0[..., 0], -e0[..., 1]), dq0=(-v0[..., 0], -v0[..., 1]), **options)
    ref, dref, _ = reference(T)
    e = np.stack([ref[0] - r.phi1, ref[1] - r.phi2])
    de = np.stack([dref[0] - r.dphi1, dref[1] - r.dphi2])
    shape = (2, 3, 2)
    args = (np.broadcast_to(np.moveaxis(e0, -1, 0), shape),
            np.broadcast_to(np.moveaxis(v0, -1, 0), shape),
            np.broadcast_to(kp, shape), np.broadcast_to(kd, shape))
    if feedforward:
        want, dwant = homogeneous(*(a[..., None] for a in args), T)
    else:
        want, dwant = forced(*args, T)
    return e, de, want, dwant


# --------------------------------------------------------------------------------------------
# Exact model: the error is the linear second-order system's
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", list(PLATFORMS))
def test_exact_model_error_obeys_the_linear_law_dopri5(name: str) -> None:
    e, de, want, dwant = run_exact(PLATFORMS[name], **TIGHT)
    assert np.max(np.abs(want)) > 0.2  # the errors are not trivially small
    np.testing.assert_allclose(e, want, rtol=0, atol=1e-8)
    np.testing.assert_allclose(de, dwant, rtol=0, atol=1e-7)


@pytest.mark.parametrize("name", ["general", "spin-up", "central"])
def test_without_feedforward_the_reference_acceleration_drives_the_error(name: str) -> None:
    e, de, want, dwant = run_exact(PLATFORMS[name], feedforward=False, **TIGHT)
    np.testing.assert_allclose(e, want, rtol=0, atol=1e-8)
    np.testing.assert_allclose(de, dwant, rtol=0, atol=1e-7)
    # and it is not the feedforward law: the forcing leaves a visible error
    free, _ = homogeneous(ERRORS[None, :, 0, None], ERRORS[None, :, 2, None],
                          GAINS[:, :1, None], GAINS[:, 1:, None], T)
    assert np.max(np.abs(e[0] - free)) > 1e-2


#: RK4 steps of the order check, and the bound at the finer one. RK4's global error is
#: C h^4: the fastest closed-loop mode (the overdamped gains' root at -kd/2 - sqrt(kd^2/4 - kp)
#: ~ -48/s) loses about (48 h)^5 / 120 ~ 1e-10 per step and unit amplitude at h = 5e-4, so
#: a few 1e-9 over the run's 2000 steps at worst (measured: 8e-11 with the exact model, 6e-9
#: with a mismatched one). 3e-8 leaves a margin for the constant; halving the step must cut
#: the error about 16 times.
RK4_STEPS = (1e-3, 5e-4)
RK4_TOL = 3e-8


@pytest.mark.parametrize("name", list(PLATFORMS))
def test_exact_model_error_obeys_the_linear_law_rk4(name: str) -> None:
    # "central" runs RK4 on the scalar path (the gravity gradient), the others in vector lanes.
    errors = []
    for h in RK4_STEPS:
        e, _, want, _ = run_exact(PLATFORMS[name], method="rk4", step=h)
        errors.append(float(np.max(np.abs(e - want))))
    assert errors[1] < RK4_TOL, errors
    assert 10.0 < errors[0] / errors[1] < 24.0, errors  # fourth order: 2^4 = 16


@settings(max_examples=20, deadline=None)
@given(
    kp=st.floats(1.0, 900.0),
    zeta=st.floats(0.1, 3.0),
    err=st.tuples(*[st.floats(-1.0, 1.0)] * 2, *[st.floats(-3.0, 3.0)] * 2),
    omega=st.floats(-2.0, 2.0),
    omega_dot=st.floats(-1.0, 1.0),
    radius=st.floats(0.0, 3.0),
    gravity=st.tuples(st.floats(-10.0, 10.0), st.floats(-10.0, 10.0)),
    spin=st.sampled_from([0.0, 0.4]),
)
def test_exact_model_error_obeys_the_linear_law_anywhere(
    kp: float, zeta: float, err: tuple[float, float, float, float], omega: float,
    omega_dot: float, radius: float, gravity: tuple[float, float], spin: float,
) -> None:
    kd = 2 * zeta * math.sqrt(kp)
    platform = Platform(omega, radius, gravity, omega_dot=omega_dot, spin_duration=spin)
    r = simulate(ARM.arm(), platform, Tracking(Cycloidal(*LAW), kp, kd), T,
                 q0=(-err[0], -err[1]), dq0=(-err[2], -err[3]), **TIGHT)
    ref, dref, _ = reference(T)
    for i, (phi, dphi) in enumerate([(r.phi1, r.dphi1), (r.phi2, r.dphi2)]):
        want, dwant = homogeneous(np.array(err[i]), np.array(err[2 + i]), np.array(kp),
                                  np.array(kd), T)
        np.testing.assert_allclose(ref[i] - phi, want, rtol=0, atol=1e-8)
        np.testing.assert_allclose(dref[i] - dphi, dwant, rtol=0, atol=1e-7)


# --------------------------------------------------------------------------------------------
# Mismatched model: against the closed loop integrated by SciPy
# --------------------------------------------------------------------------------------------


def closed_loop(arm: Bars, plat: Plat, model: Bars, model_plat: Plat, kp: float, kd: float,
                y0: tuple[float, float, float, float]) -> Array:
    """The controlled arm integrated by SciPy (DOP853, rtol 1e-12): rows phi1, phi2, phi1',
    phi2', work at T. The controller computes the motor torques from its own model; the arm
    moves by its own."""
    law = Cycloidal(*LAW)

    def rhs(t: float, y: Array) -> Array:
        phi, dphi = y[:2], y[2:4]
        st = law.states(np.array([t]))
        ref = np.array([st.phi1[0], st.phi2[0]])
        dref = np.array([st.dphi1[0], st.dphi2[0]])
        ddref = np.array([st.ddphi1[0], st.ddphi2[0]])
        a = ddref + kd * (dref - dphi) + kp * (ref - phi)
        mass_c, h_c = lagrange(model.coefficients(), model_plat, t, phi, dphi)
        q_c = mass_c @ a + h_c
        m1, m2 = q_c[0] + q_c[1], q_c[1]  # virtual work: Q1 = M1 - M2, Q2 = M2
        mass, h = lagrange(arm.coefficients(), plat, t, phi, dphi)
        acc = np.linalg.solve(mass, np.array([m1 - m2, m2]) - h)
        return np.array([dphi[0], dphi[1], acc[0], acc[1], m1 * dphi[0] + m2 * (dphi[1] - dphi[0])])

    sol = solve_ivp(rhs, (T[0], T[-1]), [*y0, 0.0], method="DOP853", t_eval=T, rtol=1e-12,
                    atol=1e-12)
    assert sol.success, sol.message
    return sol.y


#: The controller's wrong arm: longer, heavier, its masses placed elsewhere, no payload.
OTHER = Bars(1.1, 0.75, 2.6, 1.4, c1=0.5, c2=0.45, j1=0.15, j2=0.04)
GENERAL = Plat(w=1.3, r=2.0, gx=0.7, gy=-9.81, wd=0.4)
MISMATCHED = {
    # arm, platform simulated; the controller's arm and platform; kp, kd; q0 + dq0
    "other-arm": (ARM, GENERAL, OTHER, GENERAL, 100.0, 4.0, (-0.2, 0.1, -0.5, 0.0)),
    "planned-fixed": (ARM, Plat(w=1.5, r=1.0), ARM, Plat(), 400.0, 40.0, (0.1, -0.2, 0.0, 0.0)),
    "both-spin-up": (ARM, Plat(w=2.0, r=1.0, gx=0.3, gy=-2.0, spin=0.6), OTHER, Plat(w=2.0),
                     100.0, 50.0, (-0.3, -0.3, 1.0, -1.0)),
    "station-on-general": (ARM, GENERAL, ARM, Plat(w=1.0, r=3.0, gx=-3.0), 100.0, 20.0,
                           (0.0, 0.0, 0.0, 0.0)),
}


def run_mismatched(case: str, **options: object) -> tuple[Array, Array]:
    """(rrplane's phi1, phi2, phi1', phi2', work; SciPy's), each of shape (5, T)."""
    arm, plat, model, model_plat, kp, kd, y0 = MISMATCHED[case]
    source = Tracking(Cycloidal(*LAW), kp, kd, arm=model.arm(), platform=model_plat.platform())
    r = simulate(arm.arm(), plat.platform(), source, T, q0=y0[:2], dq0=y0[2:], **options)
    got = np.stack([r.phi1, r.phi2, r.dphi1, r.dphi2, r.work])
    return got, closed_loop(arm, plat, model, model_plat, kp, kd, y0)


def scales(want: Array) -> Array:
    """Per-series scale of the comparison: angles and rates are O(1); the work is scaled by
    its own size."""
    return np.array([1.0, 1.0, 1.0, 1.0, max(1.0, float(np.max(np.abs(want[4]))))])[:, None]


@pytest.mark.parametrize("case", list(MISMATCHED))
def test_mismatched_model_matches_scipy_dopri5(case: str) -> None:
    got, want = run_mismatched(case, **TIGHT)
    # The model error shows: the arm is off the reference by far more than the tolerance ...
    ref, _, _ = reference(T)
    assert np.max(np.abs(want[:2] - ref)) > 1e-3
    # ... and rrplane's closed loop is SciPy's.
    np.testing.assert_allclose(got / scales(want), want / scales(want), rtol=0, atol=1e-8)


@pytest.mark.parametrize("case", list(MISMATCHED))
def test_mismatched_model_matches_scipy_rk4(case: str) -> None:
    # RK4 at h = 5e-4: the same fourth-order bound as the exact-model test.
    got, want = run_mismatched(case, method="rk4", step=RK4_STEPS[1])
    np.testing.assert_allclose(got / scales(want), want / scales(want), rtol=0, atol=RK4_TOL)


def test_scalar_and_lane_paths_run_the_same_law() -> None:
    # A negligible gravity gradient in the controller's platform sends RK4 down the scalar
    # path; without it the designs run in vector lanes. Both must integrate the same law.
    arm, plat, model, _, kp, kd, y0 = MISMATCHED["both-spin-up"]
    runs = []
    for mu in (0.0, 1e-30):
        plan = Platform(2.0, 1.0, central_mu=mu)
        runs.append(simulate(arm.arm(), plat.platform(),
                             Tracking(Cycloidal(*LAW), kp, kd, arm=model.arm(), platform=plan),
                             T, q0=y0[:2], dq0=y0[2:], method="rk4", step=1e-3))
    for key in ("phi1", "phi2", "dphi1", "dphi2", "work"):
        np.testing.assert_allclose(getattr(runs[1], key), getattr(runs[0], key), rtol=0,
                                   atol=1e-11, err_msg=key)


def test_the_simulated_arm_does_not_leak_into_the_controller() -> None:
    # The same controller model drives two different simulated arms: at t = 0, same state,
    # the motor torques (the work's rate) are the controller's, whatever arm it drives. Seen
    # through the work over the first step: equal to first order, not in the arms' ratio.
    model = Plat(w=1.0, r=0.5)
    source = Tracking(Cycloidal(*LAW), 100.0, 20.0, arm=OTHER.arm(), platform=model.platform())
    t = np.linspace(0.0, 1e-6, 3)
    works = [simulate(b.arm(), model.platform(), source, t, q0=(0.1, -0.1), dq0=(1.0, 2.0),
                      **TIGHT).work[-1] for b in (ARM, ARM.scaled(1.5))]
    mass_c, h_c = lagrange(OTHER.coefficients(), model, 0.0, np.array([0.1, -0.1]),
                           np.array([1.0, 2.0]))
    a = 100.0 * np.array([-0.1, 0.1]) + 20.0 * np.array([-1.0, -2.0])
    q = mass_c @ a + h_c
    power = (q[0] + q[1]) * 1.0 + q[1] * (2.0 - 1.0)
    for w in works:
        assert w == pytest.approx(power * t[-1], rel=1e-4)
