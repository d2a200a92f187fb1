"""The regressor, identification by least squares, and the sweep's fast path (docs/theory.md
§17).

References, independent of the code under test: the closed form through
``rrplane.inverse_dynamics`` (separate code from the core's regressor), the base parameters
computed here by hand from §3.1, the chi-square distribution of the normalized estimation
error (SciPy), and the sweep's direct path (``linear=False``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

import rrplane
from rrplane import _core
from rrplane.dynamics.inverse import _inputs

ARM = rrplane.Arm(0.9, 0.7, 1.3, 0.6, c1=0.35, c2=0.3, J1=0.04, J2=0.02, payload=0.25)
T = np.linspace(0.0, 1.2, 301)
PLATFORMS = {
    "fixed": rrplane.Platform.fixed(),
    "rotating": rrplane.Platform.rotating(0.8),
    "spin-up": rrplane.Platform.spin_up(1.5, duration=2.0, radius=0.4),
    "station": rrplane.Platform.station(altitude=400e3),
    "general": rrplane.Platform(0.5, 1.1, (0.3, -2.0), omega_dot=-0.2),
}
MOTIONS = {
    "cycloidal": rrplane.Cycloidal(1.0, -2.0, 2 * np.pi, phi10=0.3, phi20=-0.4),
    "point-to-point": rrplane.PointToPoint(0.8, 1.5, 1.0, profile="poly345", phi10=0.1),
}


def hand_base(l1: float, l2: float, m1: float, m2: float, c1: float, c2: float, j1: float,
              j2: float, mp: float) -> np.ndarray:
    """§3.1's A11, A22, K1, K2 (A12 = l1 K2)."""
    return np.array([m1 * c1**2 + j1 + (m2 + mp) * l1**2, m2 * c2**2 + j2 + mp * l2**2,
                     m1 * c1 + (m2 + mp) * l1, m2 * c2 + mp * l2])


def test_base_parameters_are_the_coefficients_of_3_1() -> None:
    got = rrplane.base_parameters(ARM)
    np.testing.assert_allclose(got, hand_base(0.9, 0.7, 1.3, 0.6, 0.35, 0.3, 0.04, 0.02, 0.25),
                               rtol=1e-15)
    homogeneous = rrplane.base_parameters(rrplane.Arm(1.0, 0.5, 2.0, np.array([1.0, 3.0])))
    for i, m2 in enumerate((1.0, 3.0)):
        np.testing.assert_allclose(homogeneous[i], hand_base(1.0, 0.5, 2.0, m2, 0.5, 0.25,
                                                             2.0 / 12, m2 * 0.25 / 12, 0.0),
                                   rtol=1e-15)


@pytest.mark.parametrize("plat", PLATFORMS)
@pytest.mark.parametrize("law", MOTIONS)
def test_y_pi_is_the_inverse_dynamics(plat: str, law: str) -> None:
    p, m = PLATFORMS[plat], MOTIONS[law]
    reg = rrplane.regressor(ARM, p, m, T)
    assert reg.Y.shape == (T.size, 2, 4) and reg.names == ("A11", "A22", "K1", "K2")
    m1, m2 = reg.torques(rrplane.base_parameters(ARM))
    ref = rrplane.inverse_dynamics(ARM, p, m, T)
    scale = max(np.abs(ref.M1).max(), np.abs(ref.M2).max())
    assert np.abs(m1 - ref.M1).max() <= 1e-12 * scale
    assert np.abs(m2 - ref.M2).max() <= 1e-12 * scale


def test_regressor_of_a_batch_and_of_joint_states() -> None:
    """Y depends on l1 and the motion only: one Y serves every arm of that l1."""
    arms = rrplane.Arm(0.9, np.array([0.5, 0.7, 1.0]), np.array([[1.0], [2.0]]), 0.6,
                       payload=0.3)
    p = PLATFORMS["general"]
    states = MOTIONS["cycloidal"].states(T)
    reg = rrplane.regressor(arms, p, states, T)
    assert reg.Y.shape == (2, 3, T.size, 2, 4)
    np.testing.assert_array_equal(reg.Y[1, 2], reg.Y[0, 0])
    m1, m2 = reg.torques(rrplane.base_parameters(arms))
    ref = rrplane.inverse_dynamics(arms, p, states, T)
    scale = np.abs(ref.M1).max()
    assert np.abs(m1 - ref.M1).max() <= 1e-12 * scale
    assert np.abs(m2 - ref.M2).max() <= 1e-12 * scale


def test_regressor_refuses_what_is_not_linear() -> None:
    central = rrplane.Platform.station(altitude=400e3, field="central")
    with pytest.raises(rrplane.ParameterError, match="central_mu"):
        rrplane.regressor(ARM, central, MOTIONS["cycloidal"], T)
    free = rrplane.Platform.free(inertia=50.0)
    with pytest.raises(rrplane.ParameterError, match="free platform"):
        rrplane.regressor(ARM, free, MOTIONS["cycloidal"], T)
    with pytest.raises(rrplane.ShapeError, match="last axis of 4"):
        rrplane.regressor(ARM, PLATFORMS["fixed"], MOTIONS["cycloidal"], T).torques([1.0, 2.0])


def test_identify_recovers_a_simulated_arm_to_the_expected_accuracy() -> None:
    """The normalized errors of 300 noise draws follow chi-square with 4 degrees of freedom."""
    p, m = PLATFORMS["general"], MOTIONS["cycloidal"]
    truth = hand_base(0.9, 0.7, 1.3, 0.6, 0.35, 0.3, 0.04, 0.02, 0.25)
    clean = rrplane.inverse_dynamics(ARM, p, m, T)
    # The arm given to identify has other inertial parameters: only l1 (and the reach) enter.
    other = rrplane.Arm(0.9, 0.7, 5.0, 5.0)
    sigma = 0.05
    rng = np.random.default_rng(20261212)
    chi2 = []
    for _ in range(300):
        e1, e2 = rng.normal(0.0, sigma, (2, T.size))
        est = rrplane.identify(other, p, m, T, clean.M1 + e1, clean.M2 + e2, sigma=sigma)
        d = est.params - truth
        chi2.append(float(d @ np.linalg.solve(est.covariance, d)))
    assert stats.kstest(chi2, stats.chi2(4).cdf).pvalue > 1e-3
    assert abs(np.mean(chi2) - 4.0) < 4 * math.sqrt(8 / 300)
    # One draw with sigma estimated from the residuals: close to the true sigma, and the
    # estimate within 5 standard errors of the truth in every parameter.
    e1, e2 = rng.normal(0.0, sigma, (2, T.size))
    est = rrplane.identify(other, p, m, T, clean.M1 + e1, clean.M2 + e2)
    assert abs(est.sigma / sigma - 1) < 0.15
    assert np.all(np.abs(est.params - truth) < 5 * est.std)
    assert set(est.as_dict()) == set(rrplane.BASE_NAMES)
    assert est.residuals.shape == (2, T.size)


def test_identify_errors() -> None:
    p, m = PLATFORMS["general"], MOTIONS["cycloidal"]
    clean = rrplane.inverse_dynamics(ARM, p, m, T)
    with pytest.raises(rrplane.ShapeError, match="M2: expected shape"):
        rrplane.identify(ARM, p, m, T, clean.M1, clean.M2[:-1])
    with pytest.raises(rrplane.ParameterError, match="must be finite"):
        rrplane.identify(ARM, p, m, T, np.full(T.size, np.nan), clean.M2)
    with pytest.raises(rrplane.ParameterError, match="sigma"):
        rrplane.identify(ARM, p, m, T, clean.M1, clean.M2, sigma=-1.0)
    # At rest on a fixed platform without field nothing is excited: rank 0; moving on it,
    # the first moments are not excited either (no field, no platform motion): rank 3.
    zero = np.zeros(T.size)
    fixed = PLATFORMS["fixed"]
    for law in (rrplane.Cycloidal(0.0, 0.0, 1.0), m):
        with pytest.raises(rrplane.ParameterError, match="rank"):
            rrplane.identify(ARM, fixed, law, T, zero, zero)


def _reduce(arm: rrplane.Arm, p: rrplane.Platform, m: object, t: np.ndarray,
            linear: bool) -> dict[str, np.ndarray]:
    n, _, a, pc, mc, tt = _inputs(arm, p, m, t)  # type: ignore[arg-type]
    return _core.reduce_inverse((n, a, pc, mc, tt), linear=linear)


@pytest.mark.parametrize("plat", ["fixed", "spin-up", "station", "general"])
def test_sweep_fast_path_is_the_direct_path(plat: str) -> None:
    """A grid over m1 x m2 x payload x J2 (and c1): the regressor's path against the direct."""
    p = PLATFORMS[plat]
    m1 = np.array([0.5, 1.0, 2.0])[:, None, None, None]
    m2 = np.array([0.3, 0.9])[None, :, None, None]
    mp = np.array([0.0, 0.4, 1.1])[None, None, :, None]
    j2 = np.array([0.01, 0.05])[None, None, None, :]
    arms = rrplane.Arm(0.9, 0.7, m1, m2, payload=mp, J2=j2, c1=0.3)
    t = np.linspace(0.0, 1.0, 203)
    for m in MOTIONS.values():
        fast = _reduce(arms, p, m, t, linear=True)
        direct = _reduce(arms, p, m, t, linear=False)
        for name in _core.REDUCTIONS:
            # net_work nearly cancels (rest to rest): measured on the scale of the work.
            ref = direct["work" if name == "net_work" else name]
            scale = max(np.abs(ref).max(), 1e-300)
            assert np.abs(fast[name] - direct[name]).max() <= 1e-12 * scale, name
    # The public sweep takes the same path: its result against the direct path too.
    ds = rrplane.sweep(rrplane.Arm(0.9, 0.7, 1.0, 1.0), p, MOTIONS["cycloidal"], t,
                       {"m1": [0.5, 2.0], "m2": [0.3, 0.9], "payload": [0.0, 1.1],
                        "J2": [0.01, 0.05]})
    direct = _reduce(rrplane.Arm(0.9, 0.7, m1[[0, 2]], m2, payload=mp[:, :, [0, 2]], J2=j2),
                     p, MOTIONS["cycloidal"], t, linear=False)
    ref = direct["M1_rms"].reshape(2, 2, 2, 2)
    np.testing.assert_allclose(ds["M1_rms"].values, ref, rtol=1e-12)


def test_sweep_fast_path_keeps_the_nonfinite_rules() -> None:
    """A design whose torques overflow is redone by the direct path: same NaN/inf and flag."""
    arms = rrplane.Arm(0.9, 0.7, np.array([1.0, 1e300, 1e308]), 0.6)
    p, m = PLATFORMS["general"], MOTIONS["cycloidal"]
    fast = _reduce(arms, p, m, T, linear=True)
    direct = _reduce(arms, p, m, T, linear=False)
    # 1e300: finite torques whose squares overflow (M1_rms infinite, not flagged); 1e308:
    # infinite torques (flagged).
    assert fast["nonfinite"].tolist() == direct["nonfinite"].tolist() == [0.0, 0.0, 1.0]
    for name in _core.REDUCTIONS:
        np.testing.assert_array_equal(fast[name][1:], direct[name][1:])
        np.testing.assert_allclose(fast[name][0], direct[name][0], rtol=1e-12)
