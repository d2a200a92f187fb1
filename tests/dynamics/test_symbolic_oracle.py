"""rrplane.inverse_dynamics against the independent SymPy oracle ``rrplane.symbolic``.

The oracle derives the equations of motion from the inertial-frame Lagrangian (no code shared with
the core) and evaluates them with mpmath at 40 digits, so its values are exact to the last bit of
the float inputs.  Its derivation is first checked against the closed forms of the spec
(docs/theory.md §6.3, §7.2, §9.3, written once in tests/oracles/closed_form.py and evaluated
here on SymPy symbols), which checks the spec itself.

Tolerance rule (one case = platform kind x bar kind x frame, N_CONFIGS x N_STATES random samples):
    for every sample and both torques, |M_rrplane - M_oracle| <= REL_TOL * max(|M_oracle|, S),
    S = the largest |M1| or |M2| the oracle gives on that case's sample set, REL_TOL = 1e-12.
Since S >= |M_oracle| this is max |M_rrplane - M_oracle| <= 1e-12 S (a normwise relative error).
The rule is fixed: never loosen it to make a failure pass, find out which side is wrong.
"""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
import sympy as sp

import rrplane
from oracles import closed_form
from oracles.bars import coefficients
from oracles.constants import EARTH_RADIUS as R_EARTH
from oracles.constants import FRAMES, MU_EARTH, STATION_ALTITUDE
from oracles.constants import SYMPY_REL_TOL as REL_TOL
from oracles.samples import max_rel_pairs as _max_rel
from rrplane import symbolic

N_CONFIGS: int = 4
"""Random (arm, platform) configurations per case."""

N_STATES: int = 50
"""Random joint states per configuration."""

PLATFORM_CASES = ("fixed", "rotating", "station", "general")
"""Platform kinds of the torque comparisons."""

TERM_CASES = (*PLATFORM_CASES, "station-slow")
"""Cases of the platform-frame term comparison.  "station-slow" moves the arm 100x slower (rates
x 0.01, accelerations x 1e-4): its torques (~1e-2 N m) are far smaller than the origin and field
terms (~70 N m) that cancel in them, so digits lost there would show.  It is compared with the
term-inclusive scale of that test only: against its tiny torques alone, any double-precision
evaluation is off by about one ulp of the cancelling terms (W^2 R and g_h agree only to rounding),
~1.5e-14 N m, i.e. ~2e-12 of S, which is the inputs' conditioning, not an error of the core."""

BAR_KINDS = ("homogeneous", "general")
TERM_NAMES = ("relative", "transport", "coriolis", "euler", "origin", "gravity")

# --------------------------------------------------------------------------------------------------
# The derivation against the spec's closed forms (symbolic; no rrplane core involved).
# --------------------------------------------------------------------------------------------------

S = symbolic  # short alias for the symbols below
l1, l2, m1, m2, c1, c2, J1, J2, mp = S.l1, S.l2, S.m1, S.m2, S.c1, S.c2, S.J1, S.J2, S.mp
phi1, phi2, dphi1, dphi2, ddphi1, ddphi2 = S.phi1, S.phi2, S.dphi1, S.dphi2, S.ddphi1, S.ddphi2
W, dW, R, gx, gy, g_h = S.W, S.dW, S.R, S.gx, S.gy, S.g_h


def _vanishes(expr: sp.Expr) -> bool:
    """True if ``expr`` is identically zero (exact: trig polynomial in phi1, phi2 expanded)."""
    return sp.expand(sp.expand_trig(sp.expand(expr))) == 0


#: The joint states as SymPy symbols, in the order of tests/oracles/closed_form.py.
STATE = (phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)
SYMBOLIC = dict(sin=sp.sin, cos=sp.cos)


def _spec_coefficients(payload: bool = False) -> tuple[sp.Expr, ...]:
    """docs/theory.md §3.1 (A11, A12, A22, K1, K2); a payload mp at B adds its point-mass
    terms."""
    return coefficients(l1, l2, m1, m2, c1, c2, J1, J2, mp if payload else 0)


def _spec_inertial(k: tuple[sp.Expr, ...]) -> tuple[sp.Expr, sp.Expr]:
    """docs/theory.md §6.3: Q1, Q2 (general platform)."""
    return closed_form.inertial_forces(k, W, dW, R, gx, gy, STATE, **SYMBOLIC)


def _spec_platform_terms(k: tuple[sp.Expr, ...]) -> dict[str, tuple[sp.Expr, sp.Expr]]:
    """docs/theory.md §7.2: the generalized inertial forces T C E O G."""
    return closed_form.platform_forces(k, W, dW, R, gx, gy, STATE, **SYMBOLIC)


def _spec_relative_lhs(k: tuple[sp.Expr, ...]) -> tuple[sp.Expr, sp.Expr]:
    """Left-hand sides of the relative Lagrange equations (platform-frame formulation)."""
    return closed_form.relative_lhs(k, STATE, **SYMBOLIC)


@pytest.mark.parametrize("payload", [False, True], ids=["no-payload", "payload"])
def test_derivation_matches_spec_inertial_form(payload: bool) -> None:
    """The Lagrangian derivation reproduces the spec's inertial-frame Q1, Q2 exactly."""
    eq = symbolic.derive("general")
    q1, q2 = _spec_inertial(_spec_coefficients(payload))
    subs = {} if payload else {mp: 0}
    assert _vanishes(eq.Q1.subs(subs) - q1)
    assert _vanishes(eq.Q2.subs(subs) - q2)
    assert _vanishes(eq.M2 - eq.Q2)
    assert _vanishes(eq.M1 - eq.Q1 - eq.Q2)


def test_spec_platform_form_equals_inertial_form() -> None:
    """Relative equations + T, C, E, O, G of the spec give the derived Q1, Q2.

    The symbolic form of the paper's conclusion "the two methods lead to identical results".
    """
    k = _spec_coefficients(payload=True)
    lhs = _spec_relative_lhs(k)
    terms = _spec_platform_terms(k)
    eq = symbolic.derive("general")
    for i, q in enumerate((eq.Q1, eq.Q2)):
        q_platform = lhs[i] - sum(t[i] for t in terms.values())
        assert _vanishes(q - q_platform)


def test_contributions_match_spec_terms() -> None:
    """Sorting the derived monomials gives the spec's T, C, E, O, G as motor-torque contributions.

    A generalized inertial force F_k on the right-hand side contributes -F_k to Q_k, hence
    -(F_1 + F_2) to M1 and -F_2 to M2.
    """
    eq = symbolic.derive("general")
    parts = symbolic.contributions(eq)
    terms = _spec_platform_terms(_spec_coefficients(payload=True))
    lhs = _spec_relative_lhs(_spec_coefficients(payload=True))
    expected = {name: (-(f[0] + f[1]), -f[1]) for name, f in terms.items()}
    expected["relative"] = (lhs[0] + lhs[1], lhs[1])
    assert set(parts) == set(TERM_NAMES)
    for name in TERM_NAMES:
        assert _vanishes(parts[name][0] - expected[name][0]), name
        assert _vanishes(parts[name][1] - expected[name][1]), name
    assert _vanishes(sum(p[0] for p in parts.values()) - eq.M1)
    assert _vanishes(sum(p[1] for p in parts.values()) - eq.M2)


def test_homogeneous_bars_give_the_papers_coefficients() -> None:
    """Homogeneous bars (c = l/2, J = m l^2/12) give the paper's (7)-(9).

    A11 = (m1/3 + m2) l1^2, A22 = m2 l2^2/3, A12 = m2 l1 l2/2.
    """
    eq = symbolic.derive("fixed")
    homogeneous = {c1: l1 / 2, c2: l2 / 2, J1: m1 * l1**2 / 12, J2: m2 * l2**2 / 12, mp: 0}
    q1 = sp.expand(eq.Q1.subs(homogeneous))
    q2 = sp.expand(eq.Q2.subs(homogeneous))
    assert sp.simplify(q1.coeff(ddphi1) - (m1 / 3 + m2) * l1**2) == 0
    assert sp.simplify(q2.coeff(ddphi2) - m2 * l2**2 / 3) == 0
    a12 = m2 * l1 * l2 / 2
    assert _vanishes(q1.coeff(ddphi2) - a12 * sp.cos(phi2 - phi1))
    assert _vanishes(q2.coeff(ddphi1) - a12 * sp.cos(phi2 - phi1))


def test_platform_specializations_agree_with_the_general_derivation() -> None:
    """Each platform kind has its own Lagrangian; each must be the general one specialized."""
    general = symbolic.derive("general")
    cases = {
        "fixed": {W: 0, dW: 0, R: 0, gx: 0, gy: 0},
        "rotating": {dW: 0, R: 0, gx: 0, gy: 0},
        "station": {dW: 0, gx: -g_h, gy: 0},
    }
    for platform, subs in cases.items():
        eq = symbolic.derive(platform)
        assert eq.platform == platform
        assert _vanishes(eq.M1 - general.M1.subs(subs)), platform
        assert _vanishes(eq.M2 - general.M2.subs(subs)), platform
        names = set(eq.symbols)
        free = {s.name for s in (eq.M1.free_symbols | eq.M2.free_symbols)}
        assert free <= names, platform


def test_station_is_weightless_symbolically() -> None:
    """With g_h = W^2 R the station's equations are those of the rotating platform: (28) -> (11)."""
    station = symbolic.derive("station")
    rotating = symbolic.derive("rotating")
    assert _vanishes(station.M1.subs(g_h, W**2 * R) - rotating.M1)
    assert _vanishes(station.M2.subs(g_h, W**2 * R) - rotating.M2)


def test_spec_jacobi_integral_rate_is_the_motor_power() -> None:
    """Constant W: dH/dt of the spec's Jacobi integral equals M1 phi1' + M2 (phi2' - phi1')."""
    eq = symbolic.derive("general")
    k = _spec_coefficients(payload=True)
    h = closed_form.jacobi(k, W, R, gx, gy, phi1, phi2, dphi1, dphi2, **SYMBOLIC)
    dh_dt = sum(
        sp.diff(h, q) * dq + sp.diff(h, dq) * ddq
        for q, dq, ddq in ((phi1, dphi1, ddphi1), (phi2, dphi2, ddphi2))
    )
    power = eq.M1 * dphi1 + eq.M2 * (dphi2 - dphi1)
    assert _vanishes((dh_dt - power).subs(dW, 0))


def test_evaluate_defaults_and_errors() -> None:
    """Missing c_i, J_i mean homogeneous bars, mp defaults to 0; bad input is refused."""
    eq = symbolic.derive("rotating")
    state = {"phi1": 0.3, "phi2": -1.2, "dphi1": 0.4, "dphi2": -2.0, "ddphi1": 1.5, "ddphi2": -3.0}
    arm = {"l1": 1.1, "l2": 0.7, "m1": 2.5, "m2": 1.25}
    explicit = {
        "c1": 0.55,
        "c2": 0.35,
        "J1": 2.5 * 1.1**2 / 12,
        "J2": 1.25 * 0.7**2 / 12,
        "mp": 0.0,
    }
    a = symbolic.evaluate(eq, {**state, **arm, "W": 0.8})
    b = symbolic.evaluate(eq, {**state, **arm, **explicit, "W": 0.8})
    np.testing.assert_allclose(a, b, rtol=1e-15, atol=0)
    with pytest.raises(ValueError, match="unknown names"):
        symbolic.evaluate(eq, {**state, **arm, "W": 0.8, "R": 1.0})
    with pytest.raises(KeyError, match="W"):
        symbolic.evaluate(eq, {**state, **arm})
    with pytest.raises(ValueError, match="platform"):
        symbolic.derive("orbiting")


def test_evaluate_is_converged_for_the_station() -> None:
    """The oracle's result does not change with more digits: R ~ 6.8e6 m costs it nothing."""
    eq = symbolic.derive("station")
    radius = R_EARTH + STATION_ALTITUDE
    values = {
        "phi1": 0.3,
        "phi2": 2.2,
        "dphi1": 0.01,
        "dphi2": -0.02,
        "ddphi1": 0.05,
        "ddphi2": -0.03,
        "W": math.sqrt(MU_EARTH / radius**3),
        "R": radius,
        "g_h": MU_EARTH / radius**2,
        "l1": 1.0,
        "l2": 0.8,
        "m1": 10.0,
        "m2": 8.0,
    }
    assert symbolic.evaluate(eq, values, dps=40) == symbolic.evaluate(eq, values, dps=100)


def test_pretty_and_latex() -> None:
    """The printers name both torques and the platform."""
    eq = symbolic.derive("station")
    text = symbolic.pretty(eq)
    assert "station" in text and "M₁" in text and "M₂" in text
    tex = symbolic.latex(eq)
    assert tex.startswith("\\begin{aligned}") and "M_1 &=" in tex and "M_2 &=" in tex
    assert "\\varphi" in tex and "\\Omega" in tex


def test_rrplane_import_does_not_import_sympy() -> None:
    """SymPy is an optional extra: importing rrplane must not pull it in."""
    code = "import sys, rrplane; sys.exit('sympy' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0


# --------------------------------------------------------------------------------------------------
# rrplane.inverse_dynamics against the oracle at random states.
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Config:
    """One random (arm, platform) configuration and its joint states."""

    arm: rrplane.Arm
    platform: rrplane.Platform
    omega_dot: float
    values: list[dict[str, float]]  # oracle inputs, one dict per state
    states: rrplane.JointStates


def _station() -> rrplane.Platform:
    return rrplane.Platform.station(STATION_ALTITUDE)


def _random_arm(rng: np.random.Generator, bars: str) -> tuple[rrplane.Arm, dict[str, float]]:
    lengths = rng.uniform(0.3, 2.0, 2)
    masses = rng.uniform(0.5, 5.0, 2)
    p = {"l1": lengths[0], "l2": lengths[1], "m1": masses[0], "m2": masses[1]}
    p = {k: float(v) for k, v in p.items()}
    if bars == "homogeneous":
        return rrplane.Arm(p["l1"], p["l2"], p["m1"], p["m2"]), p
    for i in ("1", "2"):
        p["c" + i] = float(rng.uniform(0.1, 0.9)) * p["l" + i]
        p["J" + i] = float(rng.uniform(0.02, 0.2)) * p["m" + i] * p["l" + i] ** 2
    arm = rrplane.Arm(
        p["l1"], p["l2"], p["m1"], p["m2"], c1=p["c1"], c2=p["c2"], J1=p["J1"], J2=p["J2"]
    )
    return arm, p


def _random_platform(
    rng: np.random.Generator, case: str
) -> tuple[rrplane.Platform, float, dict[str, float]]:
    """A platform, its W', and the oracle's platform values for ``symbolic.derive(case)``."""
    if case == "fixed":
        return rrplane.Platform.fixed(), 0.0, {}
    if case == "rotating":
        omega = float(rng.uniform(-3.0, 3.0))
        return rrplane.Platform.rotating(omega), 0.0, {"W": omega}
    if case == "station":
        plat = _station()
        gx_, gy_ = (float(g) for g in plat.gravity)
        assert gy_ == 0.0
        return plat, 0.0, {"W": float(plat.omega), "R": float(plat.radius), "g_h": -gx_}
    omega = float(rng.uniform(-3.0, 3.0))
    radius = float(rng.uniform(0.0, 5.0))
    gravity = (float(rng.uniform(-10.0, 10.0)), float(rng.uniform(-10.0, 10.0)))
    omega_dot = float(rng.uniform(-2.0, 2.0))
    plat = rrplane.Platform(omega=omega, radius=radius, gravity=gravity, omega_dot=omega_dot)
    values = {"W": omega, "dW": omega_dot, "R": radius, "gx": gravity[0], "gy": gravity[1]}
    return plat, omega_dot, values


def _random_states(rng: np.random.Generator, n: int, slow: float = 1.0) -> dict[str, np.ndarray]:
    """Random joint states; rates scaled by ``slow``, accelerations by ``slow**2``."""
    return {
        "phi1": rng.uniform(-math.pi, math.pi, n),
        "phi2": rng.uniform(-math.pi, math.pi, n),
        "dphi1": slow * rng.uniform(-3.0, 3.0, n),
        "dphi2": slow * rng.uniform(-3.0, 3.0, n),
        "ddphi1": slow**2 * rng.uniform(-10.0, 10.0, n),
        "ddphi2": slow**2 * rng.uniform(-10.0, 10.0, n),
    }


def _joint_states(s: dict[str, np.ndarray]) -> rrplane.JointStates:
    return rrplane.JointStates(
        s["phi1"], s["phi2"], s["dphi1"], s["dphi2"], s["ddphi1"], s["ddphi2"]
    )


def _seed(*labels: str) -> int:
    """A fixed seed per case (independent of PYTHONHASHSEED)."""
    return sum((i + 1) * ord(ch) for i, ch in enumerate("/".join(labels)))


def _kind(case: str) -> str:
    """The platform kind of a case (as ``symbolic.derive`` names it)."""
    return case.split("-")[0]


_CONFIG_CACHE: dict[tuple[str, str], list[_Config]] = {}


def _configs(case: str, bars: str) -> list[_Config]:
    """The case's random configurations (cached: shared by both frames)."""
    key = (case, bars)
    if key not in _CONFIG_CACHE:
        rng = np.random.default_rng(_seed(case, bars))
        out = []
        for _ in range(N_CONFIGS):
            arm, arm_values = _random_arm(rng, bars)
            plat, omega_dot, plat_values = _random_platform(rng, _kind(case))
            s = _random_states(rng, N_STATES, 0.01 if case == "station-slow" else 1.0)
            values = []
            for j, tj in enumerate(_times()):
                v = {**{k: float(x[j]) for k, x in s.items()}, **plat_values, **arm_values}
                if omega_dot:  # the platform turns at W(t) = omega + omega_dot t
                    v["W"] = float(plat_values["W"] + omega_dot * tj)
                values.append(v)
            out.append(_Config(arm, plat, omega_dot, values, _joint_states(s)))
        _CONFIG_CACHE[key] = out
    return _CONFIG_CACHE[key]


_ORACLE_CACHE: dict[tuple[str, str], list[dict[str, np.ndarray]]] = {}


def _oracle(case: str, bars: str) -> list[dict[str, np.ndarray]]:
    """Oracle torques and contributions per configuration: name -> array (M1 as 'M1', ...)."""
    key = (case, bars)
    if key not in _ORACLE_CACHE:
        eq = symbolic.derive(_kind(case))
        out = []
        for cfg in _configs(case, bars):
            rows = [symbolic.evaluate_contributions(eq, v) for v in cfg.values]
            totals = [symbolic.evaluate(eq, v) for v in cfg.values]
            d = {
                "M1": np.array([t[0] for t in totals]),
                "M2": np.array([t[1] for t in totals]),
            }
            for name in TERM_NAMES:
                d[name + ".M1"] = np.array([r[name][0] for r in rows])
                d[name + ".M2"] = np.array([r[name][1] for r in rows])
            out.append(d)
        _ORACLE_CACHE[key] = out
    return _ORACLE_CACHE[key]


def _times() -> np.ndarray:
    """The sample times: they only matter through W(t) = omega + omega_dot t."""
    return np.linspace(0.0, 1.0, N_STATES)


def _inverse_dynamics(cfg: _Config, frame: str) -> Any:
    return rrplane.inverse_dynamics(cfg.arm, cfg.platform, cfg.states, _times(), frame=frame)


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("bars", BAR_KINDS)
@pytest.mark.parametrize("case", PLATFORM_CASES)
def test_inverse_dynamics_matches_oracle(case: str, bars: str, frame: str) -> None:
    """Both formulations of the core agree with the oracle to 1e-12 of the case's torque scale."""
    pairs = []
    for cfg, ref in zip(_configs(case, bars), _oracle(case, bars)):
        res = _inverse_dynamics(cfg, frame)
        assert np.shape(res.M1) == (N_STATES,) and np.shape(res.M2) == (N_STATES,)
        pairs += [(res.M1, ref["M1"]), (res.M2, ref["M2"])]
    rel = _max_rel(pairs)
    print(f"oracle {case}/{bars}/{frame}: max rel diff {rel:.3e}")
    assert rel <= REL_TOL


@pytest.mark.parametrize("bars", BAR_KINDS)
@pytest.mark.parametrize("case", TERM_CASES)
def test_platform_frame_terms_match_oracle(case: str, bars: str) -> None:
    """Each platform-frame contribution equals the oracle's monomials of that kind.

    Same rule, with S = the largest |M| or |contribution| of the oracle on the case's samples
    (the station's origin and field terms are larger than the torques, and cancel).
    """
    pairs = []
    for cfg, ref in zip(_configs(case, bars), _oracle(case, bars)):
        res = _inverse_dynamics(cfg, "platform")
        # The oracle's field is uniform: the core's gravity-gradient term must be exactly 0.
        assert set(res.terms) == set(TERM_NAMES) | {"central_field"}
        assert not np.any(res.terms["central_field"].M1)
        assert not np.any(res.terms["central_field"].M2)
        for name in TERM_NAMES:
            pairs.append((res.terms[name].M1, ref[name + ".M1"]))
            pairs.append((res.terms[name].M2, ref[name + ".M2"]))
        pairs += [(res.M1, ref["M1"]), (res.M2, ref["M2"])]
    rel = _max_rel(pairs)
    print(f"terms {case}/{bars}: max rel diff {rel:.3e}")
    assert rel <= REL_TOL


@pytest.mark.parametrize("frame", FRAMES)
def test_batched_parameters_match_oracle(frame: str) -> None:
    """Per-sample arm parameters (batch shape S = (K,)) with states of shape S + t.shape."""
    rng = np.random.default_rng(_seed("batch", frame))
    k, n = 6, 20
    l1_ = rng.uniform(0.3, 2.0, k)
    l2_ = rng.uniform(0.3, 2.0, k)
    m1_ = rng.uniform(0.5, 5.0, k)
    m2_ = rng.uniform(0.5, 5.0, k)
    c1_ = rng.uniform(0.1, 0.9, k) * l1_
    c2_ = rng.uniform(0.1, 0.9, k) * l2_
    j1_ = rng.uniform(0.02, 0.2, k) * m1_ * l1_**2
    j2_ = rng.uniform(0.02, 0.2, k) * m2_ * l2_**2
    arm = rrplane.Arm(l1_, l2_, m1_, m2_, c1=c1_, c2=c2_, J1=j1_, J2=j2_)
    plat = rrplane.Platform(omega=0.7, radius=2.5, gravity=(1.5, -9.81))
    s = {name: v.reshape(k, n) for name, v in _random_states(rng, k * n).items()}
    t = np.linspace(0.0, 1.0, n)
    res = rrplane.inverse_dynamics(arm, plat, _joint_states(s), t, frame=frame)
    assert np.shape(res.M1) == (k, n) and np.shape(res.M2) == (k, n)
    eq = symbolic.derive("general")
    ref1, ref2 = np.empty((k, n)), np.empty((k, n))
    for i in range(k):
        p = {"l1": l1_[i], "l2": l2_[i], "m1": m1_[i], "m2": m2_[i]}
        p |= {"c1": c1_[i], "c2": c2_[i], "J1": j1_[i], "J2": j2_[i]}
        p |= {"W": 0.7, "dW": 0.0, "R": 2.5, "gx": 1.5, "gy": -9.81}
        for j in range(n):
            v = {**{name: s[name][i, j] for name in s}, **p}
            ref1[i, j], ref2[i, j] = symbolic.evaluate(eq, {a: float(b) for a, b in v.items()})
    rel = _max_rel([(res.M1, ref1), (res.M2, ref2)])
    print(f"batch/{frame}: max rel diff {rel:.3e}")
    assert rel <= REL_TOL


def test_station_parameters() -> None:
    """Platform.station(400 km): R = 6771 km, W = sqrt(mu/R^3), g = (-mu/R^2, 0)."""
    plat = _station()
    radius = R_EARTH + STATION_ALTITUDE
    assert plat.radius == pytest.approx(radius, rel=1e-15)
    assert plat.omega == pytest.approx(math.sqrt(MU_EARTH / radius**3), rel=1e-15)
    assert plat.gravity[0] == pytest.approx(-MU_EARTH / radius**2, rel=1e-15)
    assert plat.gravity[1] == 0.0


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("bars", BAR_KINDS)
def test_station_equals_rotating_platform(bars: str, frame: str) -> None:
    """Weightlessness: the station's torques are the rotating platform's with the same W.

    Core against core and oracle against oracle, same tolerance rule (the uniform field
    g_h = mu/R^2 and W^2 R = mu/R^2 agree to rounding, so the origin and field terms cancel).
    """
    station = _station()
    rotating = rrplane.Platform.rotating(float(station.omega))
    eq_station, eq_rotating = symbolic.derive("station"), symbolic.derive("rotating")
    core_pairs, oracle_pairs = [], []
    for cfg in _configs("station", bars):
        t = np.linspace(0.0, 1.0, N_STATES)
        a = rrplane.inverse_dynamics(cfg.arm, station, cfg.states, t, frame=frame)
        b = rrplane.inverse_dynamics(cfg.arm, rotating, cfg.states, t, frame=frame)
        core_pairs += [(a.M1, b.M1), (a.M2, b.M2)]
        if frame == "inertial":
            st = np.array([symbolic.evaluate(eq_station, v) for v in cfg.values])
            rot_values = [{k: x for k, x in v.items() if k not in ("R", "g_h")} for v in cfg.values]
            ro = np.array([symbolic.evaluate(eq_rotating, v) for v in rot_values])
            oracle_pairs += [(st[:, 0], ro[:, 0]), (st[:, 1], ro[:, 1])]
    rel = _max_rel(core_pairs)
    print(f"station vs rotating, core {bars}/{frame}: max rel diff {rel:.3e}")
    assert rel <= REL_TOL
    if oracle_pairs:
        rel_oracle = _max_rel(oracle_pairs)
        print(f"station vs rotating, oracle {bars}: max rel diff {rel_oracle:.3e}")
        assert rel_oracle <= REL_TOL
