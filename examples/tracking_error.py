"""How far the arm strays when torques planned for a fixed platform drive it on a moving one.

The paper's arm (l1 = l2 = 1 m, m1 = m2 = 1 kg) follows the paper's law (A1 = 1 rad, A2 = 2 rad,
omega0 = 2 pi rad/s) over one period. Its motor torques are planned by inverse dynamics for a
fixed platform, then applied, open loop, to the arm on platforms rotating at 0.5, 1 and 2 rad/s
and on a space station at 400 km; and again with the computed-torque controller
``Tracking(law, kp, kd, platform=Platform.fixed())``: the computed torque
``Mhat(phi) (phi_ref'' + kd e' + kp e) + hhat(phi, phi')`` of the same fixed-platform model, at the
actual state. The script prints the peak angle errors and plots the error over time.

Usage::

    python examples/tracking_error.py [--out tracking_error.png] [--kp 100] [--kd 20]
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

import rrplane
from rrplane import Arm, Cycloidal, Feedforward, Platform, Tracking

#: The paper's numerical application (section 3).
ARM = dict(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
LAW = dict(A1=1.0, A2=2.0, omega0=2.0 * math.pi)
RATES = (0.5, 1.0, 2.0)
ALTITUDE = 400e3


@dataclass(frozen=True)
class Case:
    """One platform's errors: ``e1``, ``e2`` = simulated minus planned angle (rad)."""

    name: str
    omega: float
    open_loop: tuple[NDArray[np.float64], NDArray[np.float64]]
    tracking: tuple[NDArray[np.float64], NDArray[np.float64]]

    def peaks(self) -> tuple[float, float, float, float]:
        """Peak |e1|, |e2| open loop, then with the controller."""
        e1, e2, t1, t2 = (float(np.max(np.abs(e))) for e in (*self.open_loop, *self.tracking))
        return e1, e2, t1, t2


def platforms(altitude: float = ALTITUDE) -> list[tuple[str, Platform]]:
    """The platforms of the comparison, by name (no spaces: the table is easy to parse)."""
    cases = [(f"rotating-{w:g}", Platform.rotating(w)) for w in RATES]
    cases.append((f"station-{altitude / 1e3:g}km", Platform.station(altitude)))
    return cases


def errors(
    t: NDArray[np.float64], kp: float, kd: float, altitude: float = ALTITUDE
) -> list[Case]:
    """Simulate every platform with the fixed-platform plan, open loop and tracked."""
    arm = Arm(**ARM)
    law = Cycloidal(**LAW)
    plan = Platform.fixed()
    ref = law.states(t)
    out = []
    for name, platform in platforms(altitude):
        results = [
            rrplane.simulate(arm, platform, torque, t)
            for torque in (Feedforward(law, platform=plan), Tracking(law, kp, kd, platform=plan))
        ]
        e = [(r.phi1 - ref.phi1, r.phi2 - ref.phi2) for r in results]
        out.append(Case(name, float(platform.omega), e[0], e[1]))
    return out


def table(cases: Sequence[Case]) -> str:
    """The peak errors, one platform a line."""
    head = (f"{'platform':<18}{'omega (rad/s)':>15}{'open |e1|':>15}{'open |e2|':>15}"
            f"{'tracked |e1|':>15}{'tracked |e2|':>15}")
    lines = [head]
    for c in cases:
        lines.append(f"{c.name:<18}{c.omega:>15.6e}" + "".join(f"{v:>15.6e}" for v in c.peaks()))
    return "\n".join(lines)


def plot(t: NDArray[np.float64], cases: Sequence[Case], kp: float, kd: float, out: str) -> None:
    """Error magnitude max(|e1|, |e2|) over time, open loop and tracked, on a log scale."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True, constrained_layout=True)
    titles = ("torques planned for a fixed platform",
              f"with Tracking (kp = {kp:g} 1/s², kd = {kd:g} 1/s)")
    for ax, title, which in zip(axes, titles, ("open_loop", "tracking")):
        for c in cases:
            e1, e2 = getattr(c, which)
            mag = np.maximum(np.abs(e1), np.abs(e2))
            ax.semilogy(t[1:], mag[1:], label=c.name)
        ax.set_title(title)
        ax.set_xlabel("t (s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("angle error max(|e1|, |e2|) (rad)")
    axes[0].set_ylim(1e-8, 3.0)  # below: the integrator's noise floor at the start
    axes[1].legend(loc="lower right")
    fig.suptitle("Paper's arm and law on moving platforms: error against the planned motion")
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    """Print the peak-error table and save the plot."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="tracking_error.png", help="PNG file to write")
    parser.add_argument("--kp", type=float, default=100.0, help="proportional gain (1/s^2)")
    parser.add_argument("--kd", type=float, default=20.0, help="derivative gain (1/s)")
    parser.add_argument("--samples", type=int, default=1001, help="output times over a period")
    parser.add_argument("--altitude", type=float, default=ALTITUDE, help="station altitude (m)")
    args = parser.parse_args(argv)
    period = float(Cycloidal(**LAW).period)
    t = np.linspace(0.0, period, args.samples)
    cases = errors(t, args.kp, args.kd, args.altitude)
    print(table(cases))
    plot(t, cases, args.kp, args.kd, args.out)
    print(f"plot saved to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
