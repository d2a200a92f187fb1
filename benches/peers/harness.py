"""The timing harness: rows, round-robin timing (one run of each implementation per round, so
a change in the machine's load hits them alike), medians, ratios and agreement checks."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from peers.cases import FloatArray


def discard(fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Callable[[], None]:
    """``fn(*args, **kwargs)`` as a timing target that drops its result."""

    def run() -> None:
        fn(*args, **kwargs)

    return run


def rel_error(a: FloatArray, b: FloatArray) -> float:
    """``max |a - b|`` over ``max |b|`` (the largest value sets the scale)."""
    scale = float(np.max(np.abs(b)))
    return float(np.max(np.abs(a - b))) / (scale if scale > 0 else 1.0)


@dataclass
class Row:
    """One line of the results table."""

    bench: str
    impl: str
    threads: str
    seconds: float | None = None  # per unit; None: not timed
    unit: str = "sample"
    ratio: float | None = None  # peer time / rrplane time at the same thread count
    check: str = ""
    note: str = ""


@dataclass
class Timed:
    """A row waiting for its timing: ``fn`` does the work of ``units`` units (None: not timed,
    its check failed or rrplane lacks the feature); the ratio is taken against row ``base``."""

    key: str
    row: Row
    fn: Callable[[], float | None] | None
    units: int
    base: str | None = None


def time_interleaved(items: list[Timed], repeat: int, warmup: int = 1) -> dict[str, Row]:
    """Times every item round-robin, one run of each per round (so a change in the machine's
    load hits all of them alike), then fills in each row's median time per unit and its ratio
    to its base. A ``fn`` that returns a float reports its own time (seconds). Returns the rows
    by key."""
    runs: dict[str, list[float]] = {it.key: [] for it in items if it.fn is not None}
    for rnd in range(warmup + repeat):
        for it in items:
            if it.fn is None:
                continue
            t0 = time.perf_counter()
            own = it.fn()
            elapsed = own if isinstance(own, float) else time.perf_counter() - t0
            if rnd >= warmup:
                runs[it.key].append(elapsed)
    rows = {it.key: it.row for it in items}
    for it in items:
        if it.fn is not None:
            it.row.seconds = statistics.median(runs[it.key]) / it.units
    for it in items:
        base = rows.get(it.base) if it.base else None
        if it.row.seconds and base is not None and base.seconds:
            it.row.ratio = it.row.seconds / base.seconds
    return rows


@dataclass
class Report:
    """Everything measured in one run."""

    rows: list[Row] = field(default_factory=list)
    targets: list[tuple[str, float | None, float, str]] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)

    def add(self, row: Row) -> Row:
        """Appends a row and prints it."""
        self.rows.append(row)
        print(f"  {row.impl:<48} {row.threads:>2}  {fmt_time(row.seconds):>10}/{row.unit:<18} "
              f"{fmt_ratio(row.ratio):>8}  {row.check} {row.note}", flush=True)
        return row

    def agree(self, what: str, err: float, tol: float) -> tuple[bool, str]:
        """Records whether a peer agrees (``err <= tol``); a disagreement fails the run."""
        ok = bool(err <= tol)
        if not ok:
            self.failures.append(f"{what}: error {err:.2e} > {tol:.0e}")
        return ok, f"{'ok' if ok else 'DISAGREES'} {err:.1e} (tol {tol:.0e})"

    def timed(self, items: list[Timed], repeat: int, warmup: int = 1) -> dict[str, Row]:
        """Times ``items`` round-robin; returns their rows by key (see :meth:`extend`).
        ``warmup=0`` where the agreement checks just ran every item once."""
        print(f"  timing {sum(it.fn is not None for it in items)} implementation(s) "
              f"round-robin, {repeat} rounds after {warmup} warm-up round(s) ...", flush=True)
        return time_interleaved(items, repeat, warmup)

    def extend(self, items: list[Timed]) -> None:
        """Appends (and prints) the rows of ``items``."""
        for it in items:
            self.add(it.row)

    def target(self, name: str, value: float | None, need: float, note: str = "") -> None:
        """Records a target: ``value`` (a speed ratio) must reach ``need``."""
        self.targets.append((name, value, need, note))


def fmt_time(s: float | None) -> str:
    """A duration with a unit that keeps 3-4 significant digits."""
    if s is None:
        return "-"
    for scale, unit in ((1e-6, "ns"), (1e-3, "us"), (1.0, "ms")):
        if s < scale:
            return f"{s / scale * 1e3:.4g} {unit}"
    return f"{s:.4g} s"


def fmt_ratio(r: float | None) -> str:
    """A speed ratio such as ``23.1x``."""
    return "-" if r is None else f"{r:.3g}x"


def speedup(a: Row, b: Row) -> float | None:
    """``a``'s time over ``b``'s (how much faster ``b`` is), if both were timed."""
    return a.seconds / b.seconds if (a.seconds and b.seconds) else None
