"""
An optimal motion
=================

The rest-to-rest move of the paper's amplitudes (A1 = 1 rad, A2 = 2 rad in 1 s) whose
cubic-spline profiles minimize the peak motor torque on a platform turning at 1 rad/s, against
every textbook profile on the same move (docs/theory.md §20). The optimizer's gradients come
from the core's derivatives; the result is a ``SplineLaw``, usable wherever a motion is.
"""

# %%
import numpy as np

import rrplane
from rrplane.paper import presets
from rrplane.plot import plot_optimal

arm = presets.paper_arm()
platform = rrplane.Platform.rotating(1.0)
res = rrplane.optimize_motion(arm, platform, A1=1.0, A2=2.0, duration=1.0, objective="peak")
print(res.table())
print(f"{100 * res.improvement:.1f} % below the best textbook profile ({res.best_textbook})")

fig = plot_optimal(res)

# %%
# The optimal law is a motion like any other: fed forward on the same arm, the simulated arm
# follows it.
t = np.linspace(0.0, 1.0, 101)
sim = rrplane.simulate(arm, platform, rrplane.Feedforward(res.law), t, rtol=1e-10, atol=1e-12)
print(f"largest angle error of the feedforward simulation: "
      f"{np.max(np.abs(sim.phi2 - res.law.states(t).phi2)):.2e} rad")
