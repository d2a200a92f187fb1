"""Bad input raises rrplane.ParameterError naming the parameter and its value; nothing crashes.

Each test asserts a specific error (type and message); no reference values are involved.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import rrplane
from rrplane import Arm, Cycloidal, JointStates, ParameterError, Platform

T = np.linspace(0.0, 1.0, 11)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
ARM = Arm(1.0, 1.0, 1.0, 1.0)


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        (dict(l1=0.0), "l1 = 0"),
        (dict(l1=-1.0), "l1 = -1"),
        (dict(l2=math.inf), "l2 = inf"),
        (dict(m1=0.0), "m1 = 0"),
        (dict(m2=math.nan), "m2 = NaN"),
        (dict(m2=[1.0, math.nan, 2.0]), "m2 = NaN (at index 1)"),
        (dict(c1=0.0), "c1 = 0"),
        (dict(c2=1.5), "c2 = 1.5"),
        (dict(J1=-0.1), "J1 = -0.1"),
        (dict(J2=math.nan), "J2 = NaN"),
        (dict(l1="long"), "l1 = 'long'"),
    ],
)
def test_bad_arm(kwargs: dict, needle: str) -> None:
    base = dict(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
    base.update(kwargs)
    with pytest.raises(ParameterError) as info:
        Arm(base.pop("l1"), base.pop("l2"), base.pop("m1"), base.pop("m2"), **base)
    assert needle in str(info.value)


@pytest.mark.parametrize(
    ("make", "needle"),
    [
        (lambda: Platform(radius=-1.0), "radius = -1"),
        (lambda: Platform(omega=math.nan), "omega = NaN"),
        (lambda: Platform.rotating(math.inf), "omega = inf"),
        (lambda: Platform(gravity=(0.0, math.inf)), "gravity_y = inf"),
        (lambda: Platform(gravity=(math.nan, 0.0)), "gravity_x = NaN"),
        (lambda: Platform(gravity=1.0), "gravity = 1.0"),
        (lambda: Platform(omega_dot=math.nan), "omega_dot = NaN"),
        (lambda: Platform.station(-1.0), "altitude = -1"),
        (lambda: Platform.station(radius=6000e3), "radius = 6000000"),
        (lambda: Platform.station(), "exactly one of altitude or radius"),
        (lambda: Platform.station(400e3, radius=7e6), "exactly one of altitude or radius"),
        (lambda: Platform.station(400e3, mu=-1.0), "mu = -1"),
        (lambda: Platform.station(math.nan), "altitude = nan"),
    ],
)
def test_bad_platform(make, needle: str) -> None:
    with pytest.raises(ParameterError) as info:
        make()
    assert needle in str(info.value)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        ((1.0, 2.0, 0.0), "omega0 = 0"),
        ((1.0, 2.0, -1.0), "omega0 = -1"),
        ((math.nan, 2.0, 1.0), "A1 = NaN"),
        ((1.0, math.inf, 1.0), "A2 = inf"),
    ],
)
def test_bad_law(args: tuple, needle: str) -> None:
    with pytest.raises(ParameterError) as info:
        Cycloidal(*args)
    assert needle in str(info.value)


@pytest.mark.parametrize(
    ("t", "needle"),
    [
        (np.zeros((2, 3)), "1-D"),
        (np.array([]), "1-D"),
        (np.array([0.0, math.nan]), "t = NaN (at index 1)"),
        (np.array([0.0, math.inf]), "t = inf"),
        ("soon", "t = 'soon'"),
    ],
)
def test_bad_times(t, needle: str) -> None:
    with pytest.raises(ParameterError) as info:
        rrplane.inverse_dynamics(ARM, Platform.fixed(), LAW, t)
    assert needle in str(info.value)


def test_unknown_frame() -> None:
    with pytest.raises(ParameterError, match="frame = 'body'"):
        rrplane.inverse_dynamics(ARM, Platform.fixed(), LAW, T, frame="body")


def test_shapes_that_do_not_broadcast() -> None:
    arm = Arm(np.ones(3), 1.0, 1.0, 1.0)
    plat = Platform.rotating(np.ones(4))
    with pytest.raises(rrplane.ShapeError, match=r"l1 \(3,\).*omega \(4,\)"):
        rrplane.inverse_dynamics(arm, plat, LAW, T)
    with pytest.raises(ParameterError):
        Arm(np.ones(3), np.ones(2), 1.0, 1.0)


def test_bad_joint_states() -> None:
    z = np.zeros(T.size)
    with pytest.raises(ParameterError, match="ddphi2 = nan"):
        JointStates(z, z, z, z, z, np.full(T.size, np.nan))
    with pytest.raises(ParameterError, match="one shape"):
        JointStates(z, z, z, z, z, np.zeros(3))
    short = JointStates(*[np.zeros(3)] * 6)
    with pytest.raises(ParameterError, match="3 samples"):
        rrplane.inverse_dynamics(ARM, Platform.fixed(), short, T)


def test_wrong_object_kinds() -> None:
    with pytest.raises(ParameterError, match="expected an rrplane.Arm"):
        rrplane.inverse_dynamics("arm", Platform.fixed(), LAW, T)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="expected rrplane.Cycloidal"):
        rrplane.inverse_dynamics(ARM, Platform.fixed(), (1, 2), T)  # type: ignore[arg-type]


def test_errors_are_value_errors() -> None:
    assert issubclass(ParameterError, ValueError)
    assert issubclass(rrplane.IntegrationError, RuntimeError)
    assert issubclass(rrplane.ShapeError, ParameterError)


@pytest.mark.parametrize("threads", [0, -1, 1.5, "two", True])
def test_bad_thread_counts(threads: object) -> None:
    with pytest.raises(ParameterError, match="threads = "):
        rrplane.inverse_dynamics(ARM, Platform.fixed(), LAW, T, threads=threads)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="threads = "):
        rrplane.simulate(ARM, Platform.fixed(), None, T, threads=threads)  # type: ignore[arg-type]
