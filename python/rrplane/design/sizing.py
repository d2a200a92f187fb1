"""Sizing: the shortest move the drive trains allow (docs/theory.md §15.7).

:func:`min_duration` finds, for a :class:`~rrplane.PointToPoint` or
:class:`~rrplane.Cycloidal` law (its amplitudes, profile and start pose kept), the shortest
duration for which both motors stay within ``torque_max``, ``speed_max`` and
``torque_rms_max`` on a platform of constant rate, batched over designs and computed in the
Rust core (bracketing over durations, then a root finder on the margin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .. import _core
from .._params import as_array, as_real, as_threads, broadcast_shape, size
from ..errors import NonFiniteError, ParameterError
from ..model import LAWS, Arm, Cycloidal, Law, Platform, PointToPoint, SplineLaw
from ..model.drive import Drive, as_drives, drive_columns, drive_params

__all__ = ["LIMIT_NAMES", "LIMIT_UNITS", "Sizing", "min_duration", "with_duration"]

#: The limits a sizing compares, in the core's order (the names of :attr:`Sizing.margins`).
LIMIT_NAMES: tuple[str, ...] = tuple(_core.LIMIT_NAMES)
#: Units of the limits.
LIMIT_UNITS: dict[str, str] = {n: "rad/s" if n.startswith("speed") else "N m"
                               for n in LIMIT_NAMES}
#: Default samples of the move (``tau_j = j / (samples - 1)``).
DEFAULT_SAMPLES = 1001

#: The most samples of a move (each margin evaluation reads them in one piece).
MAX_SAMPLES = 1_000_000
#: The quantity each limit bounds (a drive reduction's name).
_QUANTITIES = {"torque_max1": "tau1_peak", "torque_max2": "tau2_peak",
               "torque_rms_max1": "tau1_rms", "torque_rms_max2": "tau2_rms",
               "speed_max1": "w1_peak", "speed_max2": "w2_peak"}
#: What each limit is, for messages.
_USES = {"torque_max": "peak motor torque", "torque_rms_max": "RMS motor torque",
         "speed_max": "peak rotor speed"}


@dataclass(frozen=True, eq=False)
class Sizing:
    """The shortest durations of :func:`min_duration`.

    Parameters
    ----------
    duration : numpy.ndarray
        The shortest duration of each design's move (s), shape S (a Cycloidal law's period
        ``2 pi / omega0``).
    binding : numpy.ndarray
        The limit that binds at that duration (a name of :data:`LIMIT_NAMES`, e.g.
        ``"torque_max1"``), shape S, dtype object.
    margins : dict of str to numpy.ndarray
        Each limit's ratio to its use at that duration (1 for the binding one, up to the root
        finder's tolerance; ``inf`` for a limit that is infinite or not used), shape S each.
    evaluations : numpy.ndarray
        Margin evaluations of each design's search (bracketing and root finder), shape S.
    law : Cycloidal or PointToPoint
        The law at the shortest durations (its ``duration``, or ``omega0 = 2 pi / duration``).
    """

    duration: NDArray[np.float64]
    binding: NDArray[Any]
    margins: dict[str, NDArray[np.float64]]
    evaluations: NDArray[np.float64]
    law: Law


def with_duration(law: Law, duration: Any) -> Law:
    """The law with another duration (its amplitudes, profile and start pose kept).

    Parameters
    ----------
    law : Cycloidal, PointToPoint or SplineLaw
        The law.
    duration : float or array_like
        The new duration (s), positive: a PointToPoint's or SplineLaw's ``duration``, a
        Cycloidal's period (``omega0 = 2 pi / duration``).

    Returns
    -------
    Cycloidal, PointToPoint or SplineLaw
        The law.

    Raises
    ------
    ParameterError
        For a duration that is not positive and finite, or a law of another type.
    """
    if isinstance(law, PointToPoint):
        return PointToPoint(law.A1, law.A2, duration, profile=law.profile,
                            accel_fraction=law.accel_fraction, phi10=law.phi10, phi20=law.phi20)
    if isinstance(law, SplineLaw):
        return law.with_params(duration=duration)
    if isinstance(law, Cycloidal):
        d = as_array("duration", duration)
        if not np.all(d > 0) or not np.all(np.isfinite(d)):
            bad = d.reshape(-1)[np.flatnonzero(~((d > 0) & np.isfinite(d)))[0]]
            raise ParameterError(f"duration = {float(bad)!r}: must be positive and finite",
                                 name="duration", value=float(bad))
        with np.errstate(over="ignore"):
            omega0 = 2 * math.pi / d if d.ndim else 2 * math.pi / float(d)
        return Cycloidal(law.A1, law.A2, omega0, phi10=law.phi10, phi20=law.phi20)
    raise ParameterError(f"law = {law!r}: expected rrplane.Cycloidal, rrplane.PointToPoint or "
                         "rrplane.SplineLaw", name="law", value=law)


def min_duration(arm: Arm, platform: Platform, law: Law, *,
                 drives: tuple[Drive, Drive] | None = None, samples: int = DEFAULT_SAMPLES,
                 max_iter: int = 100, rtol: float = 1e-13,
                 threads: int | None = None) -> Sizing:
    """The shortest duration of a move that both drive trains allow.

    For each design the law keeps its amplitudes, profile and start pose; its duration (a
    :class:`~rrplane.PointToPoint`'s or :class:`~rrplane.SplineLaw`'s ``duration``, a
    :class:`~rrplane.Cycloidal`'s period ``2 pi / omega0``) is the shortest for which both
    motors stay within ``torque_max`` (peak ``|tau|``), ``speed_max`` (peak ``|w|``) and
    ``torque_rms_max`` (RMS of ``tau`` over the move), ``tau`` and ``w`` as
    :func:`rrplane.inverse_dynamics` gives them with the drives (docs/theory.md §15.4), at
    ``samples`` equally spaced points of the move. The search (docs/theory.md §15.7) starts at
    the law's own duration, brackets on a geometric grid of durations (ratio ``2^(1/4)``) and
    refines with the Illinois root finder on the log of the margin, bounded by ``max_iter``
    iterations; it runs in the Rust core over all designs and answers Ctrl-C.

    Parameters
    ----------
    arm : Arm
        The arm; array parameters broadcast with the others to a batch shape S.
    platform : Platform
        A platform of constant rate: fixed, rotating, station, or general with
        ``omega_dot = 0`` and ``spin_duration = 0``.
    law : Cycloidal, PointToPoint or SplineLaw
        The move; its own duration is the search's start (a SplineLaw keeps its
        coefficients, so its path is the same, only faster or slower).
    drives : tuple of Drive, optional
        The two drives (default: the arm's, ``Arm(..., drives=...)``).
    samples : int, optional
        Samples of the move (3 to 10^6; default 1001).
    max_iter : int, optional
        Iterations of the root finder (default 100).
    rtol : float, optional
        Relative tolerance in duration, in (0, 0.1] (default 1e-13).
    threads : int or None, optional
        Number of threads (default: all cores); results do not depend on it.

    Returns
    -------
    Sizing
        The durations (s), the binding limits and the margins, shape S.

    Raises
    ------
    NonFiniteError
        A design whose motor torques at rest overflow, or whose RMS motor torque overflows
        from finite samples (an extreme parameter; the error names the quantity).
    ParameterError
        No drives, no finite limit, ``samples`` outside 3 to 10^6, a law or platform that
        does not fit (a free platform, a rate that changes in time), a limit that no duration
        can meet (exceeded at rest by the field, the platform's rotation or friction: the
        message names the limit, its value and the use at rest), or a move that loads no
        limited quantity (every duration meets the limits).
    """
    if not isinstance(arm, Arm):
        raise ParameterError(f"arm = {arm!r}: expected an rrplane.Arm", name="arm", value=arm)
    if not isinstance(platform, Platform):
        raise ParameterError(f"platform = {platform!r}: expected an rrplane.Platform",
                             name="platform", value=platform)
    if not isinstance(law, LAWS):
        raise ParameterError(f"law = {law!r}: min_duration sizes a rrplane.PointToPoint, "
                             "rrplane.SplineLaw or rrplane.Cycloidal law", name="law", value=law)
    pair = as_drives(drives) if drives is not None else arm.drives
    if pair is None:
        raise ParameterError("drives = None: min_duration needs the drive trains (drives= or "
                             "Arm(..., drives=(d1, d2)))", name="drives", value=None)
    if platform.kind == "free":
        raise ParameterError("platform: sizing on a free platform is not available (its rate "
                             "follows the arm, so every duration changes the platform's "
                             "motion); size on the platform the move is planned for",
                             name="platform", value=platform.kind)
    for name in ("samples", "max_iter"):
        v = locals()[name]
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise ParameterError(f"{name} = {v!r}: expected an integer", name=name, value=v)
    if not 3 <= samples <= MAX_SAMPLES:
        # every margin evaluation reads the whole move in one piece: beyond 10^6 samples one
        # piece runs for seconds without a chance to answer Ctrl-C, and the sampling error
        # (O(samples^-2)) is already below any duration tolerance
        raise ParameterError(f"samples = {samples}: must lie in 3 to {MAX_SAMPLES}",
                             name="samples", value=samples)
    rtol = float(as_real("rtol", rtol))  # type: ignore[arg-type]
    if not 0.0 < rtol <= 0.1:
        # the root finder stops within rtol of the shortest duration: 1 or more would accept
        # any bracketing point (a duration 16 % long passed with rtol = 1)
        raise ParameterError(f"rtol = {rtol!r}: the duration's relative tolerance must be in "
                             "(0, 0.1]", name="rtol", value=rtol)
    params = drive_params(pair)
    if all(np.all(np.isinf(np.asarray(params[k], dtype=float))) for k in LIMIT_NAMES):
        raise ParameterError("drives: every limit (torque_max, speed_max, torque_rms_max of "
                             "both drives) is inf: every duration meets them, there is no "
                             "shortest", name="torque_max1", value=math.inf)
    shape = broadcast_shape({**arm.params(), **platform.params(), **law.params(), **params})
    n = size(shape)
    out = _core.min_duration(n, arm.columns(shape), platform.columns(shape), law.columns(shape),
                             drive_columns(pair, shape), samples=samples, max_iter=max_iter,
                             rtol=rtol, threads=as_threads(threads))
    duration = np.asarray(out["duration"]).reshape(shape)
    code = np.asarray(out["binding"])
    margins = {k: np.asarray(out[k]).reshape(shape) for k in LIMIT_NAMES}
    flat_d = duration.reshape(-1)
    nan = np.flatnonzero(np.isnan(flat_d))
    if nan.size:
        i = int(nan[0])
        raise NonFiniteError(
            f"duration = nan for design {i}: the motor torques at rest are not finite (some "
            "parameter of the design is extreme enough to overflow)", name="duration",
            value=math.nan, index=i)
    bad = np.flatnonzero(np.isinf(flat_d))
    if bad.size:
        i = int(bad[0])
        name = LIMIT_NAMES[int(code[i])]
        limit = float(np.broadcast_to(params[name], shape).reshape(-1)[i])
        margin = float(margins[name].reshape(-1)[i])
        where = f" (design {i})" if n > 1 else ""
        if not margin > 0.0:
            # the use overflowed (an RMS whose squares exceed the float range, from finite
            # samples): the core's margin is limit / inf
            raise NonFiniteError(
                f"{name} = {limit:g} {LIMIT_UNITS[name]}{where}: the {_USES[name[:-1]]} of "
                f"drive {name[-1]} overflows the floating-point range (inf) although its samples "
                "are finite: some drive parameter (coulomb, viscous, gear) is extreme",
                name=_QUANTITIES[name], value=math.inf, index=i if n > 1 else None)
        use = limit / margin
        if int(np.asarray(out["evaluations"]).reshape(-1)[i]) > 1 and margin < 1.0:
            # The core's search doubled the duration until the use vanished in rounding
            # (docs/theory.md §15.7): the margins are those of the last duration resolved.
            raise ParameterError(
                f"{name} = {limit:g} {LIMIT_UNITS[name]}{where}: no duration can meet it "
                f"that the arithmetic resolves; the {_USES[name[:-1]]} of drive {name[-1]} falls "
                f"towards 0 as the move slows but is still {use:.6g} {LIMIT_UNITS[name]} at the "
                "slowest duration resolved (the limit is too small for the move)", name=name,
                value=limit, index=i if n > 1 else None)
        raise ParameterError(
            f"{name} = {limit:g} {LIMIT_UNITS[name]}{where}: no duration can meet it; as the "
            f"move becomes infinitely slow the {_USES[name[:-1]]} of drive {name[-1]} tends to "
            f"{use:.6g} {LIMIT_UNITS[name]} (the field, the platform's rotation or friction "
            "alone)", name=name, value=limit, index=i if n > 1 else None)
    none = np.flatnonzero(code == _core.NO_BINDING)
    if none.size:
        i = int(none[0])
        raise ParameterError(
            f"law: no limit binds{f' for design {i}' if n > 1 else ''}: every duration down to "
            f"{_core.SIZING_FLOOR:.3g} times the law's own meets the limits (the move loads no "
            "limited quantity, e.g. A1 = A2 = 0)", name="law", value=law,
            index=i if n > 1 else None)
    binding = np.array(LIMIT_NAMES, dtype=object)[code.astype(int)].reshape(shape)
    return Sizing(duration=duration, binding=binding, margins=margins,
                  evaluations=np.asarray(out["evaluations"]).reshape(shape),
                  law=with_duration(law, duration if shape else float(duration)))
