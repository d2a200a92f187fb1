"""
The arm in motion
=================

The paper's move on a platform turning at 1 rad/s, seen twice: from the platform (its axes
fixed on the page, the arm moving on them) and from the inertial frame (the platform's axes
turning, so the arm's path is the move plus the rotation). The motor torques run alongside.
:func:`rrplane.plot.animate` writes the same animation to a GIF or an MP4;
:func:`rrplane.plot.arm_animation` returns it for a notebook or this page.
"""

# %%
import numpy as np

import rrplane
import rrplane.plot as rp

arm = rrplane.Arm(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
law = rrplane.Cycloidal(A1=1.0, A2=2.0, omega0=2 * np.pi)
t = np.linspace(0.0, law.period, 201)
platform = rrplane.Platform.rotating(1.0)

# %%
# Seen from the platform.
platform_view = rp.arm_animation(arm, platform, law, t, axes="platform", torques=True,
                                 frames=25, fps=8, title="Platform frame, 1 rad/s")

# %%
# Seen from the inertial frame: the platform turns by 1 rad over the move.
inertial_view = rp.arm_animation(arm, platform, law, t, axes="inertial", torques=True,
                                 frames=25, fps=8, title="Inertial frame, 1 rad/s")
