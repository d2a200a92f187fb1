"""What an optimal motion costs beyond its objective, and its joint limits (docs/theory.md §20.4).

Every figure of a LawReport is recomputed here independently: the overshoots and peak speeds
with numpy from the law's own states on a dense grid of 20001 times, the torque jumps against
inverse dynamics of the arm held at rest in the end poses, the motors' figures from inverse
dynamics; the joint limits are checked on 20001 samples of the optimized path (and the spline's
exact extremes) to 1e-9 rad.
"""

from __future__ import annotations

import subprocess
import sys
from typing import Any

import numpy as np
import pytest

import rrplane
from rrplane.design._costs import as_joint_limits, spline_range
from rrplane.model.spline import free_count, rest_to_rest

# The README's design study: a payload arm on a turntable, A2 = -0.8 rad against A1 = 1 rad.
TABLE = rrplane.Platform.rotating(0.5)
ARM = rrplane.Arm(l1=1.0, l2=0.8, m1=2.0, m2=1.0, payload=0.5)
MOVE = (1.0, -0.8, 1.0)
DRIVES = (rrplane.Drive(gear=100.0, rotor_inertia=2.6e-5, efficiency=0.8),
          rrplane.Drive(gear=50.0, rotor_inertia=1.4e-5, efficiency=0.8))
N_DENSE = 20001


def laws(res: rrplane.OptimalMotion) -> dict[str, Any]:
    """Every law a result reports, rebuilt from its public fields."""
    a1, a2, d = float(res.law.A1), float(res.law.A2), float(res.law.duration)
    out: dict[str, Any] = {"optimal": res.law}
    for name in rrplane.PROFILES:
        out[name] = rrplane.PointToPoint(a1, a2, d, profile=name, phi10=res.start[0],
                                         phi20=res.start[1])
    return out


def beyond(x: np.ndarray, a: float, b: float) -> float:
    lo, hi = min(a, b), max(a, b)
    return float(max(0.0, x.max() - hi, lo - x.min()))


def check_report(res: rrplane.OptimalMotion, arm: rrplane.Arm,
                 platform: rrplane.Platform) -> None:
    """Each report's costs against numpy on a dense grid and inverse dynamics at rest."""
    d = float(res.law.duration)
    fine = np.linspace(0.0, d, N_DENSE)
    drives = arm.drives is not None
    for name, law in laws(res).items():
        rep = res.reports[name]
        st = law.states(fine)
        p10, p20 = float(law.phi10), float(law.phi20)
        a1, a2 = float(law.A1), float(law.A2)
        q2 = st.phi2 - st.phi1
        # the report finds the exact extremes: never less than the dense grid's, and close
        for got, want in ((rep.overshoot1, beyond(st.phi1, p10, p10 + a1)),
                          (rep.overshoot2, beyond(st.phi2, p20, p20 + a2)),
                          (rep.overshoot_q2, beyond(q2, p20 - p10, p20 - p10 + a2 - a1))):
            assert want - 1e-12 <= got <= want + 1e-6, name
        for got, v in ((rep.qdot1_peak, st.dphi1), (rep.qdot2_peak, st.dphi2 - st.dphi1)):
            assert got == pytest.approx(np.max(np.abs(v)), rel=1e-4), name
        r = rrplane.inverse_dynamics(arm, platform, law, res.t)
        keys = ("tau1", "tau2") if drives else ("M1", "M2")
        for got, i, pose in ((rep.jump_start, 0, (p10, p20)),
                             (rep.jump_end, -1, (p10 + a1, p20 + a2))):
            rest = rrplane.JointStates([pose[0]], [pose[1]], [0.0], [0.0], [0.0], [0.0])
            held = rrplane.inverse_dynamics(arm, platform, rest, res.t[[i]])
            want = max(abs(getattr(r, k)[i] - getattr(held, k)[0]) for k in keys)
            assert got == pytest.approx(want, rel=1e-12, abs=1e-12), name
        if drives:
            rd = rrplane.inverse_dynamics(arm, platform, law, fine)
            assert rep.w1_peak == pytest.approx(np.max(np.abs(rd.w1)), rel=1e-4)
            assert rep.w2_peak == pytest.approx(np.max(np.abs(rd.w2)), rel=1e-4)
            h = np.diff(res.t)
            for got, x in ((rep.tau1_rms, r.tau1), (rep.tau2_rms, r.tau2)):
                want = np.sqrt(np.sum(h * (x[1:] ** 2 + x[:-1] ** 2) / 2) / d)
                assert got == pytest.approx(want, rel=1e-12), name
        else:
            assert rep.w1_peak is None and rep.tau1_rms is None


def test_the_readme_case_reports_what_the_peak_optimum_costs() -> None:
    res = rrplane.optimize_motion(ARM, TABLE, *MOVE, objective="peak")
    check_report(res, ARM, TABLE)
    opt, best = res.reports["optimal"], res.reports[res.best_textbook]
    assert opt.objective < 0.5 * best.objective  # 4.58 against harmonic's 9.38 N m
    # what the table used to hide: phi2 swings 0.44 rad past -0.8 rad (55 %), q2 0.27 rad,
    # and the torque steps to its peak where the move leaves rest
    assert opt.overshoot2 > 0.4 and opt.overshoot_q2 > 0.25
    assert opt.jump_start == pytest.approx(opt.objective, rel=1e-6)
    # the textbook profiles never leave their range; the smooth ones do not jump
    for name in rrplane.PROFILES:
        r = res.reports[name]
        assert max(r.overshoot1, r.overshoot2, r.overshoot_q2) <= 1e-12
    assert res.reports["poly345"].jump_start < 1e-9 and res.reports["harmonic"].jump_start > 1
    table = res.table().splitlines()
    assert len(table) == 2 + len(res.reports)
    assert "over2" in table[0] and "jump0" in table[0] and "(rad/s)" in table[1]
    assert f"{opt.overshoot2:.5g}" in next(row for row in table if row.startswith("optimal"))


def test_with_drives_the_motors_figures() -> None:
    res = rrplane.optimize_motion(ARM, TABLE, *MOVE, objective="rms", drives=DRIVES, knots=5)
    arm = rrplane.Arm(l1=1.0, l2=0.8, m1=2.0, m2=1.0, payload=0.5, drives=DRIVES)
    check_report(res, arm, TABLE)
    assert "|w1|pk" in res.table() and "tau2rms" in res.table()


def test_joint_limits_keep_the_path_inside_and_remove_the_overshoot() -> None:
    free = rrplane.optimize_motion(ARM, TABLE, *MOVE, objective="peak")
    assert free.reports["optimal"].overshoot_q2 > 0.25
    limits = ((None, None), (-1.8, 0.0))  # q2's own range: no overshoot allowed
    res = rrplane.optimize_motion(ARM, TABLE, *MOVE, objective="peak", joint_limits=limits)
    st = res.law.states(np.linspace(0.0, 1.0, N_DENSE))
    q2 = st.phi2 - st.phi1
    assert q2.min() >= -1.8 - 1e-9 and q2.max() <= 1e-9
    lo, hi = spline_range(-0.8 * np.asarray(res.law.coef2) - np.asarray(res.law.coef1))
    assert lo >= -1.8 - 1e-9 and hi <= 1e-9  # the exact extremes too
    opt = res.reports["optimal"]
    assert opt.overshoot_q2 <= 1e-9 and opt.limit_excess is not None and opt.limit_excess <= 1e-9
    assert res.value >= free.value * (1 - 1e-12)  # a constraint never helps
    assert res.value < res.reports[res.best_textbook].objective  # and it still beats them
    assert res.joint_limits == ((-np.inf, np.inf), (-1.8, 0.0))
    assert "past_lim" in res.table()
    check_report(res, ARM, TABLE)


def test_limits_with_the_start_pose_optimized() -> None:
    limits = ((-0.2, 1.2), (-1.9, 0.1))
    res = rrplane.optimize_motion(ARM, TABLE, *MOVE, objective="energy", knots=5,
                                  over=("profile", "start"), joint_limits=limits)
    st = res.law.states(np.linspace(0.0, 1.0, N_DENSE))
    for q, (lo, hi) in zip((st.phi1, st.phi2 - st.phi1), limits):
        assert q.min() >= lo - 1e-9 and q.max() <= hi + 1e-9


def test_one_admissible_profile_is_checked_not_searched() -> None:
    # K = 1: only the cubic, whose path stays in its range though a control point does not
    res = rrplane.optimize_motion(ARM, TABLE, *MOVE, knots=1, joint_limits=((0, 1), (-1.8, 0)))
    assert res.iterations == 0 and res.reports["optimal"].limit_excess <= 1e-12
    # K = 2 cannot hold both ends of q1 at the limits with nonzero accelerations
    with pytest.raises(rrplane.ParameterError, match="joint_limits.*2 intervals"):
        rrplane.optimize_motion(ARM, TABLE, *MOVE, knots=2, joint_limits=((0, 1), (-1.8, 0)))


@pytest.mark.parametrize("limits, match", [
    ("0 1 0 1", "expected"),
    ({"q1": (0, 1), "q2": (0, 1)}, "expected"),
    (((0, 1),), "expected"),
    (((0, 1, 2), (0, 1)), "expected"),
    ((0, 1, 0, 1), "expected"),
    (((float("nan"), 1), (-2, 0)), r"joint_limits\[0\]\[0\] = nan"),
    (((0, 1), (-2, float("nan"))), r"joint_limits\[1\]\[1\] = nan"),
    (((1, 0), (-2, 0)), "lower limit must be below"),
    (((0.5, 0.5), (-2, 0)), "lower limit must be below"),
    (((np.inf, None), (-2, 0)), "finite"),
    (((None, -np.inf), (-2, 0)), "finite"),
    ((("0", 1), (-2, 0)), "number"),
    (((True, 1), (-2, 0)), "number"),
    (((0.1, 1), (-2, 0)), "start pose has q1 = 0"),
    (((0, 0.9), (-2, 0)), "end pose has q1 = 1"),
    (((None, None), (-1.0, 0)), "end pose has q2 = -1.8"),
])
def test_bad_joint_limits_are_refused_naming_them(limits: Any, match: str) -> None:
    with pytest.raises(rrplane.ParameterError, match=match) as info:
        rrplane.optimize_motion(ARM, TABLE, *MOVE, knots=3, joint_limits=limits)
    assert "joint_limits" in str(info.value)


def test_joint_limits_accept_none_infinities_and_arrays() -> None:
    assert as_joint_limits(None) is None
    assert as_joint_limits(((None, 1), (-np.inf, None))) == ((-np.inf, 1.0), (-np.inf, np.inf))
    assert as_joint_limits(np.array([[0, 1], [-2, 0]])) == ((0.0, 1.0), (-2.0, 0.0))


def test_spline_range_is_exact() -> None:
    rng = np.random.default_rng(7)
    for k in (1, 2, 5, 12):
        c = rest_to_rest(rng.normal(0.0, 1.0, free_count(k)), k, False)
        s = rrplane.SplineLaw(1.0, 1.0, 1.0, c, c).states(np.linspace(0, 1, 200001)).phi1
        lo, hi = spline_range(c)
        assert s.min() - 1e-8 <= lo <= s.min() + 1e-15
        assert s.max() - 1e-15 <= hi <= s.max() + 1e-8


PLATFORMS = {"fixed": rrplane.Platform.fixed(), "rotating": rrplane.Platform.rotating(1.0),
             "station": rrplane.Platform.station(altitude=4e5, field="uniform"),
             "general": rrplane.Platform(0.4, 0.3, (0.5, -2.0), omega_dot=0.2)}


def test_property_cross_product_of_platforms_objectives_drives_limits() -> None:
    """Seeded draws from platform kind x objective x drives x limits: every optimum inside its
    limits on 20001 samples, never worse than the best textbook profile when that one is
    inside too, and every report's costs recomputed independently. (The seed is one whose 8
    draws cover every platform kind and objective, both drive settings and both limit
    settings, drawn with numpy's seeded Generator, not a test library's search.)"""
    rng = np.random.default_rng(20258)
    product = [(p, o, d, lim) for p in PLATFORMS for o in rrplane.OBJECTIVES
               for d in (False, True) for lim in (False, True)]
    for i in rng.choice(len(product), size=8, replace=False):
        kind, objective, drives, with_limits = product[i]
        a1, a2 = rng.uniform(-1.5, 1.5, 2)
        p10, p20 = rng.uniform(-1.0, 1.0, 2)
        limits = None
        if with_limits:
            q_ends = ((p10, p10 + a1), (p20 - p10, p20 - p10 + a2 - a1))
            margin = rng.uniform(0.0, 0.2, 2)
            limits = tuple((min(e) - m, max(e) + m) for e, m in zip(q_ends, margin))
        res = rrplane.optimize_motion(ARM, PLATFORMS[kind], a1, a2, 1.0, objective=objective,
                                      drives=DRIVES if drives else None, knots=5,
                                      phi10=p10, phi20=p20, joint_limits=limits)
        case = (kind, objective, drives, limits)
        if limits is not None:
            st = res.law.states(np.linspace(0.0, 1.0, N_DENSE))
            for q, (lo, hi) in zip((st.phi1, st.phi2 - st.phi1), limits):
                assert q.min() >= lo - 1e-9 and q.max() <= hi + 1e-9, case
        assert res.value <= res.reports[res.best_textbook].objective * (1 + 1e-9), case
        arm = rrplane.Arm(l1=1.0, l2=0.8, m1=2.0, m2=1.0, payload=0.5,
                          drives=DRIVES if drives else None)
        check_report(res, arm, PLATFORMS[kind])


def test_cli_joint_limits() -> None:
    argv = [sys.executable, "-m", "rrplane", "optimize", "--platform", "rotating", "--omega",
            "0.5", "--l2", "0.8", "--m1", "2", "--payload", "0.5", "--A1", "1", "--A2", "-0.8",
            "--duration", "1", "--knots", "4"]
    out = subprocess.run([*argv, "--joint-limits", "none", "none", "-1.8", "0"],
                         capture_output=True, text=True, check=True).stdout
    want = rrplane.optimize_motion(ARM, TABLE, *MOVE, knots=4,
                                   joint_limits=((None, None), (-1.8, 0)))
    assert f"optimal peak: {want.value:.6g}" in out and "past_lim" in out
    assert "q2 = phi2 - phi1 in [-1.8, 0] rad" in out
    for bad in (["0.5", "1", "-1.8", "0"], ["nan", "1", "-1.8", "0"], ["a", "1", "2", "3"],
                ["0", "1", "0"]):
        r = subprocess.run([*argv, "--joint-limits", *bad], capture_output=True, text=True)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert "joint" in r.stderr


def test_plot_shows_the_joint_angles_and_limits() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from rrplane.plot import plot_optimal

    res = rrplane.optimize_motion(ARM, TABLE, *MOVE, knots=4,
                                  joint_limits=((None, None), (-1.9, 0.1)))
    fig = plot_optimal(res)
    q2_axes = fig.axes[5]
    st = res.law.states(res.t)
    np.testing.assert_allclose(q2_axes.lines[0].get_ydata(), st.phi2 - st.phi1, rtol=1e-12)
    levels = {round(float(line.get_ydata()[0]), 12) for line in q2_axes.lines[8:]}
    assert {-1.9, 0.1, -1.8, 0.0} <= levels
    legend = fig.legends[0].get_texts()
    assert len(legend) == len(res.reports) and "over" in legend[0].get_text()
