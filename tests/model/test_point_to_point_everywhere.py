"""PointToPoint everywhere a motion is accepted: forward dynamics, batches and the shared
motion cache, sweeps over profiles (Dataset, zarr store, fingerprint), TOML and the CLI, and
its bad input (docs/theory.md §14).

References: the law's own states (a feedforward simulation must follow them to the solver's
tolerance, a tracking one from an offset converges as e'' + kd e' + kp e = 0), single-design
calls (a batch and a sweep must equal a loop of them), and specific error messages.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rrplane
from oracles.reductions import reductions
from rrplane import ParameterError, PointToPoint
from rrplane.cli import build_parser, law_from_args
from rrplane.grid.config import parse_config

ARM = rrplane.Arm(1.0, 0.8, 1.2, 0.7, payload=0.3)


@pytest.mark.parametrize("profile", ["poly345", "modified_sine", "trapezoidal"])
def test_feedforward_follows_the_move_on_a_rotating_platform(profile: str) -> None:
    law = PointToPoint(0.9, -1.3, 1.2, profile=profile, phi10=0.4, phi20=1.0)
    platform = rrplane.Platform(0.8, 0.5, (0.0, -1.0), omega_dot=0.1)
    t = np.linspace(0.0, 1.6, 81)  # past the end: the torques then hold the pose
    r = rrplane.simulate(ARM, platform, rrplane.Feedforward(law), t, rtol=1e-11, atol=1e-12)
    ref = law.states(t)
    assert r.phi1[0] == 0.4 and r.phi2[0] == 1.0  # the initial state is the law's at t[0]
    assert np.max(np.abs(r.phi1 - ref.phi1)) < 1e-7
    assert np.max(np.abs(r.phi2 - ref.phi2)) < 1e-7
    assert np.max(np.abs(r.dphi2[t > 1.2])) < 1e-6  # at rest after the move


def test_tracking_converges_to_the_move() -> None:
    law = PointToPoint(1.0, 0.5, 2.0, profile="cycloidal", phi10=-0.2)
    kp, kd = 100.0, 20.0
    t = np.linspace(0.0, 2.0, 201)
    r = rrplane.simulate(ARM, rrplane.Platform.rotating(0.5), rrplane.Tracking(law, kp, kd), t,
                         q0=(-0.1, 0.0), dq0=(0.0, 0.0), rtol=1e-11, atol=1e-12)
    e = law.states(t).phi1 - r.phi1
    # critically damped: e(t) = e0 (1 + 10 t) exp(-10 t) with e0 = -0.1
    want = -0.1 * (1 + 10 * t) * np.exp(-10 * t)
    assert np.max(np.abs(e - want)) < 1e-7


def test_a_batch_equals_single_calls_bit_for_bit() -> None:
    t = np.linspace(-0.1, 1.1, 97)
    p = rrplane.Platform(0.7, 0.3, (0.5, -9.81), omega_dot=0.1)
    # amplitudes per design (the core shares the profile in time), then profiles per design
    # (nothing shared), then every parameter shared (the whole motion shared)
    cases = [PointToPoint(np.array([0.5, -1.0, 2.0]), 1.5, 0.9, profile="modified_trapezoid",
                          phi10=np.array([0.0, 1.0, -1.0])),
             PointToPoint(1.0, 2.0, 0.9, profile=np.array(rrplane.PROFILES)),
             PointToPoint(1.0, 2.0, np.array([0.5, 0.9]), profile="harmonic")]
    for law in cases:
        arm = rrplane.Arm(np.full(law.shape, 1.0), 1.0, 1.0, 1.0)
        r = rrplane.inverse_dynamics(arm, p, law, t)
        for i in np.ndindex(law.shape):
            one = PointToPoint(*(np.asarray(v)[i] if np.ndim(v) else v
                                 for v in (law.A1, law.A2, law.duration)),
                               profile=str(np.asarray(law.profile)[i]) if np.ndim(law.profile)
                               else law.profile,
                               phi10=np.asarray(law.phi10)[i] if np.ndim(law.phi10)
                               else law.phi10)
            s = rrplane.inverse_dynamics(rrplane.Arm(1.0, 1.0, 1.0, 1.0), p, one, t)
            assert np.array_equal(r.M1[i], s.M1) and np.array_equal(r.M2[i], s.M2)
    shared = PointToPoint(1.0, 2.0, 0.9, profile="poly4567")
    r = rrplane.inverse_dynamics(rrplane.Arm(np.array([1.0, 1.0]), 1.0, 1.0, 1.0), p, shared, t)
    s = rrplane.inverse_dynamics(rrplane.Arm(1.0, 1.0, 1.0, 1.0), p, shared, t)
    assert np.array_equal(r.M1[1], s.M1)


def test_a_sweep_over_profiles_and_durations(tmp_path: object) -> None:
    law = PointToPoint(1.0, 2.0, 1.0, profile="cycloidal")
    t = np.linspace(0.0, 1.0, 201)
    grid = {"profile": ["poly345", "modified_sine", "trapezoidal"], "duration": [0.5, 1.0]}
    p = rrplane.Platform.rotating(0.7)
    store = f"{tmp_path}/laws.zarr"
    ds = rrplane.sweep(ARM, p, law, t, grid, store=store)
    assert list(ds["profile"].values) == grid["profile"] and ds.attrs["law"] == "point_to_point"
    for i, name in enumerate(grid["profile"]):
        for j, d in enumerate(grid["duration"]):
            m = PointToPoint(1.0, 2.0, d, profile=name)
            r = rrplane.inverse_dynamics(ARM, p, m, t)
            s = m.states(t)
            want = reductions(r.M1, r.M2, s.dphi1, s.dphi2, t)
            for k, w in want.items():
                assert float(ds[k].values[i, j]) == pytest.approx(w, rel=1e-11, abs=1e-12)
    back = rrplane.open_sweep(store)
    assert list(back["profile"].values) == grid["profile"]
    np.testing.assert_array_equal(back["M1_peak"].values, ds["M1_peak"].values)
    # the same call resumes from the store; another profile list is another sweep
    again = rrplane.sweep(ARM, p, law, t, grid, store=store)
    np.testing.assert_array_equal(again["M2_rms"].values, ds["M2_rms"].values)
    with pytest.raises(rrplane.SweepStoreError):
        rrplane.sweep(ARM, p, law, t, {**grid, "profile": ["poly345", "harmonic", "trapezoidal"]},
                      store=store)


def test_a_sweep_refuses_the_other_laws_parameters() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ParameterError, match="duration"):
        rrplane.sweep(ARM, rrplane.Platform.fixed(), rrplane.Cycloidal(1, 2, 6.0), t,
                      {"duration": [1.0, 2.0]})
    with pytest.raises(ParameterError, match="omega0"):
        rrplane.sweep(ARM, rrplane.Platform.fixed(), PointToPoint(1, 2, 1.0), t,
                      {"omega0": [1.0, 2.0]})
    with pytest.raises(ParameterError, match="unknown profile.*poly345"):
        rrplane.sweep(ARM, rrplane.Platform.fixed(), PointToPoint(1, 2, 1.0), t,
                      {"profile": ["poly345", "cubic"]})


def test_forward_sweep_over_start_angles_follows_each_move() -> None:
    law = PointToPoint(1.0, -0.5, 0.8, profile="poly345")
    t = np.linspace(0.0, 1.0, 41)
    ds = rrplane.sweep(ARM, rrplane.Platform.rotating(0.5), None, t, {"phi10": [-1.0, 0.5]},
                       dynamics="forward", torque=rrplane.Feedforward(law))
    for i, phi10 in enumerate([-1.0, 0.5]):
        assert float(ds["phi1_final"].values[i]) == pytest.approx(phi10 + 1.0, abs=1e-6)


def test_toml_and_cli_build_a_move() -> None:
    cfg = parse_config({"motion": {"A1": 0.5, "duration": 2.0, "profile": "modified_trapezoid",
                                   "phi20": 0.25}}, "test")
    law = cfg.motion
    assert isinstance(law, PointToPoint) and law.profile == "modified_trapezoid"
    assert (law.duration, law.phi20, law.A2) == (2.0, 0.25, 2.0)
    assert cfg.t[-1] == 2.0  # the default time span is the move
    with pytest.raises(rrplane.ConfigError, match="omega0"):
        parse_config({"motion": {"omega0": 3.0, "duration": 2.0}}, "test")
    with pytest.raises(rrplane.ConfigError, match="profile"):
        parse_config({"motion": {"profile": "cubic"}}, "test")
    args = build_parser().parse_args(["torques", "--duration", "0.7", "--profile", "trapezoidal",
                                      "--accel-fraction", "0.25", "--out", "x.csv"])
    law = law_from_args(args)
    assert isinstance(law, PointToPoint) and float(law.accel_fraction) == 0.25
    cyc = law_from_args(build_parser().parse_args(["torques", "--phi10", "0.3", "--out", "x"]))
    assert isinstance(cyc, rrplane.Cycloidal) and cyc.phi10 == 0.3
    assert float(cyc.omega0) == 2 * math.pi


@pytest.mark.parametrize("kw, name, value", [
    ({"profile": "cubic"}, "profile", "'cubic'"),
    ({"profile": "Cycloidal"}, "profile", "'Cycloidal'"),
    ({"profile": ["poly345", "bang"]}, "profile", "'bang'"),
    ({"profile": 3}, "profile", "3"),
    ({"accel_fraction": 0.0}, "accel_fraction", "0"),
    ({"accel_fraction": 0.51}, "accel_fraction", "0.51"),
    ({"accel_fraction": -1.0}, "accel_fraction", "-1"),
    ({"accel_fraction": math.inf}, "accel_fraction", "inf"),
    ({"duration": 0.0}, "duration", "0"),
    ({"duration": -2.0}, "duration", "-2"),
    ({"duration": math.nan}, "duration", "NaN"),
    ({"duration": math.inf}, "duration", "inf"),
    ({"phi10": math.nan}, "phi10", "NaN"),
    ({"phi20": -math.inf}, "phi20", "-inf"),
    ({"A1": math.inf}, "A1", "inf"),
])
def test_bad_input_names_the_parameter_and_its_value(kw: dict, name: str, value: str) -> None:
    args = {"A1": 1.0, "A2": 2.0, "duration": 1.0, **kw}
    with pytest.raises(ParameterError) as info:
        PointToPoint(args.pop("A1"), args.pop("A2"), args.pop("duration"), **args)
    msg = str(info.value)
    assert msg.startswith(f"{name} = {value}"), msg
    if name == "profile" and kw["profile"] != 3:
        assert "known: " + ", ".join(rrplane.PROFILES) in msg


def test_bad_start_angles_of_the_cycloidal_law() -> None:
    with pytest.raises(ParameterError, match=r"^phi10 = inf"):
        rrplane.Cycloidal(1.0, 2.0, 6.0, phi10=math.inf)
    with pytest.raises(ParameterError, match=r"^phi20 = NaN \(at index 1\)"):
        rrplane.Cycloidal(1.0, 2.0, 6.0, phi20=np.array([0.0, math.nan]))


def test_core_refuses_a_bad_profile_code() -> None:
    from rrplane import _core
    one = np.ones(1)
    with pytest.raises(ParameterError, match=r"^profile = 7: must be the code of a known"):
        _core.validate(1, motion=_core.PointToPointColumns(A1=one, A2=one, duration=one,
                                                          profile=np.full(1, 7.0)))


def test_a_toml_sweep_over_profiles() -> None:
    cfg = parse_config({"motion": {"duration": 0.5},
                        "grid": {"profile": ["harmonic", "poly4567"], "A2": [1.0, 3.0]},
                        "t": {"count": 11}}, "test")
    ds = cfg.run()
    assert list(ds["profile"].values) == ["harmonic", "poly4567"]
    m = PointToPoint(1.0, 3.0, 0.5, profile="poly4567")
    r = rrplane.inverse_dynamics(cfg.arm, cfg.platform, m, cfg.t)
    assert float(ds["M1_peak"].values[1, 1]) == pytest.approx(np.max(np.abs(r.M1)), rel=1e-12)
    with pytest.raises(rrplane.ConfigError, match="profile"):
        parse_config({"motion": {"duration": 0.5}, "grid": {"profile": ["harmonic", "x"]}},
                     "test")


def test_rk4_feedforward_follows_the_move() -> None:
    # RK4 runs designs in vector lanes; its error falls as the step to the fourth power.
    law = PointToPoint(np.array([0.6, -0.9]), 1.1, 1.0, profile="poly4567", phi20=0.5)
    arm = rrplane.Arm(np.array([1.0, 0.8]), 1.0, 1.0, 1.0)
    t = np.linspace(0.0, 1.2, 61)
    errs = []
    for step in (0.01, 0.005):
        r = rrplane.simulate(arm, rrplane.Platform.rotating(0.6), rrplane.Feedforward(law), t,
                             method="rk4", step=step)
        errs.append(float(np.max(np.abs(r.phi1 - law.states(t).phi1))))
    assert errs[0] < 1e-6 and 8 < errs[0] / errs[1] < 32, errs
