"""Hypothesis strategies of hostile values: types, shapes and magnitudes a user can pass."""

from __future__ import annotations

import datetime
import decimal
import fractions
import math

import numpy as np
from hypothesis import strategies as st

#: Finite and non-finite floats at the edges of float64.
EDGE_FLOATS = (0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e-12, 1.0, -1.0, 1e12, 1e200,
               -1e200, 1e300, -1e300, 1.7976931348623157e308, -1.7976931348623157e308,
               math.nan, math.inf, -math.inf)
EDGE_INTS = (0, -1, 1, 2**31, 2**53 + 1, 2**63, 2**64, 10**30, -(10**30), 10**400)

#: Values of a type a number should never be silently accepted as (or that do not fit).
ODD_TYPES = st.sampled_from([
    True, False, None, "1.0", "", "nan", b"1", b"", 1 + 2j, complex(math.nan, 0),
    np.complex128(1.0), np.datetime64("2020-01-01"), np.timedelta64(1, "s"),
    datetime.datetime(2020, 1, 1), datetime.timedelta(seconds=1), decimal.Decimal("1.5"),
    fractions.Fraction(1, 3), np.float16(1.5), np.int8(-3), np.uint64(2**64 - 1), np.bool_(True),
    object(), [1.0, "a"], [[1.0, 2.0], [3.0]], [], [[]], {}, {"a": 1}, (1.0,), range(3),
    np.array(["1.0", "2.0"]), np.array([1.0, None], dtype=object), np.array([1 + 1j, 2]),
    np.array(["2020-01-01"], dtype="datetime64[D]"), np.ma.masked_array([1.0, 2.0],
                                                                       mask=[False, True]),
    np.ma.masked_array(1.0, mask=True), np.array([], dtype=np.float64),
    np.zeros((0, 3)), np.array([True, False]), np.array(1.0),
])


def edge_floats() -> st.SearchStrategy[float]:
    return st.one_of(st.sampled_from(EDGE_FLOATS),
                     st.floats(allow_nan=True, allow_infinity=True, width=64))


def hostile_scalar() -> st.SearchStrategy[object]:
    """Anything a user might pass where a number is expected."""
    return st.one_of(edge_floats(), st.sampled_from(EDGE_INTS), ODD_TYPES)


def hostile_array() -> st.SearchStrategy[object]:
    """Arrays of odd shapes or values, and non-arrays."""
    shapes = st.sampled_from([(), (0,), (1,), (2,), (3,), (2, 1), (1, 3), (2, 3), (0, 2),
                              (1, 1, 1)])

    def build(shape: tuple[int, ...], fill: float, dtype: str) -> object:
        a = np.full(shape, fill, dtype=np.float64)
        if dtype == "f4":
            return a.astype(np.float32)
        if dtype == "noncontig" and a.ndim >= 1:
            return np.repeat(a, 2, axis=-1)[..., ::2]
        if dtype == "list":
            return a.tolist()
        return a

    return st.one_of(
        st.builds(build, shapes, edge_floats(),
                  st.sampled_from(["f8", "f4", "noncontig", "list"])),
        hostile_scalar(),
    )


def hostile_times() -> st.SearchStrategy[object]:
    """Time arrays: decreasing, shuffled, repeated, single, non-finite, 0-d, 2-D, huge span."""
    good = np.linspace(0.0, 1.0, 11)
    fixed = st.sampled_from([
        good[::-1].copy(), np.array([0.0, 0.5, 0.25, 1.0]), np.array([0.0, 0.0, 1.0]),
        np.array([0.3]), np.array([0.0, math.nan, 1.0]), np.array([0.0, math.inf]),
        np.array(0.5), good.reshape(1, -1), np.array([]), [0.0, 0.5, 1.0],
        np.array([0.0, 1e300]), np.array([-1e300, 1e300]), np.array([0.0, 5e-324]),
        np.array([1e15, 1e15 + 0.125, 1e15 + 0.25]), np.array([0.0, 1.0, 1.0]),
        np.array([-1.0, 0.0, 1.0]), np.arange(4), np.array([0.0, 1.0], dtype=np.float32),
        np.ma.masked_array([0.0, 0.5, 1.0], mask=[False, True, False]),
        np.array(["0", "1"]), np.array([0, 1], dtype="datetime64[s]"), "0 1", None,
        [0.0, [1.0]], np.linspace(0.0, 1.0, 21)[::2], np.array([0.0, -0.0, 1.0]),
    ])
    drawn = st.lists(edge_floats(), min_size=0, max_size=6).map(np.array)
    return st.one_of(fixed, drawn, hostile_scalar())


def good_scalar(lo: float = 0.5, hi: float = 2.0) -> st.SearchStrategy[float]:
    return st.floats(lo, hi)


# ---------------------------------------------------------------------------------------------
# specs of model objects: valid ones, and valid ones with one field made hostile

ARM_REQUIRED = ("l1", "l2", "m1", "m2")
ARM_OPTIONAL = ("c1", "c2", "J1", "J2", "payload")
VALID_ARRAYS = st.sampled_from([(2,), (3, 1), (1, 2), (2, 2)]).flatmap(
    lambda s: st.just(np.linspace(0.6, 1.7, int(np.prod(s))).reshape(s)))


def _mutate(base: dict, key: str, value: object) -> dict:
    out = dict(base)
    out[key] = value
    return out


def valid_arm() -> st.SearchStrategy[dict]:
    return st.fixed_dictionaries(
        {k: st.one_of(good_scalar(), VALID_ARRAYS) for k in ARM_REQUIRED},
        optional={"payload": st.floats(0.0, 2.0), "c1": st.floats(0.1, 0.4),
                  "J2": st.floats(0.01, 0.5)})


def arm_spec() -> st.SearchStrategy[dict]:
    """An Arm's keyword arguments with one of them hostile (or all valid, one in five)."""
    hostile = st.builds(_mutate, valid_arm(), st.sampled_from(ARM_REQUIRED + ARM_OPTIONAL),
                        hostile_array())
    return st.one_of(hostile, hostile, hostile, hostile, valid_arm())


def valid_general() -> st.SearchStrategy[dict]:
    return st.fixed_dictionaries({
        "omega": st.one_of(st.floats(-3, 3), VALID_ARRAYS),
        "radius": st.floats(0, 2),
        "gravity": st.tuples(st.floats(-10, 10), st.floats(-10, 10)),
    }, optional={"omega_dot": st.floats(-1, 1), "spin_duration": st.floats(0.1, 2.0),
                 "inertia": st.floats(0, 10)})


def platform_spec() -> st.SearchStrategy[tuple]:
    """(constructor, keyword arguments), one argument hostile most of the time."""
    general = st.one_of(
        st.builds(_mutate, valid_general(),
                  st.sampled_from(("omega", "radius", "omega_dot", "spin_duration",
                                   "central_mu", "inertia", "kind")), hostile_array()),
        st.builds(lambda b, g: _mutate(b, "gravity", g), valid_general(),
                  st.one_of(hostile_scalar(), st.tuples(hostile_array(), st.floats(-1, 1)),
                            st.tuples(st.floats(-1, 1), hostile_array()),
                            st.just((1.0, 2.0, 3.0)))),
        st.builds(lambda b, m: {**b, "central_mu": m}, valid_general(),
                  st.sampled_from([3.986004418e14, 1e300, -1.0, 1.0])),
        valid_general(),
    ).map(lambda kw: ("general", kw))
    rotating = st.builds(lambda w: ("rotating", {"omega": w}),
                         st.one_of(hostile_array(), st.floats(-5, 5)))
    station_where = st.one_of(
        st.builds(lambda h: {"altitude": h}, st.one_of(hostile_array(),
                                                       st.sampled_from([400e3, 400.0, 0.0]))),
        st.builds(lambda r: {"radius": r}, st.one_of(hostile_array(),
                                                     st.sampled_from([6771e3, 6371e3]))),
        st.just({}), st.just({"altitude": 400e3, "radius": 6771e3}))
    station = st.builds(
        lambda w, extra: ("station", {**w, **extra}), station_where,
        st.one_of(st.just({}), st.just({"gravity": "central"}),
                  st.builds(lambda v: {"gravity": v}, st.one_of(st.just("Central"),
                                                                hostile_scalar())),
                  st.builds(lambda v: {"mu": v}, hostile_scalar()),
                  st.builds(lambda v: {"earth_radius": v}, hostile_scalar()),
                  st.builds(lambda v: {"gravity": "central", "mu": v}, hostile_scalar())))
    spin = st.builds(
        lambda base, k, v: ("spin_up", _mutate(base, k, v)),
        st.fixed_dictionaries({"omega_final": st.floats(-3, 3), "duration": st.floats(0.1, 2)},
                              optional={"radius": st.floats(0, 2)}),
        st.sampled_from(("omega_final", "duration", "radius", "gravity")), hostile_array())
    free = st.builds(
        lambda base, k, v: ("free", _mutate(base, k, v)),
        st.fixed_dictionaries({"inertia": st.floats(0.1, 5)},
                              optional={"omega": st.floats(-3, 3), "radius": st.floats(0, 2)}),
        st.sampled_from(("inertia", "omega", "radius", "gravity")),
        st.one_of(hostile_array(), st.sampled_from([0.0, -1.0])))
    return st.one_of(general, rotating, station, spin, free, st.just(("fixed", {})))


def valid_law() -> st.SearchStrategy[dict]:
    return st.fixed_dictionaries({"A1": st.one_of(st.floats(-2, 2), VALID_ARRAYS),
                                  "A2": st.floats(-3, 3), "omega0": st.floats(1.0, 8.0)})


def law_spec() -> st.SearchStrategy[dict]:
    return st.one_of(st.builds(_mutate, valid_law(), st.sampled_from(("A1", "A2", "omega0")),
                               hostile_array()), valid_law())


def valid_move() -> st.SearchStrategy[dict]:
    """PointToPoint keyword arguments that are valid."""
    return st.fixed_dictionaries(
        {"A1": st.one_of(st.floats(-2, 2), VALID_ARRAYS), "A2": st.floats(-3, 3),
         "duration": st.floats(0.05, 5.0)},
        optional={"profile": st.sampled_from(["cycloidal", "harmonic", "poly345", "poly4567",
                                              "modified_trapezoid", "modified_sine",
                                              "trapezoidal"]),
                  "phi10": st.floats(-3, 3), "phi20": st.floats(-3, 3),
                  "accel_fraction": st.floats(0.01, 0.5)})


#: Profile names a user might mistype, and things that are not names.
BAD_PROFILES = st.one_of(st.sampled_from(["Cycloidal", "cubic", "", "poly 345", "trapezoid",
                                          "modified-sine", "cycloidal ", b"harmonic"]),
                         hostile_scalar(),
                         st.just(np.array(["poly345", "nope"])), st.just(["harmonic", 3]))


def move_spec() -> st.SearchStrategy[dict]:
    """PointToPoint keyword arguments, one hostile value most of the time: the numbers of the
    law, an accelerating fraction outside (0, 1/2], a bad profile."""
    numbers = st.builds(_mutate, valid_move(),
                        st.sampled_from(("A1", "A2", "duration", "phi10", "phi20",
                                         "accel_fraction")), hostile_array())
    fraction = st.builds(_mutate, valid_move(), st.just("accel_fraction"),
                         st.sampled_from([0.0, -0.1, 0.5000001, 0.75, 1.0, np.inf, np.nan]))
    profile = st.builds(_mutate, valid_move(), st.just("profile"), BAD_PROFILES)
    return st.one_of(numbers, fraction, profile, valid_move())


def states_spec(nt: int) -> st.SearchStrategy[dict]:
    """JointStates keyword arguments for ``nt`` times, one array hostile most of the time."""
    names = ("phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2")
    base = st.sampled_from([(nt,), (2, nt), (1, nt)]).map(
        lambda s: {k: np.linspace(-1.0, 1.0, int(np.prod(s))).reshape(s) * (i + 1)
                   for i, k in enumerate(names)})
    return st.one_of(st.builds(_mutate, base, st.sampled_from(names), hostile_array()),
                     st.builds(_mutate, base, st.sampled_from(names),
                               st.sampled_from([np.zeros(nt + 1), np.zeros((3, nt)),
                                                np.full(nt, np.nan), np.zeros(0)])),
                     base)


def motion_spec(nt: int = 11) -> st.SearchStrategy[tuple]:
    return st.one_of(law_spec().map(lambda kw: ("cycloidal", kw)),
                     law_spec().map(lambda kw: ("cycloidal", kw)),
                     states_spec(nt).map(lambda kw: ("states", kw)))
