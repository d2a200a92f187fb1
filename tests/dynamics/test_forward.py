"""Forward dynamics: round trips, conservation laws, convergence, SciPy, batches, controllers.

Every reference quantity here (the motion law, the coefficients A11 A12 A22 K1 K2, the energy
T_rel, the angular momentum, the Jacobi integral H, the inverse-dynamics torques and the
platform-frame equations of motion for SciPy) is the numpy transcription of docs/theory.md
(§6.3, §9.3, §10.1) in tests/oracles, independent of the core. Reference: the batch and
thread tests use rrplane's own single calls (and one thread) as the reference.

Tolerances: the targets of the forward-dynamics issue are used as written; where an integrator
tolerance was picked to reach a target it is stated next to the test (``RTOL_CONSERVE``).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable

import numpy as np
import pytest
from numpy.typing import NDArray

import rrplane
from oracles import closed_form
from oracles.bars import Bars
from oracles.closed_form import Plat, inertial_torques, platform_rhs
from oracles.constants import GENERAL, GENERAL_BARS, LAW
from oracles.motion import law_states
from rrplane import (
    Arm,
    Cycloidal,
    Feedforward,
    IntegrationError,
    ParameterError,
    Platform,
    SampledTorque,
    ShapeError,
    SimulationResult,
    Tracking,
    simulate,
)

Array = NDArray[np.float64]

#: Integrator settings of the conservation tests (dopri5): chosen to reach the 1e-9 / 1e-8
#: targets with a margin of about ten; the targets themselves are never loosened.
RTOL_CONSERVE = 1e-12
ATOL_CONSERVE = 1e-14


# --------------------------------------------------------------------------------------------
# Independent reference formulas: tests/oracles (docs/theory.md, plain numpy)
# --------------------------------------------------------------------------------------------

#: A non-homogeneous arm (general centres and inertias exercise every coefficient formula).
BARS = GENERAL_BARS
STATION = Platform.station(400e3)
#: The three cases of the paper and a general platform (rate, radius and field all nonzero).
PLATFORMS = {
    "fixed": Platform.fixed(),
    "rotating": Platform.rotating(1.5),
    "station": STATION,
    "general": GENERAL.platform(),
}


def kinetic(b: Bars, r: SimulationResult) -> Array:
    """Relative kinetic energy T_rel from the result's angles and rates."""
    return closed_form.kinetic(b.coefficients(), r.phi1, r.phi2, r.dphi1, r.dphi2)


def momentum(b: Bars, r: SimulationResult) -> Array:
    """Angular momentum about O on a fixed platform."""
    return closed_form.momentum(b.coefficients(), r.phi1, r.phi2, r.dphi1, r.dphi2)


def jacobi(b: Bars, p: Plat, r: SimulationResult) -> Array:
    """The Jacobi integral H of docs/theory.md §9.3, constant W."""
    return closed_form.jacobi(b.coefficients(), p.w, p.r, p.gx, p.gy, r.phi1, r.phi2, r.dphi1,
                              r.dphi2)


def angle_error(r: SimulationResult, ref: tuple[Array, ...]) -> float:
    """Largest |phi_i - reference_i| over both angles and all times."""
    return float(max(np.max(np.abs(r.phi1 - ref[0])), np.max(np.abs(r.phi2 - ref[1]))))


def law_error(r: SimulationResult, law: tuple[float, float, float] = LAW) -> float:
    """Largest angle error of a result against the motion law (numpy's evaluation)."""
    return angle_error(r, law_states(*law, r.t))


# --------------------------------------------------------------------------------------------
# Round trip: the feedforward torques reproduce their motion
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("case", list(PLATFORMS))
@pytest.mark.parametrize("method", ["dopri5", "rk4"])
def test_round_trip(case: str, method: str) -> None:
    # dopri5 at rtol 1e-10; RK4 at a fine step (1 ms, output every 5 ms). Target 1e-8 rad.
    t = np.linspace(0.0, 1.0, 201)  # one period of the law
    kw = dict(rtol=1e-10) if method == "dopri5" else dict(step=1e-3)
    r = simulate(BARS.arm(), PLATFORMS[case], Feedforward(Cycloidal(*LAW)), t, method=method,
                 **kw)
    assert r.shape == t.shape and r.method == method
    assert law_error(r) < 1e-8
    # The rates follow the law too (the default initial state is the law's at t[0]).
    ref = law_states(*LAW, t)
    assert np.max(np.abs(r.dphi1 - ref[2])) < 1e-7 and np.max(np.abs(r.dphi2 - ref[3])) < 1e-7


# --------------------------------------------------------------------------------------------
# Conservation laws (dopri5 at RTOL_CONSERVE, ATOL_CONSERVE)
# --------------------------------------------------------------------------------------------

T_LONG = np.linspace(0.0, 100.0, 2001)
Q0, DQ0 = (0.3, -0.5), (1.2, -2.0)


def test_free_motion_on_a_fixed_platform_keeps_energy_and_momentum() -> None:
    r = simulate(BARS.arm(), Platform.fixed(), None, T_LONG, q0=Q0, dq0=DQ0,
                 rtol=RTOL_CONSERVE, atol=ATOL_CONSERVE)
    energy, mom = kinetic(BARS, r), momentum(BARS, r)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9
    assert np.max(np.abs(mom / mom[0] - 1)) < 1e-9
    # Nothing was trivially at rest, and no motor worked.
    assert np.ptp(r.phi2 - r.phi1) > 1.0
    np.testing.assert_array_equal(r.work, 0.0)
    np.testing.assert_allclose(r.H, energy, rtol=1e-13)


def energy_scale(h: Array, b: Bars, r: SimulationResult) -> float:
    """The scale H's drift is measured against: max(|H(t0)|, max T_rel)."""
    return float(max(abs(h[0]), np.max(kinetic(b, r))))


@pytest.mark.parametrize("case", ["rotating", "general", "station"])
def test_free_motion_keeps_the_jacobi_integral(case: str) -> None:
    p = PLATFORMS[case]
    r = simulate(BARS.arm(), p, None, T_LONG, q0=Q0, dq0=DQ0, rtol=RTOL_CONSERVE,
                 atol=ATOL_CONSERVE)
    h = jacobi(BARS, Plat.of(p), r)
    scale = energy_scale(h, BARS, r)
    assert np.max(np.abs(h - h[0])) < 1e-9 * scale
    # The core's H is the same function of the state.
    assert np.max(np.abs(r.H - h)) < 1e-13 * scale
    # ... and T_rel alone varies a hundred times more than H may: the check is not vacuous
    # (on the station, by ~1e-6 of T_rel: W^2 is 1.3e-6 s^-2).
    assert np.ptp(kinetic(BARS, r)) > 100 * 1e-9 * scale


@pytest.mark.parametrize("case", ["fixed", "rotating", "general", "station"])
@pytest.mark.parametrize("plan", ["exact", "fixed"])
def test_motor_work_equals_the_change_of_h(case: str, plan: str) -> None:
    # Torques planned for the simulated platform, or for a fixed one (then the arm leaves the
    # law), over three periods. Target: |work - (H - H0)| < 1e-8 max|work|.
    p = PLATFORMS[case]
    tq = Feedforward(Cycloidal(*LAW), platform=None if plan == "exact" else Platform.fixed())
    r = simulate(BARS.arm(), p, tq, np.linspace(0.0, 3.0, 301), rtol=RTOL_CONSERVE,
                 atol=ATOL_CONSERVE)
    h = jacobi(BARS, Plat.of(p), r)
    scale = float(np.max(np.abs(r.work)))
    assert scale > 1.0
    assert np.max(np.abs(r.work - (h - h[0]))) < 1e-8 * scale
    assert r.work[0] == 0.0


# --------------------------------------------------------------------------------------------
# Convergence
# --------------------------------------------------------------------------------------------

#: A smooth case: torques planned for a fixed platform drive the arm on a rotating one.
SMOOTH = dict(arm=BARS.arm(), platform=Platform.rotating(1.0),
              torque=Feedforward(Cycloidal(*LAW), platform=Platform.fixed()))


def rk4_slopes() -> list[float]:
    """log2 of the error ratios of RK4 at h = 1/200, 1/400, 1/800 s against dopri5 1e-13."""
    t = np.linspace(0.0, 1.0, 5)
    ref = simulate(**SMOOTH, t=t, rtol=1e-13, atol=1e-15)
    tighter = simulate(**SMOOTH, t=t, rtol=1e-14, atol=1e-16)
    ref_error = angle_error(tighter, (ref.phi1, ref.phi2))
    errs = [angle_error(simulate(**SMOOTH, t=t, method="rk4", step=1.0 / n), (ref.phi1, ref.phi2))
            for n in (200, 400, 800)]
    assert errs[-1] > 100 * ref_error  # still far above the reference's own error
    return [math.log2(a / b) for a, b in zip(errs, errs[1:])]


def test_rk4_error_falls_as_h_to_the_fourth() -> None:
    for slope in rk4_slopes():
        assert 3.8 <= slope <= 4.2, slope


DOPRI_RTOLS = (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11)


def dopri5_factors() -> dict[float, float]:
    """Error of dopri5 against a rtol 1e-13 reference, over rtol times the state's scale
    (each component scaled by its own largest value), for rtols 1e-6 .. 1e-11 (atol 1e-3 rtol)."""
    t = np.linspace(0.0, 2.0, 41)
    arm, p = BARS.arm(), GENERAL.platform()
    tq = Feedforward(Cycloidal(*LAW), platform=Platform.fixed())
    ref = simulate(arm, p, tq, t, rtol=1e-13, atol=1e-15)
    factors = {}
    for rtol in DOPRI_RTOLS:
        r = simulate(arm, p, tq, t, rtol=rtol, atol=1e-3 * rtol)
        worst = 0.0
        for k in ("phi1", "phi2", "dphi1", "dphi2"):
            a, b = getattr(r, k), getattr(ref, k)
            worst = max(worst, float(np.max(np.abs(a - b)) / (rtol * np.max(np.abs(b)))))
        factors[rtol] = worst
    return factors


def test_dopri5_meets_its_tolerance() -> None:
    factors = dopri5_factors()
    for rtol, f in factors.items():
        assert f <= 100.0, (rtol, f)
    # Tightening the tolerance pays: the error falls over the range by more than 1e3.
    assert factors[1e-11] * 1e-11 < 1e-3 * factors[1e-6] * 1e-6


# --------------------------------------------------------------------------------------------
# Agreement with SciPy (DOP853 on the numpy platform-frame equations)
# --------------------------------------------------------------------------------------------


def random_case(rng: np.random.Generator, torque: bool) -> tuple[Bars, Plat, dict]:
    """A random arm and platform (field, radius, sometimes W' != 0), state and torque."""
    l1, l2 = rng.uniform(0.3, 2.0, 2)
    m1, m2 = rng.uniform(0.2, 3.0, 2)
    b = Bars(l1, l2, m1, m2, c1=rng.uniform(0.2, 0.8) * l1, c2=rng.uniform(0.2, 0.8) * l2,
             j1=m1 * l1**2 / 12 * rng.uniform(0.5, 1.5), j2=m2 * l2**2 / 12 * rng.uniform(0.5, 1.5))
    p = Plat(w=rng.uniform(-2, 2), r=rng.uniform(0, 3), gx=rng.uniform(-10, 10),
             gy=rng.uniform(-10, 10), wd=rng.choice([0.0, rng.uniform(-0.3, 0.3)]))
    case: dict = dict(q0=rng.uniform(-math.pi, math.pi, 2), dq0=rng.uniform(-2, 2, 2))
    if torque:
        law = (rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(2, 6))
        plan = Plat(w=rng.uniform(-2, 2), r=rng.uniform(0, 3), gx=rng.uniform(-10, 10),
                    gy=rng.uniform(-10, 10))
        case.update(law=law, plan=plan)
    return b, p, case


def scipy_rhs(b: Bars, p: Plat, law: tuple[float, float, float] | None, plan: Plat | None
              ) -> Callable[[float, Array], Array]:
    """The right-hand side for solve_ivp: free motion, or the law's torques planned for plan."""
    def rhs(s: float, y: Array) -> Array:
        m1 = m2 = 0.0
        if law is not None and plan is not None:
            t1, t2 = inertial_torques(b, plan, law, np.array([s]))
            m1, m2 = float(t1[0]), float(t2[0])
        return platform_rhs(s, y, b, p, m1, m2)
    return rhs


def test_agreement_with_scipy() -> None:
    from scipy.integrate import solve_ivp

    rng = np.random.default_rng(20240611)
    t = np.linspace(0.0, 2.0, 21)
    worst = 0.0
    for i in range(10):
        b, p, case = random_case(rng, torque=i % 2 == 0)
        tq = None
        if "law" in case:
            tq = Feedforward(Cycloidal(*case["law"]), platform=case["plan"].platform())
        r = simulate(b.arm(), p.platform(), tq, t, q0=case["q0"], dq0=case["dq0"],
                     rtol=1e-12, atol=1e-14)
        sol = solve_ivp(scipy_rhs(b, p, case.get("law"), case.get("plan")), (t[0], t[-1]),
                        np.r_[case["q0"], case["dq0"]], method="DOP853", t_eval=t,
                        rtol=1e-13, atol=1e-13)
        assert sol.success
        worst = max(worst, angle_error(r, (sol.y[0], sol.y[1])))
        rates = max(np.max(np.abs(r.dphi1 - sol.y[2])), np.max(np.abs(r.dphi2 - sol.y[3])))
        assert rates < 1e-7
    assert worst < 1e-8, worst


def test_feedforward_torques_are_the_inertial_closed_form() -> None:
    # The numpy torques used above are the core's inverse dynamics (so the SciPy comparison
    # tests the forward path, not a torque mismatch).
    t = np.linspace(0.0, 1.0, 51)
    plan = Plat(w=0.7, r=1.5, gx=0.3, gy=-9.81, wd=0.2)
    inv = rrplane.inverse_dynamics(BARS.arm(), plan.platform(), Cycloidal(*LAW), t)
    m1, m2 = inertial_torques(BARS, plan, LAW, t)
    np.testing.assert_allclose(inv.M1, m1, rtol=0, atol=1e-12 * np.max(np.abs(m1)))
    np.testing.assert_allclose(inv.M2, m2, rtol=0, atol=1e-12 * np.max(np.abs(m2)))


# --------------------------------------------------------------------------------------------
# Batches and threads
# --------------------------------------------------------------------------------------------

T_BATCH = np.linspace(0.0, 1.5, 31)


def batch_cases() -> list[tuple[str, dict, list[dict]]]:
    """(name, batch call kwargs, the single calls' kwargs in flattened batch order)."""
    l1 = np.array([0.8, 1.0, 1.3])
    w = np.array([[0.0], [1.1]])
    a2 = np.array([1.5, 2.0, -1.0])
    kp = np.array([50.0, 100.0, 400.0])
    ts = np.linspace(0.0, 1.5, 61)
    ms = np.stack([np.sin(ts * (k + 1)) for k in range(3)])
    gen = dict(radius=1.5, gravity=(0.4, -9.81))
    cases = []
    singles = [dict(arm=Arm(l1[j], 0.8, 2.0, 1.0), platform=Platform(omega=w[i, 0], **gen),
                    torque=Feedforward(Cycloidal(1.0, a2[j], 2 * math.pi)))
               for i in range(2) for j in range(3)]
    cases.append(("feedforward", dict(arm=Arm(l1, 0.8, 2.0, 1.0), platform=Platform(omega=w, **gen),
                                      torque=Feedforward(Cycloidal(1.0, a2, 2 * math.pi))),
                  singles))
    q0 = np.array([[0.1, 0.2, 0.3], [-0.2, 0.0, 0.5]])
    singles = [dict(arm=Arm(l1[j], 0.8, 2.0, 1.0), platform=Platform(omega=w[i, 0], **gen),
                    torque=None, q0=q0[:, j], dq0=(1.0, -1.0))
               for i in range(2) for j in range(3)]
    cases.append(("free", dict(arm=Arm(l1, 0.8, 2.0, 1.0), platform=Platform(omega=w, **gen),
                               torque=None, q0=q0, dq0=(1.0, -1.0)), singles))
    singles = [dict(arm=Arm(1.0, 0.8, 2.0, 1.0), platform=Platform.rotating(w[i, 0]),
                    torque=Tracking(Cycloidal(*LAW), kp[j], 20.0, platform=Platform.fixed()),
                    q0=(0.1, 0.0))
               for i in range(2) for j in range(3)]
    cases.append(("tracking", dict(arm=Arm(1.0, 0.8, 2.0, 1.0), platform=Platform.rotating(w),
                                   torque=Tracking(Cycloidal(*LAW), kp, 20.0,
                                                   platform=Platform.fixed()),
                                   q0=(0.1, 0.0)), singles))
    singles = [dict(arm=Arm(l1[j], 0.8, 2.0, 1.0), platform=Platform.rotating(w[i, 0]),
                    torque=SampledTorque(ts, ms[j], -ms[j], interpolation="cubic"))
               for i in range(2) for j in range(3)]
    cases.append(("sampled", dict(arm=Arm(l1, 0.8, 2.0, 1.0), platform=Platform.rotating(w),
                                  torque=SampledTorque(ts, ms, -ms, interpolation="cubic")),
                 singles))
    return cases


SERIES = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")


@pytest.mark.parametrize("method", ["dopri5", "rk4"])
def test_batch_equals_single_calls(method: str) -> None:
    for name, batch, singles in batch_cases():
        r = simulate(**batch, t=T_BATCH, method=method, step=0.01 if method == "rk4" else None)
        assert r.shape == (2, 3, T_BATCH.size), name
        for k, single in enumerate(singles):
            s = simulate(**single, t=T_BATCH, method=method,
                         step=0.01 if method == "rk4" else None)
            i, j = divmod(k, 3)
            for key in SERIES:
                assert np.array_equal(getattr(r, key)[i, j], getattr(s, key)), (name, k, key)
            assert r.accepted[i, j] == s.accepted and r.rejected[i, j] == s.rejected


def test_results_do_not_depend_on_the_thread_count() -> None:
    for name, batch, _ in batch_cases():
        runs = [simulate(**batch, t=T_BATCH, threads=k) for k in (1, 2, 3)]
        for r in runs[1:]:
            for key in SERIES:
                assert np.array_equal(getattr(r, key), getattr(runs[0], key)), (name, key)
            assert np.array_equal(r.accepted, runs[0].accepted)


# --------------------------------------------------------------------------------------------
# Tracking controller
# --------------------------------------------------------------------------------------------

T_TRACK = np.linspace(0.0, 1.0, 201)


@pytest.mark.parametrize("platform", [Platform.rotating(0.5), Platform.rotating(2.0), STATION],
                         ids=["rotating-0.5", "rotating-2", "station"])
def test_tracking_beats_feedforward_planned_for_a_fixed_platform(platform: Platform) -> None:
    law = Cycloidal(*LAW)
    fixed = Platform.fixed()
    ff = law_error(simulate(BARS.arm(), platform, Feedforward(law, platform=fixed), T_TRACK))
    tr = law_error(simulate(BARS.arm(), platform, Tracking(law, 400.0, 40.0, platform=fixed),
                            T_TRACK))
    assert ff > 1e-4  # the wrong plan does miss
    assert tr < ff / 10, (tr, ff)


def test_tracking_with_the_exact_model_stays_on_the_reference() -> None:
    law = Cycloidal(*LAW)
    for p in (Platform.rotating(1.0), GENERAL.platform(), STATION):
        r = simulate(BARS.arm(), p, Tracking(law, 400.0, 40.0), T_TRACK)
        assert law_error(r) < 1e-8
        # Without the feedforward, the feedback alone lags visibly.
        fb = simulate(BARS.arm(), p, Tracking(law, 400.0, 40.0, feedforward=False), T_TRACK)
        assert law_error(fb) > 1e-3


def test_tracking_without_gains_imposes_the_reference_acceleration() -> None:
    # Zero gains leave M = Mhat(phi) phi_ref'' + hhat(phi, phi'), the model's inverse dynamics
    # at the actual state: with the exact model the arm takes the reference's acceleration, so
    # an initial error e0, e0' persists as e0 + e0' t (e = reference - phi).
    law = Cycloidal(*LAW)
    a = simulate(BARS.arm(), GENERAL.platform(), Tracking(law, 0.0, 0.0), T_TRACK,
                 q0=(0.1, -0.1), dq0=(0.5, 0.0), rtol=1e-12)
    ref = law_states(*LAW, T_TRACK)
    np.testing.assert_allclose(ref[0] - a.phi1, -0.1 - 0.5 * T_TRACK, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ref[1] - a.phi2, 0.1, rtol=0, atol=1e-9)
    # Started on the reference, it follows the reference as the feedforward does.
    on = simulate(BARS.arm(), GENERAL.platform(), Tracking(law, 0.0, 0.0), T_TRACK)
    ff = simulate(BARS.arm(), GENERAL.platform(), Feedforward(law), T_TRACK)
    assert law_error(on) < 1e-8 and law_error(ff) < 1e-8


def test_tracking_recovers_from_an_initial_offset() -> None:
    # The computed-torque law with the exact model makes the error obey e'' + kd e' + kp e = 0
    # (tests/model/test_tracking_law.py checks it to 1e-8 against the closed forms). Critically
    # damped, kp = a^2, kd = 2 a, from e(0) = e0, e'(0) = 0: e0 (1 + a t) exp(-a t).
    a, e0 = 20.0, 0.05
    law = Cycloidal(*LAW)
    r = simulate(BARS.arm(), GENERAL.platform(), Tracking(law, a * a, 2 * a), T_TRACK,
                 q0=(-e0, e0), dq0=(0.0, 0.0), rtol=1e-12)
    ref = law_states(*LAW, T_TRACK)
    linear = e0 * (1 + a * T_TRACK) * np.exp(-a * T_TRACK)
    np.testing.assert_allclose(ref[0] - r.phi1, linear, rtol=0, atol=0.1 * e0)
    np.testing.assert_allclose(ref[1] - r.phi2, -linear, rtol=0, atol=0.1 * e0)
    assert law_error(r) == pytest.approx(e0, rel=1e-12)  # the largest error is the initial one
    assert abs(ref[0][-1] - r.phi1[-1]) < 1e-6 and abs(ref[1][-1] - r.phi2[-1]) < 1e-6


# --------------------------------------------------------------------------------------------
# Sampled torques
# --------------------------------------------------------------------------------------------


def sampled_errors(kind: str, n: int) -> tuple[float, float]:
    """(angle error, a priori linear-interpolation estimate) of SampledTorque on n samples."""
    p = Plat(w=1.0)
    law = Cycloidal(*LAW)
    ts = np.linspace(0.0, 1.0, n)
    inv = rrplane.inverse_dynamics(BARS.arm(), p.platform(), law, ts)
    r = simulate(BARS.arm(), p.platform(), SampledTorque(ts, inv.M1, inv.M2, kind=kind), T_TRACK,
                 rtol=1e-12, atol=1e-14)
    # Linear interpolation misses a torque by at most h^2/8 max|Q''|; over a time T, that moves
    # the angles by about T^2/2 max|M^-1| times as much (open loop; the rotating platform's
    # own stiffness, W^2, is weak over one second).
    tf = np.linspace(0.0, 1.0, 20001)
    m1, m2 = inertial_torques(BARS, p, LAW, tf)
    q = np.stack([m1 - m2, m2])
    qpp = np.gradient(np.gradient(q, tf, axis=1), tf, axis=1)
    lam = min(np.linalg.eigvalsh([[BARS.A11, BARS.A12 * c], [BARS.A12 * c, BARS.A22]])[0]
              for c in np.linspace(-1.0, 1.0, 101))
    h = ts[1] - ts[0]
    estimate = 0.5 / lam * h**2 / 8 * float(np.max(np.hypot(*qpp)))
    return law_error(r), estimate


def test_sampled_torques_reproduce_the_motion() -> None:
    lin = {n: sampled_errors("linear", n) for n in (101, 201, 401)}
    cub = {n: sampled_errors("cubic", n) for n in (101, 201, 401)}
    for n, (err, estimate) in lin.items():
        assert err < estimate, (n, err, estimate)
    # Linear interpolation: the error falls as h^2.
    for a, b in ((101, 201), (201, 401)):
        assert 3.6 < lin[a][0] / lin[b][0] < 4.4
        # Cubic Hermite: far better, and falling at least as h^3.
        assert cub[a][0] / cub[b][0] > 7.0
        assert cub[a][0] < lin[a][0] / 100
    assert cub[401][0] < 1e-8


def test_sampled_torque_is_held_outside_the_samples() -> None:
    # A constant torque on a free arm at rest: the samples end early, the torque is held.
    r = simulate(BARS.arm(), Platform.fixed(), SampledTorque([0.0, 0.5], [2.0, 2.0], [0.0, 0.0]),
                 np.linspace(0.0, 1.0, 11), rtol=1e-12)
    s = simulate(BARS.arm(), Platform.fixed(),
                 SampledTorque([0.0, 0.25, 2.0], [2.0, 2.0, 2.0], [0.0, 0.0, 0.0]),
                 np.linspace(0.0, 1.0, 11), rtol=1e-12)
    np.testing.assert_allclose(r.phi1, s.phi1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(r.work, r.H - r.H[0], rtol=0, atol=1e-10)


# --------------------------------------------------------------------------------------------
# Errors
# --------------------------------------------------------------------------------------------


def test_max_steps_exceeded_names_the_batch_index_and_time() -> None:
    # Design 2 spins fast on a fast platform; designs 0 and 1 need few steps.
    t = np.linspace(0.0, 10.0, 11)
    kw = dict(arm=Arm(1.0, 0.8, 2.0, 1.0), platform=Platform.rotating(np.array([0.0, 0.0, 30.0])),
              torque=None, t=t, dq0=np.array([[0.1, 0.1, 10.0], [0.0, 0.0, 0.0]]))
    ok = simulate(**kw)
    steps = ok.accepted + ok.rejected
    assert steps[0] < 300 < steps[2]
    with pytest.raises(IntegrationError) as info:
        simulate(**kw, max_steps=300)
    assert isinstance(info.value, RuntimeError)
    msg = str(info.value)
    assert "batch index 2" in msg and "max_steps" in msg
    when = float(re.search(r"t = ([-+0-9.eE]+)", msg).group(1))
    assert 0.0 < when < 10.0


def test_blow_up_is_an_integration_error() -> None:
    law = Cycloidal(*LAW)
    t = np.linspace(0.0, 1.0, 101)
    # RK4 with a step far beyond the stability limit of a stiff controller. Its model's arm is
    # a little off: with an exact arm the computed torque cancels the velocity terms of the
    # runaway state, whose acceleration then drowns in their rounding; it stalls at ~1e27 rad
    # instead of overflowing.
    off = Arm(1.1, 0.8, 2.0, 1.0)
    with pytest.raises(IntegrationError, match="batch index 0.*finite"):
        simulate(BARS.arm(), Platform.fixed(), Tracking(law, 1e8, 0.0, arm=off), t,
                 method="rk4")
    # dopri5 under a torque that overflows the state: the step shrinks to nothing.
    huge = SampledTorque([0.0, 1.0], [1e300, 1e300], [0.0, 0.0])
    with pytest.raises(IntegrationError, match="batch index 0"):
        simulate(BARS.arm(), Platform.fixed(), huge, t)
    # In a batch, the failing design is the one named.
    with pytest.raises(IntegrationError, match="batch index 1"):
        simulate(BARS.arm(), Platform.fixed(),
                 Tracking(law, np.array([1.0, 1e8]), 0.0, arm=off), t, method="rk4")


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        (dict(q0=(math.nan, 0.0)), "q0"),
        (dict(q0=(0.0, math.inf)), "q0"),
        (dict(dq0=(math.inf, 0.0)), "dq0"),
        (dict(q0=(0.0, 1.0, 2.0)), "q0"),
        (dict(t=[0.0, 1.0, 1.0]), "increasing"),
        (dict(t=[0.0, 2.0, 1.0]), "increasing"),
        (dict(t=[0.0, math.nan]), "finite"),
        (dict(rtol=0.0), "rtol"),
        (dict(rtol=-1e-8), "rtol"),
        (dict(rtol=math.nan), "rtol"),
        (dict(atol=0.0), "atol"),
        (dict(method="euler"), "method"),
        (dict(method="rk4", step=-0.1), "step"),
        (dict(max_steps=0), "max_steps"),
        (dict(torque="feedforward"), "torque"),
        (dict(torque=Cycloidal(*LAW)), "torque"),
        (dict(arm="arm"), "arm"),
        (dict(platform=None), "platform"),
    ],
)
def test_bad_simulate_arguments(kwargs: dict, needle: str) -> None:
    call: dict = dict(arm=BARS.arm(), platform=Platform.fixed(), torque=None,
                      t=np.linspace(0.0, 1.0, 11))
    call.update(kwargs)
    with pytest.raises(ParameterError, match=needle):
        simulate(**call)


def test_sampled_torque_shape_mismatch() -> None:
    with pytest.raises(ParameterError, match="M1 has 2 samples"):
        SampledTorque([0.0, 1.0, 2.0], [1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(ParameterError, match="M2 has 4 samples"):
        SampledTorque([0.0, 1.0, 2.0], [1.0, 2.0, 3.0], [[1.0, 2.0, 3.0, 4.0]])
    with pytest.raises(ParameterError, match="interpolation"):
        SampledTorque([0.0, 1.0], [1.0, 2.0], [1.0, 2.0], interpolation="quadratic")
    # Times that do not increase are refused at construction (the core's rule and message).
    for ts in ([0.0, 1.0, 1.0], [0.0, 2.0, 1.0]):
        with pytest.raises(ParameterError, match=r"torque t = \S+ \(at index 2\).*increasing"):
            SampledTorque(ts, [0.0] * 3, [0.0] * 3)
    # Rows per design that do not broadcast with the batch.
    two_rows = SampledTorque([0.0, 1.0], np.ones((2, 2)), np.ones((2, 2)))
    with pytest.raises(ShapeError, match="broadcast"):
        simulate(Arm(np.ones(3), 1.0, 1.0, 1.0), Platform.fixed(), two_rows, [0.0, 1.0])


def test_bad_controllers() -> None:
    with pytest.raises(ParameterError, match="motion"):
        Tracking("law", 1.0, 1.0)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="kp"):
        Tracking(Cycloidal(*LAW), "high", 1.0)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="kd"):
        simulate(BARS.arm(), Platform.fixed(), Tracking(Cycloidal(*LAW), 1.0, math.nan), [0, 1])
