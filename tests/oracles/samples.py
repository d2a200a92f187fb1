"""Random joint states and the agreement rules of the oracle tests (plain numpy).

Shares no code with rrplane: :func:`random_states` builds ``rrplane.JointStates`` only to hand
the states to the code under test.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from rrplane import JointStates

Array = NDArray[np.float64]


def random_states(rng: np.random.Generator, n: int) -> JointStates:
    """Random absolute angles in [-pi, pi], rates in [-3, 3] rad/s and accelerations in
    [-10, 10] rad/s^2."""
    return JointStates(*rng.uniform(-math.pi, math.pi, (2, n)), *rng.uniform(-3, 3, (2, n)),
                       *rng.uniform(-10, 10, (2, n)))


def max_rel(core: Array, ref: Array) -> float:
    """max |core - ref| over the largest |ref| (the oracle tests' normwise rule)."""
    return float(np.max(np.abs(core - ref)) / np.max(np.abs(ref)))


def max_rel_pairs(pairs: list[tuple[Array, Array]]) -> float:
    """max |got - ref| / max(|ref|, S) over ``pairs`` of (got, ref), S = the largest |ref| over
    all the pairs (one case): since S >= |ref|, a normwise relative error."""
    scale = max(float(np.max(np.abs(ref))) for _, ref in pairs)
    assert scale > 0
    return max(
        float(np.max(np.abs(np.asarray(got) - ref) / np.maximum(np.abs(ref), scale)))
        for got, ref in pairs
    )
