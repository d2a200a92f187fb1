"""Many designs at once: an adaptive batch and a Dask cluster (issue 15 items 3 and 5), each
checked against its peer and timed round-robin like the others:

* ``batch``: ``rrplane.simulate(method="dop853")`` of many trajectories of the forward case
  (masses 0.5-2 kg), 1 and 2 threads, against SciPy's DOP853 one trajectory at a time (timed on
  the first few), with the cost per right-hand side set beside RK4's on the same designs;
* ``dask``: the peers' sweep (``A2 x l2 x m2`` on the station) on a Dask LocalCluster of 2
  processes x 1 thread against the in-process run on both cores (the results must be the same
  bits: the core's results do not depend on how the designs are split).
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from peers.cases import FORWARD_DQ0, FORWARD_PLAT, FORWARD_Q0, FORWARD_SPAN, coeffs, sweep_grid
from peers.harness import Report, Row, Timed, discard, speedup
from peers.rrplane_side import rr_simulate, rr_states, rr_sweep, sweep_reductions
from peers.scipy_peer import scipy_rhs


def bench_batch(args: argparse.Namespace, rep: Report) -> None:
    """An adaptive batch (DOP853) against SciPy trajectory by trajectory, and against RK4's cost
    per right-hand side on the same designs."""
    nb, n_sp, tol = args.batch_trajectories, args.batch_scipy_trajectories, args.tol
    print(f"\nadaptive batch: dop853, {nb:.0e} trajectories of {FORWARD_SPAN:g} s, "
          f"rtol = atol = {tol:g} (SciPy on the first {n_sp})")
    bench = f"dop853, {nb:.0e} trajectories of {FORWARD_SPAN:g} s, rtol=atol={tol:g}"
    m2 = np.linspace(0.5, 2.0, nb)
    t = np.linspace(0.0, FORWARD_SPAN, 1001)
    y0 = np.array([*FORWARD_Q0, *FORWARD_DQ0, 0.0])
    rhs = [scipy_rhs(coeffs(1.0, 1.0, 1.0, float(m)), FORWARD_PLAT) for m in m2[:n_sp]]

    def scipy_run(rtol: float = tol) -> list[Any]:
        return [solve_ivp(f, (0.0, FORWARD_SPAN), y0, method="DOP853", rtol=rtol, atol=rtol,
                          t_eval=t) for f in rhs]

    tight = scipy_run(1e-13)
    ref = np.stack([s.y[:4].T for s in tight], axis=-1)  # (T, 4, n_sp), as rr_states
    sp_err = max(float(np.max(np.abs(s.y[:4].T - ref[..., i])))
                 for i, s in enumerate(scipy_run()))
    ok_sp, check_sp = rep.agree("SciPy DOP853 vs itself at 1e-13 (batch)", sp_err, 1e3 * tol)
    items: list[Timed] = []
    evaluations = 0.0
    for threads in (1, 2):
        call = rr_simulate(m2, t, method="dop853", threads=threads, tol=tol)
        res = call()
        evaluations = float(np.mean(res.evaluations))
        err = float(np.max(np.abs(rr_states(res)[:, :4, :n_sp] - ref)))
        row = Row(bench, "rrplane.simulate(method='dop853')", str(threads), unit="trajectory",
                  note=f"{evaluations:.0f} rhs calls per trajectory (mean)")
        ok, row.check = rep.agree(f"rrplane dop853 batch, {threads} threads vs DOP853 at 1e-13",
                                  err, 1e3 * tol)
        items.append(Timed(f"rr{threads}", row, discard(call) if ok else None, nb))
    steps = 1000
    rk4 = rr_simulate(m2, np.linspace(0.0, FORWARD_SPAN, steps + 1), method="rk4", threads=1)
    items.append(Timed("rk4", Row(bench, "  RK4 on the same designs (1000 steps), for its cost",
                                  "1", unit="trajectory", note="4 rhs per step"),
                       discard(rk4), nb))
    items.append(Timed("scipy", Row(bench, "SciPy solve_ivp(method='DOP853'), one by one", "1",
                                    unit="trajectory", check=check_sp,
                                    note=f"timed on the first {n_sp} trajectories"),
                       discard(scipy_run) if ok_sp else None, n_sp, "rr1"))
    rows = rep.timed(items, args.slow_repeat)
    scaling = speedup(rows["rr1"], rows["rr2"])
    if scaling:
        rows["rr2"].note += f"; scaling {scaling:.2f}x vs 1 thread"
    per_rhs = {k: rows[k].seconds / n for k, n in (("rr1", evaluations), ("rk4", 4 * steps))
               if rows[k].seconds}
    if len(per_rhs) == 2:
        rows["rr1"].note += (f"; {per_rhs['rr1'] * 1e9:.3g} ns per rhs against RK4's "
                             f"{per_rhs['rk4'] * 1e9:.3g}")
    rep.extend(items)
    rep.target("adaptive batch, 1 thread vs SciPy DOP853 per trajectory", rows["scipy"].ratio,
               150.0, "the one-trajectory target, held for a batch")
    rep.target("adaptive rhs cost: 2 x RK4 lanes' / dop853 batch's", 2 * per_rhs["rk4"]
               / per_rhs["rr1"] if len(per_rhs) == 2 else None, 1.0,
               "1.0 = within 2x of RK4's cost per right-hand side")


def bench_dask(args: argparse.Namespace, rep: Report) -> None:
    """The sweep on a LocalCluster of 2 processes x 1 thread against the in-process run."""
    from dask.distributed import Client, LocalCluster

    grid = sweep_grid(args.sweep_points, args.sweep_samples)
    print(f"\nDask: sweep of {grid.points:.0e} designs x {grid.t.size} samples, LocalCluster "
          "2 processes x 1 thread against in-process")
    bench = f"sweep on Dask, {grid.points:.0e} designs x {grid.t.size} samples"
    unit = "design-sample"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        local, remote = rr_sweep(grid, None), rr_sweep(grid, None, client)
        a, b = sweep_reductions(local()), sweep_reductions(remote())
        same = all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)
        if not same:
            rep.failures.append("Dask sweep: differs from the in-process sweep")
        items = [Timed("local", Row(bench, "rrplane.sweep in-process (both cores)", "2",
                                    unit=unit), discard(local), grid.points * grid.t.size),
                 Timed("dask", Row(bench, "rrplane.sweep(client=...), LocalCluster 2 x 1",
                                   "2", unit=unit,
                                   check="bitwise = in-process" if same else "DIFFERS",
                                   note="cluster started before timing; ratio: this time"
                                   " over in-process"),
                       discard(remote) if same else None, grid.points * grid.t.size, "local")]
        # The agreement check ran each once: the warm-up.
        rows = rep.timed(items, args.slow_repeat, warmup=0)
    rep.extend(items)
    ratio = rows["dask"].ratio
    rep.target("Dask 2 x 1: in-process time / cluster time", None if not ratio else 1 / ratio,
               0.8, "no oversubscription: within 20 % of in-process")
