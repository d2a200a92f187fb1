"""
The paper's torques and their terms
===================================

The paper's numerical application (its section 3): two homogeneous bars of 1 m and 1 kg follow
the cycloidal law with A1 = 1 rad, A2 = 2 rad over one second, on the fixed platform, on
platforms turning at 0.5, 1 and 2 rad/s, and on a station at 400 km. The first figure is the
paper's Fig. 7 (the motor torques); the second splits the torques on the 1 rad/s platform into
the physical effects of the platform-frame formulation (docs/theory.md §7.4).
"""

# %%
# The torques on every platform of the paper. ``rrplane.presets`` holds the paper's
# parameters; the results are keyed by a label, one line each.
import numpy as np

import rrplane
import rrplane.plot as rp
from rrplane.paper.presets import paper_arm, paper_law, paper_platforms, paper_times

arm = paper_arm()
law = paper_law()
t = paper_times(law, 401)  # s

results = {}
for kind, platform in paper_platforms():
    label = kind if kind != "rotating" else f"omega = {float(platform.omega):g} rad/s"
    results[label] = rrplane.inverse_dynamics(arm, platform, law, t)

for label, r in results.items():
    print(f"{label:>18}: max |M1| = {np.max(np.abs(r.M1)):.4f} N m, "
          f"max |M2| = {np.max(np.abs(r.M2)):.4f} N m")

fig = rp.plot_torques(results, title="The paper's arm and law: motor torques")

# %%
# The same torques on the 1 rad/s platform from the platform-frame formulation, split into
# the relative, transport, Coriolis, Euler, origin and field contributions. They add up to
# the total (and the total equals the inertial-frame torque, to rounding).
p = rrplane.inverse_dynamics(arm, rrplane.Platform.rotating(1.0), law, t, frame="platform")
assert p.terms is not None
total = sum(term.M1 for term in p.terms.values())
print("largest |sum of terms - M1|:", float(np.max(np.abs(total - p.M1))), "N m")
print("agreement of the two formulations:",
      rrplane.equivalence(arm, rrplane.Platform.rotating(1.0), law, t).max_rel)

fig = rp.plot_torques(p, terms=True, title="Terms of the torques on a platform at 1 rad/s")
