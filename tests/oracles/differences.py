"""Finite differences extrapolated (Richardson), the references of the exact derivatives.

Written for the tests from the textbook schemes; shares no code with rrplane.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np


def richardson(f: Callable[[Any], np.ndarray], x: Any, h: float) -> np.ndarray:
    """Central differences of steps ``h`` and ``h/2`` extrapolated once (error O(h^4)).

    ``x`` is a float or an array (a step along it); ``f(x)`` an array.
    """
    def central(step: float) -> np.ndarray:
        return (f(x + step) - f(x - step)) / (2 * step)

    return (4 * central(h / 2) - central(h)) / 3


def one_sided(f: Callable[[float], np.ndarray], x: float, h: float,
              side: float = 1.0) -> np.ndarray:
    """At a domain's edge: one-sided differences of steps ``h``, ``h/2``, ``h/4`` extrapolated
    twice (error O(h^3)), forward (``side=1``, a lower edge such as 0) or backward
    (``side=-1``, an upper edge such as an efficiency of 1)."""
    f0 = f(x)

    def one(step: float) -> np.ndarray:
        return (f(x + side * step) - f0) / (side * step)

    d = [one(h), one(h / 2), one(h / 4)]
    r1, r2 = 2 * d[1] - d[0], 2 * d[2] - d[1]
    return (4 * r2 - r1) / 3
