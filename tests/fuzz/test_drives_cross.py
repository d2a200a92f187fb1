"""Fuzz of the drives' cross product (docs/theory.md §15): drive trains x platform kinds x laws x
frames x loads x sizing, each case checked by :func:`.drives_cross.drives_cross`."""

from __future__ import annotations

import math

from hypothesis import strategies as st

import rrplane

from .conftest import draw
from .harness import Case, assert_no_failures, run_cases

KINDS = ("fixed", "rotating", "station", "spin-up", "general", "ground", "free")
LAWS = tuple(rrplane.PROFILES) + ("Cycloidal",)


def _drive() -> st.SearchStrategy[dict[str, float]]:
    limit = st.one_of(st.just(math.inf), st.floats(1e-3, 1e3))
    return st.fixed_dictionaries({
        "gear": st.floats(0.5, 300.0), "rotor_inertia": st.floats(0.0, 1e-2),
        "viscous": st.sampled_from([0.0, 1e-4, 1e-2]),
        "coulomb": st.sampled_from([0.0, 1e-3, 0.05]),
        "efficiency": st.floats(0.3, 1.0), "torque_max": limit, "speed_max": limit,
        "torque_rms_max": limit})


def test_drives_cross_product() -> None:
    spec = st.fixed_dictionaries({
        "d1": _drive(), "d2": _drive(), "kind": st.sampled_from(KINDS),
        "law": st.sampled_from(LAWS), "frame": st.sampled_from(("inertial", "platform")),
        "loads": st.booleans(), "duration": st.floats(0.05, 20.0)})
    cases = [Case("drives_cross", kw) for kw in draw(spec, 60)]
    assert_no_failures(run_cases(cases), "drives_cross")


def test_ctrl_c_stops_a_sizing() -> None:
    cases = [Case("interrupt", {"what": "min_duration"}, label="Ctrl-C[min_duration]")]
    assert_no_failures(run_cases(cases, timeout=40.0), "Ctrl-C sizing")
