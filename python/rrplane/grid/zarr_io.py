"""Reading and writing a Zarr store's raw keys: documents, chunk bytes and their listing, run
synchronously over zarr's asynchronous store API."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    pass

from ..errors import SweepStoreError


def _codecs(zarr: Any) -> list[Any]:
    """Compression, then a crc32c checksum as the last bytes-to-bytes codec."""
    return [zarr.codecs.ZstdCodec(level=3), zarr.codecs.Crc32cCodec()]


def _sync(coro: Any) -> Any:
    from zarr.core.sync import sync

    return sync(coro)


def _get(store: Any, key: str) -> bytes | None:
    from zarr.core.buffer import default_buffer_prototype

    buf = _sync(store.get(key, prototype=default_buffer_prototype()))
    return None if buf is None else buf.to_bytes()


def _set(store: Any, key: str, data: bytes) -> None:
    from zarr.core.buffer import default_buffer_prototype

    _sync(store.set(key, default_buffer_prototype().buffer.from_bytes(data)))


def _get_many(store: Any, keys: Sequence[str]) -> list[bytes | None]:
    """Several values read concurrently (one round trip to zarr's event loop)."""
    import asyncio

    from zarr.core.buffer import default_buffer_prototype

    prototype = default_buffer_prototype()

    async def fetch() -> list[Any]:
        return await asyncio.gather(*(store.get(k, prototype=prototype) for k in keys))

    return [None if b is None else b.to_bytes() for b in _sync(fetch())]


def _keys(store: Any, prefix: str) -> set[str]:
    async def collect() -> set[str]:
        return {k async for k in store.list_prefix(prefix)}

    return _sync(collect())


def _linked(store: Any, key: str) -> bool:
    """Whether ``key`` of a local store, or a folder on its way, is a symbolic link."""
    root = getattr(store, "root", None)
    if root is None:
        return False
    parts = key.split("/")
    return any(os.path.islink(os.path.join(root, *parts[:n])) for n in range(1, len(parts) + 1))


def _json(store: Any, key: str, where: str) -> Any:
    """The JSON document ``key`` of the store (None if absent); SweepStoreError if unreadable."""
    data = _get(store, key)
    if data is None:
        return None
    try:
        doc = json.loads(data)
    except ValueError:
        doc = None
    if not isinstance(doc, dict):
        raise SweepStoreError(
            f"store {where}: {key} is not a JSON object (damaged or edited); delete the store "
            "and rerun the sweep"
        )
    return doc
