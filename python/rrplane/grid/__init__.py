"""Parameter sweeps at scale: reductions in the core, labelled results, resumable stores, Dask.

:func:`sweep` evaluates the outer product of a grid of parameter values and reduces each design's
torques (``dynamics="inverse"``) or simulated motion (``dynamics="forward"``) over time to a few
numbers, returned as an :class:`xarray.Dataset` with one dimension per swept parameter.

How it runs. The grid's outer product is flattened in C order and cut into chunks of at most
``chunk_size`` consecutive designs, each a block of whole trailing rows of the grid
(:func:`grid_chunking`). For each chunk the parameter columns are built with numpy
(swept parameters as columns of the chunk's length, the others as length-1 columns) and handed to
the Rust core, which computes the torques and reduces them while it goes
(``rrplane._core.reduce_inverse``): the time series are never materialized, so memory is bounded
by the chunk size whatever the grid's size. Each design is reduced by itself, in time order, so the
results do not depend on the chunking, the number of threads or the machine a chunk ran on.

* ``store``: a Zarr v3 store (a directory) that ``xarray.open_zarr`` reads: N-d arrays with
  dimension names, coordinates, attributes, consolidated metadata, a crc32c checksum on every
  chunk (layout: "the store" below). Each finished chunk is written at once, then marked done;
  nothing of the grid's size is held in memory. A sweep restarted with the same arguments
  checks the metadata, trusts a chunk only if it is flagged done, exists, passes its
  checksum and is the file this sweep wrote in that place (a digest per chunk and variable),
  and computes the rest. A store written by a different sweep, with edited metadata, a corrupt
  chunk or a chunk in the wrong place raises :class:`SweepStoreError`. :func:`open_sweep`
  reads a store back as a lazy Dataset.
* ``client``: a :class:`dask.distributed.Client`. Each missing chunk becomes one task
  (:func:`run_chunk`, fed plain numpy arrays), a bounded number in flight; results are gathered
  as they complete and written to the store. A worker lost mid-sweep makes Dask run its tasks
  again elsewhere.

xarray, zarr, dask and tqdm are imported only when needed (``pip install 'rrplane[sweep]'``).

Modules: :mod:`~rrplane.grid.plan` (the grid's names, axes, validation, the plan),
:mod:`~rrplane.grid.chunks` (a chunk's columns, computing it, the chunking),
:mod:`~rrplane.grid.fingerprint`, :mod:`~rrplane.grid.store` (the Zarr store, format 2),
:mod:`~rrplane.grid.dataset` (attributes, :func:`open_sweep`), :mod:`~rrplane.grid.run`
(:func:`sweep`), :mod:`~rrplane.grid.config` (the TOML reader), :mod:`~rrplane.grid.optional`,
:mod:`~rrplane.grid.gradients` (``wrt=``: the reductions' gradients, docs/theory.md §19).
The ``rrplane sweep`` command is :mod:`rrplane.cli.sweep`; ``rrplane.sweep`` is the function
:func:`sweep`, this package ``rrplane.grid``.
"""

from ..errors import ConfigError, MissingDependencyError, SweepStoreError
from .chunking import Chunking, grid_chunking
from .chunks import chunk_columns, run_chunk
from .config import SweepConfig, load_config, parse_config
from .dataset import dataset_attrs, open_sweep
from .fingerprint import STORE_FORMAT, fingerprint_components
from .gradients import (
    GRADIENT_REDUCTIONS,
    PEAK_REDUCTIONS,
    gradient_attrs,
    gradient_name,
    gradient_variables,
    parse_gradient_name,
)
from .names import (
    ARM_NAMES,
    COORD_UNITS,
    DRIVE_NAMES,
    DRIVE_REDUCTIONS,
    FORWARD_REDUCTIONS,
    GRID_NAMES,
    INVERSE_REDUCTIONS,
    KINDS,
    LOAD_REDUCTIONS,
    MOTION_NAMES,
    PLATFORM_NAMES,
    SIMULATE_OPTIONS,
    SIZING_REDUCTIONS,
    VARIABLES,
)
from .plan import SweepPlan, default_chunk_size, make_plan
from .run import sweep
from .store import REFERENCES

__all__ = [
    "ARM_NAMES", "COORD_UNITS", "DRIVE_NAMES", "DRIVE_REDUCTIONS", "FORWARD_REDUCTIONS",
    "GRADIENT_REDUCTIONS", "GRID_NAMES", "INVERSE_REDUCTIONS", "KINDS", "PEAK_REDUCTIONS",
    "LOAD_REDUCTIONS",
    "MOTION_NAMES", "PLATFORM_NAMES", "REFERENCES", "SIMULATE_OPTIONS", "SIZING_REDUCTIONS",
    "STORE_FORMAT",
    "VARIABLES", "Chunking", "ConfigError", "MissingDependencyError", "SweepConfig", "SweepPlan",
    "SweepStoreError", "chunk_columns", "dataset_attrs", "default_chunk_size",
    "fingerprint_components", "gradient_attrs", "gradient_name", "gradient_variables",
    "grid_chunking", "load_config", "make_plan", "open_sweep", "parse_config",
    "parse_gradient_name", "run_chunk", "sweep",
]
