"""Shapes, broadcasting, batches and the motion law, checked against independent arithmetic.

The motion law (1)-(2) and the station's constants come from tests/oracles. Reference: the
batch, thread-count, terms and equivalence tests use rrplane's own single calls, one thread and
its own two formulations as the reference; the physics is checked against the independent
oracles in tests/oracles.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import rrplane
from oracles.constants import EARTH_RADIUS, MU_EARTH, STATION_ALTITUDE
from oracles.motion import law_states
from rrplane import Arm, Cycloidal, JointStates, Platform

T = np.linspace(0.0, 1.0, 41)


def test_cycloidal_law_against_closed_form() -> None:
    # Eqs. (1)-(2) as tests/oracles writes them, independent of the core's evaluation.
    law = Cycloidal(np.array([1.0, -0.5]), 2.0, np.array([[2 * math.pi], [3.0]]))
    st = law.states(T)
    assert st.phi1.shape == (2, 2, T.size)
    w0 = np.array([[2 * math.pi], [3.0]])[..., None]
    a1 = np.array([1.0, -0.5])[None, :, None]
    phi1, _, dphi1, _, ddphi1, _ = law_states(a1, 2.0, w0, T)
    np.testing.assert_allclose(st.phi1, phi1, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(st.dphi1, dphi1, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(st.ddphi1, ddphi1, rtol=1e-14, atol=1e-14)
    angles, rates, acc = st
    assert angles.shape == (2, 2, 2, T.size)
    np.testing.assert_array_equal(rates[1], st.dphi2)
    assert float(Cycloidal(1, 2, 4.0).period) == pytest.approx(math.pi / 2)


def test_law_ends_at_its_amplitudes() -> None:
    law = Cycloidal(1.0, 2.0, 2 * math.pi)
    st = law.states([0.0, float(law.period)])
    np.testing.assert_allclose(st.phi1, [0.0, 1.0], atol=1e-15)
    np.testing.assert_allclose(st.phi2, [0.0, 2.0], atol=1e-15)
    np.testing.assert_allclose(st.dphi2, [0.0, 0.0], atol=1e-15)


def test_output_shape_is_batch_shape_plus_times() -> None:
    arm = Arm(np.linspace(0.5, 1.5, 3)[:, None], 1.0, np.linspace(1, 2, 4), 1.0)
    plat = Platform.rotating(np.array([0.5, 1.0, 2.0])[:, None, None])
    r = rrplane.inverse_dynamics(arm, plat, Cycloidal(1.0, 2.0, 2 * math.pi), T)
    assert r.M1.shape == (3, 3, 4, T.size)
    assert r.shape == r.M2.shape == (3, 3, 4, T.size)


def test_batch_equals_loop_of_single_calls() -> None:
    rng = np.random.default_rng(7)
    l1 = rng.uniform(0.2, 2.0, 5)
    m2 = rng.uniform(0.1, 3.0, 5)
    w = rng.uniform(-3, 3, 5)
    a2 = rng.uniform(-3, 3, 5)
    law = Cycloidal(1.0, a2, 5.0)
    for frame in ("inertial", "platform"):
        r = rrplane.inverse_dynamics(Arm(l1, 1.0, 1.0, m2), Platform.rotating(w), law, T,
                                     frame=frame)
        for i in range(5):
            s = rrplane.inverse_dynamics(
                Arm(l1[i], 1.0, 1.0, m2[i]), Platform.rotating(w[i]),
                Cycloidal(1.0, a2[i], 5.0), T, frame=frame,
            )
            np.testing.assert_array_equal(r.M1[i], s.M1)
            np.testing.assert_array_equal(r.M2[i], s.M2)


def test_joint_states_equal_the_law() -> None:
    law = Cycloidal(0.7, -1.2, 3.0)
    arm = Arm(1.0, 0.6, 2.0, 0.5)
    plat = Platform(omega=0.8, radius=2.0, gravity=(0.0, -9.81))
    a = rrplane.inverse_dynamics(arm, plat, law, T)
    b = rrplane.inverse_dynamics(arm, plat, law.states(T), T)
    np.testing.assert_array_equal(a.M1, b.M1)
    # States per design (S + t.shape) broadcast against a batch of arms.
    st = Cycloidal(np.array([0.7, 0.1]), -1.2, 3.0).states(T)
    arms = Arm(np.array([1.0, 2.0]), 0.6, 2.0, 0.5)
    c = rrplane.inverse_dynamics(arms, plat, st, T)
    d = rrplane.inverse_dynamics(arms, plat, Cycloidal(np.array([0.7, 0.1]), -1.2, 3.0), T)
    np.testing.assert_array_equal(c.M2, d.M2)


def test_terms_add_up_and_vanish_where_physics_says() -> None:
    law = Cycloidal(1.0, 2.0, 2 * math.pi)
    arm = Arm(1.0, 1.0, 1.0, 1.0)
    r = rrplane.inverse_dynamics(arm, Platform.rotating(1.5), law, T, frame="platform")
    assert set(r.terms) == set(rrplane.TERM_NAMES)
    total1 = sum(term.M1 for term in r.terms.values())
    np.testing.assert_allclose(total1, r.M1, rtol=0, atol=1e-13)
    # No field, no radius, constant rate: those terms are exactly zero.
    for name in ("gravity", "origin", "euler"):
        assert not np.any(r.terms[name].M1) and not np.any(r.terms[name].M2)
    # Transport torque is A12 W^2 sin(phi2 - phi1) on M2 with sign +, hand-computed.
    st = law.states(T)
    np.testing.assert_allclose(
        r.terms["transport"].M2, 0.5 * 1.5**2 * np.sin(st.phi2 - st.phi1), rtol=1e-13, atol=1e-15
    )
    assert rrplane.inverse_dynamics(arm, Platform.fixed(), law, T).terms is None


def test_station_constants() -> None:
    p = Platform.station(400e3)
    r = EARTH_RADIUS + STATION_ALTITUDE
    assert float(p.radius) == r
    assert float(p.omega) == pytest.approx(math.sqrt(MU_EARTH / r**3), rel=1e-15)
    assert float(p.gravity[0]) == pytest.approx(-MU_EARTH / r**2, rel=1e-15)
    assert p.kind == "station"
    # An array of altitudes gives a batch of stations.
    assert Platform.station(np.array([400e3, 35786e3])).shape == (2,)


def test_equivalence_is_measured() -> None:
    eq = rrplane.equivalence(Arm(1.0, 1.0, 1.0, 1.0), Platform.station(400e3),
                             Cycloidal(1.0, 2.0, 2 * math.pi), T)
    assert 0 <= eq.max_rel < 1e-14
    assert eq.torque_scale > 1.0


SCRIPT = """
import hashlib, numpy as np, rrplane
arm = rrplane.Arm(np.linspace(0.5, 2, 300), 1.0, 1.0, np.linspace(1, 2, 300))
r = rrplane.inverse_dynamics(arm, rrplane.Platform(omega=1.3, radius=2.0, gravity=(0.1, -9.8)),
                             rrplane.Cycloidal(1.0, 2.0, 6.0), np.linspace(0, 1, 777),
                             frame="platform")
print(hashlib.sha256(r.M1.tobytes() + r.M2.tobytes()).hexdigest())
"""


@pytest.mark.parametrize("threads", ["1", "2", "3"])
def test_results_do_not_depend_on_the_thread_count(threads: str) -> None:
    def run(k: str) -> str:
        env = {**os.environ, "RAYON_NUM_THREADS": k}
        return subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True,
                              text=True, check=True).stdout
    assert run(threads) == run("1")
    # The in-process pool argument gives the same bits.
    arm = Arm(np.linspace(0.5, 2, 50), 1.0, 1.0, 1.0)
    a = rrplane.inverse_dynamics(arm, Platform.rotating(1.0), Cycloidal(1, 2, 6.0), T, threads=1)
    b = rrplane.inverse_dynamics(arm, Platform.rotating(1.0), Cycloidal(1, 2, 6.0), T,
                                 threads=int(threads))
    np.testing.assert_array_equal(a.M1, b.M1)


def test_inputs_are_not_modified_and_results_are_arrays() -> None:
    l1 = np.array([1.0, 2.0])
    arm = Arm(l1, 1.0, 1.0, 1.0)
    r = rrplane.inverse_dynamics(arm, Platform.fixed(), JointStates(*[np.ones(3)] * 6),
                                 np.arange(3.0))
    assert isinstance(r.M1, np.ndarray) and r.M1.dtype == np.float64
    assert l1.flags.writeable and np.array_equal(l1, [1.0, 2.0])
