"""
A sweep map of peak torques
===========================

:func:`rrplane.sweep` evaluates every design of a grid, here the mass of the outer bar ``m2``
against the platform's rate ``omega``, and reduces each design's torques in the Rust core to a
few numbers (peaks, RMS, powers, work; see the sweep page). The result is an
:class:`xarray.Dataset` with one dimension per swept name; the map is its ``M1_peak``.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rrplane
import rrplane.plot as rp

arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
law = rrplane.Cycloidal(A1=1.0, A2=2.0, omega0=2 * np.pi)
t = np.linspace(0.0, law.period, 201)

ds = rrplane.sweep(arm, rrplane.Platform.rotating(1.0), law, t,
                   grid={"m2": np.linspace(0.5, 2.0, 31), "omega": np.linspace(0.0, 2.0, 41)})
print(ds)

peak = ds["M1_peak"]
# At the paper's amplitudes the platform's rate moves the peak far less than the mass does.
change = float((peak.max("omega") / peak.min("omega") - 1.0).max())
print(f"largest change of the peak over the rates, at one mass: {100 * change:.2f} %")
fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
mesh = ax.pcolormesh(ds["omega"], ds["m2"], peak, shading="auto")
fig.colorbar(mesh, ax=ax, label=f"{peak.attrs.get('long_name', 'M1_peak')} (N m)")
ax.set_xlabel("omega (rad/s)")
ax.set_ylabel("m2 (kg)")
ax.set_title("Peak torque of the motor at O")

# %%
# The same dataset as lines, with :func:`rrplane.plot.plot_sweep`: the peak against the rate
# for a few masses.
fig = rp.plot_sweep(ds.sel(m2=[0.5, 1.0, 1.5, 2.0], method="nearest"), x="omega",
                    y=["M1_peak", "M2_peak"], hue="m2")
