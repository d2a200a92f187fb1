"""Independent Pinocchio oracle for the arm on a free platform (docs/theory.md §13).

The chain of :mod:`oracles.pinocchio_chain` (platform joint on the axis, O at ``R``, A at
``l1``), with a platform body of inertia ``Ip`` about the axis (its centre of mass on the axis)
and nothing prescribed: Pinocchio's articulated-body algorithm (ABA) gives the accelerations of
the three joints under the torques ``(tau, M1, M2)`` (the joints of O and A are the motors,
see that module), and SciPy's DOP853 integrates them. The field is inertial here, as the spec
states for a free platform: ``model.gravity = (gx0, gy0, 0)`` once, for the whole motion.

The chain's coordinates are ``(theta, phi1, phi2 - phi1)``. Nothing here uses rrplane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin
from scipy.integrate import solve_ivp

from oracles.pinocchio_chain import build_model

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class FreeArm:
    """One design: the arm, the free platform and constant drive torques."""

    l1: float
    l2: float
    m1: float
    m2: float
    c1: float
    c2: float
    J1: float
    J2: float
    payload: float
    radius: float
    inertia: float
    gravity: tuple[float, float] = (0.0, 0.0)


def free_model(a: FreeArm) -> tuple[pin.Model, pin.Data]:
    """The chain with the platform body of inertia ``a.inertia`` and an inertial field."""
    model = build_model(a.l1, a.l2, a.m1, a.m2, a.c1, a.c2, a.J1, a.J2, a.radius, a.payload)
    body = pin.Inertia(1.0, np.zeros(3), np.diag([a.inertia, a.inertia, a.inertia]))
    model.appendBodyToJoint(1, body, pin.SE3.Identity())
    model.gravity = pin.Motion(np.array([a.gravity[0], a.gravity[1], 0.0]), np.zeros(3))
    return model, model.createData()


def to_chain(theta: float, phi: tuple[float, float], w: float,
             dphi: tuple[float, float]) -> tuple[FloatArray, FloatArray]:
    """Spec state -> the chain's ``(q, v)``."""
    return (np.array([theta, phi[0], phi[1] - phi[0]]),
            np.array([w, dphi[0], dphi[1] - dphi[0]]))


def simulate_free(a: FreeArm, torques: tuple[float, float, float], t: FloatArray,
                  phi0: tuple[float, float], w0: float, dphi0: tuple[float, float],
                  rtol: float = 1e-13, atol: float = 1e-13) -> dict[str, FloatArray]:
    """ABA integrated by DOP853 under constant ``(tau, M1, M2)``: the spec's series
    ``theta, phi1, phi2, omega, dphi1, dphi2`` at ``t`` (theta = 0 at ``t[0]``)."""
    model, data = free_model(a)
    tau = np.array(torques, dtype=float)

    def rhs(_t: float, y: FloatArray) -> FloatArray:
        q, v = y[:3], y[3:]
        return np.concatenate([v, pin.aba(model, data, q, v, tau)])

    q0, v0 = to_chain(0.0, phi0, w0, dphi0)
    sol = solve_ivp(rhs, (t[0], t[-1]), np.concatenate([q0, v0]), method="DOP853",
                    t_eval=t, rtol=rtol, atol=atol)
    assert sol.success, sol.message
    q, v = sol.y[:3], sol.y[3:]
    return {"theta": q[0], "phi1": q[1], "phi2": q[1] + q[2], "omega": v[0], "dphi1": v[1],
            "dphi2": v[1] + v[2]}


def momentum_energy(a: FreeArm, theta: float, phi: tuple[float, float], w: float,
                    dphi: tuple[float, float]) -> tuple[float, float]:
    """The total angular momentum about the axis (the platform row of Pinocchio's mass matrix
    times the velocities: the platform joint's generalized momentum) and the total energy
    (kinetic plus Pinocchio's potential of the inertial field)."""
    model, data = free_model(a)
    q, v = to_chain(theta, phi, w, dphi)
    mass = pin.crba(model, data, q)
    mass = np.triu(mass) + np.triu(mass, 1).T
    momentum = float(mass[0] @ v)
    kinetic = 0.5 * float(v @ mass @ v)
    potential = float(pin.computePotentialEnergy(model, data, q))
    return momentum, kinetic + potential
