"""``rrplane sweep CONFIG.toml --out results.zarr``: a parameter sweep described by a TOML file.

The file gives the base parameters, the grid, the times, the reductions (format: docs/sweep.md);
the results go to a Zarr store, so an interrupted run started again resumes. ``--scheduler``
runs the chunks on a Dask cluster. When done, a table of each variable's min and max is printed.

:func:`add_parser` adds the subcommand to the ``rrplane`` parser; :func:`run` carries it out.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

import numpy as np

from ..errors import ConfigError, MissingDependencyError, RrplaneError
from ..grid.config import SweepConfig, load_config
from ..grid.names import VARIABLES
from .options import UsageError


def summary(ds: Any) -> str:
    """A table of each data variable's unit, min and max."""
    # columns as wide as the longest name and unit (a gradient's, dwork_domega0 J/(rad/s))
    w = max([16] + [len(str(n)) + 2 for n in ds.data_vars])
    u = max([8] + [len(str(v.attrs.get("units", ""))) + 2 for v in ds.data_vars.values()])
    lines = [f"{'variable':<{w}}{'unit':<{u}}{'min':>16}{'max':>16}"]
    for name, var in ds.data_vars.items():
        values = np.asarray(var.values)
        lo, hi = (float(np.nanmin(values)), float(np.nanmax(values))) if values.size else (
            math.nan, math.nan)
        lines.append(f"{name:<{w}}{var.attrs.get('units', ''):<{u}}{lo:>16.6g}{hi:>16.6g}")
    return "\n".join(lines)


def _headline(cfg: SweepConfig, ds: Any) -> str:
    dims = " x ".join(f"{d} {n}" for d, n in ds.sizes.items()) or "one design"
    designs = math.prod(ds.sizes.values())
    what = (f"inverse dynamics ({cfg.frame} frame)" if cfg.dynamics == "inverse"
            else "forward dynamics")
    over = (f"{cfg.t.size} samples over [{cfg.t[0]:g}, {cfg.t[-1]:g}] s" if cfg.t is not None
            else f"{cfg.samples} samples over each design's move")
    return f"rrplane sweep: {designs} designs ({dims}), {over}, {what}"


def read_config(path: str) -> SweepConfig:
    """The configuration in the TOML file ``path``; a missing or unreadable file is bad input
    (a ConfigError: status 2), as a bad entry is."""
    try:
        return load_config(path)
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror or exc}") from None


def run(args: argparse.Namespace) -> int:
    """Run the sweep of ``args.config`` into the store ``args.out``; print the summary."""
    cfg = read_config(args.config)
    if args.scheduler is not None and not args.scheduler.strip():
        raise UsageError("--scheduler '': expected a scheduler address, e.g. tcp://host:8786 "
                         "(leave the option out to run in-process)")
    if args.wrt is not None and not args.wrt.strip(", "):
        raise UsageError("--wrt '': expected comma-separated parameter names, e.g. m2,omega "
                         "(leave the option out for no gradients)")
    if args.wrt is not None:
        # The option replaces the file's wrt; the sweep checks the names.
        cfg.wrt = [w.strip() for w in args.wrt.split(",") if w.strip()] or None
    client = None
    if args.scheduler is not None:
        try:
            from distributed import Client
        except ImportError as exc:
            raise MissingDependencyError("--scheduler needs dask.distributed "
                                         "(pip install 'rrplane[sweep]')") from exc
        import copy

        import dask

        # a Client that fails half-built leaves dask configured for it ("scheduler": the
        # distributed one): put the configuration back, so that this process still runs
        saved = copy.deepcopy(dask.config.config)
        try:
            client = Client(args.scheduler, timeout="30s")
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            dask.config.config.clear()
            dask.config.config.update(saved)
            if isinstance(exc, (OSError, TimeoutError)):
                raise RrplaneError(f"--scheduler {args.scheduler}: cannot connect: {exc}") \
                    from None
            # not an address: bad input (status 2)
            raise UsageError(f"--scheduler {args.scheduler}: not a scheduler address "
                             f"({exc}); e.g. tcp://host:8786") from None
    try:
        ds = cfg.run(store=args.out, client=client, progress=not args.no_progress)
    except KeyboardInterrupt:
        print(f"rrplane sweep: interrupted; the finished chunks are in {args.out}: run the same "
              "command again to resume", file=sys.stderr)
        return 130
    finally:
        if client is not None:
            client.close()
    print(_headline(cfg, ds))
    print(f"results in {args.out}" + ("" if client is None else f" (Dask: {args.scheduler})"))
    print(summary(ds))
    # a design is bad when flagged or when any of its reductions is not finite (the flag is
    # only there when asked for): never a NaN or infinite table passed off as a result
    flags = [np.asarray(ds["nonfinite"].values) == 1.0] if "nonfinite" in ds.data_vars else []
    # margin and T_min are infinite by meaning (no finite limit; no duration meets the
    # limits): only their NaN is a failure
    flags += [np.isnan(x) if k in _INFINITE_OK else ~np.isfinite(x)
              for k, x in ((k, np.asarray(v.values, dtype=float))
                           for k, v in ds.data_vars.items())]
    if flags:
        bad_designs = np.logical_or.reduce(flags)
        bad = int(np.count_nonzero(bad_designs))
        if bad:  # the run failed for these designs
            print(f"rrplane sweep: error: {bad} of {bad_designs.size} designs gave "
                  "non-finite torques or loads (their reductions in the store are not finite; "
                  "the nonfinite reduction marks them): some parameter of theirs is extreme "
                  "enough to overflow",
                  file=sys.stderr)
            return 1
    return 0


#: Reductions whose infinite value is a result, not an overflow.
_INFINITE_OK: tuple[str, ...] = ("margin", "T_min")


def add_parser(subparsers: Any) -> None:
    """Add the ``sweep`` subcommand to an argparse subparsers object (its ``func`` is
    :func:`run`)."""
    reductions = ", ".join(VARIABLES)
    p = subparsers.add_parser(
        "sweep", help="parameter sweep from a TOML file into a resumable Zarr store",
        description="Sweep the outer product of a grid of parameters (a TOML file: base "
                    "parameters, grid, times, reductions; see docs/sweep.md), reducing each "
                    f"design's dynamics to: {reductions}. The results go to --out as they are "
                    "computed; rerunning the same command resumes an interrupted sweep. A "
                    "table of each variable's min and max is printed at the end.")
    p.add_argument("config", metavar="CONFIG.toml", help="the sweep's configuration")
    p.add_argument("--out", required=True, metavar="STORE.zarr",
                   help="Zarr store (directory) for the results; resumed if it holds this sweep")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the chunks on the Dask cluster of this scheduler "
                        "(e.g. tcp://host:8786); default: in-process on all cores")
    p.add_argument("--wrt", metavar="NAMES",
                   help="comma-separated parameter names (e.g. m2,omega): add the gradients "
                        "d<var>_d<name> of the reductions (docs/sweep.md); replaces the file's "
                        "wrt")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
