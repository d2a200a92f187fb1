"""The peer benchmarks still run and their peers still agree (benches/peers.py, at tiny sizes).

Nothing here is timed: ``peers.py`` exits 1 when any peer (Pinocchio, SciPy's DOP853, the
numpy-built regressor, the direct sweep path) disagrees with rrplane beyond its tolerance, so a
run at tiny sizes is a cross-check of rrplane against independent implementations and keeps the
benchmarks that write benches/RESULTS.md from rotting between their runs.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

BENCHES = Path(__file__).resolve().parents[2] / "benches"

pytest.importorskip("pinocchio")
pytest.importorskip("scipy")


def test_peers_quick_run_agrees() -> None:
    # Without the OpenBLAS overrides: peers.py would otherwise re-execute itself without them.
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    cmd = [sys.executable, str(BENCHES / "peers.py"), "--quick", "--repeat", "1",
           "--only", "dopri5,small,out,identify,linsweep,batch",
           "--small-calls", "50", "--out-samples", "20000", "--identify-samples", "2000",
           "--linsweep-side", "4", "--sweep-samples", "50", "--batch-trajectories", "9",
           "--batch-scipy-trajectories", "1", "--output", "-"]
    run = subprocess.run(cmd, cwd=BENCHES, env=env, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    # Every benchmark asked for reported rows, and no check disagreed.
    for heading in ("dopri5 and dop853", "small calls", "out=", "identification",
                    "linear sweep", "adaptive batch"):
        assert heading in run.stdout, heading
    assert "DISAGREES" not in run.stdout
