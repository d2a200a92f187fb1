"""Exceptions raised by rrplane.

The Rust core's error variants map one to one onto these classes (see crates/rrcore-py).
"""

from __future__ import annotations


class RrplaneError(Exception):
    """Base class of every error rrplane raises on purpose."""


class ParameterError(RrplaneError, ValueError):
    """A parameter is outside its physical domain, not finite, or of the wrong kind.

    The message names the parameter and its offending value.
    """


class ShapeError(ParameterError):
    """Input arrays whose shapes do not fit together (do not broadcast, wrong length)."""


class IntegrationError(RrplaneError, RuntimeError):
    """A numerical integration could not proceed (the message gives batch index and time)."""


class UnitsWarning(UserWarning):
    """A value that looks like it was given in the wrong unit (kilometres for metres, degrees
    for radians); the message says which unit is expected and what the value would be in it."""
