"""Conversion and checking of user parameters: the one place where every public entry point
(the model objects, inverse_dynamics, simulate, sweep) turns what it was given into what the
core reads, refusing silent coercions with a :class:`ParameterError` that names the parameter.

The rules, shared by every entry point:

* a number is a real number: a Python ``int`` or ``float`` (or ``fractions.Fraction``), a numpy
  integer or floating scalar, or a 0-d array of those. Refused: ``bool`` and ``numpy.bool_``
  (``True`` is not 1.0), ``str`` and ``bytes`` (``"1.5"`` is text), complex numbers, ``None``,
  dates, times and durations (``datetime``, ``timedelta``, ``numpy.datetime64``,
  ``numpy.timedelta64``), integers too large for a float (``10**400``);
* an array of numbers is a numpy array (or a list, tuple or array-like) whose dtype is integer
  or floating. Refused: boolean, complex, string, bytes, object, datetime and structured
  dtypes, lists holding any refused element, and numpy masked arrays (the mask would be lost:
  pass ``.filled(value)`` or ``.compressed()``);
* a count (``max_steps``, ``threads``, ``chunk_size``) is a Python or numpy integer, not a bool
  and not a float, even an integral one (:func:`as_count`);
* a flag is a Python or numpy bool, nothing else (``feedforward="no"`` is refused,
  :func:`as_flag`);
* a choice is one of the listed strings (:func:`as_choice`; the message lists them).

Finiteness and physical domains are the core's to check (one rule, one message), except where
a helper says otherwise.
"""

from __future__ import annotations

import datetime as _dt
import math
import numbers
import re
import textwrap
import warnings
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core
from .errors import ParameterError, ShapeError

#: The largest count a command line option or a configuration entry takes (samples, frames,
#: knots, steps, a range's ``num``): 2**40, already 8 TiB per array of float64. A larger one
#: is refused as bad input before any work (a count that merely does not fit in this machine's
#: memory is an out-of-memory failure instead).
MAX_COUNT = 2**40

#: A parameter: a number or an array of numbers (broadcast with numpy's rules).
Param = float | NDArray[np.float64]

#: The dtype kinds of an array of numbers: signed and unsigned integers, floats.
_NUMERIC_KINDS = "iuf"
_KIND_NAMES = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes",
               "O": "Python objects", "M": "datetimes", "m": "timedeltas", "V": "records"}
_TIME_TYPES = (_dt.date, _dt.time, _dt.timedelta, np.datetime64, np.timedelta64)


def _short(value: object) -> str:
    """``repr(value)``, shortened for a message."""
    text = repr(value)
    return text if len(text) <= 80 else text[:60] + " ... " + text[-12:]


def _why_not_number(value: object) -> str | None:
    """Why a scalar is not a real number (None if it is one)."""
    if value is None:
        return "a number is required, got None"
    if isinstance(value, (bool, np.bool_)):
        return "a boolean is not a number (write 1.0 or 0.0 if you mean one)"
    if isinstance(value, (str, bytes)):
        return "text is not a number (convert it with float() if you mean one)"
    if isinstance(value, (complex, np.complexfloating)):
        return "complex numbers are not accepted (the parameters are real)"
    if isinstance(value, _TIME_TYPES):
        return "dates, times and durations are not accepted (give seconds as a float)"
    if not isinstance(value, numbers.Real):
        return f"expected a real number, got a {type(value).__name__}"
    return None


def _scalar(name: str, value: Any, element: bool = False) -> float:
    why = _why_not_number(value)
    if why is not None:
        lead = "expected an array of numbers; " if element else ""
        raise ParameterError(f"{name} = {_short(value)}: {lead}{why}", name=name, value=value)
    try:
        return float(value)
    except OverflowError:
        raise ParameterError(
            f"{name} = {_short(value)}: too large for a float (at most about 1.8e308)",
            name=name, value=value) from None
    except (TypeError, ValueError) as exc:  # a Real subclass that will not convert
        raise ParameterError(f"{name} = {_short(value)}: expected a real number", name=name,
                             value=value) from exc


def _check_leaves(name: str, value: Sequence[Any], index: tuple[int, ...] = ()) -> None:
    """Refuse a list or tuple holding anything but real numbers (numpy would coerce a bool or
    a numeric string silently)."""
    for i, item in enumerate(value):
        where = index + (i,)
        if isinstance(item, (list, tuple)):
            _check_leaves(name, item, where)
        elif isinstance(item, np.ndarray):
            _numeric_array(f"{name}[{', '.join(map(str, where))}]", item)
        else:
            _scalar(f"{name}[{', '.join(map(str, where))}]", item, element=True)


def _numeric_array(name: str, arr: np.ndarray) -> None:
    if isinstance(arr, np.ma.MaskedArray):
        raise ParameterError(
            f"{name}: a masked array is not accepted (its mask would be ignored); pass "
            "arr.filled(value) or arr.compressed()", name=name, value=arr)
    if arr.dtype.kind not in _NUMERIC_KINDS:
        what = _KIND_NAMES.get(arr.dtype.kind, f"dtype {arr.dtype}")
        raise ParameterError(
            f"{name}: an array of {what} (dtype {arr.dtype}) is not accepted; expected "
            "integers or floats", name=name, value=arr)


def as_array(name: str, value: Any, copy: bool = True) -> NDArray[np.float64]:
    """``value`` as a float64 array (any shape, possibly empty), by this module's rules: a new
    array, or with ``copy=False`` the caller's own when it already is a float64 array.

    Raises
    ------
    ParameterError
        ``value`` is not a real number or an array of real numbers (see the module's rules).
    """
    if isinstance(value, np.ma.MaskedArray):
        _numeric_array(name, value)
    if isinstance(value, (list, tuple)):
        _check_leaves(name, value)
    elif isinstance(value, (np.generic, str, bytes)) or (
            not isinstance(value, np.ndarray) and not hasattr(value, "__array__")
            and not isinstance(value, Sequence)):
        return np.array(_scalar(name, value))
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as exc:  # ragged lists and the like
        raise ParameterError(
            f"{name} = {_short(value)}: expected a number or an array of numbers", name=name,
            value=value) from exc
    if raw.dtype.kind == "O" and raw.ndim == 0:  # an array-like wrapping one Python object
        return np.array(_scalar(name, raw.item()))
    _numeric_array(name, raw)
    with np.errstate(over="ignore"):
        return np.array(raw, dtype=np.float64) if copy else np.asarray(raw, dtype=np.float64)


def as_param(name: str, value: ArrayLike) -> Param:
    """A float for a scalar, else a read-only float64 array; raises ParameterError otherwise."""
    arr = as_array(name, value)
    if arr.ndim == 0:
        return float(arr)
    if arr.size == 0:
        raise ParameterError(f"{name}: empty array", name=name, value=arr)
    arr.setflags(write=False)
    return arr


def as_real(
    name: str,
    value: Any,
    *,
    positive: bool = False,
    optional: bool = False,
) -> float | None:
    """A finite float (a single number, not an array).

    ``positive=True`` also requires ``value > 0``; ``optional=True`` lets None through (the
    caller's default).
    """
    if value is None and optional:
        return None
    if isinstance(value, np.ndarray) and value.ndim == 0 and not isinstance(
            value, np.ma.MaskedArray):
        value = value[()]
    v = _scalar(name, value)
    if not math.isfinite(v):
        raise ParameterError(f"{name} = {v}: must be finite", name=name, value=v)
    if positive and not v > 0:
        raise ParameterError(f"{name} = {v:g}: must be positive", name=name, value=v)
    return v


def as_count(
    name: str, value: Any, *, least: int = 1, most: int | None = None, optional: bool = False
) -> int | None:
    """An integer in ``[least, most]``: a Python or numpy integer, not a bool and not a float
    (``2.5``, ``2.0`` and ``True`` are refused). ``optional=True`` lets None through."""
    if value is None and optional:
        return None
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ParameterError(
            f"{name} = {_short(value)}: expected an integer >= {least}, got a "
            f"{type(value).__name__}", name=name, value=value)
    if value < least:
        raise ParameterError(f"{name} = {value}: expected an integer >= {least}", name=name,
                             value=value)
    if most is not None and value > most:
        raise ParameterError(f"{name} = {value}: expected an integer <= {most}", name=name,
                             value=value)
    return int(value)


def as_flag(name: str, value: Any) -> bool:
    """A Python or numpy bool; anything else (``"no"``, ``0``, None) is refused."""
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(
            f"{name} = {_short(value)}: expected True or False, got a {type(value).__name__}",
            name=name, value=value)
    return bool(value)


def as_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    """One of the strings ``choices`` (the message lists them)."""
    if not isinstance(value, str) or value not in choices:
        raise ParameterError(
            f"{name} = {_short(value)}: expected one of {', '.join(map(repr, choices))}",
            name=name, value=value)
    return value


def renamed(old: str, new: str, stacklevel: int = 3) -> None:
    """Warn that ``old`` is the deprecated spelling of ``new`` (a DeprecationWarning naming it).

    Every renamed keyword, attribute, key and TOML entry keeps its old spelling one release
    through a call of this at its entry point.
    """
    warnings.warn(f"{old} is deprecated: write {new} (the old spelling goes in the next "
                  "release)", DeprecationWarning, stacklevel=stacklevel)


class Default(str):
    """A renamed keyword's default text, an object of its own: :func:`renamed_keyword` tells it
    from the same text given by the caller by identity (Python interns short literals, so a
    plain ``"inverse"`` default would be the very object the caller passes)."""


def renamed_keyword(where: str, old: str, new: str, old_value: Any, new_value: Any,
                    default: Any) -> Any:
    """The value of keyword ``new`` of ``where``, given ``old_value`` of its old name ``old``.

    ``old_value`` None: the old keyword was not given, ``new_value`` is returned. Otherwise
    warns (DeprecationWarning, at the caller of ``where``) and returns ``old_value``; giving
    both (``new_value`` not the ``default`` object: a :class:`Default` for text, a float of
    the callee's own otherwise) is a :class:`ParameterError`. A :class:`Default` comes back
    as a plain str.
    """
    if old_value is None:
        return str(new_value) if isinstance(new_value, Default) else new_value
    if new_value is not default:
        raise ParameterError(f"{where}: give {new}= only ({old}= is its deprecated spelling)",
                             name=old, value=old_value)
    renamed(f"{where}({old}=...)", f"{new}=...", stacklevel=4)
    return old_value


_Documented = TypeVar("_Documented", bound=Callable[..., Any])
#: A docstring line that is only ``{name}``: where :func:`shared_doc` puts a fragment.
_FIELD = re.compile(r"^( *)\{(\w+)\}$", re.MULTILINE)


def shared_doc(**fragments: str) -> Callable[[_Documented], _Documented]:
    """Fill a docstring's ``{name}`` lines with fragments that several entries share.

    A fragment (the documentation of parameters, say, that two functions take alike) is
    written once; each line of the docstring that is only ``{name}`` becomes the fragment,
    re-indented to that line's indentation, so that it reads the same in a function's
    docstring and in a method's. The rest of the docstring is left as written, braces and all.

    Parameters
    ----------
    **fragments : str
        The fragments by field name (any common indentation is removed first).

    Returns
    -------
    callable
        A decorator that fills the docstring of the function or class it is given, and returns
        it. Under ``python -OO`` (no docstrings) it leaves the object alone.

    Raises
    ------
    KeyError
        At the decoration, for a field that no fragment fills.
    """
    def fill(obj: _Documented) -> _Documented:
        if obj.__doc__:
            obj.__doc__ = _FIELD.sub(
                lambda m: textwrap.indent(textwrap.dedent(fragments[m[2]]).strip("\n"), m[1]),
                obj.__doc__)
        return obj

    return fill


def shape_of(value: Param | None) -> tuple[int, ...]:
    """Shape of a parameter (``()`` for a float or None)."""
    return () if value is None or isinstance(value, float) else value.shape


def broadcast_shape(params: Mapping[str, Param | None]) -> tuple[int, ...]:
    """The batch shape S of several parameters; ShapeError naming them if they do not broadcast."""
    shapes = {k: shape_of(v) for k, v in params.items()}
    try:
        return tuple(np.broadcast_shapes(*shapes.values()))
    except ValueError:
        listed = ", ".join(f"{k} {s}" for k, s in shapes.items() if s != ())
        raise ShapeError(f"parameter shapes do not broadcast together: {listed}") from None


def column(value: Param, shape: tuple[int, ...]) -> NDArray[np.float64]:
    """The flat column the core reads: length 1 for a shared value, else ``prod(shape)``."""
    if isinstance(value, float):
        return np.array([value])
    if value.size == 1:
        return np.array([float(value.reshape(-1)[0])])
    return np.ascontiguousarray(np.broadcast_to(value, shape), dtype=np.float64).reshape(-1)


def columns(params: Mapping[str, Param | None], shape: tuple[int, ...]) -> dict[str, NDArray]:
    """Columns of every parameter that is set (None means: the core's default)."""
    return {k: column(v, shape) for k, v in params.items() if v is not None}


def size(shape: tuple[int, ...]) -> int:
    """Number of designs in a batch of shape S."""
    return math.prod(shape)


def as_times(t: ArrayLike, name: str = "t", *, check: bool = False,
             min_len: int = 1) -> NDArray[np.float64]:
    """A 1-D, non-empty float64 array of times.

    A single number is refused (``t = 0.5``: write ``[0.5]``), so results always have the times
    as their last axis. The core checks that the times are finite and strictly increasing in
    the pass that reads them; ``check=True`` applies that same rule here, at once (a sweep
    before any chunk runs, a SampledTorque at construction), with at least ``min_len``
    samples.
    """
    raw = as_array(name, t, copy=False)
    if raw.ndim != 1 or raw.size == 0:
        hint = f" (write [{float(raw)}] for one instant)" if raw.ndim == 0 else ""
        raise ParameterError(
            f"{name}: expected a non-empty 1-D array of times, got shape {raw.shape}{hint}",
            name=name, value=raw)
    arr = np.ascontiguousarray(raw)
    if check:
        from . import _core

        _core.check_times(name, arr, min_len)
    return arr


def as_threads(threads: object) -> int | None:
    """None (all cores) or a positive number of threads."""
    return as_count("threads", threads, optional=True)


#: Integration methods of :func:`rrplane.simulate` (the binding's one list of them).
METHODS: tuple[str, ...] = tuple(_core.METHODS)
#: Formulations of :func:`rrplane.inverse_dynamics` and :func:`rrplane.sweep`.
FRAMES: tuple[str, ...] = ("inertial", "platform")
#: Kinds of :func:`rrplane.sweep`.
SWEEP_KINDS: tuple[str, ...] = ("inverse", "forward")


def simulate_keywords(options: Mapping[str, Any]) -> dict[str, Any]:
    """The solver options of :func:`rrplane.simulate` (rtol, atol, step, max_step, max_steps,
    method), checked by the rules of simulate; other keys are passed through unchanged."""
    out = dict(options)
    for key in ("rtol", "atol"):
        if key in out:
            out[key] = as_real(key, out[key], positive=True)
    for key in ("step", "max_step"):
        if key in out:
            out[key] = as_real(key, out[key], positive=True, optional=True)
    if "max_steps" in out:
        out["max_steps"] = as_count("max_steps", out["max_steps"])
    if out.get("method") is not None:  # None: the core's default for the tolerance
        out["method"] = as_choice("method", out["method"], METHODS)
    return out


def check_sweep_keywords(
    grid: Any = None,
    *,
    frame: Any = "inertial",
    dynamics: Any = "inverse",
    reduce: Any = None,
    chunk_size: Any = None,
    progress: Any = False,
    simulate_options: Any = None,
    threads: Any = None,
) -> None:
    """The type checks of :func:`rrplane.sweep`'s arguments (store and client aside), by the
    same rules as every other entry point; the sweep itself checks names and domains."""
    as_choice("frame", frame, FRAMES)
    as_choice("dynamics", dynamics, SWEEP_KINDS)
    if reduce is not None and not isinstance(reduce, str):
        if not isinstance(reduce, (list, tuple)):
            raise ParameterError(
                f"reduce = {_short(reduce)}: expected a reduction name or a list of names",
                name="reduce", value=reduce)
        for i, r in enumerate(reduce):
            if not isinstance(r, str):
                raise ParameterError(f"reduce[{i}] = {_short(r)}: expected a reduction name",
                                     name="reduce", value=r)
    as_count("chunk_size", chunk_size, optional=True)
    as_flag("progress", progress)
    as_threads(threads)
    if simulate_options is not None:
        if not isinstance(simulate_options, Mapping):
            raise ParameterError(f"simulate_options = {_short(simulate_options)}: expected a "
                                 "mapping of simulate's keyword arguments",
                                 name="simulate_options", value=simulate_options)
        simulate_keywords(simulate_options)
        for key in ("q0", "dq0"):
            _shared_pair(key, simulate_options.get(key))
    if isinstance(grid, Mapping):
        for name, values in grid.items():
            if name != "profile":  # a dimension of names, checked by the sweep's plan
                as_array(f"grid[{name!r}]", values)


def _shared_pair(name: str, value: Any) -> None:
    """A sweep's ``q0`` or ``dq0``: None or one pair of numbers, shared by every design (an
    array would add batch axes of its own to each chunk's simulation)."""
    if value is None:
        return
    listed = isinstance(value, (list, tuple)) or (isinstance(value, np.ndarray)
                                                  and value.ndim != 0)
    pair = list(value) if listed else [value]
    if len(pair) != 2:
        raise ParameterError(f"simulate_options[{name!r}] = {_short(value)}: expected a pair "
                             f"(phi1, phi2) of numbers", name=name, value=value)
    for i, v in enumerate(pair):
        if as_array(f"{name}[{i}]", v).ndim != 0:
            raise ParameterError(f"simulate_options[{name!r}][{i}] = {_short(v)}: a sweep's "
                                 f"{name} is one pair of numbers shared by every design",
                                 name=name, value=value)
