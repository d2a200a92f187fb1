"""Small calls and ``out=``: the fast path of one design (rrplane._small) and the caller's
output arrays (rrplane._out) give the general path's answers and errors.

References: the general path itself, forced by ``threads=1`` (every option at a non-default
value leaves the fast path), which is checked against the closed form and the oracles by the
rest of the suite; bitwise equality is asserted, since both run the same kernel on the same
chunks.
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import rrplane

ARM = rrplane.Arm(0.9, 0.7, 1.3, 0.6, c1=0.35, J2=0.02, payload=0.25)
PLATFORMS = [
    rrplane.Platform.fixed(),
    rrplane.Platform.rotating(0.8),
    rrplane.Platform.spin_up(1.5, duration=2.0, radius=0.4),
    rrplane.Platform.station(altitude=400e3, field="central"),
    rrplane.Platform(0.5, 1.1, (0.3, -2.0), omega_dot=-0.2),
]
LAWS = [rrplane.Cycloidal(1.0, -2.0, 2 * np.pi, phi10=0.3),
        rrplane.PointToPoint(0.8, 1.5, 1.0, profile="harmonic")]


@pytest.mark.parametrize("platform", PLATFORMS, ids=lambda p: p.kind)
@pytest.mark.parametrize("law", LAWS, ids=type)
@pytest.mark.parametrize("nt", [1, 2, 7, 100, 5000])
def test_fast_path_is_the_general_path_bitwise(platform: rrplane.Platform, law: object,
                                               nt: int) -> None:
    t = np.linspace(0.0, 1.3, nt)
    fast = rrplane.inverse_dynamics(ARM, platform, law, t)  # type: ignore[arg-type]
    general = rrplane.inverse_dynamics(ARM, platform, law, t, threads=1)  # type: ignore[arg-type]
    np.testing.assert_array_equal(fast.M1, general.M1)
    np.testing.assert_array_equal(fast.M2, general.M2)
    assert fast.t is t and fast.M1.shape == (nt,) and fast.frame == "inertial"
    assert fast.terms is None and fast.theta is None
    with pytest.raises(rrplane.ParameterError, match="loads = False"):
        _ = fast.loads


@pytest.mark.parametrize("bad, match", [
    (np.array([0.0, 0.2, 0.1]), "increasing"),
    (np.array([0.0, np.nan]), "t"),
    (np.array([]), "non-empty"),
    (np.array([[0.0, 0.1]]), "1-D"),
    (np.ma.masked_array([0.0, 0.1], mask=[0, 1]), "masked"),
    (np.array([0.0, 0.1], dtype=">f8"), None),
    (np.array([0.0, 0.1, 0.2])[::2], None),
])
def test_fast_path_errors_are_the_general_paths(bad: np.ndarray, match: str | None) -> None:
    """Every t the binding does not take falls through to the general path: same outcome."""
    law = LAWS[0]
    outcomes = []
    for kw in ({}, {"threads": 1}):
        try:
            r = rrplane.inverse_dynamics(ARM, PLATFORMS[1], law, bad, **kw)  # type: ignore[arg-type]
            outcomes.append(("ok", r.M1.tolist()))
        except rrplane.RrplaneError as e:
            outcomes.append((type(e).__name__, str(e)))
    assert outcomes[0] == outcomes[1]
    if match is not None:
        assert outcomes[0][0] != "ok" and match in outcomes[0][1]


def test_cached_columns_do_not_travel() -> None:
    """The fast path's cache is not pickled or copied, and a copy computes the same."""
    t = np.linspace(0, 1, 5)
    ref = rrplane.inverse_dynamics(ARM, PLATFORMS[4], LAWS[0], t)
    for obj in (ARM, PLATFORMS[4], LAWS[0], LAWS[1]):
        assert "_one_design" in obj.__dict__ or obj is LAWS[1]
        for back in (pickle.loads(pickle.dumps(obj)), copy.copy(obj), copy.deepcopy(obj)):
            assert "_one_design" not in back.__dict__
    arm = pickle.loads(pickle.dumps(ARM))
    again = rrplane.inverse_dynamics(arm, PLATFORMS[4], LAWS[0], t)
    np.testing.assert_array_equal(again.M1, ref.M1)


@pytest.mark.parametrize("nt", [3, 5000])
def test_out_fills_the_callers_arrays(nt: int) -> None:
    t = np.linspace(0.0, 1.0, nt)
    m2 = np.array([0.5, 0.6, 0.7])
    for arm, shape in ((ARM, (nt,)), (rrplane.Arm(0.9, 0.7, 1.3, m2), (3, nt))):
        ref = rrplane.inverse_dynamics(arm, PLATFORMS[4], LAWS[0], t)
        a, b = np.full(shape, np.nan), np.full(shape, np.nan)
        r = rrplane.inverse_dynamics(arm, PLATFORMS[4], LAWS[0], t, out=(a, b))
        assert r.M1 is a and r.M2 is b
        np.testing.assert_array_equal(a, ref.M1)
        np.testing.assert_array_equal(b, ref.M2)
        # A previous result refilled by another law: its arrays, the new values.
        again = rrplane.inverse_dynamics(arm, PLATFORMS[4], LAWS[1], t, out=r)
        fresh = rrplane.inverse_dynamics(arm, PLATFORMS[4], LAWS[1], t)
        assert again.M1 is a
        np.testing.assert_array_equal(again.M2, fresh.M2)
    # With terms in the platform frame, the totals go to out.
    a, b = np.empty(nt), np.empty(nt)
    r = rrplane.inverse_dynamics(ARM, PLATFORMS[4], LAWS[0], t, frame="platform", out=(a, b))
    assert r.M1 is a and r.terms is not None
    np.testing.assert_allclose(a, sum(v.M1 for v in r.terms.values()), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("nt", [4, 5000])
def test_out_errors(nt: int) -> None:
    t = np.linspace(0.0, 1.0, nt)
    call = lambda out: rrplane.inverse_dynamics(ARM, PLATFORMS[1], LAWS[0], t, out=out)  # noqa: E731
    good = np.empty(nt)
    cases = [
        ((good, np.empty(nt + 1)), rrplane.ShapeError, "out.M2: expected shape"),
        ((good, np.empty(nt, dtype=np.float32)), rrplane.ParameterError, "float64"),
        ((good, np.empty(2 * nt)[::2]), rrplane.ParameterError, "C-contiguous"),
        ((good, good), rrplane.ParameterError, "overlap"),
        ((good,), rrplane.ParameterError, "expected 2 arrays"),
        ((good, [0.0] * nt), rrplane.ParameterError, "numpy array"),
        ("M1", rrplane.ParameterError, "InverseResult"),
        ((good, t), rrplane.ParameterError, "in use"),
    ]
    ro = np.empty(nt)
    ro.setflags(write=False)
    cases.append(((good, ro), rrplane.ParameterError, "read-only"))
    for out, exc, match in cases:
        with pytest.raises(exc, match=match):
            call(out)
    with pytest.raises(rrplane.ParameterError, match="free platform"):
        rrplane.inverse_dynamics(ARM, rrplane.Platform.free(inertia=50.0), LAWS[0], t,
                                 out=(good, np.empty(nt)))


@pytest.mark.parametrize("method", ["rk4", "dopri5"])
def test_simulate_out(method: str) -> None:
    t = np.linspace(0.0, 0.5, 11)
    arm = rrplane.Arm(1.0, 0.8, 1.0, np.array([0.5, 1.0]))
    ref = rrplane.simulate(arm, PLATFORMS[1], None, t, q0=(0.1, 0.2), method=method)
    names = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")
    arrays = [np.full((2, 11), np.nan) for _ in names]
    r = rrplane.simulate(arm, PLATFORMS[1], None, t, q0=(0.1, 0.2), method=method,
                         out=arrays)
    for k, a in zip(names, arrays):
        assert getattr(r, k) is a
        np.testing.assert_array_equal(a, getattr(ref, k))
    again = rrplane.simulate(arm, PLATFORMS[1], None, t, q0=(0.3, 0.2), method=method, out=r)
    fresh = rrplane.simulate(arm, PLATFORMS[1], None, t, q0=(0.3, 0.2), method=method)
    assert again.phi1 is arrays[0]
    np.testing.assert_array_equal(again.work, fresh.work)
    with pytest.raises(rrplane.ShapeError, match="out.H: expected shape"):
        rrplane.simulate(arm, PLATFORMS[1], None, t, q0=(0.1, 0.2), method=method,
                         out={**dict(zip(names, arrays)), "H": np.empty(11)})
    with pytest.raises(rrplane.ParameterError, match="expected 6 arrays"):
        rrplane.simulate(arm, PLATFORMS[1], None, t, method=method, out=arrays[:5])
