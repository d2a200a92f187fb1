"""Fuzz of inverse_dynamics (both frames), equivalence and simulate (dopri5, rk4)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from . import strategies as s
from .conftest import draw
from .harness import Case, assert_no_failures, run_cases

T = np.linspace(0.0, 1.0, 11)


def _inverse_spec() -> st.SearchStrategy[dict]:
    """Valid everything except one part: the arm, platform, motion, t, frame or threads."""
    valid = st.fixed_dictionaries({
        "arm": s.valid_arm(), "platform": s.valid_general().map(lambda k: ("general", k)),
        "motion": s.valid_law().map(lambda k: ("cycloidal", k)), "t": st.just(T),
        "frame": st.sampled_from(["inertial", "platform"]), "threads": st.just(None),
        "loads": st.booleans()})

    def swap(base: dict, key: str, value: object) -> dict:
        return {**base, key: value}

    return st.one_of(
        st.builds(swap, valid, st.just("arm"), s.arm_spec()),
        st.builds(swap, valid, st.just("platform"), s.platform_spec()),
        st.builds(swap, valid, st.just("motion"), s.motion_spec(11)),
        st.builds(swap, valid, st.just("t"), s.hostile_times()),
        st.builds(swap, valid, st.just("frame"),
                  st.one_of(st.sampled_from(["Inertial", "", "both"]), s.hostile_scalar())),
        st.builds(swap, valid, st.just("loads"),
                  st.sampled_from([1, 0, "yes", None, 1.0, np.int64(1), np.bool_(True)])),
        st.builds(swap, valid, st.just("threads"),
                  st.sampled_from([0, -1, 1, 2, 3, 2.0, True, "2", 10**30, 10**400, 1.5,
                                   np.int64(2), np.uint8(1), None, "all", math.nan])),
        # extreme but finite physics: huge rates, amplitudes, tiny lengths, the central field
        st.builds(lambda b, w: swap(b, "platform", ("general", {"omega": w})), valid,
                  st.sampled_from([1e100, 1e154, 1e200, -1e300, 1.7e308])),
        st.builds(lambda b, a: swap(b, "motion", ("cycloidal", {"A1": a, "A2": 1.0,
                                                              "omega0": 6.0})),
                  valid, st.sampled_from([1e150, 1e200, 1e300, -1e300])),
        st.builds(lambda b, w: swap(b, "motion", ("cycloidal", {"A1": 1.0, "A2": 1.0,
                                                              "omega0": w})),
                  valid, st.sampled_from([1e-300, 5e-324, 1e200, 1e300])),
        st.builds(lambda b, v: swap(b, "arm", {"l1": v, "l2": 1.0, "m1": v, "m2": 1.0}),
                  valid, st.sampled_from([1e-300, 5e-324, 1e200, 1e300])),
        st.builds(lambda b, r: swap(b, "platform", ("general", {"omega": 1.0, "radius": r,
                                                               "central_mu": 3.986e14})),
                  valid, st.sampled_from([1e-300, 0.5, 1.0, 1.5, 2.0, 1e300])),
        st.builds(lambda b, t: swap(b, "t", t), valid,
                  st.sampled_from([np.array([0.0, 1e300]), np.linspace(0, 1e200, 5),
                                   np.array([1e308, 1.7e308])])),
        valid,
    )


def test_inverse_dynamics() -> None:
    cases = [Case("inverse_dynamics", kw, label=f"inverse_dynamics[{kw['frame']}]")
             if isinstance(kw["frame"], str) and kw["frame"] in ("inertial", "platform")
             else Case("inverse_dynamics", kw, label="inverse_dynamics[frame?]")
             for kw in draw(_inverse_spec(), 600)]
    assert_no_failures(run_cases(cases), "inverse_dynamics")


def test_equivalence() -> None:
    cases = [Case("equivalence", {k: kw[k] for k in ("arm", "platform", "motion", "t")})
             for kw in draw(_inverse_spec(), 150)]
    assert_no_failures(run_cases(cases), "equivalence")


def _torque_spec() -> st.SearchStrategy[tuple]:
    law = s.law_spec()
    return st.one_of(
        st.just(("none",)),
        st.tuples(st.just("feedforward"), law, st.one_of(st.none(), s.arm_spec()),
                  st.one_of(st.none(), s.platform_spec())),
        st.tuples(st.just("tracking"), law, st.one_of(st.floats(0, 100), s.hostile_array()),
                  st.one_of(st.floats(0, 20), s.hostile_array()), st.booleans()),
        st.tuples(st.just("sampled"), st.one_of(st.just(T), s.hostile_times()),
                  st.just(np.sin(T)), st.just(np.cos(T)), st.sampled_from(["linear", "cubic"])),
        st.tuples(st.just("raw"), st.one_of(s.hostile_scalar(), st.just(np.sin),
                                            st.just(("feedforward",)))),
    )


def _options() -> st.SearchStrategy[dict]:
    method = st.sampled_from(["dopri5", "rk4"])
    hostile = st.one_of(s.hostile_scalar(), st.sampled_from([1e-300, 5e-324, 1e300, 0.0, -1.0]))
    # tiny positive steps are the step-budget class, tried once each in test_integration_budget
    # (each costs a full watchdog period while it is not fixed)
    steps = hostile.filter(lambda v: not (isinstance(v, float) and 0.0 < v < 1e-6))
    one = st.one_of(
        st.builds(lambda v: {"rtol": v}, hostile), st.builds(lambda v: {"atol": v}, hostile),
        st.builds(lambda v: {"max_step": v}, steps),
        st.builds(lambda v: {"max_steps": v},
                  st.one_of(st.sampled_from([0, 1, 2, -5, 2.5, 10**30, 2**64, True, "10"]),
                            s.hostile_scalar())),
        st.builds(lambda v: {"step": v}, steps),
        st.builds(lambda v: {"q0": v}, st.one_of(s.hostile_array(),
                                                 st.tuples(s.hostile_array(), st.just(0.0)))),
        st.builds(lambda v: {"dq0": v}, st.one_of(s.hostile_array(),
                                                  st.tuples(st.just(0.0), s.hostile_array()))),
        st.builds(lambda v: {"threads": v}, st.sampled_from([0, -1, 1, 3, 2.0, "1", 10**30])),
        st.builds(lambda v: {"method": v}, st.one_of(st.sampled_from(["RK4", "euler", ""]),
                                                     s.hostile_scalar())),
        st.just({}),
    )
    return st.builds(lambda m, o: {"method": m, **o}, method, one)


def test_simulate() -> None:
    valid_arm = st.fixed_dictionaries({k: s.good_scalar() for k in ("l1", "l2", "m1", "m2")})
    valid_platform = s.valid_general().map(lambda k: ("general", k))
    spec = st.one_of(
        st.tuples(valid_arm, valid_platform, _torque_spec(), st.just(T), _options()),
        st.tuples(s.arm_spec(), valid_platform, st.just(("none",)), st.just(T), _options()),
        st.tuples(valid_arm, s.platform_spec(), _torque_spec(), st.just(T), _options()),
        st.tuples(valid_arm, valid_platform, _torque_spec(), s.hostile_times(), _options()),
        # stiff or explosive but finite: huge rates and gains, tiny steps
        st.tuples(valid_arm, st.sampled_from([("general", {"omega": 1e100}),
                                              ("general", {"omega": 1e6, "omega_dot": 1e6}),
                                              ("general", {"gravity": (1e300, 0.0)})]),
                  st.sampled_from([("none",), ("tracking", {"A1": 1.0, "A2": 2.0,
                                                          "omega0": 6.0}, 1e300, 1e300, True)]),
                  st.just(T), _options()),
    )
    cases = [Case("simulate", {"arm": a, "platform": p, "torque": tq, "t": t, "options": o},
                  label=f"simulate[{o.get('method')}]"
                  if isinstance(o.get("method"), str) and o["method"] in ("dopri5", "rk4")
                  else "simulate[method?]")
             for a, p, tq, t, o in draw(spec, 450)]
    assert_no_failures(run_cases(cases), "simulate")


def test_integration_budget() -> None:
    """Absurd step counts must end (a budget or an IntegrationError), not run for hours."""
    law = {"A1": 1.0, "A2": 2.0, "omega0": 6.0}
    options = [{"method": "rk4", "step": 1e-300},
               {"method": "dopri5", "max_steps": 10**18, "max_step": 1e-15}]
    cases = [Case("simulate", {"arm": {"l1": 1.0, "l2": 1.0, "m1": 1.0, "m2": 1.0},
                               "platform": ("general", {}), "torque": ("feedforward", law,
                                                                     None, None),
                               "t": np.array([0.0, 1.0]), "options": o},
                  label=f"simulate[{o['method']}]") for o in options]
    assert_no_failures(run_cases(cases, timeout=8.0), "simulate budget")
