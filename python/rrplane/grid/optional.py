"""The import of the sweep's optional dependencies (xarray, zarr, dask, tqdm)."""

from __future__ import annotations

from typing import Any

from ..errors import MissingDependencyError


def _require(module: str) -> Any:
    """Import an optional dependency, or raise MissingDependencyError saying how to get it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingDependencyError(
            f"rrplane.sweep needs {module.split('.')[0]} (pip install 'rrplane[sweep]'): {exc}"
        ) from exc
