"""Class 7 of issue 10 on the Python API: every public entry point refuses silent coercions
(booleans, text and bytes as numbers, complex values, masked arrays, dates and durations,
object arrays, None for a number, integers too large for a float, non-integer counts,
non-boolean flags, unknown choices) with a ParameterError naming the parameter; and values that
look like the wrong unit warn (rrplane.UnitsWarning).

Each test runs every entry point against every bad kind; the accepted kinds (numpy scalars,
integer arrays, fractions, array-likes) are checked to give the same numbers as plain floats.
"""

from __future__ import annotations

import datetime as dt
import math
import re
import warnings
from collections.abc import Callable
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rrplane
from rrplane import (
    Arm,
    Cycloidal,
    Feedforward,
    JointStates,
    ParameterError,
    Platform,
    SampledTorque,
    Tracking,
    UnitsWarning,
    equivalence,
    inverse_dynamics,
    simulate,
    sweep,
)

T = np.linspace(0.0, 1.0, 5)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
ARM = Arm(1.0, 1.0, 1.0, 1.0)
FIXED = Platform.fixed()
STATES = LAW.states(T)

#: Values that are not real numbers, each a class of silent coercion numpy or float() would
#: make (or a crash of the wrong type), by a short label.
NOT_NUMBERS: dict[str, Any] = {
    "True": True,
    "False": False,
    "numpy bool": np.True_,
    "str": "1.5",
    "bytes": b"1.5",
    "complex": 1.0 + 2.0j,
    "numpy complex": np.complex128(1.0),
    "None": None,
    "datetime": dt.datetime(2026, 1, 1),
    "date": dt.date(2026, 1, 1),
    "timedelta": dt.timedelta(seconds=1),
    "datetime64": np.datetime64("2026-01-01"),
    "timedelta64": np.timedelta64(1, "s"),
    "10**400": 10**400,
    "-10**400": -(10**400),
    "masked array": np.ma.masked_array([1.0, 2.0], mask=[False, True]),
    "unmasked masked array": np.ma.masked_array([1.0, 2.0]),
    "object array": np.array([1.0, 2.0], dtype=object),
    "bool array": np.array([True, False]),
    "complex array": np.array([1.0 + 0j, 2.0]),
    "str array": np.array(["1", "2"]),
    "datetime64 array": np.array(["2026-01-01", "2026-01-02"], dtype="datetime64[D]"),
    "list with a bool": [1.0, True],
    "list with a str": [1.0, "2"],
    "list with None": [1.0, None],
    "list with 10**400": [1.0, 10**400],
    "list with complex": [1.0, 2j],
    "dict": {"value": 1.0},
}

#: Constructors with the name of each numeric parameter: ``build(name, value)`` makes the
#: object (or runs the call) with that one parameter replaced.
ARM_NAMES = ("l1", "l2", "m1", "m2", "c1", "c2", "J1", "J2", "payload")


def _arm(name: str, value: Any) -> object:
    p: dict[str, Any] = dict(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
    p[name] = value
    return Arm(p.pop("l1"), p.pop("l2"), p.pop("m1"), p.pop("m2"), **p)


def _platform(name: str, value: Any) -> object:
    if name == "gravity_x":
        return Platform(gravity=(value, 0.0))
    if name == "gravity_y":
        return Platform(gravity=(0.0, value))
    return Platform(**{name: value})


def _station(name: str, value: Any) -> object:
    if name == "altitude":
        return Platform.station(value)
    if name == "radius":
        return Platform.station(radius=value)
    return Platform.station(400e3, **{name: value})


def _spin_up(name: str, value: Any) -> object:
    p: dict[str, Any] = dict(omega_final=1.0, duration=2.0)
    p[name] = value
    return Platform.spin_up(p["omega_final"], p["duration"])


def _cycloidal(name: str, value: Any) -> object:
    p: dict[str, Any] = dict(A1=1.0, A2=2.0, omega0=3.0)
    p[name] = value
    return Cycloidal(**p)


def _joint_states(name: str, value: Any) -> object:
    p = {k: getattr(STATES, k) for k in JointStates.NAMES}
    p[name] = value
    return JointStates(**p)


def _sampled(name: str, value: Any) -> object:
    p: dict[str, Any] = {"torque t": [0.0, 1.0], "M1": [1.0, 2.0], "M2": [0.0, 1.0]}
    p[name] = value
    return SampledTorque(p["torque t"], p["M1"], p["M2"])


def _tracking(name: str, value: Any) -> object:
    p: dict[str, Any] = dict(kp=1.0, kd=1.0)
    p[name] = value
    return Tracking(LAW, p["kp"], p["kd"])


def _simulate(name: str, value: Any) -> object:
    kwargs: dict[str, Any] = {}
    t: Any = T
    if name == "t":
        t = value
    elif name in ("q0[0]", "q0[1]", "dq0[0]", "dq0[1]"):
        pair: list[Any] = [0.0, 0.0]
        pair[int(name[-2])] = value
        kwargs[name[:-3]] = pair
    else:
        kwargs[name] = value
    return simulate(ARM, FIXED, None, t, **kwargs)


def _sweep_grid(name: str, value: Any) -> object:
    return sweep(ARM, FIXED, LAW, T, {"l1": value})


#: (entry point, parameter name in the message, build), for every numeric parameter.
NUMERIC: list[tuple[str, str, Callable[[str, Any], object]]] = [
    *((f"Arm.{n}", n, _arm) for n in ARM_NAMES),
    *((f"Platform.{n}", n, _platform) for n in ("omega", "radius", "gravity_x", "gravity_y",
                                                "omega_dot", "spin_duration", "central_mu")),
    ("Platform.rotating", "omega", lambda n, v: Platform.rotating(v)),
    *((f"Platform.spin_up.{n}", n, _spin_up) for n in ("omega_final", "duration")),
    *((f"Platform.station.{n}", n, _station) for n in ("altitude", "radius", "mu",
                                                        "earth_radius")),
    *((f"Cycloidal.{n}", n, _cycloidal) for n in ("A1", "A2", "omega0")),
    *((f"JointStates.{n}", n, _joint_states) for n in JointStates.NAMES),
    *((f"SampledTorque.{n}", n, _sampled) for n in ("torque t", "M1", "M2")),
    *((f"Tracking.{n}", n, _tracking) for n in ("kp", "kd")),
    ("inverse_dynamics.t", "t", lambda n, v: inverse_dynamics(ARM, FIXED, LAW, v)),
    ("equivalence.t", "t", lambda n, v: equivalence(ARM, FIXED, LAW, v)),
    *((f"simulate.{n}", n, _simulate) for n in ("t", "q0[0]", "q0[1]", "dq0[0]", "dq0[1]",
                                                 "rtol", "atol", "step", "max_step")),
    ("sweep.t", "t", lambda n, v: sweep(ARM, FIXED, LAW, v, {})),
    ("sweep.grid", "grid['l1']", _sweep_grid),
]

#: Parameters where None is the documented default (not a bad value), by entry point.
NONE_ALLOWED = {*(f"Arm.{n}" for n in ("c1", "c2", "J1", "J2", "payload")),
                "simulate.step", "simulate.max_step", "Platform.station.altitude",
                "Platform.station.radius",
                "sweep.t"}  # t=None: each design over its own move
#: Parameters that must be single numbers: an array there is refused for being an array.
SCALAR_ONLY = {"mu", "earth_radius", "rtol", "atol", "step", "max_step"}


def _cases() -> list[Any]:
    out = []
    for entry, name, build in NUMERIC:
        for label, value in NOT_NUMBERS.items():
            if value is None and entry in NONE_ALLOWED:
                continue
            out.append(pytest.param(name, build, value, id=f"{entry}-{label}"))
    return out


def _assert_names(info: pytest.ExceptionInfo[ParameterError], name: str) -> None:
    assert re.search(rf"(^|[\s(]){re.escape(name)}(\[| =|:)", str(info.value)), str(info.value)


@pytest.mark.filterwarnings("ignore::rrplane.UnitsWarning")
@pytest.mark.parametrize(("name", "build", "value"), _cases())
def test_numbers_refuse_silent_coercions(name: str, build: Callable[[str, Any], object],
                                         value: Any) -> None:
    with pytest.raises(ParameterError) as info:
        build(name, value)
    _assert_names(info, name)


@pytest.mark.parametrize("value", [10**400, -(10**400), 2**1024])
def test_huge_integers_say_too_large(value: int) -> None:
    with pytest.raises(ParameterError, match=r"l1 = .*too large for a float"):
        Arm(value, 1.0, 1.0, 1.0)
    with pytest.raises(ParameterError, match=r"rtol = .*too large for a float"):
        simulate(ARM, FIXED, None, T, rtol=value)


def test_none_for_a_required_number_is_a_parameter_error() -> None:
    for kwargs in (dict(rtol=None), dict(atol=None), dict(max_steps=None)):
        with pytest.raises(ParameterError, match=f"{next(iter(kwargs))} = None"):
            simulate(ARM, FIXED, None, T, **kwargs)
    with pytest.raises(ParameterError, match="l1 = None"):
        Arm(None, 1.0, 1.0, 1.0)  # type: ignore[arg-type]


@pytest.mark.parametrize("name", sorted(SCALAR_ONLY))
def test_solver_tolerances_are_single_numbers(name: str) -> None:
    build = _station if name in ("mu", "earth_radius") else _simulate
    with pytest.raises(ParameterError, match=re.escape(name)):
        build(name, np.array([1.0, 2.0]))


# --------------------------------------------------------------------------------------------
# counts, flags and choices

BAD_COUNTS: dict[str, Any] = {
    "2.5": 2.5, "2.0": 2.0, "numpy float": np.float64(3.0), "True": True, "numpy bool": np.True_,
    "str": "3", "bytes": b"3", "complex": 3 + 0j, "array": np.array([3, 4]), "zero": 0,
    "negative": -1, "list": [3],
}


def _count_calls() -> list[Any]:
    calls: list[tuple[str, str, Callable[[Any], object]]] = [
        ("simulate", "max_steps", lambda v: simulate(ARM, FIXED, None, T, max_steps=v)),
        ("simulate", "threads", lambda v: simulate(ARM, FIXED, None, T, threads=v)),
        ("inverse_dynamics", "threads", lambda v: inverse_dynamics(ARM, FIXED, LAW, T,
                                                                    threads=v)),
        ("sweep", "threads", lambda v: sweep(ARM, FIXED, LAW, T, {}, threads=v)),
        ("sweep", "chunk_size", lambda v: sweep(ARM, FIXED, LAW, T, {}, chunk_size=v)),
        ("sweep.simulate_options", "max_steps",
         lambda v: sweep(ARM, FIXED, LAW, T, {}, dynamics="forward", torque=Feedforward(LAW),
                         simulate_options={"max_steps": v})),
    ]
    return [pytest.param(name, call, value, id=f"{entry}.{name}-{label}")
            for entry, name, call in calls for label, value in BAD_COUNTS.items()]


@pytest.mark.parametrize(("name", "call", "value"), _count_calls())
def test_counts_are_integers(name: str, call: Callable[[Any], object], value: Any) -> None:
    with pytest.raises(ParameterError) as info:
        call(value)
    _assert_names(info, name)


@pytest.mark.parametrize("value", [np.int64(3), np.int32(3), np.uint32(3), 3, np.array(3)])
def test_numpy_integers_are_counts(value: Any) -> None:
    ref = simulate(ARM, FIXED, None, T, threads=1)
    got = simulate(ARM, FIXED, None, T, threads=value, max_steps=value * 1000)
    np.testing.assert_array_equal(got.phi1, ref.phi1)


def test_count_bounds() -> None:
    from rrplane._params import as_count

    assert as_count("n", np.int16(7), least=7, most=7) == 7
    with pytest.raises(ParameterError, match="n = 8: expected an integer <= 7"):
        as_count("n", 8, most=7)
    with pytest.raises(ParameterError, match="n = 6: expected an integer >= 7"):
        as_count("n", 6, least=7)
    assert as_count("n", None, optional=True) is None


BAD_FLAGS: dict[str, Any] = {"'no'": "no", "'False'": "False", "0": 0, "1": 1, "None": None,
                             "1.0": 1.0, "array": np.array([True]), "list": [True]}


@pytest.mark.parametrize("value", list(BAD_FLAGS.values()), ids=list(BAD_FLAGS))
def test_flags_are_booleans(value: Any) -> None:
    with pytest.raises(ParameterError, match="feedforward = "):
        Tracking(LAW, 1.0, 1.0, value)
    with pytest.raises(ParameterError, match="progress = "):
        sweep(ARM, FIXED, LAW, T, {}, progress=value)


def test_numpy_bool_is_a_flag() -> None:
    assert Tracking(LAW, 1.0, 1.0, np.False_).feedforward is False
    assert Tracking(LAW, 1.0, 1.0, np.True_).feedforward is True


BAD_CHOICES: dict[str, Any] = {"capitalised": "Inertial", "empty": "", "None": None, "int": 1,
                               "bytes": b"x", "array": np.array(["x"]), "list": ["x"],
                               "unknown": "spherical"}


def _choice_calls() -> list[Any]:
    calls: list[tuple[str, str, tuple[str, ...], Callable[[Any], object]]] = [
        ("inverse_dynamics", "frame", ("inertial", "platform"),
         lambda v: inverse_dynamics(ARM, FIXED, LAW, T, frame=v)),
        ("sweep", "frame", ("inertial", "platform"),
         lambda v: sweep(ARM, FIXED, LAW, T, {}, frame=v)),
        ("sweep", "dynamics", ("inverse", "forward"),
         lambda v: sweep(ARM, FIXED, LAW, T, {}, dynamics=v)),
        ("simulate", "method", ("dopri5", "dop853", "rk4"),
         lambda v: simulate(ARM, FIXED, None, T, method=v)),
        ("SampledTorque", "interpolation", ("linear", "cubic"),
         lambda v: SampledTorque([0.0, 1.0], [0.0, 1.0], [0.0, 1.0], interpolation=v)),
        ("Platform.station", "field", ("uniform", "central"),
         lambda v: Platform.station(400e3, field=v)),
        ("Platform", "kind", ("general", "fixed", "rotating", "spin-up", "station"),
         lambda v: Platform(kind=v)),
    ]
    # method=None is simulate's default (issue 15: the core picks dop853 or dopri5 by rtol).
    return [pytest.param(name, valid, call, value, id=f"{entry}.{name}-{label}")
            for entry, name, valid, call in calls for label, value in BAD_CHOICES.items()
            if not (name == "method" and value is None)]


@pytest.mark.parametrize(("name", "valid", "call", "value"), _choice_calls())
def test_choices_list_the_valid_ones(name: str, valid: tuple[str, ...],
                                     call: Callable[[Any], object], value: Any) -> None:
    with pytest.raises(ParameterError) as info:
        call(value)
    _assert_names(info, name)
    for choice in valid:
        assert repr(choice) in str(info.value)


def test_reduce_names_are_strings() -> None:
    with pytest.raises(ParameterError, match=r"reduce\[1\] = 3"):
        sweep(ARM, FIXED, LAW, T, {}, reduce=["M1_peak", 3])
    with pytest.raises(ParameterError, match="reduce = "):
        sweep(ARM, FIXED, LAW, T, {}, reduce=3)


# --------------------------------------------------------------------------------------------
# objects where objects are expected


def test_feedforward_and_tracking_check_their_plan_at_construction() -> None:
    for cls, extra in ((Feedforward, ()), (Tracking, (1.0, 1.0))):
        with pytest.raises(ParameterError, match="motion = 'law'"):
            cls("law", *extra)  # type: ignore[arg-type]
        with pytest.raises(ParameterError, match="platform = 'fixed'"):
            cls(LAW, *extra, platform="fixed")  # type: ignore[arg-type]
        with pytest.raises(ParameterError, match="arm = 1.0"):
            cls(LAW, *extra, arm=1.0)  # type: ignore[arg-type]
    assert Feedforward(LAW, arm=ARM, platform=FIXED).platform is FIXED


@given(st.one_of(st.text(max_size=3), st.binary(max_size=3), st.booleans(), st.none(),
                 st.complex_numbers(allow_nan=False).filter(lambda z: z.imag != 0),
                 st.datetimes(), st.timedeltas(),
                 st.lists(st.booleans(), min_size=1, max_size=3),
                 st.integers(min_value=2**1024, max_value=2**2000)))
@settings(max_examples=60, deadline=None)
def test_any_non_number_names_the_parameter(value: Any) -> None:
    """Hypothesis over the classes of non-numbers, at one parameter of each kind of owner."""
    for build, name in ((_arm, "m2"), (_cycloidal, "omega0"), (_platform, "omega_dot"),
                        (_tracking, "kd")):
        with pytest.raises(ParameterError) as info:
            build(name, value)
        _assert_names(info, name)


# --------------------------------------------------------------------------------------------
# what is accepted gives the numbers plain floats give


@pytest.mark.parametrize(
    "convert",
    [np.float64, np.float32, np.int64, int, Fraction, lambda v: np.array(v),
     lambda v: np.array([v]), lambda v: [v], lambda v: (v,)],
    ids=["float64", "float32", "int64", "int", "Fraction", "0-d array", "1-elt array", "list",
         "tuple"],
)
def test_real_number_types_give_the_same_torques(convert: Callable[[float], Any]) -> None:
    ref = inverse_dynamics(Arm(2.0, 1.0, 3.0, 1.0), Platform.rotating(1.0), LAW, T)
    got = inverse_dynamics(Arm(convert(2), 1.0, convert(3), 1.0),
                           Platform.rotating(convert(1)), LAW, T)
    np.testing.assert_array_equal(np.reshape(got.M1, -1), np.reshape(ref.M1, -1))
    np.testing.assert_array_equal(np.reshape(got.M2, -1), np.reshape(ref.M2, -1))


def test_integer_arrays_and_array_likes_are_numbers() -> None:
    xr = pytest.importorskip("xarray")
    masses = [1, 2, 3]
    ref = inverse_dynamics(Arm(1.0, 1.0, np.array([1.0, 2.0, 3.0]), 1.0), FIXED, LAW, T)
    for m in (np.array(masses), np.array(masses, dtype=np.uint16), masses,
              xr.DataArray(np.array(masses, dtype=float))):
        got = inverse_dynamics(Arm(1.0, 1.0, m, 1.0), FIXED, LAW, T)
        np.testing.assert_array_equal(got.M1, ref.M1)


# --------------------------------------------------------------------------------------------
# unit slips


@pytest.mark.parametrize("altitude", [1.0, 400.0, 35786.0, 99_999.0, np.array([400e3, 420.0])])
def test_station_altitude_in_kilometres_warns(altitude: Any) -> None:
    first_low = float(np.atleast_1d(altitude)[np.atleast_1d(altitude) < 1e5][0])
    with pytest.warns(UnitsWarning, match="altitude is in metres: did you mean") as record:
        Platform.station(altitude)
    assert f"{first_low * 1000:g} m?" in str(record[0].message)
    assert issubclass(UnitsWarning, UserWarning)


@pytest.mark.parametrize("altitude", [0.0, 100e3, 400e3, 35_786e3])
def test_station_altitude_in_metres_is_quiet(altitude: float) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Platform.station(altitude)
        Platform.station(radius=6371e3 + altitude)


def test_other_unit_slips_warn() -> None:
    with pytest.warns(UnitsWarning, match=r"mu is in m\^3/s\^2: did you mean 3.986e\+14"):
        Platform.station(400e3, mu=398600.4418, earth_radius=6371e3)
    with pytest.warns(UnitsWarning, match="earth_radius is in metres: did you mean 6.371e"):
        Platform.station(radius=7e6, earth_radius=6371.0)
    with pytest.warns(UnitsWarning, match=r"A1 = 90 rad .*did you mean 1.5708 rad"):
        Cycloidal(90.0, 1.0, 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Cycloidal(4 * math.pi, -4 * math.pi, 1.0)  # two turns: fine
    assert "UnitsWarning" in rrplane.__all__
