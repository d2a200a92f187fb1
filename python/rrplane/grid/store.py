"""The Zarr store (format 3): layout, metadata, chunk checksums, chunk places and their
verification.

"""

from __future__ import annotations

import contextlib
import functools
import json
import math
import os
from collections.abc import Iterator, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import ParameterError, RrplaneError
from ..model import PROFILES

if TYPE_CHECKING:  # pragma: no cover
    import xarray as xr

from ..errors import SweepStoreError
from .chunking import Chunking
from .fingerprint import STORE_FORMAT, _digest, place_digest
from .gradients import gradient_attrs, parse_gradient_name
from .names import COORD_UNITS, VARIABLES
from .optional import _require
from .plan import SweepPlan
from .zarr_io import _codecs, _get, _get_many, _json, _keys, _linked, _set, _sync

_META = "rrplane_sweep"


# the store
#
# Layout (zarr v3, STORE_FORMAT 3), readable by xarray.open_zarr:
#   zarr.json            the group; attributes = the Dataset's attributes; consolidated metadata
#   <variable>/          float64, the grid's shape, dimension_names = the swept names, one zarr
#                        chunk per sweep chunk; attributes units, long_name
#   <name>/              float64 1-D coordinate of each swept name, dimension_names = [name]
#   _sweep/zarr.json     a group (ignored by xarray); attribute rrplane_sweep = the metadata
#   _sweep/done/         bool, one flag per sweep chunk
#   _sweep/digests/      uint64 (sweep chunk, variable): place_digest of the chunk file as written
# Every array's codecs end with crc32c, so a changed byte in any chunk is detected; the digests
# bind each chunk file to its variable, chunk index and sweep (a file copied, swapped, linked or
# brought from another sweep is refused).

#: The paper whose model rrplane implements (the Dataset's ``references``).
REFERENCES = "https://doi.org/10.13111/2066-8201.2019.11.4.11"
_SWEEP = "_sweep"
_DONE = "_sweep/done"
_DIGESTS = "_sweep/digests"
#: Done flags per zarr chunk of ``_sweep/done`` (each write replaces one small file atomically).
_DONE_CHUNK = 1024
_WRITE_EMPTY = {"write_empty_chunks": True}  # a chunk of all NaN is still a file: it was written


def _variable_attrs(v: str) -> dict[str, str]:
    """Units and long name of a data variable (a generic entry for a reduction not listed)."""
    grad = parse_gradient_name(v)
    if grad is not None:
        return gradient_attrs(grad[0], grad[1], VARIABLES[grad[0]]["units"])
    return dict(VARIABLES.get(v, {"long_name": f"{v} (reduction of the Rust core)"}))


def _coord_attrs(name: str) -> dict[str, str]:
    """Units and long name of a swept parameter's coordinate."""
    attrs = {"long_name": f"swept parameter {name}"}
    if name in COORD_UNITS:
        attrs["units"] = COORD_UNITS[name]
    if name == "profile":  # a dimension of names, held as codes (the Dataset shows the names)
        attrs["codes"] = "indices in rrplane.PROFILES: " + " ".join(PROFILES)
    return attrs


def _expected_documents(meta: Mapping[str, Any]) -> dict[str, dict[str, Any]]:
    """A copy of :func:`_documents` for ``meta`` (cached: built by zarr in memory)."""
    return json.loads(_documents(json.dumps(meta, sort_keys=True)))


@functools.lru_cache(maxsize=8)
def _documents(meta_json: str) -> str:
    """Every node's zarr.json as this version writes it for ``meta``: created in memory by zarr
    itself, so the comparison with a store covers every field (dtype, fill value, endianness,
    shape, chunks, codecs, dimension names, attributes)."""
    zarr = _require("zarr")
    meta = json.loads(meta_json)
    mem = zarr.storage.MemoryStore()
    root = zarr.open_group(store=mem, mode="w", zarr_format=3, attributes=dict(meta["attrs"]))
    names = list(meta["names"])
    for v in meta["variables"]:
        root.create_array(v, shape=tuple(meta["shape"]), chunks=tuple(meta["chunk_shape"]),
                          dtype="float64", fill_value=np.nan, compressors=_codecs(zarr),
                          dimension_names=names or None, attributes=_variable_attrs(v))
    for name, size in zip(names, meta["shape"]):
        root.create_array(name, shape=(size,), chunks=(size,), dtype="float64",
                          fill_value=np.nan, compressors=_codecs(zarr), dimension_names=[name],
                          attributes=_coord_attrs(name))
    group = root.create_group(_SWEEP, attributes={_META: dict(meta)})
    n_chunks = meta["n_chunks"]
    group.create_array("done", shape=(n_chunks,), chunks=(min(n_chunks, _DONE_CHUNK),),
                       dtype="bool", fill_value=False, compressors=[zarr.codecs.Crc32cCodec()])
    group.create_array("digests", shape=(n_chunks, len(meta["variables"])),
                       chunks=(min(n_chunks, _DONE_CHUNK), len(meta["variables"])),
                       dtype="uint64", fill_value=0, compressors=[zarr.codecs.Crc32cCodec()])
    docs = {}
    for key in sorted(_keys(mem, "")):
        if key.endswith("zarr.json"):
            docs[key[: -len("zarr.json")].rstrip("/")] = json.loads(_get(mem, key) or b"")
    return json.dumps(docs)


def _differences(found: Mapping[str, Any], want: Mapping[str, Any]) -> str:
    keys = sorted(set(found) | set(want))
    return ", ".join(k for k in keys if found.get(k) != want.get(k))


def _store_object(zarr: Any, store: Any, read_only: bool) -> tuple[Any, str]:
    """A zarr Store for ``store`` (a path or a zarr store) and how to name it in messages."""
    if isinstance(store, (str, os.PathLike)):
        where = os.fspath(store)
        return zarr.storage.LocalStore(where, read_only=read_only), where
    if isinstance(store, zarr.abc.store.Store):
        return store, repr(store)
    raise ParameterError(f"store = {store!r}: expected a directory path or a zarr store")


def _read_meta(store: Any, where: str) -> dict[str, Any] | None:
    """The sweep metadata of an existing store (None if the store is empty); SweepStoreError if
    it is not a sweep store of this format."""
    root = _json(store, "zarr.json", where)
    if root is None:
        if _keys(store, ""):
            raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store; give "
                                  "a new path or an empty directory")
        return None
    attrs = root.get("attributes") if isinstance(root, Mapping) else None
    old = attrs.get(_META) if isinstance(attrs, Mapping) else None
    if isinstance(old, Mapping):
        raise SweepStoreError(
            f"store {where}: written by an older rrplane (store format {old.get('format', 1)}); "
            f"this version reads and writes format {STORE_FORMAT} only: delete the store (or "
            "give another path) and rerun the sweep"
        )
    doc = _json(store, f"{_SWEEP}/zarr.json", where)
    meta = doc.get("attributes", {}).get(_META) if isinstance(doc, Mapping) else None
    if not isinstance(meta, Mapping) or "fingerprint" not in meta:
        raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store (no "
                              f"{_SWEEP}/zarr.json metadata); give a new path or an empty "
                              "directory")
    if meta.get("format") != STORE_FORMAT:
        raise SweepStoreError(
            f"store {where}: store format {meta.get('format')!r}; this version reads and writes "
            f"format {STORE_FORMAT} only: delete the store (or give another path) and rerun"
        )
    want = {k: v for k, v in meta.items() if k != "checksum"}
    try:
        ok = meta.get("checksum") == _digest(want)
    except ParameterError:
        ok = False
    if not ok:
        raise SweepStoreError(f"store {where}: its metadata ({_SWEEP}/zarr.json) was edited "
                              "(checksum mismatch); delete the store and rerun the sweep")
    return dict(meta)


def _check_documents(store: Any, where: str, docs: Mapping[str, dict[str, Any]],
                     consolidated: bool) -> list[str]:
    """Compare every node's metadata with what the sweep writes; the nodes that are missing.

    Root: only the attributes and kind are compared (its consolidated metadata is checked
    entry by entry when ``consolidated``).
    """
    missing = []
    root = _json(store, "zarr.json", where) or {}
    entries = (root.get("consolidated_metadata") or {}).get("metadata") if consolidated else None

    def bare(doc: Any) -> Any:  # a group's copy of its children is not its metadata
        if isinstance(doc, Mapping):
            return {k: v for k, v in doc.items() if k != "consolidated_metadata"}
        return doc

    for path, want in docs.items():
        key = f"{path}/zarr.json" if path else "zarr.json"
        found = bare(root if not path else _json(store, key, where))
        if found is None:
            missing.append(path)
            continue
        if found != want:
            what = _differences(found, want) if isinstance(found, Mapping) else "not a mapping"
            raise SweepStoreError(
                f"store {where}: the metadata of {path or 'the group'!r} ({key}) differs from "
                f"what this sweep writes (in: {what}); it was edited: delete the store and rerun "
                "the sweep"
            )
        if isinstance(entries, Mapping) and path and bare(entries.get(path)) != want:
            raise SweepStoreError(
                f"store {where}: the consolidated metadata (zarr.json) of {path!r} differs from "
                "its own zarr.json; delete the store and rerun the sweep"
            )
    return missing


def _corrupt(where: str, path: str, key: str, what: str,
             problem: BaseException | str) -> SweepStoreError:
    if isinstance(problem, BaseException):
        problem = f"{type(problem).__name__}: {problem}"
    return SweepStoreError(
        f"store {where}: {what} {path}/{key} is corrupt ({problem}); delete "
        f"that chunk file (or the whole store) and rerun the sweep to recompute it"
    )


@contextlib.contextmanager
def _damage_wrapped(where: str, what: str = "unusable") -> Iterator[None]:
    """Let rrplane's errors and OSError through; any other (zarr, numcodecs, JSON) becomes a
    SweepStoreError: ``store {where}: {what} (the error); delete the store and rerun ...``."""
    try:
        yield
    except (RrplaneError, OSError):
        raise
    except Exception as exc:  # noqa: BLE001 - zarr, numcodecs, JSON: wrap them
        raise SweepStoreError(f"store {where}: {what} ({type(exc).__name__}: {exc}); "
                              "delete the store and rerun the sweep") from None


class _Store:
    """A sweep's zarr v3 store (see the layout above): verified when opened, written chunk by
    chunk, read back lazily."""

    def __init__(self, store: Any, where: str, meta: dict[str, Any], chunking: Chunking) -> None:
        zarr = _require("zarr")
        self.store, self.where, self.meta, self.chunking = store, where, meta, chunking
        self._arrays: dict[str, Any] = {}
        try:
            self.group = zarr.open_group(store=store, mode="r" if store.read_only else "r+",
                                         zarr_format=3, use_consolidated=False)
        except Exception as exc:  # noqa: BLE001 - checked documents: anything else is damage
            raise SweepStoreError(f"store {where}: cannot be opened ({type(exc).__name__}: "
                                  f"{exc}); delete the store and rerun the sweep") from None

    def _array(self, path: str) -> Any:
        """The array ``path``, opened once (writes keep chunks of all NaN as files)."""
        if path not in self._arrays:
            self._arrays[path] = self.group[path].with_config(_WRITE_EMPTY)
        return self._arrays[path]

    @classmethod
    def open(cls, store: Any, meta: dict[str, Any], chunking: Chunking,
             plan: SweepPlan) -> _Store:
        """Create the store, or check an existing one (same sweep, unchanged metadata) and
        recreate the nodes that were deleted."""
        zarr = _require("zarr")
        obj, where = _store_object(zarr, store, read_only=False)
        if isinstance(store, (str, os.PathLike)) and os.path.exists(where) \
                and not os.path.isdir(where):
            raise SweepStoreError(f"store {where}: exists and is not an rrplane sweep store (a "
                                  "file); give a new path or an empty directory")
        docs = _expected_documents(meta)
        with _damage_wrapped(where):
            found = _read_meta(obj, where)
            if found is not None:
                _check_meta(where, found, meta)
                missing = _check_documents(obj, where, docs, consolidated=False)
            else:
                missing = list(docs)
            # The root without consolidated metadata while we write (rewritten at the end),
            # then every missing node as this version writes it.
            for path in dict.fromkeys(["", *missing]):
                key = f"{path}/zarr.json" if path else "zarr.json"
                _set(obj, key, json.dumps(docs[path]).encode())
            self = cls(obj, where, meta, chunking)
            for name, values in zip(plan.names, plan.values):
                self._array(name)[:] = values  # cheap, and repairs a damaged coordinate
        return self

    @classmethod
    def open_existing(cls, store: Any) -> _Store:
        """Open a finished or partial store read-only after checking its metadata."""
        zarr = _require("zarr")
        obj, where = _store_object(zarr, store, read_only=True)
        if isinstance(store, (str, os.PathLike)) and not os.path.isdir(where):
            raise SweepStoreError(f"store {where}: no such directory")
        with _damage_wrapped(where):
            meta = _read_meta(obj, where)
            if meta is None:
                raise SweepStoreError(f"store {where}: empty, not an rrplane sweep store")
            docs = _expected_documents(meta)
            missing = _check_documents(obj, where, docs, consolidated=True)
            lost = [p for p in missing if p not in (_DONE, _DIGESTS)]
            if lost:
                raise SweepStoreError(f"store {where}: {', '.join(map(repr, lost))} deleted; "
                                      "rerun the sweep with the same arguments to recompute")
            chunking = Chunking(tuple(meta["shape"]), tuple(meta["chunk_shape"]),
                                int(meta["axis"]))
            self = cls(obj, where, meta, chunking)
            values = [self.coordinate(n) for n in meta["names"]]
            if _digest({"names": tuple(meta["names"]), "values": tuple(values)}) \
                    != meta["components"]["grid"]:
                raise SweepStoreError(f"store {where}: the coordinates differ from the sweep's "
                                      "grid (edited); delete the store and rerun the sweep")
        return self

    def coordinate(self, name: str) -> NDArray[np.float64]:
        """A swept parameter's values as stored."""
        try:
            return np.asarray(self._array(name)[:], dtype=np.float64)
        except Exception as exc:  # noqa: BLE001 - a checksum or decoding failure
            raise _corrupt(self.where, name, "c/0", "the coordinate", exc) from None

    def flags(self, path: str = _DONE) -> NDArray[Any]:
        """The done flag of every chunk (``_DONE``) or its digests (``_DIGESTS``), as stored."""
        shape: tuple[int, ...] = (self.chunking.n_chunks,)
        if path == _DIGESTS:
            shape += (len(self.meta["variables"]),)
        if not _sync(self.store.exists(f"{path}/zarr.json")):
            return np.zeros(shape, dtype=bool if path == _DONE else np.uint64)
        what = "done flags" if path == _DONE else "chunk digests"
        try:
            return np.asarray(self._array(path)[:]).reshape(shape)
        except Exception as exc:  # noqa: BLE001 - a checksum or decoding failure
            raise SweepStoreError(
                f"store {self.where}: the {what} ({path}) are corrupt ({type(exc).__name__}:"
                f" {exc}); delete the folder {path} and rerun the sweep (every chunk is then "
                "recomputed), or delete the store"
            ) from None

    def done(self, decode: bool = True, lost_ok: bool = True) -> NDArray[np.bool_]:
        """One flag per chunk: its values are in the store, in every variable.

        A chunk counts as done when it is flagged, each variable's chunk file exists and a
        digest of it was recorded; with ``decode`` each such file is also read (its checksum
        and its digest verified: the file is the one this sweep wrote for that variable and
        chunk), one chunk at a time. A file that does not decode or is not in its place raises
        SweepStoreError naming it. A chunk flagged done whose file or digest is missing was
        lost: with ``lost_ok`` (a resume) it is simply not done and is computed again;
        otherwise (reading the store) it raises SweepStoreError, as does (with ``decode``) a
        chunk file of a chunk not done that is not the one this sweep wrote there.
        """
        done = np.asarray(self.flags(), dtype=bool)
        digests = self.flags(_DIGESTS)
        ch = self.chunking
        flagged = [int(i) for i in np.flatnonzero(done)]
        stray: list[tuple[str, int]] = []
        for j, v in enumerate(self.meta["variables"]):
            present = _keys(self.store, f"{v}/c")
            for i in flagged:
                key = ch.key(i)
                file = f"{v}/{key}" in present
                if not file or not digests[i, j]:
                    if not lost_ok:
                        a, b = ch.bounds(i)
                        what = f"its file {v}/{key} is missing" if not file else \
                            f"no digest of its file {v}/{key} was recorded ({_DIGESTS})"
                        raise SweepStoreError(
                            f"store {self.where}: chunk {i} (designs {a}..{b - 1}) of variable "
                            f"{v} is marked done but {what}: run the same sweep again with "
                            "this store to recompute it")
                    done[i] = False
            if not lost_ok:  # files of chunks not done: shown by the Dataset, so checked too
                stray += [(v, i) for i in range(ch.n_chunks)
                          if not done[i] and f"{v}/{ch.key(i)}" in present]
        if decode:
            self._verify([(v, int(i)) for v in self.meta["variables"]
                          for i in np.flatnonzero(done)] + stray, digests)
        return done

    def _verify(self, chunks: Sequence[tuple[str, int]], digests: NDArray[np.uint64]) -> None:
        """Check each chunk file: its crc32c checksum (the last 4 bytes, little-endian, of the
        crc32c of the rest: the zarr v3 crc32c codec), then that it is the file this sweep
        wrote for its variable and chunk (its recorded :func:`place_digest`; not a symbolic
        link), read in batches of about 32 MiB."""
        import google_crc32c

        ch = self.chunking
        column = {v: j for j, v in enumerate(self.meta["variables"])}
        per_batch = max(1, 2**25 // (8 * max(1, math.prod(ch.chunks))))
        for first in range(0, len(chunks), per_batch):
            batch = chunks[first:first + per_batch]
            keys = [f"{v}/{ch.key(i)}" for v, i in batch]
            for (v, i), key, data in zip(batch, keys, _get_many(self.store, keys)):
                place = None
                if data is None:
                    problem = "the file disappeared while it was read"
                elif len(data) < 4:
                    problem = f"{len(data)} bytes, shorter than its checksum"
                elif google_crc32c.value(data[:-4]) != int.from_bytes(data[-4:], "little"):
                    problem = "crc32c checksum mismatch"
                elif _linked(self.store, key):
                    place = "is a symbolic link; a store's chunk files must be its own"
                elif not int(digests[i, column[v]]):  # the sweep stopped before its digest
                    raise SweepStoreError(f"store {self.where}: chunk {i} of {v} was being "
                                          "written when the sweep stopped: rerun the sweep with "
                                          "this store, or open_sweep(..., verify=False)")
                elif place_digest(self.meta["fingerprint"], v, i, data) \
                        != int(digests[i, column[v]]):
                    place = ("is not the file this sweep wrote there (copied or moved from "
                             "another chunk, another variable or another sweep's store)")
                else:
                    continue
                a, b = ch.bounds(i)
                what = f"chunk {i} (designs {a}..{b - 1}) of variable"
                if place is None:
                    raise _corrupt(self.where, v, ch.key(i), what, problem)
                raise SweepStoreError(
                    f"store {self.where}: {what} {v}: its file {key} {place}; delete that "
                    "chunk file (or the whole store) and rerun the sweep to recompute it")

    def write(self, i: int, values: Mapping[str, NDArray[np.float64]]) -> None:
        """Write chunk ``i``'s values, then mark it done (a kill in between recomputes it)."""
        block = self.chunking.block(i)
        shape = tuple(s.stop - s.start for s in block)
        with _damage_wrapped(self.where, f"writing chunk {i} failed"):
            import asyncio

            from zarr.core.buffer import default_buffer_prototype

            prototype = default_buffer_prototype()
            arrays = [(self._array(v).async_array, np.asarray(values[v]).reshape(shape))
                      for v in self.meta["variables"]]

            flags = self._array(_DONE).async_array
            sums = self._array(_DIGESTS).async_array
            keys = [f"{v}/{self.chunking.key(i)}" for v in self.meta["variables"]]
            fingerprint = self.meta["fingerprint"]

            async def chunk() -> None:
                # the variables at once (compression runs concurrently), then the digests of
                # the files as written, then the flag
                await asyncio.gather(*(a.setitem(block, x) for a, x in arrays))
                files = await asyncio.gather(*(self.store.get(k, prototype=prototype)
                                               for k in keys))
                row = [place_digest(fingerprint, v, i, b"" if f is None else f.to_bytes())
                       for v, f in zip(self.meta["variables"], files)]
                await sums.setitem((i, slice(None)), np.asarray(row, dtype=np.uint64))
                await flags.setitem(i, True)

            _sync(chunk())

    def consolidate(self) -> None:
        """Consolidated metadata in the root zarr.json, for readers such as xarray."""
        zarr = _require("zarr")
        import warnings

        with warnings.catch_warnings():
            # "not part of the zarr v3 specification yet": xarray reads it, and so do we
            warnings.simplefilter("ignore")
            zarr.consolidate_metadata(self.store, zarr_format=3)

    def dataset(self, chunks_done: bool) -> xr.Dataset:
        """The store as a lazy Dataset (dask arrays backed by the zarr chunks)."""
        xr = _require("xarray")
        root = _json(self.store, "zarr.json", self.where) or {}
        try:
            import dask  # noqa: F401
            chunks: Any = {}
        except ImportError:  # lazily indexed arrays instead
            chunks = None
        try:
            ds = xr.open_zarr(self.store, consolidated="consolidated_metadata" in root,
                              zarr_format=3, chunks=chunks)
        except Exception as exc:  # noqa: BLE001 - zarr, xarray: wrap them
            raise SweepStoreError(f"store {self.where}: xarray cannot open it "
                                  f"({type(exc).__name__}: {exc}); delete the store and rerun "
                                  "the sweep") from None
        ds = ds[list(self.meta["variables"])]
        if "profile" in ds.coords:  # stored as codes; shown as the profiles' names
            codes = np.asarray(ds["profile"].values).reshape(-1)
            ds = ds.assign_coords(profile=("profile", [PROFILES[int(c)] for c in codes],
                                           dict(ds["profile"].attrs)))
        attrs = dict(self.meta["attrs"])
        if chunks_done:
            done = self.done(decode=False)
            attrs["chunks_done"] = f"{int(done.sum())}/{done.size}"
        ds.attrs = attrs
        return ds


def _check_meta(where: str, found: Mapping[str, Any], meta: dict[str, Any]) -> None:
    if found["fingerprint"] != meta["fingerprint"]:
        old = found.get("components", {})
        new = meta["components"]
        differ = [k for k in {**new, **old} if old.get(k) != new.get(k)]
        raise SweepStoreError(
            f"store {where} holds a different sweep (differs in: "
            f"{', '.join(differ) or 'unknown'}); rerun with the same arguments to resume it, or "
            "give another store path"
        )
    if dict(found) != meta:
        raise SweepStoreError(
            f"store {where}: its metadata ({_SWEEP}/zarr.json) differs from this sweep's (in: "
            f"{_differences(found, meta)}) although the fingerprint matches: delete the store "
            "and rerun the sweep"
        )
