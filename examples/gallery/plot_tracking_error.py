"""
Tracking on a moving platform
=============================

Torques planned for a fixed platform drive the paper's arm on platforms turning at 0.5, 1 and
2 rad/s and on a station at 400 km, open loop (:class:`rrplane.Feedforward`) and with the
computed-torque controller :class:`rrplane.Tracking` about the same law and the same
fixed-platform model (docs/theory.md §10.3). The figure is the angle error against the planned
motion. ``examples/tracking_error.py`` is the same study as a script with options (gains,
samples, altitude).
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rrplane
from rrplane import Feedforward, Platform, Tracking

arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
law = rrplane.Cycloidal(A1=1.0, A2=2.0, omega0=2 * np.pi)
t = np.linspace(0.0, law.period, 201)
ref = law.states(t)
plan = Platform.fixed()
kp, kd = 100.0, 20.0  # 1/s^2, 1/s

platforms = {f"rotating {w:g} rad/s": Platform.rotating(w) for w in (0.5, 1.0, 2.0)}
platforms["station 400 km"] = Platform.station(400e3)

fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True, constrained_layout=True)
torques: list[Feedforward | Tracking] = [Feedforward(law, platform=plan),
                                         Tracking(law, kp, kd, platform=plan)]
print(f"{'platform':>20}  peak error (rad): open loop, tracked")
for name, platform in platforms.items():
    peaks = []
    for ax, torque in zip(axes, torques):
        m = rrplane.simulate(arm, platform, torque, t)
        error = np.maximum(np.abs(m.phi1 - ref.phi1), np.abs(m.phi2 - ref.phi2))
        ax.semilogy(t[1:], error[1:], label=name)
        peaks.append(float(np.max(error)))
    print(f"{name:>20}  {peaks[0]:.3e}, {peaks[1]:.3e}")
axes[0].set_title("torques planned for a fixed platform")
axes[1].set_title(f"with Tracking (kp = {kp:g} 1/s², kd = {kd:g} 1/s)")
axes[0].set_ylabel("max(|e1|, |e2|) (rad)")
for ax in axes:
    ax.set_xlabel("t (s)")
    ax.set_ylim(1e-8, 3.0)
    ax.grid(True, which="both", alpha=0.3)
axes[1].legend(loc="lower right")
