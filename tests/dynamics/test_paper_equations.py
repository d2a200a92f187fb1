"""rrplane.inverse_dynamics against the paper's printed systems (tests/oracles/paper.py).

The paper (Petre, Stroe, Craifaleanu, INCAS Bulletin 11(4), 2019), its symbols and the errata of
docs/theory.md §11 applied to them are stated once, in the oracle's docstring.

Tolerance rule (as in test_symbolic_oracle.py): for every sample and both torques,
    |M_rrplane - M_paper| <= REL_TOL * max(|M_paper|, S),  REL_TOL = 1e-12,
S = the largest |M1| or |M2| of the paper's formula on the sample set: one arm with one motion
(a period of the motion law (1)-(2), or 60 random states).  Never loosen it to make a failure
pass.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest

import rrplane
from oracles.constants import FRAMES, STATION_ALTITUDE
from oracles.constants import PAPER_REL_TOL as REL_TOL
from oracles.paper import (
    PaperArm,
    States,
    Torques,
    coriolis_forces,
    eq6_fixed,
    eq11_rotating_inertial,
    eq20_rotating_platform,
    eq28_station_inertial,
    eq33_station_platform,
    field_forces,
    motion_law,
    origin_forces,
    relative_lhs,
    transport_forces,
)
from oracles.samples import max_rel_pairs as _max_rel

OMEGA_ROTATING: float = 0.5
"""Rate of the rotating platform of section 2.2 (rad/s)."""


# --------------------------------------------------------------------------------------------------
# Cases.
# --------------------------------------------------------------------------------------------------

ARMS = (
    PaperArm(1.0, 0.8, 10.0, 8.0),
    PaperArm(0.6, 1.4, 2.5, 4.0),
    PaperArm(1.7, 0.35, 6.0, 0.75),
)
"""A paper-like arm and two others, all with homogeneous bars."""

CYCLOIDS = ((math.pi / 2, math.pi / 3, 2 * math.pi / 10.0), (-2.0, 3.5, 2 * math.pi / 4.0))
"""(A1, A2, omega0) of the motion law (1)-(2)."""


@dataclass(frozen=True)
class Sample:
    """One arm with its states, given to rrplane either as a motion law or as explicit states."""

    arm: PaperArm
    states: States
    t: np.ndarray
    motion: rrplane.Cycloidal | rrplane.JointStates


def _samples() -> list[Sample]:
    """The cycloidal motions of (1)-(2) over one period, and random states, for every arm."""
    out = []
    rng = np.random.default_rng(20191204)
    for arm in ARMS:
        for a1, a2, omega0 in CYCLOIDS:
            t = np.linspace(0.0, 2 * math.pi / omega0, 101)
            out.append(
                Sample(arm, motion_law(a1, a2, omega0, t), t, rrplane.Cycloidal(a1, a2, omega0))
            )
        n = 60
        s = States(
            rng.uniform(-math.pi, math.pi, n),
            rng.uniform(-math.pi, math.pi, n),
            rng.uniform(-3.0, 3.0, n),
            rng.uniform(-3.0, 3.0, n),
            rng.uniform(-10.0, 10.0, n),
            rng.uniform(-10.0, 10.0, n),
        )
        out.append(Sample(arm, s, np.linspace(0.0, 1.0, n), s.rrplane()))
    return out


SAMPLES = _samples()


def _compare(
    platform: rrplane.Platform,
    frame: str,
    paper: Callable[[PaperArm, States], Torques],
    label: str,
) -> float:
    """Largest relative difference (the rule) of rrplane's torques and ``paper(arm, states)``."""
    worst = 0.0
    for smp in SAMPLES:
        res = rrplane.inverse_dynamics(smp.arm.rrplane(), platform, smp.motion, smp.t, frame=frame)
        m1, m2 = paper(smp.arm, smp.states)
        worst = max(worst, _max_rel([(res.M1, m1), (res.M2, m2)]))
    print(f"{label}/{frame}: max rel diff {worst:.3e}")
    return worst


def _station() -> tuple[rrplane.Platform, float, float, float]:
    """The station at 400 km and its W, R, g_h (the platform's own floats)."""
    plat = rrplane.Platform.station(STATION_ALTITUDE)
    return plat, float(plat.omega), float(plat.radius), -float(plat.gravity[0])


def _systems() -> dict[str, tuple[rrplane.Platform, Callable[[PaperArm, States], Torques]]]:
    """The paper's printed systems by label, each with the rrplane platform it is."""
    rotating = rrplane.Platform.rotating(OMEGA_ROTATING)
    station, omega, radius, g_h = _station()
    return {
        "(6) fixed": (rrplane.Platform.fixed(), eq6_fixed),
        "(11) rotating": (rotating, lambda a, s: eq11_rotating_inertial(a, s, OMEGA_ROTATING)),
        "(20) rotating": (rotating, lambda a, s: eq20_rotating_platform(a, s, OMEGA_ROTATING)),
        "(28) station": (station, lambda a, s: eq28_station_inertial(a, s, omega, radius, g_h)),
        "(33) station": (station, lambda a, s: eq33_station_platform(a, s, omega, radius, g_h)),
    }


SYSTEMS = _systems()


# --------------------------------------------------------------------------------------------------
# Tests.
# --------------------------------------------------------------------------------------------------


def test_motion_law_matches_eqs_1_2() -> None:
    """rrplane.Cycloidal gives the states of (1)-(2).

    Each bar turns from 0 to A_i over T = 2 pi / w0, at rest at both ends.
    """
    for a1, a2, omega0 in CYCLOIDS:
        motion = rrplane.Cycloidal(a1, a2, omega0)
        period = float(motion.period)
        assert period == pytest.approx(2 * math.pi / omega0, rel=1e-15)
        t = np.linspace(0.0, period, 101)
        ref = motion_law(a1, a2, omega0, t)
        got = motion.states(t)
        for name in ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2"):
            r = getattr(ref, name)
            scale = float(np.max(np.abs(r)))
            assert np.max(np.abs(getattr(got, name) - r)) <= 1e-13 * scale, name
        np.testing.assert_allclose([ref.phi1[-1], ref.phi2[-1]], [a1, a2], rtol=1e-14)
        np.testing.assert_allclose(ref.dphi1[[0, -1]], 0.0, atol=1e-14)


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("label", list(SYSTEMS))
def test_printed_system_is_rrplanes_platform(label: str, frame: str) -> None:
    """(6) is rrplane's fixed platform, (11) and (20) its rotating platform, (28) and (33), with
    the corrected D2, its station."""
    plat, paper = SYSTEMS[label]
    assert _compare(plat, frame, paper, label) <= REL_TOL


def test_the_papers_two_methods_agree() -> None:
    """(11) = (20) and (28) = (33): "the two methods lead to identical results"."""
    _, omega, radius, g_h = _station()
    for smp in SAMPLES:
        a, s = smp.arm, smp.states
        inertial = eq11_rotating_inertial(a, s, OMEGA_ROTATING)
        platform = eq20_rotating_platform(a, s, OMEGA_ROTATING)
        assert _max_rel(list(zip(platform, inertial))) <= REL_TOL
        inertial = eq28_station_inertial(a, s, omega, radius, g_h)
        platform = eq33_station_platform(a, s, omega, radius, g_h)
        assert _max_rel(list(zip(platform, inertial))) <= REL_TOL


def test_platform_frame_terms_are_the_papers_forces() -> None:
    """rrplane's platform-frame terms are the paper's forces (16)-(19), (24)-(27), (31)-(32).

    A generalized force F_k on the right-hand side contributes -F_k to Q_k: -(F_1 + F_2) to M1,
    -F_2 to M2.  S is the largest |M| or |term| of the paper on the sample set.
    """
    plat, omega, radius, g_h = _station()
    worst = 0.0
    for smp in SAMPLES:
        pairs = []
        a, s = smp.arm, smp.states
        res = rrplane.inverse_dynamics(a.rrplane(), plat, smp.motion, smp.t, frame="platform")
        lhs = relative_lhs(a, s)
        paper = {
            "relative": (-lhs[0], -lhs[1]),  # the left-hand side, as a force -lhs
            "transport": transport_forces(a, s, omega),
            "coriolis": coriolis_forces(a, s, omega),
            "euler": (np.zeros_like(s.phi1), np.zeros_like(s.phi1)),
            "origin": origin_forces(a, s, omega, radius),
            "gravity": field_forces(a, s, g_h),
        }
        for name, (f1, f2) in paper.items():
            pairs += [(res.terms[name].M1, -(f1 + f2)), (res.terms[name].M2, -f2)]
        worst = max(worst, _max_rel(pairs))
    print(f"terms (33) station: max rel diff {worst:.3e}")
    assert worst <= REL_TOL


def test_printed_d2_breaks_the_reduction_of_28_to_11() -> None:
    """Erratum 1: with the printed D2 = m2 g_h l2 of (27), (28) no longer reduces to (11).

    The station's O and G terms cancel (weightlessness, g_h = W^2 R) only with D2 = m2 g_h l2/2;
    with the printed D2 the station torques differ from the rotating platform's by
    (m2 g_h l2 / 2) sin(phi2) in both M1 and M2, far beyond rounding.
    """
    plat, omega, radius, g_h = _station()
    rotating = rrplane.Platform.rotating(omega)
    worst_corrected, least_printed, worst_core = 0.0, math.inf, 0.0
    for smp in SAMPLES:
        a, s = smp.arm, smp.states
        rot = eq11_rotating_inertial(a, s, omega)
        good = eq28_station_inertial(a, s, omega, radius, g_h)
        bad = eq28_station_inertial(a, s, omega, radius, g_h, printed=True)
        worst_corrected = max(worst_corrected, _max_rel(list(zip(good, rot))))
        least_printed = min(least_printed, _max_rel(list(zip(bad, rot))))
        # The printed D2 is off by exactly the extra half, in both torques (M1 = Q1 + Q2).
        missing_half = a.m2 * g_h * a.l2 / 2 * np.sin(s.phi2)
        excess = [(rot[0] - bad[0], missing_half), (rot[1] - bad[1], missing_half)]
        assert _max_rel(excess) <= REL_TOL
        # rrplane follows the corrected form: its station torques are the rotating ones.
        st = rrplane.inverse_dynamics(a.rrplane(), plat, smp.motion, smp.t)
        ro = rrplane.inverse_dynamics(a.rrplane(), rotating, smp.motion, smp.t)
        worst_core = max(worst_core, _max_rel([(st.M1, ro.M1), (st.M2, ro.M2)]))
    print(
        f"(28)->(11): corrected D2 {worst_corrected:.3e}, printed D2 at least {least_printed:.3e}"
        f", rrplane station vs rotating {worst_core:.3e}"
    )
    assert worst_corrected <= REL_TOL
    assert least_printed > 1e-2
    assert worst_core <= REL_TOL
