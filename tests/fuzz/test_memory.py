"""Memory-sized requests (n * len(t) of 1e10 .. 1e18 samples) under RLIMIT_AS = 3 GiB: each must
end with MemoryError or an rrplane error, in time; never an abort, a signal, a panic (checked
on the worker's stderr too) or a hang."""

from __future__ import annotations

from hypothesis import strategies as st

from .conftest import draw
from .harness import Case, assert_no_failures, run_cases

KINDS = ("inverse-arm-t", "inverse-broadcast", "simulate-arm-t", "states", "sweep",
         "sweep-store", "core-inverse", "core-reduce", "core-states", "core-simulate",
         "core-validate")


def _sizes(kind: str) -> st.SearchStrategy[tuple[int, int]]:
    """(n, nt) with n * nt in 1e10 .. 1e18; Python-level arrays of n stay <= 1e6 values."""
    if kind in ("core-reduce", "core-validate"):  # outputs of n values: n itself is huge
        return st.tuples(st.sampled_from([10**12, 10**15, 10**18]), st.just(1000))
    if kind.startswith("core"):
        return st.tuples(st.sampled_from([10**7, 10**9, 10**12, 10**15]),
                         st.sampled_from([1000, 10**3, 10**4]))
    return st.tuples(st.sampled_from([10**5, 10**6]), st.sampled_from([10**5, 10**6]))


def test_memory_sized() -> None:
    cases = []
    for kind in KINDS:
        for n, nt in sorted(set(draw(_sizes(kind), 3))):
            cases.append(Case("memory", {"what": kind, "n": n, "nt": nt}, memory_ok=True,
                              rlimit_as=3 << 30, label=f"memory[{kind}]"))
    assert_no_failures(run_cases(cases, timeout=10.0), "memory-sized")
