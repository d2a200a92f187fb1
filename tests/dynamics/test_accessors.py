"""The accessors ``mass_matrix``, ``bias_forces`` and ``energy`` (issue 14 item 2,
docs/theory.md §16.4) against independent references:

* Pinocchio's CRBA (mass matrix) and RNEA with zero joint acceleration (bias forces) on the
  chain of tests/oracles/pinocchio_chain.py (platform joint prescribed, hinge at R, field
  rotated per sample), mapped from Pinocchio's coordinates ``q = (phi1, phi2 - phi1)`` to the
  absolute angles: ``M_q = T' M T``, ``tau_q = T' h`` with ``T = [[1, 0], [1, 1]]``. Rule:
  ``1e-12`` of the largest entry on every prescribed platform kind except the station, where
  the chain's Earth-centred lever arms cost digits (``station_allowance``, as in
  tests/dynamics/test_pinocchio.py);
* the kinetic energy against the velocities of the bars' points (tests/oracles/energy.py), the
  Jacobi integral against the closed form (tests/oracles/closed_form.py) and its conservation
  in free motion, the potential against ``-sum m g . r`` from the kinematics' positions.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

import rrplane
from oracles import closed_form
from oracles.bars import Bars
from oracles.constants import EARTH_RADIUS, MU_EARTH
from oracles.energy import inertial_energy
from oracles.pinocchio_chain import _rz, build_model, station_allowance

BARS = Bars(1.1, 0.8, 2.0, 0.9, 0.45, 0.35, 0.25, 0.06, 0.3)
ARM = rrplane.Arm(**dict(zip(("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload"),
                                BARS.full(), strict=True)))
T = np.array([0.0, 0.4, 0.9, 1.3, 2.0, 2.7])
LAW = rrplane.Cycloidal(0.9, -1.7, 2.1, phi10=0.4, phi20=-0.8)
R_STATION = EARTH_RADIUS + 400e3


def platforms() -> dict[str, rrplane.Platform]:
    return {
        "fixed": rrplane.Platform.fixed(),
        "rotating": rrplane.Platform.rotating(0.8),
        "spin-up": rrplane.Platform.spin_up(1.2, 1.5, radius=0.4, gravity=(0.0, -9.81)),
        "general": rrplane.Platform(0.7, 1.3, (0.4, -9.81), omega_dot=-0.2),
        "station": rrplane.Platform.station(400e3),
    }


def rate(p: rrplane.Platform, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The platform's rate and its derivative, from its parameters (docs/theory.md §4.2)."""
    w0, wd, d = float(p.omega), float(p.omega_dot), float(p.spin_duration)
    if d > 0:
        tau = np.clip(t / d, 0.0, 1.0)
        s = np.where(t < d, tau - np.sin(2 * np.pi * tau) / (2 * np.pi), 1.0)
        ds = np.where(t < d, (1 - np.cos(2 * np.pi * tau)) / d, 0.0)
        return w0 * s + wd * t, w0 * ds + wd
    return w0 + wd * t, np.full_like(t, wd)


def pinocchio_reference(p: rrplane.Platform, states: rrplane.JointStates, t: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """CRBA's and RNEA's (a = 0 for the arm, W' for the platform) joint-space blocks."""
    l1, l2, m1, m2, c1, c2, j1, j2, mp = BARS.full()
    model = build_model(l1, l2, m1, m2, c1, c2, j1, j2, float(p.radius), payload=mp)
    data = model.createData()
    w, wd = rate(p, t)
    gx, gy = float(p.gravity[0]), float(p.gravity[1])
    mass, bias = np.empty((t.size, 2, 2)), np.empty((t.size, 2))
    for k in range(t.size):
        # The torques do not depend on the platform's angle (the field turns with it): any.
        theta = 0.3 + 0.1 * k
        model.gravity = pin.Motion(_rz(theta) @ np.array([gx, gy, 0.0]), np.zeros(3))
        p1, p2 = states.phi1[k], states.phi2[k]
        q = np.array([theta, p1, p2 - p1])
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        mass[k] = m[1:, 1:]
        v = np.array([w[k], states.dphi1[k], states.dphi2[k] - states.dphi1[k]])
        bias[k] = pin.rnea(model, data, q, v, np.array([wd[k], 0.0, 0.0]))[1:]
    return mass, bias


TQ = np.array([[1.0, 0.0], [1.0, 1.0]])  # phi = TQ q


@pytest.mark.parametrize("kind", ["fixed", "rotating", "spin-up", "general", "station"])
def test_mass_matrix_and_bias_forces_match_pinocchio(kind: str) -> None:
    p = platforms()[kind]
    states = LAW.states(T)
    mass = rrplane.mass_matrix(ARM, p, states.phi1, states.phi2)
    h = rrplane.bias_forces(ARM, p, states, T)
    assert mass.shape == (T.size, 2, 2) and h.shape == (T.size, 2)
    pin_mass, pin_bias = pinocchio_reference(p, states, T)
    mine_q = np.einsum("ji,tjk,kl->til", TQ, mass, TQ)
    scale_m = float(np.max(np.abs(pin_mass)))
    assert np.max(np.abs(mine_q - pin_mass)) <= 1e-12 * scale_m
    mine_tau = np.einsum("ji,tj->ti", TQ, h)  # (h1 + h2, h2) = (M1, M2) at zero acceleration
    scale_h = float(np.max(np.abs(pin_bias)))
    allowance = 0.0
    if kind == "station":
        allowance = station_allowance(float(p.omega), R_STATION, BARS.m1 + BARS.m2 + BARS.payload)
    assert np.max(np.abs(mine_tau - pin_bias)) <= 1e-12 * scale_h + allowance, (mine_tau,
                                                                               pin_bias)


def test_mass_matrix_is_the_torque_of_unit_accelerations() -> None:
    """A second, Pinocchio-free reading: M e_k = Q(phi'' = e_k) - Q(phi'' = 0) at zero rates
    on a fixed platform, from inverse_dynamics."""
    phi1, phi2 = np.array([0.3, -1.0, 2.2]), np.array([1.1, 0.4, -2.9])
    m = rrplane.mass_matrix(ARM, rrplane.Platform.fixed(), phi1, phi2)
    z, one = np.zeros(3), np.ones(3)
    for k, acc in enumerate([(one, z), (z, one)]):
        r = rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(),
                                     rrplane.JointStates(phi1, phi2, z, z, *acc), np.arange(3.0))
        q = np.stack([r.M1 - r.M2, r.M2], axis=-1)
        np.testing.assert_allclose(m[:, :, k], q, rtol=1e-14, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(m) > 0)


def test_mass_matrix_shapes_broadcast() -> None:
    arm = rrplane.Arm(np.array([1.0, 1.5]), 0.8, 1.0, 0.5)
    m = rrplane.mass_matrix(arm, rrplane.Platform.fixed(), 0.2, np.array([0.0, 0.5, 1.0]))
    assert m.shape == (2, 3, 2, 2)
    one = rrplane.mass_matrix(rrplane.Arm(1.5, 0.8, 1.0, 0.5), rrplane.Platform.fixed(), 0.2, 0.5)
    assert one.shape == (2, 2)
    np.testing.assert_array_equal(m[1, 1], one)
    np.testing.assert_array_equal(m[..., 0, 1], m[..., 1, 0])


@pytest.mark.parametrize("kind", ["fixed", "rotating", "spin-up", "general", "station"])
def test_energies_match_the_references(kind: str) -> None:
    p = platforms()[kind]
    states = LAW.states(T)
    e = rrplane.energy(ARM, p, LAW, T)
    w, _ = rate(p, T)
    kin = inertial_energy(BARS, float(p.radius), w, states.phi1, states.phi2, states.dphi1,
                          states.dphi2)
    np.testing.assert_allclose(e.kinetic, kin, rtol=1e-12)
    # Potential: -sum m g . r over the bars' centres and the payload, from the kinematics.
    kin_pts = rrplane.kinematics(ARM, p, LAW, T)
    g = (float(p.gravity[0]), float(p.gravity[1]))
    l1, l2, m1, m2, *_ = BARS.full()
    pot = -sum(m * (g[0] * pt.x + g[1] * pt.y)
               for m, pt in ((m1, kin_pts.C1), (m2, kin_pts.C2), (BARS.payload, kin_pts.B)))
    scale = float(np.max(np.abs(pot))) or 1.0
    assert np.max(np.abs(e.potential - pot)) <= 1e-12 * scale
    h = closed_form.jacobi(BARS.coefficients(), w, float(p.radius), g[0], g[1], states.phi1,
                           states.phi2, states.dphi1, states.dphi2)
    np.testing.assert_allclose(e.jacobi, h, rtol=1e-12, atol=1e-12 * float(np.max(np.abs(h))))


def test_jacobi_integral_is_kept_in_free_motion_of_a_simulation() -> None:
    p = rrplane.Platform(0.9, 0.6, (0.5, -3.0))
    r = rrplane.simulate(ARM, p, None, np.linspace(0.0, 4.0, 81), q0=(0.3, 1.2),
                         dq0=(0.5, -1.0), rtol=1e-12, atol=1e-12)
    e = rrplane.energy(ARM, p, r)
    scale = float(np.max(np.abs(e.kinetic)))
    assert np.ptp(e.jacobi) < 1e-9 * scale
    assert np.ptp(e.kinetic) > 1e-3 * scale  # not a vacuous check: the energies exchange


def test_station_kinetic_energy_includes_the_orbit() -> None:
    """At rest on the station the arm moves with the orbit: T = m (W R)^2/2 + W^2 J_C/2 to
    first order, with v = W R the orbital speed (7.7 km/s at 400 km)."""
    p = rrplane.Platform.station(400e3)
    z = np.zeros(1)
    e = rrplane.energy(ARM, p, rrplane.JointStates(z, z, z, z, z, z), np.zeros(1))
    w = math.sqrt(MU_EARTH / R_STATION**3)
    mass = BARS.m1 + BARS.m2 + BARS.payload
    assert abs(e.kinetic[0] - 0.5 * mass * (w * R_STATION) ** 2) < 1e-6 * e.kinetic[0]


def test_mass_matrix_includes_the_rotors_of_the_drives() -> None:
    """With drives the mass matrix gains the rotors' constant M_r of docs/theory.md §15.2, by
    hand here: rotor 1 on the platform turns n1 phi1; rotor 2, on OA, turns
    phi1 + n2 (phi2 - phi1)."""
    n1, n2, j1, j2 = 50.0, 30.0, 1e-4, 5e-5
    drives = (rrplane.Drive(gear=n1, rotor_inertia=j1, efficiency=0.9, viscous=0.01),
              rrplane.Drive(gear=n2, rotor_inertia=j2, coulomb=0.02))
    arm = rrplane.Arm(1.0, 0.8, 1.2, 0.9, drives=drives)
    bare = rrplane.Arm(1.0, 0.8, 1.2, 0.9)
    platform = rrplane.Platform(0.7, 0.5, (0.0, -9.81), omega_dot=0.2)
    phi1, phi2 = np.array([0.3, 1.0, -2.0]), np.array([1.2, 0.1, 0.5])
    b = 1.0 - n2
    rotors = np.array([[j1 * n1 ** 2 + j2 * b ** 2, j2 * n2 * b], [j2 * n2 * b, j2 * n2 ** 2]])
    m = rrplane.mass_matrix(arm, platform, phi1, phi2)
    np.testing.assert_allclose(m, rrplane.mass_matrix(bare, platform, phi1, phi2) + rotors,
                               rtol=1e-13, atol=1e-15)
    assert rrplane.mass_matrix(arm, platform, 0.3, 1.2).shape == (2, 2)
    with pytest.raises(rrplane.ParameterError, match="drive"):
        rrplane.bias_forces(arm, platform, rrplane.Cycloidal(1.0, 1.0, 1.0), np.array([0.1]))
