"""Fixtures of the figure tests."""

from __future__ import annotations

from collections.abc import Iterator

import pytest


@pytest.fixture
def close_figures() -> Iterator[None]:
    """Close every pyplot figure after the test (a test module opts in with ``usefixtures``)."""
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
