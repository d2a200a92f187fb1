"""A free platform (docs/theory.md §13) against oracles that share no code with the core.

* Pinocchio's ABA on the chain platform joint + two bars with a platform body of inertia Ip,
  integrated by SciPy's DOP853 (``tests/oracles/pinocchio_free.py``): the states agree to 1e-9
  of each series' peak over a motion at tight tolerances.
* Conservation, with the momentum and energy computed by Pinocchio from the core's states:
  without field and platform torque, the total angular momentum about the axis is constant to
  1e-10 over 10 s (hinge on the axis or off it), and the total energy changes by exactly the
  motors' work (constant torques: M1 dphi1 + M2 d(phi2 - phi1), a closed form).
* The SymPy derivation of the three-coordinate Lagrangian (``rrplane.symbolic.derive_free``):
  the core's inverse dynamics on a free platform satisfies its three equations at every output
  time, and the free platform's rate follows its momentum row.
* Properties over free platforms x torque sources x arm options (hypothesis).
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rrplane
from rrplane.errors import PlatformSpecError
from rrplane.model.build import make_platform

pin = pytest.importorskip("pinocchio")
from oracles.pinocchio_free import FreeArm, momentum_energy, simulate_free  # noqa: E402

TIGHT = {"method": "dopri5", "rtol": 1e-12, "atol": 1e-12}
#: Largest differences measured (for the report); filled by the tests.
MEASURED: dict[str, float] = {}


def _arm(a: FreeArm) -> rrplane.Arm:
    return rrplane.Arm(a.l1, a.l2, a.m1, a.m2, c1=a.c1, c2=a.c2, J1=a.J1, J2=a.J2,
                       payload=a.payload)


def _platform(a: FreeArm, omega: float) -> rrplane.Platform:
    return rrplane.Platform.free(a.inertia, omega=omega, radius=a.radius, gravity=a.gravity)


def _constant(m1: float, m2: float, t: np.ndarray) -> rrplane.SampledTorque:
    return rrplane.SampledTorque([t[0], t[-1]], [m1, m1], [m2, m2])


CASES = {
    "on_axis": FreeArm(1.0, 0.8, 1.0, 0.5, 0.5, 0.4, 1 / 12, 0.5 * 0.64 / 12, 0.0, 0.0, 2.0),
    "offset_payload": FreeArm(1.1, 0.7, 1.3, 0.6, 0.4, 0.5, 0.2, 0.03, 0.25, 0.8, 1.5),
    "offset_field": FreeArm(0.9, 0.9, 1.0, 1.0, 0.45, 0.45, 0.07, 0.07, 0.1, 0.5, 4.0,
                            (0.3, -9.81)),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_states_match_pinocchio_aba(name: str) -> None:
    a = CASES[name]
    t = np.linspace(0.0, 2.0, 41)
    torques = (0.4, 1.2, -0.3)  # tau, M1, M2
    phi0, w0, dphi0 = (0.3, 1.1), 0.7, (0.2, -0.5)
    core = rrplane.simulate(_arm(a), _platform(a, w0), _constant(*torques[1:], t), t,
                            q0=phi0, dq0=dphi0, platform_torque=torques[0], **TIGHT)
    ref = simulate_free(a, torques, t, phi0, w0, dphi0)
    worst = 0.0
    for key, series in ref.items():
        got = getattr(core, key)
        scale = max(float(np.max(np.abs(series))), 1e-3)
        rel = float(np.max(np.abs(got - series))) / scale
        worst = max(worst, rel)
        assert rel <= 1e-9, (key, rel)
    MEASURED[f"pinocchio_aba_{name}"] = worst


@pytest.mark.parametrize("radius", [0.0, 0.6])
def test_momentum_is_conserved_and_energy_changes_by_the_motors_work(radius: float) -> None:
    a = FreeArm(1.0, 0.8, 1.2, 0.7, 0.5, 0.4, 0.1, 0.04, 0.2, radius, 1.3)
    t = np.linspace(0.0, 10.0, 201)
    m1, m2 = 0.3, -0.2
    core = rrplane.simulate(_arm(a), _platform(a, 0.9), _constant(m1, m2, t), t,
                            q0=(0.2, 1.0), dq0=(0.3, -0.4), **TIGHT)
    values = [momentum_energy(a, core.theta[j], (core.phi1[j], core.phi2[j]), core.omega[j],
                              (core.dphi1[j], core.dphi2[j])) for j in range(t.size)]
    momentum, energy = (np.array(v) for v in zip(*values))
    drift = float(np.max(np.abs(momentum - momentum[0]))) / abs(momentum[0])
    assert drift <= 1e-10, drift
    work = m1 * (core.phi1 - core.phi1[0]) + m2 * ((core.phi2 - core.phi2[0])
                                                   - (core.phi1 - core.phi1[0]))
    scale = float(np.max(np.abs(energy)))
    energy_err = float(np.max(np.abs((energy - energy[0]) - work))) / scale
    assert energy_err <= 1e-10, energy_err
    # The core's own energy and work series, against the same closed form.
    assert np.max(np.abs(core.H - energy)) <= 1e-12 * scale
    assert np.max(np.abs(core.work - work)) <= 1e-10 * scale
    MEASURED[f"momentum_drift_R{radius}"] = drift
    MEASURED[f"energy_vs_work_R{radius}"] = energy_err


def _sympy_rows(a: FreeArm, theta: float, w: float, phi: tuple[float, float],
                dphi: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    from rrplane.symbolic import free_equations

    mass, rest = free_equations()(theta, phi[0], phi[1], w, dphi[0], dphi[1], a.radius,
                                  a.gravity[0], a.gravity[1], a.inertia, a.l1, a.l2, a.m1,
                                  a.m2, a.c1, a.c2, a.J1, a.J2, a.payload)
    return np.array(mass, dtype=float), np.array(rest, dtype=float).reshape(3)


@pytest.mark.parametrize("name", ["offset_payload", "offset_field"])
def test_inverse_dynamics_satisfies_the_sympy_lagrangian(name: str) -> None:
    pytest.importorskip("sympy")
    a = CASES[name]
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 51)
    tau = 0.7
    res = rrplane.inverse_dynamics(_arm(a), _platform(a, 0.5), law, t, platform_torque=tau)
    st = law.states(t)
    worst_m = worst_w = 0.0
    for j in range(0, t.size, 5):
        phi, dphi = (st.phi1[j], st.phi2[j]), (st.dphi1[j], st.dphi2[j])
        acc = np.array([st.ddphi1[j], st.ddphi2[j]])
        mass, rest = _sympy_rows(a, res.theta[j], res.omega[j], phi, dphi)
        wd = (tau - rest[0] - mass[0, 1:] @ acc) / mass[0, 0]
        q = mass[1:] @ np.concatenate([[wd], acc]) + rest[1:]
        expected = np.array([q[0] + q[1], q[1]])
        scale = max(abs(res.M1).max(), abs(res.M2).max())
        worst_m = max(worst_m, float(np.max(np.abs(expected - [res.M1[j], res.M2[j]]))) / scale)
    assert worst_m <= 1e-10, worst_m
    # The rate follows the momentum row of the SymPy mass matrix: L' = tau + field torque.
    if a.gravity == (0.0, 0.0):
        ls = []
        for j in range(t.size):
            mass, _ = _sympy_rows(a, res.theta[j], res.omega[j], (st.phi1[j], st.phi2[j]),
                                  (st.dphi1[j], st.dphi2[j]))
            ls.append(mass[0] @ [res.omega[j], st.dphi1[j], st.dphi2[j]])
        expected_l = ls[0] + tau * (t - t[0])
        worst_w = float(np.max(np.abs(np.array(ls) - expected_l))) / max(abs(ls[0]), 1.0)
        assert worst_w <= 1e-11, worst_w
    else:
        # With a field the platform's row is integrated (SciPy, the SymPy row) along the law.
        from scipy.integrate import solve_ivp

        def rhs(tt: float, y: np.ndarray) -> np.ndarray:
            x = law.states(np.array([tt]))
            mass, rest = _sympy_rows(a, y[0], y[1], (x.phi1[0], x.phi2[0]),
                                     (x.dphi1[0], x.dphi2[0]))
            acc = np.array([x.ddphi1[0], x.ddphi2[0]])
            return np.array([y[1], (tau - rest[0] - mass[0, 1:] @ acc) / mass[0, 0]])

        sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, 0.5], method="DOP853", t_eval=t,
                        rtol=1e-12, atol=1e-12)
        worst_w = max(float(np.max(np.abs(res.theta - sol.y[0]))) / np.max(np.abs(sol.y[0])),
                      float(np.max(np.abs(res.omega - sol.y[1]))) / np.max(np.abs(sol.y[1])))
        assert worst_w <= 1e-9, worst_w
    MEASURED[f"sympy_inverse_{name}"] = max(worst_m, worst_w)


def test_the_sympy_equations_integrated_by_scipy_match_the_simulation() -> None:
    from scipy.integrate import solve_ivp

    a = CASES["offset_field"]
    t = np.linspace(0.0, 1.5, 31)
    tau, m1, m2 = -0.5, 2.0, 0.4
    core = rrplane.simulate(_arm(a), _platform(a, 0.3), _constant(m1, m2, t), t,
                            q0=(0.5, -0.4), dq0=(0.0, 0.6), platform_torque=tau, **TIGHT)

    def rhs(_t: float, y: np.ndarray) -> np.ndarray:
        mass, rest = _sympy_rows(a, y[0], y[3], (y[1], y[2]), (y[4], y[5]))
        acc = np.linalg.solve(mass, np.array([tau, m1 - m2, m2]) - rest)
        return np.concatenate([y[3:], acc])

    sol = solve_ivp(rhs, (t[0], t[-1]), [0.0, 0.5, -0.4, 0.3, 0.0, 0.6], method="DOP853",
                    t_eval=t, rtol=1e-13, atol=1e-13)
    worst = 0.0
    for i, key in enumerate(("theta", "phi1", "phi2", "omega", "dphi1", "dphi2")):
        scale = max(float(np.max(np.abs(sol.y[i]))), 1e-3)
        worst = max(worst, float(np.max(np.abs(getattr(core, key) - sol.y[i]))) / scale)
    assert worst <= 1e-9, worst
    MEASURED["sympy_scipy_forward"] = worst


def test_inverse_torques_drive_the_free_platform_along_the_law() -> None:
    # The free inverse's torques, sampled densely and applied on the same free platform,
    # reproduce the law and the platform's rate (to the interpolation's error).
    a = CASES["offset_payload"]
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    fine = np.linspace(0.0, 1.0, 4001)
    inv = rrplane.inverse_dynamics(_arm(a), _platform(a, 0.4), law, fine)
    t = fine[::200]
    sim = rrplane.simulate(_arm(a), _platform(a, 0.4),
                           rrplane.SampledTorque(fine, inv.M1, inv.M2, interpolation="cubic"), t,
                           **TIGHT)
    st = law.states(t)
    assert np.max(np.abs(sim.phi1 - st.phi1)) < 1e-6
    assert np.max(np.abs(sim.phi2 - st.phi2)) < 1e-6
    assert np.max(np.abs(sim.omega - inv.omega[::200])) < 1e-6
    assert np.max(np.abs(sim.theta - inv.theta[::200])) < 1e-6


def test_a_heavy_free_platform_behaves_like_a_prescribed_one() -> None:
    # Feedforward planned for a constant-rate platform, applied on a free one: the rate wanders
    # by about the arm's momentum over Ip, so a very heavy platform follows the plan.
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0)
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 21)
    ff = rrplane.Feedforward(law, platform=rrplane.Platform.rotating(0.5))
    for ip, bound in ((1e3, 1e-2), (1e7, 1e-6)):
        sim = rrplane.simulate(arm, rrplane.Platform.free(ip, omega=0.5), ff, t, **TIGHT)
        assert np.max(np.abs(sim.omega - 0.5)) < bound
        assert np.max(np.abs(sim.theta - 0.5 * t)) < bound
    # And a light one does not: the arm's reaction turns it measurably.
    light = rrplane.simulate(arm, rrplane.Platform.free(0.5, omega=0.5), ff, t, **TIGHT)
    assert np.max(np.abs(light.omega - 0.5)) > 0.1


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    inertia=st.floats(0.2, 20.0),
    radius=st.sampled_from([0.0, 0.4, 1.5]),
    omega=st.floats(-2.0, 2.0),
    payload=st.sampled_from([0.0, 0.3]),
    general=st.booleans(),
    source=st.sampled_from(["none", "sampled", "feedforward", "tracking"]),
)
def test_properties_over_sources_and_arms(inertia: float, radius: float, omega: float,
                                          payload: float, general: bool, source: str) -> None:
    c2, j2 = (0.3, 0.05) if general else (0.4, 0.8 * 0.64 / 12)
    a = FreeArm(1.0, 0.8, 1.0, 0.8, 0.5, c2, 1 / 12, j2, payload, radius, inertia)
    law = rrplane.Cycloidal(0.8, -1.2, 2 * np.pi)
    t = np.linspace(0.0, 1.5, 31)
    torque: rrplane.model.TorqueSource = {
        "none": None,
        "sampled": rrplane.SampledTorque(t, np.sin(3 * t), 0.5 * np.cos(2 * t),
                                         interpolation="cubic"),
        "feedforward": rrplane.Feedforward(law, platform=rrplane.Platform.rotating(omega)),
        "tracking": rrplane.Tracking(law, kp=100.0, kd=20.0),
    }[source]
    sim = rrplane.simulate(_arm(a), _platform(a, omega), torque, t, q0=(0.0, 0.0),
                           dq0=(0.1, -0.2), **TIGHT)
    # The motors act between the platform and the arm: the momentum about the axis is theirs
    # to exchange, never to change (Pinocchio's momentum of the core's states).
    momentum = [momentum_energy(a, sim.theta[j], (sim.phi1[j], sim.phi2[j]), sim.omega[j],
                                (sim.dphi1[j], sim.dphi2[j]))[0] for j in range(0, t.size, 6)]
    scale = max(abs(momentum[0]), inertia * 0.1)
    assert np.max(np.abs(np.array(momentum) - momentum[0])) <= 1e-9 * scale
    # Energy balance: H - H0 is the drives' work.
    h_scale = max(float(np.max(np.abs(sim.H))), 1e-3)
    assert np.max(np.abs(sim.H - sim.H[0] - sim.work)) <= 1e-9 * h_scale
    assert sim.theta[0] == 0.0 and sim.omega[0] == omega
    if source == "tracking":
        # Exact free model: the error from e(0) = (0, 0) - law(0) = 0, e'(0) = (0.1, -0.2)
        # - law'(0) obeys e'' + 20 e' + 100 e = 0: e = e'(0) t exp(-10 t).
        st_ = law.states(t)
        e1 = st_.phi1 - sim.phi1
        e0 = st_.dphi1[0] - 0.1
        assert np.max(np.abs(e1 - e0 * t * np.exp(-10 * t))) < 1e-8


def test_results_of_prescribed_platforms_have_no_platform_series() -> None:
    t = np.linspace(0.0, 0.5, 5)
    sim = rrplane.simulate(rrplane.Arm(1, 1, 1, 1), rrplane.Platform.rotating(1.0), None, t)
    assert sim.theta is None and sim.omega is None


def test_batched_free_platforms_broadcast() -> None:
    t = np.linspace(0.0, 1.0, 11)
    ip = np.array([0.5, 2.0, 8.0])
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    res = rrplane.inverse_dynamics(rrplane.Arm(1, 1, 1, 1), rrplane.Platform.free(ip), law, t)
    assert res.omega is not None and res.omega.shape == (3, 11)
    for i, v in enumerate(ip):
        one = rrplane.inverse_dynamics(rrplane.Arm(1, 1, 1, 1), rrplane.Platform.free(v), law, t)
        assert np.array_equal(one.M1, res.M1[i]) and np.array_equal(one.omega, res.omega[i])
    # Heavier platforms wander less (the arm turns counter-clockwise: the platform goes back).
    assert np.all(np.diff(np.max(np.abs(res.omega), axis=1)) < 0)


# ---- bad input ----

@pytest.mark.parametrize("value", [-1.0, 0.0, float("nan"), float("inf")])
def test_free_platform_needs_a_positive_finite_inertia(value: float) -> None:
    with pytest.raises(rrplane.ParameterError, match="inertia"):
        rrplane.Platform.free(value)


def test_negative_inertia_is_refused_everywhere() -> None:
    with pytest.raises(rrplane.ParameterError, match="inertia = -2"):
        rrplane.Platform(inertia=-2.0)
    with pytest.raises(rrplane.ParameterError, match="inertia"):
        rrplane.Platform(inertia=float("nan"))


@pytest.mark.parametrize("name,value", [("omega_dot", 0.1), ("spin_duration", 2.0),
                                        ("central_mu", 1e14)])
def test_a_free_platform_refuses_a_rate_law(name: str, value: float) -> None:
    with pytest.raises(rrplane.ParameterError, match=name):
        rrplane.Platform(radius=1e7, inertia=1.0, kind="free", **{name: value})


@pytest.mark.parametrize("values", [{"spin_duration": 1.0}, {"omega_dot": 0.2},
                                    {"altitude": 4e5}, {}])
def test_make_platform_free_refuses_rate_presets(values: dict[str, float]) -> None:
    with pytest.raises(PlatformSpecError):
        make_platform("free", {"inertia": 1.0, **values} if values else values)


def test_make_platform_builds_a_free_platform() -> None:
    p = make_platform("free", {"inertia": 3.0, "omega": 0.5, "radius": 0.2,
                               "gravity": (0.0, -1.0)})
    assert p.kind == "free" and p.inertia == 3.0 and p.omega == 0.5
    assert dict(p.recipe) == {"inertia": 3.0, "omega": 0.5, "radius": 0.2,
                              "gravity": (0.0, -1.0)}


def test_free_combinations_that_cannot_work_are_refused() -> None:
    arm, law = rrplane.Arm(1, 1, 1, 1), rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 5)
    free = rrplane.Platform.free(1.0)
    with pytest.raises(rrplane.ParameterError, match="Feedforward on a free platform"):
        rrplane.simulate(arm, free, rrplane.Feedforward(law), t)
    with pytest.raises(rrplane.ParameterError, match="free model needs a free platform"):
        rrplane.simulate(arm, rrplane.Platform.fixed(), rrplane.Tracking(law, 1.0, 1.0,
                                                                         platform=free), t)
    with pytest.raises(rrplane.ParameterError, match="platform_torque"):
        rrplane.simulate(arm, rrplane.Platform.fixed(), None, t, platform_torque=1.0)
    with pytest.raises(rrplane.ParameterError, match="platform_torque"):
        rrplane.inverse_dynamics(arm, rrplane.Platform.fixed(), law, t, platform_torque=1.0)
    with pytest.raises(rrplane.ParameterError, match="platform_torque"):
        rrplane.simulate(arm, free, None, t, platform_torque=float("nan"))
    with pytest.raises(rrplane.ParameterError, match="frame"):
        rrplane.inverse_dynamics(arm, free, law, t, frame="platform")
    with pytest.raises(rrplane.ParameterError, match="must be a law"):
        rrplane.inverse_dynamics(arm, free, law.states(t), t)
    with pytest.raises(rrplane.ParameterError, match="M0"):
        rrplane.PlatformTorque(t, [0.0, 1.0, float("inf"), 0.0, 0.0])


def test_sampled_platform_torque_matches_constant() -> None:
    arm = rrplane.Arm(1, 1, 1, 1)
    t = np.linspace(0.0, 1.0, 11)
    free = rrplane.Platform.free(2.0, omega=0.1)
    a = rrplane.simulate(arm, free, None, t, platform_torque=0.8, **TIGHT)
    b = rrplane.simulate(arm, free, None, t,
                         platform_torque=rrplane.PlatformTorque([0.0, 5.0], [0.8, 0.8]), **TIGHT)
    assert np.array_equal(a.omega, b.omega)
    # The drive is the only external torque about the axis: L(t) = L0 + tau t (Pinocchio's
    # momentum of the core's states).
    fa = FreeArm(1.0, 1.0, 1.0, 1.0, 0.5, 0.5, 1 / 12, 1 / 12, 0.0, 0.0, 2.0)
    momentum = np.array([momentum_energy(fa, a.theta[j], (a.phi1[j], a.phi2[j]), a.omega[j],
                                         (a.dphi1[j], a.dphi2[j]))[0] for j in range(t.size)])
    assert np.max(np.abs(momentum - (momentum[0] + 0.8 * t))) < 1e-11


def test_cli_writes_the_free_platform_series(tmp_path: object) -> None:
    import csv
    from pathlib import Path

    from rrplane.cli import main

    out = Path(str(tmp_path)) / "s.csv"
    main(["simulate", "--platform", "free", "--inertia", "2", "--omega", "0.5", "--torque",
          "tracking", "--out", str(out)])
    rows = list(csv.DictReader(out.open()))
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.array([float(r["t (s)"]) for r in rows])
    ref = rrplane.simulate(rrplane.Arm(1, 1, 1, 1), rrplane.Platform.free(2.0, omega=0.5),
                           rrplane.Tracking(law, kp=100.0, kd=20.0), t)
    assert ref.omega is not None
    assert np.allclose([float(r["omega (rad/s)"]) for r in rows], ref.omega, rtol=0, atol=1e-12)
