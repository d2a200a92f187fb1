"""The example scripts run, write their plots and print what the API computes.

Reference: rrplane's own API, called here with the examples' arguments; the physics is checked
against the independent oracles in tests/oracles.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rrplane
from rrplane import Arm, Cycloidal, Feedforward, Platform, Tracking

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run(script: str, *args: str, cwd: Path) -> str:
    """Run an example script in a fresh interpreter; its standard output."""
    done = subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout


def peak_errors(platform: Platform, kp: float, kd: float, t: np.ndarray) -> list[float]:
    """Peak |e1|, |e2| of the fixed-platform plan on ``platform``, open loop then tracked,
    computed here from the API (the paper's arm and law, the simulate defaults)."""
    arm = Arm(1.0, 1.0, 1.0, 1.0)
    law = Cycloidal(1.0, 2.0, 2 * math.pi)
    ref = law.states(t)
    out = []
    for torque in (Feedforward(law, platform=Platform.fixed()),
                   Tracking(law, kp, kd, platform=Platform.fixed())):
        r = rrplane.simulate(arm, platform, torque, t)
        out += [float(np.max(np.abs(r.phi1 - ref.phi1))), float(np.max(np.abs(r.phi2 - ref.phi2)))]
    return out


def png_pixels(path: Path) -> np.ndarray:
    """Decode a PNG (matplotlib's reader); raises if it is not one."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image

    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    return matplotlib.image.imread(path)


@pytest.mark.parametrize("gains", [(), ("--kp", "400", "--kd", "40")])
def test_tracking_error_example(tmp_path: Path, gains: tuple[str, ...]) -> None:
    out = tmp_path / "plots" / "errors.png"
    out.parent.mkdir()
    stdout = run("tracking_error.py", "--out", str(out), *gains, cwd=tmp_path)
    pixels = png_pixels(out)
    assert pixels.ndim == 3 and pixels.shape[0] > 200 and pixels.shape[1] > 400
    assert np.ptp(pixels[..., :3]) > 0.5  # something was drawn
    assert not (tmp_path / "tracking_error.png").exists()  # --out was honoured

    kp, kd = (100.0, 20.0) if not gains else (400.0, 40.0)
    t = np.linspace(0.0, 1.0, 1001)
    expected = {f"rotating-{w:g}": (w, Platform.rotating(w)) for w in (0.5, 1.0, 2.0)}
    station = Platform.station(400e3)
    expected["station-400km"] = (float(station.omega), station)
    rows = {}
    for line in stdout.splitlines():
        fields = line.split()
        if fields and fields[0] in expected:
            rows[fields[0]] = fields[1:]
    assert set(rows) == set(expected), stdout
    for name, (omega, platform) in expected.items():
        numbers = [omega, *peak_errors(platform, kp, kd, t)]
        # Printed with 7 significant digits: equal to the API's numbers formatted alike.
        assert rows[name] == [f"{v:.6e}" for v in numbers], (name, rows[name], numbers)
        open1, open2, tracked1, tracked2 = numbers[1:]
        # The controller cuts the drift at least fourfold (worst: omega = 2 rad/s at the
        # default gains, 4.5x; the old law, ID at the reference plus the simulated arm's
        # M(phi) (kp e + kd e'), gave 5.1x there).
        assert max(tracked1, tracked2) < max(open1, open2) / 4


def test_tracking_error_example_default_output(tmp_path: Path) -> None:
    run("tracking_error.py", "--samples", "201", cwd=tmp_path)
    assert png_pixels(tmp_path / "tracking_error.png").size > 0
