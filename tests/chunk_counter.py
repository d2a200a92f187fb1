"""Counting the chunks a sweep computes (the tests of stores, reuse and resumption)."""

from __future__ import annotations

import importlib
from typing import Any

import pytest

#: The runner whose ``run_chunk`` the counter replaces.
RUN_MODULE = importlib.import_module("rrplane.grid.run")


class CountingChunks:
    """Wraps rrplane.grid.run.run_chunk, recording the design ranges computed."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls: list[tuple[int, int]] = []
        self.real = RUN_MODULE.run_chunk
        monkeypatch.setattr(RUN_MODULE, "run_chunk", self)

    def __call__(self, plan: Any, start: int, stop: int) -> Any:
        self.calls.append((start, stop))
        return self.real(plan, start, stop)
