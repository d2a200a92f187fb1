"""
A free platform: the arm turns its base
=======================================

On a turntable whose rate is not held by a drive (a free-floating base, a satellite without
attitude control), the platform's rate is a state: the arm's motion turns it the other way, so
that the angular momentum about the axis stays what it was (docs/theory.md §13). The lighter
the platform, the more it turns, and the torques the motors need change with it: the arm
pushes against a base that gives way.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rrplane

arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
law = rrplane.Cycloidal(A1=1.0, A2=2.0, omega0=2 * np.pi)
t = np.linspace(0.0, law.period, 401)
fixed = rrplane.inverse_dynamics(arm, rrplane.Platform(), law, t)

fig, (ax_theta, ax_m1) = plt.subplots(2, 1, figsize=(7, 5), sharex=True,
                                     constrained_layout=True)
for inertia in (1.0, 10.0, 100.0):
    free = rrplane.Platform.free(inertia)
    r = rrplane.inverse_dynamics(arm, free, law, t)
    assert r.theta is not None  # a free platform's result carries its angle
    print(f"platform inertia {inertia:5.0f} kg m^2: turns {np.degrees(r.theta[-1]):7.2f} deg, "
          f"peak |M1| {np.max(np.abs(r.M1)):.3f} N m (fixed base "
          f"{np.max(np.abs(fixed.M1)):.3f} N m)")
    ax_theta.plot(t, np.degrees(r.theta), label=f"I = {inertia:g} kg m$^2$")
    ax_m1.plot(t, r.M1, label=f"I = {inertia:g} kg m$^2$")
ax_m1.plot(t, fixed.M1, "k--", label="fixed base")
ax_theta.set_ylabel("platform angle (deg)")
ax_m1.set_ylabel("M1 (N m)")
ax_m1.set_xlabel("t (s)")
ax_theta.legend()
ax_m1.legend()
fig.suptitle("The arm's move on a free platform")

# %%
# The same move simulated: the motor torques of the free platform's inverse dynamics, fed to
# the forward dynamics with the platform free, reproduce the planned motion, the platform's
# turn included.
free = rrplane.Platform.free(10.0)
planned = rrplane.inverse_dynamics(arm, free, law, t)
sampled = rrplane.SampledTorque(t, planned.M1, planned.M2, interpolation="cubic")
sim = rrplane.simulate(arm, free, sampled, t, rtol=1e-10, atol=1e-12)
assert sim.theta is not None and planned.theta is not None
states = law.states(t)
print(f"largest angle error of the simulation: "
      f"{np.max(np.abs(sim.phi1 - states.phi1)):.2e} rad; platform angle at the end: "
      f"{np.degrees(sim.theta[-1]):.3f} deg (planned {np.degrees(planned.theta[-1]):.3f} deg)")
