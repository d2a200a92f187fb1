"""Drive trains (docs/theory.md §15) against oracles independent of the core.

* the rotors' Lagrangian with their absolute rates, derived in SymPy
  (rrplane.symbolic.derive_drives) and added to the arm's (rrplane.symbolic.derive), for every
  platform kind: 1e-12 of the case's largest torque (the rule of
  tests/dynamics/test_symbolic_oracle.py);
* forward dynamics with rotors: the motors' work against the change of H (1e-10 J), and the
  trajectory against SciPy integrating the SymPy equations;
* on a fixed platform, the reflected-inertia special case against Pinocchio's armature for motor 1
  (rotor 2 without inertia): 1e-12; with rotor 2, the difference from armature is asserted against
  its closed form dM1 = Jr2 (q1'' + n2 q2''), dM2 = Jr2 n2 q1'' (q the joint coordinates);
* motor-side torques against the hand formula of §15.4 (efficiency, viscous, Coulomb);
* a drive-less arm, and an arm with default drives, give bit-identical torques;
* bad drive parameters are ParameterErrors naming the parameter and its value.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rrplane
from rrplane import Arm, Drive, JointStates, ParameterError, Platform

symbolic = pytest.importorskip("rrplane.symbolic")

REL_TOL = 1e-12
RNG_SEED = 20261212


def _random_states(rng: np.random.Generator, k: int) -> dict[str, np.ndarray]:
    return {
        "phi1": rng.uniform(-3, 3, k), "phi2": rng.uniform(-3, 3, k),
        "dphi1": rng.uniform(-3, 3, k), "dphi2": rng.uniform(-3, 3, k),
        "ddphi1": rng.uniform(-10, 10, k), "ddphi2": rng.uniform(-10, 10, k),
    }


ARM = dict(l1=0.9, l2=0.6, m1=3.0, m2=1.5, c1=0.4, c2=0.35, J1=0.2, J2=0.05, payload=0.4)
DRIVES = (Drive(gear=50.0, rotor_inertia=3e-4), Drive(gear=30.0, rotor_inertia=1.2e-4))


def _platforms() -> dict[str, tuple[Platform, str, dict[str, float]]]:
    """Core platform, the SymPy kind and the SymPy platform values at t = 0."""
    st = Platform.station(400e3)
    w = float(st.omega)
    return {
        "fixed": (Platform.fixed(), "fixed", {}),
        "rotating": (Platform.rotating(1.3), "rotating", {"W": 1.3}),
        "station": (st, "station", {"W": w, "R": float(st.radius),
                                    "g_h": -float(st.gravity[0])}),
        "general": (Platform(0.7, 1.5, (0.3, -9.81), omega_dot=-0.45), "general",
                    {"W": 0.7, "dW": -0.45, "R": 1.5, "gx": 0.3, "gy": -9.81}),
    }


@pytest.mark.parametrize("kind", ["fixed", "rotating", "station", "general"])
@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_drives_against_the_sympy_lagrangian(kind: str, frame: str) -> None:
    platform, sym_kind, pvals = _platforms()[kind]
    rng = np.random.default_rng(RNG_SEED)
    k = 12
    x = _random_states(rng, k)
    arm = Arm(**ARM, drives=DRIVES)
    t = np.array([0.0])
    states = JointStates(**{n: v[:, None] for n, v in x.items()})
    res = rrplane.inverse_dynamics(arm, platform, states, t, frame=frame)
    eq = symbolic.derive(sym_kind)
    rot = symbolic.derive_drives(sym_kind)
    dv = {"n1": 50.0, "n2": 30.0, "Jr1": 3e-4, "Jr2": 1.2e-4}
    subs_names = ("ddphi1", "ddphi2", "dW", "n1", "n2", "Jr1", "Jr2")
    want = np.empty((k, 2))
    for i in range(k):
        vals = {n: float(x[n][i]) for n in x} | pvals
        vals |= {"l1": ARM["l1"], "l2": ARM["l2"], "m1": ARM["m1"], "m2": ARM["m2"],
                 "c1": ARM["c1"], "c2": ARM["c2"], "J1": ARM["J1"], "J2": ARM["J2"],
                 "mp": ARM["payload"]}
        m1, m2 = symbolic.evaluate(eq, vals)
        env = {symbolic.sp.Symbol(n, real=True): v for n, v in
               (vals | dv | {"dW": pvals.get("dW", 0.0)}).items() if n in subs_names}
        want[i] = (m1 + float(rot[2].subs(env)), m2 + float(rot[3].subs(env)))
    got = np.stack([res.M1[:, 0], res.M2[:, 0]], axis=1)
    scale = np.max(np.abs(want))
    err = np.max(np.abs(got - want)) / scale
    assert err <= REL_TOL, err
    # The rotors are really in there: without them the torques differ by far more.
    plain = rrplane.inverse_dynamics(Arm(**ARM), platform,
                                     JointStates(**{n: v[:, None] for n, v in x.items()}), t)
    assert np.max(np.abs(plain.M1[:, 0] - want[:, 0])) > 1e3 * REL_TOL * scale


def test_spin_up_platform_loads_the_rotors_with_w_dot() -> None:
    # Spin-up: W' = (omega / D)(1 - cos(2 pi t / D)) (docs/theory.md §4.2); the rotors add
    # Mr phi'' + W' (J1 n1 + J2 (1 - n2), J2 n2) in generalized forces (SymPy, general kind).
    omega, dur = 0.8, 4.0
    platform = Platform.spin_up(omega, dur)
    t = np.linspace(0.1, 3.9, 9)
    x = _random_states(np.random.default_rng(RNG_SEED + 1), t.size)
    states = JointStates(**x)
    with_d = rrplane.inverse_dynamics(Arm(**ARM, drives=DRIVES), platform, states, t)
    without = rrplane.inverse_dynamics(Arm(**ARM), platform, states, t)
    rot = symbolic.derive_drives("general")
    sym = symbolic.sp
    args = [sym.Symbol(n, real=True) for n in ("ddphi1", "ddphi2", "dW", "n1", "n2", "Jr1", "Jr2")]
    f1, f2 = (sym.lambdify(args, e) for e in (rot[2], rot[3]))
    wd = omega / dur * (1 - np.cos(2 * np.pi * t / dur))
    d1 = f1(x["ddphi1"], x["ddphi2"], wd, 50.0, 30.0, 3e-4, 1.2e-4)
    d2 = f2(x["ddphi1"], x["ddphi2"], wd, 50.0, 30.0, 3e-4, 1.2e-4)
    scale = max(np.max(np.abs(with_d.M1)), np.max(np.abs(with_d.M2)))
    assert np.max(np.abs(with_d.M1 - without.M1 - d1)) <= REL_TOL * scale
    assert np.max(np.abs(with_d.M2 - without.M2 - d2)) <= REL_TOL * scale


def test_platform_frame_puts_the_rotors_in_relative_and_euler() -> None:
    platform = Platform(0.7, 1.5, (0.3, -9.81), omega_dot=-0.45)
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0, 1, 21)
    a = rrplane.inverse_dynamics(Arm(**ARM, drives=DRIVES), platform, law, t, frame="platform")
    b = rrplane.inverse_dynamics(Arm(**ARM), platform, law, t, frame="platform")
    assert a.terms is not None and b.terms is not None
    for name in ("transport", "coriolis", "origin", "gravity"):
        np.testing.assert_array_equal(a.terms[name].M1, b.terms[name].M1)
    # Euler: W' (J1 n1 + J2 (1 - n2) + J2 n2) = W' (J1 n1 + J2) for M1, W' J2 n2 for M2.
    e1 = -0.45 * (3e-4 * 50.0 + 1.2e-4)
    e2 = -0.45 * 1.2e-4 * 30.0
    np.testing.assert_allclose(a.terms["euler"].M1 - b.terms["euler"].M1, e1, rtol=1e-12)
    np.testing.assert_allclose(a.terms["euler"].M2 - b.terms["euler"].M2, e2, rtol=1e-12)
    inertial = rrplane.inverse_dynamics(Arm(**ARM, drives=DRIVES), platform, law, t)
    scale = np.max(np.abs(inertial.M1))
    assert np.max(np.abs(inertial.M1 - a.M1)) <= 1e-13 * scale


def _pinocchio_torques(arm: dict[str, float], armature: tuple[float, float],
                       q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    pin = pytest.importorskip("pinocchio")
    from oracles.pinocchio_chain import build_model

    model = build_model(arm["l1"], arm["l2"], arm["m1"], arm["m2"], arm["c1"], arm["c2"],
                        arm["J1"], arm["J2"], 0.0, payload=arm["payload"])
    model.gravity = pin.Motion.Zero()
    model.armature = np.array([0.0, armature[0], armature[1]])
    data = model.createData()
    qq, vv, aa = (np.r_[0.0, z] for z in (q, v, a))
    # tau = M(q) a + nle(q, v), M by CRBA (which adds the armature to the diagonal).
    mass = pin.crba(model, data, qq)
    mass = np.triu(mass) + np.triu(mass, 1).T
    tau = mass @ aa + pin.nonLinearEffects(model, data, qq, vv)
    return tau[1:]


def test_reflected_inertia_of_motor_1_against_pinocchio_armature() -> None:
    rng = np.random.default_rng(RNG_SEED + 2)
    x = _random_states(rng, 10)
    n1, jr1 = 40.0, 5e-4
    arm = Arm(**ARM, drives=(Drive(gear=n1, rotor_inertia=jr1), Drive(gear=25.0)))
    res = rrplane.inverse_dynamics(arm, Platform.fixed(),
                                   JointStates(**{k: v[:, None] for k, v in x.items()}), [0.0])
    worst = 0.0
    for i in range(10):
        q = np.array([x["phi1"][i], x["phi2"][i] - x["phi1"][i]])
        v = np.array([x["dphi1"][i], x["dphi2"][i] - x["dphi1"][i]])
        a = np.array([x["ddphi1"][i], x["ddphi2"][i] - x["ddphi1"][i]])
        tau = _pinocchio_torques(ARM, (jr1 * n1**2, 0.0), q, v, a)
        got = np.array([res.M1[i, 0], res.M2[i, 0]])
        worst = max(worst, float(np.max(np.abs(got - tau)) / np.max(np.abs(tau))))
    assert worst <= REL_TOL, worst


def test_rotor_2_differs_from_armature_by_its_cross_terms() -> None:
    # Armature gives diag(J1 n1^2, J2 n2^2) in the joint coordinates; rotor 2 turning at
    # W + q1' + n2 q2' adds J2 [[1, n2], [n2, 0]]: dM1 = J2 (q1'' + n2 q2''), dM2 = J2 n2 q1''.
    rng = np.random.default_rng(RNG_SEED + 3)
    x = _random_states(rng, 10)
    n1, jr1, n2, jr2 = 40.0, 5e-4, 25.0, 2e-4
    arm = Arm(**ARM, drives=(Drive(gear=n1, rotor_inertia=jr1), Drive(gear=n2, rotor_inertia=jr2)))
    res = rrplane.inverse_dynamics(arm, Platform.fixed(),
                                   JointStates(**{k: v[:, None] for k, v in x.items()}), [0.0])
    for i in range(10):
        q = np.array([x["phi1"][i], x["phi2"][i] - x["phi1"][i]])
        v = np.array([x["dphi1"][i], x["dphi2"][i] - x["dphi1"][i]])
        a = np.array([x["ddphi1"][i], x["ddphi2"][i] - x["ddphi1"][i]])
        tau = _pinocchio_torques(ARM, (jr1 * n1**2, jr2 * n2**2), q, v, a)
        diff = np.array([res.M1[i, 0], res.M2[i, 0]]) - tau
        want = np.array([jr2 * (a[0] + n2 * a[1]), jr2 * n2 * a[0]])
        assert np.max(np.abs(diff - want)) <= REL_TOL * np.max(np.abs(tau)), (diff, want)
        assert np.max(np.abs(want)) > 1e-6  # the difference is really there


def test_motor_side_torques_and_speeds() -> None:
    d1 = Drive(gear=20.0, viscous=0.002, coulomb=0.03, efficiency=0.85)
    d2 = Drive(gear=12.0, viscous=0.001, coulomb=0.01, efficiency=0.7)
    platform = Platform(gravity=(0.0, -9.81))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0, 1, 41)
    res = rrplane.inverse_dynamics(Arm(**ARM, drives=(d1, d2)), platform, law, t)
    plain = rrplane.inverse_dynamics(Arm(**ARM), platform, law, t)
    # No rotor inertia: the joint torques are the arm's.
    np.testing.assert_array_equal(res.M1, plain.M1)
    om = 2 * math.pi
    dphi1 = 1.0 * om / (2 * math.pi) * (1 - np.cos(om * t))
    dphi2 = 2.0 * om / (2 * math.pi) * (1 - np.cos(om * t))
    w1, w2 = 20.0 * dphi1, 12.0 * (dphi2 - dphi1)
    np.testing.assert_allclose(res.w1, w1, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(res.w2, w2, rtol=1e-13, atol=1e-13)

    def side(m: np.ndarray, n: float, w: np.ndarray, d: dict[str, float]) -> np.ndarray:
        x = m / n
        g = np.where(x * w > 0, x / d["eff"], x * d["eff"])
        return g + d["visc"] * w + d["coul"] * np.sign(w)

    tau1 = side(plain.M1, 20.0, res.w1, {"eff": 0.85, "visc": 0.002, "coul": 0.03})
    tau2 = side(plain.M2, 12.0, res.w2, {"eff": 0.7, "visc": 0.001, "coul": 0.01})
    np.testing.assert_allclose(res.tau1, tau1, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(res.tau2, tau2, rtol=1e-14, atol=1e-15)


def test_default_drives_are_bit_identical_and_ideal() -> None:
    platform = Platform(0.7, 1.5, (0.3, -9.81), omega_dot=-0.45)
    law = rrplane.PointToPoint(1.0, -0.5, 0.8, profile="poly345")
    t = np.linspace(0, 1, 33)
    for frame in ("inertial", "platform"):
        a = rrplane.inverse_dynamics(Arm(**ARM), platform, law, t, frame=frame)
        b = rrplane.inverse_dynamics(Arm(**ARM, drives=(Drive(), Drive())), platform, law, t,
                                     frame=frame)
        assert a.tau1 is None and a.w1 is None
        np.testing.assert_array_equal(a.M1, b.M1)
        np.testing.assert_array_equal(a.M2, b.M2)
        np.testing.assert_array_equal(b.tau1, a.M1)
        np.testing.assert_array_equal(b.tau2, a.M2)
    # An ideal geared drive: tau = M / n exactly (same frame as the drive-less result).
    a = rrplane.inverse_dynamics(Arm(**ARM), platform, law, t)
    c = rrplane.inverse_dynamics(Arm(**ARM, drives=(Drive(gear=7.0), Drive(gear=3.0))), platform,
                                 law, t)
    np.testing.assert_array_equal(c.tau1, a.M1 / 7.0)
    np.testing.assert_array_equal(c.tau2, a.M2 / 3.0)


def test_reductions_and_margin() -> None:
    d1 = Drive(gear=20.0, torque_max=2.0, speed_max=200.0, torque_rms_max=1.0)
    d2 = Drive(gear=12.0, torque_max=1.0, speed_max=150.0)
    platform = Platform(gravity=(0.0, -9.81))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0, 1, 201)
    res = rrplane.inverse_dynamics(Arm(**ARM, drives=(d1, d2)), platform, law, t)
    red = rrplane.drive_reductions(res)
    assert tuple(red.as_dict()) == rrplane.DRIVE_REDUCTIONS
    w = np.full(t.size, t[1] - t[0])
    w[[0, -1]] /= 2
    rms1 = math.sqrt(float(np.sum(w * res.tau1**2)) / (t[-1] - t[0]))
    assert red.tau1_rms == pytest.approx(rms1, rel=1e-13)
    assert red.tau2_peak == pytest.approx(np.max(np.abs(res.tau2)), rel=1e-15)
    assert red.w1_peak == pytest.approx(np.max(np.abs(res.w1)), rel=1e-15)
    ratios = [2.0 / red.tau1_peak, 1.0 / red.tau2_peak, 200.0 / red.w1_peak,
              150.0 / red.w2_peak, 1.0 / rms1]
    assert red.margin == pytest.approx(min(ratios), rel=1e-13)


def test_drive_reductions_old_call_warns_and_agrees() -> None:
    """The old call ``drive_reductions(t, drives, series)`` and dict access still work one
    release, with a DeprecationWarning naming the new spelling, and give the same bits."""
    d1 = Drive(gear=20.0, torque_max=2.0, speed_max=200.0)
    d2 = Drive(gear=12.0, torque_max=1.0)
    t = np.linspace(0, 1, 51)
    res = rrplane.inverse_dynamics(Arm(**ARM, drives=(d1, d2)), Platform.rotating(1.0),
                                   rrplane.Cycloidal(1.0, 2.0, 2 * math.pi), t)
    new = rrplane.drive_reductions(res)
    with pytest.warns(DeprecationWarning, match=r"drive_reductions\(result\)"):
        old = rrplane.drive_reductions(t, (d1, d2), {k: getattr(res, k)
                                                     for k in ("tau1", "tau2", "w1", "w2")})
    with pytest.warns(DeprecationWarning, match=r"\.margin"):
        assert old["margin"] == new.margin
    for k in rrplane.DRIVE_REDUCTIONS:
        np.testing.assert_array_equal(getattr(old, k), getattr(new, k))
    with pytest.raises(rrplane.ParameterError, match="no drive trains"):
        rrplane.drive_reductions(rrplane.inverse_dynamics(Arm(**ARM), Platform.fixed(),
                                                          rrplane.Cycloidal(1.0, 2.0, 1.0), t))
    with pytest.raises(rrplane.ParameterError, match="expected an InverseResult"):
        rrplane.drive_reductions({"tau1": 1.0})
    sim = rrplane.simulate(Arm(**ARM), Platform.fixed(), None, t)
    with pytest.raises(rrplane.ParameterError, match="SimulationResult: expected an InverseResult"):
        rrplane.drive_reductions(sim, (d1, d2))  # not read as the old call's times


@pytest.mark.parametrize(("kw", "name", "value"), [
    ({"gear": 0.0}, "gear", "0"), ({"gear": -2.0}, "gear", "-2"),
    ({"gear": math.inf}, "gear", "inf"), ({"gear": math.nan}, "gear", "NaN"),
    ({"rotor_inertia": -1e-4}, "rotor_inertia", "-0.0001"),
    ({"viscous": -1.0}, "viscous", "-1"), ({"coulomb": -0.5}, "coulomb", "-0.5"),
    ({"efficiency": 0.0}, "efficiency", "0"), ({"efficiency": 1.2}, "efficiency", "1.2"),
    ({"torque_max": 0.0}, "torque_max", "0"), ({"speed_max": -3.0}, "speed_max", "-3"),
    ({"torque_rms_max": math.nan}, "torque_rms_max", "NaN"),
])
def test_bad_drive_parameters(kw: dict[str, float], name: str, value: str) -> None:
    with pytest.raises(ParameterError, match=rf"^{name} = {value}") as e:
        Drive(**kw)
    assert e.value.name == name


def test_drives_argument_and_unsupported_combinations() -> None:
    with pytest.raises(ParameterError, match="drives"):
        Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(),))
    with pytest.raises(ParameterError, match="drives"):
        Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(), 3.0))
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(gear=2.0), Drive()))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    # loads with drives are computed since docs/theory.md §15.8 (was refused; see the
    # angular-momentum test below)
    with pytest.raises(ParameterError, match="free"):
        rrplane.inverse_dynamics(arm, Platform.free(10.0, omega=1.0), law, [0.0, 0.5])


def test_broadcast_drive_parameters() -> None:
    gears = np.array([10.0, 20.0, 40.0])
    arm = Arm(**ARM, drives=(Drive(gear=gears, rotor_inertia=1e-4), Drive(gear=5.0)))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0, 1, 11)
    res = rrplane.inverse_dynamics(arm, Platform.fixed(), law, t)
    assert res.tau1 is not None and res.tau1.shape == (3, 11)
    for i, n in enumerate(gears):
        one = rrplane.inverse_dynamics(
            Arm(**ARM, drives=(Drive(gear=float(n), rotor_inertia=1e-4), Drive(gear=5.0))),
            Platform.fixed(), law, t)
        np.testing.assert_array_equal(res.tau1[i], one.tau1[0] if one.tau1.ndim > 1 else one.tau1)


@pytest.mark.parametrize("platform", [Platform.fixed(), Platform.rotating(1.1),
                                      Platform(0.6, 0.8, (0.0, -9.81))],
                         ids=["fixed", "rotating", "rotating-offset-field"])
def test_motor_work_equals_the_change_of_h_with_rotors(platform: Platform) -> None:
    # No friction, efficiency 1, constant rate: H (with the rotors' share, §15.5) changes by the
    # motors' work; a core H without the rotors, or accelerations without them, would not.
    drives = (Drive(gear=30.0, rotor_inertia=4e-4), Drive(gear=20.0, rotor_inertia=2e-4))
    arm = Arm(**ARM, drives=drives)
    ts = np.linspace(0.0, 2.0, 9)
    torque = rrplane.SampledTorque(ts, 3.0 * np.sin(3 * ts), -1.5 * np.cos(2 * ts),
                                   interpolation="cubic")
    t = np.linspace(0.0, 2.0, 41)
    r = rrplane.simulate(arm, platform, torque, t, q0=(0.2, -0.4), dq0=(0.5, -1.0), rtol=1e-13,
                         atol=1e-13)
    assert np.max(np.abs(r.work)) > 1.0
    np.testing.assert_allclose(r.work, r.H - r.H[0], rtol=0, atol=1e-10)
    # The rotors matter: the same torques move the arm without them differently.
    plain = rrplane.simulate(Arm(**ARM), platform, torque, t, q0=(0.2, -0.4), dq0=(0.5, -1.0),
                             rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(plain.phi1 - r.phi1)) > 1e-3


def test_simulate_with_rotors_against_scipy_on_the_sympy_equations() -> None:
    # Independent integration: SciPy's DOP853 on (M_arm + M_rotors) phi'' = Q - h, with M and h
    # from the SymPy Lagrangians (rrplane.symbolic.derive, derive_drives), general platform.
    scipy_integrate = pytest.importorskip("scipy.integrate")
    sp = symbolic.sp
    plat = Platform(0.7, 1.5, (0.3, -9.81), omega_dot=-0.2)
    eq = symbolic.derive("general")
    rot = symbolic.derive_drives("general")
    dv = {"n1": 30.0, "n2": 20.0, "Jr1": 4e-4, "Jr2": 2e-4}
    arm_v = {"l1": ARM["l1"], "l2": ARM["l2"], "m1": ARM["m1"], "m2": ARM["m2"], "c1": ARM["c1"],
             "c2": ARM["c2"], "J1": ARM["J1"], "J2": ARM["J2"], "mp": ARM["payload"]}
    q1 = sp.expand(eq.Q1 + rot[0])
    q2 = sp.expand(eq.Q2 + rot[1])
    S = {n: sp.Symbol(n, real=True) for n in
         ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2", "W", "dW")}
    fixed = {sp.Symbol(k, real=True): v for k, v in {**arm_v, **dv, "dW": -0.2, "R": 1.5,
                                                       "gx": 0.3, "gy": -9.81}.items()}
    q1, q2 = q1.subs(fixed), q2.subs(fixed)
    acc = (S["ddphi1"], S["ddphi2"])
    mass = [[sp.diff(q, a) for a in acc] for q in (q1, q2)]
    bias = [q.subs({a: 0 for a in acc}) for q in (q1, q2)]
    args = (S["phi1"], S["phi2"], S["dphi1"], S["dphi2"], S["W"])
    fm = sp.lambdify(args, mass)
    fb = sp.lambdify(args, bias)

    def torques(t: float) -> tuple[float, float]:
        return 2.0 * math.sin(3 * t), -1.0 * math.cos(2 * t)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        w = 0.7 - 0.2 * t
        m1, m2 = torques(t)
        qv = np.array([m1 - m2, m2])  # Q1 = M1 - M2, Q2 = M2
        a = np.linalg.solve(np.array(fm(*y, w), dtype=float), qv - np.array(fb(*y, w), dtype=float))
        return [y[2], y[3], a[0], a[1]]

    t = np.linspace(0.0, 1.5, 16)
    ref = scipy_integrate.solve_ivp(rhs, (0, 1.5), [0.2, -0.4, 0.5, -1.0], method="DOP853",
                                    t_eval=t, rtol=1e-12, atol=1e-12)
    ts = np.linspace(0.0, 1.5, 3001)
    m1s, m2s = 2.0 * np.sin(3 * ts), -1.0 * np.cos(2 * ts)
    arm = Arm(**ARM, drives=(Drive(gear=30.0, rotor_inertia=4e-4),
                             Drive(gear=20.0, rotor_inertia=2e-4)))
    r = rrplane.simulate(arm, plat, rrplane.SampledTorque(ts, m1s, m2s, interpolation="cubic"), t,
                         q0=(0.2, -0.4), dq0=(0.5, -1.0), rtol=1e-12, atol=1e-12)
    # The sampled torque's cubic interpolation (3001 samples) differs from the exact sines by
    # ~1e-11 N m; the trajectories agree far below the rotors' effect (checked > 1e-3 above).
    assert np.max(np.abs(r.phi1 - ref.y[0])) < 1e-8
    assert np.max(np.abs(r.phi2 - ref.y[1])) < 1e-8


def test_simulate_refuses_planned_torques_with_drives() -> None:
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(gear=2.0, rotor_inertia=1e-3), Drive()))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    with pytest.raises(ParameterError, match="Feedforward"):
        rrplane.simulate(arm, Platform.fixed(), rrplane.Feedforward(law), [0.0, 0.5])


def test_overflowing_gear_is_a_nonfinite_error() -> None:
    # A valid but extreme gear overflows the rotor's speed: a NonFiniteError naming the output
    # (found by the adversarial fuzz: it was a NaN motor torque).
    arm = Arm(1.0, 0.8, 1.0, 0.5, drives=(Drive(gear=1.7976931348623157e308, viscous=1.0),
                                          Drive()))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
    with pytest.raises(rrplane.NonFiniteError, match="tau1|w1"):
        rrplane.inverse_dynamics(arm, Platform.rotating(0.5), law, np.linspace(0, 1, 5))


@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_loads_with_rotors_balance_the_angular_momentum_about_the_axis(frame: str) -> None:
    """docs/theory.md §15.8: with I_p = 0 and no field, int M0 dt over the motion equals the
    change of the angular momentum about the platform's axis of the bars (from
    rrplane.kinematics: m (x vy - y vx) of each centre and J theta' of each bar), the payload
    and the rotors' spins J_r Omega (Simpson's rule on a fine grid)."""
    from scipy.integrate import simpson

    d1 = Drive(gear=50.0, rotor_inertia=3e-4)
    d2 = Drive(gear=30.0, rotor_inertia=2e-4)
    arm = Arm(0.9, 0.7, 1.5, 0.8, payload=0.3, drives=(d1, d2))
    platform = Platform(1.3, 2.0)
    law = rrplane.PointToPoint(1.0, -1.5, 1.2, profile="poly4567", phi10=0.2, phi20=0.5)
    t = np.linspace(0.0, 1.2, 4001)
    r = rrplane.inverse_dynamics(arm, platform, law, t, frame=frame, loads=True)
    k = rrplane.kinematics(arm, platform, law, t, axes="inertial")
    s = law.states(t)
    w = 1.3

    def moment(name: str, m: float) -> np.ndarray:
        p = k.point(name)
        return m * (p.x * p.vy - p.y * p.vx)

    j1, j2 = 1.5 * 0.9**2 / 12, 0.8 * 0.7**2 / 12
    spin1 = 3e-4 * (w + 50.0 * s.dphi1)
    spin2 = 2e-4 * (w + s.dphi1 + 30.0 * (s.dphi2 - s.dphi1))
    L = (moment("C1", 1.5) + moment("C2", 0.8) + moment("B", 0.3) + j1 * (s.dphi1 + w)
         + j2 * (s.dphi2 + w) + spin1 + spin2)
    bare = rrplane.inverse_dynamics(Arm(0.9, 0.7, 1.5, 0.8, payload=0.3), platform, law, t,
                                    frame=frame, loads=True)
    # up to a few instants within the move (the rotors spin fastest there; a rest-to-rest move
    # ends with their spin where it started)
    for k in (1000, 2000, 3000, 4000):
        impulse = simpson(r.loads.M0[: k + 1], x=t[: k + 1])
        assert impulse == pytest.approx(L[k] - L[0], rel=1e-9, abs=1e-12 * np.max(np.abs(L)))
        # without the rotors' share the balance misses their spin change
        rotors = (spin1[k] - spin1[0]) + (spin2[k] - spin2[0])
        assert simpson(bare.loads.M0[: k + 1], x=t[: k + 1]) == pytest.approx(
            L[k] - L[0] - rotors, rel=1e-9, abs=1e-12 * np.max(np.abs(L)))
        if k < 4000:  # a share a thousand times the tolerance: the check sees it
            assert abs(rotors) > 1e-6 * np.max(np.abs(L))
    np.testing.assert_array_equal(r.loads.Fx, bare.loads.Fx)  # the force is the bars'
