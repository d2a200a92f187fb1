"""The sweep on a Dask LocalCluster of 2 processes x 1 thread against the in-process run
(issue 15 item 5), on the peers' sweep grid (``A2 x l2 x m2`` on the station, reductions of
``benches/peers/cases.py``).

    python benches/dask_sweep.py                    # 10^6 designs x 1000 samples
    python benches/dask_sweep.py --points 100000    # smaller

Prints the wall time of each (median of ``--repeat`` runs after one warm-up run; the cluster is
started before timing), design-samples per second, and the largest difference between the two
results (they must be equal bitwise: the core's results do not depend on the thread count).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402
from peers.cases import ALTITUDE, LAW, sweep_grid  # noqa: E402

import rrplane  # noqa: E402


def main() -> None:
    """Times both runs and prints the comparison."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10**6)
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    grid = sweep_grid(args.points, args.samples)
    station = rrplane.Platform.station(altitude=ALTITUDE)
    axes = {"A2": grid.a2, "l2": grid.l2, "m2": grid.m2}
    arm, law = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Cycloidal(*LAW)
    print(f"{grid.points:.0e} designs x {grid.t.size} samples; load average "
          f"{os.getloadavg()}", flush=True)

    def timed(run: object) -> tuple[float, object]:
        times, out = [], None
        for i in range(args.repeat + 1):
            t0 = time.perf_counter()
            out = run()  # type: ignore[operator]
            if i:
                times.append(time.perf_counter() - t0)
        return statistics.median(times), out

    local_t, local = timed(lambda: rrplane.sweep(arm, station, law, grid.t, axes))
    print(f"in-process (all cores): {local_t:.2f} s, "
          f"{grid.points * grid.t.size / local_t:.3g} design-samples/s", flush=True)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        dask_t, remote = timed(lambda: rrplane.sweep(arm, station, law, grid.t, axes,
                                                     client=client))
    print(f"LocalCluster 2 processes x 1 thread: {dask_t:.2f} s, "
          f"{grid.points * grid.t.size / dask_t:.3g} design-samples/s; "
          f"ratio in-process / cluster time {local_t / dask_t:.3f}", flush=True)
    worst = max(float(np.nanmax(np.abs(local[k].values - remote[k].values)))  # type: ignore[index]
                for k in local.data_vars)  # type: ignore[attr-defined]
    print(f"largest difference between the results: {worst:g}; load average "
          f"{os.getloadavg()}")


if __name__ == "__main__":
    main()
