"""The loads on the platform (docs/theory.md §12) against independent references.

* Pinocchio's RNEA on the chain platform joint + two bars (``tests/oracles/pinocchio_loads.py``):
  the drive's torque M0 is the platform joint's torque, the force and torque at O the spatial
  force the hinge O transmits. Tolerance: per quantity, ``max |rrplane - pinocchio| <= 1e-10 S``
  with S the largest |value| Pinocchio gives for that quantity on the case (F: max |Fx|, |Fy|).
  The station adds Pinocchio's own rounding with Earth-centred lever arms (see
  :func:`test_station_against_pinocchio`).
* mpmath quadrature of the gravity gradient's force and moment.
* Hand calculations: an arm at rest on a fixed platform in a uniform field; the loads' linearity
  in the masses (a massless-ish arm gives proportionally vanishing loads).
* The two frames against each other (separate code in the core), 1e-12 relative.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import rrplane
from oracles.bars import Bars
from oracles.constants import EARTH_RADIUS, EPS, GENERAL_BARS, MU_EARTH, STATION_ALTITUDE
from oracles.motion import Rate
from oracles.pinocchio_loads import mp_gradient_wrench, pinocchio_loads

QUANTITIES = ("Fx", "Fy", "Mz", "M0")
PIN_REL_TOL = 1e-10
FRAME_REL_TOL = 1e-12

#: Platform cases: (rate law, radius, field, platform inertia).
CASES: dict[str, tuple[Rate, float, tuple[float, float], float]] = {
    "fixed": (Rate(0.0), 0.0, (0.0, 0.0), 0.0),
    "fixed_ground": (Rate(0.0), 0.0, (0.0, -9.81), 0.0),
    "rotating": (Rate(1.3), 0.0, (0.0, 0.0), 0.0),
    "spin_up": (Rate(2.0, duration=0.7), 1.5, (0.3, -9.81), 4.0),
    "general": (Rate(0.9, omega_dot=0.6), 2.0, (0.7, -9.81), 2.5),
}
BARS = {
    "paper": Bars(1.0, 1.0, 1.0, 1.0),
    "general": GENERAL_BARS,
    "payload": Bars(1.2, 0.8, 2.0, 0.7, c1=0.5, c2=0.45, j1=0.3, j2=0.05, payload=0.3),
}


def _states(seed: int, n: int) -> tuple[np.ndarray, rrplane.JointStates]:
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 2.0, n))
    x = [rng.uniform(-3, 3, n), rng.uniform(-3, 3, n), rng.uniform(-2, 2, n),
         rng.uniform(-3, 3, n), rng.uniform(-10, 10, n), rng.uniform(-10, 10, n)]
    return t, rrplane.JointStates(*x)


def _platform(rate: Rate, radius: float, g: tuple[float, float], ip: float) -> rrplane.Platform:
    return rrplane.Platform(rate.omega, radius, g, omega_dot=rate.omega_dot,
                            spin_duration=rate.duration, inertia=ip)


def _oracle(bars: Bars, rate: Rate, radius: float, g: tuple[float, float], ip: float,
            t: np.ndarray, s: rrplane.JointStates) -> np.ndarray:
    return pinocchio_loads(bars, radius, ip, g[0], g[1], rate.theta(t), rate.w(t), rate.wd(t),
                           s.phi1, s.phi2, s.dphi1, s.dphi2, s.ddphi1, s.ddphi2)


def _core(bars: Bars, platform: rrplane.Platform, t: np.ndarray, s: rrplane.JointStates,
          frame: str) -> np.ndarray:
    res = rrplane.inverse_dynamics(bars.arm(), platform, s, t, frame=frame, loads=True)
    return np.stack([getattr(res.loads, q) for q in QUANTITIES])


def _rel_errors(got: np.ndarray, want: np.ndarray) -> dict[str, float]:
    """Per quantity, max |got - want| over the largest |want| (F: of both components)."""
    scale_f = float(np.max(np.abs(want[:2])))
    out = {}
    for i, q in enumerate(QUANTITIES):
        scale = scale_f if i < 2 else float(np.max(np.abs(want[i])))
        out[q] = float(np.max(np.abs(got[i] - want[i]))) / scale if scale > 0 else 0.0
    return out


@pytest.mark.parametrize("frame", ["inertial", "platform"])
@pytest.mark.parametrize("bars", list(BARS))
@pytest.mark.parametrize("case", list(CASES))
def test_against_pinocchio(case: str, bars: str, frame: str) -> None:
    rate, radius, g, ip = CASES[case]
    t, s = _states(hash((case, bars)) % 2**32, 40)
    want = _oracle(BARS[bars], rate, radius, g, ip, t, s)
    got = _core(BARS[bars], _platform(rate, radius, g, ip), t, s, frame)
    errs = _rel_errors(got, want)
    assert max(errs.values()) <= PIN_REL_TOL, errs
    if case == "fixed":  # no platform motion, no field: the drive holds -Mz only
        assert np.allclose(want[3], -want[2], rtol=0, atol=1e-12 * np.max(np.abs(want[2])))


def station_allowance(omega: float, radius: float, mass: float) -> float:
    """Pinocchio's own rounding of the torque about O on the station's Earth-centred chain: its
    velocities are of the orbital speed v = W R, and RNEA's cancellations leave about eps m v^2
    on the torques about the joints (as for the motor torques,
    tests/dynamics/test_pinocchio.py). Returns 4 eps m v^2 (N m)."""
    v = omega * radius
    return 4 * EPS * mass * v * v


@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_station_against_pinocchio(frame: str) -> None:
    """The paper's station (400 km, uniform field). Measured: the force at O agrees to 3.4e-13
    of its peak (8e-12 N) and M0, a torque about the Earth's centre of about 1.4e8 N m, to
    1.8e-13 (2.5e-5 N m): both within the plain 1e-10. Mz agrees to 7.7e-9 N m (2.4e-10 of
    its peak), within Pinocchio's Earth-centred rounding eps m v^2 = 2.6e-8 N m
    (:func:`station_allowance`)."""
    r = EARTH_RADIUS + STATION_ALTITUDE
    w = math.sqrt(MU_EARTH / r**3)
    bars = BARS["payload"]
    t, s = _states(7, 40)
    want = _oracle(bars, Rate(w), r, (-MU_EARTH / r**2, 0.0), 0.0, t, s)
    got = _core(bars, rrplane.Platform.station(STATION_ALTITUDE), t, s, frame)
    allowance = station_allowance(w, r, bars.m1 + bars.m2 + bars.payload)
    d = np.abs(got - want)
    assert np.max(d[:2]) <= PIN_REL_TOL * np.max(np.abs(want[:2])), np.max(d[:2])
    assert np.max(d[2]) <= PIN_REL_TOL * np.max(np.abs(want[2])) + allowance, np.max(d[2])
    assert np.max(d[3]) <= PIN_REL_TOL * np.max(np.abs(want[3])), np.max(d[3])


def test_gradient_against_mpmath() -> None:
    """The central field's share of the force and moment (the `gradient` term) against an
    mpmath quadrature with Earth-centred positions: 1e-9 relative."""
    bars = BARS["payload"]
    p = rrplane.Platform.station(STATION_ALTITUDE, field="central")
    r = float(p.radius)
    t, s = _states(11, 6)
    res = rrplane.inverse_dynamics(bars.arm(), p, s, t, frame="platform", loads=True)
    term = res.loads.terms["central_field"]
    for k in range(t.size):
        fx, fy, mz = mp_gradient_wrench(bars, r, MU_EARTH, float(s.phi1[k]), float(s.phi2[k]))
        scale = max(abs(fx), abs(fy))
        assert abs(term.Fx[k] - fx) <= 1e-9 * scale and abs(term.Fy[k] - fy) <= 1e-9 * scale
        assert abs(term.Mz[k] - mz) <= 1e-9 * abs(mz) + 1e-300
    # The inertial frame carries the same gradient: the totals differ from the uniform
    # station's by exactly that term.
    uni = rrplane.inverse_dynamics(bars.arm(), rrplane.Platform.station(STATION_ALTITUDE), s,
                                   t, loads=True)
    cen = rrplane.inverse_dynamics(bars.arm(), p, s, t, loads=True)
    assert np.allclose(cen.loads.Fx - uni.loads.Fx, term.Fx, rtol=1e-6, atol=1e-15)


def test_at_rest_in_a_uniform_field_the_load_is_the_weight() -> None:
    """Hand check: fixed platform, the arm at rest, field (gx, gy): F = m g, Mz = the weight's
    moment about O = -M1, and the drive holds M0 = -Mz."""
    l1, l2, m1, m2, mp = 1.2, 0.8, 2.0, 0.7, 0.3
    arm = rrplane.Arm(l1, l2, m1, m2, payload=mp)
    g = (0.7, -9.81)
    phi1, phi2 = 0.4, -1.1
    zero = np.zeros(1)
    s = rrplane.JointStates([phi1], [phi2], zero, zero, zero, zero)
    res = rrplane.inverse_dynamics(arm, rrplane.Platform(gravity=g), s, [0.0], loads=True)
    m = m1 + m2 + mp
    # Centres: OA's at l1/2, AB's at l1 u1 + l2/2 u2, the payload at B.
    pts = [(m1, 0.5 * l1, 0.0), (m2, l1, 0.5 * l2), (mp, l1, l2)]
    x = sum(mi * (a * math.cos(phi1) + b * math.cos(phi2)) for mi, a, b in pts)
    y = sum(mi * (a * math.sin(phi1) + b * math.sin(phi2)) for mi, a, b in pts)
    moment = x * g[1] - y * g[0]
    lo = res.loads
    assert lo.Fx[0] == pytest.approx(m * g[0], rel=1e-14)
    assert lo.Fy[0] == pytest.approx(m * g[1], rel=1e-14)
    assert lo.Mz[0] == pytest.approx(moment, rel=1e-14)
    assert lo.Mz[0] == pytest.approx(-res.M1[0], rel=1e-14)
    assert lo.M0[0] == pytest.approx(-moment, rel=1e-14)


@pytest.mark.parametrize("case", list(CASES))
def test_a_massless_arm_puts_no_load(case: str) -> None:
    """Every load is linear in the masses and inertias (the platform's too): an arm 1e-9 as heavy
    gives loads 1e-9 as large, to rounding, and zero in the limit."""
    rate, radius, g, ip = CASES[case]
    t, s = _states(3, 30)
    full = BARS["payload"]
    k = 1e-9
    light = Bars(full.l1, full.l2, full.m1 * k, full.m2 * k, c1=full.c1, c2=full.c2,
                 j1=full.j1 * k, j2=full.j2 * k, payload=full.payload * k)
    a = _core(full, _platform(rate, radius, g, ip), t, s, "inertial")
    b = _core(light, _platform(rate, radius, g, ip * k), t, s, "inertial")
    scale = np.max(np.abs(a), axis=1, keepdims=True)
    assert np.all(np.abs(b / k - a) <= 1e-12 * scale)
    assert np.max(np.abs(b)) <= 1e-8 * np.max(np.abs(a))


def test_about_moves_the_wrench() -> None:
    """about(x, y) is the moment about a point of the platform: about the rotation axis,
    (-R, 0), it is minus the arm's share of M0; it broadcasts over points."""
    rate, radius, g, ip = CASES["general"]
    t, s = _states(5, 20)
    res = rrplane.inverse_dynamics(BARS["general"].arm(), _platform(rate, radius, g, ip), s, t,
                                   loads=True)
    lo = res.loads
    arm_share = lo.M0 - ip * rate.wd(t)
    assert np.allclose(lo.about(-radius, 0.0), -arm_share, rtol=0,
                       atol=1e-12 * np.max(np.abs(lo.M0)))
    assert np.array_equal(lo.about(0.0, 0.0), lo.Mz)
    xs = np.array([[0.0], [1.0], [-2.0]])
    many = lo.about(xs, 0.5)
    assert many.shape == (3, t.size)
    assert np.allclose(many[1], lo.Mz - lo.Fy + 0.5 * lo.Fx, rtol=1e-15, atol=0)
    assert np.allclose(lo.F, np.hypot(lo.Fx, lo.Fy))


def _kinds() -> dict[str, rrplane.Platform]:
    return {
        "fixed": rrplane.Platform.fixed(),
        "rotating": rrplane.Platform.rotating(1.7),
        "spin-up": rrplane.Platform.spin_up(2.0, 0.8, radius=1.2, gravity=(0.2, -9.81),
                                            inertia=3.0),
        "station": rrplane.Platform.station(STATION_ALTITUDE),
        "station-central": rrplane.Platform.station(STATION_ALTITUDE, field="central"),
        "general": rrplane.Platform(0.8, 2.5, (1.0, -9.81), omega_dot=-0.3, inertia=1.5),
    }


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(list(_kinds())), bars=st.sampled_from(list(BARS)),
       seed=st.integers(0, 2**31), law=st.booleans())
def test_both_frames_agree(kind: str, bars: str, seed: int, law: bool) -> None:
    """Inertial and platform frame, separate code in the core, on every platform kind and arm:
    1e-12 relative per quantity; the platform frame's terms add up to its totals."""
    platform = _kinds()[kind]
    if law:
        motion: rrplane.Cycloidal | rrplane.JointStates = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
        t = np.linspace(0.0, 1.0, 33)
    else:
        t, motion = _states(seed, 33)
    arm = BARS[bars].arm()
    a = rrplane.inverse_dynamics(arm, platform, motion, t, loads=True).loads
    b = rrplane.inverse_dynamics(arm, platform, motion, t, frame="platform", loads=True).loads
    va = np.stack([getattr(a, q) for q in QUANTITIES])
    vb = np.stack([getattr(b, q) for q in QUANTITIES])
    errs = _rel_errors(vb, va)
    assert max(errs.values()) <= FRAME_REL_TOL, errs
    assert b.terms is not None and a.terms is None
    for i, q in enumerate(QUANTITIES):
        total = sum(getattr(term, q) for term in b.terms.values())
        assert np.allclose(total, vb[i], rtol=0, atol=1e-12 * np.max(np.abs(vb[i])) + 1e-300)


def test_each_terms_moment_is_minus_its_motor_torque() -> None:
    """Term by term, the moment about O of the platform frame's loads is minus that term's
    contribution to M1 (the torque side of §7.4): the split of Mz is the split of -M1."""
    platform = _kinds()["general"]
    t, s = _states(9, 25)
    res = rrplane.inverse_dynamics(BARS["payload"].arm(), platform, s, t, frame="platform",
                                   loads=True)
    assert res.terms is not None and res.loads.terms is not None
    for name in rrplane.TERM_NAMES:
        m1 = res.terms[name].M1
        assert np.allclose(res.loads.terms[name].Mz, -m1, rtol=1e-12,
                           atol=1e-12 * np.max(np.abs(res.M1))), name


# ------------------------------------------------------------------------------------------------
# Bad input.
# ------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("value", [-1.0, math.nan, math.inf, np.array([1.0, -2.0])])
def test_inertia_must_be_non_negative_and_finite(value: object) -> None:
    with pytest.raises(rrplane.ParameterError, match="inertia"):
        rrplane.Platform(1.0, inertia=value)
    with pytest.raises(rrplane.ParameterError, match="inertia"):
        rrplane.Platform.spin_up(1.0, 2.0, inertia=value)


def test_loads_flag_and_missing_loads() -> None:
    arm, law = rrplane.Arm(1, 1, 1, 1), rrplane.Cycloidal(1, 2, 2 * np.pi)
    t = np.linspace(0, 1, 5)
    with pytest.raises(rrplane.ParameterError, match="loads"):
        rrplane.inverse_dynamics(arm, rrplane.Platform.fixed(), law, t, loads="yes")
    res = rrplane.inverse_dynamics(arm, rrplane.Platform.fixed(), law, t)
    with pytest.raises(rrplane.ParameterError, match="loads=True"):
        _ = res.loads
    with pytest.raises(rrplane.ParameterError, match="dynamics='inverse'"):
        rrplane.sweep(arm, rrplane.Platform.fixed(), law, t, {"m2": [1.0, 2.0]},
                      dynamics="forward", reduce=["M0_peak"], torque=None, window=True)


def test_a_non_finite_load_is_reported() -> None:
    """A platform rate of 1e200 overflows the loads: a NonFiniteError, never silent inf."""
    arm, law = rrplane.Arm(1, 1, 1, 1), rrplane.Cycloidal(1, 2, 2 * np.pi)
    with pytest.raises(rrplane.NonFiniteError):
        rrplane.inverse_dynamics(arm, rrplane.Platform(1e200), law, np.linspace(0, 1, 5),
                                 loads=True)


def test_sweep_reductions_of_the_loads() -> None:
    """F_peak, Mz_peak, M0_peak, M0_rms and angular_impulse of a sweep (reduced in the core)
    against numpy on the loads' series of single calls (max, and the trapezoid on uneven
    times); their units and long names are in the Dataset."""
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0)
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 101) ** 1.2
    inertia = np.array([0.0, 2.0, 7.0])
    platform = rrplane.Platform(0.5, 1.5, (0.0, -9.81), omega_dot=0.4)
    names = list(rrplane.LOAD_REDUCTIONS)
    ds = rrplane.sweep(arm, platform, law, t, {"inertia": inertia}, reduce=["M1_peak", *names],
                       window=True)
    assert ds["angular_impulse"].attrs["units"] == "N m s" and ds["F_peak"].attrs["units"] == "N"
    assert "drive" in ds["M0_peak"].attrs["long_name"]
    for i, ip in enumerate(inertia):
        p = rrplane.Platform(0.5, 1.5, (0.0, -9.81), omega_dot=0.4, inertia=ip)
        lo = rrplane.inverse_dynamics(arm, p, law, t, loads=True).loads
        span = t[-1] - t[0]
        trap = float(np.sum(0.5 * np.diff(t) * (lo.M0[1:] + lo.M0[:-1])))
        rms = math.sqrt(float(np.sum(0.5 * np.diff(t) * (lo.M0[1:] ** 2 + lo.M0[:-1] ** 2)))
                        / span)
        want = {"F_peak": np.max(np.hypot(lo.Fx, lo.Fy)), "Mz_peak": np.max(np.abs(lo.Mz)),
                "M0_peak": np.max(np.abs(lo.M0)), "M0_rms": rms, "angular_impulse": trap}
        for k, w in want.items():
            assert float(ds[k].values[i]) == pytest.approx(w, rel=1e-12, abs=1e-12), (k, ip)
    # The platform's inertia adds Ip (W(t_end) - W(t_0)) to the angular impulse.
    gain = ds["angular_impulse"].values - ds["angular_impulse"].values[0]
    assert np.allclose(gain, inertia * 0.4 * (t[-1] - t[0]), rtol=1e-12)


def test_toml_reaches_the_load_reductions() -> None:
    """The TOML configuration names load reductions (and the platform's inertia) like any
    other; the configured sweep's values equal the API's single calls."""
    from rrplane.grid.config import parse_config

    cfg = parse_config({"reduce": ["F_peak", "angular_impulse"],
                        "platform": {"kind": "general", "omega": 0.5, "omega_dot": 0.2,
                                     "inertia": 3.0},
                        "grid": {"m2": [1.0, 2.0]}}, "test")
    assert cfg.reduce == ["F_peak", "angular_impulse"]
    assert float(cfg.platform.inertia) == 3.0
    ds = cfg.run()
    assert set(ds.data_vars) == {"F_peak", "angular_impulse"}
    lo = rrplane.inverse_dynamics(rrplane.Arm(1.0, 1.0, 1.0, 2.0), cfg.platform, cfg.motion,
                                  cfg.t, loads=True).loads
    assert float(ds["F_peak"].values[1]) == pytest.approx(float(np.max(lo.F)), rel=1e-12)


def test_the_sweep_command_line_writes_the_load_reductions(tmp_path: Path) -> None:
    """``rrplane sweep config.toml`` with load reductions in the TOML: the store holds them with
    their units, equal to the API's sweep."""
    import contextlib
    import io

    import xarray as xr

    from rrplane import cli

    config = tmp_path / "loads.toml"
    config.write_text('reduce = ["M0_peak", "angular_impulse"]\n'
                      '[platform]\nkind = "spin-up"\nomega = 1.0\nspin_duration = 0.5\n'
                      'inertia = 2.0\n[grid]\nm2 = [1.0, 2.0]\n')
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        code = cli.main(["sweep", str(config), "--out", str(tmp_path / "r.zarr"),
                         "--no-progress"])
    assert code == 0, err.getvalue()
    ds = xr.open_zarr(tmp_path / "r.zarr")
    assert ds["angular_impulse"].attrs["units"] == "N m s"
    from rrplane.grid.config import load_config

    want = load_config(config).run()
    assert np.array_equal(ds["M0_peak"].values, want["M0_peak"].values)
    assert np.array_equal(ds["angular_impulse"].values, want["angular_impulse"].values)
