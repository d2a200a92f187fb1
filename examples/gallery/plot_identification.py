"""
Identifying an arm's inertia from measured torques
==================================================

The motor torques are linear in the arm's inertial parameters: ``M = Y pi`` with a regressor
``Y`` that depends only on the motion, the platform and the first bar's length, and four base
parameters ``pi`` (docs/theory.md §17). Torques measured along a move (here simulated, with
noise) give the parameters back by least squares, with their standard errors. The bars' first
moments show in the torques only through a field or the hinge's offset from the axis, so the
arm here works on a turntable with O 2 m from its axis.
"""

# %%
import matplotlib.pyplot as plt
import numpy as np

import rrplane

truth = rrplane.Arm(l1=1.0, l2=0.8, m1=1.2, m2=0.9, payload=0.3)
platform = rrplane.Platform(omega=0.5, radius=2.0)  # hinge 2 m off the axis
law = rrplane.PointToPoint(A1=1.0, A2=-1.5, duration=1.5, profile="poly345")
t = np.linspace(0.0, 1.5, 1501)
clean = rrplane.inverse_dynamics(truth, platform, law, t)
rng = np.random.default_rng(1)
sigma = 0.05  # N m of measurement noise
m1 = clean.M1 + rng.normal(0.0, sigma, t.size)
m2 = clean.M2 + rng.normal(0.0, sigma, t.size)

guess = rrplane.Arm(l1=1.0, l2=0.8, m1=1.0, m2=1.0)  # only l1 enters the regressor
fit = rrplane.identify(guess, platform, law, t, m1, m2)
true_pi = rrplane.base_parameters(truth)
for name, est, err, ref in zip(fit.names, fit.params, fit.std, true_pi):
    print(f"{name:4s} estimated {est:.4f} +- {err:.4f}, true {ref:.4f}")

# %%
# The identified model's torques against the noisy measurements.
Y = rrplane.regressor(guess, platform, law, t)
fitted = Y.torques(fit.params)
fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
ax.plot(t, m1, ".", ms=1.5, color="0.6", label="measured M1")
ax.plot(t, fitted[0], color="C0", label="identified model, M1")
ax.plot(t, m2, ".", ms=1.5, color="0.8", label="measured M2")
ax.plot(t, fitted[1], color="C1", label="identified model, M2")
ax.set_xlabel("t (s)")
ax.set_ylabel("torque (N m)")
ax.legend(fontsize=8)
