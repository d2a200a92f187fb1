"""Issue 25 items 8 and 12: no non-finite reduction passed off as finite, no raw Python or
numpy exception from the public API, no silent coercion (each trap of the issue, by name)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rrplane as rp
from rrplane.design.sizing import with_duration

T = np.linspace(0.0, 1.0, 101)
LAW = rp.PointToPoint(0.5, -0.8, 1.0)


def _arm(**drive: float) -> rp.Arm:
    return rp.Arm(0.5, 0.4, 2.0, 1.0, drives=(rp.Drive(**drive), rp.Drive()))


# item 8: overflow from finite samples

def test_a_sweep_flags_an_rms_that_overflows_from_finite_samples() -> None:
    ds = rp.sweep(_arm(coulomb=1e200, torque_max=1e300), rp.Platform.fixed(), LAW, T,
                  {"m1": [1.0, 2.0]})
    assert np.all(np.isinf(ds["tau1_rms"].values))  # the core's RMS of 1e200 squares
    assert np.all(ds["nonfinite"].values == 1.0)  # was 0: inf passed off as a result


def test_drive_reductions_refuse_an_rms_that_overflows() -> None:
    res = rp.inverse_dynamics(_arm(coulomb=1e200), rp.Platform.fixed(), LAW, T)
    with pytest.raises(rp.NonFiniteError, match="tau1_rms") as e:
        rp.drive_reductions(res)
    assert e.value.name == "tau1_rms"


@pytest.mark.parametrize("limit", [1.0, 1e200])
def test_min_duration_names_an_rms_that_overflows(limit: float) -> None:
    # was a raw ZeroDivisionError (the use limit / margin with margin = 0)
    with pytest.raises(rp.NonFiniteError, match="torque_rms_max1") as e:
        rp.min_duration(_arm(coulomb=1e160 if limit > 1 else 1e200, torque_rms_max=limit),
                        rp.Platform.fixed(), LAW)
    assert e.value.name == "tau1_rms"


@pytest.mark.parametrize("duration", [0, 0.0, -1.0, math.inf, 1e-320])
def test_with_duration_refuses_a_duration_that_is_no_period(duration: float) -> None:
    with pytest.raises(rp.ParameterError) as e:  # 0 was a raw ZeroDivisionError
        with_duration(rp.Cycloidal(1.0, 2.0, 3.0), duration)
    assert e.value.name in ("duration", "omega0")


def test_min_duration_rtol_too_large_for_a_float() -> None:
    with pytest.raises(rp.ParameterError) as e:  # was a raw OverflowError
        rp.min_duration(_arm(torque_max=1.0), rp.Platform.fixed(), LAW, rtol=10**400)
    assert e.value.name == "rtol"


def test_min_duration_refuses_more_samples_than_it_can_interrupt() -> None:
    with pytest.raises(rp.ParameterError) as e:  # 10^8 ignored Ctrl-C for 26 s and more
        rp.min_duration(_arm(torque_max=1.0), rp.Platform.fixed(), LAW, samples=10**8)
    assert e.value.name == "samples" and e.value.value == 10**8


def test_identify_sigma_whose_square_overflows() -> None:
    arm, plat = rp.Arm(0.9, 0.7, 1.3, 0.6), rp.Platform(0.5, 1.1, (0.3, -2.0), omega_dot=-0.2)
    law = rp.Cycloidal(0.6, -0.9, 5.0)
    t = np.linspace(0.0, 1.2, 301)
    r = rp.inverse_dynamics(arm, plat, law, t)
    assert np.all(np.isfinite(rp.identify(arm, plat, law, t, r.M1, r.M2, sigma=1e-3)
                              .covariance))
    with pytest.raises(rp.NonFiniteError) as e:  # was a raw OverflowError
        rp.identify(arm, plat, law, t, r.M1, r.M2, sigma=1e308)
    assert e.value.name == "sigma"
