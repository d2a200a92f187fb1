"""Fuzz of the model objects' constructors: Arm, Platform (every constructor), Cycloidal and
PointToPoint (and their states), JointStates, SampledTorque, Tracking."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from . import strategies as s
from .conftest import draw
from .harness import Case, assert_no_failures, run_cases


def test_arm() -> None:
    cases = [Case("Arm", {"spec": spec}) for spec in draw(s.arm_spec(), 300)]
    assert_no_failures(run_cases(cases), "Arm")


DRIVE_FIELDS = ("gear", "rotor_inertia", "viscous", "coulomb", "efficiency", "torque_max",
                "speed_max", "torque_rms_max")


def test_drive() -> None:
    # One hostile drive parameter (or a handful of edge values) per case; the rest valid.
    edge = st.sampled_from([0.0, -0.0, -1.0, 1.0, 1.5, 1e-300, 1e300, float("inf"),
                            float("-inf"), float("nan")])
    spec = st.builds(lambda k, v: {k: v}, st.sampled_from(DRIVE_FIELDS),
                     st.one_of(s.hostile_array(), edge))
    cases = [Case("Drive", {"kw": kw}) for kw in draw(spec, 200)]
    assert_no_failures(run_cases(cases), "Drive")


def test_platform_constructors() -> None:
    cases = [Case("Platform", {"spec": spec}, label=f"Platform.{spec[0]}")
             for spec in draw(s.platform_spec(), 400)]
    assert_no_failures(run_cases(cases), "Platform")


def test_cycloidal_and_states() -> None:
    specs = draw(st.tuples(s.law_spec(), st.one_of(st.none(), s.hostile_times())), 250)
    cases = [Case("Cycloidal", {"kw": kw, "t": t}) for kw, t in specs]
    assert_no_failures(run_cases(cases), "Cycloidal")


def test_point_to_point_and_states() -> None:
    specs = draw(st.tuples(s.move_spec(), st.one_of(st.none(), s.hostile_times(),
                                                    st.just(np.linspace(-1.0, 6.0, 29)))), 250)
    cases = [Case("PointToPoint", {"kw": kw, "t": t}) for kw, t in specs]
    assert_no_failures(run_cases(cases), "PointToPoint")


def test_joint_states() -> None:
    cases = [Case("JointStates", {"kw": kw}) for kw in draw(s.states_spec(5), 150)]
    assert_no_failures(run_cases(cases), "JointStates")


def test_sampled_torque() -> None:
    t_ok = np.linspace(0.0, 1.0, 5)
    spec = st.one_of(
        st.tuples(s.hostile_times(), st.just(np.ones(5)), st.just(np.ones(5)),
                  st.just("linear")),
        st.tuples(st.just(t_ok), s.hostile_array(), st.just(np.ones(5)),
                  st.sampled_from(["linear", "cubic"])),
        st.tuples(st.just(t_ok), st.just(np.ones(5)), st.just(np.ones((2, 5))),
                  st.one_of(st.sampled_from(["linear", "cubic", "Cubic", ""]),
                            s.hostile_scalar())),
        st.tuples(st.sampled_from([np.array([0.0, 2.0, 1.0, 3.0, 4.0]),
                                   np.array([0.0, 1.0, 1.0, 2.0, 3.0]),
                                   np.array([4.0, 3.0, 2.0, 1.0, 0.0])]),
                  st.just(np.arange(5.0)), st.just(np.arange(5.0)), st.just("linear")),
    )
    cases = [Case("SampledTorque", {"t": t, "M1": m1, "M2": m2, "kind": k})
             for t, m1, m2, k in draw(spec, 150)]
    assert_no_failures(run_cases(cases), "SampledTorque")


def test_tracking() -> None:
    spec = st.tuples(s.law_spec(), st.one_of(st.floats(0, 100), s.hostile_array()),
                     st.one_of(st.floats(0, 20), s.hostile_array()),
                     st.one_of(st.booleans(), s.hostile_scalar(),
                               st.sampled_from(["no", "false", 0, 1, np.bool_(False)])))
    cases = [Case("Tracking", {"motion": m, "kp": kp, "kd": kd, "feedforward": ff})
             for m, kp, kd, ff in draw(spec, 150)]
    assert_no_failures(run_cases(cases), "Tracking")
