"""Point-to-point motion laws (docs/theory.md §14) against independent references.

* Each profile's s, s', s'' against its SymPy derivation from the textbook definition
  (tests/oracles/profiles.py): |core - oracle| <= 1e-12 on a dense grid (the values are O(1)
  to O(10); away from the trapezoid's jumps of s'').
* Its peak velocity and acceleration coefficients: the largest |s'|, |s''| the core gives
  (grid plus the exact argmax) against the exact symbolic values, to 1e-12; the exact values
  against Norton's published ones to the digits printed.
* Continuity of s, s' (and s'' where promised) across the segment joints.
* Inverse dynamics of PointToPoint against the closed forms of docs/theory.md (numpy, fed the
  oracle's joint samples) on every platform kind, and the SymPy Lagrangian (rrplane.symbolic,
  mpmath) on a few samples; hypothesis over profiles x platform kinds x start poses.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import rrplane
from oracles import closed_form
from oracles.bars import Bars
from oracles.closed_form import Plat
from oracles.motion import Rate, law_states
from oracles.profiles import NAMES, PUBLISHED, profile
from oracles.samples import max_rel_pairs
from rrplane import PointToPoint

TOL = 1e-12
GRID = np.linspace(0.0, 1.0, 4001)


def core_profile(name: str, xs: np.ndarray, f: float = 1 / 3) -> tuple[np.ndarray, ...]:
    """s, s', s'' from the core: a unit move over one second from zero (phi1 = s)."""
    st_ = PointToPoint(1.0, -1.0, 1.0, profile=name, accel_fraction=f).states(xs)
    assert np.array_equal(st_.phi2, -st_.phi1)
    return st_.phi1, st_.dphi1, st_.ddphi1


def off_jumps(name: str, xs: np.ndarray) -> np.ndarray:
    """The samples away from where s'' jumps (the trapezoid's joints)."""
    p = profile(name)
    if p.accel_continuous:
        return np.ones(xs.shape, bool)
    return np.all([np.abs(xs - float(j)) > 1e-9 for j in p.joints], axis=0)


@pytest.mark.parametrize("name", NAMES)
def test_profile_matches_the_sympy_derivation(name: str) -> None:
    p = profile(name)
    got = core_profile(name, GRID)
    ok = off_jumps(name, GRID)
    for k in range(3):
        ref = p.numeric(k)(GRID)
        err = np.max(np.abs(got[k][ok] - ref[ok]))
        assert err <= TOL, f"{name}: d^{k}s differs by {err:.3e}"
    assert got[0][0] == 0.0 and abs(got[0][-1] - 1.0) <= 1e-15


@cache
def measured(name: str) -> tuple[float, float, float, float]:
    """(Cv, Ca) the core gives, and the exact ones (floats of the symbolic values)."""
    p = profile(name)
    xs = np.unique(np.concatenate([GRID, [float(p.x_cv), float(p.x_ca)]]))
    _, v, a = core_profile(name, xs)
    return float(np.max(np.abs(v))), float(np.max(np.abs(a))), float(p.cv), float(p.ca)


@pytest.mark.parametrize("name", NAMES)
def test_peak_coefficients(name: str) -> None:
    cv, ca, cv_exact, ca_exact = measured(name)
    assert abs(cv - cv_exact) <= TOL and abs(ca - ca_exact) <= TOL, (cv, ca)
    # The exact values round to the published ones at the digits printed.
    for exact, printed in zip((cv_exact, ca_exact), PUBLISHED[name]):
        digits = len(printed.split(".")[1])
        assert abs(exact - float(printed)) <= 0.5 * 10.0**-digits + 1e-15, (name, printed)


def test_exact_coefficients_are_the_known_closed_forms() -> None:
    pi = sp.pi
    known = {"cycloidal": (2, 2 * pi), "harmonic": (pi / 2, pi**2 / 2),
             "poly345": (sp.Rational(15, 8), 10 / sp.sqrt(3)),
             "poly4567": (sp.Rational(35, 16), 84 * sp.sqrt(5) / 25),
             "modified_trapezoid": (2, 8 * pi / (pi + 2)),
             "modified_sine": (4 * pi / (pi + 4), 4 * pi**2 / (pi + 4)),
             "trapezoidal": (sp.Rational(3, 2), sp.Rational(9, 2))}
    for name, (cv, ca) in known.items():
        p = profile(name)
        assert sp.simplify(p.cv - cv) == 0 and sp.simplify(p.ca - ca) == 0, name


@pytest.mark.parametrize("name", NAMES)
def test_continuity_at_the_joints(name: str) -> None:
    p = profile(name)
    h = 1e-9
    cv, ca = float(p.cv), float(p.ca)
    joints = [float(j) for j in p.joints]
    for j in [0.5, *joints]:  # the middle, where the core mirrors the first half
        s, v, a = core_profile(name, np.array([j - h, j + h]))
        assert abs(s[1] - s[0]) <= 2 * h * cv + 1e-15
        assert abs(v[1] - v[0]) <= 2 * h * ca + 1e-14
        if p.accel_continuous or j not in joints:
            assert abs(a[1] - a[0]) <= 2 * h * 100 + 1e-12, (name, j, a)
        else:  # the trapezoid's acceleration jumps by Ca at each joint, as specified
            assert abs(abs(a[1] - a[0]) - ca) <= 1e-12, (name, j, a)


def test_trapezoid_fraction() -> None:
    for f in (0.1, 0.25, 0.5):
        p = profile("trapezoidal", sp.Rational(f))
        xs = np.linspace(0, 1, 1001)
        got = core_profile("trapezoidal", xs, f)
        ok = np.all([np.abs(xs - float(j)) > 1e-9 for j in p.joints], axis=0)
        for k in range(3):
            assert np.max(np.abs(got[k][ok] - p.numeric(k)(xs)[ok])) <= TOL
        assert abs(float(p.ca) - 1 / (f * (1 - f))) <= 1e-12


def test_duration_start_pose_and_hold() -> None:
    law = PointToPoint(0.7, -1.2, 2.5, profile="poly345", phi10=0.3, phi20=-1.0)
    t = np.array([-1.0, 0.0, 0.4, 1.3, 2.5, 4.0])
    st_ = law.states(t)
    p = profile("poly345")
    tau = np.clip(t / 2.5, 0, 1)
    inside = (t >= 0) & (t <= 2.5)
    s, v, a = (p.numeric(k)(tau) for k in range(3))
    for phi0, amp, phi, dphi, ddphi in ((0.3, 0.7, st_.phi1, st_.dphi1, st_.ddphi1),
                                        (-1.0, -1.2, st_.phi2, st_.dphi2, st_.ddphi2)):
        np.testing.assert_allclose(phi, phi0 + amp * s, rtol=0, atol=1e-14)
        np.testing.assert_allclose(dphi, np.where(inside, amp * v / 2.5, 0), rtol=0, atol=1e-14)
        np.testing.assert_allclose(ddphi, np.where(inside, amp * a / 6.25, 0), rtol=0, atol=1e-14)
    assert law.period == 2.5


def test_cycloidal_start_pose() -> None:
    t = np.linspace(0, 1.5, 31)
    st_ = rrplane.Cycloidal(1.0, 2.0, 5.0, phi10=0.5, phi20=-0.25).states(t)
    ref = law_states(1.0, 2.0, 5.0, t)
    np.testing.assert_allclose(st_.phi1, 0.5 + ref[0], rtol=0, atol=1e-14)
    np.testing.assert_allclose(st_.phi2, -0.25 + ref[1], rtol=0, atol=1e-14)
    np.testing.assert_allclose(st_.ddphi2, ref[5], rtol=0, atol=1e-13)


# ---- inverse dynamics on every platform kind ----

BARS = Bars(1.0, 0.8, 1.3, 0.9, 0.45, 0.35, 0.11, 0.05, 0.2)
#: (kind, raw parameters): the rate law's parameters as the oracle's Rate takes them.
PLATFORMS: dict[str, Plat] = {
    "fixed": Plat(),
    "rotating": Plat(w=0.9),
    "spin-up": Plat(w=1.2, r=0.7, gx=0.3, gy=-1.0, spin=0.8),
    "general": Plat(w=0.6, r=1.5, gx=-0.4, gy=9.81, wd=0.25),
}


def platform_of(kind: str) -> tuple[rrplane.Platform, Plat]:
    if kind == "station":
        p = rrplane.Platform.station(altitude=400e3)
        return p, Plat.of(p)
    raw = PLATFORMS[kind]
    return raw.platform(), raw


def reference_torques(kind: str, raw: Plat, name: str, amp: tuple[float, float],
                      phi0: tuple[float, float], duration: float, t: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The closed form (docs/theory.md §6.3) fed the oracle profile's samples."""
    p = profile(name)
    tau = np.clip(t / duration, 0, 1)
    s, v, a = (p.numeric(k)(tau) for k in range(3))
    st_ = (phi0[0] + amp[0] * s, phi0[1] + amp[1] * s, amp[0] * v / duration,
           amp[1] * v / duration, amp[0] * a / duration**2, amp[1] * a / duration**2)
    rate = Rate(raw.w, raw.spin, raw.wd)
    q = closed_form.inertial_forces(BARS.coefficients(), rate.w(t), rate.wd(t), raw.r, raw.gx,
                                    raw.gy, st_)
    return closed_form.torques(q)


KIND_NAMES = ("fixed", "rotating", "spin-up", "station", "general")


def check_inverse(kind: str, name: str, amp: tuple[float, float], phi0: tuple[float, float],
                  duration: float, frame: str = "inertial") -> float:
    platform, raw = platform_of(kind)
    t = np.linspace(0.0, duration, 41)[1:-1]  # inside the move: no samples on the hold's edge
    if not profile(name).accel_continuous:
        t = t[np.all([np.abs(t / duration - float(j)) > 1e-6 for j in profile(name).joints],
                     axis=0)]
    law = PointToPoint(*amp, duration, profile=name, phi10=phi0[0], phi20=phi0[1])
    r = rrplane.inverse_dynamics(BARS.arm(), platform, law, t, frame=frame)
    m1, m2 = reference_torques(kind, raw, name, amp, phi0, duration, t)
    if max(np.max(np.abs(m1)), np.max(np.abs(m2))) == 0.0:  # at rest on a fixed platform
        return float(max(np.max(np.abs(r.M1)), np.max(np.abs(r.M2))))
    # The scale of the field's torques, |g| times the arm's first moment: on the station at
    # rest the field and origin terms (each about that large) cancel, and the torque left is
    # their rounding, so the error is measured against the terms, not their vanishing sum.
    g = float(np.hypot(*np.asarray(platform.gravity, dtype=float)))
    field = g * (BARS.m1 * BARS.c1 + (BARS.m2 + BARS.payload) * BARS.l1
                 + BARS.m2 * BARS.c2 + BARS.payload * BARS.l2)
    floor = np.full_like(m1, field)
    return max_rel_pairs([(r.M1, m1), (r.M2, m2), (floor, floor)])


@pytest.mark.parametrize("kind", KIND_NAMES)
@pytest.mark.parametrize("name", NAMES)
def test_inverse_dynamics_against_the_closed_form(kind: str, name: str) -> None:
    for frame in ("inertial", "platform"):
        err = check_inverse(kind, name, (0.8, -1.4), (0.3, 2.0), 1.7, frame)
        assert err <= TOL, f"{kind} {name} {frame}: {err:.3e}"


@settings(max_examples=25, deadline=None)
@given(name=st.sampled_from(NAMES), kind=st.sampled_from(KIND_NAMES),
       phi10=st.floats(-math.pi, math.pi), phi20=st.floats(-math.pi, math.pi),
       a1=st.floats(-3, 3), a2=st.floats(-3, 3), duration=st.floats(0.2, 5.0))
def test_inverse_dynamics_hypothesis(name: str, kind: str, phi10: float, phi20: float,
                                     a1: float, a2: float, duration: float) -> None:
    assert check_inverse(kind, name, (a1, a2), (phi10, phi20), duration) <= TOL


@cache
def _lagrangian() -> object:
    from rrplane import symbolic
    return symbolic.derive("general")


@pytest.mark.parametrize("name", NAMES)
def test_inverse_dynamics_against_the_sympy_lagrangian(name: str) -> None:
    from rrplane import symbolic
    eq = _lagrangian()
    raw = PLATFORMS["general"]
    amp, phi0, duration = (1.1, -0.6), (-0.4, 0.9), 1.3
    t = np.array([0.11, 0.47, 0.62, 1.05])
    law = PointToPoint(*amp, duration, profile=name, phi10=phi0[0], phi20=phi0[1])
    r = rrplane.inverse_dynamics(BARS.arm(), raw.platform(), law, t)
    p = profile(name)
    l1, l2, m1, m2, c1, c2, j1, j2, mp = BARS.full()
    pairs = []
    for i, ti in enumerate(t):
        tau = ti / duration
        s, v, a = (float(p.numeric(k)(np.array([tau]))[0]) for k in range(3))
        w, wd = raw.rate(ti)
        values = {"l1": l1, "l2": l2, "m1": m1, "m2": m2, "c1": c1, "c2": c2, "J1": j1,
                  "J2": j2, "mp": mp, "W": w, "dW": wd, "R": raw.r, "gx": raw.gx, "gy": raw.gy,
                  "phi1": phi0[0] + amp[0] * s, "phi2": phi0[1] + amp[1] * s,
                  "dphi1": amp[0] * v / duration, "dphi2": amp[1] * v / duration,
                  "ddphi1": amp[0] * a / duration**2, "ddphi2": amp[1] * a / duration**2}
        ref = symbolic.evaluate(eq, values)
        pairs += [(np.array([r.M1[i]]), np.array([ref[0]])),
                  (np.array([r.M2[i]]), np.array([ref[1]]))]
    assert max_rel_pairs(pairs) <= TOL


@pytest.mark.parametrize("kind", KIND_NAMES)
def test_cycloidal_law_with_a_start_pose_against_the_closed_form(kind: str) -> None:
    platform, raw = platform_of(kind)
    t = np.linspace(0.0, 1.5, 37)
    law = rrplane.Cycloidal(0.8, -1.1, 4.0, phi10=1.2, phi20=-0.7)
    r = rrplane.inverse_dynamics(BARS.arm(), platform, law, t)
    st_ = list(law_states(0.8, -1.1, 4.0, t))
    st_[0], st_[1] = st_[0] + 1.2, st_[1] - 0.7
    rate = Rate(raw.w, raw.spin, raw.wd)
    m1, m2 = closed_form.torques(closed_form.inertial_forces(
        BARS.coefficients(), rate.w(t), rate.wd(t), raw.r, raw.gx, raw.gy, tuple(st_)))
    assert max_rel_pairs([(r.M1, m1), (r.M2, m2)]) <= TOL
