"""
Loads on the platform
=====================

What the arm does to its base: the force at the hinge O, the torque about O, and the torque
the platform's drive must supply to hold its rate (docs/theory.md §12). On a turntable the
force is the bars' inertia plus the centripetal pull of the rotation; on a station in orbit
the drive's torque about the Earth's axis is huge because its lever arm is the orbit's radius,
while the force itself is as small as on the ground without gravity.
"""

# %%
import numpy as np

import rrplane
import rrplane.plot as rp

arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
law = rrplane.Cycloidal(A1=1.0, A2=2.0, omega0=2 * np.pi)
t = np.linspace(0.0, law.period, 401)
platforms = {
    "fixed": rrplane.Platform(),
    "rotating 1 rad/s": rrplane.Platform.rotating(1.0),
    "station 400 km": rrplane.Platform.station(altitude=400e3),
}
results = {name: rrplane.inverse_dynamics(arm, p, law, t, frame="platform", loads=True)
           for name, p in platforms.items()}
for name, r in results.items():
    lo = r.loads
    print(f"{name:17s} peak |F| {np.max(lo.F):8.3f} N, peak |Mz| {np.max(np.abs(lo.Mz)):7.3f} "
          f"N m, peak |M0| {np.max(np.abs(lo.M0)):.4g} N m")

fig = rp.plot_loads(results, quantities=("F", "Mz", "M0"), apart=("M0",),
                    title="The arm's loads on its platform")

# %%
# Each physical effect's share of the force on the rotating platform: the terms of the
# platform-frame formulation add up to the total.
lo = results["rotating 1 rad/s"].loads
assert lo.terms is not None
for name, term in lo.terms.items():
    print(f"{name:10s} peak |F| {np.max(np.hypot(term.Fx, term.Fy)):.4f} N")
