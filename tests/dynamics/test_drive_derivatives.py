"""Derivatives through the drive trains (``inverse_dynamics(Arm(..., drives=...), ...,
wrt=...)``, docs/theory.md §18.2): ``grad[name].tau1/.tau2`` (motor side) and the joint-side
``M1 M2`` with the rotors, with respect to the arm's, platform's, law's and joint states'
names and the drives' ``gear rotor_inertia viscous coulomb efficiency``, against:

* central differences of the values with one Richardson step (``(4 D(h/2) - D(h)) / 3``,
  ``h = 1e-3 max(|p|, 1)``, 1e-7 of the largest derivative plus the outputs' scale over the
  parameter's), over the cross product of the drive's components (gear, rotor inertia,
  viscous and Coulomb friction, efficiency each present or not), with samples chosen away from
  the switching surfaces (a rotor at rest, an ideal motor torque of zero: there the torque's
  efficiency branch and the friction's sign jump, and the derivative is the branch's);
* SymPy: the arm's torques of ``rrplane.symbolic.derive("general")`` plus the rotors' of
  ``derive_drives("general")`` (their own Lagrangian), mapped to the motor side with the
  efficiency branch of each sample, differentiated symbolically (1e-11);
* the mass matrix with the rotors': ``dQ_i/dddphi_j = M_ij + Mr_ij``, ``Mr`` of §15.2 by hand.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable

import mpmath
import numpy as np
import pytest
import sympy as sp

import rrplane
from oracles.differences import one_sided, richardson
from rrplane import symbolic as S

FD_TOL = 1e-7
SYMPY_TOL = 1e-11
T = np.array([0.3, 0.7, 1.2, 1.6, 2.1])
ARM_V = dict(l1=1.1, l2=0.8, m1=2.0, m2=0.9, c1=0.45, c2=0.35, J1=0.25, J2=0.06, payload=0.3)
PLATFORM = rrplane.Platform(0.7, 1.3, (0.4, -9.81), omega_dot=-0.2, inertia=5.0)
STATE_NAMES = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")
FIELDS = ("gear", "rotor_inertia", "viscous", "coulomb", "efficiency")
#: Each component's value when present (absent: the default of an ideal direct drive).
PRESENT = [dict(gear=50.0, rotor_inertia=2e-4, viscous=0.01, coulomb=0.05, efficiency=0.8),
           dict(gear=30.0, rotor_inertia=1e-4, viscous=0.02, coulomb=0.03, efficiency=0.7)]
OUTPUTS = ("M1", "M2", "Fx", "Fy", "Mz", "M0", "tau1", "tau2")
DEFAULT = dict(gear=1.0, rotor_inertia=0.0, viscous=0.0, coulomb=0.0, efficiency=1.0)


def states() -> rrplane.JointStates:
    """Rates bounded away from zero (rotor 1: dphi1 > 0.5; rotor 2: dphi2 - dphi1 < -0.4)."""
    t = T
    return rrplane.JointStates(0.3 + 0.9 * t, -0.5 + 0.2 * t + 0.1 * np.sin(t),
                               0.9 + 0.3 * np.sin(1.3 * t), 0.2 + 0.1 * np.cos(t),
                               1.5 * np.cos(0.8 * t), -1.1 + 0.4 * np.sin(t))


def drive_values(mask: tuple[bool, ...]) -> dict[str, float]:
    """Table names (``gear1`` ...) of the drives with the components of ``mask`` present."""
    return {f"{f}{j + 1}": (PRESENT[j][f] if on else DEFAULT[f])
            for j in range(2) for f, on in zip(FIELDS, mask)}


def build(v: dict[str, float], motion: object) -> tuple[rrplane.Arm, object]:
    drives = tuple(rrplane.Drive(**{f: v[f"{f}{j}"] for f in FIELDS}) for j in (1, 2))
    arm = rrplane.Arm(**{k: v[k] for k in ARM_V}, drives=drives)
    return arm, motion


def outputs(v: dict[str, float], motion: object, frame: str) -> np.ndarray:
    arm, m = build(v, motion)
    r = rrplane.inverse_dynamics(arm, PLATFORM, m, T, frame=frame, loads=True)  # type: ignore[arg-type]
    assert r.loads is not None and r.tau1 is not None and r.tau2 is not None
    return np.stack([r.M1, r.M2, r.loads.Fx, r.loads.Fy, r.loads.Mz, r.loads.M0, r.tau1,
                     r.tau2])


def check(label: str, got: np.ndarray, want: np.ndarray, floor: float, tol: float) -> float:
    bound = float(np.max(np.abs(want))) + floor
    err = float(np.max(np.abs(got - want)))
    assert err <= tol * bound, f"{label}: {got} vs {want} (error {err:e}, bound {tol * bound:e})"
    return err / bound if bound > 0 else 0.0


def away_from_switching(v: dict[str, float], motion: object) -> None:
    """The differences' premise: no sample has a rotor near rest or an ideal motor torque
    near zero (each above 2 % of its largest, far beyond the steps' reach)."""
    arm, m = build(v, motion)
    r = rrplane.inverse_dynamics(arm, PLATFORM, m, T)  # type: ignore[arg-type]
    assert r.w1 is not None and r.w2 is not None
    for x in (r.M1, r.M2, r.w1, r.w2):
        assert np.min(np.abs(x)) > 0.02 * np.max(np.abs(x)), x


MASKS = list(itertools.product((False, True), repeat=5))
FD_NAMES = ("m2", "c1", "omega", "omega_dot", "gravity_y", "inertia")
DRIVE_NAMES = tuple(f"{f}{j}" for f in FIELDS for j in (1, 2))


def platform_outputs(v: dict[str, float], x: rrplane.JointStates, frame: str, name: str,
                     value: float) -> np.ndarray:
    """:func:`outputs` on PLATFORM with its parameter ``name`` set to ``value``."""
    kw = dict(omega=0.7, omega_dot=-0.2, gravity_y=-9.81, inertia=5.0)
    kw[name] = value
    pl = rrplane.Platform(kw["omega"], 1.3, (0.4, kw["gravity_y"]), omega_dot=kw["omega_dot"],
                          inertia=kw["inertia"])
    arm, _ = build(v, x)
    r = rrplane.inverse_dynamics(arm, pl, x, T, frame=frame, loads=True)
    assert r.loads is not None and r.tau1 is not None and r.tau2 is not None
    return np.stack([r.M1, r.M2, r.loads.Fx, r.loads.Fy, r.loads.Mz, r.loads.M0, r.tau1,
                     r.tau2])


def differences(v: dict[str, float], x: rrplane.JointStates, frame: str, n: str
                ) -> tuple[float, np.ndarray]:
    """``(scale, derivative)`` of every output with respect to ``n`` by differences."""
    if n in STATE_NAMES:
        base = getattr(x, n)
        step = max(float(np.max(np.abs(base))), 1.0)

        def moved(s: float) -> np.ndarray:
            arrays = {k: getattr(x, k) for k in STATE_NAMES}
            arrays[n] = base + s
            return outputs(v, rrplane.JointStates(**arrays), frame)

        return step, richardson(moved, 0.0, 1e-3 * step)
    if n in DRIVE_NAMES or n in ARM_V:
        return param_fd(lambda p: outputs(dict(v, **{n: p}), x, frame), n, v[n])
    p0 = {"omega": 0.7, "omega_dot": -0.2, "gravity_y": -9.81, "inertia": 5.0}[n]
    step = max(abs(p0), 1.0)
    return step, richardson(lambda p: platform_outputs(v, x, frame, n, p), p0, 1e-3 * step)


@pytest.mark.parametrize("mask", MASKS, ids=["".join("GJVCE"[i] if b else "-"
                                                      for i, b in enumerate(m)) for m in MASKS])
def test_drive_derivatives_match_richardson_on_states(mask: tuple[bool, ...]) -> None:
    """Every drive combination on explicit states: the drive names, the state names and some
    arm and platform names, both frames (the platform frame on a quarter of the masks)."""
    v = dict(ARM_V, **drive_values(mask))
    x = states()
    away_from_switching(v, x)
    frames = ("inertial", "platform") if sum(mask) % 4 == 1 else ("inertial",)
    names = FD_NAMES + DRIVE_NAMES + STATE_NAMES
    arm, _ = build(v, x)
    for frame in frames:
        res = rrplane.inverse_dynamics(arm, PLATFORM, x, T, frame=frame, wrt=names, loads=True)
        assert res.grad is not None
        scale = float(np.max(np.abs(outputs(v, x, frame))))
        for n in names:
            g = res.grad[n]
            assert g.loads is not None and g.tau1 is not None and g.tau2 is not None
            got = np.stack([g.M1, g.M2, g.loads.Fx, g.loads.Fy, g.loads.Mz, g.loads.M0,
                            g.tau1, g.tau2])
            step, fd = differences(v, x, frame, n)
            for o, out in enumerate(OUTPUTS):
                check(f"{mask} {frame} d{out}/d{n}", got[o], fd[o], scale / step, FD_TOL)


def param_fd(f: Callable[[float], np.ndarray], name: str, x: float
             ) -> tuple[float, np.ndarray]:
    """``(scale, derivative)`` of a parameter by differences inside its domain: central
    (Richardson) inside, one-sided at an edge (an efficiency of 1, a friction or rotor
    inertia of 0); an efficiency's step, and a small drive parameter's, is a thousandth of
    it."""
    if name.startswith("efficiency"):
        return x, (one_sided(f, x, 1e-3, side=-1.0) if x == 1.0 else richardson(f, x, 1e-3 * x))
    # A small non-negative drive parameter (a rotor inertia of 2e-4): steps of a thousandth
    # of it, which stay inside its domain.
    step = x if name in DRIVE_NAMES and 0 < x < 1 else max(abs(x), 1.0)
    if x == 0.0:
        return step, one_sided(f, x, 1e-3 * step)
    return step, richardson(f, x, 1e-3 * step)


@pytest.mark.parametrize("frame", ("inertial", "platform"))
def test_drive_derivatives_on_a_law(frame: str) -> None:
    """Through a motion law too (A1, omega0, phi10), every component present."""
    v = dict(ARM_V, **drive_values((True,) * 5))
    law_v = dict(A1=2.5, A2=-2.0, omega0=1.1, phi10=0.3)

    def law(**kw: float) -> rrplane.Cycloidal:
        w = dict(law_v, **kw)
        return rrplane.Cycloidal(w["A1"], w["A2"], w["omega0"], phi10=w["phi10"], phi20=-0.5)

    away_from_switching(v, law())
    arm, _ = build(v, None)
    names = tuple(law_v) + ("gear2", "efficiency1", "m1")
    res = rrplane.inverse_dynamics(arm, PLATFORM, law(), T, frame=frame, wrt=names, loads=True)
    assert res.grad is not None
    scale = float(np.max(np.abs(outputs(v, law(), frame))))
    for n in names:
        g = res.grad[n]
        assert g.tau1 is not None and g.tau2 is not None and g.loads is not None
        got = np.stack([g.M1, g.M2, g.loads.Fx, g.loads.Fy, g.loads.Mz, g.loads.M0, g.tau1,
                        g.tau2])
        if n in law_v:
            step = max(abs(law_v[n]), 1.0)
            fd = richardson(lambda p, n=n: outputs(v, law(**{n: p}), frame), law_v[n],
                            1e-3 * step)
        else:
            step, fd = param_fd(lambda p, n=n: outputs(dict(v, **{n: p}), law(), frame), n,
                                v[n])
        for o, out in enumerate(OUTPUTS):
            check(f"{frame} d{out}/d{n}", got[o], fd[o], scale / step, FD_TOL)


# ---- SymPy ----

_ETA = sp.symbols("eta1 eta2", positive=True)
_VISC = sp.symbols("b1 b2", real=True)
_COUL = sp.symbols("c_1 c_2", real=True)
_SYMS = {"gear1": S.n1, "gear2": S.n2, "rotor_inertia1": S.Jr1, "rotor_inertia2": S.Jr2,
         "viscous1": _VISC[0], "viscous2": _VISC[1], "coulomb1": _COUL[0],
         "coulomb2": _COUL[1], "efficiency1": _ETA[0], "efficiency2": _ETA[1]}


@functools.cache
def motor_torques(motoring: tuple[bool, bool], signs: tuple[int, int]
                  ) -> tuple[tuple[sp.Symbol, ...], Callable[..., list[object]]]:
    """The motor-side torques' derivatives with respect to the state and the drives'
    parameters for one branch of each drive, compiled for mpmath."""
    eq = S.derive("general")
    _, _, r1, r2 = S.derive_drives("general")
    m = (eq.M1 + r1, eq.M2 + r2)
    gears, rates = (S.n1, S.n2), (S.n1 * S.dphi1, S.n2 * (S.dphi2 - S.dphi1))
    taus = []
    for i in range(2):
        x = m[i] / gears[i]
        g = x / _ETA[i] if motoring[i] else x * _ETA[i]
        taus.append(g + _VISC[i] * rates[i] + _COUL[i] * signs[i])
    ys = (*S._STATE, *_SYMS.values())
    exprs = [sp.diff(tau, y) for tau in taus for y in ys] + [m[0], m[1]]
    args = (*S._STATE, S.W, S.dW, S.R, S.gx, S.gy, *S._PARAMETERS, *_SYMS.values())
    return ys, sp.lambdify(args, exprs, modules="mpmath", cse=True)


def test_motor_torques_match_sympy() -> None:
    v = dict(ARM_V, **drive_values((True,) * 5))
    x = states()
    arm, _ = build(v, x)
    names = STATE_NAMES + DRIVE_NAMES
    res = rrplane.inverse_dynamics(arm, PLATFORM, x, T, wrt=names)
    assert res.grad is not None and res.tau1 is not None and res.w1 is not None
    want = {n: np.zeros((2, T.size)) for n in names}
    torques = np.zeros((2, T.size))
    with mpmath.workdps(30):
        f = mpmath.mpf
        for j, tj in enumerate(T):
            w = [float(res.w1[j]), float(res.w2[j])]  # type: ignore[index]
            m = [float(res.M1[j]), float(res.M2[j])]
            gears = (v["gear1"], v["gear2"])
            motoring = tuple(bool(m[i] / gears[i] * w[i] > 0) for i in range(2))
            signs = tuple(int(np.sign(w[i])) for i in range(2))
            ys, fn = motor_torques(motoring, signs)  # type: ignore[arg-type]
            state = [f(float(getattr(x, n)[j])) for n in STATE_NAMES]
            pl = [f(0.7) + f(-0.2) * f(float(tj)), f(-0.2), f(1.3), f(0.4), f(-9.81)]
            bars = [f(ARM_V[k]) for k in ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2",
                                          "payload")]
            d = fn(*state, *pl, *bars, *(f(v[n]) for n in _SYMS))
            for i in range(2):
                torques[i, j] = float(d[2 * len(ys) + i])
                for k, y in enumerate(ys):
                    want[y.name if y in S._STATE else _name(y)][i, j] = float(
                        d[i * len(ys) + k])
    # The branch premise: the SymPy torques (with the rotors) are the core's.
    np.testing.assert_allclose(torques, np.stack([res.M1, res.M2]), rtol=1e-13)
    for n in names:
        for i, out in enumerate(("tau1", "tau2")):
            check(f"d{out}/d{n}", getattr(res.grad[n], out), want[n][i], 0.0, SYMPY_TOL)


def _name(sym: sp.Symbol) -> str:
    return next(k for k, s in _SYMS.items() if s == sym)


# ---- The mass matrix with the rotors, by hand ----

def test_acceleration_derivatives_include_the_rotors_mass_matrix() -> None:
    v = dict(ARM_V, **drive_values((True,) * 5))
    x = states()
    arm, _ = build(v, x)
    res = rrplane.inverse_dynamics(arm, PLATFORM, x, T, wrt=("ddphi1", "ddphi2"))
    assert res.grad is not None
    bare = rrplane.Arm(**ARM_V)
    mm = rrplane.mass_matrix(bare, PLATFORM, x.phi1, x.phi2)
    j1, n1, j2, n2 = v["rotor_inertia1"], v["gear1"], v["rotor_inertia2"], v["gear2"]
    mr = np.array([[j1 * n1**2 + j2 * (1 - n2)**2, j2 * n2 * (1 - n2)],
                   [j2 * n2 * (1 - n2), j2 * n2**2]])
    for j, n in enumerate(("ddphi1", "ddphi2")):
        g = res.grad[n]
        q = (g.M1 - g.M2, g.M2)
        for i in range(2):
            np.testing.assert_allclose(q[i], mm[:, i, j] + mr[i, j], rtol=1e-13,
                                       err_msg=f"dQ{i + 1}/d{n}")


# ---- The interface ----

def test_without_drives_there_is_no_motor_side_and_no_drive_names() -> None:
    x = states()
    bare = rrplane.Arm(**ARM_V)
    res = rrplane.inverse_dynamics(bare, PLATFORM, x, T, wrt=("m2", "phi1"))
    assert res.grad is not None
    assert res.grad["m2"].tau1 is None and res.grad["phi1"].tau2 is None
    with pytest.raises(rrplane.ParameterError, match="'gear1'.*no drives") as e:
        rrplane.inverse_dynamics(bare, PLATFORM, x, T, wrt=("m2", "gear1"))
    assert e.value.name == "wrt"


@pytest.mark.parametrize("name", ["torque_max1", "speed_max2", "torque_rms_max1"])
def test_limits_are_refused_by_name(name: str) -> None:
    arm, x = build(dict(ARM_V, **drive_values((True,) * 5)), states())
    with pytest.raises(rrplane.ParameterError, match=f"'{name}'.*limit") as e:
        rrplane.inverse_dynamics(arm, PLATFORM, x, T, wrt=name)  # type: ignore[arg-type]
    assert e.value.name == "wrt" and e.value.value == name


def test_the_values_with_derivatives_are_the_values_without() -> None:
    arm, x = build(dict(ARM_V, **drive_values((True,) * 5)), states())
    a = rrplane.inverse_dynamics(arm, PLATFORM, x, T)  # type: ignore[arg-type]
    b = rrplane.inverse_dynamics(arm, PLATFORM, x, T, wrt="gear1")  # type: ignore[arg-type]
    for k in ("M1", "M2", "tau1", "tau2"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))
