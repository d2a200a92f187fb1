"""Running the command line from the tests: in-process, and as ``python -m rrplane``."""

from __future__ import annotations

import contextlib
import io
import os
import signal
import subprocess
import sys
from pathlib import Path

from rrplane import cli


def run(argv: list[str]) -> tuple[int, str, str]:
    """``rrplane.cli.main(argv)`` in-process: (status, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(argv)
    return code, out.getvalue(), err.getvalue()


def run_module(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    """``python -m rrplane args`` in ``cwd``, without a display (the command line must not
    need one)."""
    env = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "DISPLAY")}
    return subprocess.run([sys.executable, "-m", "rrplane", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=120)


def interruptible() -> None:
    """``preexec_fn`` of a child process a test will interrupt with SIGINT: restores SIGINT's
    default disposition, which a shell running the tests in the background (or a CI runner)
    may have set to ignored; Python installs its KeyboardInterrupt handler at start-up only
    when SIGINT is not ignored."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
