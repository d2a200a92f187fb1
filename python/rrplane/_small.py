"""Small calls: one design and a few samples, without the per-call cost of the general path.

An optimizer or a controller calls :func:`rrplane.inverse_dynamics` many times with one design
and a few samples. The general path converts every parameter to columns, checks their shapes
with numpy, hands the work to a thread pool and allocates through numpy: tens of microseconds
around a microsecond of arithmetic. Here:

* the model objects are frozen, so each scalar one is converted once into the binding's
  ``OneDesign`` (plain numbers, already validated at construction) and cached on the object
  (:func:`one_design`; dropped when the object is pickled or copied);
* the binding checks the times by the core's one rule (same messages as the general path),
  computes inline on the calling thread and returns the two torque arrays.

Whatever this path does not handle (arrays of designs, explicit joint states, a free platform,
the platform frame, loads, an option added later, a ``t`` that is not already a 1-D float64
array, ...) returns None, and the caller takes the general path: the answer and every error
message are the general path's, this one only skips work.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import _core

#: The key under which a model object caches its ``OneDesign`` (or False: not a scalar one).
CACHE_KEY = "_one_design"
#: The key under which a model object caches its columns of the batch shape ``()``.
COLUMNS_KEY = "_columns_of_one"
_CACHED = (CACHE_KEY, COLUMNS_KEY)


def columns_of_one(obj: Any, make: Callable[[], Any]) -> Any:
    """A frozen model object's core columns of one design (shape ``()``), made once by
    ``make`` and cached on the object.

    Parameters
    ----------
    obj : Arm, Platform, Cycloidal or PointToPoint
        The model object.
    make : callable
        Builds the columns.

    Returns
    -------
    rrplane._core.ArmColumns or PlatformColumns or LawColumns or PointToPointColumns
        The cached columns (their arrays are the cache's own, never handed out to be written).
    """
    d = obj.__dict__
    cols = d.get(COLUMNS_KEY)
    if cols is None:
        cols = d[COLUMNS_KEY] = make()
    return cols


def one_design(obj: Any) -> Any:
    """The binding's ``OneDesign`` of a frozen model object of one design, or None.

    Parameters
    ----------
    obj : Arm, Platform, Cycloidal or PointToPoint
        A model object.

    Returns
    -------
    rrplane._core.OneDesign or None
        Its parameters held in the binding (computed once and cached on ``obj``); None when
        ``obj`` is a batch (a parameter is an array), has a field the fast path does not
        know, or is not one the fast paths take (a subclass, an arm with drive trains, a free
        platform): the binding's ``inverse_fast`` trusts a cached ``OneDesign`` on an object
        of exactly its class.
    """
    d = obj.__dict__
    held = d.get(CACHE_KEY)
    if held is None:
        held = (_core.one_design(obj.columns(())) if obj.shape == () and _plain(obj)
                else False)
        held = held if held is not None else False
        d[CACHE_KEY] = held
    return held or None


def _plain(obj: Any) -> bool:
    """Whether ``obj`` is exactly an Arm without drive trains, a prescribed Platform, a
    Cycloidal or a PointToPoint (the objects of the fast paths)."""
    from .model import Arm, Cycloidal, Platform, PointToPoint

    kind = type(obj)
    if kind is Arm:
        return bool(obj.drives is None)
    if kind is Platform:
        return bool(obj.kind != "free")
    return kind is Cycloidal or kind is PointToPoint


def without_cache(state: dict[str, Any]) -> dict[str, Any]:
    """A model object's ``__dict__`` without its caches (for pickling and copy).

    Parameters
    ----------
    state : dict
        The object's ``__dict__``.

    Returns
    -------
    dict
        A copy without :data:`CACHE_KEY` and :data:`COLUMNS_KEY`.
    """
    return {k: v for k, v in state.items() if k not in _CACHED}


def inverse_one(arm: Any, platform: Any, motion: Any, t: Any, out: Any = None,
                check_out: Callable[..., Any] | None = None,
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """``(M1, M2)`` of one design at the times ``t`` by the fast path, or None (take the
    general path).

    Parameters
    ----------
    arm, platform, motion : Arm, Platform, Cycloidal or PointToPoint
        Model objects, already checked to be of exactly these types by the caller.
    t : numpy.ndarray
        The times (s); anything but a non-empty 1-D contiguous float64 array of at most
        ``rrplane._core`` 's inline size returns None.
    out : object, optional
        The caller's ``out=``, checked by ``check_out(out, t.shape)`` once this path applies
        (so that its errors are the general path's).
    check_out : callable, optional
        The checker of ``out`` (returns the pair of arrays).

    Returns
    -------
    tuple of numpy.ndarray or None
        The torques (N m), shape ``t.shape``; None when this path does not apply.
    """
    a = one_design(arm)
    if a is None:
        return None
    p = one_design(platform)
    if p is None:
        return None
    m = one_design(motion)
    if m is None:
        return None
    if t.ndim != 1:
        return None
    pair = None
    if out is not None:
        if check_out is None:
            return None
        pair = check_out(out, t.shape)
    r = _core.inverse_one(a, p, m, t, pair)
    return None if r is None else (r[0], r[1])
