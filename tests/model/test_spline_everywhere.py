"""A SplineLaw wherever a motion goes: the cross product of entry points x platforms x profiles.

Every value is checked against an independent route: the same motion given as
``rrplane.JointStates`` built from ``scipy.interpolate.BSpline`` (knots ``(j - 3)/K``, the same
coefficients, the chain rule for ``t / duration``, the poses held outside the move), which must
give the same torques, loads, kinematics, energies and regressor to 1e-12 relative; simulations
under the law's own torques must stay on the law; sweep values must equal the direct call's
reductions computed here with numpy; derivatives must match Richardson-extrapolated central
differences. Then the adversarial class: bad coefficients are refused by name.
"""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline

import rrplane
from rrplane import Arm, Feedforward, JointStates, Platform, SplineLaw, Tracking
from rrplane.model.spline import cubic_coefficients, rest_to_rest

xr = pytest.importorskip("xarray")

#: (knots K, smooth): the profiles tried.
PROFILES = [(1, False), (4, False), (4, True), (8, False), (8, True), (29, False), (29, True)]
PROFILE_IDS = [f"K{k}{'s' if s else ''}" for k, s in PROFILES]
ARM = Arm(0.9, 0.7, 3.0, 2.0, payload=0.4)
PLATFORMS = {
    "fixed": Platform.fixed(),
    "omega_dot": Platform(0.7, 0.5, (0.1, -0.2), omega_dot=0.3),
    "spin_up": Platform.spin_up(1.2, 0.6, radius=0.4, gravity=(0.0, -0.5)),
    "station": Platform.station(400e3, field="uniform"),
}
DURATION = 0.8


def coefficients(knots: int, smooth: bool, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Two random rest-to-rest profiles of ``knots`` intervals."""
    if knots < 3:  # K = 1: the cubic 3 tau^2 - 2 tau^3 is the only rest-to-rest profile
        return cubic_coefficients(knots), cubic_coefficients(knots)
    rng = np.random.default_rng(seed)
    n = knots - 3 if smooth else knots - 1
    return tuple(rest_to_rest(rng.normal(0.5, 0.4, n), knots, smooth)
                 for _ in range(2))  # type: ignore[return-value]


def law_of(knots: int, smooth: bool, seed: int = 0, **kw: float) -> SplineLaw:
    c1, c2 = coefficients(knots, smooth, seed)
    p = {"A1": 0.9, "A2": -1.3, "duration": DURATION, "phi10": 0.2, "phi20": -0.4, **kw}
    return SplineLaw(p["A1"], p["A2"], p["duration"], c1, c2, phi10=p["phi10"],
                     phi20=p["phi20"])


def reference(law: SplineLaw, t: np.ndarray) -> JointStates:
    """The law's joint states by scipy's B-splines (the independent route)."""
    d = float(law.duration)
    tau = t / d
    inside = (tau >= 0) & (tau <= 1)
    tc = np.clip(tau, 0.0, 1.0)
    out = []
    for c, a, p0 in ((law.coef1, law.A1, law.phi10), (law.coef2, law.A2, law.phi20)):
        k = c.size - 3
        s = BSpline((np.arange(k + 7) - 3.0) / k, c, 3, extrapolate=False)
        val = np.where(tau < 0, 0.0, np.where(tau > 1, 1.0, s(tc)))
        out += [float(p0) + float(a) * val,
                np.where(inside, float(a) * s.derivative(1)(tc) / d, 0.0),
                np.where(inside, float(a) * s.derivative(2)(tc) / d**2, 0.0)]
    phi1, dphi1, ddphi1, phi2, dphi2, ddphi2 = out
    return JointStates(phi1, phi2, dphi1, dphi2, ddphi1, ddphi2)


def times(n: int = 41) -> np.ndarray:
    """Times before, across and after the move (none on a knot of any K tried)."""
    return np.linspace(-0.11, DURATION + 0.13, n)


def close(a: np.ndarray, b: np.ndarray, rtol: float = 1e-12) -> None:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    scale = max(float(np.max(np.abs(b))), 1e-300)
    err = float(np.max(np.abs(a - b)))
    assert err <= rtol * scale, f"max error {err:.3g} > {rtol:g} x {scale:.3g}"


# --------------------------------------------------------------------------------------------
# the law itself against scipy


@pytest.mark.parametrize(("knots", "smooth"), PROFILES, ids=PROFILE_IDS)
def test_states_match_scipy_bsplines(knots: int, smooth: bool) -> None:
    law = law_of(knots, smooth, seed=knots)
    t = times(97)
    got, want = law.states(t), reference(law, t)
    for q in ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2"):
        close(getattr(got, q), getattr(want, q))
    # rest to rest: the start pose before, the end pose after
    assert np.all(got.dphi1[t < 0] == 0) and np.all(got.ddphi2[t > DURATION] == 0)
    assert np.allclose(got.phi1[t > DURATION], 0.2 + 0.9, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------------------------
# inverse dynamics, loads, kinematics, energy, regressor: law == scipy's JointStates


ENTRIES = ["inverse_inertial", "inverse_platform", "loads_inertial", "loads_platform",
           "kinematics", "energy", "bias_forces", "regressor"]


def evaluate(entry: str, platform: Platform, motion: object, t: np.ndarray) -> list[np.ndarray]:
    """The arrays an entry point returns for a motion (a law or joint states)."""
    if entry.startswith(("inverse", "loads")):
        frame = entry.split("_")[1]
        loads = entry.startswith("loads")
        r = rrplane.inverse_dynamics(ARM, platform, motion, t, frame=frame, loads=loads)
        out = [r.M1, r.M2]
        if loads:
            out += [r.loads.Fx, r.loads.Fy, r.loads.Mz, r.loads.M0]
        if frame == "platform":
            assert r.terms is not None
            out += [x for term in r.terms.values() for x in (term.M1, term.M2)]
        return out
    if entry == "kinematics":
        out = []
        for frame in ("platform", "inertial"):
            k = rrplane.kinematics(ARM, platform, motion, t, axes=frame)
            out += [getattr(getattr(k, p), q) for p in ("A", "B", "C1", "C2")
                    for q in ("x", "y", "vx", "vy", "ax", "ay")]
        return out
    if entry == "energy":
        e = rrplane.energy(ARM, platform, motion, t)
        return [e.kinetic, e.potential, e.jacobi]
    if entry == "bias_forces":
        return list(np.moveaxis(np.asarray(rrplane.bias_forces(ARM, platform, motion, t)), -1, 0))
    if entry == "regressor":
        return [rrplane.regressor(ARM, platform, motion, t).Y]
    raise AssertionError(entry)


@pytest.mark.parametrize(("knots", "smooth"), PROFILES, ids=PROFILE_IDS)
@pytest.mark.parametrize("where", list(PLATFORMS))
@pytest.mark.parametrize("entry", ENTRIES)
def test_law_equals_scipy_states(entry: str, where: str, knots: int, smooth: bool) -> None:
    law = law_of(knots, smooth, seed=7 * knots + len(where))
    t = times()
    got = evaluate(entry, PLATFORMS[where], law, t)
    want = evaluate(entry, PLATFORMS[where], reference(law, t), t)
    assert len(got) == len(want)
    for g, w in zip(got, want):
        if np.max(np.abs(w)) > 0:
            close(g, w)
        else:
            assert np.all(g == 0)


def test_batched_law_equals_scipy_states() -> None:
    """Array parameters broadcast: each design of a (3, 1) x (4,) batch is its own law."""
    c1, c2 = coefficients(8, False, 3)
    a1 = np.array([[0.5], [1.0], [-0.7]])
    d = np.array([0.6, 0.8, 1.0, 1.3])
    law = SplineLaw(a1, 0.8, d, c1, c2, phi10=0.1)
    t = times()
    r = rrplane.inverse_dynamics(ARM, PLATFORMS["omega_dot"], law, t, loads=True)
    assert r.M1.shape == (3, 4, t.size)
    for i in range(3):
        for j in range(4):
            one = SplineLaw(float(a1[i, 0]), 0.8, float(d[j]), c1, c2, phi10=0.1)
            w = rrplane.inverse_dynamics(ARM, PLATFORMS["omega_dot"], reference(one, t), t,
                                         loads=True)
            close(r.M1[i, j], w.M1)
            close(r.loads.M0[i, j], w.loads.M0)


# --------------------------------------------------------------------------------------------
# derivatives against Richardson-extrapolated central differences


def _fd(f, x: float, h: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    d1 = (f(x + h) - f(x - h)) / (2 * h)
    d2 = (f(x + h / 2) - f(x - h / 2)) / h
    return (4 * d2 - d1) / 3


@pytest.mark.parametrize(("knots", "smooth"), PROFILES, ids=PROFILE_IDS)
@pytest.mark.parametrize("where", list(PLATFORMS))
def test_derivatives_match_finite_differences(where: str, knots: int, smooth: bool) -> None:
    platform = PLATFORMS[where]
    base = law_of(knots, smooth, seed=knots)
    # samples inside the knot intervals (the profiles' third derivative jumps at the knots,
    # where d/d duration of the accelerations has no two-sided value), and outside the move
    t = np.concatenate([[-0.05], DURATION * (np.arange(knots) + 0.37) / knots,
                        [DURATION + 0.05]])
    names = ("A1", "duration", "phi10")
    r = rrplane.inverse_dynamics(ARM, platform, base, t, wrt=names, loads=True)
    assert r.grad is not None
    for name in names:
        def f(x: float, name: str = name) -> np.ndarray:
            q = rrplane.inverse_dynamics(ARM, platform, base.with_params(**{name: x}), t,
                                         loads=True)
            return np.stack([q.M1, q.M2, q.loads.M0])
        x0 = float(base.params()[name])
        # the step stays inside each sample's knot interval
        h = 1e-3 * x0 / knots if name == "duration" else 1e-3
        want = _fd(f, x0, h)
        g = r.grad[name]
        assert g.loads is not None
        got = np.stack([g.M1, g.M2, g.loads.M0])
        scale = np.max(np.abs(want)) + 1e-12
        assert np.max(np.abs(got - want)) <= 1e-6 * scale, name


def test_derivative_omega0_refused_for_a_spline() -> None:
    with pytest.raises(rrplane.ParameterError, match="omega0"):
        rrplane.inverse_dynamics(ARM, Platform.fixed(), law_of(4, False), times(), wrt="omega0")


# --------------------------------------------------------------------------------------------
# simulation: the law's own torques keep the arm on the law


@pytest.mark.parametrize(("knots", "smooth"), PROFILES, ids=PROFILE_IDS)
@pytest.mark.parametrize("where", list(PLATFORMS))
@pytest.mark.parametrize("source", ["feedforward", "tracking"])
def test_simulation_follows_the_law(source: str, where: str, knots: int, smooth: bool) -> None:
    platform = PLATFORMS[where]
    law = law_of(knots, smooth, seed=knots + 1)
    t = np.linspace(0.0, DURATION + 0.2, 61)
    torque = Feedforward(law) if source == "feedforward" else Tracking(law, 400.0, 40.0)
    # open loop the integrator's error is all that separates the two; the K = 29 profiles
    # reach 2000 rad/s^2, so the tolerances are tight
    res = rrplane.simulate(ARM, platform, torque, t, rtol=1e-12, atol=1e-14)
    ref = reference(law, t)
    for q in ("phi1", "phi2", "dphi1", "dphi2"):
        err = np.max(np.abs(getattr(res, q) - getattr(ref, q)))
        assert err < 1e-7 * max(1.0, float(np.max(np.abs(getattr(ref, q))))), (q, err)


def test_tracking_pulls_back_to_a_spline_reference() -> None:
    """Started off the reference, the tracking controller converges onto the spline."""
    law = law_of(8, True, seed=2, duration=2.0)
    t = np.linspace(0.0, 3.0, 301)
    res = rrplane.simulate(ARM, PLATFORMS["omega_dot"], Tracking(law, 400.0, 40.0), t,
                           q0=(0.25, -0.35), dq0=(0.0, 0.0), rtol=1e-10, atol=1e-12)
    ref = reference(law, t)
    e0 = abs(res.phi1[0] - ref.phi1[0])
    assert e0 > 0.04
    assert np.max(np.abs(res.phi1[t > 1.5] - ref.phi1[t > 1.5])) < 1e-3 * e0


# --------------------------------------------------------------------------------------------
# free platform: refused by name where the core integrates a cycloidal law only


def test_free_platform_refuses_clearly() -> None:
    free = Platform.free(5.0, 0.3)
    law = law_of(4, False)
    t = times()
    for call in (lambda: rrplane.inverse_dynamics(ARM, free, law, t),
                 lambda: rrplane.kinematics(ARM, free, law, t)):
        with pytest.raises(rrplane.ParameterError, match="motion = SplineLaw.*free platform.*"
                                                         "rrplane.Cycloidal"):
            call()
    for call in (lambda: rrplane.energy(ARM, free, law, t),
                 lambda: rrplane.regressor(ARM, free, law, t)):
        with pytest.raises(rrplane.ParameterError, match="platform"):
            call()
    with pytest.raises(rrplane.ParameterError, match="free platform"):
        rrplane.simulate(ARM, free, Feedforward(law), t)  # planned for which platform?
    with pytest.raises(rrplane.ParameterError, match="free"):
        rrplane.sweep(ARM, free, law, t, {"A1": [0.5, 1.0]})


@pytest.mark.parametrize(("knots", "smooth"), [(1, False), (8, True), (29, False)],
                         ids=["K1", "K8s", "K29"])
def test_free_platform_tracking_a_spline(knots: int, smooth: bool) -> None:
    """Tracking on a free platform follows the spline, and the energy balance holds (the
    platform's and arm's energy changes by the motors' work)."""
    free = Platform.free(5.0, 0.3)
    law = law_of(knots, smooth, seed=3)
    t = np.linspace(0.0, DURATION + 0.3, 41)
    res = rrplane.simulate(ARM, free, Tracking(law, 400.0, 40.0), t, rtol=1e-12, atol=1e-14)
    ref = reference(law, t)
    for q in ("phi1", "phi2"):
        assert np.max(np.abs(getattr(res, q) - getattr(ref, q))) < 1e-7
    assert res.omega is not None and np.ptp(res.omega) > 1e-3  # the arm turned the platform
    close(res.H - res.H[..., :1], res.work, rtol=1e-8)
    # torques planned on a fixed platform, applied on the free one: the same balance
    ff = rrplane.simulate(ARM, free, Feedforward(law, platform=Platform.fixed()), t,
                          rtol=1e-12, atol=1e-14)
    close(ff.H - ff.H[..., :1], ff.work, rtol=1e-8)


# --------------------------------------------------------------------------------------------
# sweeps: every design's values equal the direct call's reductions (numpy, here)


def _trapz(y: np.ndarray, t: np.ndarray) -> float:
    return float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2)


def reductions(t: np.ndarray, r: rrplane.InverseResult, s: JointStates) -> dict[str, float]:
    """The sweep's reductions of one design's direct result, by their definitions."""
    span = t[-1] - t[0]
    p1, p2 = r.M1 * s.dphi1, r.M2 * (s.dphi2 - s.dphi1)
    out = {"M1_peak": np.max(np.abs(r.M1)), "M2_peak": np.max(np.abs(r.M2)),
           "M1_rms": np.sqrt(_trapz(r.M1**2, t) / span),
           "M2_rms": np.sqrt(_trapz(r.M2**2, t) / span),
           "P1_peak": np.max(np.abs(p1)), "P2_peak": np.max(np.abs(p2)),
           "work": _trapz(np.abs(p1) + np.abs(p2), t), "net_work": _trapz(p1 + p2, t),
           "nonfinite": float(not np.all(np.isfinite([r.M1, r.M2, p1, p2])))}
    if r.computed_loads is not None:
        ld = r.loads
        out.update(F_peak=np.max(np.hypot(ld.Fx, ld.Fy)), Mz_peak=np.max(np.abs(ld.Mz)),
                   M0_peak=np.max(np.abs(ld.M0)), M0_rms=np.sqrt(_trapz(ld.M0**2, t) / span),
                   angular_impulse=_trapz(ld.M0, t))
    if r.tau1 is not None:
        assert r.tau2 is not None and r.w1 is not None and r.w2 is not None
        out.update(tau1_peak=np.max(np.abs(r.tau1)), tau2_peak=np.max(np.abs(r.tau2)),
                   w1_peak=np.max(np.abs(r.w1)), w2_peak=np.max(np.abs(r.w2)),
                   tau1_rms=np.sqrt(_trapz(r.tau1**2, t) / span),
                   tau2_rms=np.sqrt(_trapz(r.tau2**2, t) / span))
    return {k: float(v) for k, v in out.items()}


GRID = {"A1": [0.4, -1.1], "duration": [0.6, 0.9], "phi10": [0.0, 0.7]}
LOADS = ["M1_peak", "M2_rms", "work", "net_work", "F_peak", "Mz_peak", "M0_peak", "M0_rms",
         "angular_impulse"]


def _designs(ds: xr.Dataset, grid: dict[str, list[float]]):  # type: ignore[no-untyped-def]
    for index in np.ndindex(*(len(v) for v in grid.values())):
        values = {k: v[i] for (k, v), i in zip(grid.items(), index)}
        yield index, values


def _check_sweep(ds: xr.Dataset, grid: dict[str, list[float]], direct, rtol: float) -> None:  # type: ignore[no-untyped-def]
    for index, values in _designs(ds, grid):
        want = direct(values)
        for v in ds.data_vars:
            got = float(ds[v].values[index])
            assert got == pytest.approx(want[v], rel=rtol, abs=1e-300), (v, values)


@pytest.mark.parametrize(("knots", "smooth"), PROFILES, ids=PROFILE_IDS)
@pytest.mark.parametrize("where", list(PLATFORMS))
@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_sweep_inverse_equals_direct(frame: str, where: str, knots: int, smooth: bool) -> None:
    platform = PLATFORMS[where]
    base = law_of(knots, smooth, seed=knots + 5)
    t = times(51)
    ds = rrplane.sweep(ARM, platform, base, t, GRID, frame=frame, reduce=LOADS)
    assert ds.attrs["law"] == "spline" and ds.attrs["knots"] == knots
    assert ds.attrs["coef1"] == pytest.approx(list(base.coef1), rel=0, abs=0)

    def direct(values: dict[str, float]) -> dict[str, float]:
        law = base.with_params(**values)
        r = rrplane.inverse_dynamics(ARM, platform, law, t, frame=frame, loads=True)
        return reductions(t, r, reference(law, t))

    _check_sweep(ds, GRID, direct, 1e-11)


def test_sweep_inverse_with_drives_and_sizing() -> None:
    d = rrplane.Drive(gear=50.0, rotor_inertia=2e-5, torque_max=0.9, speed_max=500.0,
                      torque_rms_max=0.5)
    arm = Arm(0.9, 0.7, 3.0, 2.0, drives=(d, d))
    platform = PLATFORMS["omega_dot"]
    base = law_of(8, True, seed=11)
    t = times(51)
    grid = {"A1": [0.4, -1.1], "duration": [0.6, 0.9]}
    ds = rrplane.sweep(arm, platform, base, t, grid)
    assert "tau1_peak" in ds and "margin" in ds

    def direct(values: dict[str, float]) -> dict[str, float]:
        law = base.with_params(**values)
        r = rrplane.inverse_dynamics(arm, platform, law, t)
        out = reductions(t, r, reference(law, t))
        # the smallest ratio of a limit to its use, over both drives
        out["margin"] = min(
            lim / out[f"{q}{i}_{kind}"] for i in (1, 2)
            for lim, q, kind in ((0.9, "tau", "peak"), (500.0, "w", "peak"),
                                 (0.5, "tau", "rms")))
        return out

    _check_sweep(ds, grid, direct, 1e-11)
    fixed = Platform.rotating(0.5)
    ds = rrplane.sweep(arm, fixed, base, t, {"A1": [0.4, -1.1]}, reduce=["T_min"])
    for i, a1 in enumerate([0.4, -1.1]):
        want = float(rrplane.min_duration(arm, fixed, base.with_params(A1=a1)).duration)
        assert float(ds["T_min"][i]) == pytest.approx(want, rel=1e-12)


@pytest.mark.parametrize(("knots", "smooth"), [(1, False), (8, True), (29, False)],
                         ids=["K1", "K8s", "K29"])
@pytest.mark.parametrize("where", list(PLATFORMS))
@pytest.mark.parametrize("source", ["feedforward", "tracking"])
def test_sweep_forward_equals_direct(source: str, where: str, knots: int, smooth: bool) -> None:
    platform = PLATFORMS[where]
    base = law_of(knots, smooth, seed=knots + 9)
    t = np.linspace(0.0, 1.1, 41)
    # K = 29 reaches ~2000 rad/s^2: a tighter tolerance keeps its angle error below 1e-6
    options = {"rtol": 1e-10, "atol": 1e-12} if knots < 29 else {"rtol": 1e-12, "atol": 1e-14}

    def source_of(law: SplineLaw) -> Feedforward | Tracking:
        return Feedforward(law) if source == "feedforward" else Tracking(law, 300.0, 30.0)

    grid = {"A1": [0.4, -1.1], "duration": [0.6, 0.9]}
    ds = rrplane.sweep(ARM, platform, None, t, grid, dynamics="forward", torque=source_of(base),
                       simulate_options=options)
    assert ds.attrs["law"] == "spline"

    def direct(values: dict[str, float]) -> dict[str, float]:
        law = base.with_params(**values)
        ref = reference(law, t)
        r = rrplane.simulate(ARM, platform, source_of(law), t, **options)
        return {"phi1_err_peak": float(np.max(np.abs(r.phi1 - ref.phi1))),
                "phi2_err_peak": float(np.max(np.abs(r.phi2 - ref.phi2))),
                "phi1_final": float(r.phi1[-1]), "phi2_final": float(r.phi2[-1]),
                "dphi1_final": float(r.dphi1[-1]), "dphi2_final": float(r.dphi2[-1])}

    for index, values in _designs(ds, grid):
        want = direct(values)
        for v in ("phi1_final", "phi2_final"):
            assert float(ds[v].values[index]) == pytest.approx(want[v], rel=1e-9, abs=1e-9)
        for v in ("dphi1_final", "dphi2_final"):
            assert float(ds[v].values[index]) == pytest.approx(want[v], abs=1e-7)
        for v in ("phi1_err_peak", "phi2_err_peak"):  # on the law to the tolerance
            assert float(ds[v].values[index]) < 1e-6
            assert want[v] < 1e-6


# --------------------------------------------------------------------------------------------
# sweep refusals, stores and the TOML configuration


def test_sweep_refuses_coefficient_axes_and_other_laws_names() -> None:
    law = law_of(4, False)
    for name in ("coef1", "coef2"):
        with pytest.raises(rrplane.ParameterError, match=f"{name}.*fixed by the base law"):
            rrplane.sweep(ARM, Platform.fixed(), law, times(), {name: [0.1, 0.2]})
    with pytest.raises(rrplane.ParameterError, match="omega0.*rrplane.Cycloidal"):
        rrplane.sweep(ARM, Platform.fixed(), law, times(), {"omega0": [1.0, 2.0]})
    with pytest.raises(rrplane.ParameterError, match="profile.*rrplane.PointToPoint"):
        rrplane.sweep(ARM, Platform.fixed(), law, times(), {"profile": ["cycloidal"]})
    with pytest.raises(rrplane.ParameterError, match="duration"):  # validated before any run
        rrplane.sweep(ARM, Platform.fixed(), law, times(), {"duration": [0.5, -1.0]})
    other = SplineLaw(0.9, -1.3, DURATION, *coefficients(4, False, 99), phi10=0.2,
                      phi20=-0.4)
    with pytest.raises(rrplane.ParameterError, match="differ"):
        rrplane.sweep(ARM, Platform.fixed(), law, times(), {"A1": [1.0]}, dynamics="forward",
                      torque=Feedforward(other))


def test_store_records_and_guards_the_coefficients(tmp_path) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("zarr")
    law = law_of(8, False, seed=4)
    t = times()
    store = tmp_path / "s.zarr"
    ds = rrplane.sweep(ARM, Platform.rotating(0.5), law, t, {"A1": [0.3, 0.6]}, store=store)
    back = rrplane.open_sweep(store)
    assert back.attrs["law"] == "spline" and back.attrs["knots"] == 8
    assert back.attrs["coef1"] == list(law.coef1) and back.attrs["coef2"] == list(law.coef2)
    np.testing.assert_array_equal(back["M1_peak"].values, ds["M1_peak"].values)
    # the same sweep resumes; other coefficients are another sweep
    again = rrplane.sweep(ARM, Platform.rotating(0.5), law, t, {"A1": [0.3, 0.6]}, store=store)
    np.testing.assert_array_equal(again["M1_peak"].values, ds["M1_peak"].values)
    c1 = law.coef1.copy()
    c1[4] += 1e-9
    other = SplineLaw(law.A1, law.A2, law.duration, c1, law.coef2, phi10=law.phi10,
                      phi20=law.phi20)
    with pytest.raises(rrplane.SweepStoreError, match="coefficients"):
        rrplane.sweep(ARM, Platform.rotating(0.5), other, t, {"A1": [0.3, 0.6]}, store=store)


def test_toml_spline_motion(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from rrplane.errors import ConfigError
    from rrplane.grid.config import DEFAULT_ARM, load_config, parse_config

    law = law_of(4, True, seed=5)
    c1 = ", ".join(repr(float(x)) for x in law.coef1)
    c2 = ", ".join(repr(float(x)) for x in law.coef2)
    text = (f"[motion]\nA1 = 0.9\nA2 = -1.3\nduration = {DURATION}\nphi10 = 0.2\n"
            f"phi20 = -0.4\ncoef1 = [{c1}]\ncoef2 = [{c2}]\n[t]\ncount = 41\n"
            "[grid]\nA1 = [0.4, -1.1]\n")
    path = tmp_path / "s.toml"
    path.write_text(text)
    cfg = load_config(path)
    assert isinstance(cfg.motion, SplineLaw)
    np.testing.assert_array_equal(cfg.motion.coef1, law.coef1)
    assert cfg.t[-1] == DURATION  # the default stop: the move's duration
    ds = cfg.run()
    direct = rrplane.sweep(Arm(**DEFAULT_ARM), Platform.fixed(), law, cfg.t,
                           {"A1": [0.4, -1.1]})
    np.testing.assert_array_equal(ds["M1_peak"].values, direct["M1_peak"].values)
    # the command line reads the same file into a store that says what law made it
    import sys

    sys.path.insert(0, str(Path(__file__).parent))
    from cli_runner import run

    code, _, err = run(["sweep", str(path), "--out", str(tmp_path / "cli.zarr")])
    assert code == 0, err
    back = rrplane.open_sweep(tmp_path / "cli.zarr")
    assert back.attrs["law"] == "spline" and back.attrs["coef2"] == list(law.coef2)
    np.testing.assert_array_equal(back["M1_peak"].values, direct["M1_peak"].values)
    from rrplane.cli.options import describe_law

    assert describe_law(cfg.motion) == "spline move (4 intervals), A1 = 0.9 rad, A2 = -1.3 rad, " \
        "over 0.8 s"
    import tomllib

    doc = tomllib.loads(text)
    for edit, match in [({"coef2": None}, "coef2 missing"),
                        ({"omega0": 3.0}, "omega0"),
                        ({"profile": "cycloidal"}, "profile"),
                        ({"coef1": "abc"}, "coef1"),
                        ({"coef1": []}, "coef1"),
                        ({"coef1": [0.0, "x"]}, "coef1")]:
        d = {**doc, "motion": {**doc["motion"], **edit}}
        d["motion"] = {k: v for k, v in d["motion"].items() if v is not None}
        with pytest.raises(ConfigError, match=match):
            parse_config(d, "s.toml")


# --------------------------------------------------------------------------------------------
# the adversarial class: bad coefficients are refused by name, never a crash

GOOD = rest_to_rest([0.1, -0.2, 0.4, 0.6, 0.9], 6)


def _bad_cases() -> list[tuple[str, object, object]]:
    nan = GOOD.copy()
    nan[3] = np.nan
    inf = GOOD.copy()
    inf[2] = np.inf
    moved = GOOD.copy()
    moved[0] += 0.01  # s(0) != 0
    end = GOOD.copy()
    end[-1] += 0.01  # s'(1) != 0
    return [("coef1", nan, GOOD), ("coef2", GOOD, inf), ("coef1", [0.0, 0.0, 0.0], GOOD),
            ("coef2", GOOD, np.zeros(33)), ("coef1", moved, GOOD), ("coef2", GOOD, end),
            ("coef1", np.stack([GOOD, GOOD]), GOOD), ("coef1", "abc", GOOD),
            ("coef2", GOOD, ["a"] * GOOD.size), ("coef1", [], GOOD), ("coef1", None, GOOD)]


@pytest.mark.parametrize(("name", "c1", "c2"), _bad_cases())
def test_bad_coefficients_refused_by_name(name: str, c1: object, c2: object) -> None:
    with pytest.raises(rrplane.ParameterError, match=name) as info:
        SplineLaw(1.0, 1.0, 1.0, c1, c2)
    # the message starts with the name (and its value or the failed condition), and so does
    # the name attribute (an element's: coef2[0])
    assert str(info.value).startswith(name)
    assert info.value.name is not None and info.value.name.startswith(name)


def test_mismatched_counts_refused() -> None:
    with pytest.raises(rrplane.ParameterError, match="coef") as info:
        SplineLaw(1.0, 1.0, 1.0, GOOD, rest_to_rest([0.1, 0.2, 0.3], 4))
    assert info.value.name in ("coef1", "coef2")


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=0,
                max_size=40))
def test_arbitrary_coefficients_never_crash(values: list[float]) -> None:
    """Any array is a law (then it evaluates finitely) or a ParameterError naming coef1."""
    try:
        law = SplineLaw(1.0, 1.0, 1.0, values, GOOD[: len(values)] if len(values) == GOOD.size
                        else values)
    except rrplane.ParameterError as exc:
        assert exc.name in ("coef1", "coef2")
        return
    s = law.states(times())
    assert np.all(np.isfinite(s.phi1)) and np.all(np.isfinite(s.ddphi2))


def test_pickle_copy_and_repr() -> None:
    law = SplineLaw(np.array([0.5, 1.0]), -0.3, 0.7, *coefficients(8, True, 1), phi10=0.1)
    t = times()
    want = rrplane.inverse_dynamics(ARM, PLATFORMS["spin_up"], law, t).M1
    for other in (pickle.loads(pickle.dumps(law)), copy.copy(law), copy.deepcopy(law)):
        assert isinstance(other, SplineLaw) and other.knots == 8
        np.testing.assert_array_equal(other.coef1, law.coef1)
        np.testing.assert_array_equal(rrplane.inverse_dynamics(
            ARM, PLATFORMS["spin_up"], other, t).M1, want)
    text = repr(law)
    assert text.startswith("SplineLaw(") and "knots=8" in text and "duration=0.7" in text
    assert len(text) < 300


# --------------------------------------------------------------------------------------------
# plots: a SplineLaw draws what its scipy states draw


def _lines(fig) -> list[np.ndarray]:  # type: ignore[no-untyped-def]
    return [np.column_stack(line.get_data()).astype(float) for ax in fig.axes
            for line in ax.get_lines()]


def _same_figures(a, b) -> None:  # type: ignore[no-untyped-def]
    la, lb = _lines(a), _lines(b)
    assert len(la) == len(lb) and la
    for x, y in zip(la, lb):
        close(x, y)


@pytest.mark.parametrize("where", ["omega_dot", "station"])
def test_plots_of_a_spline(where: str) -> None:
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt

    from rrplane import plot

    platform = PLATFORMS[where]
    law = law_of(8, False, seed=12)
    t = times()
    ref = reference(law, t)
    try:
        _same_figures(plot.plot_motion(law, t), plot.plot_motion(ref, t))
        _same_figures(plot.plot_motion({"spline": law}, t), plot.plot_motion({"spline": ref}, t))
        for frame in ("platform", "inertial"):
            _same_figures(plot.plot_arm(ARM, platform, law, t, at=0.37, axes=frame,
                                        torques=True),
                          plot.plot_arm(ARM, platform, ref, t, at=0.37, axes=frame,
                                        torques=True))
        _same_figures(plot.plot_torques(rrplane.inverse_dynamics(ARM, platform, law, t,
                                                                 frame="platform"), terms=True),
                      plot.plot_torques(rrplane.inverse_dynamics(ARM, platform, ref, t,
                                                                 frame="platform"), terms=True))
        # a tracking simulation animated against its spline reference (the grey arm)
        sim = rrplane.simulate(ARM, platform, Tracking(law, 300.0, 30.0), t[t >= 0])
        anim = plot.arm_animation(ARM, platform, sim, reference=law, frames=5)
        anim._init_draw()  # draws frame 3 without a writer
        anim._func(3)
        fig = anim._fig
        want = plot.arm_animation(ARM, platform, sim, reference=reference(law, t[t >= 0]),
                                  frames=5)
        want._init_draw()
        want._func(3)
        _same_figures(fig, want._fig)
        with pytest.raises(ValueError, match="give the times"):
            plot.plot_motion(law)
    finally:
        plt.close("all")


def test_sweep_plan_of_a_spline_pickles_for_dask_workers() -> None:
    """A Dask worker gets the plan by pickle: the coefficients travel with it."""
    from rrplane.grid.chunks import run_chunk
    from rrplane.grid.plan import make_plan

    base = law_of(8, True, seed=21)
    t = times()
    plan = make_plan(ARM, PLATFORMS["spin_up"], base, t, GRID)
    assert plan.law_kind == "spline"
    back = pickle.loads(pickle.dumps(plan))
    np.testing.assert_array_equal(back.coefficients[1], base.coef2)
    got = run_chunk(back, 2, 7)
    want = rrplane.sweep(ARM, PLATFORMS["spin_up"], base, t, GRID)
    for v, values in got.items():
        np.testing.assert_array_equal(values, want[v].values.reshape(-1)[2:7])
