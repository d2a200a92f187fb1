"""Hostile inputs of issue 14's accessors and derivatives: unknown, repeated or mistyped
``wrt`` names, parameters the call does not have, refused platforms, non-finite or
unbroadcastable angles and states. Every case must raise an rrplane exception that names the
parameter (never a bare numpy or Rust error, never a wrong number)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import strategies as st

import rrplane

from . import strategies as s
from .conftest import draw

ARM = rrplane.Arm(1.0, 0.8, 2.0, 0.9)
LAW = rrplane.Cycloidal(0.8, 1.2, 2.0)
MOVE = rrplane.PointToPoint(0.8, 1.2, 2.0, profile="poly345")
T = np.linspace(0.0, 1.0, 5)
STATES = LAW.states(T)


def test_unknown_wrt_names_list_the_known_ones() -> None:
    names = draw(st.one_of(st.text(max_size=12), st.integers(), st.none(), st.floats(),
                           st.sampled_from(["M1", "g", "gravity", "mu", "central_mu", "L1",
                                            "accel_fraction", "profile", ""])), 40)
    for bad in names:
        if isinstance(bad, str) and bad in rrplane.DERIVATIVE_PARAMS:
            continue
        wrt = bad if bad is None else [bad]
        if wrt is None:  # None means no derivatives: not an error
            continue
        with pytest.raises(rrplane.ParameterError) as e:
            rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(), LAW, T, wrt=wrt)
        assert e.value.name == "wrt"
        assert "m2" in str(e.value) and "altitude" in str(e.value), str(e.value)


@pytest.mark.parametrize("wrt", [42, 3.5, ["m2", "m2"], [["m2"]], {"m2": 1}.values()])
def test_malformed_wrt(wrt: object) -> None:
    with pytest.raises(rrplane.ParameterError, match="wrt"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(), LAW, T, wrt=wrt)


@pytest.mark.parametrize(("motion", "name"), [(LAW, "duration"), (MOVE, "omega0"),
                                              (STATES, "A1"), (STATES, "phi20"),
                                              (STATES, "omega0")])
def test_parameters_the_motion_does_not_have(motion: object, name: str) -> None:
    with pytest.raises(rrplane.ParameterError, match=name):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(), motion, T, wrt=[name])


@pytest.mark.parametrize("platform", [rrplane.Platform.fixed(), rrplane.Platform.rotating(1.0),
                                      rrplane.Platform(1.0, 1.0, (0.0, -9.81))])
def test_altitude_needs_a_station(platform: rrplane.Platform) -> None:
    with pytest.raises(rrplane.ParameterError, match="altitude"):
        rrplane.inverse_dynamics(ARM, platform, LAW, T, wrt="altitude")


def test_refused_platforms() -> None:
    with pytest.raises(rrplane.ParameterError, match="free platform"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.free(2.0), LAW, T, wrt="m2")
    with pytest.raises(rrplane.ParameterError, match="gradient"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.station(400e3, field="central"), LAW, T,
                                 wrt="m2")
    for f in (rrplane.mass_matrix, ):
        with pytest.raises(rrplane.ParameterError, match="free"):
            f(ARM, rrplane.Platform.free(2.0), 0.1, 0.2)
    with pytest.raises(rrplane.ParameterError, match="free"):
        rrplane.energy(ARM, rrplane.Platform.free(2.0), LAW, T)


def test_hostile_angles_of_the_mass_matrix() -> None:
    angles = draw(s.hostile_array(), 30)
    for a in angles:
        try:
            m = rrplane.mass_matrix(ARM, rrplane.Platform.fixed(), a, 0.3)
        except rrplane.ParameterError as e:
            assert e.name in ("phi1", "phi2") or "phi1" in str(e), str(e)
        else:  # a valid array after all: the matrix must be finite and symmetric
            assert np.all(np.isfinite(m)) and np.array_equal(m[..., 0, 1], m[..., 1, 0])


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_states_and_angles(bad: float) -> None:
    with pytest.raises(rrplane.ParameterError, match="phi2"):
        rrplane.mass_matrix(ARM, rrplane.Platform.fixed(), 0.1, bad)
    x = np.array([0.1, bad, 0.3])
    z = np.zeros(3)
    with pytest.raises(rrplane.ParameterError, match="dphi1"):
        rrplane.bias_forces(ARM, rrplane.Platform.fixed(), rrplane.JointStates(z, z, x, z, z, z),
                            np.arange(3.0))


def test_shapes_that_do_not_fit() -> None:
    with pytest.raises(rrplane.ShapeError):
        rrplane.mass_matrix(ARM, rrplane.Platform.fixed(), np.zeros(3), np.zeros(4))
    with pytest.raises(rrplane.ParameterError):
        rrplane.bias_forces(ARM, rrplane.Platform.fixed(), STATES, np.linspace(0, 1, 7))
    with pytest.raises(rrplane.ParameterError, match="t"):
        rrplane.energy(ARM, rrplane.Platform.fixed(), LAW)
    with pytest.raises(rrplane.ParameterError):
        rrplane.bias_forces(ARM, rrplane.Platform.fixed(), LAW, [0.0, 1.0, 0.5])


def test_non_finite_parameters_name_themselves() -> None:
    with pytest.raises(rrplane.ParameterError, match="omega"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform(omega=np.nan), LAW, T, wrt="omega")
