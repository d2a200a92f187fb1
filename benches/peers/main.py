"""The command line of ``python benches/peers.py``: options, the OpenBLAS re-execution, the run.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform as pyplatform
import shutil
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from peers import __doc__ as DESCRIPTION
from peers.benchmarks import bench_dopri5, bench_inverse, bench_rk4, bench_sweep
from peers.fast_paths import bench_identify, bench_linsweep, bench_out, bench_small
from peers.harness import Report, fmt_ratio
from peers.report import (
    BENCHES,
    OPENBLAS_VARS,
    REEXEC_MARK,
    blas_info,
    cpu_model,
    extension_built,
    git_revision,
    load_average,
    openblas_note,
    versions,
    write_markdown,
)
from peers.scale import bench_batch, bench_dask

#: The entry point, re-executed as it was started.
SCRIPT = BENCHES / "peers.py"
#: The benchmarks by their ``--only`` name, in the order they run: each takes the options, the
#: report and a scratch directory (only ``inverse`` writes there).
BENCHMARKS: dict[str, Callable[[argparse.Namespace, Report, Path], None]] = {
    "inverse": bench_inverse,
    "rk4": lambda args, rep, _: bench_rk4(args, rep),
    "dopri5": lambda args, rep, _: bench_dopri5(args, rep),
    "sweep": lambda args, rep, _: bench_sweep(args, rep),
    "small": lambda args, rep, _: bench_small(args, rep),
    "out": lambda args, rep, _: bench_out(args, rep),
    "identify": lambda args, rep, _: bench_identify(args, rep),
    "linsweep": lambda args, rep, _: bench_linsweep(args, rep),
    "batch": lambda args, rep, _: bench_batch(args, rep),
    "dask": lambda args, rep, _: bench_dask(args, rep),
}


def parse_args(argv: list[str]) -> argparse.Namespace:
    """Command-line options; ``--quick`` shrinks every size."""
    ap = argparse.ArgumentParser(description=DESCRIPTION.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    ap.add_argument("--repeat", type=int, default=None, help="timed runs per measurement")
    ap.add_argument("--output", type=Path, default=BENCHES / "RESULTS.md",
                    help="where to write the markdown report ('-' for nowhere)")
    ap.add_argument("--keep-openblas-env", action="store_true",
                    help=f"do not re-execute without {' / '.join(OPENBLAS_VARS)}")
    ap.add_argument("--cc", default=os.environ.get("CC", "cc"), help="C compiler")
    ap.add_argument("--cflags", default="-O2", help="C compiler flags for closed_form.c")
    ap.add_argument("--tol", type=float, default=1e-8, help="rtol = atol of dopri5 / DOP853")
    ap.add_argument("--only",
                    default=",".join(BENCHMARKS),
                    help="comma-separated benchmarks to run")
    for name, full, quick, what in (
        ("inverse-samples", 10**7, 10**6, "inverse samples"),
        ("pin-loop-samples", 20_000, 2_000, "samples of the per-call Pinocchio loop"),
        ("pin-par-samples", 10**6, 10**5, "samples of rneaInParallel"),
        ("rk4-trajectories", 10**4, 10**3, "RK4 trajectories"),
        ("rk4-steps", 1000, 1000, "RK4 steps per trajectory"),
        ("sweep-points", 10**6, 10**5, "sweep designs (a multiple of 10^4)"),
        ("sweep-samples", 1000, 1000, "sweep samples per design"),
        ("sweep-numpy-points", 20_000, 2_000, "sweep designs timed with numpy"),
        ("small-calls", 20_000, 2_000, "calls per round of the small-call benchmark"),
        ("out-samples", 10**7, 10**6, "samples of the out= benchmark"),
        ("identify-samples", 10**5, 10**4, "samples of the identification benchmark"),
        ("linsweep-side", 32, 12, "values per axis of the m1 x m2 x payload x J2 sweep"),
        ("batch-trajectories", 1000, 100, "trajectories of the adaptive batch"),
        ("batch-scipy-trajectories", 10, 3, "of them integrated by SciPy"),
    ):
        ap.add_argument(f"--{name}", type=int, default=None,
                        help=f"{what} (default {full:g}, --quick {quick:g})")
        ap.set_defaults(**{f"_{name.replace('-', '_')}": (full, quick)})
    args = ap.parse_args(argv)
    for key, value in list(vars(args).items()):
        if key.startswith("_") and isinstance(value, tuple):
            dest = key[1:]
            if getattr(args, dest) is None:
                setattr(args, dest, value[1] if args.quick else value[0])
    if args.repeat is None:
        args.repeat = 3 if args.quick else 5
    args.slow_repeat = min(args.repeat, 3)
    args.fast_repeat = 4 * args.repeat
    return args


def reexec_without_openblas_overrides(argv: list[str]) -> None:
    """Re-executes this script without OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE when either is set
    (they must be unset before numpy loads OpenBLAS)."""
    present = [v for v in OPENBLAS_VARS if v in os.environ]
    if not present or "--keep-openblas-env" in argv or os.environ.get(REEXEC_MARK):
        return
    env = {k: v for k, v in os.environ.items() if k not in OPENBLAS_VARS}
    env[REEXEC_MARK] = ", ".join(f"{v}={os.environ[v]}" for v in present)
    print(f"re-executing without {env[REEXEC_MARK]}", flush=True)
    os.execve(sys.executable, [sys.executable, str(SCRIPT), *argv], env)


def main(argv: list[str] | None = None) -> int:
    """Runs the benchmarks, prints the table and writes the report; 1 if any check failed."""
    argv = sys.argv[1:] if argv is None else argv
    reexec_without_openblas_overrides(argv)
    args = parse_args(argv)
    env = {
        "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "CPU": f"{cpu_model()}, {os.cpu_count()} logical cores",
        "OS": f"{pyplatform.system()} {pyplatform.release()}",
        "versions": versions(),
        "rrplane source": f"git {git_revision()}",
        "rrplane extension": extension_built(),
        "OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE": openblas_note(args),
        "numpy BLAS": blas_info(),
        "sizes": (f"inverse {args.inverse_samples:.0e} samples; Pinocchio "
                  f"{args.pin_loop_samples:.0e} (per call) and {args.pin_par_samples:.0e}"
                  " (batched); RK4 "
                  f"{args.rk4_trajectories:.0e} x {args.rk4_steps}; sweep "
                  f"{args.sweep_points:.0e} x {args.sweep_samples}"
                  f"{' (--quick)' if args.quick else ''}"),
        "repeats": (f"the implementations of a benchmark run round-robin, {args.repeat} rounds"
                    f" after a warm-up round (RK4: {args.slow_repeat}; sweeps: {args.slow_repeat},"
                    " the agreement check being the warm-up; one-trajectory dopri5 / DOP853:"
                    f" {args.fast_repeat}); medians reported"),
        "load average at start": load_average(),
    }
    for k, v in env.items():
        print(f"{k}: {v}")
    rep = Report()
    started = time.perf_counter()
    only = set(args.only.split(","))
    workdir = Path(tempfile.mkdtemp(prefix="rrplane-peers-"))
    try:
        for name, bench in BENCHMARKS.items():
            if name in only:
                bench(args, rep, workdir)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
    env["run time"] = f"{time.perf_counter() - started:.0f} s"
    env["load average at end"] = load_average()
    print("\ntargets:")
    for name, value, need, note in rep.targets:
        status = "n/a" if value is None else ("PASS" if value >= need else "FAIL")
        print(f"  {name:<44} {fmt_ratio(value):>8}  (>= {need:g}x)  {status} {note}")
    if str(args.output) != "-":
        write_markdown(args.output, rep, args, env)
        print(f"\nwrote {args.output}")
    for f in rep.failures:
        print(f"FAILED: {f}", file=sys.stderr)
    return 1 if rep.failures else 0
