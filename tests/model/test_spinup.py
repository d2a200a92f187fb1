"""A platform whose rate varies: ``Platform.spin_up`` and ``Platform(omega_dot=...)``.

The rate law (tests/oracles/motion.py, independently of the core): with
``tau = clamp(t/D, 0, 1)``,

    W(t)  = omega s(tau) + omega_dot t,        s(tau) = tau - sin(2 pi tau)/(2 pi)
    W'(t) = omega s'(t) + omega_dot,           s'(t) = (1 - cos(2 pi tau))/D  for 0 < t < D, else 0

(``D = 0``: s = 1, a constant rate plus omega_dot t). Checks:

* inverse dynamics against Pinocchio's RNEA with the platform joint's velocity W(t) and
  acceleration W'(t) prescribed from the formula above, both formulations, at times before,
  during and after the spin-up (rule of tests/dynamics/test_pinocchio.py: max |dM| <= 1e-10 S, S the
  largest |M| of the case), and against the SymPy oracle (1e-12 S);
* the inertial and platform-frame formulations agree;
* energy: on a spin-up platform with R > 0 (no field) the inertial mechanical energy E changes
  by the motor work (``.work`` of simulate) plus the platform's work, the integral of
  ``tau_p W``, where tau_p is the torque the platform joint exerts, from Pinocchio (its joint-0
  torque at the simulated states) and, as a cross-check, from the arm's angular momentum about
  the axis (``tau_p = dL/dt``); free and driven motion;
* forward dynamics with torques planned on the spin-up platform follows the law; sweeps carry
  the spin-up; bad durations raise ParameterError naming the parameter.

Reference: the batch and sweep tests use rrplane's own single calls and ``inverse_dynamics``
as the reference, and the two-formulation test rrplane's ``equivalence``; the physics is
checked against the independent oracles in tests/oracles (Pinocchio, SymPy, the energies).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.typing import NDArray

import rrplane
from oracles.bars import Bars
from oracles.constants import FRAMES, PIN_REL_TOL, SYMPY_REL_TOL
from oracles.energy import angular_momentum, inertial_energy
from oracles.motion import Rate, law_states
from oracles.pinocchio_chain import pinocchio_torques, platform_joint_torque
from oracles.samples import max_rel, random_states
from rrplane import (
    Arm,
    Cycloidal,
    Feedforward,
    JointStates,
    ParameterError,
    Platform,
    inverse_dynamics,
    simulate,
    symbolic,
)

Array = NDArray[np.float64]


# --------------------------------------------------------------------------------------------
# The rate law (tests/oracles/motion.py)
# --------------------------------------------------------------------------------------------


def test_the_rate_law_written_here_is_consistent() -> None:
    """theta' = W and W' = dW/dt (central differences), W from 0 to omega, W' = 0 at both ends."""
    rate = Rate(2.0, 1.5, 0.1)
    t = np.linspace(-0.5, 2.5, 30001)
    h = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(rate.theta(t), h)[1:-1], rate.w(t)[1:-1], atol=1e-7)
    np.testing.assert_allclose(np.gradient(rate.w(t), h)[2:-2], rate.wd(t)[2:-2], atol=1e-6)
    spin = Rate(2.0, 1.5)
    np.testing.assert_allclose(spin.w(np.array([-1.0, 0.0, 1.5, 9.0])), [0.0, 0.0, 2.0, 2.0])
    np.testing.assert_allclose(spin.wd(np.array([0.0, 0.75, 1.5])), [0.0, 2 * 2.0 / 1.5, 0.0],
                               atol=1e-15)


# --------------------------------------------------------------------------------------------
# Random designs and states
# --------------------------------------------------------------------------------------------


def random_design(rng: np.random.Generator, bars: str) -> Bars:
    """``bars``: homogeneous, general (any centre and inertia) or payload (general + mass at B)."""
    l1, l2 = rng.uniform(0.3, 2.0, 2).tolist()
    m1, m2 = rng.uniform(0.5, 5.0, 2).tolist()
    if bars == "homogeneous":
        return Bars(l1, l2, m1, m2, None, None, None, None, 0.0)
    c1, c2 = (rng.uniform(0.1, 1.0, 2) * (l1, l2)).tolist()
    j1, j2 = (rng.uniform(0.02, 0.2, 2) * (m1 * l1**2, m2 * l2**2)).tolist()
    payload = float(rng.uniform(0.1, 3.0)) if bars == "payload" else 0.0
    return Bars(l1, l2, m1, m2, c1, c2, j1, j2, payload)


#: The rate cases: a spin-up (platform at O's axis, no field), a spin-up with O off the axis in
#: a field, a spin-up on top of a constant acceleration, and a slow spin-up with the spin-up's
#: end inside the samples.
RATE_CASES: dict[str, tuple[Rate, float, tuple[float, float]]] = {
    "spin-up": (Rate(2.5, 1.0), 0.0, (0.0, 0.0)),
    "spin-up-offset-field": (Rate(-1.7, 0.6), 2.2, (1.3, -9.81)),
    "spin-up-plus-omega-dot": (Rate(1.2, 0.8, omega_dot=-0.4), 1.5, (0.0, -9.81)),
    "slow-spin-up": (Rate(0.9, 7.0), 3.0, (0.0, 0.0)),
}
BARS = ("homogeneous", "general", "payload")


def sample_times(rate: Rate, n: int) -> Array:
    """n times from before the spin-up to well after it (the rate law's three regimes)."""
    d = max(rate.duration, 1.0)
    return np.linspace(-0.3 * d, 1.4 * d, n)


def oracle_torques(d: Bars, rate: Rate, radius: float, gravity: tuple[float, float],
                   st: JointStates, t: Array) -> Array:
    """Pinocchio's (M1, M2), shape (2, n), the platform joint driven by W(t), W'(t)."""
    l1, l2, m1, m2, c1, c2, j1, j2, mp = d.full()
    return np.stack(pinocchio_torques(
        l1, l2, m1, m2, c1, c2, j1, j2, rate.w(t), rate.wd(t), radius, gravity[0], gravity[1],
        rate.theta(t), st.phi1, st.phi2, st.dphi1, st.dphi2, st.ddphi1, st.ddphi2, payload=mp))


# --------------------------------------------------------------------------------------------
# 1. Inverse dynamics against Pinocchio and SymPy
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("bars", BARS)
@pytest.mark.parametrize("case", list(RATE_CASES))
def test_spin_up_matches_pinocchio(case: str, bars: str, frame: str) -> None:
    """3 random designs x 40 random states at times across the spin-up, rule 1e-10 S.
    Measured: at most 6.5e-16 S (all cases, bars and frames)."""
    rate, radius, gravity = RATE_CASES[case]
    rng = np.random.default_rng(17 * list(RATE_CASES).index(case) + BARS.index(bars))
    t = sample_times(rate, 40)
    core, ref = [], []
    for _ in range(3):
        d = random_design(rng, bars)
        st = random_states(rng, t.size)
        r = inverse_dynamics(d.arm(), rate.platform(radius, gravity), st, t, frame=frame)
        core.append(np.stack([r.M1, r.M2]))
        ref.append(oracle_torques(d, rate, radius, gravity, st, t))
    rel = max_rel(np.stack(core), np.stack(ref))
    print(f"spin-up vs Pinocchio {case}/{bars}/{frame}: {rel:.2e}")
    assert rel <= PIN_REL_TOL


@pytest.mark.parametrize("frame", FRAMES)
def test_cycloidal_motion_on_a_spin_up_platform_matches_pinocchio(frame: str) -> None:
    """The paper's law (written out) while the platform spins up, the law's and the platform's
    time dependence together, rule 1e-10 S. Measured: 3.9e-16 S."""
    rate, radius, gravity = Rate(1.8, 2.0), 1.5, (0.0, -9.81)
    a1, a2, w0 = 1.0, 2.0, math.pi / 2  # one period: 4 s
    t = np.linspace(0.0, 4.0, 81)
    st = JointStates(*law_states(a1, a2, w0, t))
    d = Bars(1.1, 0.7, 3.0, 1.2, 0.4, 0.5, 0.35, 0.06, 0.8)
    r = inverse_dynamics(d.arm(), rate.platform(radius, gravity), Cycloidal(a1, a2, w0), t,
                         frame=frame)
    rel = max_rel(np.stack([r.M1, r.M2]), oracle_torques(d, rate, radius, gravity, st, t))
    print(f"law on spin-up vs Pinocchio ({frame}): {rel:.2e}")
    assert rel <= PIN_REL_TOL


@pytest.mark.parametrize("frame", FRAMES)
def test_spin_up_matches_the_sympy_oracle(frame: str) -> None:
    """``symbolic.derive("general")`` with W(t), W'(t) of the spin-up, 2 designs x 25 states
    per rate case, rule 1e-12 S. Measured: at most 3.3e-16 S."""
    eq = symbolic.derive("general")
    rng = np.random.default_rng(5)
    worst = 0.0
    for rate, radius, gravity in RATE_CASES.values():
        t = sample_times(rate, 25)
        for bars in ("general", "payload"):
            d = random_design(rng, bars)
            st = random_states(rng, t.size)
            r = inverse_dynamics(d.arm(), rate.platform(radius, gravity), st, t, frame=frame)
            l1, l2, m1, m2, c1, c2, j1, j2, mp = d.full()
            w, wd = rate.w(t), rate.wd(t)
            ref = np.array([symbolic.evaluate(eq, dict(
                phi1=st.phi1[k], phi2=st.phi2[k], dphi1=st.dphi1[k], dphi2=st.dphi2[k],
                ddphi1=st.ddphi1[k], ddphi2=st.ddphi2[k], W=w[k], dW=wd[k], R=radius,
                gx=gravity[0], gy=gravity[1], l1=l1, l2=l2, m1=m1, m2=m2, c1=c1, c2=c2, J1=j1,
                J2=j2, mp=mp)) for k in range(t.size)]).T
            worst = max(worst, max_rel(np.stack([r.M1, r.M2]), ref))
    print(f"spin-up vs SymPy ({frame}): {worst:.2e}")
    assert worst <= SYMPY_REL_TOL


def test_the_two_formulations_agree_on_a_spin_up_platform() -> None:
    """``rrplane.equivalence`` across the spin-up, O off the axis, in a field, with a payload:
    1e-13 of the largest torque. Measured: 4.4e-16."""
    arm = Arm(1.0, 0.8, 1.5, 1.0, payload=0.7)
    law = Cycloidal(1.0, -2.0, math.pi)
    t = np.linspace(-0.5, 3.0, 701)
    worst = 0.0
    for rate, radius, gravity in RATE_CASES.values():
        worst = max(worst, rrplane.equivalence(arm, rate.platform(radius, gravity), law,
                                               t).max_rel)
    print(f"spin-up: inertial vs platform frame {worst:.2e}")
    assert worst <= 1e-13


def test_spin_up_terms() -> None:
    """The Euler and origin terms carry W': zero before and after the spin-up, and on a platform
    at constant rate they vanish altogether; the terms add up to the torques."""
    arm = Arm(1.0, 0.8, 1.5, 1.0, payload=0.7)
    law = Cycloidal(1.0, -2.0, math.pi)
    t = np.linspace(-0.5, 3.0, 351)
    r = inverse_dynamics(arm, Platform.spin_up(2.0, 1.0, radius=1.0), law, t, frame="platform")
    assert r.terms is not None
    euler = r.terms["euler"]
    outside = (t <= 0.0) | (t >= 1.0)
    assert np.all(euler.M1[outside] == 0.0) and np.all(euler.M2[outside] == 0.0)
    assert np.max(np.abs(euler.M1[~outside])) > 0.1
    total = sum(v.M1 for v in r.terms.values())
    assert float(np.max(np.abs(total - r.M1))) <= 1e-12 * float(np.max(np.abs(r.M1)))


# --------------------------------------------------------------------------------------------
# 2. Energy: the motor work and the platform's work
# --------------------------------------------------------------------------------------------


def pinocchio_platform_torque(d: Bars, radius: float, rate: Rate, r: rrplane.SimulationResult,
                              m1: Array, m2: Array) -> Array:
    """The torque of the platform joint (Pinocchio's joint 0) at the simulated states, the
    platform's acceleration prescribed (tests/oracles/pinocchio_chain.py)."""
    return platform_joint_torque(*d.full()[:8], radius, d.payload, rate.w(r.t), rate.wd(r.t),
                                 rate.theta(r.t), r.phi1, r.phi2, r.dphi1, r.dphi2, m1, m2)


ENERGY_DESIGN = Bars(1.0, 0.8, 1.5, 1.0, 0.45, 0.5, 0.12, 0.06, 0.7)
ENERGY_RATE = Rate(2.0, 1.5)
ENERGY_RADIUS = 0.8


@pytest.mark.parametrize("driven", [False, True], ids=["free", "driven"])
def test_energy_changes_by_the_motor_and_platform_work(driven: bool) -> None:
    """E(t) - E(0) = work(t) + integral_0^t tau_p W dt on the spin-up platform (R = 0.8 m).

    3 s (the 1.5 s spin-up, then 1.5 s at the final rate), dopri5 rtol 1e-12, 3001 dense
    samples, cumulative Simpson rule. Free motion (work = 0) from a moving start, or driven by
    the feedforward of a law planned on this platform. Rule: the residual at every sample is
    within 1e-8 of the scale (largest |E - E0|, |platform work|, |motor work|); tau_p from
    Pinocchio and from dL/dt (integrated by parts, ``int W dL = [W L] - int W' L dt``) agree
    to the same rule. Measured residuals: 1.0e-10 free (limited by Simpson's rule: 1.4e-12
    with 12001 samples), 6.4e-12 driven; the two platform-work routes agree to 2.3e-10 and
    8.9e-12.
    """
    from scipy.integrate import cumulative_simpson

    d, rate, radius = ENERGY_DESIGN, ENERGY_RATE, ENERGY_RADIUS
    platform = rate.platform(radius)
    t = np.linspace(0.0, 3.0, 3001)
    law = Cycloidal(1.0, 2.0, 2 * math.pi / 3.0)
    if driven:
        planned = inverse_dynamics(d.arm(), platform, law, t)
        m1, m2 = planned.M1, planned.M2  # the torques the feedforward applies at t
        r = simulate(d.arm(), platform, Feedforward(law), t, rtol=1e-12, atol=1e-14)
    else:
        m1 = m2 = np.zeros_like(t)
        r = simulate(d.arm(), platform, None, t, q0=(0.3, -1.0), dq0=(0.5, -1.2), rtol=1e-12,
                     atol=1e-14)
        assert np.all(r.work == 0.0)
    w, wd = rate.w(t), rate.wd(t)
    state = (r.phi1, r.phi2, r.dphi1, r.dphi2)
    energy = inertial_energy(d, radius, w, *state)
    tau_p = pinocchio_platform_torque(d, radius, rate, r, m1, m2)
    platform_work = np.concatenate([[0.0], cumulative_simpson(tau_p * w, x=t)])
    big_l = angular_momentum(d, radius, w, *state)
    by_parts = w * big_l - w[0] * big_l[0] - np.concatenate(
        [[0.0], cumulative_simpson(wd * big_l, x=t)])
    change = energy - energy[0]
    scale = float(max(np.max(np.abs(change)), np.max(np.abs(platform_work)),
                      np.max(np.abs(r.work))))
    residual = float(np.max(np.abs(change - r.work - platform_work))) / scale
    routes = float(np.max(np.abs(platform_work - by_parts))) / scale
    print(f"energy balance ({'driven' if driven else 'free'}): scale {scale:.3f} J, motor work "
          f"{r.work[-1]:.4f} J, platform work {platform_work[-1]:.4f} J, residual "
          f"{residual:.2e}, Pinocchio vs dL/dt platform work {routes:.2e}")
    assert residual <= 1e-8
    assert routes <= 1e-8
    if driven:
        assert abs(r.work[-1]) > 0.1 * scale


def test_feedforward_on_a_spin_up_platform_follows_the_law() -> None:
    """Torques planned on the spin-up platform, applied to it: the arm follows the law to 1e-8
    rad (dopri5 rtol 1e-12), so forward and inverse dynamics use the same W(t), W'(t); the same
    torques applied to the platform at its final constant rate do not. Measured: 7e-13 rad."""
    arm = Arm(1.0, 0.8, 1.5, 1.0, payload=0.7)
    platform = Platform.spin_up(2.0, 1.5, radius=0.8, gravity=(0.0, -9.81))
    law = Cycloidal(1.0, 2.0, 2 * math.pi / 3.0)
    t = np.linspace(0.0, 3.0, 301)
    st = law.states(t)
    r = simulate(arm, platform, Feedforward(law), t, rtol=1e-12, atol=1e-14)
    err = float(max(np.max(np.abs(r.phi1 - st.phi1)), np.max(np.abs(r.phi2 - st.phi2))))
    off = simulate(arm, Platform(2.0, 0.8, (0.0, -9.81)), Feedforward(law, platform=platform),
                   t, rtol=1e-12, atol=1e-14)
    err_off = float(max(np.max(np.abs(off.phi1 - st.phi1)), np.max(np.abs(off.phi2 - st.phi2))))
    print(f"feedforward on spin-up: max angle error {err:.2e} rad (constant rate: {err_off:.2e})")
    assert err <= 1e-8
    assert err_off > 1e-2


@pytest.mark.parametrize("method", ["dopri5", "rk4"])
def test_rk4_and_batches_on_spin_up_platforms(method: str) -> None:
    """A batch of spin-up durations (array parameter) equals single calls, for both methods."""
    arm = Arm(1.0, 0.8, 1.5, 1.0)
    durations = np.array([0.5, 1.0, 2.0])
    law = Cycloidal(1.0, 2.0, 2 * math.pi / 3.0)
    t = np.linspace(0.0, 3.0, 301)
    batch = simulate(arm, Platform(2.0, 0.5, spin_duration=durations), Feedforward(law), t,
                     method=method)
    for k, dur in enumerate(durations):
        one = simulate(arm, Platform.spin_up(2.0, float(dur), radius=0.5), Feedforward(law), t,
                       method=method)
        np.testing.assert_allclose(batch.phi1[k], one.phi1, rtol=0, atol=1e-12)
        np.testing.assert_allclose(batch.dphi2[k], one.dphi2, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------------------------
# 3. Sweeps and validation
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", FRAMES)
def test_sweep_carries_the_spin_up(frame: str) -> None:
    """``rrplane.sweep`` over A1 on a spin-up platform: its peaks equal inverse_dynamics'."""
    arm = Arm(1.0, 0.8, 1.5, 1.0)
    platform = Platform.spin_up(2.0, 1.0, radius=0.8)
    t = np.linspace(0.0, 2.0, 201)
    ds = rrplane.sweep(arm, platform, Cycloidal(1.0, 2.0, math.pi), t, {"A1": [0.5, 1.0]},
                       frame=frame)
    for a1 in (0.5, 1.0):
        r = inverse_dynamics(arm, platform, Cycloidal(a1, 2.0, math.pi), t, frame=frame)
        at = ds.sel(A1=a1)
        assert float(at["M1_peak"]) == pytest.approx(float(np.max(np.abs(r.M1))), rel=1e-14)
        assert float(at["M2_peak"]) == pytest.approx(float(np.max(np.abs(r.M2))), rel=1e-14)


def test_spin_up_parameters() -> None:
    """spin_up sets omega (the final rate) and spin_duration; the rate starts at rest."""
    p = Platform.spin_up(3.0, 2.0, radius=1.5, gravity=(0.0, -9.81))
    assert float(p.omega) == 3.0 and float(p.spin_duration) == 2.0
    assert float(p.radius) == 1.5 and p.gravity == (0.0, -9.81)
    assert float(p.omega_dot) == 0.0 and float(p.central_mu) == 0.0


@pytest.mark.parametrize("duration", [0.0, -1.0, math.inf, math.nan])
def test_spin_up_duration_must_be_positive(duration: float) -> None:
    """A spin-up needs a positive, finite duration; the message names ``duration``."""
    with pytest.raises(ParameterError, match=r"^duration = "):
        Platform.spin_up(1.0, duration)


def test_spin_duration_must_not_be_negative() -> None:
    """``Platform(spin_duration=...)`` refuses negative and non-finite values by name."""
    with pytest.raises(ParameterError, match=r"^spin_duration = -1"):
        Platform(1.0, spin_duration=-1.0)
    with pytest.raises(ParameterError, match=r"^omega_dot = "):
        Platform(1.0, omega_dot=math.nan)
