"""The paper's printed systems, transcribed in plain numpy in the paper's own symbols.

R. A. Petre, I. Stroe, A. Craifaleanu, "Rotation-Rotation Mechanism moving with Respect to a
Plane", INCAS Bulletin 11(4), 2019.  Homogeneous bars, the paper's symbols:

    A11 = (m1/3 + m2) l1^2 (7),  A22 = m2 l2^2 / 3 (8),  A12 = m2 l1 l2 / 2 (9),
    K1 = (m1/2 + m2) l1,  K2 = m2 l2 / 2,  B_i = K_i R (29)-(30),  D_i = K_i g_h (24)-(27),

with the errata of docs/theory.md §11 applied: D2 = m2 g_h l2 / 2 (27), B2 = m2 R l2 / 2
((30) is labelled B1), "A22 phi''_12" reads A22 phi2'' in (6) and (11), angles absolute from the
platform x axis.  Each system gives the generalized forces Q1 = M1 - M2, Q2 = M2 (5).

These are deliberately the paper's formulas as printed (homogeneous bars, its B and D), not the
generalized closed forms of :mod:`oracles.closed_form`: the tests check rrplane against both.
Shares no code with rrplane: ``rrplane()`` methods build an ``rrplane.Arm`` or
``rrplane.JointStates`` only to hand the same inputs to the code under test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import rrplane
from oracles.motion import law_states

Torques = tuple[np.ndarray, np.ndarray]


@dataclass(frozen=True)
class PaperArm:
    """Two homogeneous bars and the paper's coefficients."""

    l1: float
    l2: float
    m1: float
    m2: float

    @property
    def A11(self) -> float:  # noqa: N802 (the paper's symbol)
        """(7)."""
        return (self.m1 / 3 + self.m2) * self.l1**2

    @property
    def A22(self) -> float:  # noqa: N802
        """(8)."""
        return self.m2 * self.l2**2 / 3

    @property
    def A12(self) -> float:  # noqa: N802
        """(9)."""
        return self.m2 * self.l1 * self.l2 / 2

    def B(self, radius: float) -> tuple[float, float]:  # noqa: N802
        """(29)-(30): B1 = (m1/2 + m2) R l1, B2 = m2 R l2 / 2 (erratum 2)."""
        return (self.m1 / 2 + self.m2) * radius * self.l1, self.m2 * radius * self.l2 / 2

    def D(self, g_h: float, *, printed: bool = False) -> tuple[float, float]:  # noqa: N802
        """(24)-(27): D1 = (m1/2 + m2) g_h l1, D2 = m2 g_h l2 / 2.

        ``printed=True`` gives the D2 printed in (27), m2 g_h l2 (erratum 1).
        """
        d2 = self.m2 * g_h * self.l2 if printed else self.m2 * g_h * self.l2 / 2
        return (self.m1 / 2 + self.m2) * g_h * self.l1, d2

    def rrplane(self) -> rrplane.Arm:
        """The same arm for rrplane (homogeneous bars are its default)."""
        return rrplane.Arm(self.l1, self.l2, self.m1, self.m2)


@dataclass(frozen=True)
class States:
    """phi_i, phi_i', phi_i'' (absolute angles from the platform x axis)."""

    phi1: np.ndarray
    phi2: np.ndarray
    dphi1: np.ndarray
    dphi2: np.ndarray
    ddphi1: np.ndarray
    ddphi2: np.ndarray

    def rrplane(self) -> rrplane.JointStates:
        return rrplane.JointStates(
            self.phi1, self.phi2, self.dphi1, self.dphi2, self.ddphi1, self.ddphi2
        )


def motion_law(a1: float, a2: float, omega0: float, t: np.ndarray) -> States:
    """(1)-(2): phi_i = A_i w0/(2 pi) (t - sin(w0 t)/w0), and its derivatives."""
    return States(*law_states(a1, a2, omega0, t))


def _torques(q1: np.ndarray, q2: np.ndarray) -> Torques:
    """(5): Q1 = M1 - M2, Q2 = M2."""
    return q1 + q2, q2


def _trig(s: States) -> tuple[np.ndarray, np.ndarray]:
    """sin and cos of phi2 - phi1."""
    return np.sin(s.phi2 - s.phi1), np.cos(s.phi2 - s.phi1)


def relative_lhs(a: PaperArm, s: States) -> tuple[np.ndarray, np.ndarray]:
    """Left-hand sides of the relative Lagrange equations: the fixed platform's (6), the left
    side of (20) and (33)."""
    sn, cs = _trig(s)
    lhs1 = a.A11 * s.ddphi1 + a.A12 * cs * s.ddphi2 - a.A12 * sn * s.dphi2**2
    lhs2 = a.A12 * cs * s.ddphi1 + a.A22 * s.ddphi2 + a.A12 * sn * s.dphi1**2
    return lhs1, lhs2


def eq6_fixed(a: PaperArm, s: States) -> Torques:
    """(6), fixed platform: the relative equations' left-hand sides.

    M1 - M2 = A11 phi1'' + A12 cos(phi2 - phi1) phi2'' - A12 sin(phi2 - phi1) phi2'^2
    M2      = A12 cos(phi2 - phi1) phi1'' + A22 phi2'' + A12 sin(phi2 - phi1) phi1'^2
    """
    return _torques(*relative_lhs(a, s))


def _eq11_q(a: PaperArm, s: States, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Generalized forces of (11): (6) with the absolute rates theta_i' = phi_i' + W."""
    sn, cs = _trig(s)
    q1 = a.A11 * s.ddphi1 + a.A12 * cs * s.ddphi2 - a.A12 * sn * (s.dphi2 + omega) ** 2
    q2 = a.A12 * cs * s.ddphi1 + a.A22 * s.ddphi2 + a.A12 * sn * (s.dphi1 + omega) ** 2
    return q1, q2


def eq11_rotating_inertial(a: PaperArm, s: States, omega: float) -> Torques:
    """(11), rotating platform, inertial frame.

    M1 - M2 = A11 phi1'' + A12 cos(phi2 - phi1) phi2'' - A12 sin(phi2 - phi1) (phi2' + W)^2
    M2      = A12 cos(phi2 - phi1) phi1'' + A22 phi2'' + A12 sin(phi2 - phi1) (phi1' + W)^2
    """
    return _torques(*_eq11_q(a, s, omega))


def transport_forces(a: PaperArm, s: States, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """(16): Q^tr_k = dE_c/dphi_k, E_c = W^2 J_O / 2: (+A12 W^2 s, -A12 W^2 s)."""
    sn, _ = _trig(s)
    return a.A12 * omega**2 * sn, -a.A12 * omega**2 * sn


def coriolis_forces(a: PaperArm, s: States, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """(17)-(19): Q^C = (+2 A12 W phi2' s, -2 A12 W phi1' s)."""
    sn, _ = _trig(s)
    return 2 * a.A12 * omega * s.dphi2 * sn, -2 * a.A12 * omega * s.dphi1 * sn


def origin_forces(
    a: PaperArm, s: States, omega: float, radius: float
) -> tuple[np.ndarray, np.ndarray]:
    """(31)-(32): the inertial force of O's acceleration -W^2 R i1: (-B1 W^2 sin phi1, ...)."""
    b1, b2 = a.B(radius)
    return -b1 * omega**2 * np.sin(s.phi1), -b2 * omega**2 * np.sin(s.phi2)


def field_forces(
    a: PaperArm, s: States, g_h: float, *, printed: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(24)-(27): the uniform field toward the Earth, (+D1 sin phi1, +D2 sin phi2)."""
    d1, d2 = a.D(g_h, printed=printed)
    return d1 * np.sin(s.phi1), d2 * np.sin(s.phi2)


def eq20_rotating_platform(a: PaperArm, s: States, omega: float) -> Torques:
    """(20), rotating platform, platform frame: relative equations + transport + Coriolis.

    A11 phi1'' + A12 c phi2'' - A12 s phi2'^2 = (M1 - M2) + Q1^tr + Q1^C
    A12 c phi1'' + A22 phi2'' + A12 s phi1'^2 = M2 + Q2^tr + Q2^C
    """
    lhs = relative_lhs(a, s)
    tr = transport_forces(a, s, omega)
    co = coriolis_forces(a, s, omega)
    return _torques(lhs[0] - tr[0] - co[0], lhs[1] - tr[1] - co[1])


def eq28_station_inertial(
    a: PaperArm, s: States, omega: float, radius: float, g_h: float, *, printed: bool = False
) -> Torques:
    """(28), space station, inertial frame: (11) plus the orbit of O and the field.

    M1 - M2 = (11)_1 + B1 W^2 sin(phi1) - D1 sin(phi1)
    M2      = (11)_2 + B2 W^2 sin(phi2) - D2 sin(phi2)
    """
    q1, q2 = _eq11_q(a, s, omega)
    b1, b2 = a.B(radius)
    d1, d2 = a.D(g_h, printed=printed)
    q1 = q1 + b1 * omega**2 * np.sin(s.phi1) - d1 * np.sin(s.phi1)
    q2 = q2 + b2 * omega**2 * np.sin(s.phi2) - d2 * np.sin(s.phi2)
    return _torques(q1, q2)


def eq33_station_platform(
    a: PaperArm, s: States, omega: float, radius: float, g_h: float
) -> Torques:
    """(33), space station, platform frame: (20) plus origin (31)-(32) and field (24)-(27).

    A11 phi1'' + A12 c phi2'' - A12 s phi2'^2 = (M1 - M2) + Q1^tr + Q1^C + Q1^O + Q1^G
    A12 c phi1'' + A22 phi2'' + A12 s phi1'^2 = M2 + Q2^tr + Q2^C + Q2^O + Q2^G
    """
    lhs = relative_lhs(a, s)
    forces = (
        transport_forces(a, s, omega),
        coriolis_forces(a, s, omega),
        origin_forces(a, s, omega, radius),
        field_forces(a, s, g_h),
    )
    q1 = lhs[0] - sum(f[0] for f in forces)
    q2 = lhs[1] - sum(f[1] for f in forces)
    return _torques(q1, q2)
