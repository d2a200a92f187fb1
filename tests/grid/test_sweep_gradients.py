"""Gradients of the sweep's reductions (``sweep(..., wrt=...)``, docs/theory.md §19).

References, independent of the gradient pass (which differentiates each reduction's formula
with the dual-number kernel's per-sample derivatives):

* central differences of the sweep's own values with one Richardson step,
  ``(4 D(h/2) - D(h)) / 3``: a second sweep puts the parameter on a grid axis at
  ``p - h, p - h/2, p + h/2, p + h`` (``h = 1e-5`` of its scale, small enough that no power
  sample changes sign inside the step, so ``work`` stays smooth there). Rule:
  ``|g - fd| <= 1e-7 max(|fd|, |value| / scale)`` (for ``net_work`` the value of ``work``,
  for ``angular_impulse`` ``M0_rms (t[-1] - t[0])``: they cancel over a periodic motion);
* peaks: the same differences, after checking that the peak's sample is isolated (the
  runner-up sample is farther below it than the step can move either);
* a grid axis: the gradient along a swept name against ``np.gradient`` of the swept
  variable on a fine axis (second order, 1e-4 of the gradient's range).

Cases: a fixed platform, a rotating one with acceleration, offset and field, a uniform-field
station (through ``altitude``), the cycloidal law and a point-to-point move, both frames,
names of the arm, the platform and the law.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import rrplane
from rrplane.errors import ParameterError

pytest.importorskip("xarray")
import rrplane.grid  # noqa: E402,F401  (the package, for sys.modules)

SW = sys.modules["rrplane.grid"]
GRADS = SW.gradients.GRADIENT_REDUCTIONS
REDUCE = [*SW.INVERSE_REDUCTIONS, *SW.LOAD_REDUCTIONS]
FD_TOL = 1e-7
STEP = 1e-5

ARM = dict(l1=1.1, l2=0.8, m1=2.0, m2=0.9, c1=0.45, c2=0.35, J1=0.25, J2=0.06, payload=0.3)
CYCLOIDAL = dict(A1=0.8, A2=-1.4, omega0=2.2, phi10=0.3, phi20=-0.5)
P2P = dict(A1=0.8, A2=-1.4, duration=2.5, phi10=0.3, phi20=-0.5)


def case(name: str) -> tuple[dict[str, float], rrplane.Platform, str, tuple[str, ...]]:
    """The base values, the platform, the law and the names differentiated."""
    if name == "fixed":
        return (dict(ARM, **CYCLOIDAL), rrplane.Platform.fixed(), "cycloidal",
                ("m2", "l1", "A1", "omega0"))
    if name == "rotating":
        p = rrplane.Platform(0.7, 0.4, (0.3, -2.0), omega_dot=0.15, inertia=4.0)
        return (dict(ARM, **CYCLOIDAL, omega=0.7, radius=0.4, gravity_x=0.3, gravity_y=-2.0,
                     omega_dot=0.15, inertia=4.0), p, "cycloidal",
                ("omega", "omega_dot", "radius", "inertia", "J2", "phi20"))
    if name == "station":
        return (dict(ARM, **CYCLOIDAL, altitude=400e3), rrplane.Platform.station(400e3),
                "cycloidal", ("altitude", "payload", "A2"))
    # a point-to-point move on a rotating platform, with holds after the move
    p = rrplane.Platform(0.5, 0.3, (0.0, -1.0), inertia=2.0)
    return (dict(ARM, **P2P, omega=0.5, radius=0.3, gravity_y=-1.0, inertia=2.0), p,
            "point_to_point", ("duration", "A1", "phi10", "c1", "gravity_y"))


def build(v: dict[str, float], law: str) -> tuple[rrplane.Arm, rrplane.Cycloidal
                                                  | rrplane.PointToPoint, np.ndarray]:
    arm = rrplane.Arm(**{k: v[k] for k in ARM})
    if law == "cycloidal":
        motion: rrplane.Cycloidal | rrplane.PointToPoint = rrplane.Cycloidal(
            v["A1"], v["A2"], v["omega0"], phi10=v["phi10"], phi20=v["phi20"])
        t = np.linspace(0.0, 2 * math.pi / v["omega0"], 161)
    else:
        motion = rrplane.PointToPoint(v["A1"], v["A2"], v["duration"], profile="poly345",
                                      phi10=v["phi10"], phi20=v["phi20"])
        t = np.linspace(0.0, 1.2 * v["duration"], 161)
    return arm, motion, t


def scale(v: dict[str, float], name: str) -> float:
    return max(abs(v[name]), 1.0)


def magnitude(ds: object, var: str, t: np.ndarray) -> np.ndarray:
    """The size of what a reduction sums: its value, or for the integrals that cancel (a
    periodic motion's net work, the drive's angular impulse) that of their absolute parts."""
    if var == "net_work":
        var = "work"
    if var == "angular_impulse":
        return np.abs(ds["M0_rms"].values) * (t[-1] - t[0])  # type: ignore[index]
    return np.abs(ds[var].values)  # type: ignore[index]


#: A second swept axis, so that every check covers several designs of a grid.
BASE_GRID = {"m1": np.array([1.5, 2.5])}


@pytest.mark.parametrize("frame", ["inertial", "platform"])
@pytest.mark.parametrize("which", ["fixed", "rotating", "station", "p2p"])
def test_gradients_match_richardson_differences_of_the_sweep(which: str, frame: str) -> None:
    v, platform, law, names = case(which)
    arm, motion, t = build(v, law)
    ds = rrplane.sweep(arm, platform, motion, t, BASE_GRID, frame=frame, reduce=REDUCE,
                       wrt=names, window=True)
    for n in names:
        h = STEP * scale(v, n)
        axis = v[n] + np.array([-h, -h / 2, h / 2, h])
        fd_ds = rrplane.sweep(arm, platform, motion, t, {**BASE_GRID, n: axis}, frame=frame,
                              reduce=REDUCE, window=True)
        for var in GRADS:
            f = np.asarray(fd_ds[var].values)  # (2, 4)
            d1 = (f[:, 3] - f[:, 0]) / (2 * h)
            d2 = (f[:, 2] - f[:, 1]) / h
            fd = (4 * d2 - d1) / 3
            got = np.asarray(ds[f"d{var}_d{n}"].values)
            floor = magnitude(ds, var, t) / scale(v, n)
            err = np.abs(got - fd)
            assert np.all(err <= FD_TOL * np.maximum(np.abs(fd), floor)), (
                f"{which} {frame} d{var}/d{n}: {got} vs {fd} (err {err})")


def _peak_isolation(series: np.ndarray, dseries: np.ndarray, h: float) -> bool:
    """Whether the largest |x| sample stays the largest for steps up to h."""
    a = np.abs(series)
    j = int(np.argmax(a))
    gap = a[j] - np.max(np.delete(a, j))
    return bool(gap > 4 * h * np.max(np.abs(dseries)))


@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_peak_gradient_is_the_derivative_at_an_isolated_peak_sample(frame: str) -> None:
    v, platform, law, _ = case("rotating")
    arm, motion, t = build(v, law)
    res = rrplane.inverse_dynamics(arm, platform, motion, t, frame=frame, wrt=["omega", "m2"])
    ds = rrplane.sweep(arm, platform, motion, t, {}, frame=frame, wrt=["omega", "m2"])
    assert res.grad is not None
    for n in ("omega", "m2"):
        h = STEP * scale(v, n)
        for out in ("M1", "M2"):
            m, dm = getattr(res, out), getattr(res.grad[n], out)
            assert _peak_isolation(m, dm, h)
            j = int(np.argmax(np.abs(m)))
            # the derivative at the peak's sample, from inverse_dynamics' own derivatives
            assert float(ds[f"d{out}_peak_d{n}"]) == pytest.approx(
                float(np.sign(m[j]) * dm[j]), rel=1e-12, abs=1e-14)
            # and against differences of the sweep's peak
            axis = v[n] + np.array([-h, -h / 2, h / 2, h])
            f = np.asarray(rrplane.sweep(arm, platform, motion, t, {n: axis}, frame=frame,
                                         reduce=[f"{out}_peak"])[f"{out}_peak"].values)
            fd = (4 * (f[2] - f[1]) / h - (f[3] - f[0]) / (2 * h)) / 3
            assert abs(float(ds[f"d{out}_peak_d{n}"]) - fd) <= FD_TOL * abs(fd)


def test_gradient_along_a_swept_axis_matches_np_gradient() -> None:
    v, platform, law, _ = case("rotating")
    arm, motion, t = build(v, law)
    a1 = np.linspace(0.6, 1.0, 81)
    ds = rrplane.sweep(arm, platform, motion, t, {"A1": a1, "m2": [0.9, 1.4]},
                       reduce=["M1_rms", "M2_rms", "net_work", "angular_impulse", "M0_rms"],
                       wrt=["A1", "m2"])
    # (work is left out: over so wide an axis power samples change sign, and |P| has kinks
    # there that a second-order difference smears; Richardson checks it above)
    for var in ("M1_rms", "M2_rms", "net_work", "angular_impulse", "M0_rms"):
        got = np.asarray(ds[f"d{var}_dA1"].values)[1:-1]
        want = np.gradient(np.asarray(ds[var].values), a1, axis=0)[1:-1]
        span = float(np.max(np.abs(got)))
        assert span > 0
        assert np.max(np.abs(got - want)) <= 1e-4 * span, var
    assert ds["dM1_rms_dm2"].dims == ("A1", "m2")
    # a station's altitude on its axis (each altitude re-derives the orbit)
    v, platform, law, _ = case("station")
    arm, motion, t = build(v, law)
    alt = np.linspace(3.5e5, 4.5e5, 41)
    ds = rrplane.sweep(arm, platform, motion, t, {"altitude": alt},
                       reduce=["M1_rms", "M2_rms", "net_work"], wrt=["altitude"])
    for var in ("M1_rms", "M2_rms", "net_work"):
        got = np.asarray(ds[f"d{var}_daltitude"].values)[1:-1]
        want = np.gradient(np.asarray(ds[var].values), alt)[1:-1]
        span = float(np.max(np.abs(got)))
        assert span > 0
        assert np.max(np.abs(got - want)) <= 1e-4 * span, var


def test_attributes_names_and_no_gradient_for_the_flag() -> None:
    v, platform, law, _ = case("fixed")
    arm, motion, t = build(v, law)
    ds = rrplane.sweep(arm, platform, motion, t, {"m2": [0.5, 1.0]}, wrt=["m2", "omega0"])
    grads = [k for k in ds.data_vars if k.startswith("d") and "_d" in k]
    assert grads == [f"d{r}_d{n}" for r in SW.INVERSE_REDUCTIONS if r in GRADS
                     for n in ("m2", "omega0")]
    assert "dnonfinite_dm2" not in ds
    assert ds["dM1_rms_dm2"].attrs["units"] == "N m/kg"
    assert ds["dwork_domega0"].attrs["units"] == "J/(rad/s)"
    assert "peak's sample" in ds["dM2_peak_dm2"].attrs["long_name"]
    assert "§19" in ds["dnet_work_dm2"].attrs["long_name"]
    # the rms's formula restated with numpy on inverse_dynamics' per-sample derivatives
    arm1 = rrplane.Arm(**dict(ARM, m2=1.0))
    res = rrplane.inverse_dynamics(arm1, platform, motion, t, wrt=["m2", "omega0"])
    assert res.grad is not None
    w = np.zeros_like(t)
    w[1:] += np.diff(t) / 2
    w[:-1] += np.diff(t) / 2
    span = t[-1] - t[0]
    for n in ("m2", "omega0"):
        for out in ("M1", "M2"):
            m, dm = getattr(res, out), getattr(res.grad[n], out)
            want = np.sum(w * m * dm) / (span * math.sqrt(np.sum(w * m * m) / span))
            got = float(ds[f"d{out}_rms_d{n}"].sel(m2=1.0).values)
            assert got == pytest.approx(want, rel=1e-12)


def test_chunking_threads_and_a_store_give_the_same_gradients(tmp_path: Path) -> None:
    v, platform, law, _ = case("rotating")
    arm, motion, t = build(v, law)
    grid = {"m2": np.linspace(0.5, 1.5, 7), "omega": [0.3, 0.7, 1.1]}
    kw = dict(reduce=["M1_rms", "work", "M0_peak"], wrt=["m2", "radius"])
    ref = rrplane.sweep(arm, platform, motion, t, grid, **kw)
    small = rrplane.sweep(arm, platform, motion, t, grid, chunk_size=2, threads=1, **kw)
    stored = rrplane.sweep(arm, platform, motion, t, grid, chunk_size=5,
                           store=tmp_path / "s.zarr", **kw)
    for k in ref.data_vars:
        np.testing.assert_array_equal(ref[k].values, small[k].values)
        np.testing.assert_array_equal(ref[k].values, stored[k].values)
        assert stored[k].attrs == ref[k].attrs
    reopened = rrplane.open_sweep(tmp_path / "s.zarr")
    assert reopened["dwork_dradius"].attrs["units"] == "J/m"
    # resuming with another wrt is refused
    with pytest.raises(SW.SweepStoreError):
        rrplane.sweep(arm, platform, motion, t, grid, chunk_size=5, store=tmp_path / "s.zarr",
                      reduce=kw["reduce"], wrt=["m2"])
    # (the Dask path: tests/grid/test_sweep_dask.py)


def test_toml_and_cli_round_trip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from rrplane.cli import main

    path = tmp_path / "s.toml"
    path.write_text("""
reduce = ["M1_rms", "M2_peak", "nonfinite"]
wrt = ["m2", "omega"]
[platform]
kind = "rotating"
omega = 0.7
[motion]
A1 = 0.8
A2 = -1.4
omega0 = 2.2
[t]
count = 101
[grid]
m2 = [0.5, 1.0, 1.5]
""")
    cfg = SW.load_config(path)
    assert cfg.wrt == ["m2", "omega"]
    ds = cfg.run()
    direct = rrplane.sweep(cfg.arm, cfg.platform, cfg.motion, cfg.t, cfg.grid,
                           samples=cfg.samples, reduce=cfg.reduce, wrt=("m2", "omega"))
    for k in direct.data_vars:
        np.testing.assert_array_equal(ds[k].values, direct[k].values)
    assert {"dM1_rms_dm2", "dM1_rms_domega", "dM2_peak_dm2", "dM2_peak_domega"} <= set(ds)
    assert main(["sweep", str(path), "--out", str(tmp_path / "a.zarr"), "--no-progress",
                 "--wrt", "omega0,m2"]) == 0
    out = capsys.readouterr().out
    assert "dM1_rms_domega0" in out
    cli = rrplane.open_sweep(tmp_path / "a.zarr")
    both = rrplane.sweep(cfg.arm, cfg.platform, cfg.motion, cfg.t, cfg.grid,
                         samples=cfg.samples, reduce=cfg.reduce, wrt=("omega0", "m2"))
    for k in both.data_vars:
        np.testing.assert_array_equal(cli[k].values, both[k].values)
    # the summary's row of a gradient: its min and max
    row = next(line.split() for line in out.splitlines() if line.startswith("dM2_peak_domega0"))
    assert row[1] == "N" and row[2] == "m/(rad/s)"
    assert float(row[-2]) == pytest.approx(float(both["dM2_peak_domega0"].min()), rel=1e-5)
    assert float(row[-1]) == pytest.approx(float(both["dM2_peak_domega0"].max()), rel=1e-5)
    # a bad name in the file is a ConfigError naming the key
    path.write_text(path.read_text().replace('"omega"]', '"omegaX"]'))
    with pytest.raises(SW.ConfigError, match="wrt"):
        SW.load_config(path)


def test_refusals_name_the_parameter() -> None:
    v, platform, law, _ = case("fixed")
    arm, motion, t = build(v, law)
    grid = {"m2": [0.5, 1.0]}

    def refused(match: str, **kw: object) -> None:
        with pytest.raises(ParameterError, match=match):
            rrplane.sweep(kw.pop("arm", arm), kw.pop("platform", platform),
                          kw.pop("motion", motion), t, grid, **kw)

    refused("'bogus'", wrt=["bogus"])
    refused("named twice", wrt=["m2", "m2"])
    refused("omega0 is the cycloidal law's", motion=rrplane.PointToPoint(0.8, -1.4, 2.5),
            wrt=["omega0"])
    refused("duration is a point-to-point", wrt=["duration"])
    refused("altitude is a station's", wrt=["altitude"])
    states = motion.states(t)
    refused("explicit joint states", motion=states, wrt=["A1"])
    refused("forward sweep has no gradients", dynamics="forward",
            torque=rrplane.Feedforward(motion), wrt=["m2"])
    drives = (rrplane.Drive(50.0, 1e-4), rrplane.Drive(30.0, 1e-4))
    refused("drive trains", arm=rrplane.Arm(1.1, 0.8, 2.0, 0.9, drives=drives), wrt=["m2"])
    refused("none of the reductions nonfinite has a gradient", reduce=["nonfinite"],
            wrt=["m2"])
    refused("central field", platform=rrplane.Platform.station(400e3, field="central"),
            wrt=["m2"])


def test_explicit_joint_states_get_gradients_of_arm_and_platform_names() -> None:
    v, platform, law, _ = case("rotating")
    arm, motion, t = build(v, law)
    states = motion.states(t)
    a = rrplane.sweep(arm, platform, states, t, {"m2": [0.5, 1.0]}, reduce=REDUCE,
                      wrt=["m2", "omega"])
    b = rrplane.sweep(arm, platform, motion, t, {"m2": [0.5, 1.0]}, reduce=REDUCE,
                      wrt=["m2", "omega"])
    for k in b.data_vars:
        if k.startswith("d"):
            np.testing.assert_allclose(a[k].values, b[k].values, rtol=1e-12, atol=1e-12)
