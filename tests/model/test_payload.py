"""A payload: ``Arm(..., payload=mass)``, a point mass at B.

It enters the inertia coefficients as a point mass at distance l2 from A (docs/theory.md §3.1):
``A11 += mp l1^2``, ``A12 += mp l1 l2``, ``A22 += mp l2^2``, ``K1 += mp l1``, ``K2 += mp l2``.
Checks:

* inverse dynamics against Pinocchio (the payload as a point inertia at B on the AB body,
  ``pinocchio_torques(..., payload=)``) and against the SymPy oracle (the payload's kinetic
  and potential energy in the inertial-frame Lagrangian, symbol ``mp``), in both frames, on
  fixed, rotating, general (W' != 0, R > 0, a field) and station platforms, to the rules of
  tests/dynamics/test_pinocchio.py (1e-10 S plus the station allowance) and
  tests/dynamics/test_symbolic_oracle.py (1e-12 S), S the largest |M| of a case;
* the payload is equivalent to a heavier bar AB with its centre and inertia moved by the
  parallel-axis theorem (uniform fields; the gravity gradient sees the payload as a point);
* ``payload=0`` is the arm without payload; forward dynamics conserves the Jacobi integral
  with the payload's coefficients (tests/oracles); sweeps carry the payload;
  ``Arm(payload=-1)`` raises ParameterError naming ``payload``.

The oracles (Pinocchio chain, coefficients, Jacobi integral, the parallel-axis body) are in
tests/oracles. Reference: the batch and sweep tests use rrplane's own scalar calls and
``inverse_dynamics`` as the reference.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest
from numpy.typing import NDArray

import rrplane
from oracles import closed_form
from oracles.bars import Bars
from oracles.constants import FRAMES, PIN_REL_TOL, STATION_ALTITUDE, SYMPY_REL_TOL
from oracles.pinocchio_chain import pinocchio_torques, station_allowance, station_platform
from oracles.samples import random_states
from rrplane import (
    Arm,
    Cycloidal,
    JointStates,
    ParameterError,
    Platform,
    inverse_dynamics,
    symbolic,
)

Array = NDArray[np.float64]

PLATFORMS = ("fixed", "rotating", "general", "station")
BARS = ("homogeneous", "general")
N_DESIGNS = 3
N_STATES = 30


@dataclass(frozen=True)
class Design(Bars):
    """Raw parameters of an arm with a payload (homogeneous bars as None: rrplane's defaults,
    as a user writes them), and of the platform it stands on."""

    omega: float = 0.0
    omega_dot: float = 0.0
    radius: float = 0.0
    gx: float = 0.0
    gy: float = 0.0

    def platform(self, kind: str) -> Platform:
        """The rrplane platform of kind ``kind`` with these parameters."""
        if kind == "fixed":
            return Platform.fixed()
        if kind == "rotating":
            return Platform.rotating(self.omega)
        if kind == "station":
            return Platform.station(STATION_ALTITUDE)
        return Platform(self.omega, self.radius, (self.gx, self.gy), omega_dot=self.omega_dot)


def random_design(rng: np.random.Generator, kind: str, bars: str) -> Design:
    """Random bars (homogeneous or general), a payload from 0.05 to 5 kg, and the platform
    parameters of ``kind`` (the station's from Pinocchio's oracle module)."""
    l1, l2 = rng.uniform(0.3, 2.0, 2).tolist()
    m1, m2 = rng.uniform(0.5, 5.0, 2).tolist()
    mp = float(rng.uniform(0.05, 5.0))
    if bars == "homogeneous":
        c1 = c2 = j1 = j2 = None
    else:
        c1, c2 = (rng.uniform(0.1, 1.0, 2) * (l1, l2)).tolist()
        j1, j2 = (rng.uniform(0.02, 0.2, 2) * (m1 * l1**2, m2 * l2**2)).tolist()
    plat: dict[str, float] = {}
    if kind == "rotating":
        plat = dict(omega=float(rng.uniform(-3.0, 3.0)))
    elif kind == "general":
        plat = dict(omega=float(rng.uniform(-3.0, 3.0)), omega_dot=float(rng.uniform(-2, 2)),
                    radius=float(rng.uniform(0.0, 5.0)), gx=float(rng.uniform(-10, 10)),
                    gy=float(rng.uniform(-10, 10)))
    elif kind == "station":
        s = station_platform(STATION_ALTITUDE)
        plat = dict(omega=s.omega, radius=s.radius, gx=s.gx, gy=s.gy)
    return Design(l1, l2, m1, m2, c1, c2, j1, j2, mp, **plat)


TIMES = np.linspace(0.0, 1.0, N_STATES)
"""Sample times: they matter through W(t) = omega + omega_dot t only."""


def pinocchio(d: Design, st: JointStates) -> Array:
    """Pinocchio's (M1, M2), shape (2, n)."""
    w = d.omega + d.omega_dot * TIMES
    theta = d.omega * TIMES + d.omega_dot * TIMES**2 / 2
    l1, l2, m1, m2, c1, c2, j1, j2, mp = d.full()
    return np.stack(pinocchio_torques(
        l1, l2, m1, m2, c1, c2, j1, j2, w, d.omega_dot, d.radius, d.gx, d.gy,
        theta, st.phi1, st.phi2, st.dphi1, st.dphi2, st.ddphi1, st.ddphi2, payload=mp))


def design_allowance(d: Design) -> float:
    """Pinocchio's own rounding on the station, with Earth-centred lever arms: 2 eps v^2 m,
    v = W R the orbital speed, m the arm's whole mass (tests/dynamics/test_pinocchio.py's rule, the
    payload's mass included)."""
    return station_allowance(d.omega, d.radius, d.m1 + d.m2 + d.payload)


def core(d: Design, kind: str, st: JointStates, frame: str) -> Array:
    """rrplane's (M1, M2), shape (2, n)."""
    r = inverse_dynamics(d.arm(), d.platform(kind), st, TIMES, frame=frame)
    return np.stack([r.M1, r.M2])


# --------------------------------------------------------------------------------------------
# 1. Against Pinocchio and SymPy
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("bars", BARS)
@pytest.mark.parametrize("kind", PLATFORMS)
def test_payload_matches_pinocchio(kind: str, bars: str, frame: str) -> None:
    """3 random designs x 30 random states per case: max |dM| <= 1e-10 S (+ 2 eps v^2 m on
    the station). Measured: at most 4.5e-16 S off the station; on the station 1.8e-10 S,
    within the allowance for Pinocchio's Earth-centred rounding (7.9e-10 S all told)."""
    rng = np.random.default_rng(31 * PLATFORMS.index(kind) + BARS.index(bars))
    got, ref, allowance = [], [], 0.0
    for _ in range(N_DESIGNS):
        d = random_design(rng, kind, bars)
        st = random_states(rng, N_STATES)
        got.append(core(d, kind, st, frame))
        ref.append(pinocchio(d, st))
        if kind == "station":
            allowance = max(allowance, design_allowance(d))
    g, f = np.stack(got), np.stack(ref)
    scale = float(np.max(np.abs(f)))
    err = float(np.max(np.abs(g - f)))
    print(f"payload vs Pinocchio {kind}/{bars}/{frame}: {err / scale:.2e} S "
          f"(allowance {(PIN_REL_TOL * scale + allowance) / scale:.1e} S)")
    assert err <= PIN_REL_TOL * scale + allowance


_EQUATIONS: dict[str, object] = {}


def _sympy_values(d: Design, kind: str, st: JointStates, k: int) -> dict[str, float]:
    """The oracle's inputs for sample k (``symbolic.derive("station")`` on the station, else
    the general derivation with W(t) = omega + omega_dot t)."""
    l1, l2, m1, m2, c1, c2, j1, j2, mp = d.full()
    values = dict(phi1=st.phi1[k], phi2=st.phi2[k], dphi1=st.dphi1[k], dphi2=st.dphi2[k],
                  ddphi1=st.ddphi1[k], ddphi2=st.ddphi2[k], l1=l1, l2=l2, m1=m1, m2=m2,
                  c1=c1, c2=c2, J1=j1, J2=j2, mp=mp)
    if kind == "station":
        p = d.platform(kind)
        values.update(W=float(p.omega), R=float(p.radius), g_h=-float(p.gravity[0]))
    else:
        values.update(W=d.omega + d.omega_dot * TIMES[k], dW=d.omega_dot, R=d.radius, gx=d.gx,
                      gy=d.gy)
    return {name: float(v) for name, v in values.items()}


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("bars", BARS)
@pytest.mark.parametrize("kind", PLATFORMS)
def test_payload_matches_the_sympy_oracle(kind: str, bars: str, frame: str) -> None:
    """2 random designs x 30 random states per case, the oracle at 40 digits:
    max |dM| <= 1e-12 S. Measured: at most 3.5e-16 S."""
    which = "station" if kind == "station" else "general"
    if which not in _EQUATIONS:
        _EQUATIONS[which] = symbolic.derive(which)
    eq = _EQUATIONS[which]
    rng = np.random.default_rng(37 * PLATFORMS.index(kind) + BARS.index(bars))
    got, ref = [], []
    for _ in range(2):
        d = random_design(rng, kind, bars)
        st = random_states(rng, N_STATES)
        got.append(core(d, kind, st, frame))
        ref.append(np.array([symbolic.evaluate(eq, _sympy_values(d, kind, st, k))
                             for k in range(N_STATES)]).T)
    g, f = np.stack(got), np.stack(ref)
    rel = float(np.max(np.abs(g - f)) / np.max(np.abs(f)))
    print(f"payload vs SymPy {kind}/{bars}/{frame}: {rel:.2e} S")
    assert rel <= SYMPY_REL_TOL


def test_the_oracles_see_the_payload() -> None:
    """Both oracles and the core change by the same amount when the payload is added: the
    payload's own torques (payload arm minus bare arm) agree to 1e-12 of themselves."""
    eq = symbolic.derive("general")
    rng = np.random.default_rng(2)
    d = random_design(rng, "general", "general")
    bare = dataclasses.replace(d, payload=0.0)
    st = random_states(rng, N_STATES)
    core_part = core(d, "general", st, "inertial") - core(bare, "general", st, "inertial")
    pin_part = pinocchio(d, st) - pinocchio(bare, st)
    sym_part = np.array([np.subtract(symbolic.evaluate(eq, _sympy_values(d, "general", st, k)),
                                     symbolic.evaluate(eq, _sympy_values(bare, "general", st, k)))
                         for k in range(N_STATES)]).T
    scale = float(np.max(np.abs(sym_part)))
    assert scale > 1.0
    assert float(np.max(np.abs(core_part - sym_part))) <= 1e-12 * scale
    assert float(np.max(np.abs(pin_part - sym_part))) <= 1e-12 * scale


# --------------------------------------------------------------------------------------------
# 2. Structure: a heavier bar AB, payload 0, forward dynamics
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("kind", PLATFORMS)
def test_payload_is_a_heavier_bar(kind: str, frame: str) -> None:
    """Uniform fields cannot tell the payload from a heavier bar AB with its centre and inertia
    moved (parallel axes): same torques to 1e-13 S. Measured: at most 4e-16 S."""
    rng = np.random.default_rng(41 + PLATFORMS.index(kind))
    d = random_design(rng, kind, "general")
    st = random_states(rng, N_STATES)
    a = core(d, kind, st, frame)
    r = inverse_dynamics(d.payload_in_bar().arm(), d.platform(kind), st, TIMES, frame=frame)
    b = np.stack([r.M1, r.M2])
    rel = float(np.max(np.abs(a - b)) / np.max(np.abs(a)))
    print(f"payload vs heavier bar {kind}/{frame}: {rel:.2e}")
    assert rel <= 1e-13


def test_zero_payload_is_no_payload() -> None:
    """``payload=0`` gives exactly the torques of the arm without payload."""
    law = Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0.0, 1.0, 101)
    p = Platform(0.7, 1.2, (0.0, -9.81), omega_dot=0.3)
    for frame in FRAMES:
        a = inverse_dynamics(Arm(1.0, 0.8, 1.2, 0.9, payload=0.0), p, law, t, frame=frame)
        b = inverse_dynamics(Arm(1.0, 0.8, 1.2, 0.9), p, law, t, frame=frame)
        np.testing.assert_array_equal(a.M1, b.M1)
        np.testing.assert_array_equal(a.M2, b.M2)


def test_payload_array_broadcasts() -> None:
    """An array payload is a batch: each row equals its scalar call."""
    law = Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0.0, 1.0, 51)
    masses = np.array([0.0, 0.5, 2.0])
    batch = inverse_dynamics(Arm(1.0, 0.8, 1.2, 0.9, payload=masses), Platform.rotating(1.0),
                             law, t)
    assert batch.M1.shape == (3, 51)
    for k, mp in enumerate(masses):
        one = inverse_dynamics(Arm(1.0, 0.8, 1.2, 0.9, payload=float(mp)),
                               Platform.rotating(1.0), law, t)
        np.testing.assert_array_equal(batch.M1[k], one.M1)


def test_jacobi_integral_with_a_payload() -> None:
    """Free motion on a rotating platform with O off the axis, in a field, with a payload: the
    Jacobi integral of docs/theory.md §9.3 with the payload's coefficients (tests/oracles) equals
    ``.H`` (1e-13) and stays constant to 1e-9 of its largest term (dopri5 rtol 1e-12).
    Measured: drift 4e-11, |own H - .H| 3e-15."""
    l1, l2, m1, m2, mp = 1.0, 0.8, 1.2, 0.9, 1.5
    omega, radius, (gx, gy) = 1.3, 0.6, (0.5, -3.0)
    k = Bars.homogeneous(l1, l2, m1, m2, payload=mp).coefficients()
    t = np.linspace(0.0, 10.0, 1001)
    r = rrplane.simulate(Arm(l1, l2, m1, m2, payload=mp), Platform(omega, radius, (gx, gy)),
                         None, t, q0=(0.3, -0.5), dq0=(1.0, -2.0), rtol=1e-12, atol=1e-14)
    parts = closed_form.jacobi_parts(k, omega, radius, gx, gy, r.phi1, r.phi2, r.dphi1, r.dphi2)
    h = sum(parts)
    scale = max(float(np.max(np.abs(p))) for p in parts)
    drift = float(np.ptp(h)) / scale
    vs_core = float(np.max(np.abs(h - r.H))) / scale
    print(f"payload Jacobi: drift {drift:.2e}, own H vs .H {vs_core:.2e} (of {scale:.3f} J)")
    assert vs_core <= 1e-13
    assert drift <= 1e-9


# --------------------------------------------------------------------------------------------
# 3. Sweeps and validation
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", FRAMES)
def test_sweep_carries_the_payload(frame: str) -> None:
    """``rrplane.sweep`` over A1 with a payload: its peaks equal inverse_dynamics'."""
    arm = Arm(1.0, 0.8, 1.2, 0.9, payload=2.0)
    platform = Platform(0.7, 0.5, (0.0, -9.81))
    t = np.linspace(0.0, 1.0, 101)
    ds = rrplane.sweep(arm, platform, Cycloidal(1.0, 2.0, 2 * math.pi), t, {"A1": [0.5, 1.0]},
                       frame=frame)
    for a1 in (0.5, 1.0):
        r = inverse_dynamics(arm, platform, Cycloidal(a1, 2.0, 2 * math.pi), t, frame=frame)
        at = ds.sel(A1=a1)
        assert float(at["M1_peak"]) == pytest.approx(float(np.max(np.abs(r.M1))), rel=1e-14)
        assert float(at["M2_peak"]) == pytest.approx(float(np.max(np.abs(r.M2))), rel=1e-14)


@pytest.mark.parametrize("bad", [-1.0, math.nan, math.inf])
def test_negative_payload_is_refused(bad: float) -> None:
    """A negative or non-finite payload raises ParameterError naming ``payload``."""
    with pytest.raises(ParameterError, match=r"^payload = "):
        Arm(1.0, 1.0, 1.0, 1.0, payload=bad)
