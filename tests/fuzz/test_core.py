"""Fuzz of the private binding ``rrplane._core`` called directly with raw dicts of columns:
wrong lengths, empty arrays, missing or unknown keys, non-finite values and absurd ``n``.

The arguments have the documented types (int ``n``, dicts of 1-D float64 arrays). Acceptable:
the documented result lengths with finite values, an rrplane error, a MemoryError for a
memory-sized request, or the binding's own ValueError/TypeError for a malformed call (a missing
key, an unknown kind: the Python layer never makes those); never a panic, an abort, a hang, a
wrong length or a non-finite number.
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from .conftest import draw
from .harness import Case, assert_no_failures, run_cases

ARM = ("l1", "l2", "m1", "m2")
LAW = ("A1", "A2", "omega0")
PLATFORM = ("omega", "radius", "gravity_x", "gravity_y", "omega_dot", "spin_duration",
            "central_mu")
STATES = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")
INIT = ("phi1", "phi2", "dphi1", "dphi2")
N_SMALL = [0, 1, 2, 3, 7]
N_HUGE = [2**31, 2**32 + 1, 2**40, 2**62, 2**63 - 1, 2**64 - 1]


def _column(length: int, fill: float) -> np.ndarray:
    return np.full(length, fill)


def _columns(keys: tuple[str, ...], n: int) -> st.SearchStrategy[dict]:
    lengths = st.sampled_from([1, 1, 1, n if n < 100 else 1, 0, 2, 5])
    fills = st.sampled_from([1.0, 0.5, 2.0, 1.0, np.nan, np.inf, -1.0, 0.0, 1e300, 1e-300])
    col = st.builds(_column, lengths, fills)
    return st.one_of(
        st.fixed_dictionaries({k: st.builds(_column, st.just(1), st.floats(0.5, 2)) for k in
                               keys}),
        st.fixed_dictionaries({k: col for k in keys}),
        st.fixed_dictionaries({k: col for k in keys[:-1]}),
        st.fixed_dictionaries({k: col for k in keys}, optional={"bogus": col}),
    )


def _times() -> st.SearchStrategy[np.ndarray]:
    return st.sampled_from([np.linspace(0, 1, 5), np.array([]), np.array([0.5]),
                            np.array([1.0, 0.0]), np.array([0.0, np.nan]),
                            np.array([0.0, 0.0]), np.linspace(0, 1, 3)[::-1].copy()])


@st.composite
def _call(draw_: st.DrawFn) -> tuple[str, tuple, dict, int, int]:
    fn = draw_(st.sampled_from(["inverse_dynamics", "reduce_inverse", "joint_states",
                                "simulate", "validate"]))
    n = draw_(st.one_of(st.sampled_from(N_SMALL), st.sampled_from(N_SMALL),
                        st.sampled_from(N_SMALL), st.sampled_from(N_HUGE)))
    t = draw_(_times())
    arm = draw_(_columns(ARM, n))
    law = draw_(_columns(LAW, n))
    plat = draw_(st.one_of(_columns(PLATFORM, n), _columns(PLATFORM, n), st.just({})))
    if fn == "inverse_dynamics":
        frame = draw_(st.sampled_from(["inertial", "platform", "both"]))
        kw = {"frame": frame, "terms": draw_(st.booleans()),
              "threads": draw_(st.sampled_from([None, 1, 0, 2]))}
        motion = draw_(st.one_of(st.just(law), _columns(STATES, n)))
        return fn, (n, arm, plat, motion, t), kw, n, t.size
    if fn == "reduce_inverse":
        return fn, (n, arm, plat, law, t), {}, n, t.size
    if fn == "joint_states":
        motion = draw_(st.one_of(st.just(law), _columns(STATES, n)))
        return fn, (n, motion, t), {}, n, t.size
    if fn == "validate":
        which = draw_(st.sampled_from(["arm", "platform", "motion"]))
        return fn, (n,), {which: {"arm": arm, "platform": plat, "motion": law}[which]}, n, 0
    kind = draw_(st.sampled_from(["zero", "feedforward", "tracking", "sampled", "bogus"]))
    torque: dict = {}
    if kind in ("feedforward", "tracking"):
        torque = {**{f"law.{k}": v for k, v in law.items()},
                  **{f"arm.{k}": v for k, v in arm.items()}}
        if kind == "tracking":
            torque.update(kp=np.ones(1), kd=np.ones(1))
    elif kind == "sampled":
        torque = {"t": t, "M1": np.ones(t.size), "M2": np.ones(t.size)}
    init = draw_(_columns(INIT, n))
    kw = {"method": draw_(st.sampled_from(["dopri5", "rk4", "euler"])),
          "max_steps": draw_(st.sampled_from([1000, 0, 1, 2**63])),
          "threads": draw_(st.sampled_from([None, 1]))}
    return fn, (n, arm, plat, kind, torque, init, t), kw, n, t.size


def test_core_direct() -> None:
    cases = []
    for fn, args, kw, n, nt in draw(_call(), 300):
        memory_sized = n * max(nt, 1) >= 2**30
        cases.append(Case("_core", {"fn": fn, "args": args, "kwargs": kw,
                                    "n": None if fn == "validate" else n, "nt": nt},
                          memory_ok=memory_sized, rlimit_as=(3 << 30) if memory_sized else None,
                          label=f"_core.{fn}", tolerate=("ValueError", "TypeError")))
    assert_no_failures(run_cases(cases, timeout=6.0), "_core")
