"""Compatibility name: the arm for the oracles lives in ``tests/oracles/bars.py``."""

from oracles.bars import Bars, coefficients

__all__ = ["Bars", "coefficients"]
