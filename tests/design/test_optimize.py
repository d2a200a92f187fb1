"""optimize_motion (docs/theory.md §20.3) against known optima and its own gradients.

Known optima: with a vanishing second bar on a fixed platform without field, the torque of
joint 1 is I_O phi1'' and the minimum-energy rest-to-rest move is the cubic 3 tau^2 - 2 tau^3;
the minimum-peak move approaches the bang-bang profile's 4 A1 I_O / T^2 from above. The
gradients the optimizer is given are checked against central differences of the objective.
"""

from __future__ import annotations

import numpy as np
import pytest

import rrplane
from rrplane.design.optimize import _objective_value, _Problem, _smooth_gradient
from rrplane.model.spline import free_count, rest_to_rest
from rrplane.paper import presets

# A vanishing second bar: m2, J2 tiny (I_O = A11 = (m1/3 + m2) l1^2 -> 1/3 kg m^2).
THIN = rrplane.Arm(1.0, 1.0, 1.0, 1e-9, J2=1e-12)
I_O = 1.0 / 3.0 + 1e-9
FIXED = rrplane.Platform.fixed()


def wiggly_initial(knots: int, smooth: bool = False) -> rrplane.SplineLaw:
    """A start far from every optimum: an admissible but lopsided profile."""
    n = free_count(knots, smooth)
    x = np.linspace(-0.3, 1.4, n) ** 2
    c = rest_to_rest(x, knots, smooth)
    return rrplane.SplineLaw(1.0, 1.0, 1.0, c, c)


def test_minimum_energy_is_the_cubic() -> None:
    res = rrplane.optimize_motion(THIN, FIXED, 1.2, 0.0, 1.5, objective="energy",
                                  initial=wiggly_initial(8))
    tau = np.linspace(0, 1, 201)
    s = res.law.profiles(tau)[0][0]
    assert np.max(np.abs(s - (3 * tau ** 2 - 2 * tau ** 3))) < 1e-3
    # the cubic's energy by hand: int (I A s''/T^2)^2 dt = I^2 A^2 / T^3 int_0^1 (6 - 12 tau)^2
    want = I_O ** 2 * 1.2 ** 2 / 1.5 ** 3 * 12.0
    assert res.value == pytest.approx(want, rel=2e-4)  # trapezoid on 201 samples
    assert res.success


def test_minimum_peak_approaches_bang_bang_from_above() -> None:
    a1, t = 1.0, 1.0
    bang = 4 * a1 * I_O / t ** 2
    res = rrplane.optimize_motion(THIN, FIXED, a1, 0.0, t, objective="peak")
    # M1 is piecewise linear between knots here and every knot is a sample, so the sampled
    # peak is the true one: never below the bang-bang bound, and within 5 % of it.
    fine = np.linspace(0, t, 4001)
    peak = np.max(np.abs(rrplane.inverse_dynamics(THIN, FIXED, res.law, fine).M1))
    assert bang * (1 - 1e-9) <= peak <= 1.05 * bang
    assert res.value == pytest.approx(peak, rel=1e-9)
    # and far below the best textbook profile (trapezoidal, 4.5 A I/T^2)
    assert res.value < res.reports[res.best_textbook].objective


@pytest.mark.parametrize("objective", ["energy", "rms", "angular_impulse"])
def test_gradients_match_differences(objective: str) -> None:
    arm = rrplane.Arm(1.0, 0.8, 1.2, 0.9, payload=0.3)
    platform = rrplane.Platform(0.9, 0.6, (0.2, -1.5), omega_dot=0.2)
    res = rrplane.optimize_motion(arm, platform, 0.8, 1.1, 1.3, objective=objective, knots=4,
                                  maxiter=1, over=("profile", "start"))
    assert res.evaluations >= 1
    from rrplane.design.optimize import _trapezoid
    from rrplane.model.spline import basis, rest_to_rest_jacobian

    t = np.linspace(0, 1.3, 41)
    p = _Problem(arm=arm, platform=platform, amp=(0.8, 1.1), duration=1.3, start=(0.1, 0.2),
                 knots=4, smooth=False, vary_start=True, objective=objective, t=t,
                 weights=_trapezoid(t), basis=basis(4, t / 1.3),
                 zmap=rest_to_rest_jacobian(4, False), delta=0.05)
    rng = np.random.default_rng(2)
    v = np.concatenate([rng.normal(0.5, 0.3, 2 * free_count(4)), [0.1, 0.2]])
    s, g = p.evaluate(v)
    grad = _smooth_gradient(p, s, g)
    for j in range(v.size):
        def f(h: float, j: int = j) -> float:
            w = v.copy()
            w[j] += h
            return _objective_value(p, p.evaluate(w)[0], smoothed=True)

        h = 1e-4
        d1 = (f(h) - f(-h)) / (2 * h)
        d2 = (f(h / 2) - f(-h / 2)) / h
        assert grad[j] == pytest.approx((4 * d2 - d1) / 3, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("kind, platform", presets.paper_platforms())
def test_paper_case_beats_every_textbook_profile(kind: str, platform: rrplane.Platform) -> None:
    arm = presets.paper_arm()
    res = rrplane.optimize_motion(arm, platform, 1.0, 2.0, 1.0, objective="peak")
    best = res.reports[res.best_textbook].objective
    assert res.value < best
    # the report's figures are the law's own torques
    r = rrplane.inverse_dynamics(arm, platform, res.law, res.t)
    assert res.reports["optimal"].M1_peak == pytest.approx(np.max(np.abs(r.M1)), rel=1e-12)
    cyc = rrplane.inverse_dynamics(arm, platform, presets.paper_law(), res.t)
    assert res.reports["cycloidal"].M2_peak == pytest.approx(np.max(np.abs(cyc.M2)), rel=1e-9)


def test_optimizing_the_start_pose_never_loses() -> None:
    arm = presets.paper_arm()
    platform = rrplane.Platform(0.0, 0.0, (0.0, -9.81))
    fixed = rrplane.optimize_motion(arm, platform, 1.0, 1.0, 1.0, objective="energy", knots=5)
    free = rrplane.optimize_motion(arm, platform, 1.0, 1.0, 1.0, objective="energy", knots=5,
                                   over=("profile", "start"))
    assert free.value <= fixed.value * (1 + 1e-9)
    assert (free.law.phi10, free.law.phi20) != (0.0, 0.0)


def test_f_peak_and_smooth_profiles() -> None:
    arm = presets.paper_arm()
    platform = rrplane.Platform(1.0, 0.5)
    res = rrplane.optimize_motion(arm, platform, 1.0, 2.0, 1.0, objective="F_peak", knots=6,
                                  smooth=True)
    assert res.value <= res.reports[res.best_textbook].objective * (1 + 1e-9)
    st = res.law.states(np.array([0.0, 1.0]))
    np.testing.assert_allclose([st.ddphi1, st.ddphi2], 0.0, atol=1e-9)  # zero end accelerations


@pytest.mark.parametrize("kwargs, match", [
    ({"objective": "speed"}, "objective"),
    ({"over": ("start",)}, "over"),
    ({"over": 3}, "over"),
    ({"knots": 0}, "knots"),
    ({"knots": 30}, "knots"),
    ({"knots": 2, "smooth": True}, "knots"),
    ({"samples": 3}, "samples"),
    ({"initial": wiggly_initial(5)}, "initial"),
])
def test_bad_arguments_are_refused(kwargs: dict, match: str) -> None:
    with pytest.raises(rrplane.ParameterError, match=match):
        rrplane.optimize_motion(presets.paper_arm(), FIXED, 1.0, 2.0, 1.0, **kwargs)


def test_bad_models_are_refused() -> None:
    with pytest.raises(rrplane.ParameterError, match="free"):
        rrplane.optimize_motion(presets.paper_arm(), rrplane.Platform.free(inertia=10.0),
                                1.0, 1.0, 1.0)
    with pytest.raises(rrplane.ParameterError, match="one design"):
        rrplane.optimize_motion(rrplane.Arm([1.0, 2.0], 1.0, 1.0, 1.0), FIXED, 1.0, 1.0, 1.0)
    with pytest.raises(rrplane.ParameterError, match="duration"):
        rrplane.optimize_motion(presets.paper_arm(), FIXED, 1.0, 1.0, -1.0)


def test_never_worse_than_the_start() -> None:
    """SLSQP's last iterate after a failed line search was 5x worse than the start cubic (the
    adversarial pass's case): the result is the best point evaluated."""
    platform = rrplane.Platform(-0.21487302649533913, 2.4594144381413847,
                                (-4.502378033592907, -3.1153844575170577),
                                omega_dot=0.9054554627880589)
    arm = rrplane.Arm(0.38552248433278347, 0.41808133222743854, 1.1805670808521942,
                      0.7927181025546302)
    a1, a2, d = -1.412444218869379, -1.235842711759583, 5.199141789369112
    res = rrplane.optimize_motion(arm, platform, a1, a2, d, objective="peak", knots=8)
    from rrplane.model.spline import cubic_coefficients

    c = cubic_coefficients(8)
    start = rrplane.inverse_dynamics(arm, platform, rrplane.SplineLaw(a1, a2, d, c, c), res.t)
    start_peak = max(np.max(np.abs(start.M1)), np.max(np.abs(start.M2)))
    assert res.value <= start_peak * (1 + 1e-12)
    mine = rrplane.inverse_dynamics(arm, platform, res.law, res.t)
    assert res.value == pytest.approx(max(np.max(np.abs(mine.M1)), np.max(np.abs(mine.M2))),
                                      rel=1e-12)


@pytest.mark.parametrize("knots, smooth", [(1, False), (3, True)])
def test_one_admissible_profile_needs_no_search(knots: int, smooth: bool) -> None:
    res = rrplane.optimize_motion(presets.paper_arm(), FIXED, 1.0, 2.0, 1.0, knots=knots,
                                  smooth=smooth, objective="energy")
    assert res.iterations == 0 and res.success
    s = res.law.profiles(np.array([0.0, 1.0]))
    np.testing.assert_allclose(s[:, 0, :], [[0.0, 1.0], [0.0, 1.0]], atol=1e-12)


def test_two_intervals_and_a_motionless_platform_drive() -> None:
    res = rrplane.optimize_motion(presets.paper_arm(), FIXED, 1.0, 2.0, 1.0, knots=2)
    assert res.value <= res.reports["optimal"].objective * (1 + 1e-12)
    # nothing moves: no torque, no load, objective 0 (the smoothing must not divide 0 by 0)
    still = rrplane.optimize_motion(presets.paper_arm(), FIXED, 0.0, 0.0, 1.0,
                                    objective="angular_impulse")
    assert still.value == 0.0


@pytest.mark.parametrize("kwargs, match", [
    ({"tol": float("nan")}, "tol"),
    ({"tol": -1.0}, "tol"),
    ({"tol": "a"}, "tol"),
    ({"maxiter": 10 ** 12}, "maxiter"),
    ({"initial": rrplane.PointToPoint(1.0, 1.0, 1.0)}, "initial"),
    ({"drives": (rrplane.Drive(gear=[1.0, 2.0]), rrplane.Drive())}, "one design"),
])
def test_more_bad_arguments_are_refused(kwargs: dict, match: str) -> None:
    with pytest.raises(rrplane.ParameterError, match=match):
        rrplane.optimize_motion(presets.paper_arm(), FIXED, 1.0, 2.0, 1.0, **kwargs)


def test_a_central_field_is_refused_naming_the_platform() -> None:
    with pytest.raises(rrplane.ParameterError, match="platform.*field='uniform'"):
        rrplane.optimize_motion(presets.paper_arm(),
                                rrplane.Platform.station(altitude=4e5, field="central"),
                                1.0, 2.0, 1.0)


def test_plot_optimal_draws_the_result_it_is_given() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from rrplane.plot import plot_optimal

    res = rrplane.optimize_motion(presets.paper_arm(), rrplane.Platform.rotating(1.0), 1.0, 2.0,
                                  1.0, knots=4)
    fig = plot_optimal(res)
    line = fig.axes[0].lines[0]  # the optimal law's M1, first drawn
    r = rrplane.inverse_dynamics(presets.paper_arm(), rrplane.Platform.rotating(1.0), res.law,
                                 res.t)
    np.testing.assert_allclose(line.get_ydata(), r.M1, rtol=1e-12)
    with pytest.raises(rrplane.ParameterError, match="result"):
        plot_optimal(None)  # type: ignore[arg-type]


def test_cli_optimize_prints_the_table_and_refuses_a_bad_plot(tmp_path: object) -> None:
    import subprocess
    import sys

    png = f"{tmp_path}/opt.png"
    argv = [sys.executable, "-m", "rrplane", "optimize", "--platform", "rotating", "--omega",
            "1", "--duration", "1", "--knots", "4", "--objective", "energy", "--plot", png]
    out = subprocess.run(argv, capture_output=True, text=True, check=True).stdout
    want = rrplane.optimize_motion(presets.paper_arm(), rrplane.Platform.rotating(1.0), 1.0,
                                   2.0, 1.0, knots=4, objective="energy")
    assert f"optimal energy: {want.value:.6g}" in out and "poly345" in out
    import os

    assert os.path.getsize(png) > 1000
    for bad in ("/nonexistent/dir/x.png", f"{tmp_path}/x.txt"):
        r = subprocess.run([*argv[:-1], bad], capture_output=True, text=True)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr


@pytest.mark.parametrize("objective", ["peak", "angular_impulse", "F_peak"])
def test_objectives_with_drives(objective: str) -> None:
    """With drives the peak is the motor side's and the loads include the rotors (their
    derivatives too): the result's value is recomputed from inverse dynamics by hand."""
    drives = (rrplane.Drive(gear=50.0, rotor_inertia=1e-4, efficiency=0.9),
              rrplane.Drive(gear=30.0, rotor_inertia=5e-5))
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=drives)
    platform = rrplane.Platform.rotating(1.0)
    res = rrplane.optimize_motion(presets.paper_arm(), platform, 1.0, 2.0, 1.0,
                                  objective=objective, drives=drives, knots=5)
    r = rrplane.inverse_dynamics(arm, platform, res.law, res.t, loads=True)
    w = np.zeros_like(res.t)
    w[:-1] += np.diff(res.t) / 2
    w[1:] += np.diff(res.t) / 2
    want = {"peak": max(np.max(np.abs(r.tau1)), np.max(np.abs(r.tau2))),
            "angular_impulse": w @ np.abs(r.loads.M0),
            "F_peak": np.max(np.hypot(r.loads.Fx, r.loads.Fy))}[objective]
    assert res.value == pytest.approx(want, rel=1e-10)
    assert res.value <= res.reports[res.best_textbook].objective * (1 + 1e-9)


def test_mass_matrix_with_drives_on_a_central_field() -> None:
    drives = (rrplane.Drive(gear=50.0, rotor_inertia=1e-4), rrplane.Drive(gear=30.0,
                                                                         rotor_inertia=5e-5))
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=drives)
    central = rrplane.Platform.station(altitude=4e5, field="central")
    np.testing.assert_allclose(rrplane.mass_matrix(arm, central, 0.3, 1.2),
                               rrplane.mass_matrix(arm, rrplane.Platform(), 0.3, 1.2),
                               rtol=1e-15)
