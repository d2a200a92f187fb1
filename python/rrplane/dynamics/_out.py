"""``out=``: results written into the caller's arrays, so that a loop of calls reuses its
outputs instead of faulting in fresh pages every time (at 10^7 samples the two fresh 80 MB
torque arrays cost a fifth of the call).

:func:`out_arrays` checks what the caller gave, by one rule for every entry: each array a
``numpy.ndarray`` of dtype float64, C-contiguous, writeable, of exactly the result's shape, the
arrays distinct and not overlapping; anything else is a :class:`ParameterError` (a wrong shape a
:class:`ShapeError`) naming the array and what is wrong. The core then fills them in place.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError, ShapeError


def out_arrays(out: Any, names: Sequence[str], shape: tuple[int, ...],
               result_type: type) -> list[NDArray[np.float64]]:
    """The arrays of ``out=`` to fill, checked.

    Parameters
    ----------
    out : result object, mapping, or sequence of numpy.ndarray
        A previous result of the same call (an instance of ``result_type``: its arrays named
        ``names`` are reused), a mapping of ``names`` to arrays, or the arrays in the order of
        ``names``.
    names : sequence of str
        The outputs, e.g. ``("M1", "M2")``.
    shape : tuple of int
        The shape every array must have.
    result_type : type
        The entry's result class.

    Returns
    -------
    list of numpy.ndarray
        The arrays, in the order of ``names``.

    Raises
    ------
    ParameterError
        ``out`` is not one of the accepted forms, or an array is not a writeable C-contiguous
        float64 numpy array, or two arrays overlap.
    ShapeError
        An array does not have the result's shape.
    """
    if isinstance(out, result_type):
        arrays = [getattr(out, k) for k in names]
    elif isinstance(out, dict):
        missing = [k for k in names if k not in out]
        if missing or len(out) != len(names):
            raise ParameterError(f"out: expected a mapping of exactly {', '.join(names)}, got "
                                 f"keys {', '.join(map(str, out))}")
        arrays = [out[k] for k in names]
    elif isinstance(out, (tuple, list)):
        if len(out) != len(names):
            raise ParameterError(f"out: expected {len(names)} arrays ({', '.join(names)}), got "
                                 f"{len(out)}")
        arrays = list(out)
    else:
        raise ParameterError(f"out: expected a {result_type.__name__} or the arrays "
                             f"{', '.join(names)} to fill, got a {type(out).__name__}")
    for name, a in zip(names, arrays):
        where = f"out.{name}"
        if not isinstance(a, np.ndarray) or isinstance(a, np.ma.MaskedArray):
            raise ParameterError(f"{where}: expected a numpy array to fill, got a "
                                 f"{type(a).__name__}")
        if a.dtype != np.float64:
            raise ParameterError(f"{where}: expected dtype float64, got {a.dtype}")
        if a.shape != shape:
            raise ShapeError(f"{where}: expected shape {shape}, got {a.shape}")
        if not a.flags.c_contiguous:
            raise ParameterError(f"{where}: the array to fill is not C-contiguous", name=where,
                                 value=a)
        if not a.flags.aligned:
            raise ParameterError(f"{where}: the array to fill is misaligned (its data does not "
                                 "start on an 8-byte boundary: a view into a byte buffer at an "
                                 "odd offset); pass numpy.empty(shape)", name=where, value=a)
        if not a.flags.writeable:
            raise ParameterError(f"{where}: the array to fill is read-only")
    for i, a in enumerate(arrays):
        for b, name in zip(arrays[i + 1:], names[i + 1:]):
            if np.may_share_memory(a, b):
                raise ParameterError(f"out.{names[i]} and out.{name} overlap: each output "
                                     "needs its own array")
    return arrays
