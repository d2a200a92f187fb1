"""Threads: results must not depend on the thread count (documented, bitwise), ``threads=`` must
be bounded, and distinct values must not leave thread pools alive without bound."""

from __future__ import annotations

from .harness import Case, assert_no_failures, run_cases


def test_results_do_not_depend_on_threads() -> None:
    cases = [Case("threads", {"call": call, "n": n, "thread_counts": (1, 2, 3, None)},
                  label=f"threads[{call}]")
             for call in ("inverse", "simulate", "sweep") for n in (7, 64)]
    assert_no_failures(run_cases(cases, timeout=30.0, threads=None), "threads agree")


def test_threads_bounded() -> None:
    """A huge ``threads=`` must be refused (or bounded), not spawn threads one by one."""
    arm = {"l1": 1.0, "l2": 1.0, "m1": 1.0, "m2": [1.0, 2.0]}
    base = {"arm": arm, "platform": ("fixed", {}), "motion": ("cycloidal", {
        "A1": 1.0, "A2": 2.0, "omega0": 6.0}), "t": [0.0, 0.5, 1.0]}
    cases = [Case("inverse_dynamics", {**base, "threads": k}, label="inverse_dynamics[threads]")
             for k in (100_000, 2**63)]
    cases.append(Case("thread_pools", {"values": tuple(range(1, 41)), "bound": 128},
                      label="thread_pools"))
    assert_no_failures(run_cases(cases, timeout=6.0), "threads bounded")


def test_ctrl_c_stops_long_computations() -> None:
    cases = [Case("interrupt", {"what": w}, label=f"Ctrl-C[{w}]") for w in ("simulate-rk4",
                                                                          "sweep")]
    assert_no_failures(run_cases(cases, timeout=40.0), "Ctrl-C")
