"""
Sizing a drive pair
===================

Which move can a pair of servo motors with gearboxes make, and how fast? Each joint gets a
:class:`rrplane.Drive` (gear ratio, rotor inertia, efficiency and the motor's datasheet
limits); :func:`rrplane.min_duration` finds the shortest duration of the move for which both
motors stay within their peak torque, their speed and their RMS torque, and says which limit
binds (docs/theory.md §15). The pair here is two small servo motors of a common datasheet
class: 400 W at O on a 100:1 gear and 200 W at A on a 50:1 gear.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rrplane

rpm = 2 * np.pi / 60
d1 = rrplane.Drive(gear=100, rotor_inertia=0.263e-4, efficiency=0.8, torque_max=4.46,
                   speed_max=6000 * rpm, torque_rms_max=1.27)
d2 = rrplane.Drive(gear=50, rotor_inertia=0.139e-4, efficiency=0.8, torque_max=2.23,
                   speed_max=6000 * rpm, torque_rms_max=0.637)
arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0, drives=(d1, d2))
platform = rrplane.Platform.rotating(1.0)

profiles = ("cycloidal", "harmonic", "poly345", "poly4567", "modified_trapezoid",
            "modified_sine", "trapezoidal")
for profile in profiles:
    move = rrplane.PointToPoint(A1=1.0, A2=2.0, duration=1.0, profile=profile)
    s = rrplane.min_duration(arm, platform, move)
    print(f"{profile:19s} shortest move {float(s.duration):.4f} s, binding {s.binding.item()}")

# %%
# The motor-side torque and speed of drive 2 along the fastest poly345 move, against its
# limits: the RMS limit binds, the peak torque and the speed keep a margin.
move = rrplane.PointToPoint(A1=1.0, A2=2.0, duration=1.0, profile="poly345")
fastest = rrplane.min_duration(arm, platform, move)
t = np.linspace(0.0, float(fastest.duration), 501)
r = rrplane.inverse_dynamics(arm, platform, fastest.law, t)
assert r.tau2 is not None and r.w2 is not None
rms = np.sqrt(np.trapezoid(r.tau2**2, t) / t[-1])
print(f"drive 2: RMS torque {rms:.4f} N m (limit 0.637), peak {np.max(np.abs(r.tau2)):.3f} N m "
      f"(limit 2.23), peak speed {np.max(np.abs(r.w2)) / rpm:.0f} rpm (limit 6000)")
for name, m in fastest.margins.items():
    print(f"margin {name:15s} {float(m):.4g}")

fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
ax.plot(r.w2 / rpm, r.tau2, label="drive 2 along the move")
ax.axhline(2.23, color="k", ls="--", label="peak torque limit")
ax.axhline(-2.23, color="k", ls="--")
ax.axhline(0.637, color="C3", ls=":", label="RMS torque limit")
ax.axvline(6000, color="0.5", ls="-.", label="speed limit")
ax.set_xlabel("rotor speed (rpm)")
ax.set_ylabel("motor torque (N m)")
ax.set_title("The fastest poly345 move, drive 2")
fig.legend(loc="outside lower center", ncols=2, fontsize=8)  # below: over no line
