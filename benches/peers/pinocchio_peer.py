"""The Pinocchio peer: the arm as a chain of revolute-Z joints, given the law's joint states
(RNEA per sample from Python, or batched with ``rneaInParallel``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from peers.cases import LAW, FloatArray, Plat
from peers.numpy_peer import numpy_law


def pinocchio_model(p: Plat) -> Any:
    """The arm as a Pinocchio chain of revolute-Z joints: platform (at the rotation axis), O (at
    ``radius`` along the platform's x axis), A (at l1 = 1 along OA); unit homogeneous bars.

    The field is fixed in the platform frame; with the platform's angle held at 0 (the torques
    do not depend on it, the field turning with the platform) it is the inertial ``model.gravity``.
    """
    import pinocchio as pin

    def bar(mass: float, length: float) -> Any:
        jz = mass * length**2 / 12.0
        return pin.Inertia(mass, np.array([length / 2, 0.0, 0.0]), np.diag([1e-3 * jz, jz, jz]))

    def along_x(d: float) -> Any:
        return pin.SE3(np.eye(3), np.array([d, 0.0, 0.0]))

    model = pin.Model()
    j0 = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "platform")
    j1 = model.addJoint(j0, pin.JointModelRZ(), along_x(p.radius), "O")
    model.appendBodyToJoint(j1, bar(1.0, 1.0), pin.SE3.Identity())
    j2 = model.addJoint(j1, pin.JointModelRZ(), along_x(1.0), "A")
    model.appendBodyToJoint(j2, bar(1.0, 1.0), pin.SE3.Identity())
    model.gravity = pin.Motion(np.array([p.gx, p.gy, 0.0]), np.zeros(3))
    return model


def pinocchio_inputs(p: Plat, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Joint coordinates (platform angle 0, phi1, phi2 - phi1), rates and accelerations of the
    law at ``t``, as (3, n) column-major arrays."""
    phi1, phi2, d1, d2, dd1, dd2 = numpy_law(*LAW, t)
    w = p.omega + p.omega_dot * t
    q = np.asfortranarray(np.stack([np.zeros_like(t), phi1, phi2 - phi1]))
    v = np.asfortranarray(np.stack([w, d1, d2 - d1]))
    a = np.asfortranarray(np.stack([np.full_like(t, p.omega_dot), dd1, dd2 - dd1]))
    return q, v, a
