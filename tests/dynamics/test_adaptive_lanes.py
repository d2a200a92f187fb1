"""Adaptive integration of many designs in vector lanes (issue 15 item 3, docs/theory.md §21).

A batch of designs integrated by dopri5 or DOP853 runs 8 designs per vector, each lane with its
own steps; each design's result must be its one-design run bit for bit (whatever designs share
its lanes, the batch size, the order and the thread count), agree with SciPy's DOP853 on the
numpy transcription of the equations (tests/oracles/closed_form.py) to the tolerance, and keep
the Jacobi integral of a torque-free rotating platform.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from oracles.bars import Bars
from oracles.closed_form import Plat, platform_rhs
from rrplane import Arm, IntegrationError, Platform, simulate

Array = NDArray[np.float64]
SERIES = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")
LANES = 8
T = np.linspace(0.0, 3.0, 61)


def designs(n: int) -> tuple[Array, Array, Array]:
    """Masses of AB, platform rates and initial angles of OA of ``n`` mixed designs."""
    i = np.arange(n)
    return 1.0 + 0.6 * np.sin(1.3 * i), 0.8 + 0.7 * np.sin(0.7 * i), 0.3 + 0.5 * np.sin(2.1 * i)


def run(m2: Array, w: Array, q1: Array, method: str, **kw: object) -> object:
    """The designs as one batch (or one design, when the arrays have one value)."""
    return simulate(Arm(1.0, 0.8, 1.2, m2), Platform(w, 0.4, (0.3, -9.81)), None, T,
                    q0=(q1, 1.0), dq0=(0.0, 0.5), method=method, rtol=1e-9, atol=1e-11, **kw)


@pytest.mark.parametrize("method", ["dopri5", "dop853"])
@pytest.mark.parametrize("n", [LANES - 1, 3 * LANES + 2])
def test_each_design_is_its_single_run_bitwise(method: str, n: int) -> None:
    m2, w, q1 = designs(n)
    batch = run(m2, w, q1, method)
    for i in range(n):
        one = run(m2[i:i + 1], w[i:i + 1], q1[i:i + 1], method)
        for key in (*SERIES, "accepted", "rejected", "evaluations"):
            assert np.array_equal(getattr(batch, key)[i], getattr(one, key)[0]), (i, key)
    assert np.unique(batch.accepted).size > 1  # the lanes stepped differently
    # Reversed order and one or two threads: the same bits.
    rev = run(m2[::-1], w[::-1], q1[::-1], method, threads=1)
    two = run(m2, w, q1, method, threads=2)
    for key in SERIES:
        assert np.array_equal(getattr(rev, key)[::-1], getattr(batch, key)), key
        assert np.array_equal(getattr(two, key), getattr(batch, key)), key


def test_lanes_agree_with_scipy_dop853() -> None:
    from scipy.integrate import solve_ivp

    m2, w, q1 = designs(LANES + 1)
    batch = run(m2, w, q1, "dop853")
    for i in (0, 4, LANES):
        b, p = Bars(1.0, 0.8, 1.2, float(m2[i])), Plat(w=float(w[i]), r=0.4, gx=0.3, gy=-9.81)
        y0 = [float(q1[i]), 1.0, 0.0, 0.5]
        rhs = lambda s, y, b=b, p=p: platform_rhs(s, y, b, p, 0.0, 0.0)  # noqa: E731
        tight = solve_ivp(rhs, (0, 3), y0, method="DOP853", t_eval=T, rtol=1e-13, atol=1e-13)
        sol = solve_ivp(rhs, (0, 3), y0, method="DOP853", t_eval=T, rtol=1e-9, atol=1e-11)
        ours = np.stack([batch.phi1[i], batch.phi2[i], batch.dphi1[i], batch.dphi2[i]])
        ours_err = np.max(np.abs(ours - tight.y))
        theirs_err = np.max(np.abs(sol.y - tight.y))
        assert ours_err < 5 * theirs_err + 1e-10, (i, ours_err, theirs_err)


def test_the_jacobi_integral_is_kept_on_a_torque_free_rotating_platform() -> None:
    m2, w, q1 = designs(2 * LANES + 1)
    for method in ("dopri5", "dop853"):
        r = run(m2, w, q1, method)
        drift = np.max(np.abs(r.H - r.H[:, :1]), axis=1)
        # rtol 1e-9 over 3 s: dopri5 drifts up to about 5e-7, DOP853 2e-7 (on these designs,
        # shrinking a hundredfold at rtol 1e-11); a wrong right-hand side drifts by O(1).
        assert np.all(drift < 2e-6 * np.maximum(np.abs(r.H[:, 0]), 1.0)), (method, drift)
        assert np.ptp(r.phi2, axis=1).min() > 0.1  # they moved


def test_a_bad_design_fails_alone_as_in_its_single_run() -> None:
    m2, w, q1 = designs(LANES + 2)
    w[5] = 1e200
    for method in ("dopri5", "dop853"):
        with pytest.raises(IntegrationError) as batch:
            run(m2, w, q1, method)
        with pytest.raises(IntegrationError) as one:
            run(m2[5:6], w[5:6], q1[5:6], method)
        assert batch.value.index == 5 and one.value.index == 0
        assert "omega = 1e200" in str(batch.value.reason)
        assert (batch.value.t, batch.value.reason) == (one.value.t, one.value.reason)
        # The step budget: the lowest design that needs more steps than allowed fails.
        m2b, wb, q1b = designs(LANES + 2)
        ok = run(m2b, wb, q1b, method)
        steps = (ok.accepted + ok.rejected).ravel()
        budget = int(np.median(steps))
        first = int(np.argmax(steps > budget))
        with pytest.raises(IntegrationError, match=f"max_steps = {budget}") as e:
            run(m2b, wb, q1b, method, max_steps=budget)
        assert e.value.index == first
        with pytest.raises(IntegrationError) as alone:
            run(m2b[first:first + 1], wb[first:first + 1], q1b[first:first + 1], method,
                max_steps=budget)
        assert (e.value.t, e.value.reason) == (alone.value.t, alone.value.reason)


# The cross product: torque source x law x platform x method x batch size, each design of a
# batch its own single run bit for bit (whichever path, lanes or scalar, the batch takes).
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from rrplane import Cycloidal, Feedforward, PointToPoint, Tracking  # noqa: E402

PLATFORMS = {
    "rotating": lambda w: Platform(w, 0.4, (0.0, 0.0)),
    "gravity-offset": lambda w: Platform(w, 0.4, (0.3, -9.81), omega_dot=0.05),
    "spin-up": lambda w: Platform.spin_up(w, duration=1.5, radius=0.3),
    "station": lambda w: Platform.station(altitude=400e3),
}
LAW_KINDS = {
    "cycloidal": lambda a: Cycloidal(1.0, a, 2.0),
    "harmonic": lambda a: PointToPoint(0.6, a, 1.2, profile="harmonic"),
    "trapezoid": lambda a: PointToPoint(-0.4, a, 2.0),
}
SOURCES = {
    "none": lambda law: None,
    "feedforward": lambda law: Feedforward(law),
    "feedforward-planned-fixed": lambda law: Feedforward(law, platform=Platform.fixed()),
    "tracking": lambda law: Tracking(law, kp=40.0, kd=12.0),
    "tracking-no-ff": lambda law: Tracking(law, kp=25.0, kd=10.0, feedforward=False),
}


@settings(max_examples=30, deadline=None)
@given(source=st.sampled_from(sorted(SOURCES)), law=st.sampled_from(sorted(LAW_KINDS)),
       plat=st.sampled_from(sorted(PLATFORMS)), method=st.sampled_from(["dopri5", "dop853"]),
       n=st.integers(2, 2 * LANES + 3), seed=st.integers(0, 2**16))
def test_cross_product_each_design_is_its_single_run(source: str, law: str, plat: str,
                                                     method: str, n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    m2, w, a2 = rng.uniform(0.5, 1.5, n), rng.uniform(-1.0, 1.0, n), rng.uniform(-1.5, 1.5, n)
    t = np.linspace(0.0, 2.0, 23)

    def sim(idx: slice) -> object:
        lw = LAW_KINDS[law](a2[idx])
        return simulate(Arm(1.0, 0.8, 1.2, m2[idx]), PLATFORMS[plat](w[idx]), SOURCES[source](lw),
                        t, method=method, rtol=1e-8, atol=1e-10)

    batch = sim(slice(None))
    for i in range(n):
        one = sim(slice(i, i + 1))
        for key in (*SERIES, "accepted", "rejected", "evaluations"):
            got, want = getattr(batch, key), getattr(one, key)
            assert np.array_equal(got[i], want[0], equal_nan=True), (i, key)
