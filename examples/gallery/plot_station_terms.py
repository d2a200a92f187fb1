"""
The terms on a space station
============================

On a station in a circular orbit at 400 km, the platform turns at the orbital rate and the
hinge O is in free fall: the acceleration of the origin and the field nearly cancel
(docs/theory.md §7.6). Each of the two terms is as large as the torque, their sum a millionth
of it. With ``field="central"`` the exact central field acts on every element of the bars,
and the gravity gradient the paper neglects appears as its own term (docs/theory.md §8).
"""

# %%
import numpy as np

import rrplane
import rrplane.plot as rp

arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
law = rrplane.Cycloidal(A1=1.0, A2=2.0, omega0=2 * np.pi)
t = np.linspace(0.0, law.period, 401)

station = rrplane.Platform.station(altitude=400e3)
print(f"orbital rate {float(station.omega):.4e} rad/s, "
      f"field {-float(station.gravity[0]):.4f} m/s^2 toward the Earth")

r = rrplane.inverse_dynamics(arm, station, law, t, frame="platform")
assert r.terms is not None
origin, field = r.terms["origin"].M1, r.terms["gravity"].M1
print(f"max |origin| = {np.max(np.abs(origin)):.4f} N m, max |field| = "
      f"{np.max(np.abs(field)):.4f} N m, max |origin + field| = "
      f"{np.max(np.abs(origin + field)):.3e} N m")

fig = rp.plot_torques(r, terms=True, title="Station at 400 km: terms of the motor torques")

# %%
# The central field: the gradient's contribution, compared with the torque.
central = rrplane.Platform.station(altitude=400e3, field="central")
c = rrplane.inverse_dynamics(arm, central, law, t, frame="platform")
assert c.terms is not None
gradient = c.terms["central_field"]
print(f"max |gradient term| / max |M1| = "
      f"{np.max(np.abs(gradient.M1)) / np.max(np.abs(c.M1)):.3e}")

import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(7, 3), constrained_layout=True)
ax.plot(t, gradient.M1, label="M1")
ax.plot(t, gradient.M2, label="M2")
ax.set_xlabel("t (s)")
ax.set_ylabel("gravity-gradient term (N m)")
ax.set_title("The gravity gradient's contribution at 400 km")
ax.legend()
