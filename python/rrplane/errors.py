"""Exceptions raised by rrplane (defined here, once; the binding raises these classes).

The Rust core's error variants map one to one onto these classes (crates/rrcore-py/src/
errors.rs lists every variant): the attributes below are set from the variant's fields, never
parsed from the message. Errors raised in Python leave the attributes they do not know as None.
The core's allocation failures raise MemoryError and an interrupt KeyboardInterrupt.
"""

from __future__ import annotations


class RrplaneError(Exception):
    """Base class of every error rrplane raises on purpose."""

    def fields(self) -> dict[str, object]:
        """The error's attributes, to re-raise it with a longer message.

        Returns
        -------
        dict of str to object
            The keywords it was built with: ``type(e)(msg, **e.fields())`` rebuilds it.
        """
        return {k: v for k, v in vars(self).items() if not k.startswith("_")}


class ParameterError(RrplaneError, ValueError):
    """A parameter is outside its physical domain, not finite, or of the wrong kind.

    The message names the parameter and its offending value. Each keyword is kept as an
    attribute of the same name.

    Parameters
    ----------
    message : str, optional
        The message.
    name : str or None, optional
        The parameter's name (e.g. ``"m1"``, ``"arm.l1"``, ``"threads"``), or None.
    value : object, optional
        The offending value (a float from the core, the object given for a wrong type), or
        None.
    index : int or None, optional
        Flattened batch index of the offending value when the parameter is an array, or None.
    reason : str or None, optional
        What the value must satisfy (from the core), or None.
    """

    def __init__(self, message: str = "", *, name: str | None = None, value: object = None,
                 index: int | None = None, reason: str | None = None) -> None:
        super().__init__(message)
        self.name = name
        self.value = value
        self.index = index
        self.reason = reason


class ShapeError(ParameterError):
    """Input arrays whose shapes do not fit together (do not broadcast, wrong length).

    Each keyword is kept as an attribute of the same name.

    Parameters
    ----------
    message : str, optional
        The message.
    name, value, index, reason : optional
        As for :class:`ParameterError`.
    got : int or None, optional
        The length found.
    expected : str or None, optional
        What was expected, in words (from the core).
    """

    def __init__(self, message: str = "", *, name: str | None = None, value: object = None,
                 index: int | None = None, reason: str | None = None, got: int | None = None,
                 expected: str | None = None) -> None:
        super().__init__(message, name=name, value=value, index=index, reason=reason)
        self.got = got
        self.expected = expected


class IntegrationError(RrplaneError, RuntimeError):
    """A numerical integration could not proceed (the message gives batch index and time).

    Each keyword is kept as an attribute of the same name.

    Parameters
    ----------
    message : str, optional
        The message.
    index : int or None, optional
        Flattened batch index of the failing trajectory, or None.
    t : float or None, optional
        Time reached when it failed (s), or None.
    reason : str or None, optional
        Why it failed, or None.
    """

    def __init__(self, message: str = "", *, index: int | None = None, t: float | None = None,
                 reason: str | None = None) -> None:
        super().__init__(message)
        self.index = index
        self.t = t
        self.reason = reason


class NonFiniteError(ParameterError):
    """A result came out infinite or NaN although every input is finite.

    Some input is extreme enough for the arithmetic to overflow (e.g. ``omega=1e200``) or an
    arm reaches the centre of a central field. The message names the design index, the time
    sample and the inputs of that design that are extreme.

    Each keyword is kept as an attribute of the same name.

    Parameters
    ----------
    message : str, optional
        The message.
    name : str or None, optional
        The output (``"M1"``, ``"H"``, ...).
    value : object, optional
        The value found.
    index : int or None, optional
        The design (flattened batch index).
    reason : str or None, optional
        As for :class:`ParameterError`.
    sample : int or None, optional
        The time sample.
    t : float or None, optional
        Its time (s).
    hint : str or None, optional
        Which inputs are extreme.
    """

    def __init__(self, message: str = "", *, name: str | None = None, value: object = None,
                 index: int | None = None, reason: str | None = None,
                 sample: int | None = None, t: float | None = None,
                 hint: str | None = None) -> None:
        super().__init__(message, name=name, value=value, index=index, reason=reason)
        self.sample = sample
        self.t = t
        self.hint = hint


class PlatformSpecError(ParameterError):
    """A kind and values that do not make a platform or a law (the message names the key).

    The command line and the TOML reader report it in their own words.

    Parameters
    ----------
    message : str, optional
        The message.
    name, value, index, reason : optional
        As for :class:`rrplane.ParameterError`.
    """


class ConfigError(ParameterError):
    """A sweep configuration file that cannot be used (the message names file, table and key).

    Parameters
    ----------
    message : str, optional
        The message.
    name, value, index, reason : optional
        As for :class:`rrplane.ParameterError`.
    """


class SweepStoreError(RrplaneError, ValueError):
    """A store that cannot be used: written by a different sweep, or not a sweep store."""


class MissingDependencyError(RrplaneError, ImportError):
    """An optional dependency is not installed; the message says how to install it.

    xarray, zarr, dask and tqdm are optional dependencies of sweeps (``rrplane[sweep]``).
    """


class InternalError(RrplaneError, RuntimeError):
    """A bug in rrplane's core (a Rust panic caught at the binding): please report it."""


class UnitsWarning(UserWarning):
    """A value that looks like it was given in the wrong unit.

    Kilometres for metres, degrees for radians: the message says which unit is expected and
    what the value would be in it.
    """
