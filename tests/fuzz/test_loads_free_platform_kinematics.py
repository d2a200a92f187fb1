"""Fuzz of issue 12's features across their combinations: the loads on every platform kind,
both frames and every motion with hostile points for ``Loads.about``; a free platform under a
drive torque with both methods and extreme inertias (angular momentum checked); kinematics on
every platform kind (finite differences; a free platform's angle); animate with odd outputs."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from . import strategies as s
from .conftest import draw
from .harness import Case, assert_no_failures, run_cases

T = np.linspace(0.0, 1.0, 11)
T_DENSE = np.linspace(0.0, 1.0, 401)

PLATFORMS = st.sampled_from([
    ("fixed", {}), ("rotating", {"omega": 1.5}), ("rotating", {"omega": -0.0}),
    ("spin_up", {"omega_final": 2.0, "duration": 0.5, "inertia": 3.0}),
    ("station", {"altitude": 400e3}), ("station", {"altitude": 400e3, "gravity": "central"}),
    ("general", {"omega": 1.0, "omega_dot": 0.7, "radius": 0.4, "gravity": (0.3, -9.8),
                 "inertia": 2.0}),
    ("general", {"omega": np.array([0.5, 1.0, 2.0]), "radius": 1.5}),
    ("general", {"omega": 1.0, "radius": 1.0, "central_mu": 3.986e14}),
])
MOTIONS = st.one_of(
    st.builds(lambda kw: ("cycloidal", kw), s.valid_law()),
    st.builds(lambda kw: ("p2p", kw), s.valid_move()),
    st.builds(lambda kw: ("states", kw),
              st.fixed_dictionaries({"A1": st.floats(-2, 2), "A2": st.floats(-3, 3),
                                     "omega0": st.floats(1, 8)})),
)
POINT = st.one_of(st.floats(-3, 3), s.hostile_array(),
                  st.sampled_from([np.zeros((1, 11)), np.zeros((3, 1)), np.ones(11)[::-1],
                                   np.arange(11), np.ones((2, 11)), 1e308, -0.0]))


def test_loads_frames_and_about() -> None:
    spec = st.fixed_dictionaries({
        "arm": s.valid_arm(), "platform": PLATFORMS, "motion": MOTIONS,
        "t": st.sampled_from([T, T[:1], T[::2], np.repeat(T, 2)[::2]]),
        "x": POINT, "y": st.one_of(st.floats(-2, 2), POINT)})
    cases = [Case("loads_about", kw, label=f"loads[{kw['platform'][0]}, {kw['motion'][0]}]")
             for kw in draw(spec, 160)]
    assert_no_failures(run_cases(cases), "loads and Loads.about")


def test_free_platform_momentum() -> None:
    arm = st.fixed_dictionaries({k: st.floats(0.3, 2.0) for k in ("l1", "l2", "m1", "m2")})
    spec = st.fixed_dictionaries({
        "arm": arm, "inertia": st.sampled_from([1e-12, 1e-3, 1.0, 50.0, 1e12]),
        "omega": st.floats(-3, 3), "radius": st.sampled_from([0.0, 0.5, 2.0]),
        "law": st.fixed_dictionaries({"A1": st.floats(-2, 2), "A2": st.floats(-2, 2),
                                      "omega0": st.floats(2, 8)}),
        "drive": st.sampled_from([0.0, -0.0, 1.0, -3.0]),
        "method": st.sampled_from(["dopri5", "dop853", "rk4"]),
        "t": st.just(np.linspace(0, 0.5, 101))})
    cases = [Case("free_platform", kw, label=f"free[{kw['method']}]")
             for kw in draw(spec, 24)]
    assert_no_failures(run_cases(cases, timeout=20.0), "free platform")


def test_kinematics_every_platform() -> None:
    free = st.builds(lambda i, w, r: ("free", {"inertia": i, "omega": w, "radius": r}),
                     st.sampled_from([1e-12, 1.0, 1e12]), st.floats(-3, 3), st.floats(0, 2))
    spec = st.fixed_dictionaries({
        "arm": st.fixed_dictionaries({k: s.good_scalar() for k in ("l1", "l2", "m1", "m2")}),
        "platform": st.one_of(PLATFORMS, free), "motion": MOTIONS,
        "t": st.one_of(st.just(T_DENSE), st.just(T_DENSE), s.hostile_times()),
        "frame": st.sampled_from(["platform", "inertial"])})
    # the free platform's own valid branch: a law, dense times, the platform frame
    valid_free = st.fixed_dictionaries({
        "arm": st.fixed_dictionaries({k: s.good_scalar() for k in ("l1", "l2", "m1", "m2")}),
        "platform": free, "motion": st.builds(lambda kw: ("cycloidal", kw), s.valid_law()),
        "t": st.just(T_DENSE), "frame": st.just("platform")})
    cases = [Case("kinematics12", kw, label=f"kinematics[{kw['platform'][0]}]")
             for kw in draw(st.one_of(spec, spec, valid_free), 120)]
    assert_no_failures(run_cases(cases), "kinematics")


def test_animate_odd_inputs() -> None:
    spec = st.fixed_dictionaries({
        "platform": st.sampled_from([("fixed", {}), ("rotating", {"omega": 1.0}),
                                     ("free", {"inertia": 1.0, "omega": 0.5})]),
        "motion": MOTIONS, "t": st.sampled_from([T, T[:1]]),
        "frame": st.sampled_from(["platform", "inertial"]),
        "out": st.sampled_from(["{tmp}/a.gif", "{tmp}/nodir/a.gif", "{tmp}/a.png",
                                "{tmp}/a", "{tmp}"]),
        "dpi": st.sampled_from([80.0, 4.0, 1e-300, 1e300, math.nan, 0.0]),
        "simulated": st.booleans()})
    cases = [Case("animate12", kw, label="animate", tolerate=("FileNotFoundError",
                                                              "IsADirectoryError"))
             for kw in draw(spec, 30)]
    assert_no_failures(run_cases(cases, timeout=30.0), "animate")


def test_ctrl_c_stops_a_free_platform_and_a_loads_sweep() -> None:
    cases = [Case("interrupt", {"what": w}, label=f"Ctrl-C[{w}]")
             for w in ("simulate-free", "sweep-loads")]
    assert_no_failures(run_cases(cases, timeout=40.0), "Ctrl-C free")


def test_sweep_flags_overflowing_loads() -> None:
    """A design whose drive torque overflows (inertia 1e308 times the spin-up's acceleration)
    while its motor torques are finite is flagged nonfinite, not stored as a finite sweep."""
    import rrplane

    arm, law = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Cycloidal(1.0, 2.0, 6.0)
    plat = rrplane.Platform.spin_up(omega_final=1.0, duration=0.3)
    t = np.linspace(0.0, 1.0, 21)
    ds = rrplane.sweep(arm, plat, law, t, {"inertia": [0.0, 1e308]},
                       reduce=["M0_peak", "nonfinite"], window=True)
    assert ds["nonfinite"].values.tolist() == [0, 1]
    ref = rrplane.inverse_dynamics(arm, plat, law, t, loads=True).loads.M0
    assert np.isclose(float(ds["M0_peak"].values[0]), float(np.max(np.abs(ref))), rtol=1e-12)
