"""The merge of drives (§15), derivatives (§16) and the small-call fast path, ``out=``, the
regressor and the sweep's linear path (§17), tried together: each feature's options crossed with
the others', as a user would combine them.

References, each independent of the path under test: the general path (forced by
``threads=1``, checked against the oracles elsewhere) for the fast path, bitwise; the bars
without drives for a drive train without rotor, friction or losses (then ``M`` is the bars',
``tau = M / n`` and ``w = n`` times the joint's relative rate, docs/theory.md §15.2); numpy's
own reductions for the drives' sweep reductions; the closed-form mass matrix of §3.1 for
:func:`rrplane.mass_matrix`; central differences for the derivatives; the direct sweep path
(``linear_grid`` forced off) for the linear one. Refusals are asserted by class and by the
parameter the message names.
"""

from __future__ import annotations

import copy
import importlib
import math
import pickle
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rrplane

SETTINGS = settings(max_examples=12, deadline=None, derandomize=True, database=None,
                    suppress_health_check=list(HealthCheck))

PLATFORMS = {
    "fixed": rrplane.Platform.fixed(),
    "ground": rrplane.Platform(0.0, 0.0, (0.0, -9.81)),
    "rotating": rrplane.Platform.rotating(1.5),
    "station": rrplane.Platform.station(400e3, field="central"),
    "spin-up": rrplane.Platform.spin_up(1.0, 0.8, radius=0.5, gravity=(0.0, -1.0)),
    "general": rrplane.Platform(0.4, 1.0, (0.3, -9.81), omega_dot=0.2),
}
PROFILES = tuple(rrplane.PROFILES)


def _law(kind: str, duration: float) -> rrplane.Cycloidal | rrplane.PointToPoint:
    if kind == "Cycloidal":
        return rrplane.Cycloidal(1.0, -1.5, 2 * math.pi / duration, phi10=0.3, phi20=0.2)
    return rrplane.PointToPoint(1.0, -1.5, duration, profile=kind, phi10=0.3, phi20=0.2)


def _times(variant: str, duration: float) -> object:
    """Times of one kind an adversarial user passes: the values are those of ``tt`` below."""
    base = np.linspace(0.0, duration, 9)
    return {
        "float64": base,
        "float32": base.astype(np.float32),
        "int": np.arange(6),
        "strided": np.linspace(0.0, duration, 17)[::2],
        "one": np.array([0.5 * duration]),
        "list": base.tolist(),
        "big-endian": base.astype(">f8"),
    }[variant]


ARM_VALUES = st.fixed_dictionaries({
    "l1": st.floats(0.3, 1.5), "l2": st.floats(0.3, 1.5), "m1": st.floats(0.1, 5.0),
    "m2": st.floats(0.1, 5.0), "payload": st.sampled_from([0.0, 0.4]),
})


def _arm(v: dict[str, float], wrap: str, **kw: object) -> rrplane.Arm:
    """The arm of ``v`` with its parameters given as floats, 0-d arrays or numpy scalars."""
    conv = {"float": float, "0-d": np.array, "float32": np.float64,
            "int-ish": lambda x: np.float64(x)}[wrap]
    return rrplane.Arm(conv(v["l1"]), conv(v["l2"]), conv(v["m1"]), conv(v["m2"]),
                       payload=conv(v["payload"]), **kw)  # type: ignore[arg-type]


# -------------------------------------------------------------------------------------------
# the fast path against the general path, over the option cross product


@SETTINGS
@given(v=ARM_VALUES, plat=st.sampled_from(sorted(PLATFORMS)),
       law=st.sampled_from(PROFILES + ("Cycloidal",)), duration=st.floats(0.2, 5.0),
       tv=st.sampled_from(["float64", "float32", "int", "strided", "one", "list",
                           "big-endian"]),
       wrap=st.sampled_from(["float", "0-d", "float32"]), with_out=st.booleans())
def test_fast_path_is_the_general_path_for_every_input_form(
        v: dict[str, float], plat: str, law: str, duration: float, tv: str, wrap: str,
        with_out: bool) -> None:
    arm, p, m = _arm(v, wrap), PLATFORMS[plat], _law(law, duration)
    t = _times(tv, duration)
    tt = np.array(t, dtype=np.float64)
    kw = {}
    if with_out:
        kw["out"] = (np.full(tt.shape, np.nan), np.full(tt.shape, np.nan))
    fast = rrplane.inverse_dynamics(arm, p, m, t, **kw)  # type: ignore[arg-type]
    general = rrplane.inverse_dynamics(arm, p, m, tt, threads=1)
    np.testing.assert_array_equal(fast.M1, general.M1)
    np.testing.assert_array_equal(fast.M2, general.M2)
    if with_out:
        assert fast.M1 is kw["out"][0] and fast.M2 is kw["out"][1]
    # every other option leaves the fast path and keeps the same torques
    for other in ({"loads": True}, {"frame": "platform"}, {"wrt": ("m2",)}):
        if "wrt" in other and plat == "station":
            continue  # refused: a central field's gradient is not differentiated
        r = rrplane.inverse_dynamics(arm, p, m, t, **other)  # type: ignore[arg-type]
        scale = max(1.0, float(np.max(np.abs(general.M1))), float(np.max(np.abs(general.M2))))
        np.testing.assert_allclose(r.M1, general.M1, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(r.M2, general.M2, rtol=0, atol=1e-12 * scale)
    # the objects' caches travel nowhere: a pickled or copied design gives the same bits
    for back in (pickle.loads(pickle.dumps((arm, p, m))), copy.deepcopy((arm, p, m))):
        again = rrplane.inverse_dynamics(*back, t)  # type: ignore[misc]
        np.testing.assert_array_equal(again.M1, general.M1)


def test_a_result_of_the_fast_path_has_every_field() -> None:
    """The fast path builds its result without ``__init__``: the fields it leaves out must
    read as the general path's (None), also after pickling and copying."""
    arm, p, m = rrplane.Arm(0.8, 0.6, 1.2, 0.7), PLATFORMS["rotating"], _law("cycloidal", 2.0)
    t = np.linspace(0.0, 2.0, 7)
    fast = rrplane.inverse_dynamics(arm, p, m, t)
    general = rrplane.inverse_dynamics(arm, p, m, t, threads=1)
    for r in (fast, pickle.loads(pickle.dumps(fast)), copy.copy(fast)):
        for name in ("terms", "theta", "omega", "computed_loads", "grad", "tau1", "tau2", "w1",
                     "w2"):
            assert getattr(r, name) is None and getattr(general, name) is None, name
        np.testing.assert_array_equal(r.M1, general.M1)


# -------------------------------------------------------------------------------------------
# drives crossed with frames, loads, out= and broadcasting


@SETTINGS
@given(v=ARM_VALUES, plat=st.sampled_from(sorted(PLATFORMS)),
       law=st.sampled_from(PROFILES + ("Cycloidal",)), duration=st.floats(0.3, 5.0),
       gear=st.tuples(st.floats(0.5, 300.0), st.floats(0.5, 300.0)),
       frame=st.sampled_from(["inertial", "platform"]), loads=st.booleans(),
       with_out=st.booleans())
def test_a_lossless_drive_without_rotor_is_the_bars(
        v: dict[str, float], plat: str, law: str, duration: float, gear: tuple[float, float],
        frame: str, loads: bool, with_out: bool) -> None:
    """Ideal gearboxes without rotor inertia: M is the bars' (in every frame, with loads and
    out=), tau = M / n, w = n times the joint's rate relative to its stator."""
    drives = (rrplane.Drive(gear=gear[0]), rrplane.Drive(gear=gear[1]))
    bare, armd = _arm(v, "float"), _arm(v, "float", drives=drives)
    p, m = PLATFORMS[plat], _law(law, duration)
    t = np.linspace(0.0, duration, 13)
    kw: dict[str, object] = {"frame": frame, "loads": loads}
    if with_out:
        kw["out"] = (np.full(13, np.nan), np.full(13, np.nan))
    r = rrplane.inverse_dynamics(armd, p, m, t, **kw)  # type: ignore[arg-type]
    ref = rrplane.inverse_dynamics(bare, p, m, t, frame=frame, loads=loads)  # type: ignore[arg-type]
    scale = max(1.0, float(np.max(np.abs(ref.M1))), float(np.max(np.abs(ref.M2))))
    tol = 1e-12 * scale
    np.testing.assert_allclose(r.M1, ref.M1, rtol=0, atol=tol)
    np.testing.assert_allclose(r.M2, ref.M2, rtol=0, atol=tol)
    np.testing.assert_allclose(r.tau1, ref.M1 / gear[0], rtol=0, atol=tol / gear[0])
    np.testing.assert_allclose(r.tau2, ref.M2 / gear[1], rtol=0, atol=tol / gear[1])
    s = m.states(t)
    np.testing.assert_allclose(r.w1, gear[0] * s.dphi1, rtol=1e-13, atol=1e-12)
    np.testing.assert_allclose(r.w2, gear[1] * (s.dphi2 - s.dphi1), rtol=1e-13, atol=1e-12)
    if with_out:
        assert r.M1 is kw["out"][0]  # type: ignore[index]
    if frame == "platform":
        assert r.terms is not None
        np.testing.assert_allclose(sum(x.M1 for x in r.terms.values()), r.M1, rtol=0, atol=tol)
        np.testing.assert_allclose(sum(x.M2 for x in r.terms.values()), r.M2, rtol=0, atol=tol)
    if loads:
        for q in ("Fx", "Fy", "Mz", "M0"):
            a, b = getattr(r.loads, q), getattr(ref.loads, q)
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(b))))


def test_arrays_of_drives_broadcast_against_arrays_of_arms() -> None:
    gears = np.array([10.0, 50.0, 100.0])
    d2 = rrplane.Drive(gear=30.0, rotor_inertia=2e-5, torque_max=1.0)
    drives = (rrplane.Drive(gear=gears, rotor_inertia=1e-4, viscous=1e-3, torque_max=2.0), d2)
    m2 = np.array([[0.5], [1.0]])
    arm = rrplane.Arm(0.8, 0.6, 1.2, m2, drives=drives)
    p, m = PLATFORMS["general"], _law("trapezoidal", 1.5)
    t = np.linspace(0.0, 1.5, 21)
    r = rrplane.inverse_dynamics(arm, p, m, t, loads=True)
    assert r.M1.shape == r.tau1.shape == r.w2.shape == r.loads.M0.shape == (2, 3, 21)
    for i in range(2):
        for j in range(3):
            one = rrplane.Arm(0.8, 0.6, 1.2, float(m2[i, 0]), drives=(rrplane.Drive(
                gear=float(gears[j]), rotor_inertia=1e-4, viscous=1e-3, torque_max=2.0), d2))
            e = rrplane.inverse_dynamics(one, p, m, t, loads=True)
            for k in ("M1", "M2", "tau1", "tau2", "w1", "w2"):
                np.testing.assert_array_equal(getattr(r, k)[i, j], getattr(e, k))
            np.testing.assert_array_equal(r.loads.M0[i, j], e.loads.M0)
    with pytest.raises(rrplane.ShapeError, match="gear1"):
        rrplane.Arm(0.8, 0.6, 1.2, np.array([0.5, 1.0]), drives=drives)
    with pytest.raises(rrplane.ShapeError, match="gear1"):
        rrplane.inverse_dynamics(rrplane.Arm(0.8, 0.6, 1.2, 0.7, drives=drives), p,
                                 rrplane.PointToPoint(np.array([1.0, 2.0]), 1.0, 1.0), t)


# -------------------------------------------------------------------------------------------
# combinations that are refused, each naming what is refused


ARMD = rrplane.Arm(0.8, 0.6, 1.2, 0.7, payload=0.2, drives=(
    rrplane.Drive(gear=50.0, rotor_inertia=1e-4, torque_max=2.0),
    rrplane.Drive(gear=30.0, rotor_inertia=1e-4, torque_max=1.0)))
BARE = rrplane.Arm(0.8, 0.6, 1.2, 0.7, payload=0.2)
T = np.linspace(0.0, 2.0, 11)
P2P = rrplane.PointToPoint(1.0, -1.5, 2.0, phi10=0.3, phi20=0.2)
CYC = rrplane.Cycloidal(1.0, -1.5, 2.0, phi10=0.3, phi20=0.2)
ROT = PLATFORMS["rotating"]
FREE = rrplane.Platform.free(5.0, 0.3)

REFUSED = {
    # (derivatives with drives, refused here before, are computed since docs/theory.md §18.2;
    # tests/dynamics/test_drive_derivatives.py; a drive's limit is refused by name there)
    "wrt drive limit": (lambda: rrplane.inverse_dynamics(ARMD, ROT, P2P, T, wrt="torque_max1"),
                        "wrt"),
    "free inverse": (lambda: rrplane.inverse_dynamics(ARMD, FREE, CYC, T), "drives"),
    "free simulate": (lambda: rrplane.simulate(ARMD, FREE, None, T), "drives"),
    "bias_forces": (lambda: rrplane.bias_forces(ARMD, ROT, P2P, T), "drives"),
    "energy": (lambda: rrplane.energy(ARMD, ROT, P2P, T), "drives"),
    "regressor": (lambda: rrplane.regressor(ARMD, ROT, P2P, T), "drives"),
    "identify": (lambda: rrplane.identify(ARMD, ROT, P2P, T, np.zeros(11), np.zeros(11)),
                 "drives"),
    "simulate Feedforward": (lambda: rrplane.simulate(ARMD, ROT, rrplane.Feedforward(P2P), T),
                             "torque"),
    "simulate Tracking": (lambda: rrplane.simulate(ARMD, ROT, rrplane.Tracking(P2P, 100.0, 20.0),
                                                   T), "torque"),
    # planned for an arm with drives: the plan's torques have no rotors (found here: the
    # drives were silently ignored and the bars' torques applied)
    "Feedforward planned with drives": (lambda: rrplane.Feedforward(P2P, arm=ARMD), "arm"),
    "Tracking planned with drives": (lambda: rrplane.Tracking(P2P, 100.0, 20.0, arm=ARMD),
                                     "arm"),
    "min_duration free": (lambda: rrplane.min_duration(ARMD, FREE, CYC), "platform"),
    "min_duration no drives": (lambda: rrplane.min_duration(BARE, ROT, P2P), "drives"),
    "min_duration spin-up": (lambda: rrplane.min_duration(ARMD, PLATFORMS["spin-up"], P2P),
                             "spin_duration"),
    "min_duration omega_dot": (lambda: rrplane.min_duration(ARMD, PLATFORMS["general"], P2P),
                               "omega_dot"),
    "regressor central field": (lambda: rrplane.regressor(BARE, PLATFORMS["station"], P2P, T),
                                "central_mu"),
    "Regressor.torques NaN": (lambda: rrplane.regressor(BARE, ROT, P2P, T).torques(
        [np.nan, 1.0, 1.0, 1.0]), "pi"),
}


@pytest.mark.parametrize("case", sorted(REFUSED))
def test_combinations_refused_clearly(case: str) -> None:
    call, name = REFUSED[case]
    with pytest.raises(rrplane.ParameterError) as info:
        call()
    assert info.value.name == name or name in str(info.value), (info.value.name, info.value)


def test_a_plan_for_the_bars_still_drives_an_arm_without_drives() -> None:
    """The refusal above is of drives in the plan only: the same plan without them runs and
    tracks (feedforward of the exact model: the law is followed)."""
    r = rrplane.simulate(BARE, ROT, rrplane.Feedforward(P2P, arm=BARE), T, rtol=1e-10,
                         atol=1e-12)
    s = P2P.states(T)
    np.testing.assert_allclose(r.phi1, s.phi1, atol=1e-6)
    np.testing.assert_allclose(r.phi2, s.phi2, atol=1e-6)


# -------------------------------------------------------------------------------------------
# out= across paths


@pytest.mark.parametrize("arm", ["bare", "drives"])
@pytest.mark.parametrize("opts", [{}, {"threads": 1}, {"loads": True}, {"frame": "platform"},
                                  {"wrt": "m1"}])
def test_out_refusals_are_the_same_on_every_path(arm: str, opts: dict[str, object]) -> None:
    a = BARE if arm == "bare" else ARMD
    good = np.empty(11)
    ro = np.empty(11)
    ro.setflags(write=False)
    tt = T.copy()
    big = np.empty(12)
    cases = [
        ((good, good), rrplane.ParameterError, "overlap"),
        ((big[:11], big[1:]), rrplane.ParameterError, "overlap"),
        ((good, np.empty(10)), rrplane.ShapeError, "out.M2"),
        ((good, np.empty(11, dtype=np.float32)), rrplane.ParameterError, "float64"),
        ((good, np.empty(11, dtype=">f8")), rrplane.ParameterError, "float64"),
        ((good, ro), rrplane.ParameterError, "read-only"),
        ((tt, np.empty(11)), rrplane.ParameterError, "in use"),
    ]
    for out, exc, match in cases:
        with pytest.raises(exc, match=match):
            rrplane.inverse_dynamics(a, ROT, P2P, tt, out=out, **opts)  # type: ignore[arg-type]
    np.testing.assert_array_equal(tt, T)  # the times given as an output are left alone
    # one result's arrays reused for another call of the same shape, its old values replaced
    first = rrplane.inverse_dynamics(a, ROT, CYC, T, **opts)  # type: ignore[arg-type]
    again = rrplane.inverse_dynamics(a, ROT, P2P, T, out=first, **opts)  # type: ignore[arg-type]
    fresh = rrplane.inverse_dynamics(a, ROT, P2P, T, **opts)  # type: ignore[arg-type]
    assert again.M1 is first.M1
    np.testing.assert_array_equal(again.M1, fresh.M1)
    np.testing.assert_array_equal(again.M2, fresh.M2)
    with pytest.raises(rrplane.ShapeError):
        rrplane.inverse_dynamics(a, ROT, P2P, T[:7], out=first, **opts)  # type: ignore[arg-type]


# -------------------------------------------------------------------------------------------
# sizing at the edges


def test_a_limit_below_the_arithmetics_resolution_is_refused_by_name() -> None:
    """Found here: on a rotating platform without a field drive 1's torque vanishes at rest, so
    a tiny torque_max1 is met only at a duration where the torque is lost to rounding; the
    search then reported 'feasible' with no binding limit (an index of 2^64: IndexError)."""
    p, m = ROT, P2P
    for limit in (1e-300, 1e-30):
        arm = rrplane.Arm(0.8, 0.6, 1.2, 0.7, drives=(rrplane.Drive(torque_max=limit),
                                                      rrplane.Drive()))
        with pytest.raises(rrplane.ParameterError, match="torque_max1") as info:
            rrplane.min_duration(arm, p, m, samples=65)
        assert info.value.name == "torque_max1" and info.value.value == limit
    # a small limit the arithmetic resolves: the duration found meets it at ratio 1, checked
    # by the inverse dynamics at that duration (the torque at rest being 0, the use is
    # inertial and Coriolis only)
    arm = rrplane.Arm(0.8, 0.6, 1.2, 0.7, drives=(rrplane.Drive(torque_max=1e-6),
                                                  rrplane.Drive()))
    s = rrplane.min_duration(arm, p, m, samples=65)
    assert str(s.binding) == "torque_max1"
    tt = np.linspace(0.0, float(s.duration), 65)
    r = rrplane.inverse_dynamics(arm, p, s.law, tt)
    assert abs(float(np.max(np.abs(r.tau1))) / 1e-6 - 1.0) < 1e-6


def test_a_huge_sample_count_is_a_memory_error_not_an_abort() -> None:
    """Found here: min_duration(samples=10**12) aborted the interpreter (Rust's allocation
    failure handler). Run in a subprocess so that a regression cannot take pytest down."""
    code = ("import rrplane\n"
            "arm = rrplane.Arm(0.8, 0.6, 1.2, 0.7, drives=(rrplane.Drive(torque_max=2.0), "
            "rrplane.Drive()))\n"
            "try:\n"
            "    rrplane.min_duration(arm, rrplane.Platform.rotating(1.0), "
            "rrplane.PointToPoint(1.0, -1.0, 1.0), samples=10**15)\n"
            "except rrplane.ParameterError as e:\n"
            "    print('ParameterError', e.name)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    # issue 25 item 10: more than 10^6 samples is refused by name before the core (which
    # would answer MemoryError for 10^15, and ignore Ctrl-C for seconds at 10^8)
    assert r.stdout.strip() == "ParameterError samples"


@pytest.mark.parametrize("profile", PROFILES + ("Cycloidal",))
@pytest.mark.parametrize("plat", ["fixed", "ground", "rotating", "station"])
def test_min_duration_meets_its_binding_limit(profile: str, plat: str) -> None:
    p, m = PLATFORMS[plat], _law(profile, 2.0)
    s = rrplane.min_duration(ARMD, p, m, samples=129)
    T_ = float(s.duration)
    tt = np.linspace(0.0, 1.0, 129) * T_
    tt[-1] = T_
    r = rrplane.inverse_dynamics(ARMD, p, s.law, tt)
    # numpy's own reductions: peak |tau| over the limits (both drives limit the torque only)
    ratios = [2.0 / np.max(np.abs(r.tau1)), 1.0 / np.max(np.abs(r.tau2))]
    assert min(ratios) == pytest.approx(1.0, abs=1e-9)
    assert str(s.binding) == ("torque_max1" if ratios[0] < ratios[1] else "torque_max2")


# -------------------------------------------------------------------------------------------
# sweeps: the drives' reductions and the linear path against the direct one


def test_sweep_with_drives_reduces_as_numpy_does() -> None:
    t = np.linspace(0.0, 2.0, 41)
    grid = {"gear1": [10.0, 50.0], "m2": [0.5, 1.0], "payload": [0.0, 0.3]}
    ds = rrplane.sweep(ARMD, PLATFORMS["general"], P2P, t, grid)
    d2 = ARMD.drives[1]
    for i, g1 in enumerate(grid["gear1"]):
        for j, m2 in enumerate(grid["m2"]):
            for k, pl in enumerate(grid["payload"]):
                d1 = rrplane.Drive(gear=g1, rotor_inertia=1e-4, torque_max=2.0)
                a = rrplane.Arm(0.8, 0.6, 1.2, m2, payload=pl, drives=(d1, d2))
                r = rrplane.inverse_dynamics(a, PLATFORMS["general"], P2P, t)
                rms = lambda x: math.sqrt(float(np.trapezoid(x * x, t)) / (t[-1] - t[0]))  # noqa: E731
                want = {"M1_peak": np.max(np.abs(r.M1)), "tau1_peak": np.max(np.abs(r.tau1)),
                        "tau2_rms": rms(r.tau2), "w1_peak": np.max(np.abs(r.w1)),
                        "margin": min(2.0 / np.max(np.abs(r.tau1)),
                                      1.0 / np.max(np.abs(r.tau2)))}
                for name, value in want.items():
                    got = float(ds[name].values[i, j, k])
                    assert got == pytest.approx(float(value), rel=1e-12), name


GRIDS = [
    {"m1": [0.5, 2.0], "payload": [0.0, 0.3]},           # linear
    {"J1": [0.01, 0.1], "c2": [0.1, 0.3], "l2": [0.4, 0.6]},  # linear, l2 included
    {"m2": [0.5, 1.0], "omega": [0.0, 1.0]},             # linear with a platform parameter
    {"m2": [0.5, 1.0], "l1": [0.7, 0.8]},                # linear with l1 (not linear)
    {"m2": [0.5, 1.0], "A1": [0.5, 1.0]},                # linear with a law parameter
]


@pytest.mark.parametrize("grid", GRIDS, ids=lambda g: "-".join(g))
@pytest.mark.parametrize("plat", ["fixed", "rotating", "spin-up", "general", "station"])
@pytest.mark.parametrize("motion", ["p2p", "cyc", "states"])
def test_sweep_linear_path_is_the_direct_path(grid: dict[str, list[float]], plat: str,
                                              motion: str, monkeypatch: pytest.MonkeyPatch
                                              ) -> None:
    if plat == "station" and "omega" in grid:
        pytest.skip("a station's omega follows its altitude (refused, tested in test_sweep)")
    if motion == "states" and "A1" in grid:
        pytest.skip("explicit joint states have no A1")
    t = np.linspace(0.0, 2.0, 33)
    mot = {"p2p": P2P, "cyc": CYC,
           "states": rrplane.JointStates(np.sin(t), np.cos(t), np.cos(t), -np.sin(t),
                                         -np.sin(t), -np.cos(t))}[motion]
    chunks = importlib.import_module("rrplane.grid.chunks")
    for frame, reduce in (("inertial", None), ("platform", None),
                          ("inertial", ["M1_peak", "work", "F_peak"])):
        fast = rrplane.sweep(BARE, PLATFORMS[plat], mot, t, grid, frame=frame, reduce=reduce,
                             window=True)
        with monkeypatch.context() as mp:
            mp.setattr(chunks, "linear_grid", lambda names: False)
            direct = rrplane.sweep(BARE, PLATFORMS[plat], mot, t, grid, frame=frame,
                                   reduce=reduce, window=True)
        assert list(fast.data_vars) == list(direct.data_vars)
        for v in fast.data_vars:
            a, b = fast[v].values, direct[v].values
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * max(1.0, np.max(abs(b))),
                                       err_msg=f"{v} {frame}")


# -------------------------------------------------------------------------------------------
# the accessors: shapes of scalars and batches, the closed form, the derivatives


@SETTINGS
@given(v=ARM_VALUES, phi=st.tuples(st.floats(-4, 4), st.floats(-4, 4)),
       batch=st.sampled_from(["scalar", "angles", "arm", "both"]))
def test_mass_matrix_is_the_closed_form(v: dict[str, float], phi: tuple[float, float],
                                        batch: str) -> None:
    l1 = np.array([v["l1"], 1.1 * v["l1"]]) if batch in ("arm", "both") else v["l1"]
    arm = rrplane.Arm(l1, v["l2"], v["m1"], v["m2"], payload=v["payload"])
    p1 = np.array([phi[0], phi[0] + 0.5, phi[0] - 1.0]) if batch in ("angles", "both") else phi[0]
    mm = rrplane.mass_matrix(arm, ROT, p1, phi[1])
    # docs/theory.md §3.1: A11 = m1 c1^2 + J1 + (m2 + mp) l1^2 = m1 l1^2 / 3 + (m2 + mp) l1^2,
    # A22 = m2 l2^2 / 3 + mp l2^2, A12 = l1 (m2 l2 / 2 + mp l2)
    L1 = np.asarray(l1)[..., None] if batch == "both" else np.asarray(l1)
    a11 = v["m1"] * L1**2 / 3 + (v["m2"] + v["payload"]) * L1**2
    a22 = v["m2"] * v["l2"] ** 2 / 3 + v["payload"] * v["l2"] ** 2
    a12 = L1 * (v["m2"] * v["l2"] / 2 + v["payload"] * v["l2"])
    c = np.cos(phi[1] - np.asarray(p1))
    shape = {"scalar": (2, 2), "angles": (3, 2, 2), "arm": (2, 2, 2), "both": (2, 3, 2, 2)}
    assert mm.shape == shape[batch]
    np.testing.assert_allclose(mm[..., 0, 0], np.broadcast_to(a11, mm.shape[:-2]), rtol=1e-13)
    np.testing.assert_allclose(mm[..., 1, 1], np.broadcast_to(a22, mm.shape[:-2]), rtol=1e-13)
    np.testing.assert_allclose(mm[..., 0, 1], a12 * c, rtol=1e-12, atol=1e-13)
    np.testing.assert_array_equal(mm[..., 0, 1], mm[..., 1, 0])


@pytest.mark.parametrize("name", ["m2", "omega", "A2", "duration", "gravity_y"])
@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_derivatives_with_loads_out_and_frames_are_central_differences(name: str,
                                                                       frame: str) -> None:
    p0 = {"omega": 0.4, "gravity_y": -9.81}
    law0 = {"A2": -1.5, "duration": 2.0}
    arm0 = {"m2": 0.7}
    # inside the move: at t = duration the acceleration has a kink in the duration (the move
    # ends), where a central difference averages the two one-sided derivatives
    t = np.linspace(0.0, 1.9, 17)

    def call(h: float, **kw: object) -> rrplane.InverseResult:
        a, p, m = dict(arm0), dict(p0), dict(law0)
        for d in (a, p, m):
            if name in d:
                d[name] += h
        arm = rrplane.Arm(0.8, 0.6, 1.2, a["m2"], payload=0.2)
        plat = rrplane.Platform(p["omega"], 0.0, (0.3, p["gravity_y"]), omega_dot=0.1)
        law = rrplane.PointToPoint(1.0, m["A2"], m["duration"], phi10=0.3, phi20=0.2)
        return rrplane.inverse_dynamics(arm, plat, law, t, frame=frame, loads=True,
                                        **kw)  # type: ignore[arg-type]

    out = (np.empty(17), np.empty(17))
    r = call(0.0, wrt=(name,), out=out)
    assert r.M1 is out[0]
    h = 1e-6
    hi, lo = call(h), call(-h)
    g = r.grad[name]  # type: ignore[index]
    for got, a, b in ((g.M1, hi.M1, lo.M1), (g.M2, hi.M2, lo.M2),
                      (g.loads.M0, hi.loads.M0, lo.loads.M0),
                      (g.loads.Fx, hi.loads.Fx, lo.loads.Fx)):
        fd = (a - b) / (2 * h)
        np.testing.assert_allclose(got, fd, rtol=1e-5, atol=1e-6 * max(1.0, np.max(abs(fd))))


# -------------------------------------------------------------------------------------------
# drive_reductions given what a user has at hand


@pytest.mark.filterwarnings("ignore:drive_reductions.t, drives, series. is deprecated")
def test_drive_reductions_refuses_what_is_not_a_result_with_drives() -> None:
    """Found here: a mapping without tau1 was a KeyError, drives=(1, 2) an AttributeError, a
    series of another length a core message about 'length 0'."""
    series = {k: np.zeros(11) for k in ("tau1", "tau2", "w1", "w2")}
    d = ARMD.drives
    with pytest.raises(rrplane.ParameterError, match="missing tau1"):
        rrplane.drive_reductions(T, d, {})
    with pytest.raises(rrplane.ParameterError, match=r"drives\[0\] = 1"):
        rrplane.drive_reductions(T, (1, 2), series)  # type: ignore[arg-type]
    with pytest.raises(rrplane.ShapeError, match=r"tau2: expected shape \(11,\)"):
        rrplane.drive_reductions(T, d, {**series, "tau2": np.zeros(5)})
    with pytest.raises(rrplane.ShapeError, match="drives"):
        rrplane.drive_reductions(T, (rrplane.Drive(gear=[1.0, 2.0]), rrplane.Drive()), series)
    with pytest.raises(rrplane.ParameterError, match="text"):
        rrplane.drive_reductions(T, d, {**series, "w1": "fast"})
    r = rrplane.inverse_dynamics(ARMD, ROT, P2P, T)
    red = rrplane.drive_reductions(r)
    assert float(red.tau1_peak) == float(np.max(np.abs(r.tau1)))
    assert float(red.margin) == pytest.approx(min(2.0 / np.max(np.abs(r.tau1)),
                                                     1.0 / np.max(np.abs(r.tau2))), rel=1e-14)


@pytest.mark.parametrize("plat", ["ground", "rotating", "general"])
def test_simulate_with_drives_follows_the_inverse_dynamics_torques(plat: str) -> None:
    """The two kernels with rotors agree: the torques inverse_dynamics gives with drives,
    applied by simulate to the same arm with drives, reproduce the law (and without the rotors'
    share they do not)."""
    p = PLATFORMS[plat]
    t = np.linspace(0.0, 2.0, 1001)
    drives = (rrplane.Drive(gear=50.0, rotor_inertia=1e-3), rrplane.Drive(gear=30.0,
                                                                         rotor_inertia=1e-3))
    arm = rrplane.Arm(0.8, 0.6, 1.2, 0.7, drives=drives)
    r = rrplane.inverse_dynamics(arm, p, P2P, t)
    s0 = P2P.states(t)
    kw = dict(q0=(0.3, 0.2), dq0=(0.0, 0.0), rtol=1e-11, atol=1e-12)
    sim = rrplane.simulate(arm, p, rrplane.SampledTorque(t, r.M1, r.M2, interpolation="cubic"),
                           t, **kw)
    assert np.max(np.abs(sim.phi1 - s0.phi1)) < 1e-6
    assert np.max(np.abs(sim.phi2 - s0.phi2)) < 1e-6
    bars = rrplane.inverse_dynamics(rrplane.Arm(0.8, 0.6, 1.2, 0.7), p, P2P, t)
    off = rrplane.simulate(arm, p, rrplane.SampledTorque(t, bars.M1, bars.M2,
                                                         interpolation="cubic"), t, **kw)
    assert np.max(np.abs(off.phi1 - s0.phi1)) > 1e-3


@pytest.mark.filterwarnings("ignore:drive_reductions.t, drives, series. is deprecated")
@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("key", ["tau1", "tau2", "w1", "w2"])
def test_drive_reductions_refuse_a_non_finite_series(key: str, bad: float) -> None:
    """A NaN or inf in a series would reduce to NaN peaks and margins: refused, named."""
    d = rrplane.Drive(gear=10.0, torque_max=1.0)
    t = np.linspace(0.0, 1.0, 11)
    series = {k: np.sin(t + i) for i, k in enumerate(("tau1", "tau2", "w1", "w2"))}
    series[key] = series[key].copy()
    series[key][3] = bad
    with pytest.raises(rrplane.ParameterError, match=key) as info:
        rrplane.drive_reductions(t, (d, d), series)
    assert info.value.name == key
