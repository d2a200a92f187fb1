"""DOP853 and RK4's output times (issue 15 item 3), and the polynomial sine without FMA (item 6).

References, independent of the core: SciPy's ``solve_ivp(method="DOP853")`` on the numpy
transcription of the platform-frame equations (tests/oracles/closed_form.py), the conservation
of energy and angular momentum of a free arm on a fixed platform (closed forms in
tests/oracles), and, for the output times, rrplane's own full-output run (bitwise).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

import rrplane
from oracles import closed_form
from oracles.bars import Bars
from oracles.closed_form import Plat, inertial_torques, platform_rhs
from oracles.constants import GENERAL_BARS
from rrplane import Cycloidal, Feedforward, ParameterError, Platform, SampledTorque, simulate

Array = NDArray[np.float64]
SERIES = ("phi1", "phi2", "dphi1", "dphi2", "H", "work")


def scipy_rhs(b: Bars, p: Plat, law: tuple[float, float, float] | None
              ) -> Callable[[float, Array], Array]:
    """The numpy right-hand side: free motion, or the law's torques planned for ``p``."""
    def rhs(s: float, y: Array) -> Array:
        m1 = m2 = 0.0
        if law is not None:
            t1, t2 = inertial_torques(b, p, law, np.array([s]))
            m1, m2 = float(t1[0]), float(t2[0])
        return platform_rhs(s, y, b, p, m1, m2)
    return rhs


CASES = [
    # (bars, platform, law or None, q0, dq0)
    (GENERAL_BARS, Plat(w=0.5, r=0.3, gy=-9.81), None, (-math.pi / 2 + 0.3, -math.pi / 2 + 0.5),
     (0.0, 0.0)),
    (Bars(1.1, 0.7, 1.5, 0.8), Plat(w=-1.3, r=1.2, gx=2.0, gy=-4.0, wd=0.2),
     (1.0, -0.7, 4.0), (0.2, 1.1), (0.5, -1.0)),
    (Bars(0.6, 1.4, 2.5, 0.4, c1=0.2, c2=0.9), Plat(w=1.7, r=0.0, gx=-3.0), None, (2.0, -1.0),
     (1.5, 2.0)),
]


@pytest.mark.parametrize("case", range(len(CASES)))
def test_dop853_agrees_with_scipy_dop853_at_the_same_tolerance(case: int) -> None:
    from scipy.integrate import solve_ivp

    b, p, law, q0, dq0 = CASES[case]
    t = np.linspace(0.0, 5.0, 501)
    y0 = np.r_[q0, dq0]
    rhs = scipy_rhs(b, p, law)
    torque = None if law is None else Feedforward(Cycloidal(*law), platform=p.platform())
    tight = solve_ivp(rhs, (0, 5), y0, method="DOP853", t_eval=t, rtol=1e-13, atol=1e-13)
    for tol in (1e-7, 1e-10):
        r = simulate(b.arm(), p.platform(), torque, t, q0=q0, dq0=dq0, method="dop853",
                     rtol=tol, atol=tol)
        sol = solve_ivp(rhs, (0, 5), y0, method="DOP853", t_eval=t, rtol=tol, atol=tol)
        assert r.method == "dop853" and sol.success and tight.success
        ours = np.stack([r.phi1, r.phi2, r.dphi1, r.dphi2])
        theirs_err = np.max(np.abs(sol.y - tight.y))
        ours_err = np.max(np.abs(ours - tight.y))
        # The same method at the same tolerance: the same accuracy (within a factor of a few,
        # the step sequences differ in rounding), and the same work within 15 %.
        assert ours_err < 5 * theirs_err + 1e-11, (tol, ours_err, theirs_err)
        assert abs(int(r.evaluations) - sol.nfev) < 0.15 * sol.nfev, (r.evaluations, sol.nfev)


def test_free_arm_on_a_fixed_platform_keeps_energy_and_momentum() -> None:
    # No field, no torque: T_rel and the angular momentum about O are constants (closed forms
    # of tests/oracles); DOP853 keeps both to 100 rtol over 20 s (the global error of a 1e-12
    # local tolerance; measured 2.4e-11), dense outputs included.
    b = GENERAL_BARS
    t = np.linspace(0.0, 20.0, 4001)
    r = simulate(b.arm(), Platform.fixed(), None, t, q0=(0.3, 2.0), dq0=(1.5, -2.5),
                 method="dop853", rtol=1e-12, atol=1e-14)
    k = b.coefficients()
    energy = closed_form.kinetic(k, r.phi1, r.phi2, r.dphi1, r.dphi2)
    mom = closed_form.momentum(k, r.phi1, r.phi2, r.dphi1, r.dphi2)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-10
    assert np.max(np.abs(mom / mom[0] - 1)) < 1e-10
    assert np.ptp(r.phi2 - r.phi1) > 1.0  # it moved
    assert int(r.accepted) < t.size // 3  # most outputs came from the dense output


def test_the_default_method_follows_the_core_rule() -> None:
    arm, p, t = GENERAL_BARS.arm(), Platform(0.7, 0.4, (1.0, -9.81)), np.linspace(0, 2, 41)
    assert rrplane.dynamics.forward.DOP853_BELOW_RTOL == 1e-8
    for rtol, want in ((1e-10, "dop853"), (1e-9, "dop853"), (1e-8, "dopri5"), (1e-6, "dopri5")):
        r = simulate(arm, p, None, t, q0=(0.1, 0.2), rtol=rtol)
        assert r.method == want
        named = simulate(arm, p, None, t, q0=(0.1, 0.2), rtol=rtol, method=want)
        for key in (*SERIES, "accepted", "rejected", "evaluations"):
            assert np.array_equal(getattr(r, key), getattr(named, key)), (rtol, key)
    assert simulate(arm, p, None, t, q0=(0.1, 0.2)).method == "dop853"  # default rtol 1e-10
    # Sampled torques are not smooth at their samples: dopri5 at every tolerance.
    sampled = SampledTorque(t, np.sin(t), np.cos(t), interpolation="cubic")
    assert simulate(arm, p, sampled, t, rtol=1e-12).method == "dopri5"


def test_dop853_takes_fewer_steps_than_dopri5_at_tight_tolerances() -> None:
    arm, p, t = GENERAL_BARS.arm(), Platform(0.5, 0.3, (0.0, -9.81)), np.linspace(0, 10, 1001)
    q0 = (-math.pi / 2 + 0.3, -math.pi / 2 + 0.5)
    a = simulate(arm, p, None, t, q0=q0, method="dop853", rtol=1e-10, atol=1e-10)
    b = simulate(arm, p, None, t, q0=q0, method="dopri5", rtol=1e-10, atol=1e-10)
    assert 3 * int(a.accepted) < int(b.accepted)
    assert int(a.evaluations) < int(b.evaluations)
    np.testing.assert_allclose(a.phi1, b.phi1, rtol=0, atol=1e-7)


@pytest.mark.parametrize("kind", ["lanes", "scalar"])
def test_rk4_output_every_equals_the_full_run_bitwise(kind: str) -> None:
    arm = rrplane.Arm(1.0, 0.8, np.array([1.0, 1.5, 2.0]), 0.5)
    p, law = Platform(0.8, 0.3, (0.0, -9.81)), Cycloidal(1.0, 2.0, 2 * math.pi)
    t = np.linspace(0.0, 1.0, 1001)
    torque: Any = Feedforward(law)
    if kind == "scalar":  # sampled torques keep the scalar path
        inv = rrplane.inverse_dynamics(rrplane.Arm(1.0, 0.8, 1.0, 0.5), p, law, t)
        torque = SampledTorque(t, inv.M1, inv.M2)
    full = simulate(arm, p, torque, t, method="rk4")
    for every in (1, 7, 100, 1000):
        part = simulate(arm, p, torque, t, method="rk4", output_every=every)
        np.testing.assert_array_equal(part.t, t[::every])
        last = (t.size - 1) // every * every
        for key in SERIES:
            assert np.array_equal(getattr(part, key), getattr(full, key)[:, ::every]), key
        np.testing.assert_array_equal(part.accepted, last)
    # Refined steps: 10 steps per interval, 10000 in all, 11 rows.
    fine = simulate(arm, p, torque, t, method="rk4", step=1e-4)
    part = simulate(arm, p, torque, t, method="rk4", step=1e-4, output_every=100)
    assert part.phi1.shape == (3, 11) and int(part.accepted[0]) == 10000
    for key in SERIES:
        assert np.array_equal(getattr(part, key), getattr(fine, key)[:, ::100]), key


def test_adaptive_output_every_is_the_strided_times() -> None:
    arm, p = GENERAL_BARS.arm(), Platform(0.5, 0.3, (0.0, -9.81))
    t = np.linspace(0.0, 3.0, 301)
    for method in ("dopri5", "dop853"):
        a = simulate(arm, p, None, t, q0=(0.2, 0.3), method=method, output_every=30)
        b = simulate(arm, p, None, t[::30], q0=(0.2, 0.3), method=method)
        for key in SERIES:
            assert np.array_equal(getattr(a, key), getattr(b, key)), (method, key)


@pytest.mark.parametrize("value", [0, -1, 2.5, True, "3"])
def test_bad_output_every_is_a_parameter_error(value: Any) -> None:
    with pytest.raises(ParameterError, match="output_every"):
        simulate(GENERAL_BARS.arm(), Platform.fixed(), None, np.linspace(0, 1, 11),
                 method="rk4", output_every=value)


_NOFMA = """
import json, sys
import numpy as np
import rrplane
from rrplane import Arm, Cycloidal, Platform
arm = Arm(1.0, 0.8, np.linspace(0.5, 2.0, 37), 0.5)
p, law = Platform(0.8, 0.3, (0.0, -9.81)), Cycloidal(1.0, 2.0, 6.0)
t = np.linspace(0.0, 1.0, 201)
runs = [rrplane.inverse_dynamics(arm, p, law, t, threads=k).M1 for k in (1, 2, 3)]
sims = [rrplane.simulate(arm, p, rrplane.Feedforward(law), t, method="rk4", threads=k).phi1
        for k in (1, 2, 3)]
np.save(sys.argv[1], np.stack([runs[0], sims[0]]))
print(json.dumps({"fma": rrplane._core.FMA,
                  "same": all(np.array_equal(r, runs[0]) for r in runs)
                  and all(np.array_equal(s, sims[0]) for s in sims)}))
"""


def test_the_baseline_without_fma_is_deterministic_and_close(tmp_path: Any) -> None:
    # RRPLANE_SIMD=nofma takes the path of a CPU without FMA (separate multiplies and adds in
    # the polynomial sine): bitwise the same for every thread count, and within a few ulps of
    # the FMA path (which it may differ from in the last bits).
    out: dict[str, Array] = {}
    for mode in ("nofma", "baseline"):
        env = {**os.environ, "RRPLANE_SIMD": mode}
        path = tmp_path / f"{mode}.npy"
        res = subprocess.run([sys.executable, "-c", _NOFMA, str(path)], env=env, check=True,
                             capture_output=True, text=True, timeout=120)
        info = json.loads(res.stdout)
        assert info["same"], mode
        if mode == "nofma":
            assert info["fma"] is False
        out[mode] = np.load(path)
    ref = out["baseline"]
    scale = np.max(np.abs(ref), axis=(1, 2), keepdims=True)
    assert np.max(np.abs(out["nofma"] - ref) / scale) < 1e-13
