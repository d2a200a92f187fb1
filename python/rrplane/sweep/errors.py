"""The sweep's exceptions and the import of its optional dependencies (xarray, zarr, dask, tqdm)."""

from __future__ import annotations

from typing import Any

from ..errors import RrplaneError


class SweepStoreError(RrplaneError, ValueError):
    """A store that cannot be used: written by a different sweep, or not a sweep store."""


class MissingDependencyError(RrplaneError, ImportError):
    """An optional dependency of sweeps (xarray, zarr, dask, tqdm) is not installed."""


def _require(module: str) -> Any:
    """Import an optional dependency, or raise MissingDependencyError saying how to get it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependencyError(
            f"rrplane.sweep needs {module.split('.')[0]} (pip install 'rrplane[sweep]'): {exc}"
        ) from exc
