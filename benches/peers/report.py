"""The report: the run's environment and the one writer of benches/RESULTS.md."""

from __future__ import annotations

import argparse
import ctypes
import datetime
import os
import platform as pyplatform
import subprocess
from pathlib import Path

import numpy as np

from peers.harness import Report, fmt_ratio, fmt_time

#: benches/.
BENCHES = Path(__file__).resolve().parent.parent
OPENBLAS_VARS: tuple[str, ...] = ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")
#: Set in the re-executed process: which of OPENBLAS_VARS were unset.
REEXEC_MARK = "RRPLANE_PEERS_UNSET_OPENBLAS"


def blas_info() -> str:
    """Which OpenBLAS kernel numpy runs (threadpoolctl if installed, else OpenBLAS itself)."""
    try:
        from threadpoolctl import threadpool_info

        infos = [i for i in threadpool_info() if i.get("internal_api") == "openblas"]
        if infos:
            i = infos[0]
            return f"{i.get('version')} {i.get('architecture')} ({i.get('num_threads')} threads)"
    except ImportError:
        pass
    libs = Path(np.__file__).resolve().parent.parent / "numpy.libs"
    for lib in sorted(libs.glob("libscipy_openblas*")) + sorted(libs.glob("libopenblas*")):
        dll = ctypes.CDLL(str(lib))
        for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename",
                     "openblas_get_corename"):
            fn = getattr(dll, name, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                return f"OpenBLAS kernel {fn().decode()} ({lib.name})"
    return "unknown"


def load_average() -> str:
    """The 1, 5 and 15 minute load averages (another busy process skews the timings)."""
    try:
        return " / ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


def cpu_model() -> str:
    """The CPU's model name from /proc/cpuinfo."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return pyplatform.processor() or "unknown"


def versions() -> str:
    """Versions of everything measured."""
    parts = [f"Python {pyplatform.python_version()}", f"numpy {np.__version__}"]
    for mod, name in (("scipy", "SciPy"), ("pinocchio", "Pinocchio"), ("rrplane", "rrplane")):
        try:
            parts.append(f"{name} {__import__(mod).__version__}")
        except (ImportError, AttributeError):
            parts.append(f"{name} missing")
    return ", ".join(parts)


def extension_built() -> str:
    """When the installed rrplane extension module was built (a stale build measures old
    code: rebuild with ``pip install -e .``)."""
    try:
        import rrplane._core as core

        stamp = datetime.datetime.fromtimestamp(Path(core.__file__).stat().st_mtime,
                                                datetime.UTC)
        return f"{Path(core.__file__).name}, built {stamp:%Y-%m-%d %H:%M UTC}"
    except (ImportError, OSError, TypeError):
        return "unknown"


def git_revision() -> str:
    """The work tree's commit (with "+ local changes" when dirty)."""
    try:
        rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=BENCHES,
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=BENCHES,
                               capture_output=True, text=True).stdout.strip()
        return rev + (" + local changes" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def openblas_note(args: argparse.Namespace) -> str:
    """What happened to OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE in this run."""
    unset = os.environ.get(REEXEC_MARK)
    if unset:
        return f"unset for this run (the script re-executed itself without {unset})"
    kept = [f"{v}={os.environ[v]}" for v in OPENBLAS_VARS if v in os.environ]
    if kept:
        return f"kept (--keep-openblas-env): {', '.join(kept)}"
    return "neither was set"


def write_markdown(path: Path, rep: Report, args: argparse.Namespace, env: dict[str, str]) -> None:
    """benches/RESULTS.md: the environment, the targets and the full table."""
    lines = [
        "# rrplane against its peers",
        "",
        f"Written by `python benches/peers.py{' --quick' if args.quick else ''}` "
        f"(see benches/README.md). All figures are medians of repeated runs in this one run;"
        " ratios are peer time over rrplane time at the same thread count (higher: rrplane"
        " faster).",
        "",
        *[f"- {k}: {v}" for k, v in env.items()],
        "",
        "## Targets",
        "",
        "| target | measured | required | status |",
        "|---|---:|---:|---|",
    ]
    for name, value, need, note in rep.targets:
        status = "n/a" if value is None else ("PASS" if value >= need else "FAIL")
        extra = f" ({note})" if note else ""
        lines.append(f"| {name} | {fmt_ratio(value)} | {need:g}x | {status}{extra} |")
    lines += [
        "",
        "## All measurements",
        "",
        "| benchmark | implementation | threads | time per unit | unit | rrplane speed-up |"
        " agreement (max rel. error) | notes |",
        "|---|---|---:|---:|---|---:|---|---|",
    ]
    for r in rep.rows:
        lines.append(f"| {r.bench} | {r.impl} | {r.threads} | {fmt_time(r.seconds)} | {r.unit} |"
                     f" {fmt_ratio(r.ratio)} | {r.check} | {r.note} |")
    if rep.failures:
        lines += ["", "## Failures", "", *[f"- {f}" for f in rep.failures]]
    lines += [
        "",
        "## Notes",
        "",
        "- Inverse case: unit homogeneous bars, the station at 400 km, the law A1 = 1, A2 = 2,"
        " w0 = 2 pi over one period; rrplane, numpy and C evaluate the law per sample (three"
        " sin/cos pairs), Pinocchio is given the joint states.",
        "- Pinocchio's chain is Earth-centred (R ~ 6.8e6 m), which costs it about eight digits;"
        " its agreement tolerance is set accordingly. The per-sample row includes the Python"
        " binding's call overhead.",
        "- Forward case: a platform turning at 0.5 rad/s with the hinge 0.3 m off the axis,"
        " gravity -9.81 m/s^2 along its y axis, the arm released at rest 0.3 and 0.5 rad from"
        " hanging down, no motor torque; 10 s. numpy's RK4 is checked against SciPy at 1e-12 and"
        " by the Jacobi integral; rrplane's dopri5 and SciPy's DOP853 (same rtol = atol) are"
        " both checked against DOP853 at 1e-13.",
        "- Sweep: A2 x l2 x m2 on the station, 1000 samples of one period, the eight reductions"
        " of rrcore's batch/reduce.rs (peak |M_i|, rms M_i, peak |P_i|, work = int |P1| + |P2|,"
        " net_work = int P1 + P2, trapezoids); numpy's time per design-sample is measured on"
        " the first designs of the grid only (the whole grid would take minutes). rrplane.sweep"
        " gets the grid {A2, l2, m2}; the core's reducer alone is timed for reference.",
    ]
    path.write_text("\n".join(lines) + "\n")
