"""rrplane.inverse_dynamics against an independent Pinocchio RNEA oracle.

The oracle (``tests/oracles/pinocchio_chain.py``) models the arm as a chain of three revolute-Z
joints: the platform itself (angle theta, prescribed rate W and acceleration W'), the hinge O at
R along the platform's x axis, and the hinge A. It is first checked against hand calculations
that use neither rrplane nor the spec's closed forms, then compared with both of rrplane's
formulations (``frame="inertial"`` and ``frame="platform"``).

Tolerance rule. A case is one platform kind x bar kind x frame, evaluated on 200 random samples
(4 random designs x 50 random joint states). With S the largest |M1| or |M2| that Pinocchio gives
on the case's sample set:

    max over the samples of |M_rrplane - M_pinocchio| (M1 and M2 alike) <= 1e-10 S

Station cases add the rounding Pinocchio itself incurs with Earth-centred lever arms (R ~ 7e6 m),
an absolute allowance 2 eps v^2 (m1 + m2) with v = W R the orbital speed; see
``_station_allowance`` for its derivation and the measured figures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

import rrplane
from oracles.constants import EARTH_RADIUS, FRAMES, GEO_ALTITUDE, MU_EARTH, STATION_ALTITUDE
from oracles.constants import PIN_REL_TOL as REL_TOL
from oracles.motion import law_states
from oracles.pinocchio_chain import pinocchio_torques, station_allowance, station_platform

N_DESIGNS: int = 4
"""Random designs (arm and platform) per case, evaluated in one batched call (S = (4,))."""

N_STATES: int = 50
"""Random joint states per design (N_DESIGNS * N_STATES = 200 samples per case)."""

ALTITUDES: dict[str, float] = {"station_400km": STATION_ALTITUDE, "station_geo": GEO_ALTITUDE}
"""Station cases: the paper's 400 km orbit and, as the higher orbit, the geostationary one."""

CASES = ("fixed", "rotating", "general", "accelerating", *ALTITUDES)
BARS = ("homogeneous", "general")


# ------------------------------------------------------------------------------------------------
# The oracle against hand calculations (no rrplane, no closed forms from the spec).
# ------------------------------------------------------------------------------------------------


def _oracle(
    *,
    l1: float = 1.0,
    l2: float = 0.8,
    m1: float = 2.0,
    m2: float = 1.5,
    c1: float | None = None,
    c2: float | None = None,
    j1: float | None = None,
    j2: float | None = None,
    omega: float = 0.0,
    omega_dot: float = 0.0,
    radius: float = 0.0,
    gravity: tuple[float, float] = (0.0, 0.0),
    theta: np.ndarray | float = 0.0,
    phi1: np.ndarray | float = 0.0,
    phi2: np.ndarray | float = 0.0,
    dphi1: np.ndarray | float = 0.0,
    dphi2: np.ndarray | float = 0.0,
    ddphi1: np.ndarray | float = 0.0,
    ddphi2: np.ndarray | float = 0.0,
    payload: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """Keyword front end to ``pinocchio_torques`` for the hand checks."""
    design = (l1, l2, m1, m2, c1, c2, j1, j2)
    plat = (omega, omega_dot, radius, gravity[0], gravity[1], theta)
    states = (phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)
    return pinocchio_torques(*design, *plat, *states, payload=payload)


ANGLES = np.linspace(-math.pi, math.pi, 13)


def test_oracle_single_bar_static_in_gravity() -> None:
    """Bar OA alone (AB massless) held still under g = (0, -g): M1 = m1 c1 g cos(phi1), M2 = 0.

    The weight m1 g acts downwards at the centre (c1 cos phi1, c1 sin phi1); the motor balances
    its moment about O, m1 g c1 cos phi1 (counter-clockwise positive).
    """
    g, m1, c1 = 9.81, 2.0, 0.4
    m1_torque, m2_torque = _oracle(
        m1=m1, c1=c1, j1=0.1, m2=0.0, j2=0.0, gravity=(0.0, -g), phi1=ANGLES, phi2=0.3 * ANGLES
    )
    np.testing.assert_allclose(m1_torque, m1 * g * c1 * np.cos(ANGLES), rtol=0, atol=1e-13)
    np.testing.assert_allclose(m2_torque, 0.0, rtol=0, atol=1e-13)


def test_oracle_static_arm_without_field_needs_no_torque() -> None:
    """A fixed platform, no field, the arm at rest in any pose: both motor torques vanish."""
    phi1, phi2 = np.meshgrid(ANGLES, ANGLES)
    m1_torque, m2_torque = _oracle(c1=0.3, j1=0.2, phi1=phi1, phi2=phi2)
    assert np.max(np.abs(m1_torque)) < 1e-15
    assert np.max(np.abs(m2_torque)) < 1e-15


def test_oracle_two_bars_static_in_gravity_with_payload() -> None:
    """Both bars and a point payload P at B held still under g = (0, -g).

    Moment about A of AB's weight and the payload: M2 = g (m2 c2 + P l2) cos phi2. Moment about O
    of everything: M1 = g ((m1 c1 + (m2 + P) l1) cos phi1 + (m2 c2 + P l2) cos phi2).
    """
    g, l1, l2, m1, m2, c1, c2, p = 9.81, 1.2, 0.9, 2.0, 1.5, 0.5, 0.3, 0.7
    phi1, phi2 = np.meshgrid(ANGLES, ANGLES + 0.1)
    m1_torque, m2_torque = _oracle(
        l1=l1, l2=l2, m1=m1, m2=m2, c1=c1, c2=c2, j1=0.3, j2=0.05, gravity=(0.0, -g),
        phi1=phi1, phi2=phi2, payload=p,
    )  # fmt: skip
    expected_m2 = g * (m2 * c2 + p * l2) * np.cos(phi2)
    expected_m1 = g * ((m1 * c1 + (m2 + p) * l1) * np.cos(phi1) + (m2 * c2 + p * l2) * np.cos(phi2))
    np.testing.assert_allclose(m2_torque, expected_m2, rtol=0, atol=1e-13)
    np.testing.assert_allclose(m1_torque, expected_m1, rtol=0, atol=1e-13)


def test_oracle_field_is_fixed_in_the_platform_frame() -> None:
    """A static pose under a platform-frame field needs the same torques at any platform angle."""
    reference = _oracle(gravity=(3.0, -9.81), phi1=0.7, phi2=-1.1, c1=0.45, j1=0.2)
    rotated = _oracle(gravity=(3.0, -9.81), phi1=0.7, phi2=-1.1, c1=0.45, j1=0.2, theta=ANGLES)
    np.testing.assert_allclose(rotated[0], reference[0], rtol=1e-14, atol=0)
    np.testing.assert_allclose(rotated[1], reference[1], rtol=1e-14, atol=0)


def test_oracle_single_bar_angular_acceleration() -> None:
    """Bar OA alone on a fixed platform, no field: M1 = (J1 + m1 c1^2) phi1'' at any pose and rate.

    Steady spinning needs no torque (the centripetal force passes through O).
    """
    m1, c1, j1 = 2.0, 0.4, 0.1
    ddphi1 = np.linspace(-5.0, 5.0, 13)
    m1_torque, m2_torque = _oracle(
        m1=m1, c1=c1, j1=j1, m2=0.0, j2=0.0, phi1=ANGLES, phi2=ANGLES, dphi1=3.0, dphi2=3.0,
        ddphi1=ddphi1, ddphi2=ddphi1,
    )  # fmt: skip
    np.testing.assert_allclose(m1_torque, (j1 + m1 * c1**2) * ddphi1, rtol=0, atol=1e-13)
    np.testing.assert_allclose(m2_torque, 0.0, rtol=0, atol=1e-13)


def test_oracle_bar_locked_on_a_rotating_platform() -> None:
    """Bar OA alone, locked to a platform turning about an axis at distance R from O, no field.

    The centre C is at r = (R + c cos phi, c sin phi) from the axis (platform frame). At rate W
    and angular acceleration W' it accelerates by a = -W^2 r + W' (-r_y, r_x); the torque about O
    is J W' + (c cos phi, c sin phi) x m a = W' (J + m c^2) + m c R (W^2 sin phi + W' cos phi).
    """
    m1, c1, j1, radius, w, wd = 2.0, 0.4, 0.1, 1.7, 1.3, -0.6
    m1_torque, m2_torque = _oracle(
        m1=m1, c1=c1, j1=j1, m2=0.0, j2=0.0, omega=w, omega_dot=wd, radius=radius,
        theta=ANGLES[::-1], phi1=ANGLES, phi2=ANGLES,
    )  # fmt: skip
    centripetal = m1 * c1 * radius * (w**2 * np.sin(ANGLES) + wd * np.cos(ANGLES))
    np.testing.assert_allclose(m1_torque, wd * (j1 + m1 * c1**2) + centripetal, rtol=0, atol=1e-13)
    np.testing.assert_allclose(m2_torque, 0.0, rtol=0, atol=1e-13)


def test_oracle_locked_arm_on_the_station_is_weightless() -> None:
    """Bar OA alone, locked to the station at 400 km (field g_h = W^2 R toward the Earth).

    In the frame falling with O, the field and the acceleration of O cancel; the bar turns at the
    constant rate W about the fixed axis through O, so no torque is needed. Pinocchio computes
    this with Earth-centred lever arms, cancelling parts of size m v^2 (v = W R): the residue is
    of order eps m v^2 (~3e-8 N m), against cancelling torques m c R W^2 ~ 7 N m.
    """
    station = station_platform(400e3)
    m1 = 2.0
    m1_torque, _ = _oracle(
        m1=m1, c1=0.4, j1=0.1, m2=0.0, j2=0.0, omega=station.omega, radius=station.radius,
        gravity=(station.gx, station.gy), theta=ANGLES, phi1=ANGLES, phi2=ANGLES,
    )  # fmt: skip
    assert np.max(np.abs(m1_torque)) < station_allowance(station.omega, station.radius, m1)


# ------------------------------------------------------------------------------------------------
# rrplane against the oracle at random states.
# ------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Designs:
    """N_DESIGNS arms and platforms as arrays of shape (N_DESIGNS,); None: homogeneous bar."""

    l1: np.ndarray
    l2: np.ndarray
    m1: np.ndarray
    m2: np.ndarray
    c1: np.ndarray | None
    c2: np.ndarray | None
    j1: np.ndarray | None
    j2: np.ndarray | None
    omega: np.ndarray
    omega_dot: np.ndarray
    radius: np.ndarray
    gx: np.ndarray
    gy: np.ndarray

    def arm(self, k: int | slice = slice(None)) -> rrplane.Arm:
        """The rrplane arm(s): all designs (batch) or the k-th (scalars)."""

        def pick(x: np.ndarray | None) -> np.ndarray | float | None:
            return None if x is None else x[k]

        return rrplane.Arm(
            pick(self.l1), pick(self.l2), pick(self.m1), pick(self.m2),
            c1=pick(self.c1), c2=pick(self.c2), J1=pick(self.j1), J2=pick(self.j2),
        )  # fmt: skip


def _random_designs(rng: np.random.Generator, case: str, bars: str) -> Designs:
    """Lengths in [0.2, 2] m, masses in [0.1, 5] kg; general bars: c in [0.05, 0.95] l and
    J in [0, 0.5] kg m^2; rates in [-3, 3] rad/s, W' in [-2, 2] rad/s^2, R in [0, 5] m, field
    components in [-10, 10] m/s^2; station cases take the station's W, R and field."""
    n = N_DESIGNS
    l1, l2 = rng.uniform(0.2, 2.0, (2, n))
    m1, m2 = rng.uniform(0.1, 5.0, (2, n))
    c1 = c2 = j1 = j2 = None
    if bars == "general":
        c1, c2 = rng.uniform(0.05, 0.95, (2, n)) * (l1, l2)
        j1, j2 = rng.uniform(0.0, 0.5, (2, n))
    zero = np.zeros(n)
    omega, omega_dot, radius, gx, gy = zero, zero, zero, zero, zero
    if case in ("rotating", "general", "accelerating"):
        omega = rng.uniform(-3.0, 3.0, n)
    if case in ("general", "accelerating"):
        radius = rng.uniform(0.0, 5.0, n)
        gx, gy = rng.uniform(-10.0, 10.0, (2, n))
    if case == "accelerating":
        omega_dot = rng.uniform(-2.0, 2.0, n)
    if case in ALTITUDES:
        s = station_platform(ALTITUDES[case])
        omega, radius, gx = zero + s.omega, zero + s.radius, zero + s.gx
    return Designs(l1, l2, m1, m2, c1, c2, j1, j2, omega, omega_dot, radius, gx, gy)


def _rrplane_platform(case: str, d: Designs, k: int | slice = slice(None)) -> rrplane.Platform:
    """The rrplane platform(s) of a case, through the constructor a user would call."""
    if case == "fixed":
        return rrplane.Platform.fixed()
    if case == "rotating":
        return rrplane.Platform.rotating(d.omega[k])
    if case in ALTITUDES:
        return rrplane.Platform.station(ALTITUDES[case])
    return rrplane.Platform(
        omega=d.omega[k], radius=d.radius[k], gravity=(d.gx[k], d.gy[k]), omega_dot=d.omega_dot[k]
    )


@dataclass(frozen=True)
class Samples:
    """Random joint states, shape (N_DESIGNS, N_STATES), the times and the platform angles."""

    t: np.ndarray
    theta: np.ndarray
    states: tuple[np.ndarray, ...]
    """phi1, phi2, dphi1, dphi2, ddphi1, ddphi2."""


def _random_samples(rng: np.random.Generator) -> Samples:
    """Angles in [-pi, pi], rates in [-3, 3] rad/s, accelerations in [-5, 5] rad/s^2."""
    shape = (N_DESIGNS, N_STATES)
    phi = rng.uniform(-math.pi, math.pi, (2, *shape))
    dphi = rng.uniform(-3.0, 3.0, (2, *shape))
    ddphi = rng.uniform(-5.0, 5.0, (2, *shape))
    # The torques do not depend on the platform angle (the field turns with the platform); a random
    # theta exercises the oracle's rotation of the field into Pinocchio's inertial gravity.
    theta = rng.uniform(-math.pi, math.pi, shape)
    return Samples(np.linspace(0.0, 1.0, N_STATES), theta, (*phi, *dphi, *ddphi))


def _oracle_torques(d: Designs, s: Samples) -> np.ndarray:
    """Pinocchio's (M1, M2), shape (2, N_DESIGNS, N_STATES); W = omega + omega_dot t."""

    def col(x: np.ndarray | None) -> np.ndarray | None:
        return None if x is None else x[:, None]

    w = d.omega[:, None] + d.omega_dot[:, None] * s.t
    design = [col(x) for x in (d.l1, d.l2, d.m1, d.m2, d.c1, d.c2, d.j1, d.j2)]
    plat = (w, col(d.omega_dot), col(d.radius), col(d.gx), col(d.gy), s.theta)
    return np.stack(pinocchio_torques(*design, *plat, *s.states))


def _station_allowance(case: str, d: Designs) -> float:
    """Absolute error (N m) that Pinocchio's Earth-centred kinematics may add on a station case.

    In the oracle's chain the bars move at the orbital speed v = W R (7.7 km/s at 400 km, 3.1 km/s
    at GEO), and RNEA's spatial cross products cancel terms of size m v^2 (3e8 J for 5 kg at
    400 km) down to torques of order 100 N m. The oracle's own error is therefore c eps v^2 m,
    m = m1 + m2 (an absolute error: about 3.5e-8 N m at 400 km, 7.5e-9 N m at GEO). Measured
    against a 40-digit evaluation of the spec's closed form at the same states, c stayed below
    0.91 over 20000 random samples at 400 km and at GEO (lengths <= 2 m, masses <= 5 kg), and
    is 0.29 to 0.42 on the sample sets here, where rrplane itself is within 1e-15 of the 40-digit
    values. The allowance takes c = 2 (``STATION_ERROR_FACTOR``). Relative to the largest torque
    of a set (22 to 180 N m here) that is 1.5e-9 to 1.1e-8 at 400 km, against measured
    disagreements of 2e-10 to 1.5e-9.
    """
    if case not in ALTITUDES:
        return 0.0
    s = station_platform(ALTITUDES[case])
    return station_allowance(s.omega, s.radius, float(np.max(d.m1 + d.m2)))


def _assert_agree(case: str, label: str, d: Designs, core: np.ndarray, oracle: np.ndarray) -> None:
    """The tolerance rule of the module docstring."""
    assert core.shape == oracle.shape
    assert np.all(np.isfinite(core))
    scale = float(np.max(np.abs(oracle)))
    assert scale > 0.0
    error = float(np.max(np.abs(core - oracle)))
    tolerance = REL_TOL * scale + _station_allowance(case, d)
    assert error <= tolerance, (
        f"{label}: max |dM| = {error:.3e} N m = {error / scale:.3e} of the largest |M| = "
        f"{scale:.3e} N m (tolerance {tolerance:.3e} N m)"
    )


def _case_seed(case: str, bars: str) -> int:
    """A fixed seed per (case, bars); both frames see the same samples."""
    return 1000 * CASES.index(case) + 10 * BARS.index(bars) + 1


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("bars", BARS)
@pytest.mark.parametrize("case", CASES)
def test_inverse_dynamics_matches_pinocchio(case: str, bars: str, frame: str) -> None:
    """rrplane's torques agree with Pinocchio's RNEA on 200 random samples of the case.

    One batched call: 4 designs (S = (4,)) x 50 joint states of shape S + t.shape.
    Rule: max |dM| <= 1e-10 (largest |M| of the sample set) [+ the station allowance].
    """
    rng = np.random.default_rng(_case_seed(case, bars))
    designs = _random_designs(rng, case, bars)
    samples = _random_samples(rng)
    res = rrplane.inverse_dynamics(
        designs.arm(),
        _rrplane_platform(case, designs),
        rrplane.JointStates(*samples.states),
        samples.t,
        frame=frame,
    )
    core = np.stack([res.M1, res.M2])
    _assert_agree(case, f"{case}/{bars}/{frame}", designs, core, _oracle_torques(designs, samples))


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("case", ["accelerating", "station_400km"])
def test_scalar_designs_match_pinocchio(case: str, frame: str) -> None:
    """The same comparison through scalar (unbatched) designs, one call per design."""
    rng = np.random.default_rng(_case_seed(case, "general"))
    designs = _random_designs(rng, case, "general")
    samples = _random_samples(rng)
    core = np.empty((2, N_DESIGNS, N_STATES))
    for k in range(N_DESIGNS):
        res = rrplane.inverse_dynamics(
            designs.arm(k),
            _rrplane_platform(case, designs, k),
            rrplane.JointStates(*(x[k] for x in samples.states)),
            samples.t,
            frame=frame,
        )
        core[:, k] = res.M1, res.M2
    label = f"{case}/scalar/{frame}"
    _assert_agree(case, label, designs, core, _oracle_torques(designs, samples))


@pytest.mark.parametrize("frame", FRAMES)
def test_cycloidal_motion_on_an_accelerating_platform_matches_pinocchio(frame: str) -> None:
    """The paper's motion law (1)-(2), written out here, on a platform with W = W0 + W' t.

    Unlike random states, this exercises the times: the law and the platform rate depend on t.
    """
    a1, a2, w0 = 1.2, -2.1, 2.0 * math.pi / 3.0
    t = np.linspace(0.0, 3.0, 61)
    p1, p2, d1, d2, dd1, dd2 = law_states(a1, a2, w0, t)
    omega, omega_dot, radius, gravity = 0.4, -0.3, 2.5, (1.5, -9.81)
    arm = dict(l1=1.1, l2=0.7, m1=3.0, m2=1.2, c1=0.4, c2=0.5, j1=0.35, j2=0.06)
    oracle = np.stack(
        _oracle(
            **arm, omega=omega + omega_dot * t, omega_dot=omega_dot, radius=radius,
            gravity=gravity, theta=omega * t + 0.5 * omega_dot * t**2,
            phi1=p1, phi2=p2, dphi1=d1, dphi2=d2, ddphi1=dd1, ddphi2=dd2,
        )
    )  # fmt: skip
    res = rrplane.inverse_dynamics(
        rrplane.Arm(1.1, 0.7, 3.0, 1.2, c1=0.4, c2=0.5, J1=0.35, J2=0.06),
        rrplane.Platform(omega, radius, gravity, omega_dot=omega_dot),
        rrplane.Cycloidal(a1, a2, w0),
        t,
        frame=frame,
    )
    core = np.stack([res.M1, res.M2])
    scale = float(np.max(np.abs(oracle)))
    assert float(np.max(np.abs(core - oracle))) <= REL_TOL * scale


@pytest.mark.parametrize("altitude", list(ALTITUDES.values()))
def test_station_platform_parameters(altitude: float) -> None:
    """Platform.station gives R = 6371 km + h, W = sqrt(mu / R^3) and g = (-mu / R^2, 0)."""
    plat = rrplane.Platform.station(altitude)
    radius = EARTH_RADIUS + altitude
    assert float(plat.radius) == pytest.approx(radius, rel=1e-15)
    assert float(plat.omega) == pytest.approx(math.sqrt(MU_EARTH / radius**3), rel=1e-15)
    gx, gy = plat.gravity
    assert float(gx) == pytest.approx(-MU_EARTH / radius**2, rel=1e-15)
    assert float(gy) == 0.0
