"""The gravity gradient: ``Platform.station(..., field="central")`` and ``central_mu``.

The exact central field ``-mu r/|r|^3`` on every element of each bar, minus the uniform field
``-mu/R^2`` toward the centre that the paper keeps, adds generalized forces the core integrates
along each bar (Gauss-Legendre). The core models each bar as a uniform rod with the bar's mass,
centre and inertia (half-length ``a = sqrt(3 J/m)`` about the centre ``c``: the bar itself when
it is homogeneous) and the payload as a point mass at B. Here:

* the torques against an mpmath quadrature (40 digits, ``mpmath.quad``) of the same integrals,
  written from first principles with Earth-centred positions (exact at that precision);
  rule: ``max |M_core - M_mp| <= 1e-9 max(|M1_mp|, |M2_mp|)`` per sample;
* the routes by which the API exposes the gradient agree: a platform at rest with the gradient
  alone, the station's ``terms["central_field"]``, the station with the central field minus the
  station with the uniform one, and the two formulations;
* to leading order the gradient is the Hill-frame tidal potential
  ``-(W^2/2) sum dm (2 x^2 - y^2)`` (x radial, ``W^2 = mu/R^3``), the relative difference
  shrinking like l/R (checked at several R and at several l);
* the Jacobi integral with the central field's potential stays constant in free motion, as
  ``SimulationResult.H`` and as an independent H with the mpmath potential;
* sweeps carry the gradient; bad parameters raise ParameterError naming the parameter.

The mpmath quadrature and the tidal torques are in tests/oracles/gradient.py, the Jacobi
integral in tests/oracles/closed_form.py. Reference: the route and sweep tests use rrplane's
own calls (the gradient alone, ``terms``, ``equivalence``, ``inverse_dynamics``) as the
reference for one another; the torques themselves are checked against the mpmath oracle.

Measured figures are printed (``pytest -s``) and summarized in the test docstrings.
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from numpy.typing import NDArray

import rrplane
from oracles import closed_form
from oracles.bars import Bars
from oracles.constants import EPS, R_GEO, R_LEO
from oracles.constants import MU_EARTH as MU
from oracles.gradient import DPS, mp_gradient, mp_motor_torques, tidal_motor_torques
from rrplane import Arm, JointStates, ParameterError, Platform, inverse_dynamics, simulate

Array = NDArray[np.float64]

REL_TOL: float = 1e-9
"""Agreement of the gradient torque with the mpmath quadrature (relative, per sample)."""


# --------------------------------------------------------------------------------------------
# Random arms (the oracles are in tests/oracles/gradient.py)
# --------------------------------------------------------------------------------------------


def random_bars(rng: np.random.Generator, kind: str, length: float = 1.0) -> Bars:
    """A random arm: ``kind`` is homogeneous, general (centres and inertias anywhere on the
    bar) or payload (general bars and a point mass at B); lengths about ``length``."""
    l1, l2 = (length * rng.uniform(0.3, 2.0, 2)).tolist()
    m1, m2 = rng.uniform(0.5, 5.0, 2).tolist()
    if kind == "homogeneous":
        return Bars.homogeneous(l1, l2, m1, m2)
    c1, c2 = (rng.uniform(0.1, 0.9, 2) * (l1, l2)).tolist()
    j1, j2 = (rng.uniform(0.02, 0.2, 2) * (m1 * l1**2, m2 * l2**2)).tolist()
    payload = float(rng.uniform(0.2, 3.0)) if kind == "payload" else 0.0
    return Bars(l1, l2, m1, m2, c1, c2, j1, j2, payload)


# --------------------------------------------------------------------------------------------
# The API's routes to the gradient torque
# --------------------------------------------------------------------------------------------


def at_rest(phi1: Array, phi2: Array) -> JointStates:
    """Joint states with the given angles, no rates, no accelerations."""
    z = np.zeros_like(phi1)
    return JointStates(phi1, phi2, z, z, z, z)


def gradient_alone(radius: float, mu: float = MU) -> Platform:
    """A platform that does not turn, with no uniform field: its only force is the gradient of
    a body at distance ``radius`` from O."""
    return Platform(0.0, radius, (0.0, 0.0), central_mu=mu)


def core_gradient(bars: Bars, radius: float, phi1: Array, phi2: Array,
                  frame: str = "inertial") -> Array:
    """The gradient's motor torques from the API: the arm held at rest on
    :func:`gradient_alone`, shape (2, n)."""
    # Any strictly increasing times (every entry point requires them): the platform does not
    # turn, so the torques of explicit states do not depend on t.
    t = np.arange(phi1.size, dtype=np.float64)
    r = inverse_dynamics(bars.arm(), gradient_alone(radius), at_rest(phi1, phi2), t, frame=frame)
    return np.stack([r.M1, r.M2])


def per_sample_rel(got: Array, ref: Array) -> float:
    """max over samples of max|got - ref| / max(|ref_M1|, |ref_M2|) (a normwise relative error
    per sample, arrays of shape (2, n))."""
    scale = np.max(np.abs(ref), axis=0)
    assert np.all(scale > 0)
    return float(np.max(np.max(np.abs(got - ref), axis=0) / scale))


# --------------------------------------------------------------------------------------------
# 1. Against the mpmath quadrature
# --------------------------------------------------------------------------------------------

ORBITS = {"400km": R_LEO, "geo": R_GEO}
KINDS = ("homogeneous", "general", "payload")


@pytest.mark.parametrize("frame", ("inertial", "platform"))
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("orbit", list(ORBITS))
def test_gradient_torque_matches_mpmath(orbit: str, kind: str, frame: str) -> None:
    """The gradient's torques agree with the mpmath quadrature to 1e-9 per sample.

    3 random arms x 8 random angle pairs per case. Measured: at most 1.6e-15 at 400 km and
    6e-16 at GEO (every kind, both frames alike).
    """
    rng = np.random.default_rng(100 * list(ORBITS).index(orbit) + KINDS.index(kind))
    radius = ORBITS[orbit]
    worst = 0.0
    for _ in range(3):
        bars = random_bars(rng, kind)
        phi1, phi2 = rng.uniform(-math.pi, math.pi, (2, 8))
        ref = mp_motor_torques(bars, radius, MU, phi1, phi2)
        got = core_gradient(bars, radius, phi1, phi2, frame)
        worst = max(worst, per_sample_rel(got, ref))
    print(f"gradient vs mpmath {orbit}/{kind}/{frame}: max rel diff {worst:.2e}")
    assert worst <= REL_TOL


@pytest.mark.parametrize("length", [1e2, 1e3])
def test_long_bars_match_mpmath(length: float) -> None:
    """Bars of 100 m and 1 km at 400 km (l/R up to 5e-4): the 8-point rule is still exact to
    rounding. Measured: 1.3e-15 (100 m), 6e-16 (1 km)."""
    rng = np.random.default_rng(int(length))
    bars = random_bars(rng, "payload", length)
    phi1, phi2 = rng.uniform(-math.pi, math.pi, (2, 8))
    rel = per_sample_rel(core_gradient(bars, R_LEO, phi1, phi2),
                         mp_motor_torques(bars, R_LEO, MU, phi1, phi2))
    print(f"gradient vs mpmath, bars ~{length:g} m: max rel diff {rel:.2e}")
    assert rel <= REL_TOL


# --------------------------------------------------------------------------------------------
# 2. The routes agree: station terms, central minus uniform, the two frames
# --------------------------------------------------------------------------------------------


def _station_states(rng: np.random.Generator, n: int) -> JointStates:
    return JointStates(*rng.uniform(-math.pi, math.pi, (2, n)), *rng.uniform(-1, 1, (2, n)),
                       *rng.uniform(-3, 3, (2, n)))


def test_station_terms_have_a_gradient_entry() -> None:
    """``.terms["central_field"]`` of the central-field station is the gradient alone (the
    torques of the arm at rest on :func:`gradient_alone`, same angles), the other terms are those
    of the uniform station, and the terms add up to M1, M2 (1e-12 of the largest term).
    Measured: terms['central_field'] equals the gradient alone bitwise."""
    rng = np.random.default_rng(7)
    bars = random_bars(rng, "payload")
    st = _station_states(rng, 40)
    t = np.linspace(0.0, 100.0, 40)
    central = inverse_dynamics(bars.arm(), Platform.station(400e3, field="central"), st, t,
                               frame="platform")
    uniform = inverse_dynamics(bars.arm(), Platform.station(400e3), st, t, frame="platform")
    assert central.terms is not None and uniform.terms is not None
    assert "central_field" in rrplane.TERM_NAMES
    assert set(central.terms) == set(rrplane.TERM_NAMES)
    alone = core_gradient(bars, R_LEO, st.phi1, st.phi2)
    g = central.terms["central_field"]
    rel = per_sample_rel(np.stack([g.M1, g.M2]), alone)
    print(f"terms['central_field'] vs the gradient alone: {rel:.2e}")
    assert rel <= 1e-13
    for name in rrplane.TERM_NAMES:
        if name != "central_field":
            np.testing.assert_array_equal(central.terms[name].M1, uniform.terms[name].M1)
            np.testing.assert_array_equal(central.terms[name].M2, uniform.terms[name].M2)
    np.testing.assert_array_equal(uniform.terms["central_field"].M1, 0.0)
    scale = max(float(np.max(np.abs(v.M1))) for v in central.terms.values())
    for m in ("M1", "M2"):
        total = sum(getattr(v, m) for v in central.terms.values())
        assert float(np.max(np.abs(total - getattr(central, m)))) <= 1e-12 * scale


@pytest.mark.parametrize("frame", ("inertial", "platform"))
def test_central_minus_uniform_is_the_gradient(frame: str) -> None:
    """The central-field station's torques minus the uniform station's, at moving states, are
    the gradient's, up to the rounding of the totals (1e-14 of the largest |M|, absolute).

    Measured: 1.9e-16 (inertial) and 7e-17 (platform) of |M|, the gradient being 2.8e-6 N m."""
    rng = np.random.default_rng(11)
    bars = random_bars(rng, "general")
    st = _station_states(rng, 40)
    t = np.linspace(0.0, 100.0, 40)
    central = inverse_dynamics(bars.arm(), Platform.station(400e3, field="central"), st, t,
                               frame=frame)
    uniform = inverse_dynamics(bars.arm(), Platform.station(400e3), st, t, frame=frame)
    diff = np.stack([central.M1 - uniform.M1, central.M2 - uniform.M2])
    alone = core_gradient(bars, R_LEO, st.phi1, st.phi2)
    scale = float(max(np.max(np.abs(central.M1)), np.max(np.abs(central.M2))))
    err = float(np.max(np.abs(diff - alone)))
    print(f"central - uniform vs gradient ({frame}): {err / scale:.2e} of |M|, gradient "
          f"peak {np.max(np.abs(alone)):.3e} N m")
    assert err <= 1e-14 * scale


def test_two_formulations_agree_with_the_gradient() -> None:
    """``rrplane.equivalence`` on the central-field station at 400 km and at GEO: the inertial
    and platform-frame torques agree to 1e-13 of the largest torque (as without gradient).
    Measured: 3e-16 at both."""
    rng = np.random.default_rng(3)
    bars = random_bars(rng, "payload")
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0.0, 1.0, 201)
    for radius in (R_LEO, R_GEO):
        e = rrplane.equivalence(bars.arm(), Platform.station(radius=radius, field="central"),
                                law, t)
        print(f"equivalence with gradient at R = {radius:.4g} m: {e.max_rel:.2e}")
        assert e.max_rel <= 1e-13


def test_station_parameters_with_the_central_field() -> None:
    """``field="central"`` changes only ``central_mu`` (to mu); the uniform part stays."""
    a = Platform.station(400e3)
    b = Platform.station(400e3, field="central")
    assert float(a.central_mu) == 0.0 and float(b.central_mu) == MU
    assert (a.omega, a.radius, a.gravity) == (b.omega, b.radius, b.gravity)


# --------------------------------------------------------------------------------------------
# 3. Leading order: the tidal potential, with a relative difference like l/R
# --------------------------------------------------------------------------------------------

TIDAL_BARS = Bars(1.0, 0.7, 2.0, 1.5, 0.45, 0.4, 0.2, 0.05, payload=0.3)
TIDAL_ANGLES = (np.array([0.7, 2.3, -1.1]), np.array([-1.9, 0.4, 2.8]))


def _tidal_rel(bars: Bars, radius: float) -> Array:
    """(core - tidal) / max|tidal| per sample, shape (2, n) (signed)."""
    phi1, phi2 = TIDAL_ANGLES
    core = core_gradient(bars, radius, phi1, phi2)
    tidal = tidal_motor_torques(bars, radius, MU, phi1, phi2)
    return (core - tidal) / np.max(np.abs(tidal), axis=0)


def test_leading_order_is_the_tidal_potential_at_several_radii() -> None:
    """At R = 1, 2, 4, 8 x the 400 km radius the relative difference from the tidal torques is
    of order l/R and follows it: rel(R) R is the same at every R to 1e-3.

    Measured (l1 + l2 = 1.7 m): max |rel| 1.6e-7 at 400 km (l/R = 2.5e-7), 2.0e-8 at 8 x;
    rel R constant to 1.4e-7 (the next order, (l/R)^2 relative).
    """
    radii = R_LEO * np.array([1.0, 2.0, 4.0, 8.0])
    rels = [_tidal_rel(TIDAL_BARS, r) for r in radii]
    lever = TIDAL_BARS.l1 + TIDAL_BARS.l2
    for r, rel in zip(radii, rels):
        print(f"tidal: R = {r:.4g} m, l/R = {lever / r:.2e}, max |rel diff| "
              f"{np.max(np.abs(rel)):.3e}")
        assert np.max(np.abs(rel)) <= 5 * lever / r
    ref = rels[0] * radii[0]
    for r, rel in zip(radii[1:], rels[1:]):
        spread = float(np.max(np.abs(rel * r - ref)) / np.max(np.abs(ref)))
        print(f"tidal: (rel diff x R) at R/R_400 = {r / radii[0]:g} vs at 400 km: {spread:.2e}")
        assert spread <= 1e-3


def test_leading_order_is_the_tidal_potential_at_several_lengths() -> None:
    """Every length x 1, 10, 100, 1000 at 400 km: rel(l) / l is the same to 1e-3 (its next
    order is (l/R)^2). Measured: max |rel| 1.6e-6, 1.6e-5, 1.6e-4 at x 10, 100, 1000 (1.7 km
    of arm, l/R = 2.5e-4); rel / l constant to 1.3e-6, 1.4e-5, 1.4e-4."""
    scales = np.array([1.0, 10.0, 100.0, 1000.0])
    rels = [_tidal_rel(TIDAL_BARS.scaled(k), R_LEO) for k in scales]
    ref = rels[0] / scales[0]
    for k, rel in zip(scales[1:], rels[1:]):
        spread = float(np.max(np.abs(rel / k - ref)) / np.max(np.abs(ref)))
        print(f"tidal: lengths x {k:g}: max |rel diff| {np.max(np.abs(rel)):.3e}, "
              f"(rel diff / k) vs lengths x 1: {spread:.2e}")
        assert spread <= 1e-3


# --------------------------------------------------------------------------------------------
# 4. Forward dynamics: the Jacobi integral with the central field's potential
# --------------------------------------------------------------------------------------------


def own_jacobi(bars: Bars, platform: Platform, r: rrplane.SimulationResult,
               index: Array) -> Array:
    """H (docs/theory.md §9.3) at the samples ``index`` of ``r``, plus the mpmath gradient potential
    (:func:`mp_gradient`), for a constant rate."""
    coef = bars.coefficients()
    w, big_r = float(platform.omega), float(platform.radius)
    gx, gy = (float(g) for g in platform.gravity)
    out = np.empty(index.size)
    for n, j in enumerate(index):
        p1, p2, d1, d2 = (float(getattr(r, k)[j]) for k in ("phi1", "phi2", "dphi1", "dphi2"))
        with mpmath.workdps(DPS):
            mpf = mpmath.mpf
            h = closed_form.jacobi(coef, mpf(w), mpf(big_r), gx, gy, mpf(p1), mpf(p2), mpf(d1),
                                   mpf(d2), sin=mpmath.sin, cos=mpmath.cos)
        out[n] = float(h) + mp_gradient(bars, big_r, float(platform.central_mu), p1, p2)[2]
    return out


@pytest.mark.parametrize("orbit", ["400km", "geo"])
def test_jacobi_integral_with_the_central_field_is_constant(orbit: str) -> None:
    """Free motion over one orbit on the central-field station (dopri5, rtol 1e-12, atol
    1e-16), the arm released at rest in a non-equilibrium configuration.

    Energy scale E: the range of the gradient potential along the motion (4.7e-6 J at 400 km,
    1.9e-8 J at GEO). Floating-point allowance F = 8 eps (W^2 R + g_h)(K1 + K2): H holds the
    terms -W^2 R K cos(phi) and -K g.e, each about K g_h (13 J at 400 km), that cancel, so any
    double-precision H is uncertain by a few eps K g_h (F = 9e-14 J at 400 km, 2.4e-15 J at
    GEO). Rules:

    * ``.H`` varies by at most 1e-9 E + F; measured 1.2e-14 J (2.6e-9 E) at 400 km, 3.2e-16 J
      (1.7e-8 E) at GEO: rounding of the cancelling terms;
    * the H computed here (docs/theory.md §9.3, in mpmath, plus the mpmath gradient potential) at
      the simulated states varies by at most 1e-8 E (measured 1.6e-10 E at 400 km, 8e-10 E at
      GEO, not improved by tighter tolerances: the core's origin and field forces, each about
      K g_h, cancel in floating point to eps K g_h, 1e-8 of the gradient torque at GEO) and
      equals ``.H`` to 1e-9 E + F (measured 1.7e-9 E, 3.0e-9 E);
    * H without its gradient part varies by at least E/100 (measured 1.0 E): the gradient
      does act in the forward dynamics.
    """
    bars = Bars.homogeneous(1.0, 1.0, 1.0, 1.0, payload=0.5)
    radius = ORBITS[orbit]
    platform = Platform.station(radius=radius, field="central")
    period = 2 * math.pi / float(platform.omega)
    t = np.linspace(0.0, period, 401)
    r = simulate(bars.arm(), platform, None, t, q0=(0.4, 1.5), dq0=(0.0, 0.0), rtol=1e-12,
                 atol=1e-16)
    idx = np.arange(0, t.size, 40)
    grad_v = np.array([mp_gradient(bars, radius, MU, float(r.phi1[j]), float(r.phi2[j]))[2]
                       for j in idx])
    energy = float(np.ptp(grad_v))
    assert energy > 0
    _, _, _, k1, k2 = bars.coefficients()
    g_h = -float(platform.gravity[0])
    rounding = 8 * EPS * (float(platform.omega) ** 2 * radius + g_h) * (k1 + k2)
    own = own_jacobi(bars, platform, r, idx)
    drift = float(np.ptp(r.H))
    own_drift = float(np.ptp(own))
    vs_own = float(np.max(np.abs(own - r.H[idx])))
    without = float(np.ptp(r.H[idx] - grad_v))
    print(f"Jacobi {orbit}: E = {energy:.3e} J, F = {rounding:.1e} J; drift of .H "
          f"{drift:.2e} J ({drift / energy:.2e} E), of own H {own_drift / energy:.2e} E, "
          f"|.H - own H| {vs_own / energy:.2e} E, drift without the gradient part "
          f"{without / energy:.2e} E")
    assert drift <= 1e-9 * energy + rounding
    assert own_drift <= 1e-8 * energy
    assert vs_own <= 1e-9 * energy + rounding
    assert without >= 1e-2 * energy


def test_release_from_rest_follows_the_gradient() -> None:
    """On :func:`gradient_alone` an arm released at rest starts with the acceleration the
    mpmath torques give, ``M(phi) phi'' = Q``: after 0.1 s, phi - phi0 = phi'' t^2/2 to 1e-6
    (the acceleration itself changes by about (phi - phi0) ~ 1e-8 relative meanwhile).
    Measured: 1e-8."""
    bars = Bars.homogeneous(1.0, 0.8, 1.0, 0.7, payload=0.2)
    p0 = (0.6, -0.9)
    q1, q2, _ = mp_gradient(bars, R_LEO, MU, *p0)
    a11, a12, a22, _, _ = bars.coefficients()
    c = math.cos(p0[1] - p0[0])
    acc = np.linalg.solve([[a11, a12 * c], [a12 * c, a22]], [q1, q2])
    t_end = 0.1
    r = simulate(bars.arm(), gradient_alone(R_LEO), None, np.array([0.0, t_end]), q0=p0,
                 dq0=(0.0, 0.0), rtol=1e-13, atol=1e-20)
    moved = np.array([r.phi1[-1] - p0[0], r.phi2[-1] - p0[1]])
    expected = acc * t_end**2 / 2
    rel = float(np.max(np.abs(moved - expected)) / np.max(np.abs(expected)))
    print(f"release from rest: moved {moved}, expected {expected}, rel {rel:.2e}")
    assert rel <= 1e-6


# --------------------------------------------------------------------------------------------
# 5. Sweeps
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("frame", ("inertial", "platform"))
def test_sweep_carries_the_gradient(frame: str) -> None:
    """``rrplane.sweep`` over A1 on the central-field station: its peaks equal those of
    inverse_dynamics with the central field (and differ from the uniform station's)."""
    arm = Arm(1.0, 1.0, 1.0, 1.0, payload=0.5)
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0.0, 1.0, 101)
    platform = gradient_alone(R_LEO)
    ds = rrplane.sweep(arm, platform, law, t, {"A1": [0.5, 1.0]}, frame=frame)
    for a1 in (0.5, 1.0):
        r = inverse_dynamics(arm, platform, rrplane.Cycloidal(a1, 2.0, 2 * math.pi), t,
                             frame=frame)
        at = ds.sel(A1=a1)
        assert float(at["M1_peak"]) == pytest.approx(float(np.max(np.abs(r.M1))), rel=1e-14)
        assert float(at["M2_peak"]) == pytest.approx(float(np.max(np.abs(r.M2))), rel=1e-14)
    station = Platform.station(400e3, field="central")
    ds = rrplane.sweep(arm, station, law, t, {"A1": [1.0]}, frame=frame)
    r = inverse_dynamics(arm, station, law, t, frame=frame)
    assert float(ds["M1_peak"][0]) == pytest.approx(float(np.max(np.abs(r.M1))), rel=1e-14)


# --------------------------------------------------------------------------------------------
# 6. Validation
# --------------------------------------------------------------------------------------------


def test_gradient_needs_a_radius() -> None:
    """A gradient with O on the body's centre is refused, naming the radius."""
    with pytest.raises(ParameterError, match=r"^radius = 0"):
        Platform(central_mu=1e14)
    with pytest.raises(ParameterError, match=r"^central_mu = -1"):
        Platform(radius=1.0, central_mu=-1.0)
    with pytest.raises(ParameterError, match=r"^central_mu = (inf|nan)"):
        Platform(radius=1.0, central_mu=math.inf)


def test_station_field_must_be_uniform_or_central() -> None:
    """An unknown field kind is refused, naming ``field`` (or the deprecated ``gravity``)."""
    with pytest.raises(ParameterError, match=r"^field = 'bogus'"):
        Platform.station(400e3, field="bogus")
    with pytest.warns(DeprecationWarning), pytest.raises(ParameterError,
                                                         match=r"^gravity = 'bogus'"):
        Platform.station(400e3, gravity="bogus")
