"""rrplane.min_duration (docs/theory.md §15.7) against references independent of its search.

* Fixed platform, no field, no friction: the torques of a law of duration T are those of its
  unit law times 1/T^2 and the rotor speeds times 1/T (the samples at the same fractions of the
  move), so each limit's shortest duration follows from ONE inverse-dynamics evaluation at
  T = 1 (rrplane.inverse_dynamics and numpy reductions): T = sqrt(use / limit) for the torque
  limits, use / limit for the speed limits, the largest of them binds.
* Rotating platforms, a station, a field and friction: a dense grid of durations evaluated by
  rrplane.inverse_dynamics with numpy reductions; the margin must change sign between the
  grid points that bracket the returned duration, and every grid duration above it is
  feasible.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import rrplane
from oracles.reductions import trapezoid
from rrplane import Arm, Cycloidal, Drive, Platform, PointToPoint

NS = 401  # samples of the move in these tests


def _drives(**kw: float) -> tuple[Drive, Drive]:
    d1 = dict(gear=100.0, rotor_inertia=1e-4, torque_max=1.3, speed_max=314.0,
              torque_rms_max=0.64)
    d2 = dict(gear=80.0, rotor_inertia=4e-5, torque_max=0.64, speed_max=471.0,
              torque_rms_max=0.32)
    for k, v in kw.items():
        (d1 if k.endswith("1") else d2)[k[:-1]] = v
    return Drive(**d1), Drive(**d2)


def _ratios(arm: Arm, platform: Platform, law: Cycloidal | PointToPoint, T: float
            ) -> dict[str, float]:
    """Each limit's ratio to its use for the law of duration T, by inverse_dynamics."""
    from rrplane.design.sizing import with_duration

    t = np.linspace(0.0, 1.0, NS) * T
    t[-1] = T
    r = rrplane.inverse_dynamics(arm, platform, with_duration(law, T), t)
    d1, d2 = arm.drives  # type: ignore[misc]

    def rms(x: np.ndarray) -> float:
        return float(np.sqrt(trapezoid(x * x, t) / T))

    use = {"torque_max1": np.max(np.abs(r.tau1)), "torque_max2": np.max(np.abs(r.tau2)),
           "torque_rms_max1": rms(r.tau1), "torque_rms_max2": rms(r.tau2),  # type: ignore
           "speed_max1": np.max(np.abs(r.w1)), "speed_max2": np.max(np.abs(r.w2))}
    lim = {"torque_max1": d1.torque_max, "torque_max2": d2.torque_max,
           "torque_rms_max1": d1.torque_rms_max, "torque_rms_max2": d2.torque_rms_max,
           "speed_max1": d1.speed_max, "speed_max2": d2.speed_max}
    return {k: (math.inf if math.isinf(float(lim[k])) or use[k] == 0 else float(lim[k]) / use[k])
            for k in use}


LAWS = [PointToPoint(1.0, 2.0, 0.7, profile=p, phi10=0.3, phi20=-0.2)
        for p in rrplane.PROFILES] + [Cycloidal(1.0, 2.0, 2 * math.pi, phi10=0.3)]


@pytest.mark.parametrize("law", LAWS, ids=[getattr(x, "profile", "Cycloidal") for x in LAWS])
def test_fixed_platform_closed_form_from_one_evaluation(law: Cycloidal | PointToPoint) -> None:
    arm = Arm(1.0, 0.8, 2.0, 1.0, payload=0.5, drives=_drives(efficiency1=0.9))
    p = Platform.fixed()
    r1 = _ratios(arm, p, law, 1.0)
    need = {k: (1 / v if k.startswith("speed") else math.sqrt(1 / v)) for k, v in r1.items()}
    want = max(need.values())
    binding = max(need, key=need.__getitem__)
    s = rrplane.min_duration(arm, p, law, samples=NS)
    assert float(s.duration) == pytest.approx(want, rel=1e-9)
    assert s.binding.item() == binding
    assert float(s.margins[binding]) == pytest.approx(1.0, rel=1e-9)
    assert float(s.margins[binding]) >= 1.0  # the duration returned is feasible
    # the law's own duration (the search's start) does not matter
    s2 = rrplane.min_duration(arm, p, rrplane.design.sizing.with_duration(law, 37.0), samples=NS)
    assert float(s2.duration) == pytest.approx(want, rel=1e-9)


CASES = {
    "rotating": (Platform.rotating(2.0), {}),
    "station": (Platform.station(400e3), {}),
    "station-central": (Platform.station(400e3, field="central"), {}),
    "field-friction": (Platform(0.5, 1.5, (0.0, -9.81)),
                       dict(coulomb1=0.05, viscous2=2e-4, efficiency2=0.8)),
    "ground": (Platform(0.0, 0.0, (0.0, -9.81)), dict(coulomb2=0.01)),
}


@pytest.mark.parametrize("case", list(CASES))
def test_against_a_dense_grid_of_durations(case: str) -> None:
    platform, extra = CASES[case]
    # no speed limits: a torque limit binds, whose use depends on the platform and the field
    arm = Arm(0.6, 0.5, 1.5, 0.8, drives=_drives(speed_max1=math.inf, speed_max2=math.inf,
                                                 **extra))
    law = PointToPoint(1.2, -0.8, 1.0, profile="poly345", phi10=0.4, phi20=1.0)
    s = rrplane.min_duration(arm, platform, law, samples=NS)
    T = float(s.duration)
    assert 0 < T < math.inf
    assert s.binding.item().startswith("torque")
    grid = T * np.geomspace(0.5, 2.0, 41)
    margins = np.array([min(_ratios(arm, platform, law, x).values()) for x in grid])
    assert np.all(margins[grid > T * (1 + 1e-9)] >= 1.0)  # every longer duration is feasible
    below = grid[grid < T * (1 - 1e-9)]
    assert margins[grid < T * (1 - 1e-9)][-1] < 1.0  # the grid point under T is not
    # the margin changes sign between the bracketing grid points, and right at T
    assert min(_ratios(arm, platform, law, T).values()) >= 1.0 - 1e-12
    assert min(_ratios(arm, platform, law, T * (1 - 1e-7)).values()) < 1.0
    assert below[-1] < T < grid[grid > T][0]


def test_batched_over_designs_equals_single_calls() -> None:
    gears = np.array([20.0, 60.0, 150.0])
    d1, d2 = _drives()
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(gear=gears, rotor_inertia=1e-4, torque_max=1.3,
                                                speed_max=314.0, torque_rms_max=0.64), d2))
    law = PointToPoint(1.0, 2.0, 1.0, profile="cycloidal")
    p = Platform.rotating(1.0)
    s = rrplane.min_duration(arm, p, law, samples=NS)
    assert s.duration.shape == (3,) and s.binding.shape == (3,)
    for i, g in enumerate(gears):
        a = Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(gear=g, rotor_inertia=1e-4, torque_max=1.3,
                                                  speed_max=314.0, torque_rms_max=0.64), d2))
        one = rrplane.min_duration(a, p, law, samples=NS)
        assert float(one.duration) == float(s.duration[i])
        assert one.binding.item() == s.binding[i]
    # the Sizing's law has the shortest durations
    assert np.array_equal(np.asarray(s.law.duration), s.duration)  # type: ignore[union-attr]


def test_gravity_alone_exceeding_the_torque_limit_is_refused() -> None:
    # at rest the weight of the arm needs m g l / n at motor 1: about 2.4 N m / 100 > 0.01
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=_drives(torque_max1=0.01))
    law = PointToPoint(0.5, 0.5, 1.0)
    with pytest.raises(rrplane.ParameterError, match=r"torque_max1 = 0\.01 N m.*no duration"):
        rrplane.min_duration(arm, Platform(0.0, 0.0, (0.0, -9.81)), law)
    try:
        rrplane.min_duration(arm, Platform(0.0, 0.0, (0.0, -9.81)), law)
    except rrplane.ParameterError as e:
        assert e.name == "torque_max1" and e.value == 0.01


def test_friction_alone_exceeding_the_torque_limit_is_refused() -> None:
    # torque_max2 = 0.64 < coulomb2 (the RMS limit left out: it would bind first)
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=_drives(coulomb2=0.7, torque_rms_max2=math.inf))
    with pytest.raises(rrplane.ParameterError, match=r"torque_max2 = 0\.64 N m.*tends to 0\.7"):
        rrplane.min_duration(arm, Platform.fixed(), PointToPoint(1.0, 2.0, 1.0))


@pytest.mark.parametrize("what, match", [
    ("no-drives", "needs the drive trains"),
    ("no-limit", "every limit"),
    ("free", "free platform"),
    ("spin-up", "spin_duration"),
    ("omega_dot", "omega_dot"),
    ("states", "PointToPoint, rrplane.SplineLaw or rrplane.Cycloidal"),
    ("still", "no limit binds"),
    ("samples", "samples"),
])
def test_bad_input(what: str, match: str) -> None:
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=_drives())
    p, law = Platform.fixed(), PointToPoint(1.0, 2.0, 1.0)
    kw: dict[str, object] = {}
    if what == "no-drives":
        arm = Arm(1.0, 1.0, 1.0, 1.0)
    elif what == "no-limit":
        arm = Arm(1.0, 1.0, 1.0, 1.0, drives=(Drive(gear=10.0), Drive(gear=10.0)))
    elif what == "free":
        p = Platform.free(1.0)
    elif what == "spin-up":
        p = Platform.spin_up(1.0, 2.0)
    elif what == "omega_dot":
        p = Platform(0.5, omega_dot=0.1)
    elif what == "states":
        law = law.states(np.linspace(0, 1, 5))  # type: ignore[assignment]
    elif what == "still":
        law = PointToPoint(0.0, 0.0, 1.0)
    elif what == "samples":
        kw["samples"] = 2
    with pytest.raises(rrplane.ParameterError, match=match):
        rrplane.min_duration(arm, p, law, **kw)  # type: ignore[arg-type]


def test_sweep_reports_t_min_and_sweeps_drive_parameters() -> None:
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=_drives())
    law = PointToPoint(1.0, 2.0, 1.0, profile="poly4567")
    p = Platform.rotating(0.5)
    t = np.linspace(0.0, 1.0, 101)
    gears = [30.0, 100.0]
    ds = rrplane.sweep(arm, p, law, t, {"gear1": gears}, reduce=["T_min", "margin", "tau1_peak"])
    assert ds["T_min"].attrs["units"] == "s"
    for i, g in enumerate(gears):
        d1, d2 = _drives(gear1=g)
        a = Arm(1.0, 1.0, 1.0, 1.0, drives=(d1, d2))
        want = rrplane.min_duration(a, p, law)
        assert float(ds["T_min"].values[i]) == float(want.duration)
        r = rrplane.inverse_dynamics(a, p, law, t)
        assert float(ds["tau1_peak"].values[i]) == pytest.approx(np.max(np.abs(r.tau1)),
                                                                 rel=1e-12)


def test_cli_size_prints_the_duration_and_plots(tmp_path: object) -> None:
    png = f"{tmp_path}/points.png"
    argv = [sys.executable, "-m", "rrplane", "size", "--platform", "rotating", "--omega", "1",
            "--duration", "1", "--profile", "poly345", "--gear1", "100", "--gear2", "80",
            "--rotor-inertia1", "1e-4", "--rotor-inertia2", "4e-5", "--torque-max1", "1.3",
            "--torque-max2", "0.64", "--speed-max1", "314", "--speed-max2", "471",
            "--samples", "401", "--plot", png]
    out = subprocess.run(argv, capture_output=True, text=True, check=True).stdout
    arm = Arm(1.0, 1.0, 1.0, 1.0, drives=(
        Drive(gear=100.0, rotor_inertia=1e-4, torque_max=1.3, speed_max=314.0),
        Drive(gear=80.0, rotor_inertia=4e-5, torque_max=0.64, speed_max=471.0)))
    want = rrplane.min_duration(arm, Platform.rotating(1.0),
                                PointToPoint(1.0, 2.0, 1.0, profile="poly345"), samples=401)
    assert f"{float(want.duration):.10g} s (binding: {want.binding.item()})" in out
    import os

    assert os.path.getsize(png) > 1000
    bad = subprocess.run([sys.executable, "-m", "rrplane", "size", "--duration", "1"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "no drives" in bad.stderr


@pytest.mark.parametrize("extra, message", [
    (["--profile", "sinus"], "sinus"),
    (["--profile", "trapezoidal", "--accel-fraction", "0.7"], "accel_fraction"),
    (["--gear1", "0"], "gear"),
    (["--rotor-inertia2", "-1e-4"], "rotor_inertia"),
    (["--efficiency1", "1.5"], "efficiency"),
    (["--coulomb2", "-0.1"], "coulomb"),
    (["--torque-max1", "nan"], "torque-max1"),
    (["--platform", "spin-up", "--omega", "1", "--spin-duration", "2"], "spin_duration"),
    (["--platform", "general", "--gravity", "0", "-9.81", "--torque-max1", "0.01"],
     "torque_max1 = 0.01 N m"),
])
def test_cli_size_bad_input_is_one_line_status_2(extra: list[str], message: str) -> None:
    argv = [sys.executable, "-m", "rrplane", "size", "--duration", "1", "--gear1", "100",
            "--gear2", "50", "--torque-max1", "1.3", "--torque-max2", "0.6", *extra]
    r = subprocess.run(argv, capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr


@pytest.mark.parametrize("rtol", [0.0, -1e-9, 0.5, 1.0, float("nan"), float("inf"), True, "1e-9"])
def test_min_duration_refuses_a_tolerance_outside_its_range(rtol: object) -> None:
    """rtol is the duration's relative tolerance: 1 or more would accept any bracketing point
    (the adversarial pass found a duration 16 % long returned with rtol = 1)."""
    d = rrplane.Drive(gear=50.0, torque_max=2.0)
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=(d, d))
    law = rrplane.PointToPoint(1.0, 2.0, 1.0)
    with pytest.raises(rrplane.ParameterError, match="rtol") as info:
        rrplane.min_duration(arm, rrplane.Platform.rotating(1.0), law, rtol=rtol)  # type: ignore[arg-type]
    assert info.value.name == "rtol"
