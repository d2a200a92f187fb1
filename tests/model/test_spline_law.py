"""The spline law (docs/theory.md §20.1-20.2) against SciPy's B-splines and closed forms.

The core evaluates the uniform cubic B-spline basis branch-free; SciPy's ``BSpline`` (de
Boor's recursion, an independent implementation) must give the same profiles, rates and
accelerations; a cubic polynomial must be reproduced exactly by its blossom coefficients; the
rest-to-rest map must satisfy the end conditions it is built from.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from scipy.interpolate import BSpline

import rrplane
from rrplane.model.spline import (
    MAX_KNOTS,
    basis,
    cubic_coefficients,
    free_count,
    free_of,
    rest_to_rest,
    rest_to_rest_jacobian,
)


def scipy_profile(c: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """s, s', s'' of coefficients c on K uniform intervals, by SciPy (knots (j-3)/K)."""
    k = c.size - 3
    knots = (np.arange(k + 7) - 3.0) / k
    spl = BSpline(knots, c, 3, extrapolate=False)
    return np.stack([spl(tau), spl.derivative(1)(tau), spl.derivative(2)(tau)])


def random_profile(rng: np.random.Generator, knots: int, smooth: bool) -> np.ndarray:
    return rest_to_rest(rng.normal(0.5, 0.6, free_count(knots, smooth)), knots, smooth)


@pytest.mark.parametrize("knots", [1, 2, 3, 8, 17, MAX_KNOTS])
def test_basis_matches_scipy_and_sums_to_one(knots: int) -> None:
    tau = np.linspace(0.0, 1.0, 97)
    b, db, ddb = basis(knots, tau)
    assert b.shape == (97, knots + 3)
    # partition of unity and its derivatives (a property of any B-spline basis)
    np.testing.assert_allclose(b.sum(axis=1), 1.0, atol=1e-13)
    np.testing.assert_allclose(db.sum(axis=1), 0.0, atol=1e-10 * knots)
    np.testing.assert_allclose(ddb.sum(axis=1), 0.0, atol=1e-9 * knots ** 2)
    for k in range(knots + 3):
        e = np.zeros(knots + 3)
        e[k] = 1.0
        want = np.nan_to_num(scipy_profile(e, tau))
        for got, w, scale in zip((b[:, k], db[:, k], ddb[:, k]), want, (1, knots, knots ** 2),
                                 strict=True):
            np.testing.assert_allclose(got, w, atol=1e-12 * scale)


@pytest.mark.parametrize("knots", [1, 4, 8, MAX_KNOTS])
def test_cubic_blossom_reproduces_the_cubic(knots: int) -> None:
    c = cubic_coefficients(knots)
    law = rrplane.SplineLaw(1.0, 1.0, 1.0, c, c)
    tau = np.linspace(0, 1, 61)
    s = law.profiles(tau)[0]
    np.testing.assert_allclose(s[0], 3 * tau ** 2 - 2 * tau ** 3, atol=1e-13)
    np.testing.assert_allclose(s[1], 6 * tau - 6 * tau ** 2, atol=1e-11)
    np.testing.assert_allclose(s[2], 6 - 12 * tau, atol=1e-9)


@pytest.mark.parametrize("smooth", [False, True])
def test_rest_to_rest_end_conditions(smooth: bool) -> None:
    rng = np.random.default_rng(3)
    for knots in (1, 2, 3, 5, 8, 29):
        if smooth and knots < 3:
            continue
        c = random_profile(rng, knots, smooth)
        s = scipy_profile(c, np.array([0.0, 1.0 - 1e-15]))
        np.testing.assert_allclose(s[:2, 0], [0.0, 0.0], atol=1e-12)
        np.testing.assert_allclose(s[:2, 1], [1.0, 0.0], atol=1e-10)
        if smooth:
            np.testing.assert_allclose(s[2], 0.0, atol=1e-8)
        # the map is affine with the Jacobian given
        z = rest_to_rest_jacobian(knots, smooth)
        x = rng.normal(size=free_count(knots, smooth))
        base = rest_to_rest(np.zeros_like(x), knots, smooth)
        np.testing.assert_allclose(rest_to_rest(x, knots, smooth), base + z @ x, atol=1e-14)
        assert z.shape[1] == 0 or np.linalg.matrix_rank(z) == z.shape[1]
        np.testing.assert_allclose(free_of(rest_to_rest(x, knots, smooth), knots, smooth), x,
                                   atol=1e-14)


def test_states_match_scipy_with_chain_rule_and_holds() -> None:
    rng = np.random.default_rng(7)
    c1, c2 = random_profile(rng, 6, False), random_profile(rng, 6, True)
    a, d, p0 = (0.8, -1.3), 1.7, (0.2, -0.4)
    law = rrplane.SplineLaw(*a, d, c1, c2, phi10=p0[0], phi20=p0[1])
    t = np.concatenate([[-0.5], np.linspace(0, d, 41), [d + 0.3]])
    s_ = law.states(t)
    st = (s_.phi1, s_.phi2, s_.dphi1, s_.dphi2, s_.ddphi1, s_.ddphi2)
    for i, c in enumerate((c1, c2)):
        inner = t[1:-1]
        s = scipy_profile(c, np.minimum(inner / d, 1 - 1e-16))
        ang, rate, acc = st[i], st[2 + i], st[4 + i]
        np.testing.assert_allclose(ang[1:-1], p0[i] + a[i] * s[0], atol=1e-12)
        np.testing.assert_allclose(rate[1:-1], a[i] * s[1] / d, atol=1e-11)
        np.testing.assert_allclose(acc[1:-1], a[i] * s[2] / d ** 2, atol=1e-9)
        assert ang[0] == p0[i] and rate[0] == 0 and acc[0] == 0
        assert abs(ang[-1] - (p0[i] + a[i])) < 1e-12 and rate[-1] == 0 and acc[-1] == 0


def test_torques_equal_those_of_the_same_states() -> None:
    rng = np.random.default_rng(11)
    c1, c2 = random_profile(rng, 5, False), random_profile(rng, 5, False)
    law = rrplane.SplineLaw(0.9, 1.4, 2.0, c1, c2, phi10=0.3)
    arm = rrplane.Arm(1.1, 0.7, 2.0, 1.2, payload=0.4)
    t = np.linspace(0, 2.0, 57)
    states = law.states(t)
    for platform in (rrplane.Platform(gravity=(0.0, -9.81)),
                     rrplane.Platform(0.8, 2.0, (0.3, -1.0), omega_dot=0.1),
                     rrplane.Platform.station(altitude=4e5, field="uniform")):
        for frame in ("inertial", "platform"):
            a = rrplane.inverse_dynamics(arm, platform, law, t, frame=frame, loads=True)
            b = rrplane.inverse_dynamics(arm, platform, states, t, frame=frame, loads=True)
            np.testing.assert_allclose(a.M1, b.M1, rtol=1e-13, atol=1e-13)
            np.testing.assert_allclose(a.loads.Fx, b.loads.Fx, rtol=1e-13, atol=1e-12)


def test_feedforward_reproduces_the_spline() -> None:
    rng = np.random.default_rng(5)
    c1, c2 = random_profile(rng, 4, True), random_profile(rng, 4, True)
    law = rrplane.SplineLaw(0.7, -0.9, 1.5, c1, c2)
    arm = rrplane.Arm(1.0, 0.8, 1.5, 1.0)
    platform = rrplane.Platform(0.6, 1.0)
    t = np.linspace(0, 1.5, 31)
    sim = rrplane.simulate(arm, platform, rrplane.Feedforward(law), t, rtol=1e-11, atol=1e-12)
    s_ = law.states(t)
    st = (s_.phi1, s_.phi2, s_.dphi1, s_.dphi2, s_.ddphi1, s_.ddphi2)
    np.testing.assert_allclose(sim.phi1, st[0], atol=1e-8)
    np.testing.assert_allclose(sim.dphi2, st[3], atol=1e-7)


def test_derivatives_by_law_parameters_against_differences() -> None:
    c = cubic_coefficients(6)
    c2 = rest_to_rest(np.linspace(0.1, 0.9, free_count(6)), 6)
    arm = rrplane.Arm(1.0, 0.6, 1.0, 0.8)
    platform = rrplane.Platform(0.7, 0.5, (0.0, -2.0))
    t = np.linspace(0.05, 1.9, 23)

    def law(**kw: float) -> rrplane.SplineLaw:
        p = {"A1": 0.6, "A2": 1.1, "duration": 2.0, "phi10": 0.2, "phi20": -0.1, **kw}
        return rrplane.SplineLaw(p["A1"], p["A2"], p["duration"], c, c2, phi10=p["phi10"],
                                 phi20=p["phi20"])

    names = ("A1", "A2", "duration", "phi10", "phi20")
    res = rrplane.inverse_dynamics(arm, platform, law(), t, wrt=names)
    base = {"A1": 0.6, "A2": 1.1, "duration": 2.0, "phi10": 0.2, "phi20": -0.1}
    for n in names:
        def f(h: float, n: str = n) -> np.ndarray:
            return rrplane.inverse_dynamics(arm, platform, law(**{n: base[n] + h}), t).M2

        h = 1e-3
        d1 = (f(h) - f(-h)) / (2 * h)
        d2 = (f(h / 2) - f(-h / 2)) / h
        richardson = (4 * d2 - d1) / 3
        np.testing.assert_allclose(res.grad[n].M2, richardson, rtol=1e-7, atol=1e-8)
    with pytest.raises(rrplane.ParameterError, match="omega0"):
        rrplane.inverse_dynamics(arm, platform, law(), t, wrt=("omega0",))


@pytest.mark.parametrize("bad, match", [
    (np.zeros(3), "coef1"),
    (np.zeros(33), "coef1"),
    (np.full(7, np.nan), "coef1"),
    (np.zeros((2, 7)), "coef1"),
    (cubic_coefficients(4) + 0.01, "coef1"),
    ("abc", "coef1"),
])
def test_bad_coefficients_are_refused_by_name(bad: object, match: str) -> None:
    with pytest.raises(rrplane.ParameterError, match=match):
        rrplane.SplineLaw(1.0, 1.0, 1.0, bad, cubic_coefficients(4))  # type: ignore[arg-type]


def test_mismatched_counts_and_values_are_refused() -> None:
    with pytest.raises(rrplane.ParameterError, match="coef2"):
        rrplane.SplineLaw(1.0, 1.0, 1.0, cubic_coefficients(4), cubic_coefficients(5))
    with pytest.raises(rrplane.ParameterError, match="duration"):
        rrplane.SplineLaw(1.0, 1.0, -1.0, cubic_coefficients(4), cubic_coefficients(4))
    with pytest.raises(rrplane.ParameterError, match="knots"):
        rest_to_rest(np.zeros(1), 2, smooth=True)
    with pytest.raises(rrplane.ParameterError, match="free"):
        rest_to_rest(np.zeros(3), 8)


def test_pickle_repr_and_with_params() -> None:
    law = rrplane.SplineLaw([0.5, 0.6], 1.0, 2.0, cubic_coefficients(3), cubic_coefficients(3))
    back = pickle.loads(pickle.dumps(law))
    t = np.linspace(0, 2, 9)
    np.testing.assert_array_equal(back.states(t).phi1, law.states(t).phi1)
    assert "SplineLaw(" in repr(law) and "knots=3" in repr(law)
    longer = law.with_params(duration=4.0)
    np.testing.assert_allclose(longer.states(2 * t).phi1, law.states(t).phi1, atol=1e-14)
    with pytest.raises(rrplane.ParameterError, match="omega0"):
        law.with_params(omega0=1.0)


def test_duration_derivative_on_a_knot() -> None:
    # A sample on a knot: the pure cubic has no jump in its third derivative there, so the
    # derivative is the exact one; a general spline gets the one-sided one for a shortening
    # duration (docs/theory.md §20.1).
    arm, platform = rrplane.Arm(1, 1, 1, 1), rrplane.Platform.fixed()
    t = np.array([0.25, 0.5, 0.8])  # 0.25 and 0.5 are knots of K = 8 at T = 1
    for c, side in ((cubic_coefficients(8), 0), (rest_to_rest(np.linspace(0.3, 1.2, 7), 8), -1)):
        def m1(d: float, c: np.ndarray = c) -> np.ndarray:
            return rrplane.inverse_dynamics(arm, platform, rrplane.SplineLaw(1.0, 0.5, d, c, c),
                                            t).M1

        got = rrplane.inverse_dynamics(arm, platform, rrplane.SplineLaw(1.0, 0.5, 1.0, c, c), t,
                                       wrt=("duration",)).grad["duration"].M1
        h = 1e-6
        want = (m1(1 + h) - m1(1 - h)) / (2 * h) if side == 0 else (m1(1.0) - m1(1 - h)) / h
        np.testing.assert_allclose(got, want, rtol=1e-4, atol=1e-4)
