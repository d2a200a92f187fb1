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


# item 12: rrplane exceptions naming the parameter, silent coercions refused

ARM = rp.Arm(0.5, 0.4, 2.0, 1.0)
PLAT = rp.Platform.rotating(1.0)
CYC = rp.Cycloidal(0.5, -0.8, 6.0)
T51 = np.linspace(0.0, 1.0, 51)


def _misaligned(n: int) -> np.ndarray:
    return np.zeros(n * 8 + 1, dtype=np.uint8)[1:].view(np.float64)


def _refused(name: str, call, *args, **kwargs) -> rp.ParameterError:  # type: ignore[no-untyped-def]
    with pytest.raises(rp.ParameterError) as e:
        call(*args, **kwargs)
    assert e.value.name == name, (e.value.name, str(e.value))
    return e.value


def test_a_misaligned_out_array() -> None:  # was a raw TypeError
    _refused("out.M1", rp.inverse_dynamics, ARM, PLAT, CYC, T51,
             out={"M1": _misaligned(51), "M2": _misaligned(51)})


def test_a_forward_sweep_q0_of_its_own_shape() -> None:  # was numpy's ValueError
    _refused("q0", rp.sweep, ARM, PLAT, CYC, T51, {"m1": [1.0, 2.0]}, dynamics="forward",
             torque=rp.Feedforward(CYC), simulate_options={"q0": (np.zeros(3), 0.0)})


@pytest.mark.parametrize("kw,name", [
    (dict(method="dopri5", step=1e-3), "step"),
    (dict(step=1e-3), "step"),
    (dict(method="rk4", rtol=1e-3), "rtol"),
    (dict(method="rk4", atol=1e-3), "atol"),
    (dict(method="rk4", max_step=1e-3), "max_step"),
    (dict(method="rk4", step=10.0), "step"),
])
def test_simulate_refuses_options_its_method_ignores(kw: dict, name: str) -> None:
    _refused(name, rp.simulate, ARM, PLAT, rp.Feedforward(CYC), T51, **kw)


def test_simulate_still_takes_the_options_of_its_method() -> None:
    rp.simulate(ARM, PLAT, rp.Feedforward(CYC), T51, method="rk4", step=1e-3)
    rp.simulate(ARM, PLAT, rp.Feedforward(CYC), T51, method="dopri5", rtol=1e-8, max_step=0.1)


def test_a_dict_of_drives_or_wrt_is_not_read_by_its_keys() -> None:
    _refused("drives", rp.Arm, 0.5, 0.4, 2.0, 1.0, drives={rp.Drive(): 1, rp.Drive(): 2})
    _refused("wrt", rp.inverse_dynamics, ARM, PLAT, CYC, T51, wrt={"m1": 1})
    _refused("wrt", rp.inverse_dynamics, ARM, PLAT, CYC, T51, wrt="")
    _refused("wrt", rp.sweep, ARM, PLAT, CYC, T51, {"m1": [1.0, 2.0]}, wrt={"m1": 1},
             window=True)


def test_open_sweep_verify_is_a_flag(tmp_path) -> None:  # type: ignore[no-untyped-def]
    _refused("verify", rp.open_sweep, tmp_path / "s.zarr", verify="no")


def test_dataclasses_replace_on_a_platform() -> None:  # failed on the internal field recipe
    import dataclasses

    p = dataclasses.replace(rp.Platform.station(altitude=400e3), omega=2.0)
    assert p.omega == 2.0 and dict(p.recipe) == {}


def test_plots_name_their_bad_arguments(tmp_path) -> None:  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rrplane import plot

    res = rp.inverse_dynamics(ARM, PLAT, CYC, T51)
    try:
        # the hidden temporary file, matplotlib's empty image and AttributeError before
        _refused("out", plot.animate, ARM, PLAT, CYC, T51, out=str(tmp_path / "no" / "a.gif"),
                 frames=2)
        _refused("figsize", plot.plot_torques, res, figsize=(0, 1))
        _refused("title", plot.plot_torques, res, title=5)
        _refused("at", plot.plot_arm, ARM, PLAT, CYC, T51, at=5.0)  # accepted before
        other = rp.inverse_dynamics(ARM, PLAT, CYC, np.linspace(0.0, 2.0, 31))
        _refused("torques", plot.animate, ARM, PLAT, CYC, T51, out=str(tmp_path / "a.gif"),
                 frames=2, torques=other)  # another motion's torques, drawn before
        plot.plot_arm(ARM, PLAT, CYC, T51, at=1.0, torques=res)  # the motion's own: fine
    finally:
        plt.close("all")


def test_solver_options_judged_after_their_method_and_shape() -> None:
    """Found in review: an array rtol with rk4 was numpy's ValueError (an ambiguous truth
    value), a misspelled method with step= was called adaptive, and a 0-d q0 of a forward
    sweep a raw TypeError (iteration over a 0-d array)."""
    _refused("rtol", rp.simulate, ARM, PLAT, None, T51, method="rk4", rtol=np.array([1e-6, 1e-6]))
    _refused("method", rp.simulate, ARM, PLAT, None, T51, method="RK4", step=0.01)
    law = rp.PointToPoint(1.0, -0.5, 1.0)
    _refused("q0", rp.sweep, ARM, PLAT, law, T51, {"m2": [1.0]}, dynamics="forward",
             torque=rp.Feedforward(law), simulate_options={"q0": np.array(1.0)})
