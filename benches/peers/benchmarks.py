"""The four benchmarks: each checks every implementation against rrplane (or another peer),
then times them round-robin and records its rows and targets."""

from __future__ import annotations

import argparse
import math
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from scipy.integrate import solve_ivp

from peers.c_peer import build_c_peer
from peers.cases import (
    FORWARD_DQ0,
    FORWARD_PLAT,
    FORWARD_Q0,
    FORWARD_SPAN,
    LAW,
    REDUCTIONS,
    coeffs,
    station_plat,
    sweep_grid,
)
from peers.harness import Report, Row, Timed, discard, rel_error, speedup
from peers.numpy_peer import jacobi, numpy_inverse, numpy_rk4, numpy_sweep, numpy_torques
from peers.pinocchio_peer import pinocchio_inputs, pinocchio_model
from peers.rrplane_side import (
    rr_core_reducer,
    rr_inverse,
    rr_simulate,
    rr_states,
    rr_sweep,
    sweep_reductions,
)
from peers.scipy_peer import scipy_rhs


def bench_inverse(args: argparse.Namespace, rep: Report, workdir: Path) -> None:
    """Inverse dynamics, station case, the cycloidal law per sample."""
    n = args.inverse_samples
    print(f"\ninverse dynamics, station, cycloidal law, {n:.0e} samples")
    bench = f"inverse, station, {n:.0e} samples"
    k, p = coeffs(1.0, 1.0, 1.0, 1.0), station_plat()
    t = np.linspace(0.0, 1.0, n)
    ref = rr_inverse(t, threads=1)()
    scale = np.concatenate([ref.M1, ref.M2])
    items: list[Timed] = []
    for threads in (1, 2):
        call = rr_inverse(t, threads=threads)
        r = call()
        same = bool(np.array_equal(r.M1, ref.M1) and np.array_equal(r.M2, ref.M2))
        if not same:
            rep.failures.append(f"rrplane inverse, {threads} threads: differs from 1 thread")
        del r
        items.append(Timed(f"rr{threads}", Row(
            bench, "rrplane.inverse_dynamics", str(threads),
            check="bitwise = 1 thread" if same else "DIFFERS from 1 thread"), discard(call), n))
    del ref

    # numpy closed form, in cache-sized chunks (its fastest) and on whole arrays.
    m1, m2 = np.empty(n), np.empty(n)
    for label, chunk in (("chunks of 65536", 1 << 16), ("whole arrays", n)):
        numpy_inverse(k, p, t, m1, m2, chunk=chunk)
        ok, check = rep.agree(f"numpy closed form, {label}",
                              rel_error(np.concatenate([m1, m2]), scale), 1e-12)
        items.append(Timed(f"numpy {label}", Row(
            bench, f"numpy closed form ({label})", "1", check=check,
            note="for reference" if chunk == n else ""),
            discard(numpy_inverse, k, p, t, m1, m2, chunk=chunk) if ok else None, n, "rr1"))

    # Scalar C loop.
    try:
        cpeer = build_c_peer(workdir, args.cc, args.cflags.split())
    except (OSError, subprocess.CalledProcessError) as exc:
        rep.failures.append(f"C peer: {exc}")
        items.append(Timed("c", Row(bench, "C scalar loop", "1", note=f"build failed: {exc}"),
                           None, n))
    else:
        mc1, mc2 = np.empty(n), np.empty(n)
        cpeer.run(k, p, t, mc1, mc2)
        ok, check = rep.agree("C loop", rel_error(np.concatenate([mc1, mc2]), scale), 1e-12)
        items.append(Timed("c", Row(
            bench, f"C scalar loop, libm ({cpeer.command})", "1", check=check,
            note=f"timed in C; {cpeer.compiler}"),
            (lambda: cpeer.run(k, p, t, mc1, mc2)) if ok else None, n, "rr1"))

    # Pinocchio, given the joint states (the law is not part of its time).
    model = pinocchio_model(p)
    data = model.createData()
    n_loop, n_par = args.pin_loop_samples, args.pin_par_samples
    t_loop = np.linspace(0.0, 1.0, n_loop)
    qc, vc, ac = (np.ascontiguousarray(x.T) for x in pinocchio_inputs(p, t_loop))

    def loop() -> list[Any]:
        return [pin.rnea(model, data, qc[j], vc[j], ac[j]) for j in range(n_loop)]

    tau = np.array(loop()).T
    r = rr_inverse(t_loop, threads=1)()
    # Earth-centred lever arms (R ~ 7e6 m) cost Pinocchio about eight digits.
    ok, check = rep.agree("Pinocchio rnea", rel_error(np.concatenate([tau[1], tau[2]]),
                                                      np.concatenate([r.M1, r.M2])), 1e-7)
    items.append(Timed("pin loop", Row(
        bench, "Pinocchio rnea, per-sample call from Python", "1", check=check,
        note=f"{n_loop:.0e} samples; states given (law not timed)"),
        discard(loop) if ok else None, n_loop, "rr1"))

    t_par = np.linspace(0.0, 1.0, n_par)
    q, v, a = pinocchio_inputs(p, t_par)
    r = rr_inverse(t_par, threads=1)()
    pool = pin.ModelPool(model, 2)
    for threads in (1, 2):
        tau = np.zeros((3, n_par), order="F")
        pin.rneaInParallel(threads, pool, q, v, a, tau)
        ok, check = rep.agree(f"Pinocchio rneaInParallel {threads}",
                              rel_error(np.concatenate([tau[1], tau[2]]),
                                        np.concatenate([r.M1, r.M2])), 1e-7)
        items.append(Timed(f"pin par {threads}", Row(
            bench, "Pinocchio rneaInParallel (batched C++)", str(threads), check=check,
            note=f"{n_par:.0e} samples; states given (law not timed)"),
            discard(pin.rneaInParallel, threads, pool, q, v, a, tau) if ok else None,
            n_par, f"rr{threads}"))

    rows = rep.timed(items, args.repeat)
    scaling = speedup(rows["rr1"], rows["rr2"])
    if scaling:
        rows["rr2"].note = f"scaling {scaling:.2f}x vs 1 thread"
    rep.extend(items)
    rep.target("inverse, 2 threads vs 1 thread", scaling, 1.8)
    rep.target("inverse, 1 thread vs numpy closed form", rows["numpy chunks of 65536"].ratio,
               20.0, "numpy in cache-sized chunks, its fastest")
    rep.target("inverse, 1 thread vs scalar C loop", rows["c"].ratio, 8.0)


def bench_rk4(args: argparse.Namespace, rep: Report) -> None:
    """Forward RK4 of a batch of trajectories with different masses."""
    nb, steps = args.rk4_trajectories, args.rk4_steps
    print(f"\nforward RK4, {nb:.0e} trajectories x {steps} steps")
    bench = f"RK4, {nb:.0e} trajectories x {steps} steps"
    unit = "trajectory-step"
    m2 = np.linspace(0.5, 2.0, nb)
    k, p = coeffs(1.0, 1.0, 1.0, m2), FORWARD_PLAT
    t = np.linspace(0.0, FORWARD_SPAN, steps + 1)
    y0 = np.empty((5, nb))
    y0[:2] = np.array(FORWARD_Q0)[:, None]
    y0[2:4] = np.array(FORWARD_DQ0)[:, None]
    y0[4] = 0.0
    units = nb * steps

    traj = numpy_rk4(k, p, y0, t)
    # Self-checks of the numpy peer: the Jacobi integral, and SciPy on a few trajectories.
    h = jacobi(k, p, traj)
    drift = float(np.max(np.abs(h - h[0])) / np.max(np.abs(h[0])))
    worst = 0.0
    for i in np.unique(np.linspace(0, nb - 1, 3).astype(int)):
        ki = coeffs(1.0, 1.0, 1.0, float(m2[i]))
        sol = solve_ivp(scipy_rhs(ki, p), (0.0, FORWARD_SPAN), y0[:, i], method="DOP853",
                        rtol=1e-12, atol=1e-12, t_eval=t)
        worst = max(worst, float(np.max(np.abs(sol.y[:4].T - traj[:, :4, i]))))
    # RK4's own truncation error at this step is about 1e-5 rad: the tolerance allows for it;
    # rrplane's RK4 (the same method and step) is held to rounding below.
    ok_np, check_np = rep.agree("numpy RK4 vs SciPy DOP853 at 1e-12", worst, 1e-4)
    ok_h, check_h = rep.agree("numpy RK4 Jacobi integral drift", drift, 1e-6)
    check_np += f" vs DOP853 at 1e-12; H drift {check_h}"

    items: list[Timed] = []
    for threads in (1, 2):
        row = Row(bench, "rrplane.simulate(method='rk4')", str(threads), unit=unit)
        call = rr_simulate(m2, t, method="rk4", threads=threads)
        mine = rr_states(call())
        ok, row.check = rep.agree(f"rrplane RK4, {threads} threads vs numpy RK4",
                                  rel_error(mine[:, :4], traj[:, :4]), 1e-10)
        del mine
        items.append(Timed(f"rr{threads}", row, discard(call) if ok else None, units))
    del traj
    items.append(Timed("numpy", Row(bench, "numpy batched RK4", "1", unit=unit, check=check_np,
                                    note="states at every step stored"),
                       discard(numpy_rk4, k, p, y0, t) if (ok_np and ok_h) else None, units,
                       "rr1"))
    rows = rep.timed(items, args.slow_repeat)
    scaling = speedup(rows["rr1"], rows["rr2"])
    if scaling:
        rows["rr2"].note = f"scaling {scaling:.2f}x vs 1 thread"
    rep.extend(items)
    rep.target("RK4 batch, 1 thread vs numpy batched RK4", rows["numpy"].ratio, 12.0)


def bench_dopri5(args: argparse.Namespace, rep: Report) -> None:
    """One adaptive trajectory (dopri5 and DOP853) against SciPy's DOP853 at the same
    tolerance."""
    tol = args.tol
    print(f"\ndopri5 and dop853, one {FORWARD_SPAN:g} s trajectory, rtol = atol = {tol:g}")
    bench = f"one {FORWARD_SPAN:g} s trajectory, rtol=atol={tol:g}"
    k, p = coeffs(1.0, 1.0, 1.0, 1.0), FORWARD_PLAT
    t = np.linspace(0.0, FORWARD_SPAN, 1001)
    y0 = np.array([*FORWARD_Q0, *FORWARD_DQ0, 0.0])
    f = scipy_rhs(k, p)

    def scipy_run() -> Any:
        return solve_ivp(f, (0.0, FORWARD_SPAN), y0, method="DOP853", rtol=tol, atol=tol,
                         t_eval=t)

    sol = scipy_run()
    tight = solve_ivp(f, (0.0, FORWARD_SPAN), y0, method="DOP853", rtol=1e-13, atol=1e-13,
                      t_eval=t)
    ok_sp, check_sp = rep.agree("SciPy DOP853 vs itself at 1e-13",
                                float(np.max(np.abs(sol.y[:4] - tight.y[:4]))), 1e3 * tol)
    # One trajectory runs on the calling thread whatever `threads` says (Ctrl-C polled by the
    # computation); both calls are timed to show that the default costs nothing more.
    items: list[Timed] = []
    for method in ("dopri5", "dop853"):
        for threads in (None, 1):
            key = f"{method} {'default' if threads is None else threads}"
            call = rr_simulate(np.array([1.0]), t, method=method, threads=threads, tol=tol)
            res = call()
            calls = int(np.ravel(res.evaluations)[0])
            row = Row(bench, f"rrplane.simulate(method='{method}')",
                      "default" if threads is None else "1", unit="trajectory",
                      note=f"1001 dense outputs; {calls} rhs calls; " + (
                          "threads=None: the default call" if threads is None
                          else "threads=1") + "; one trajectory runs on the calling thread")
            err = float(np.max(np.abs(rr_states(res)[:, :4, 0].T - tight.y[:4])))
            ok, row.check = rep.agree(f"rrplane {method} (threads={threads}) vs DOP853 at 1e-13",
                                      err, 1e3 * tol)
            items.append(Timed(key, row, discard(call) if ok else None, 1))
    items.append(Timed("scipy", Row(bench, "SciPy solve_ivp(method='DOP853')", "1",
                                    unit="trajectory", check=check_sp,
                                    note=f"{sol.nfev} rhs calls; t_eval = 1001 times; ratio to"
                                    " rrplane's default dop853 call"),
                       discard(scipy_run) if ok_sp else None, 1, "dop853 default"))
    rows = rep.timed(items, args.fast_repeat)
    rep.extend(items)
    for method, target in (("dopri5", 300.0), ("dop853", 150.0)):
        note = "rrplane's default call (one trajectory runs on the calling thread)"
        ratio = speedup(rows["scipy"], rows[f"{method} default"])
        with_one = speedup(rows["scipy"], rows[f"{method} 1"])
        if with_one:
            note += f"; with threads=1: {with_one:.3g}x"
        rep.target(f"{method}, one trajectory vs SciPy DOP853", ratio, target, note)


def bench_sweep(args: argparse.Namespace, rep: Report) -> None:
    """The sweep's reductions: rrplane over the whole grid, numpy over its first designs."""
    grid = sweep_grid(args.sweep_points, args.sweep_samples)
    n_np = min(args.sweep_numpy_points, grid.points)
    print(f"\nsweep, {grid.points:.0e} designs x {grid.t.size} samples "
          f"(numpy on the first {n_np:.0e})")
    bench = f"sweep, {grid.points:.0e} designs x {grid.t.size} samples"
    unit = "design-sample"
    ref = numpy_sweep(grid, n_np)
    # The numpy peer against a plain, unchunked evaluation of a few designs.
    a2, l2, m2 = grid.flat(n_np)
    dt = np.diff(grid.t)
    worst = 0.0
    for i in np.unique(np.linspace(0, n_np - 1, 5).astype(int)):
        m1, mm2, d1, d2 = numpy_torques(coeffs(1.0, l2[i], 1.0, m2[i]), station_plat(),
                                        (LAW[0], a2[i], LAW[2]), grid.t)
        p1, p2 = m1 * d1, mm2 * (d2 - d1)
        span = grid.t[-1] - grid.t[0]
        trap = [sum(0.5 * dt[j] * (f[j] + f[j + 1]) for j in range(dt.size))
                for f in (m1 * m1, mm2 * mm2, np.abs(p1) + np.abs(p2), p1 + p2)]
        plain = [np.max(np.abs(m1)), np.max(np.abs(mm2)), math.sqrt(trap[0] / span),
                 math.sqrt(trap[1] / span), np.max(np.abs(p1)), np.max(np.abs(p2)),
                 trap[2], trap[3]]
        for name, value in zip(REDUCTIONS, plain):
            worst = max(worst, abs(ref[name][i] - value) / max(abs(value), 1.0))
    ok_np, check_np = rep.agree("numpy sweep vs plain evaluation", worst, 1e-12)

    items: list[Timed] = []
    # The public sweep at 1 and 2 threads, and the core's reducer alone for reference.
    for key, threads, impl in (("rr1", 1, "rrplane.sweep"), ("rr2", 2, "rrplane.sweep"),
                               ("core1", 1, "rrplane._core.reduce_inverse")):
        row = Row(bench, impl, str(threads), unit=unit)
        if key == "core1":
            call = rr_core_reducer(grid, threads)
            row.note = "the core's reducer called directly, for reference"
        else:
            call = rr_sweep(grid, threads)
        mine = sweep_reductions(call())
        # net_work nearly cancels (rest to rest): measure it on the scale of the work.
        err = max(float(np.max(np.abs(mine[name][:n_np] - ref[name])))
                  / float(np.max(np.abs(ref["work" if name == "net_work" else name])))
                  for name in REDUCTIONS)
        del mine
        ok, row.check = rep.agree(f"{impl}, {threads} threads vs numpy", err, 1e-10)
        items.append(Timed(key, row, discard(call) if ok else None, grid.points * grid.t.size))
    items.append(Timed("numpy", Row(bench, "numpy, chunks of 64 designs", "1", unit=unit,
                                    check=check_np, note=f"timed on the first {n_np:.0e} designs"),
                       discard(numpy_sweep, grid, n_np) if ok_np else None,
                       n_np * grid.t.size, "rr1"))
    # Each sweep ran once for its check just now: that was the warm-up (a full-size round
    # takes half a minute).
    rows = rep.timed(items, args.slow_repeat, warmup=0)
    rep.extend(items)
    note = f"via {rows['rr1'].impl}"
    at_two = speedup(rows["numpy"], rows["rr2"])
    if at_two:
        note += f"; at 2 threads: {at_two:.3g}x"
    rep.target("sweep, 1 thread vs numpy chunk by chunk", rows["numpy"].ratio, 40.0, note)
