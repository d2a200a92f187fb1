"""The second round's benchmarks (small calls, ``out=``, identification, the sweep's linear
fast path), each checked against its peer and timed round-robin like the others:

* ``small``: one design, 1 / 10 / 100 samples: ``rrplane.inverse_dynamics`` against one
  Pinocchio ``rnea`` call from Python (and against ``rnea`` per sample), and a short
  ``simulate``;
* ``out``: ``inverse_dynamics`` at 10^7 samples into fresh arrays against ``out=`` reused;
* ``identify``: least squares on a numpy-built regressor (the closed form's columns written
  out in numpy, independently of rrplane) against ``rrplane.identify``;
* ``linsweep``: a sweep over m1 x m2 x payload x J2 by the regressor's fast path against the
  direct path (``linear=False``), the same reductions.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

import rrplane
from peers.cases import LAW, station_plat
from peers.harness import Report, Row, Timed, discard, rel_error
from peers.numpy_peer import numpy_law
from peers.pinocchio_peer import pinocchio_inputs, pinocchio_model
from rrplane import _core
from rrplane.dynamics.inverse import _inputs


def cpu_timed(fn: Callable[[], Any]) -> Callable[[], float]:
    """``fn`` as a timing target that reports the process's CPU time (seconds) instead of the
    wall time: on a shared, loaded machine a loop of microsecond calls is descheduled often,
    and by chance more often the longer its loop runs; its CPU time is not. The calls timed
    this way run on the calling thread only (one design below the inline size, rnea)."""

    def run() -> float:
        t0 = time.process_time()
        fn()
        return time.process_time() - t0

    return run


def bench_small(args: argparse.Namespace, rep: Report) -> None:
    """One design and a few samples per call, and one short simulation."""
    print("\nsmall calls: one design, 1 / 10 / 100 samples (station)")
    p = station_plat()
    model = pinocchio_model(p)
    data = model.createData()
    arm, station = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform.station(altitude=400e3)
    law = rrplane.Cycloidal(*LAW)
    calls = args.small_calls
    t1 = np.array([0.37])
    q, v, a = (np.ascontiguousarray(x[:, 0]) for x in pinocchio_inputs(p, t1))
    tau = pin.rnea(model, data, q, v, a)
    r = rrplane.inverse_dynamics(arm, station, law, t1)
    ok, check = rep.agree("Pinocchio rnea, one call", rel_error(tau[1:], np.array(
        [r.M1[0], r.M2[0]])), 1e-7)

    def pin_calls() -> None:
        for _ in range(calls):
            pin.rnea(model, data, q, v, a)

    bench = "small calls, one design"
    items = [Timed("pin", Row(bench, "Pinocchio rnea, one call from Python (1 sample)", "1",
                              unit="call", check=check, note="CPU time"),
                   cpu_timed(pin_calls) if ok else None, calls)]
    for nt in (1, 10, 100):
        t = np.linspace(0.0, 1.0, nt) if nt > 1 else t1

        def rr_calls(t: np.ndarray = t) -> None:
            for _ in range(calls):
                rrplane.inverse_dynamics(arm, station, law, t)

        items.append(Timed(f"rr{nt}", Row(bench, f"rrplane.inverse_dynamics, {nt} sample(s)",
                                          "1", unit="call",
                                          note="CPU time; ratio: this call's over one rnea call"),
                           cpu_timed(rr_calls), calls, "pin"))
    t_sim = np.linspace(0.0, 0.1, 11)
    plat = rrplane.Platform.rotating(0.5)

    def sim_calls(method: str) -> Any:
        def run() -> None:
            for _ in range(calls // 10):
                rrplane.simulate(arm, plat, None, t_sim, q0=(0.1, 0.2), method=method)
        return run

    def bare_sim(method: str) -> Any:
        """The same call over a span of 1 us: one or two steps, so its time is the call's
        own (validation, the binding, the result), the integration's being negligible."""
        t_bare = np.array([0.0, 1e-6])

        def run() -> None:
            for _ in range(calls // 10):
                rrplane.simulate(arm, plat, None, t_bare, q0=(0.1, 0.2), method=method)
        return run

    for method in ("rk4", "dopri5"):
        items.append(Timed(f"sim {method}", Row(
            bench, f"rrplane.simulate, {method}, 11 output times (0.1 s)", "1", unit="call",
            note="CPU time"), cpu_timed(sim_calls(method)), calls // 10))
        items.append(Timed(f"bare {method}", Row(
            bench, f"  the same call over 1 us (the call's own cost, {method})", "1",
            unit="call", note="CPU time; one or two steps: the integration is negligible"),
            cpu_timed(bare_sim(method)), calls // 10))
    rows = rep.timed(items, args.fast_repeat)
    rep.extend(items)
    pin_t = rows["pin"].seconds
    for nt in (1, 100):
        rr_t = rows[f"rr{nt}"].seconds
        # issue 24's target: a small call within 1.5x of one rnea call from Python
        rep.target(f"small call, {nt} sample(s): 1.5 x rnea call / rrplane call",
                   1.5 * pin_t / rr_t if (pin_t and rr_t) else None, 1.0,
                   "1.0 = within 1.5x of one rnea call")
    for method in ("rk4", "dopri5"):
        s, c = rows[f"sim {method}"].seconds, rows[f"bare {method}"].seconds
        if s and c:
            rep.target(f"simulate {method}: 30 us / the call's own cost",
                       30e-6 / c, 1.0,
                       f"{1e6 * c:.1f} us per call without integration; "
                       f"{1e6 * s:.1f} us with 0.1 s of it")


def bench_out(args: argparse.Namespace, rep: Report) -> None:
    """``out=`` reused against fresh outputs at 10^7 samples."""
    n = args.out_samples
    print(f"\nout=: inverse dynamics of {n:.0e} samples into fresh arrays or reused ones")
    bench = f"out=, {n:.0e} samples"
    arm, station = rrplane.Arm(1.0, 1.0, 1.0, 1.0), rrplane.Platform.station(altitude=400e3)
    law = rrplane.Cycloidal(*LAW)
    t = np.linspace(0.0, 1.0, n)
    fresh = rrplane.inverse_dynamics(arm, station, law, t, threads=1)
    m1, m2 = np.empty(n), np.empty(n)
    rrplane.inverse_dynamics(arm, station, law, t, threads=1, out=(m1, m2))
    same = bool(np.array_equal(m1, fresh.M1) and np.array_equal(m2, fresh.M2))
    if not same:
        rep.failures.append("out=: differs from fresh outputs")
    del fresh
    items = []
    for threads in (1, 2):
        items.append(Timed(f"fresh{threads}", Row(bench, "inverse_dynamics, fresh outputs",
                                                  str(threads)),
                           discard(rrplane.inverse_dynamics, arm, station, law, t,
                                   threads=threads), n))
        items.append(Timed(f"out{threads}", Row(
            bench, "inverse_dynamics, out= reused", str(threads),
            check="bitwise = fresh" if same else "DIFFERS",
            note="ratio: fresh time over this"), discard(
                rrplane.inverse_dynamics, arm, station, law, t, threads=threads,
                out=(m1, m2)), n))
    rows = rep.timed(items, args.repeat)
    for threads in (1, 2):
        f, o = rows[f"fresh{threads}"], rows[f"out{threads}"]
        o.ratio = f.seconds / o.seconds if (f.seconds and o.seconds) else None
    rep.extend(items)


def numpy_regressor(t: np.ndarray, plat: Any, l1: float) -> np.ndarray:
    """The regressor of the law ``LAW`` written out in numpy from docs/theory.md §17 (the
    closed form's coefficients of A11, A22, K1, K2), shape ``(2 nt, 4)``: M1 rows then M2."""
    phi1, phi2, d1, d2, dd1, dd2 = numpy_law(*LAW, t)
    w, wd, r, gx, gy = plat.omega, plat.omega_dot, plat.radius, plat.gx, plat.gy
    s1, c1, s2, c2 = np.sin(phi1), np.cos(phi1), np.sin(phi2), np.cos(phi2)
    s, c = np.sin(phi2 - phi1), np.cos(phi2 - phi1)
    g1 = r * (w * w * s1 + wd * c1) - (gy * c1 - gx * s1)
    g2 = r * (w * w * s2 + wd * c2) - (gy * c2 - gx * s2)
    v1 = c * dd2 - s * (d2 + w) ** 2 + wd * c
    v2 = c * dd1 + s * (d1 + w) ** 2 + wd * c
    zero = np.zeros_like(t)
    q1 = np.stack([dd1 + wd, zero, g1, l1 * v1], axis=1)
    q2 = np.stack([zero, dd2 + wd, zero, g2 + l1 * v2], axis=1)
    return np.concatenate([q1 + q2, q2])


def bench_identify(args: argparse.Namespace, rep: Report) -> None:
    """Least squares on the regressor: numpy-built against rrplane's."""
    n = args.identify_samples
    print(f"\nidentification: least squares over {n:.0e} samples")
    bench = f"identify, {n:.0e} samples"
    p = rrplane.Platform(0.5, 1.1, (0.3, -2.0), omega_dot=0.0)
    plat = type("P", (), dict(omega=0.5, omega_dot=0.0, radius=1.1, gx=0.3, gy=-2.0))
    arm = rrplane.Arm(0.9, 0.7, 1.3, 0.6, c1=0.35, payload=0.25)
    law = rrplane.Cycloidal(*LAW)
    t = np.linspace(0.0, 1.0, n)
    clean = rrplane.inverse_dynamics(arm, p, law, t)
    rng = np.random.default_rng(1)
    m1 = clean.M1 + rng.normal(0, 0.01, n)
    m2 = clean.M2 + rng.normal(0, 0.01, n)
    b = np.concatenate([m1, m2])

    def numpy_fit() -> np.ndarray:
        return np.linalg.lstsq(numpy_regressor(t, plat, 0.9), b, rcond=None)[0]

    def rr_fit() -> np.ndarray:
        return rrplane.identify(arm, p, law, t, m1, m2).params

    ok, check = rep.agree("numpy regressor fit vs rrplane.identify",
                          rel_error(numpy_fit(), rr_fit()), 1e-9)
    items = [Timed("rr", Row(bench, "rrplane.identify (regressor in the core + lstsq)", "1",
                             unit="fit"), discard(rr_fit), 1),
             Timed("np", Row(bench, "numpy-built regressor + numpy.linalg.lstsq", "1",
                             unit="fit", check=check), discard(numpy_fit) if ok else None, 1,
                   "rr")]
    rep.timed(items, args.fast_repeat)
    rep.extend(items)


def bench_linsweep(args: argparse.Namespace, rep: Report) -> None:
    """A sweep over inertial parameters only: the regressor's path against the direct."""
    k = args.linsweep_side
    t = np.linspace(0.0, 1.0, args.sweep_samples)
    print(f"\nlinear sweep: m1 x m2 x payload x J2 = {k}^4 designs x {t.size} samples, station")
    bench = f"sweep m1 x m2 x payload x J2, {k ** 4:.0e} designs x {t.size} samples"
    axes = np.ix_(np.linspace(0.5, 2.0, k), np.linspace(0.3, 1.5, k), np.linspace(0, 1, k),
                  np.linspace(0.01, 0.1, k))
    arms = rrplane.Arm(1.0, 1.0, axes[0], axes[1], payload=axes[2], J2=axes[3])
    station = rrplane.Platform.station(altitude=400e3)
    law = rrplane.Cycloidal(*LAW)
    n, _, a, pc, mc, tt = _inputs(arms, station, law, t)

    def call(linear: bool, threads: int) -> Any:
        return lambda: _core.reduce_inverse((n, a, pc, mc, tt), threads=threads, linear=linear)

    fast, direct = call(True, 1)(), call(False, 1)()
    # net_work nearly cancels (rest to rest): measured on the scale of the work.
    err = max(float(np.max(np.abs(fast[r] - direct[r])))
              / float(np.max(np.abs(direct["work" if r == "net_work" else r])))
              for r in _core.REDUCTIONS if r != "nonfinite")
    ok, check = rep.agree("linear sweep vs direct", err, 1e-12)
    unit = "design-sample"
    items = []
    for threads in (1, 2):
        items.append(Timed(f"direct{threads}", Row(bench, "direct path (linear=False)",
                                                   str(threads), unit=unit),
                           call(False, threads), n * t.size))
        items.append(Timed(f"lin{threads}", Row(
            bench, "regressor fast path (the sweep's default here)", str(threads), unit=unit,
            check=check, note="ratio: direct time over this"),
            call(True, threads) if ok else None, n * t.size))
    rows = rep.timed(items, args.slow_repeat)
    for threads in (1, 2):
        d, f = rows[f"direct{threads}"], rows[f"lin{threads}"]
        f.ratio = d.seconds / f.seconds if (d.seconds and f.seconds) else None
    rep.extend(items)
    rep.target("linear sweep vs direct, 1 thread", rows["lin1"].ratio, 5.0,
               "design-samples per second")
