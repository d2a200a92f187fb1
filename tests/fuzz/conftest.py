"""Settings of the adversarial suite and its end-of-session summary.

Hypothesis only generates the cases here (derandomized: the same cases on every run, so CI is
reproducible); they run in worker subprocesses under a watchdog (:mod:`.harness`), so the
hypothesis deadline is off. ``RRPLANE_ADVERSARIAL_SCALE`` multiplies every example count
(default 1: the suite takes about 3-4 minutes on a busy 2-core machine).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from .harness import COUNTS, FAILURES, STATUSES

SCALE = float(os.environ.get("RRPLANE_ADVERSARIAL_SCALE", "1"))


def examples(n: int) -> int:
    return max(1, int(round(n * SCALE)))


def draw(strategy: st.SearchStrategy[Any], n: int) -> list[Any]:
    """``n`` examples of ``strategy``, the same ones on every run."""
    out: list[Any] = []

    @settings(max_examples=examples(n), derandomize=True, deadline=None, database=None,
              phases=[Phase.explicit, Phase.generate], suppress_health_check=list(HealthCheck))
    @given(strategy)
    def collect(x: Any) -> None:
        out.append(x)

    collect()
    return out


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: Any) -> None:
    if not COUNTS:
        return
    w: Callable[[str], None] = terminalreporter.write_line
    terminalreporter.section("rrplane adversarial: cases per entry point")
    total = 0
    for name in sorted(COUNTS):
        st_ = ", ".join(f"{k} {v}" for k, v in sorted(STATUSES[name].items()))
        w(f"{name:<28}{COUNTS[name]:>6}   ({st_})")
        total += COUNTS[name]
    w(f"{'total':<28}{total:>6}")
    if FAILURES:
        terminalreporter.section(f"rrplane adversarial: {len(FAILURES)} failure classes")
        for key, (count, rep, detail, _label) in sorted(FAILURES.items()):
            w(f"[{count}x] {key}")
            w(f"    {rep}")
            w(f"    -> {' '.join(str(detail).split())[:400]}")
    out = os.environ.get("RRPLANE_ADVERSARIAL_REPORT")
    if out:
        import json

        with open(out, "w") as f:
            json.dump({"counts": dict(COUNTS), "statuses": {k: dict(v) for k, v in
                                                            STATUSES.items()},
                       "failures": FAILURES}, f, indent=1, default=str)
