"""Sweep stores that verify what they trust and that the ecosystem can open.

Resume after deleted chunk files, variables, coordinates or done flags recomputes exactly the
lost chunks and equals an uninterrupted sweep bitwise; a flipped bit, a truncated chunk, edited
metadata or an old-format store is refused with SweepStoreError (never a raw zarr, numcodecs,
JSON or KeyError exception); ``xarray.open_zarr`` reads a finished store and equals the
in-memory Dataset; ``open_sweep`` is lazy; a sweep with a store streams (a grid whose result is
72 GB runs under a 3 GiB address-space limit); bad ``t`` and bad ``client`` are refused before
any work.

The expected chunk files and design ranges are derived here from zarr's own metadata of the
arrays (their chunk shape), not from the sweep module's chunking.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import textwrap
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import dask.array
import numpy as np
import pytest
import xarray as xr
import zarr
from chunk_counter import CountingChunks
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rrplane
from rrplane import Arm, Cycloidal, Feedforward, ParameterError, Platform, simulate
from rrplane.grid import SweepStoreError, open_sweep, sweep

SWEEP_MODULE = sys.modules["rrplane.grid"]
#: The modules of rrplane.sweep whose globals the tests replace: the runner (run_chunk), the
#: chunks (_core) and the plan (INVERSE_REDUCTIONS).
RUN_MODULE = sys.modules["rrplane.grid.run"]
CHUNKS_MODULE = sys.modules["rrplane.grid.chunks"]
PLAN_MODULE = sys.modules["rrplane.grid.plan"]
DOI = "https://doi.org/10.13111/2066-8201.2019.11.4.11"

ARM = Arm(1.0, 0.8, 1.2, 0.9)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
PLATFORM = Platform(0.7, 0.5, (0.3, -9.81))
T = np.linspace(0.0, 1.0, 41) ** 1.2
GRID = {"m2": np.linspace(0.5, 2.0, 7), "omega": np.linspace(-1.0, 2.0, 5), "A1": [0.5, 1.5]}
SHAPE = (7, 5, 2)
CHUNK = 10
VARIABLES = list(SWEEP_MODULE.INVERSE_REDUCTIONS)
FEW = settings(max_examples=6, deadline=None,
               suppress_health_check=[HealthCheck.function_scoped_fixture])


def run(store: Any = None, **kw: Any) -> xr.Dataset:
    return sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=CHUNK, store=store, **kw)


@pytest.fixture(scope="module")
def plain() -> xr.Dataset:
    return run()


@pytest.fixture(scope="module")
def master(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished store; tests work on copies."""
    path = tmp_path_factory.mktemp("master") / "s.zarr"
    run(path)
    return path


@contextlib.contextmanager
def copy_of(master: Path) -> Iterator[Path]:
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "s.zarr"
        shutil.copytree(master, path)
        yield path


def identical(a: xr.Dataset, b: xr.Dataset) -> bool:
    return (list(a.data_vars) == list(b.data_vars)
            and all(np.array_equal(a[v].values, b[v].values, equal_nan=True)
                    for v in a.data_vars)
            and all(np.array_equal(a[c].values, b[c].values) for c in a.coords)
            and all(a[v].dims == b[v].dims for v in a.data_vars))


def zarr_chunks(store: Path, variable: str) -> list[tuple[str, tuple[int, int]]]:
    """Each chunk of ``variable`` in C order of the chunk grid: its file key and the flat range
    of designs it holds, from zarr's own metadata."""
    arr = zarr.open_array(str(store / variable), mode="r")
    grid = [math.ceil(s / c) for s, c in zip(arr.shape, arr.chunks)]
    out = []
    for index in itertools.product(*(range(g) for g in grid)):
        block = [np.arange(i * c, min((i + 1) * c, s))
                 for i, c, s in zip(index, arr.chunks, arr.shape)]
        flat = np.ravel_multi_index(np.meshgrid(*block, indexing="ij"), arr.shape).ravel()
        assert np.array_equal(np.sort(flat), np.arange(flat.min(), flat.max() + 1))
        out.append(("c/" + "/".join(map(str, index)), (int(flat.min()), int(flat.max()) + 1)))
    return out


def test_chunks_are_zarr_chunks_of_whole_trailing_rows(master: Path) -> None:
    for v in VARIABLES:
        arr = zarr.open_array(str(master / v), mode="r")
        assert arr.shape == SHAPE and arr.chunks == (1, 5, 2)  # 10 designs at most: one m2 row
        assert arr.metadata.dimension_names == ("m2", "omega", "A1")
        assert [c.to_dict()["name"] for c in arr.metadata.codecs][-1] == "crc32c"
        assert all((master / v / key).is_file() for key, _ in zarr_chunks(master, v))
    for name, values in GRID.items():
        arr = zarr.open_array(str(master / name), mode="r")
        assert arr.metadata.dimension_names == (name,)
        assert np.array_equal(arr[:], values)
        assert [c.to_dict()["name"] for c in arr.metadata.codecs][-1] == "crc32c"


# --------------------------------------------------------------------------------------------
# deleted files: resume recomputes exactly what is lost


@FEW
@given(st.data())
def test_deleted_chunk_files_are_recomputed(master: Path, plain: xr.Dataset,
                                            monkeypatch: pytest.MonkeyPatch,
                                            data: st.DataObject) -> None:
    chunks = zarr_chunks(master, VARIABLES[0])
    lost = data.draw(st.lists(st.tuples(st.sampled_from(VARIABLES),
                                        st.integers(0, len(chunks) - 1)),
                              min_size=1, max_size=6, unique=True))
    with copy_of(master) as store:
        for v, i in lost:
            (store / v / chunks[i][0]).unlink()
        ranges = sorted({chunks[i][1] for _, i in lost})
        # open_sweep refuses a store that lost chunks it had marked done (never NaN as if
        # fine); a resume recomputes exactly those
        with pytest.raises(SweepStoreError, match="marked done but its file .* is missing"):
            open_sweep(store)
        with monkeypatch.context() as m:
            counter = CountingChunks(m)
            resumed = run(store)
        assert sorted(counter.calls) == ranges
        assert identical(resumed, plain)
        after = open_sweep(store)
        assert identical(after, plain)
        assert after.attrs["chunks_done"] == f"{len(chunks)}/{len(chunks)}"


@pytest.mark.parametrize("lost", [["M1_peak"], ["work", "net_work"], VARIABLES])
def test_deleted_variable_folders_are_recomputed(master: Path, plain: xr.Dataset,
                                                 monkeypatch: pytest.MonkeyPatch,
                                                 lost: list[str]) -> None:
    with copy_of(master) as store:
        for v in lost:
            shutil.rmtree(store / v)
        with pytest.raises(SweepStoreError, match=f"'{lost[0]}'.*deleted.*rerun"):
            open_sweep(store)
        counter = CountingChunks(monkeypatch)
        resumed = run(store)
        assert sorted(counter.calls) == sorted(r for _, r in zarr_chunks(master, "work"))
        assert identical(resumed, plain)
        assert identical(open_sweep(store), plain)


@pytest.mark.parametrize("what", ["folder", "chunk file", "flags cleared"])
def test_deleted_or_cleared_done_flags_recompute_everything(master: Path, plain: xr.Dataset,
                                                            monkeypatch: pytest.MonkeyPatch,
                                                            what: str) -> None:
    n = len(zarr_chunks(master, "work"))
    with copy_of(master) as store:
        if what == "folder":
            shutil.rmtree(store / "_sweep" / "done")
        elif what == "chunk file":
            (store / "_sweep" / "done" / "c" / "0").unlink()
        else:
            zarr.open_group(str(store), mode="r+")["_sweep/done"][:] = False
        assert open_sweep(store).attrs["chunks_done"] == f"0/{n}"
        counter = CountingChunks(monkeypatch)
        assert identical(run(store), plain)
        assert len(counter.calls) == n


@FEW
@given(st.integers(0, 6), st.data())
def test_done_flags_set_for_chunks_never_written_are_not_trusted(
        tmp_path: Path, plain: xr.Dataset, monkeypatch: pytest.MonkeyPatch, k: int,
        data: st.DataObject) -> None:
    """A sweep stopped after k chunks, then every flag set True by hand: resume must compute
    the chunks whose files do not exist rather than return their NaN."""
    with tempfile.TemporaryDirectory() as d:
        store = Path(d) / "s.zarr"
        real = RUN_MODULE.run_chunk
        calls: list[int] = []

        def stop_after_k(plan: Any, start: int, stop: int) -> Any:
            if len(calls) == k:
                raise KeyboardInterrupt
            calls.append(start)
            return real(plan, start, stop)

        with monkeypatch.context() as m:
            m.setattr(RUN_MODULE, "run_chunk", stop_after_k)
            with pytest.raises(KeyboardInterrupt):
                run(store)
        n = len(zarr_chunks(store, "work"))
        assert open_sweep(store).attrs["chunks_done"] == f"{k}/{n}"
        flags = zarr.open_group(str(store), mode="r+")["_sweep/done"]
        flags[:] = True
        if k < n:  # flags claiming chunks that are not there: refused, never read as NaN
            with pytest.raises(SweepStoreError, match="marked done but its file"):
                open_sweep(store)
        with monkeypatch.context() as m:
            counter = CountingChunks(m)
            assert identical(run(store), plain)
        assert len(counter.calls) == n - k


def test_deleted_coordinate_is_rewritten(master: Path, plain: xr.Dataset,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    with copy_of(master) as store:
        shutil.rmtree(store / "omega")
        with pytest.raises(SweepStoreError, match="'omega'.*deleted"):
            open_sweep(store)
        counter = CountingChunks(monkeypatch)
        assert identical(run(store), plain)
        assert counter.calls == []
        assert identical(open_sweep(store), plain)


# --------------------------------------------------------------------------------------------
# corrupt chunks: refused, naming the file


def chunk_files(store: Path) -> list[str]:
    return sorted(str(p.relative_to(store)) for p in store.rglob("*")
                  if p.is_file() and p.name != "zarr.json")


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.data())
def test_a_flipped_bit_is_refused(master: Path, plain: xr.Dataset, data: st.DataObject) -> None:
    files = chunk_files(master)
    name = data.draw(st.sampled_from(files))
    with copy_of(master) as store:
        path = store / name
        raw = bytearray(path.read_bytes())
        at = data.draw(st.integers(0, len(raw) - 1))
        raw[at] ^= 1 << data.draw(st.integers(0, 7))
        path.write_bytes(bytes(raw))
        with pytest.raises(SweepStoreError) as opened:
            open_sweep(store)
        assert "corrupt" in str(opened.value) and "delete" in str(opened.value)
        top = name.split("/")[0]
        if top in GRID:  # a coordinate: the sweep rewrites it from its own grid
            assert identical(run(store), plain)
            assert identical(open_sweep(store), plain)
            return
        assert (name if top != "_sweep" else "/".join(name.split("/")[:2])) \
            in str(opened.value)
        with pytest.raises(SweepStoreError, match="corrupt.*delete") as resumed:
            run(store)
        assert str(opened.value).split(" (")[0] in str(resumed.value)


@pytest.mark.parametrize("keep", [0, 3, -1])
def test_a_truncated_chunk_is_refused(master: Path, keep: int) -> None:
    with copy_of(master) as store:
        key, _ = zarr_chunks(master, "M2_rms")[5]
        path = store / "M2_rms" / key
        raw = path.read_bytes()
        path.write_bytes(raw[:keep] if keep >= 0 else raw[:keep])
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError, match=f"M2_rms/{key}.*corrupt"):
                call()


# --------------------------------------------------------------------------------------------
# chunks in the wrong place: a valid file where another belongs is refused, naming the chunk


@pytest.fixture(scope="module")
def other(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A finished store of another sweep of the same shape and chunking (another arm)."""
    path = tmp_path_factory.mktemp("other") / "s.zarr"
    sweep(Arm(1.1, 0.8, 1.2, 0.9), PLATFORM, LAW, T, GRID, chunk_size=CHUNK, store=path)
    return path


def _copy(src: Path, dst: Path) -> None:
    dst.write_bytes(src.read_bytes())


def _swap(a: Path, b: Path) -> None:
    raw = a.read_bytes()
    a.write_bytes(b.read_bytes())
    b.write_bytes(raw)


def _link(src: Path, dst: Path) -> None:
    dst.unlink()
    dst.symlink_to(src)


#: Each attack: (what it does to a store, given the store, the other sweep's store and the chunk
#: keys; the (variable, chunk) it leaves in the wrong place).
PLACEMENTS: dict[str, Callable[[Path, Path, list[str]], tuple[str, int]]] = {
    "copy onto another chunk": lambda s, o, k: (_copy(s / "M1_rms" / k[1], s / "M1_rms" / k[4]),
                                                ("M1_rms", 4))[1],
    "swap two chunks": lambda s, o, k: (_swap(s / "work" / k[2], s / "work" / k[6]),
                                        ("work", 2))[1],
    "another variable's chunk": lambda s, o, k: (_copy(s / "M2_peak" / k[3], s / "M1_peak" / k[3]),
                                                 ("M1_peak", 3))[1],
    "another sweep's chunk": lambda s, o, k: (_copy(o / "P1_peak" / k[0], s / "P1_peak" / k[0]),
                                              ("P1_peak", 0))[1],
    "another sweep's chunk and digests": lambda s, o, k: (
        _copy(o / "P2_peak" / k[5], s / "P2_peak" / k[5]),
        _copy(o / "_sweep" / "digests" / "c" / "0" / "0", s / "_sweep" / "digests" / "c" / "0"
              / "0"), ("M1_peak", 0))[2],
    "a symlink to another chunk": lambda s, o, k: (_link(s / "net_work" / k[0],
                                                         s / "net_work" / k[1]),
                                                   ("net_work", 1))[1],
    "a symlink to another store": lambda s, o, k: (_link(o / "M2_rms" / k[6], s / "M2_rms" / k[6]),
                                                   ("M2_rms", 6))[1],
}


@pytest.mark.parametrize("attack", list(PLACEMENTS))
def test_a_chunk_in_the_wrong_place_is_refused(master: Path, other: Path, plain: xr.Dataset,
                                               monkeypatch: pytest.MonkeyPatch,
                                               attack: str) -> None:
    keys = [key for key, _ in zarr_chunks(master, "work")]
    with copy_of(master) as store:
        v, i = PLACEMENTS[attack](store, other, keys)
        pattern = f"chunk {i} \\(designs .*\\) of variable {v}: its file {v}/{keys[i]} is"
        with pytest.raises(SweepStoreError, match=pattern + ".*delete that chunk file"):
            open_sweep(store)
        counter = CountingChunks(monkeypatch)
        with pytest.raises(SweepStoreError, match=pattern):
            run(store)
        assert counter.calls == []  # refused before computing anything, nothing overwritten
        # doing what the messages say repairs it: delete the files named (a swap names two),
        # or the whole store (another sweep's digests: every chunk is refused)
        for _ in range(3):
            try:
                resumed = run(store)
                break
            except SweepStoreError as exc:
                (store / re.search(r"its file (\S+) is", str(exc)).group(1)).unlink()
        else:
            shutil.rmtree(store)
            resumed = run(store)
        assert identical(resumed, plain)
        assert identical(open_sweep(store), plain)


def test_a_symlink_to_a_copy_of_the_right_file_is_refused(master: Path) -> None:
    key = zarr_chunks(master, "work")[3][0]
    with copy_of(master) as store, tempfile.TemporaryDirectory() as elsewhere:
        copy = Path(elsewhere) / "chunk"
        _copy(store / "work" / key, copy)
        _link(copy, store / "work" / key)
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError, match=f"work/{key} is a symbolic link"):
                call()


def test_a_misplaced_file_of_a_chunk_not_done_is_refused_on_open_and_recomputed(
        master: Path, plain: xr.Dataset, monkeypatch: pytest.MonkeyPatch) -> None:
    """A partial store shows the files of chunks not done: one from another place is refused
    (never shown as that chunk's numbers); a resume recomputes the chunk over it."""
    chunks = zarr_chunks(master, "work")
    with copy_of(master) as store:
        zarr.open_group(str(store), mode="r+")["_sweep/done"][5] = False
        assert open_sweep(store).attrs["chunks_done"] == f"{len(chunks) - 1}/{len(chunks)}"
        _copy(store / "work" / chunks[0][0], store / "work" / chunks[5][0])
        with pytest.raises(SweepStoreError, match="chunk 5 .* of variable work: its file"):
            open_sweep(store)
        counter = CountingChunks(monkeypatch)
        assert identical(run(store), plain)
        assert counter.calls == [chunks[5][1]]
        assert identical(open_sweep(store), plain)


def test_a_correct_store_opens_and_resumes_bit_identically(master: Path, plain: xr.Dataset,
                                                           monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    with copy_of(master) as store:
        before = {name: (store / name).read_bytes() for name in chunk_files(store)}
        assert identical(open_sweep(store), plain)
        counter = CountingChunks(monkeypatch)
        assert identical(run(store), plain)
        assert counter.calls == []
        assert {name: (store / name).read_bytes() for name in chunk_files(store)} == before


def test_a_format_2_store_is_refused_with_what_to_do(master: Path) -> None:
    """Format 2 stores had no chunk digests: refused with what to do, never trusted."""
    with copy_of(master) as store:
        edit(store / "_sweep" / "zarr.json",
             lambda d: d["attributes"]["rrplane_sweep"].update(format=2))
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError,
                               match="store format 2; this version .* format 3 only: delete"):
                call()


# --------------------------------------------------------------------------------------------
# edited metadata: refused


def _codec(doc: dict[str, Any], name: str) -> dict[str, Any]:
    return next(c for c in doc["codecs"] if c["name"] == name)


EDITS: dict[str, Callable[[dict[str, Any]], Any]] = {
    "data_type": lambda d: d.update(data_type="float32" if d["data_type"] != "float32"
                                    else "float64"),
    "fill_value": lambda d: d.update(fill_value=0.0 if d["data_type"] == "float64" else True),
    "endian": lambda d: _codec(d, "bytes").update(configuration={"endian": "big"}),
    "shape": lambda d: d.update(shape=[s + 1 for s in d["shape"]]),
    "chunks": lambda d: d["chunk_grid"]["configuration"].update(
        chunk_shape=[2 * c for c in d["chunk_grid"]["configuration"]["chunk_shape"]]),
    "no crc32c": lambda d: d.update(codecs=[c for c in d["codecs"] if c["name"] != "crc32c"]),
    "compressor": lambda d: d.update(codecs=[c if c["name"] != "zstd" else
                                             {"name": "zstd", "configuration":
                                              {"level": 9, "checksum": False}}
                                             for c in d["codecs"]] + [{"name": "gzip",
                                                                       "configuration":
                                                                       {"level": 1}}]),
    "dimension_names": lambda d: d.update(dimension_names=[f"x{i}" for i in
                                                           range(len(d["shape"]))]),
    "attributes": lambda d: d.update(attributes={**d.get("attributes", {}), "units": "furlong"}),
    "chunk_key_encoding": lambda d: d.update(chunk_key_encoding={
        "name": "default", "configuration": {"separator": "."}}),
}
NODES = ["net_work", "A1", "_sweep/done"]


def edit(path: Path, change: Callable[[dict[str, Any]], Any]) -> None:
    doc = json.loads(path.read_text())
    change(doc)
    path.write_text(json.dumps(doc))


@pytest.mark.parametrize("node", NODES)
@pytest.mark.parametrize("field", list(EDITS))
def test_edited_array_metadata_is_refused(master: Path, node: str, field: str) -> None:
    with copy_of(master) as store:
        doc = json.loads((store / node / "zarr.json").read_text())
        before = json.dumps(doc, sort_keys=True)
        EDITS[field](doc)
        if json.dumps(doc, sort_keys=True) == before:
            pytest.skip(f"{field} does not apply to {node}")
        (store / node / "zarr.json").write_text(json.dumps(doc))
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError, match=f"'{node}'.*differs.*edited"):
                call()


@pytest.mark.parametrize(
    "change",
    [
        lambda m: m.update(names=["omega", "m2", "A1"]),
        lambda m: m.update(shape=[7, 5, 3]),
        lambda m: m.update(n_chunks=m["n_chunks"] - 1),
        lambda m: m.update(variables=m["variables"][:-1]),
        lambda m: m["attrs"].update(m1=2.0),
        lambda m: m.update(chunk_shape=[1, 1, 2]),
    ],
)
def test_edited_sweep_metadata_is_refused(master: Path, change: Callable[[Any], Any]) -> None:
    with copy_of(master) as store:
        edit(store / "_sweep" / "zarr.json", lambda d: change(d["attributes"]["rrplane_sweep"]))
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError, match="edited"):
                call()


@pytest.mark.parametrize("key", ["zarr.json", "_sweep/zarr.json", "work/zarr.json",
                                 "m2/zarr.json", "_sweep/done/zarr.json"])
@pytest.mark.parametrize("damage", ["{not json", "", "[1, 2]", "null"])
def test_unreadable_metadata_is_refused(master: Path, key: str, damage: str) -> None:
    with copy_of(master) as store:
        (store / key).write_text(damage)
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError):
                call()


def test_edited_group_attributes_and_consolidated_copy(master: Path, plain: xr.Dataset) -> None:
    with copy_of(master) as store:
        edit(store / "zarr.json", lambda d: d["attributes"].update(title="mine"))
        for call in (lambda: open_sweep(store), lambda: run(store)):
            with pytest.raises(SweepStoreError, match="the group.*edited"):
                call()
    with copy_of(master) as store:
        # only the consolidated copy: xarray would read it, so open_sweep refuses; a resume
        # rewrites it from the arrays' own metadata
        edit(store / "zarr.json", lambda d: d["consolidated_metadata"]["metadata"]["work"]
             .update(fill_value=0.0))
        with pytest.raises(SweepStoreError, match="consolidated metadata.*'work'"):
            open_sweep(store)
        assert identical(run(store), plain)
        assert identical(open_sweep(store), plain)


def test_a_format_1_store_is_refused_with_what_to_do(tmp_path: Path) -> None:
    old = tmp_path / "old.zarr"
    group = zarr.open_group(str(old), mode="w",
                            attributes={"rrplane_sweep": {"format": 1, "fingerprint": "ab"}})
    group.create_array("_done", shape=(3,), dtype="bool")
    group.create_array("M1_peak", shape=(70,), dtype="float64")
    for call in (lambda: open_sweep(old), lambda: run(old)):
        with pytest.raises(SweepStoreError, match="older rrplane.*format 1.*delete"):
            call()


@pytest.mark.parametrize("what", ["missing", "file", "empty dir"])
def test_open_sweep_of_something_else(tmp_path: Path, what: str) -> None:
    path = tmp_path / "x"
    if what == "file":
        path.write_text("hello")
    elif what == "empty dir":
        path.mkdir()
    with pytest.raises(SweepStoreError):
        open_sweep(path)


# --------------------------------------------------------------------------------------------
# what xarray sees


GRIDS = [
    ({"m2": np.linspace(0.5, 2.0, 9)}, 4),
    ({"omega": np.linspace(-1.0, 2.0, 6), "l2": [0.6, 0.8, 1.1]}, 5),
    (GRID, 3),
    (GRID, 1000),
    ({}, 7),
]


@pytest.mark.parametrize(("grid", "chunk_size"), GRIDS)
def test_xarray_opens_a_finished_store(tmp_path: Path, grid: dict[str, Any],
                                       chunk_size: int) -> None:
    store = tmp_path / "s.zarr"
    want = sweep(ARM, PLATFORM, LAW, T, grid, chunk_size=chunk_size)
    got = sweep(ARM, PLATFORM, LAW, T, grid, chunk_size=chunk_size, store=store)
    ds = xr.open_zarr(store)  # consolidated metadata: no arguments needed
    assert identical(ds[list(want.data_vars)], want)
    assert identical(got, want)
    assert dict(ds.sizes) == {k: len(v) for k, v in grid.items()}
    assert ds.attrs == want.attrs == got.attrs
    assert ds.attrs["references"] == DOI and ds.attrs["title"].startswith("rrplane sweep")
    assert ds["M1_peak"].attrs["units"] == "N m" and ds["work"].attrs["units"] == "J"
    assert ds["P2_peak"].attrs["units"] == "W"
    assert all("long_name" in ds[v].attrs for v in ds.data_vars)
    for name in grid:
        assert ds[name].dims == (name,) and "long_name" in ds[name].attrs
    if "omega" in grid:
        assert ds["omega"].attrs["units"] == "rad/s"
    # the designs of each dask chunk are one sweep chunk of at most chunk_size designs
    for v in ds.data_vars:
        assert isinstance(ds[v].data, dask.array.Array) or not grid  # xarray loads 0-d
        sizes = [math.prod(s) for s in itertools.product(*(ds[v].chunks or ()))]
        assert max(sizes, default=1) <= chunk_size and sum(sizes) == math.prod(ds[v].shape)
    # and the consolidated metadata is complete: xarray reads it without listing
    assert identical(xr.open_zarr(store, consolidated=True)[list(want.data_vars)], want)


def test_open_sweep_and_sweep_return_lazy_datasets(master: Path, plain: xr.Dataset,
                                                   tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    # A result larger than RESULT_IN_MEMORY stays the store's lazy Dataset (here: all of them).
    monkeypatch.setattr(sys.modules["rrplane.grid.run"], "RESULT_IN_MEMORY", 0)
    for ds in (open_sweep(master), open_sweep(master, verify=False),
               run(zarr.storage.MemoryStore())):
        assert all(isinstance(ds[v].data, dask.array.Array) for v in ds.data_vars)
        assert identical(ds, plain)
    ds = open_sweep(master)
    assert ds.attrs["chunks_done"] == "7/7"
    assert {k: v for k, v in ds.attrs.items() if k != "chunks_done"} == plain.attrs
    # a lazy selection reads only what it needs and is the right number
    one = ds["M2_peak"].sel(m2=GRID["m2"][3], omega=GRID["omega"][1], A1=1.5)
    assert float(one) == float(plain["M2_peak"].values[3, 1, 1])


def test_a_small_store_sweep_is_returned_in_memory_and_outlives_its_store(
        tmp_path: Path, plain: xr.Dataset) -> None:
    """Below RESULT_IN_MEMORY the result is loaded: deleting the store afterwards cannot turn
    its values into NaN (zarr would read the missing chunks as the fill value)."""
    import shutil

    store = tmp_path / "small.zarr"
    ds = run(store)
    assert all(isinstance(ds[v].data, np.ndarray) for v in ds.data_vars)
    shutil.rmtree(store)
    assert identical(ds, plain)


def test_a_partial_store_opens_in_xarray(tmp_path: Path, plain: xr.Dataset,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    store = tmp_path / "p.zarr"
    real = RUN_MODULE.run_chunk
    seen: list[tuple[int, int]] = []

    def three(plan: Any, start: int, stop: int) -> Any:
        if len(seen) == 3:
            raise KeyboardInterrupt
        seen.append((start, stop))
        return real(plan, start, stop)

    monkeypatch.setattr(RUN_MODULE, "run_chunk", three)
    with pytest.raises(KeyboardInterrupt):
        run(store)
    monkeypatch.undo()
    ds = open_sweep(store)
    assert ds.attrs["chunks_done"] == "3/7"
    flat = ds["M1_peak"].values.reshape(-1)
    want = plain["M1_peak"].values.reshape(-1)
    done = np.zeros(flat.size, dtype=bool)
    for a, b in seen:
        done[a:b] = True
    assert np.array_equal(flat[done], want[done]) and np.isnan(flat[~done]).all()
    with pytest.warns(RuntimeWarning, match="consolidated"):  # not consolidated yet
        assert np.array_equal(xr.open_zarr(store)["M1_peak"].values, ds["M1_peak"].values,
                              equal_nan=True)


# --------------------------------------------------------------------------------------------
# streaming: bounded memory with a store


HUGE = textwrap.dedent("""
    import json, resource, sys
    import numpy as np
    import rrplane
    from rrplane.grid import open_sweep
    module = sys.modules["rrplane.grid.run"]
    real, seen = module.run_chunk, []

    def three_chunks(plan, start, stop):  # then stop, as Ctrl-C would
        if len(seen) == 3:
            raise KeyboardInterrupt
        seen.append((start, stop))
        return real(plan, start, stop)

    module.run_chunk = three_chunks
    arm = rrplane.Arm(1.0, 0.8, 1.2, 0.9)
    platform = rrplane.Platform(0.7, 0.5, (0.3, -9.81))
    law = rrplane.Cycloidal(1.0, 2.0, 6.0)
    t = np.array([0.0, 0.05, 0.1])
    grid = {"m2": np.linspace(0.5, 2.0, 10**5), "omega": np.linspace(-1.0, 2.0, 10**4)}
    out = {}
    try:
        rrplane.sweep(arm, platform, law, t, grid, store=sys.argv[1], threads=1, window=True)
    except KeyboardInterrupt:
        out["stopped"] = seen
    ds = open_sweep(sys.argv[1])
    out["chunks_done"] = ds.attrs["chunks_done"]
    out["sizes"] = dict(ds.sizes)
    out["corner"] = ds["M1_peak"][:2, :3].values.tolist()
    out["far"] = bool(np.isnan(ds["M1_peak"][-1, -1].values))
    try:
        rrplane.sweep(arm, platform, law, t, grid, threads=1, window=True)
    except MemoryError as exc:
        out["no_store"] = str(exc)
    out["maxrss"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(json.dumps(out))
""")


def _limit_address_space() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))


def test_a_huge_sweep_with_a_store_streams_in_bounded_memory(tmp_path: Path) -> None:
    """10^9 designs: 72 GB of results (nine reductions), under a 3 GiB address-space limit."""
    store = tmp_path / "huge.zarr"
    proc = subprocess.run([sys.executable, "-c", HUGE, str(store)], capture_output=True,
                          text=True, timeout=300, preexec_fn=_limit_address_space,
                          env={**os.environ, "RAYON_NUM_THREADS": "1"})
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert len(out["stopped"]) == 3
    n_chunks = int(out["chunks_done"].split("/")[1])
    assert out["chunks_done"] == f"3/{n_chunks}" and n_chunks * 65536 >= 10**9
    assert out["sizes"] == {"m2": 10**5, "omega": 10**4}
    assert out["far"]  # not computed: NaN
    # the first designs, against single calls of inverse_dynamics
    t = np.array([0.0, 0.05, 0.1])
    for i, m2 in enumerate(np.linspace(0.5, 2.0, 10**5)[:2]):
        for j, omega in enumerate(np.linspace(-1.0, 2.0, 10**4)[:3]):
            r = rrplane.inverse_dynamics(Arm(1.0, 0.8, 1.2, m2),
                                         Platform(omega, 0.5, (0.3, -9.81)),
                                         Cycloidal(1.0, 2.0, 6.0), t)
            assert math.isclose(out["corner"][i][j], float(np.max(np.abs(r.M1))), rel_tol=1e-12)
    # One float64 per design and reduction (nine since the core added `nonfinite`).
    n_vars = len(rrplane.grid.INVERSE_REDUCTIONS)
    assert n_vars == 9
    assert "store=" in out["no_store"] and str(10**9 * n_vars * 8) in out["no_store"]
    assert out["maxrss"] < 3 << 30


# --------------------------------------------------------------------------------------------
# t and client: refused before any work


@st.composite
def bad_times(draw: st.DrawFn) -> np.ndarray:
    steps = draw(st.lists(st.sampled_from([0.25, 0.5, 1.0, 1e-6, 3.0, 1e5]), min_size=2,
                          max_size=12))
    t = np.cumsum([draw(st.sampled_from([0.0, -2.0, 1.0, 0.1])), *steps])
    how = draw(st.sampled_from(["reverse", "swap", "repeat", "shuffle", "step back"]))
    if how == "reverse":
        t = t[::-1].copy()
    elif how == "swap":
        i, j = draw(st.lists(st.integers(0, t.size - 1), min_size=2, max_size=2, unique=True))
        t[[i, j]] = t[[j, i]]
    elif how == "repeat":
        i = draw(st.integers(1, t.size - 1))
        t[i] = t[i - 1]
    elif how == "shuffle":
        perm = draw(st.permutations(range(t.size)))
        if list(perm) == sorted(perm):
            perm = perm[::-1]
        t = t[list(perm)]
    else:
        i = draw(st.integers(1, t.size - 1))
        t[i] = t[i - 1] - draw(st.sampled_from([0.5, 1e-9, 7.0]))
    return t


@FEW
@given(bad_times(), st.sampled_from(["inverse", "forward"]))
def test_times_not_increasing_are_refused_as_simulate_refuses_them(t: np.ndarray,
                                                                   kind: str) -> None:
    with pytest.raises(ParameterError) as sim:
        simulate(ARM, PLATFORM, Feedforward(LAW), t)
    kw: dict[str, Any] = {} if kind == "inverse" else {"kind": "forward",
                                                       "torque": Feedforward(LAW)}
    with tempfile.TemporaryDirectory() as d:
        store = Path(d) / "s.zarr"
        with pytest.raises(ParameterError) as swept:
            sweep(ARM, PLATFORM, LAW if kind == "inverse" else None, t, {"m2": [1.0, 2.0]},
                  store=store, **kw)
        assert not store.exists()
    assert str(swept.value) == str(sim.value)
    assert "strictly increasing" in str(swept.value)


@pytest.mark.parametrize("client", [object(), "tcp://127.0.0.1:8786", 42, {"submit": 1},
                                    True])
def test_a_bad_client_is_a_parameter_error(tmp_path: Path, client: Any) -> None:
    with pytest.raises(ParameterError, match="client"):
        sweep(ARM, PLATFORM, LAW, T, GRID, client=client, store=tmp_path / "s.zarr")
    assert not (tmp_path / "s.zarr").exists()


def test_unknown_reductions_get_a_generic_entry() -> None:
    """A reduction the core adds later must not KeyError in the store or the Dataset."""
    attrs = sys.modules["rrplane.grid.store"]._variable_attrs("nonfinite_new")
    assert attrs["long_name"] and "units" not in attrs
    assert sys.modules["rrplane.grid.store"]._variable_attrs("M1_peak") == {"units": "N m",
                                                       "long_name": "max over t of |M1|"}
    assert rrplane.grid.REFERENCES == DOI


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(1, 9), min_size=0, max_size=4), st.integers(1, 200))
def test_chunks_tile_the_grid_in_order(shape: list[int], chunk_size: int) -> None:
    """Each chunk is a contiguous run of designs, in order, of at most chunk_size designs, and
    its N-d block holds exactly those designs (checked with numpy's ravel order)."""
    n = math.prod(shape)
    ch = SWEEP_MODULE.grid_chunking(tuple(shape), min(chunk_size, n))
    flat = np.arange(n).reshape(shape)
    stop = 0
    for i in range(ch.n_chunks):
        a, b = ch.bounds(i)
        assert a == stop and 0 < b - a <= chunk_size
        assert np.array_equal(flat[ch.block(i)].reshape(-1), np.arange(a, b))
        # the zarr chunk key: chunk-grid index of the block's first corner
        key = "c/" + "/".join(str(s.start // c) for s, c in zip(ch.block(i), ch.chunks))
        assert ch.key(i) == (key if shape else "c")
        stop = b
    assert stop == n


def test_a_reduction_the_core_adds_is_stored_and_opened(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """A new name in _core.REDUCTIONS (e.g. a per-design non-finite flag) flows through the
    store and xarray with a generic entry: no KeyError anywhere."""
    real = CHUNKS_MODULE._core

    class Core:
        REDUCTIONS = (*real.REDUCTIONS, "extra_flag")

        @staticmethod
        def reduce_inverse(*args: Any, **kw: Any) -> dict[str, Any]:
            out = dict(real.reduce_inverse(*args, **kw))
            out["extra_flag"] = (np.asarray(out["M1_peak"]) > 5.0).astype(np.float64)
            return out

    monkeypatch.setattr(CHUNKS_MODULE, "_core", Core)
    monkeypatch.setattr(PLAN_MODULE, "INVERSE_REDUCTIONS", Core.REDUCTIONS)
    monkeypatch.setattr(sys.modules["rrplane.grid.names"], "INVERSE_REDUCTIONS", Core.REDUCTIONS)
    store = tmp_path / "x.zarr"
    got = run(store)
    ds = xr.open_zarr(store)
    assert "extra_flag" in ds.data_vars and ds["extra_flag"].attrs["long_name"]
    assert np.array_equal(ds["extra_flag"].values, (got["M1_peak"].values > 5.0) * 1.0)
    assert identical(open_sweep(store), got)
