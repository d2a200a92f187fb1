"""Exceptions raised by rrplane.

The Rust core's error variants map one to one onto these classes (see crates/rrcore-py);
its allocation failures raise MemoryError and an interrupt KeyboardInterrupt.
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


class NonFiniteError(ParameterError):
    """A result came out infinite or NaN although every input is finite.

    Some input is extreme enough for the arithmetic to overflow (e.g. ``omega=1e200``) or an
    arm reaches the centre of a central field. The message names the design index, the time
    sample and the inputs of that design that are extreme.
    """


class InternalError(RrplaneError, RuntimeError):
    """A bug in rrplane's core (a Rust panic caught at the binding): please report it."""


class UnitsWarning(UserWarning):
    """A value that looks like it was given in the wrong unit (kilometres for metres, degrees
    for radians); the message says which unit is expected and what the value would be in it."""
