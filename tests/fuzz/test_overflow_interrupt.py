"""Issue 25 item 13: overflow in every reduction and Ctrl-C during every long entry point."""

from __future__ import annotations

from .harness import Case, assert_no_failures, run_cases
from .overflow import INTERRUPTIBLE, overflow_cases


def test_no_reduction_passes_an_overflow_off_as_finite() -> None:
    cases = [Case("overflow", kw, label=f"overflow[{kw['call']}]") for kw in overflow_cases(42)]
    assert_no_failures(run_cases(cases, timeout=30.0), "overflow in every reduction")


def test_ctrl_c_stops_every_long_entry_point() -> None:
    cases = [Case("interrupt", {"what": w, "within": 5.0}, label=f"Ctrl-C[{w}]")
             for w in INTERRUPTIBLE]
    assert_no_failures(run_cases(cases, timeout=60.0), "Ctrl-C")
