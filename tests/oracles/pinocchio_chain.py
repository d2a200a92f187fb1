"""Independent Pinocchio oracle for the motor torques of the RR arm on a moving platform.

The arm is modelled as a serial chain of three revolute-Z joints in Pinocchio:

* joint ``platform`` at the inertial origin (the platform's rotation axis): its angle is the
  platform angle ``theta``, its velocity ``W`` and acceleration ``W'`` are prescribed;
* a fixed placement translating by ``R`` along the platform's x axis leads to the hinge O;
* joint ``O`` with angle ``q1 = phi1`` (the paper's angles are absolute, measured from the
  platform's x axis, so the angle of OA relative to the platform is phi1 itself), carrying bar
  OA (mass ``m1``, centre of mass ``c1`` along the bar, inertia ``J1`` about the centre, axis z);
* joint ``A`` at ``l1`` along OA with the relative angle ``q2 = phi2 - phi1``, carrying bar AB
  (``m2``, ``c2``, ``J2``) and optionally a point payload at B (``l2`` along AB).

Pinocchio's RNEA gives the joint torques for the coordinates ``(theta, q1, q2)``. Those of the
joints O and A are exactly the spec's motor torques M1 (platform on OA at O) and M2 (OA on AB at
A), because the spec's virtual work ``(M1 - M2) dphi1 + M2 dphi2`` equals ``M1 dq1 + M2 dq2``.

The field ``g = (gx, gy)`` is fixed in the platform frame, while Pinocchio's ``model.gravity`` is
an inertial vector: it is set at each sample to ``Rot_z(theta) (gx, gy, 0)``. RNEA is
instantaneous, so setting it per sample is exact.

Nothing here uses rrplane or the spec's closed forms: the chain is built from first principles
and checked by hand calculations in ``tests/dynamics/test_pinocchio.py``. For the station the
chain is Earth-centred (lever arms of about 7e6 m) and RNEA cancels terms of size m v^2 (v = W R,
the orbital speed), which leaves an absolute error of about eps m v^2: some 5e-10 of the torques at
400 km.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from oracles.constants import EARTH_RADIUS, EPS, MU_EARTH, STATION_ERROR_FACTOR

ArrayLike = npt.ArrayLike
FloatArray = npt.NDArray[np.float64]

# Moment of inertia of a bar about its own axis, relative to J: it never enters planar motion,
# but keeps the 3x3 inertia physically valid (Ixx + Iyy >= Izz and so on).
_AXIAL_FRACTION: float = 1e-3


@dataclass(frozen=True)
class StationPlatform:
    """Platform parameters of a station on a circular orbit, field of the paper's section 2.3."""

    omega: float
    """Orbital rate sqrt(mu / R^3) (rad/s)."""
    radius: float
    """Orbit radius R = earth_radius + altitude (m)."""
    gx: float
    """Platform-frame field component along x1 (radial, outward): -mu / R^2 (m/s^2)."""
    gy: float
    """Platform-frame field component along y1: 0."""


def station_platform(
    altitude: float, *, mu: float = MU_EARTH, earth_radius: float = EARTH_RADIUS
) -> StationPlatform:
    """Return the station's platform parameters at ``altitude`` metres above ``earth_radius``.

    The hinge O lies on the platform's x1 axis, which points away from the Earth's centre, so the
    uniform field toward the centre is ``(-mu / R^2, 0)``; the platform turns at
    ``sqrt(mu / R^3)``.
    """
    radius = earth_radius + altitude
    return StationPlatform(
        omega=math.sqrt(mu / radius**3), radius=radius, gx=-mu / radius**2, gy=0.0
    )


def station_allowance(omega: float, radius: float, mass: float) -> float:
    """Absolute error (N m) Pinocchio's Earth-centred kinematics may add on a station:
    ``c eps v^2 m``, v = W R the orbital speed, m the arm's whole mass, c =
    STATION_ERROR_FACTOR (derivation and measured figures: ``tests/dynamics/test_pinocchio.py``)."""
    return STATION_ERROR_FACTOR * EPS * (omega * radius) ** 2 * mass


def _bar_inertia(mass: float, centre: float, inertia_z: float) -> pin.Inertia:
    """Spatial inertia of a bar along its body x axis: centre at ``centre``, ``inertia_z`` about
    its centre (axis z)."""
    rotational = np.diag([_AXIAL_FRACTION * inertia_z, inertia_z, inertia_z])
    return pin.Inertia(float(mass), np.array([float(centre), 0.0, 0.0]), rotational)


def _translation_x(distance: float) -> pin.SE3:
    """Placement translating by ``distance`` along the parent frame's x axis (no rotation)."""
    return pin.SE3(np.eye(3), np.array([float(distance), 0.0, 0.0]))


def build_model(
    l1: float,
    l2: float,
    m1: float,
    m2: float,
    c1: float,
    c2: float,
    J1: float,
    J2: float,
    radius: float,
    payload: float = 0.0,
    platform_mass: float = 0.0,
) -> pin.Model:
    """Build the three-joint Pinocchio chain (platform, O, A) for one parameter set.

    Joint indices: 1 = platform (theta), 2 = O (q1 = phi1), 3 = A (q2 = phi2 - phi1); index 0 is
    Pinocchio's universe. ``payload`` is a point mass at B (``l2`` along AB). The platform body
    has mass ``platform_mass`` (zero by default; its torque is not used).
    """
    model = pin.Model()
    model.name = "rr_arm_on_platform"
    j_platform = model.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "platform")
    if platform_mass > 0.0:
        model.appendBodyToJoint(
            j_platform,
            pin.Inertia(float(platform_mass), np.zeros(3), np.eye(3) * platform_mass),
            pin.SE3.Identity(),
        )
    j_o = model.addJoint(j_platform, pin.JointModelRZ(), _translation_x(radius), "O")
    model.appendBodyToJoint(j_o, _bar_inertia(m1, c1, J1), pin.SE3.Identity())
    j_a = model.addJoint(j_o, pin.JointModelRZ(), _translation_x(l1), "A")
    model.appendBodyToJoint(j_a, _bar_inertia(m2, c2, J2), pin.SE3.Identity())
    if payload != 0.0:
        model.appendBodyToJoint(
            j_a,
            pin.Inertia(float(payload), np.array([float(l2), 0.0, 0.0]), np.zeros((3, 3))),
            pin.SE3.Identity(),
        )
    return model


def _rz(angle: float) -> np.ndarray:
    """Rotation matrix about z by ``angle``."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pinocchio_torques(
    l1: ArrayLike,
    l2: ArrayLike,
    m1: ArrayLike,
    m2: ArrayLike,
    c1: ArrayLike | None,
    c2: ArrayLike | None,
    J1: ArrayLike | None,
    J2: ArrayLike | None,
    omega: ArrayLike,
    omega_dot: ArrayLike,
    radius: ArrayLike,
    gx: ArrayLike,
    gy: ArrayLike,
    theta: ArrayLike,
    phi1: ArrayLike,
    phi2: ArrayLike,
    dphi1: ArrayLike,
    dphi2: ArrayLike,
    ddphi1: ArrayLike,
    ddphi2: ArrayLike,
    payload: ArrayLike = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """Motor torques ``(M1, M2)`` from Pinocchio's RNEA, broadcast over all arguments.

    ``c_i = None`` means ``l_i / 2`` and ``J_i = None`` means ``m_i l_i^2 / 12`` (homogeneous
    bar). ``omega`` and ``omega_dot`` are the platform rate W and its derivative W' at the
    sample, ``theta`` the platform angle (the field ``(gx, gy)`` is fixed in the platform frame,
    so only its inertial direction depends on theta). Angles are the paper's absolute angles
    phi_i from the platform's x axis; rates and accelerations are relative to the platform.
    ``payload`` is a point mass at B. Returns two arrays of the broadcast shape. Each sample is
    one Python-level RNEA call; models are cached per distinct parameter set.
    """
    l1a, l2a, m1a, m2a = (np.asarray(x, dtype=float) for x in (l1, l2, m1, m2))
    c1a = l1a / 2.0 if c1 is None else np.asarray(c1, dtype=float)
    c2a = l2a / 2.0 if c2 is None else np.asarray(c2, dtype=float)
    j1a = m1a * l1a**2 / 12.0 if J1 is None else np.asarray(J1, dtype=float)
    j2a = m2a * l2a**2 / 12.0 if J2 is None else np.asarray(J2, dtype=float)
    others = (omega, omega_dot, radius, gx, gy, theta, phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)
    arrays = np.broadcast_arrays(
        l1a,
        l2a,
        m1a,
        m2a,
        c1a,
        c2a,
        j1a,
        j2a,
        np.asarray(payload, dtype=float),
        *(np.asarray(x, dtype=float) for x in others),
    )
    shape = arrays[0].shape
    # Rows: 0-8 the parameters (l1, l2, m1, m2, c1, c2, J1, J2, payload), 9-11 the platform state
    # (W, W', R), 12-13 the field, 14 theta, 15-20 the joint states.
    table = np.stack([a.ravel() for a in arrays])
    out = np.empty((2, table.shape[1]))
    cache: dict[tuple[float, ...], tuple[pin.Model, pin.Data]] = {}
    for k in range(table.shape[1]):
        col = [float(x) for x in table[:, k]]
        params, (w, wd, r), (gxk, gyk), th = col[:9], col[9:12], col[12:14], col[14]
        p1, p2, dp1, dp2, ddp1, ddp2 = col[15:]
        key = (*params, r)
        if key not in cache:
            model = build_model(*params[:8], r, payload=params[8])
            cache[key] = (model, model.createData())
        model, data = cache[key]
        model.gravity = pin.Motion(_rz(th) @ np.array([gxk, gyk, 0.0]), np.zeros(3))
        q = np.array([th, p1, p2 - p1])
        v = np.array([w, dp1, dp2 - dp1])
        a = np.array([wd, ddp1, ddp2 - ddp1])
        tau = pin.rnea(model, data, q, v, a)
        out[:, k] = tau[1], tau[2]
    return out[0].reshape(shape), out[1].reshape(shape)


def platform_joint_torque(l1: float, l2: float, m1: float, m2: float, c1: float, c2: float,
                          J1: float, J2: float, radius: float, payload: float, w: FloatArray,
                          wd: FloatArray, theta: FloatArray, phi1: FloatArray, phi2: FloatArray,
                          dphi1: FloatArray, dphi2: FloatArray, motor1: FloatArray,
                          motor2: FloatArray) -> FloatArray:
    """The torque of the platform joint (joint 1 of the chain) at the given states, no field.

    The accelerations follow from Pinocchio's own equations of motion with the platform joint's
    acceleration prescribed: ``M a + h = tau`` with ``a0 = W'``, ``tau1 = M1``, ``tau2 = M2``
    (the motors ``motor1``, ``motor2``), solved for ``a1, a2``; then ``tau0 = (M a + h)[0]``.
    """
    model = build_model(l1, l2, m1, m2, c1, c2, J1, J2, radius, payload=payload)
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    out = np.empty(np.size(w))
    for k in range(out.size):
        q = np.array([theta[k], phi1[k], phi2[k] - phi1[k]])
        v = np.array([w[k], dphi1[k], dphi2[k] - dphi1[k]])
        mass = pin.crba(model, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        h = pin.nonLinearEffects(model, data, q, v)
        rhs = np.array([motor1[k], motor2[k]]) - h[1:] - mass[1:, 0] * wd[k]
        a = np.concatenate([[wd[k]], np.linalg.solve(mass[1:, 1:], rhs)])
        out[k] = mass[0] @ a + h[0]
    return out


def pinocchio_points(
    l1: float, l2: float, c1: float, c2: float, radius: float,
    theta: float, w: float, wd: float,
    phi1: float, phi2: float, dphi1: float, dphi2: float, ddphi1: float, ddphi2: float,
) -> dict[str, FloatArray]:
    """Position, velocity and classical acceleration in world axes of the points A, B, C1, C2
    from Pinocchio's forward kinematics of the chain (one sample): ``{name: [x, y, vx, vy, ax,
    ay]}``. A point ``p`` fixed in joint frame i moves with ``v_p = v + w x p`` and accelerates
    with ``a_p = a + dw x p + w x v_p`` (the frame's spatial velocity ``(v, w)`` and spatial
    acceleration ``(a, dw)`` at its origin, in local axes), rotated into world axes by ``oMi``.

    With ``theta = w = wd = radius = 0`` the chain's world frame is the platform frame at O,
    and the result is the motion relative to the platform.
    """
    model = build_model(l1, l2, 1.0, 1.0, c1, c2, 0.1, 0.1, radius)
    data = model.createData()
    q = np.array([theta, phi1, phi2 - phi1])
    v = np.array([w, dphi1, dphi2 - dphi1])
    a = np.array([wd, ddphi1, ddphi2 - ddphi1])
    pin.forwardKinematics(model, data, q, v, a)
    out: dict[str, FloatArray] = {}
    for name, joint, along in (("A", 3, 0.0), ("B", 3, l2), ("C1", 2, c1), ("C2", 3, c2)):
        frame = data.oMi[joint]
        p = np.array([along, 0.0, 0.0])
        vel, acc = data.v[joint], data.a[joint]
        v_p = vel.linear + np.cross(vel.angular, p)
        a_p = acc.linear + np.cross(acc.angular, p) + np.cross(vel.angular, v_p)
        rot = frame.rotation
        pos = frame.translation + rot @ p
        out[name] = np.array([pos[0], pos[1], *(rot @ v_p)[:2], *(rot @ a_p)[:2]])
    return out
