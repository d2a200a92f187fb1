"""Running a sweep in-process or on a Dask client, into memory or a store: :func:`sweep`."""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._params import Default, check_sweep_keywords, renamed_keyword
from ..errors import ParameterError
from ..model import Arm, JointStates, Law, Platform

if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

    from ..model.sources import TorqueSource

from .chunking import Chunking, grid_chunking
from .chunks import run_chunk
from .dataset import _dataset, dataset_attrs
from .fingerprint import STORE_FORMAT, _digest, fingerprint_components
from .optional import _require
from .plan import _MISSING, SweepPlan, default_chunk_size, make_plan
from .store import _Store

# running

#: Largest result (bytes) that ``sweep(..., store=...)`` returns loaded in memory; a larger one
#: is returned as the store's lazy Dataset.
RESULT_IN_MEMORY = 256 * 2**20


OnResult = Callable[[int, Mapping[str, NDArray[np.float64]]], None]


def _run_in_process(plan: SweepPlan, chunking: Chunking, todo: Sequence[int],
                    accept: OnResult) -> None:
    for i in todo:
        accept(i, run_chunk(plan, *chunking.bounds(i)))


def _check_client(client: Any) -> None:
    if client is not None and not callable(getattr(client, "submit", None)):
        raise ParameterError(f"client = {client!r}: expected a dask.distributed.Client (or None "
                             "to run in-process)")


def _run_on_client(client: Any, plan: SweepPlan, chunking: Chunking, todo: Sequence[int],
                   accept: OnResult) -> None:
    """One Dask task per chunk, a bounded number in flight (so results never pile up in this
    process); results written as they complete; the rest cancelled on error."""
    distributed = _require("distributed")
    try:
        slots = sum(client.nthreads().values())
    except Exception:  # noqa: BLE001 - a client without workers' info: a fixed window
        slots = 2
    window = max(4, 2 * slots)
    pending = iter(todo)
    futures: dict[Any, int] = {}
    queue = distributed.as_completed(with_results=True)

    def submit() -> None:
        i = next(pending, None)
        if i is not None:
            future = client.submit(run_chunk, plan, *chunking.bounds(i), pure=False)
            futures[future] = i
            queue.add(future)

    try:
        for _ in range(window):
            submit()
        for future, values in queue:
            accept(futures.pop(future), values)
            submit()
    finally:
        if futures:
            client.cancel(list(futures))


def _available_memory() -> int | None:
    """Bytes this process can still allocate, as far as Linux tells (None: unknown)."""
    limits = []
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    limits.append(int(line.split()[1]) * 1024)
    except (OSError, ValueError, IndexError):
        pass
    try:
        import resource

        soft = resource.getrlimit(resource.RLIMIT_AS)[0]
        if soft != resource.RLIM_INFINITY:
            with open("/proc/self/statm", encoding="ascii") as f:
                used = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
            limits.append(soft - used)
    except (ImportError, OSError, ValueError, IndexError):
        pass
    return min(limits) if limits else None


def _in_memory_result(n: int, variables: Sequence[str]) -> dict[str, NDArray[np.float64]]:
    """NaN-filled result arrays, after checking that they fit."""
    need = 8 * n * len(variables)
    message = (f"the sweep's result needs {need} bytes ({need / 2**30:.3g} GiB: {n} designs x "
               f"{len(variables)} variables x 8 bytes) in memory, more than is available; pass "
               "store= (a directory) to stream it to a Zarr store chunk by chunk, or sweep "
               "fewer designs")
    available = _available_memory()
    if available is not None and need > available:
        raise MemoryError(message)
    try:
        return {v: np.full(n, np.nan) for v in variables}
    except MemoryError:
        raise MemoryError(message) from None


#: ``dynamics``'s default (its identity tells a given ``dynamics=`` from the default).
_INVERSE = Default("inverse")


def sweep(
    arm: Arm,
    platform: Platform,
    motion: Law | JointStates | None,
    t: ArrayLike | None,
    grid: Mapping[str, ArrayLike],
    *,
    frame: str = "inertial",
    dynamics: str = _INVERSE,
    reduce: Sequence[str] | None = None,
    chunk_size: int | None = None,
    store: str | os.PathLike[str] | Any | None = None,
    client: Any = None,
    progress: bool = False,
    torque: TorqueSource = _MISSING,
    simulate_options: Mapping[str, Any] | None = None,
    threads: int | None = None,
    wrt: Sequence[str] | str | None = None,
    samples: int | None = None,
    window: bool = False,
    kind: str | None = None,
) -> xr.Dataset:
    """Reduce the dynamics of every design of a grid's outer product to a labelled Dataset.

    Parameters
    ----------
    arm, platform, motion : Arm, Platform, Cycloidal, PointToPoint, SplineLaw, JointStates or None
        The values of everything not swept (single values). ``motion`` is a
        :class:`Cycloidal`, :class:`PointToPoint` or :class:`SplineLaw` law, or
        (``dynamics="inverse"``) explicit :class:`JointStates` of shape ``t.shape`` shared by every
        design; with ``dynamics="forward"`` it may be None (the torque source's law). A
        SplineLaw's coefficients ``coef1 coef2`` are shared by every design (not a grid axis);
        they enter the store's fingerprint and the Dataset's attributes.
    t : array_like or None
        1-D array of times (s), shared by every design. A reduction covers the move: ``t``
        must start at or before 0 and end at or after the longest move of the grid (a
        Cycloidal's period ``2 pi/omega0``, a PointToPoint's or SplineLaw's ``duration``),
        else the sweep is refused with the designs named, unless ``window=True``. None: each
        design is sampled over its own move, ``samples`` times from 0 to its end (the Dataset
        then has the variable ``t_stop``, s); explicit joint states need ``t``.
    grid : mapping of str to array_like
        Parameter names mapped to 1-D arrays of finite values; the sweep is their outer
        product, with one dimension per name in this order. Names: ``l1 l2 m1 m2 c1 c2 J1 J2``
        (arm), ``omega omega_dot radius gravity_x gravity_y`` (platform; on a station
        ``altitude`` instead, which re-derives omega, radius and the field as
        :meth:`Platform.station` does), ``A1 A2 phi10 phi20`` and ``omega0`` (Cycloidal) or
        ``duration profile accel_fraction`` (PointToPoint; ``profile`` a list of names) or
        ``duration`` (SplineLaw).
    frame : {"inertial", "platform"}, optional
        ``"inertial"`` or ``"platform"``: the formulation of the torques (``dynamics="inverse"``).
    dynamics : {"inverse", "forward"}, optional
        ``"inverse"``: the motor torques of ``motion``, reduced in the Rust core to
        ``M1_peak M2_peak`` (``max |M|``), ``M1_rms M2_rms`` (sqrt(int M^2 dt / (t[-1] - t[0]))),
        ``P1_peak P2_peak`` (``max |P|``, with the motor powers P1 = M1 dphi1 and
        P2 = M2 (dphi2 - dphi1)), ``work`` (``int (|P1| + |P2|) dt``) and ``net_work``
        (int (P1 + P2) dt), integrals by the trapezoidal rule over ``t``; on request (by name
        in ``reduce``) also the loads on the platform, ``F_peak`` (N), ``Mz_peak``,
        ``M0_peak``, ``M0_rms`` (N m) and ``angular_impulse`` (int M0 dt, N m s).
        ``"forward"``: :func:`rrplane.simulate` under ``torque`` from the reference law's state
        at ``t[0]``, reduced per chunk to ``phi1_err_peak phi2_err_peak``
        (``max over t of |phi_i - phi_i_ref|``, the reference being the torque source's law with
        the swept law parameters) and the final state ``phi1_final phi2_final dphi1_final
        dphi2_final`` at ``t[-1]``.
    reduce : sequence of str or None, optional
        The variables to keep (default: all of the dynamics' torque or state variables; the
        loads' reductions only when named).
    chunk_size : int or None, optional
        At most this many designs per chunk (default: :func:`default_chunk_size`); memory is
        O(chunk_size). A chunk is a block of whole trailing rows of the grid (see
        :func:`grid_chunking`), which is also one zarr chunk of the store's arrays.
    store : str or os.PathLike or zarr store or None, optional
        A Zarr store (a directory path, or a zarr store object): chunks are written as they
        finish and nothing of the grid's size is held in memory; rerunning with the same
        arguments resumes, computing only the chunks that are missing (after checking the
        metadata and the checksum of every chunk it keeps).
    client : dask.distributed.Client or None, optional
        A ``dask.distributed.Client`` (anything with ``submit``): chunks run as tasks on
        its workers. Default: in-process
        on all cores.
    progress : bool, optional
        Show a tqdm progress bar over chunks.
    torque : Feedforward or Tracking or SampledTorque or None
        ``dynamics="forward"`` only (required there): :class:`Feedforward`, :class:`Tracking`,
        :class:`SampledTorque` (shared by every design) or None (free motion). A Feedforward
        or Tracking source's law is replaced by the swept law; its ``arm`` and ``platform``
        (if given) stay fixed, e.g. torques planned for a fixed platform applied across omega.
    simulate_options : mapping of str to object or None, optional
        ``dynamics="forward"`` only: keyword arguments of :func:`rrplane.simulate` (method, rtol,
        atol, step, max_step, max_steps, q0, dq0).
    threads : int or None, optional
        Threads per chunk in the core (default: all cores in-process; on a Dask worker, the
        worker's thread count, so a cluster never runs more compute threads than it has
        worker threads); results do not depend on it.
    wrt : sequence of str or str or None, optional
        ``dynamics="inverse"`` without drive trains only: parameter names from
        :data:`rrplane.DERIVATIVE_PARAMS` (a swept name too: the derivative along its axis).
        For every kept reduction that has a gradient
        (:data:`rrplane.sweep.gradients.GRADIENT_REDUCTIONS`: all but ``nonfinite``) and every
        name the Dataset gains ``d<var>_d<name>`` (e.g. ``dM1_rms_dm2``, units the
        reduction's per the parameter's), computed in the core chunk by chunk
        (docs/theory.md §19): an rms, ``work``, ``net_work`` and ``angular_impulse`` exactly
        (the derivative of their trapezoidal formula), a peak by the derivative at the peak's
        sample (``sgn(M) dM/dp`` there; one-sided where the peak moves between samples).

    samples : int or None, optional
        With ``t=None``: the samples of each design's move (default 1001).
    window : bool, optional
        With an explicit ``t``: reduce over ``t`` as given even where it ends before a
        design's move (a window of the move; default False refuses it).
    kind : str or None, optional
        Deprecated spelling of ``dynamics`` (one release, with a DeprecationWarning).

    Returns
    -------
    xarray.Dataset
        One data variable per reduction (then per gradient), of the grid's shape, with the
        grid's values as coordinates; attributes record the fixed parameters, t's range and
        size, the frame and the package version. With ``store``, a result of at most
        ``RESULT_IN_MEMORY`` bytes (256 MiB) is read back from the store into memory; a larger
        one is the store's lazy Dataset (dask arrays backed by its chunks: keep the store until
        it is computed). Without a store, an in-memory one.

    Raises
    ------
    ParameterError
        Unknown grid name, empty or non-finite values, times not strictly increasing, bad
        fixed parameters or options, a ``client`` that is not a Dask client; in ``wrt`` an
        unknown, repeated or inapplicable name (``omega0`` of a PointToPoint, a law's on
        joint states, ``altitude`` off a station), a forward sweep, a sweep with drive
        trains or a central field, or no kept reduction with a gradient.
    SweepStoreError
        ``store`` holds a different sweep, is not a sweep store (or of an older format), has
        edited metadata or a corrupt chunk (the message names it and says what to do).
    MemoryError
        Without ``store``, the result (8 bytes per design and variable) does not fit in memory.
    MissingDependencyError
        xarray (always), zarr (``store``), dask (``client``) or tqdm (``progress``) missing.
    """
    _require("xarray")
    dynamics = renamed_keyword("sweep", "kind", "dynamics", kind, dynamics, _INVERSE)
    check_sweep_keywords(grid, frame=frame, dynamics=dynamics, reduce=reduce, chunk_size=chunk_size,
                         progress=progress, simulate_options=simulate_options, threads=threads)
    _check_client(client)
    plan = make_plan(arm, platform, motion, t, grid, frame=frame, dynamics=dynamics, reduce=reduce,
                     torque=torque, simulate_options=simulate_options, threads=threads,
                     wrt=wrt, samples=samples, window=window)
    n = plan.size
    if chunk_size is None:
        chunk_size = default_chunk_size(plan)
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, (int, np.integer)) \
            or chunk_size < 1:
        raise ParameterError(f"chunk_size = {chunk_size!r}: expected a positive integer")
    chunk_size = int(min(chunk_size, n))
    chunking = grid_chunking(plan.shape, chunk_size)
    attrs = dataset_attrs(plan, chunk_size)
    todo = list(range(chunking.n_chunks))

    writer: _Store | None = None
    flat: dict[str, NDArray[np.float64]] = {}
    if store is not None:
        components = fingerprint_components(plan, chunk_size)
        meta: dict[str, Any] = {
            "format": STORE_FORMAT, "fingerprint": _digest(components),
            "components": components, "names": list(plan.names),
            "shape": list(plan.shape), "n": n, "chunk_size": chunk_size,
            "chunk_shape": list(chunking.chunks), "axis": chunking.axis,
            "n_chunks": chunking.n_chunks, "variables": list(plan.variables),
            "attrs": attrs,
        }
        meta = json.loads(json.dumps(meta))
        meta["checksum"] = _digest(meta)
        writer = _Store.open(store, meta, chunking, plan)
        done = writer.done(decode=True)
        todo = [i for i in todo if not done[i]]
    else:
        flat = _in_memory_result(n, plan.variables)

    def accept(i: int, values: Mapping[str, NDArray[np.float64]]) -> None:
        if writer is not None:
            writer.write(i, values)
        else:
            a, b = chunking.bounds(i)
            for v in plan.variables:
                flat[v][a:b] = values[v]
        if bar is not None:
            bar.update(1)

    bar = None
    if progress:
        tqdm = _require("tqdm")
        bar = tqdm.tqdm(total=chunking.n_chunks, initial=chunking.n_chunks - len(todo),
                        unit="chunk", desc=f"rrplane sweep ({n} designs)")
    try:
        if client is None:
            _run_in_process(plan, chunking, todo, accept)
        else:
            _run_on_client(client, plan, chunking, todo, accept)
    finally:
        if bar is not None:
            bar.close()
    if writer is not None:
        writer.consolidate()
        ds = writer.dataset(chunks_done=False)
        # A result that fits comfortably is returned in memory, so it does not depend on the
        # store staying as it is (zarr reads a chunk deleted later as NaN, its fill value);
        # a larger one stays the store's lazy Dataset.
        if n * len(plan.variables) * 8 <= RESULT_IN_MEMORY:
            ds = ds.load()
        return ds
    return _dataset(plan.names, plan.values, plan.variables, flat, attrs)
