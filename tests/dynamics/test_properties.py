"""Property tests over random parameters (hypothesis): identities the physics guarantees.

Reference: rrplane's own calls (the other frame, the unscaled arm, single calls) are the
reference of each identity; the physics is checked against the independent oracles in tests/oracles.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import rrplane
from rrplane import Arm, JointStates, Platform

pos = st.floats(0.05, 5.0)
ang = st.floats(-10.0, 10.0)
rate = st.floats(-20.0, 20.0)
acc = st.floats(-200.0, 200.0)
sym = st.floats(-5.0, 5.0)


@st.composite
def arms(draw: st.DrawFn) -> Arm:
    l1, l2, m1, m2 = draw(pos), draw(pos), draw(pos), draw(pos)
    if draw(st.booleans()):
        return Arm(l1, l2, m1, m2)
    c1 = draw(st.floats(0.05, 1.0)) * l1
    c2 = draw(st.floats(0.05, 1.0)) * l2
    return Arm(l1, l2, m1, m2, c1=c1, c2=c2, J1=draw(st.floats(0, 2)), J2=draw(st.floats(0, 2)))


@st.composite
def platforms(draw: st.DrawFn) -> Platform:
    return Platform(
        omega=draw(sym), radius=draw(st.floats(0, 10)),
        gravity=(draw(st.floats(-10, 10)), draw(st.floats(-10, 10))), omega_dot=draw(sym),
    )


@st.composite
def states(draw: st.DrawFn, n: int = 8) -> JointStates:
    cols = [np.array(draw(st.lists(s, min_size=n, max_size=n))) for s in (ang, ang, rate, rate,
                                                                          acc, acc)]
    return JointStates(*cols)


T = np.linspace(0.0, 2.0, 8)


def scale(*arrays: np.ndarray) -> float:
    return max(1.0, *(float(np.max(np.abs(a))) for a in arrays))


@settings(max_examples=200, deadline=None)
@given(arms(), platforms(), states())
def test_both_frames_agree(arm: Arm, platform: Platform, x: JointStates) -> None:
    a = rrplane.inverse_dynamics(arm, platform, x, T, frame="inertial")
    b = rrplane.inverse_dynamics(arm, platform, x, T, frame="platform")
    tol = 1e-13 * scale(a.M1, a.M2, *(v.M1 for v in b.terms.values()))
    assert np.max(np.abs(a.M1 - b.M1)) <= tol
    assert np.max(np.abs(a.M2 - b.M2)) <= tol


@settings(max_examples=100, deadline=None)
@given(pos, pos, pos, pos, st.floats(0.1, 10.0), platforms(), states())
def test_torques_scale_linearly_with_both_masses(
    l1: float, l2: float, m1: float, m2: float, k: float, platform: Platform, x: JointStates
) -> None:
    a = rrplane.inverse_dynamics(Arm(l1, l2, m1, m2), platform, x, T)
    b = rrplane.inverse_dynamics(Arm(l1, l2, k * m1, k * m2), platform, x, T)
    tol = 1e-13 * k * scale(a.M1, a.M2)
    assert np.max(np.abs(b.M1 - k * a.M1)) <= tol
    assert np.max(np.abs(b.M2 - k * a.M2)) <= tol


@settings(max_examples=100, deadline=None)
@given(arms(), st.lists(ang, min_size=8, max_size=8), st.lists(ang, min_size=8, max_size=8))
def test_fixed_platform_at_rest_needs_zero_torque(arm: Arm, p1: list, p2: list) -> None:
    z = np.zeros(8)
    r = rrplane.inverse_dynamics(arm, Platform.fixed(), JointStates(p1, p2, z, z, z, z), T)
    assert not np.any(r.M1) and not np.any(r.M2)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(pos, pos, sym, st.floats(0, 10)), min_size=1, max_size=6), states())
def test_batch_equals_loop_of_single_calls(rows: list, x: JointStates) -> None:
    l1, m2, w, r = (np.array(c) for c in zip(*rows))
    arm = Arm(l1, 1.0, 1.0, m2)
    plat = Platform(omega=w, radius=r, gravity=(0.0, -9.81))
    batch = rrplane.inverse_dynamics(arm, plat, x, T, frame="platform")
    for i in range(len(rows)):
        one = rrplane.inverse_dynamics(
            Arm(l1[i], 1.0, 1.0, m2[i]), Platform(omega=w[i], radius=r[i], gravity=(0.0, -9.81)),
            x, T, frame="platform",
        )
        np.testing.assert_array_equal(batch.M1[i], one.M1)
        np.testing.assert_array_equal(batch.terms["coriolis"].M2[i], one.terms["coriolis"].M2)
