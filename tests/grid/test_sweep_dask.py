"""rrplane.sweep on a real dask.distributed LocalCluster (2 worker processes).

Results must be bitwise identical to the in-process run, with or without a store, and a worker
killed with SIGKILL mid-sweep must still give the complete, identical result.

Reference: rrplane's own in-process sweep; the physics is checked against the independent
oracles in tests/oracles.
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr
import zarr
from distributed import Client, LocalCluster

from rrplane import Arm, Cycloidal, Feedforward, Platform
from rrplane.grid import open_sweep, sweep

ARM = Arm(1.0, 0.8, 1.2, 0.9)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
PLATFORM = Platform(0.3, 0.5, (0.0, -9.81))
T = np.linspace(0.0, 1.0, 301)
GRID = {"m2": np.linspace(0.5, 2.0, 20), "omega": np.linspace(-1.0, 2.0, 30),
        "A1": [0.5, 1.5]}


@pytest.fixture(scope="module")
def client() -> Iterator[Client]:
    cluster = LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                           dashboard_address=None)
    with cluster, Client(cluster) as c:
        yield c


def identical(a: xr.Dataset, b: xr.Dataset, attrs: bool = True) -> bool:
    """Same variables and coordinates, bitwise equal values (and the same attributes)."""
    return (list(a.data_vars) == list(b.data_vars)
            and all(np.array_equal(a[v].values, b[v].values) for v in a.data_vars)
            and all(np.array_equal(a[c].values, b[c].values) for c in a.coords)
            and (not attrs or a.attrs == b.attrs))


def test_dask_result_is_identical_to_the_in_process_run(client: Client) -> None:
    local = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=97)
    dask = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=97, client=client)
    assert identical(dask, local)
    # both workers took part
    assert len(client.scheduler_info()["workers"]) == 2
    platform = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=250, client=client,
                     frame="platform", reduce=["M2_rms", "net_work"])
    assert identical(platform, sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=250,
                                     frame="platform", reduce=["M2_rms", "net_work"]))


def test_dask_per_design_times_are_identical_to_the_in_process_run(client: Client) -> None:
    """t=None (each design over its own move) on a cluster: the plan without a shared t and
    the chunks' groups of designs by their move's end travel to the workers."""
    from rrplane import PointToPoint

    move = PointToPoint(1.0, -0.8, 1.0)
    grid = {"duration": [0.5, 1.0, 2.0], "m2": [1.0, 2.0]}
    local = sweep(ARM, PLATFORM, move, None, grid, samples=51, chunk_size=2)
    assert identical(sweep(ARM, PLATFORM, move, None, grid, samples=51, chunk_size=2,
                           client=client), local)
    assert list(local["t_stop"].values[:, 0]) == [0.5, 1.0, 2.0]


def test_dask_gradients_are_identical_to_the_in_process_run(client: Client) -> None:
    """sweep(..., wrt=...) on worker processes: the plan with its wrt pickles, and the
    gradients (docs/theory.md §19) are the in-process bits."""
    kw = dict(chunk_size=113, reduce=["M1_rms", "work", "M0_peak"], wrt=["m2", "radius"])
    dask = sweep(ARM, PLATFORM, LAW, T, GRID, client=client, **kw)
    assert "dM0_peak_dradius" in dask
    assert identical(dask, sweep(ARM, PLATFORM, LAW, T, GRID, **kw))


def test_each_task_computes_on_its_workers_threads(client: Client) -> None:
    """A task's core pool is its worker's size (1 here), not every core of the machine; an
    explicit threads= wins; outside a worker the default stays (all cores)."""
    from rrplane.grid import chunks

    futures = [client.submit(chunks.task_threads, None, pure=False) for _ in range(8)]
    assert [f.result() for f in futures] == [1] * 8
    assert client.submit(chunks.task_threads, 3, pure=False).result() == 3
    assert chunks.task_threads(None) is None


def test_a_threaded_worker_gives_its_tasks_its_thread_count() -> None:
    from rrplane.grid import chunks

    with LocalCluster(n_workers=1, processes=False, threads_per_worker=3,
                      dashboard_address=":0") as cluster, Client(cluster) as c:
        assert c.submit(chunks.task_threads, None, pure=False).result() == 3
        local = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=150)
        assert identical(sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=150, client=c), local)


def test_dask_with_a_store_and_resume_in_process(client: Client, tmp_path: Path) -> None:
    store = tmp_path / "d.zarr"
    local = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=64)
    dask = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=64, client=client, store=store)
    assert identical(dask, local)
    assert identical(open_sweep(store), local, attrs=False)
    group = zarr.open_group(str(store), mode="r+")
    group["_sweep/done"][3:9] = False  # lose some chunks; resume them in-process
    assert identical(sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=64, store=store), local)
    group["_sweep/done"][0:2] = False  # and on the cluster
    assert identical(sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=64, store=store,
                           client=client), local)


def test_dask_forward_kind(client: Client) -> None:
    t = np.linspace(0.0, 1.0, 41)
    torque = Feedforward(LAW, platform=Platform.fixed())
    grid = {"omega": [0.0, 0.5, 1.0], "m2": [0.9, 1.5]}
    kw: dict[str, Any] = {"kind": "forward", "torque": torque, "chunk_size": 2,
                          "simulate_options": {"method": "rk4"}}
    assert identical(sweep(ARM, Platform.fixed(), LAW, t, grid, client=client, **kw),
                     sweep(ARM, Platform.fixed(), LAW, t, grid, **kw))


def test_a_worker_killed_mid_sweep_still_gives_the_complete_result(client: Client,
                                                                  tmp_path: Path) -> None:
    t = np.linspace(0.0, 1.0, 8000)
    grid = {"m2": np.linspace(0.5, 2.0, 40), "omega": np.linspace(-1.0, 2.0, 50),
            "A2": np.linspace(0.5, 3.0, 20)}
    kw: dict[str, Any] = {"chunk_size": 1000, "threads": 1}  # 40 tasks of ~0.1 s
    n_chunks = 40
    reference = sweep(ARM, PLATFORM, LAW, t, grid, **{**kw, "threads": None})
    store = tmp_path / "k.zarr"
    pids = client.run(os.getpid)
    killed: dict[str, Any] = {}

    def kill_a_busy_worker() -> None:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                done = int(np.sum(zarr.open_group(str(store), mode="r")["_sweep/done"][:]))
            except Exception:  # noqa: BLE001 - not created yet
                done = 0
            busy = [w for w, keys in client.processing().items() if keys and w in pids]
            if done >= 2 and busy:
                killed.update(worker=busy[0], pid=pids[busy[0]], done=done,
                              running=len(client.processing()[busy[0]]))
                os.kill(pids[busy[0]], signal.SIGKILL)
                return
            time.sleep(0.01)

    killer = threading.Thread(target=kill_a_busy_worker, daemon=True)
    killer.start()
    result = sweep(ARM, PLATFORM, LAW, t, grid, client=client, store=store, **kw)
    killer.join(timeout=60)
    assert killed, "no worker was killed"
    assert killed["done"] < n_chunks and killed["running"] >= 1
    assert identical(result, reference)
    assert not np.isnan(result["M1_peak"].values).any()
    assert open_sweep(store).attrs["chunks_done"] == f"{n_chunks}/{n_chunks}"
    client.wait_for_workers(2, timeout=60)  # the nanny restarts the killed worker
    assert killed["pid"] not in client.run(os.getpid).values()
