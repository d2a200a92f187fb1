"""The model objects' shared base (:class:`ModelObject`) and their caches for small calls: one
design and a few samples, without the per-call cost of the general path.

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
from typing import Any, ClassVar

from .. import _core
from .._params import broadcast_shape, columns
from ._checks import model_repr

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
        platform): the binding's small path trusts a cached ``OneDesign`` on an object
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


#: The classes whose objects the fast paths take, each with its test of one object (an Arm
#: without drive trains, a prescribed Platform, any Cycloidal or PointToPoint). Each model
#: module registers its class here (:func:`takes_fast`), so this module imports none of them.
_FAST: dict[type, Callable[[Any], bool]] = {}


def takes_fast(cls: type, test: Callable[[Any], bool] = lambda obj: True) -> None:
    """Register ``cls`` (exactly: not its subclasses) as taken by the fast paths when
    ``test(obj)`` holds."""
    _FAST[cls] = test


def _plain(obj: Any) -> bool:
    """Whether ``obj`` is exactly of a registered class and passes its test."""
    test = _FAST.get(type(obj))
    return test is not None and bool(test(obj))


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


class ModelObject:
    """What the frozen model objects share: their parameters' batch shape, their columns for
    the core (one design's made once and cached), pickling without the caches, and the repr.

    A subclass sets :attr:`COLUMNS` to the binding's column class and defines ``params()``.
    """

    #: The binding's column class of the object (``rrplane._core.ArmColumns``, ...).
    COLUMNS: ClassVar[Callable[..., Any]]

    def params(self) -> dict[str, Any]:
        """The parameters by name."""
        raise NotImplementedError

    def _fixed_columns(self) -> dict[str, Any]:
        """Columns that are not parameters of the batch (a spline's coefficients); none."""
        return {}

    def _shown(self) -> dict[str, Any]:
        """What the repr shows: the parameters."""
        return self.params()

    def columns(self, shape: tuple[int, ...]) -> Any:
        """The core's columns of the object broadcast to a batch shape.

        Parameters
        ----------
        shape : tuple of int
            The batch shape S of the call.

        Returns
        -------
        rrplane._core.ArmColumns or PlatformColumns or LawColumns or SplineColumns
            Flat columns of length ``prod(S)`` (or 1 for a parameter shared by all): the
            object's :attr:`COLUMNS` class.
        """
        fixed = self._fixed_columns()
        if shape == () and not fixed:  # one design: made once (the object is frozen)
            return columns_of_one(self, lambda: self.COLUMNS(**columns(self.params(), ())))
        return self.COLUMNS(**columns(self.params(), shape), **fixed)

    @property
    def shape(self) -> tuple[int, ...]:
        """Batch shape of the object's parameters."""
        return broadcast_shape(self.params())

    def __getstate__(self) -> dict[str, Any]:
        # Pickled and copied without the fast path's caches.
        return without_cache(self.__dict__)

    def __repr__(self) -> str:
        return model_repr(self, self._shown())
