"""Fuzz of sweep (inverse and forward kinds, with and without a store), open_sweep, and stores
damaged on disk."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from . import strategies as s
from .conftest import draw
from .entries import STORE_DAMAGE
from .harness import Case, assert_no_failures, run_cases

T = np.linspace(0.0, 1.0, 11)
ARM = {"l1": 1.0, "l2": 1.2, "m1": 1.0, "m2": 0.8}
PLATFORM = {"omega": 0.5, "radius": 0.3, "gravity": (0.0, -9.81)}
LAW = {"A1": 1.0, "A2": 2.0, "omega0": 2 * np.pi}
NAMES = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload", "omega", "omega_dot",
         "radius", "gravity_x", "gravity_y", "spin_duration", "central_mu", "A1", "A2",
         "omega0")
#: Valid values of each name (the physical domain), 1-3 of them.
VALID = {
    "l1": [0.5, 1.0], "l2": [0.7, 1.5, 2.0], "m1": [1.0, 2.0], "m2": [0.5, 1.0, 3.0],
    "c1": [0.2, 0.4], "c2": [0.3], "J1": [0.05, 0.1], "J2": [0.1, 0.2], "payload": [0.0, 0.5],
    "omega": [0.0, 1.0, -2.0], "omega_dot": [0.0, 0.3], "radius": [0.0, 2.0],
    "gravity_x": [0.0, -9.81], "gravity_y": [-9.81, 1.0], "spin_duration": [0.5, 1.0],
    "central_mu": [1.0, 3.0], "A1": [0.5, 1.0], "A2": [2.0, -1.0], "omega0": [3.0, 6.0],
}


def _grid(hostile: bool) -> st.SearchStrategy[dict]:
    names = st.lists(st.sampled_from(NAMES), min_size=1, max_size=3, unique=True)

    def build(ns: list[str], bad: object, which: int) -> dict:
        g = {n: np.array(VALID[n]) for n in ns}
        if hostile:
            g[ns[which % len(ns)]] = bad
        return g

    return st.builds(build, names, st.one_of(s.hostile_array(),
                                             st.sampled_from([np.array([2.0, 1.0, 1.0]),
                                                              np.zeros((2, 2)), [1.0, 2.0]])),
                     st.integers(0, 2))


def _options() -> st.SearchStrategy[dict]:
    return st.one_of(
        st.just({}), st.just({"frame": "platform"}),
        st.builds(lambda v: {"chunk_size": v},
                  st.one_of(st.sampled_from([1, 2, 0, -1, 2.0, True, 10**30, 2**63]),
                            s.hostile_scalar())),
        st.builds(lambda v: {"reduce": v},
                  st.one_of(st.sampled_from([["M1_peak"], [], ["work", "work"], ["nope"],
                                             "M1_peak", ("net_work",)]), s.hostile_scalar())),
        st.builds(lambda v: {"frame": v}, s.hostile_scalar()),
        st.builds(lambda v: {"kind": v}, st.sampled_from(["Inverse", "", None, 1])),
        st.builds(lambda v: {"threads": v}, st.sampled_from([0, 1, 2, -1, 2.5, "2"])),
        st.builds(lambda v: {"progress": v}, st.sampled_from([False, "no", None])),
        st.builds(lambda v: {"client": v}, st.sampled_from(["tcp://nowhere:1", 1, object])),
    )


def test_sweep_inverse() -> None:
    spec = st.one_of(
        st.tuples(_grid(True), st.just(T), st.just({})),
        st.tuples(_grid(False), s.hostile_times(), st.just({})),
        st.tuples(_grid(False), st.just(T), _options()),
        st.tuples(_grid(False), st.just(T), st.just({"frame": "platform"})),
        st.tuples(st.just({"omega": np.array([1e200, 1e300]), "m2": np.array([1.0])}),
                  st.just(T), st.just({})),
        # NaN torques (omega0 = 1e300 overflows the law): peaks must not drop them
        st.tuples(st.just({"omega0": np.array([6.0, 1e300])}), st.just(T), st.just({})),
        st.tuples(st.just({"omega": np.array([1e200])}), st.just(T), st.just({})),
    )
    cases = [Case("sweep", {"arm": ARM, "platform": PLATFORM, "law": LAW, "t": t, "grid": g,
                            "options": o}, label="sweep[inverse]")
             for g, t, o in draw(spec, 120)]
    assert_no_failures(run_cases(cases, timeout=20.0), "sweep inverse")


def test_sweep_store() -> None:
    spec = st.one_of(st.tuples(_grid(False), st.just(T), st.just({"chunk_size": 2})),
                     st.tuples(_grid(True), st.just(T), st.just({})),
                     st.tuples(_grid(False), s.hostile_times(), st.just({"chunk_size": 1})))
    cases = [Case("sweep", {"arm": ARM, "platform": PLATFORM, "law": LAW, "t": t, "grid": g,
                            "options": o, "store": True}, label="sweep[inverse, store]")
             for g, t, o in draw(spec, 25)]
    assert_no_failures(run_cases(cases, timeout=30.0), "sweep store")


def test_sweep_forward() -> None:
    torque = st.one_of(
        st.just(("feedforward", LAW, None, None)), st.just(("none",)),
        st.just(("tracking", LAW, 100.0, 20.0, True)),
        st.just(("sampled", T, np.sin(T), np.cos(T), "linear")),
        st.tuples(st.just("raw"), s.hostile_scalar()),
    )
    sim = st.one_of(
        st.just({}), st.builds(lambda v: {"method": v}, st.sampled_from(["rk4", "RK4"])),
        st.builds(lambda v: {"rtol": v}, s.hostile_scalar()),
        st.builds(lambda v: {"max_steps": v}, st.sampled_from([0, 1, 2.5, -1, "9"])),
        st.builds(lambda v: {"q0": v}, s.hostile_array()),
        st.builds(lambda v: {"threads": v}, st.sampled_from([1, 2])),
        st.builds(lambda v: {"nope": v}, st.just(1)),
        st.builds(lambda v: {"t": v}, st.just(T)),
    ).map(lambda o: {"simulate_options": o})
    spec = st.tuples(st.one_of(_grid(False), _grid(True)), torque, sim)
    cases = [Case("sweep_forward", {"arm": ARM, "platform": PLATFORM, "law": LAW, "t": T,
                                    "grid": g, "torque": tq, "options": o},
                  label="sweep[forward]") for g, tq, o in draw(spec, 50)]
    assert_no_failures(run_cases(cases, timeout=30.0), "sweep forward")


def test_damaged_store() -> None:
    cases = [Case("store_damage", {"damage": d, "which": w}, label="open_sweep[damaged]")
             for d in STORE_DAMAGE for w in (0, 3)]
    assert_no_failures(run_cases(cases, timeout=30.0), "damaged stores")


def test_open_sweep() -> None:
    stores = ["{tmp}/missing.zarr", "{tmp}/x.file", "{tmp}/empty.dir", "", None, 1, b"x",
              "{tmp}", 3.5, ["a"], "/proc/self", "/dev/null"]
    cases = [Case("open_sweep", {"store": v}) for v in stores]
    assert_no_failures(run_cases(cases, timeout=30.0), "open_sweep")
