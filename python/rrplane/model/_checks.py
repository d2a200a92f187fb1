"""Checks and helpers the model objects share: a parameter's domain over every element, the
units warning, and the objects' repr."""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import numpy as np

from .._params import as_real
from ..errors import ParameterError, UnitsWarning


def units_warning(message: str, stacklevel: int = 3) -> None:
    """Warn with :class:`rrplane.UnitsWarning` at the caller of the public constructor.

    The default stacklevel 3 counts this helper, then the constructor that calls it.
    """
    warnings.warn(message, UnitsWarning, stacklevel=stacklevel)


def check_all(name: str, values: np.ndarray, ok: np.ndarray, what: str) -> None:
    if not np.all(ok):
        i = int(np.flatnonzero(~ok.reshape(-1))[0])
        raise ParameterError(f"{name} = {values.reshape(-1)[i]}: {what}")


def model_repr(obj: object, params: Mapping[str, object]) -> str:
    def fmt(v: object) -> str:
        return f"array{v.shape}" if isinstance(v, np.ndarray) else repr(v)

    inner = ", ".join(f"{k}={fmt(v)}" for k, v in params.items() if v is not None)
    return f"{type(obj).__name__}({inner})"


def positive_scalar(name: str, value: float) -> float:
    v = as_real(name, value)
    assert v is not None
    if not v > 0:
        raise ParameterError(f"{name} = {v}: must be positive and finite")
    return v
