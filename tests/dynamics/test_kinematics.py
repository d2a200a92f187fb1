"""rrplane.kinematics: positions, velocities and accelerations of A, B, C1, C2 and the
platform angle, in the platform and the inertial frame.

References: Pinocchio's forward kinematics of the independent chain (tests/oracles/
pinocchio_chain.py), the platform angle by numerical quadrature of the rate law written out in
tests/oracles/motion.py, and finite differences of the positions along the motion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import rrplane
from oracles.motion import Rate
from oracles.pinocchio_chain import pinocchio_points
from rrplane import Arm, Cycloidal, JointStates, ParameterError, Platform

FIELDS = ("x", "y", "vx", "vy", "ax", "ay")
RATES = {
    "fixed": Rate(0.0),
    "rotating": Rate(1.3),
    "spin-up": Rate(2.0, duration=0.6),
    "accelerating": Rate(0.4, omega_dot=0.9),
}


def compare(k: rrplane.Kinematics, ref: dict[str, np.ndarray], j: int) -> float:
    worst = 0.0
    for name in ("A", "B", "C1", "C2"):
        got = np.array([getattr(k.point(name), f)[j] for f in FIELDS])
        scale = max(1.0, float(np.max(np.abs(ref[name]))))
        worst = max(worst, float(np.max(np.abs(got - ref[name]))) / scale)
    return worst


@pytest.mark.parametrize("kind", sorted(RATES))
@pytest.mark.parametrize("radius", [0.0, 1.7])
def test_against_pinocchio_in_both_frames(kind: str, radius: float) -> None:
    rate = RATES[kind]
    arm = Arm(1.1, 0.7, 2.0, 1.5, c1=0.4, c2=0.5, J1=0.3, J2=0.05, payload=0.2)
    platform = rate.platform(radius=radius)
    law = Cycloidal(1.0, -2.0, 5.0)
    t = np.linspace(-0.1, 1.4, 23)
    x = law.states(t)
    inertial = rrplane.kinematics(arm, platform, law, t, axes="inertial")
    relative = rrplane.kinematics(arm, platform, law, t, axes="platform")
    assert inertial.axes == "inertial" and relative.axes == "platform"
    for j, tj in enumerate(t):
        # the platform angle: the integral of the rate, by quadrature
        theta = quad(lambda s: float(rate.w(np.array(s))), 0.0, tj, epsabs=1e-13,
                     epsrel=1e-13, points=[rate.duration] if rate.duration else None)[0]
        assert inertial.theta[j] == pytest.approx(theta, abs=1e-12)
        assert relative.theta[j] == inertial.theta[j]
        states = (x.phi1[j], x.phi2[j], x.dphi1[j], x.dphi2[j], x.ddphi1[j], x.ddphi2[j])
        ref = pinocchio_points(arm.l1, arm.l2, arm.c1, arm.c2, radius, theta,
                               float(rate.w(np.array(tj))), float(rate.wd(np.array(tj))),
                               *states)
        assert compare(inertial, ref, j) < 1e-13
        ref = pinocchio_points(arm.l1, arm.l2, arm.c1, arm.c2, 0.0, 0.0, 0.0, 0.0, *states)
        assert compare(relative, ref, j) < 1e-13


@settings(max_examples=25, deadline=None)
@given(phi=st.lists(st.floats(-4, 4), min_size=6, max_size=6),
       omega=st.floats(-3, 3), radius=st.floats(0, 5), l1=st.floats(0.1, 3),
       l2=st.floats(0.1, 3))
def test_random_states_against_pinocchio(phi, omega, radius, l1, l2) -> None:
    arm = Arm(l1, l2, 1.0, 1.0)
    states = JointStates(*(np.array([v]) for v in phi))
    t = np.array([0.37])
    k = rrplane.kinematics(arm, Platform(omega, radius), states, t, axes="inertial")
    ref = pinocchio_points(l1, l2, l1 / 2, l2 / 2, radius, omega * 0.37, omega, 0.0, *phi)
    assert compare(k, ref, 0) < 1e-12


def test_velocities_are_derivatives_of_positions_and_batches_broadcast() -> None:
    arm = Arm(np.array([1.0, 1.4]), 0.9, 1.0, 1.0)
    platform = Platform.spin_up(1.5, 0.8, radius=0.6)
    law = Cycloidal(np.array([[1.0], [2.0], [-0.5]]), 2.0, 2 * math.pi)
    t = np.linspace(0.0, 1.0, 4001)
    k = rrplane.kinematics(arm, platform, law, t, axes="inertial")
    assert k.B.x.shape == (3, 2, t.size) and k.theta.shape == (3, 2, t.size)
    h = t[1] - t[0]
    for p in ("A", "B", "C2"):
        pt = k.point(p)
        for pos, vel, acc in ((pt.x, pt.vx, pt.ax), (pt.y, pt.vy, pt.ay)):
            dv = (pos[..., 2:] - pos[..., :-2]) / (2 * h)
            da = (vel[..., 2:] - vel[..., :-2]) / (2 * h)
            assert np.max(np.abs(dv - vel[..., 1:-1])) < 2e-5 * np.max(np.abs(vel))
            assert np.max(np.abs(da - acc[..., 1:-1])) < 2e-4 * np.max(np.abs(acc))
    # the tip is l2 from A, A is l1 from O = R (cos theta, sin theta)
    ox, oy = 0.6 * np.cos(k.theta), 0.6 * np.sin(k.theta)
    np.testing.assert_allclose(np.hypot(k.A.x - ox, k.A.y - oy),
                               np.broadcast_to(np.array([1.0, 1.4])[:, None], (3, 2, t.size)),
                               rtol=1e-14)
    np.testing.assert_allclose(np.hypot(k.B.x - k.A.x, k.B.y - k.A.y), 0.9, rtol=1e-14)
    assert k.B.position.shape == (3, 2, t.size, 2)


def test_bad_input() -> None:
    arm, law, t = Arm(1.0, 1.0, 1.0, 1.0), Cycloidal(1.0, 2.0, 6.0), np.linspace(0, 1, 5)
    with pytest.raises(ParameterError, match="axes"):
        rrplane.kinematics(arm, Platform.fixed(), law, t, axes="body")
    with pytest.raises(ParameterError, match="point"):
        rrplane.kinematics(arm, Platform.fixed(), law, t).point("D")
    with pytest.raises(ParameterError, match="t"):
        rrplane.kinematics(arm, Platform.fixed(), law, t[::-1])
    with pytest.raises(ParameterError, match="arm"):
        rrplane.kinematics("arm", Platform.fixed(), law, t)  # type: ignore[arg-type]
