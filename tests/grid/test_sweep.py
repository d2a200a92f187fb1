"""rrplane.sweep: reductions against numpy, the labelled result, chunking, stores and resume, the
forward kind, the command line.

The reference reductions are computed here with numpy from the full series of
``rrplane.inverse_dynamics`` and ``Cycloidal.states`` (the torques themselves are checked against
independent oracles elsewhere). Dask runs are in test_sweep_dask.py.

Reference: rrplane's own single-design calls (``inverse_dynamics``, ``simulate``), its in-memory
results for the stores and its API for the command line; the physics is checked against the
independent oracles in tests/oracles.
"""

from __future__ import annotations

import contextlib
import io
import math
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr
import zarr
from chunk_counter import CountingChunks
from cli_runner import interruptible

import rrplane
from oracles.reductions import reductions
from rrplane import (
    Arm,
    Cycloidal,
    Feedforward,
    JointStates,
    ParameterError,
    Platform,
    SampledTorque,
    Tracking,
    inverse_dynamics,
    simulate,
)
from rrplane.cli import main as rrplane_main
from rrplane.grid import FORWARD_REDUCTIONS, INVERSE_REDUCTIONS, SweepStoreError, open_sweep, sweep

ARM = Arm(1.0, 0.8, 1.2, 0.9)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
#: Unevenly spaced times: the trapezoidal rule must use each interval's own width.
T = np.linspace(0.0, 1.0, 151) ** 1.3
PLATFORM = Platform(0.7, 0.5, (0.3, -9.81))


def reference(arm: Arm, platform: Platform, law: Any, t: np.ndarray,
              frame: str = "inertial") -> dict[str, np.ndarray]:
    """The eight reductions from the full series of rrplane's single call, in numpy
    (tests/oracles/reductions.py)."""
    r = inverse_dynamics(arm, platform, law, t, frame=frame)
    st = law.states(t) if isinstance(law, Cycloidal) else law
    d1 = np.broadcast_to(st.dphi1, r.M1.shape)
    d2 = np.broadcast_to(st.dphi2, r.M1.shape)
    return reductions(r.M1, r.M2, d1, d2, t)


def along(values: Any, axis: int, ndim: int) -> np.ndarray:
    """``values`` as an array along ``axis`` of ``ndim`` axes (for broadcasting a grid)."""
    shape = [1] * ndim
    shape[axis] = -1
    return np.asarray(values, dtype=float).reshape(shape)


def assert_close(ds: xr.Dataset, ref: dict[str, np.ndarray], rtol: float = 1e-9) -> None:
    for name, want in ref.items():
        got = ds[name].values
        assert got.shape == want.shape, name
        scale = float(np.max(np.abs(want)))
        np.testing.assert_allclose(got, want, rtol=rtol, atol=rtol * scale, err_msg=name)


def identical(a: xr.Dataset, b: xr.Dataset) -> bool:
    """Same variables, bitwise equal values, same coordinates."""
    return (list(a.data_vars) == list(b.data_vars)
            and all(np.array_equal(a[v].values, b[v].values) for v in a.data_vars)
            and all(np.array_equal(a[c].values, b[c].values) for c in a.coords))


# --------------------------------------------------------------------------------------------
# reductions against numpy


@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_reductions_match_numpy_on_an_arm_platform_law_grid(frame: str) -> None:
    m2 = [0.5, 1.0, 2.0]
    omega = [0.0, 0.4, 1.3, -2.0]
    a1 = [0.5, 1.5]
    ds = sweep(ARM, PLATFORM, LAW, T, {"m2": m2, "omega": omega, "A1": a1}, frame=frame,
               chunk_size=5)
    arm = Arm(1.0, 0.8, 1.2, along(m2, 0, 3))
    platform = Platform(along(omega, 1, 3), 0.5, (0.3, -9.81))
    law = Cycloidal(along(a1, 2, 3), 2.0, 2 * math.pi)
    assert_close(ds, reference(arm, platform, law, T, frame))


def test_reductions_match_numpy_for_general_bars_and_platform_parameters() -> None:
    base_arm = Arm(1.0, 0.8, 1.2, 0.9, c1=0.4, c2=0.5, J1=0.1, J2=0.05)
    base_platform = Platform(0.5, 0.2, (0.0, -9.81), omega_dot=0.3)
    grid = {"l1": [0.7, 1.1], "c2": [0.3, 0.6], "J1": [0.02, 0.2], "gravity_y": [-9.81, 3.0],
            "radius": [0.0, 2.0], "omega_dot": [0.0, -0.4], "omega0": [3.0, 7.0]}
    ds = sweep(base_arm, base_platform, LAW, T, grid, chunk_size=17, window=True)
    nd = len(grid)
    g = {k: along(v, i, nd) for i, (k, v) in enumerate(grid.items())}
    arm = Arm(g["l1"], 0.8, 1.2, 0.9, c1=0.4, c2=g["c2"], J1=g["J1"], J2=0.05)
    platform = Platform(0.5, g["radius"], (0.0, g["gravity_y"]), omega_dot=g["omega_dot"])
    law = Cycloidal(1.0, 2.0, g["omega0"])
    assert ds["M1_peak"].dims == tuple(grid)
    assert_close(ds, reference(arm, platform, law, T))


def test_homogeneous_defaults_follow_a_swept_length() -> None:
    # c2 and J2 default to l2/2 and m2 l2^2/12 of each design's own l2
    l2 = [0.5, 1.0, 1.7]
    ds = sweep(ARM, Platform.fixed(), LAW, T, {"l2": l2})
    assert_close(ds, reference(Arm(1.0, np.array(l2), 1.2, 0.9), Platform.fixed(), LAW, T))


def test_station_altitude_rederives_rate_radius_and_field() -> None:
    h = [2e5, 4e5, 3.6e7]
    ds = sweep(ARM, Platform.station(400e3), LAW, T, {"altitude": h, "m1": [1.0, 3.0]})
    ref = reference(Arm(1.0, 0.8, along([1.0, 3.0], 1, 2), 0.9),
                    Platform.station(along(h, 0, 2)), LAW, T)
    assert_close(ds, ref)
    # bitwise: the altitude gives the very rate, radius and field of Platform.station
    arm = Arm(1.0, 0.8, 3.0, 0.9)
    for altitude in h:
        one = sweep(arm, Platform.station(altitude), LAW, T, {})
        for k in ds.data_vars:
            assert ds[k].sel(altitude=altitude, m1=3.0).item() == one[k].item(), k
    assert ds.attrs["platform_kind"] == "station"
    assert ds["altitude"].attrs["units"] == "m"


def test_explicit_joint_states_shared_by_every_design() -> None:
    st = LAW.states(T)
    states = JointStates(st.phi1, st.phi2 + 0.1 * T, st.dphi1, st.dphi2 + 0.1, st.ddphi1,
                         st.ddphi2)
    ds = sweep(ARM, PLATFORM, states, T, {"m2": [0.5, 2.0], "omega": [0.0, 1.0]})
    ref = reference(Arm(1.0, 0.8, 1.2, along([0.5, 2.0], 0, 2)),
                    Platform(along([0.0, 1.0], 1, 2), 0.5, (0.3, -9.81)), states, T)
    assert_close(ds, ref)
    assert ds.attrs["motion"] == "explicit joint states"


def test_empty_grid_is_one_design() -> None:
    ds = sweep(ARM, PLATFORM, LAW, T, {})
    assert ds["M1_peak"].shape == ()
    assert_close(ds, reference(ARM, PLATFORM, LAW, T))


# --------------------------------------------------------------------------------------------
# the labelled result


def test_dataset_dimensions_coordinates_and_attributes() -> None:
    grid = {"omega": [0.0, 1.0, 2.0], "m2": np.array([0.5, 1.5])}
    ds = sweep(ARM, Platform.rotating(1.0), LAW, T, grid, frame="platform")
    assert isinstance(ds, xr.Dataset)
    assert list(ds.data_vars) == list(INVERSE_REDUCTIONS)
    assert ds.sizes == {"omega": 3, "m2": 2}
    for v in ds.data_vars:
        assert ds[v].dims == ("omega", "m2")
        assert ds[v].dtype == np.float64
        assert ds[v].attrs["units"]
    np.testing.assert_array_equal(ds["omega"].values, grid["omega"])
    np.testing.assert_array_equal(ds["m2"].values, grid["m2"])
    assert ds["omega"].attrs["units"] == "rad/s"
    a = ds.attrs
    assert (a["kind"], a["frame"], a["swept"]) == ("inverse", "platform", "omega m2")
    assert (a["l1"], a["l2"], a["m1"], a["A1"], a["A2"]) == (1.0, 0.8, 1.2, 1.0, 2.0)
    assert "omega" not in a and "m2" not in a  # swept: not fixed parameters
    assert (a["t_start"], a["t_stop"], a["t_size"]) == (0.0, 1.0, T.size)
    assert a["rrplane_version"] == rrplane.__version__
    assert a["platform_kind"] == "rotating"


def test_reduce_keeps_the_chosen_variables_only() -> None:
    full = sweep(ARM, PLATFORM, LAW, T, {"m2": [1.0, 2.0]})
    part = sweep(ARM, PLATFORM, LAW, T, {"m2": [1.0, 2.0]}, reduce=["work", "M1_peak"])
    assert list(part.data_vars) == ["work", "M1_peak"]
    for v in part.data_vars:
        assert np.array_equal(part[v].values, full[v].values)


def test_results_do_not_depend_on_chunks_or_threads() -> None:
    grid = {"m2": np.linspace(0.5, 2.0, 7), "omega": np.linspace(-1, 2, 9)}
    runs = [sweep(ARM, PLATFORM, LAW, T, grid, chunk_size=c, threads=th)
            for c, th in ((None, None), (1, 1), (7, 2), (10, 1), (1000, 2))]
    for r in runs[1:]:
        assert identical(runs[0], r)


def test_progress_bar_over_chunks(capsys: pytest.CaptureFixture[str]) -> None:
    sweep(ARM, PLATFORM, LAW, T, {"m2": np.linspace(1, 2, 12)}, chunk_size=4, progress=True)
    err = capsys.readouterr().err
    assert "3/3" in err and "chunk" in err


def test_import_rrplane_stays_light() -> None:
    code = ("import sys, rrplane; heavy = [m for m in ('xarray', 'zarr', 'dask', 'distributed', "
            "'tqdm') if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60)
    assert out.stdout.strip() == "[]"


# --------------------------------------------------------------------------------------------
# bad arguments


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"grid": {"mass": [1.0]}}, "unknown parameter 'mass'"),
        ({"grid": {"m2": []}}, "empty"),
        ({"grid": {"m2": [1.0, np.nan]}}, "finite"),
        ({"grid": {"m2": [1.0, np.inf]}}, "finite"),
        ({"grid": {"m2": [[1.0, 2.0]]}}, "1-D"),
        ({"grid": {"m2": ["a"]}}, "numbers"),
        ({"grid": {"m2": [1.0, -1.0]}}, "m2"),
        ({"grid": {"altitude": [1e5]}}, "station"),
        ({"grid": {"omega0": [0.0]}}, "omega0"),
        ({"grid": ["m2"]}, "mapping"),
        ({"dynamics": "sideways"}, "dynamics"),
        ({"frame": "rotating"}, "frame"),
        ({"reduce": ["M3_peak"]}, "M3_peak"),
        ({"reduce": []}, "at least one"),
        ({"chunk_size": 0}, "chunk_size"),
        ({"chunk_size": 2.5}, "chunk_size"),
        ({"torque": None}, "forward"),
        ({"kind": "forward"}, "needs torque"),
        ({"threads": 0}, "threads"),
    ],
)
def test_bad_arguments_raise_parameter_error(kwargs: dict[str, Any], match: str) -> None:
    args: dict[str, Any] = {"grid": {"m2": [1.0, 2.0]}, **kwargs}
    grid = args.pop("grid")
    with pytest.raises(ParameterError, match=match):
        sweep(ARM, PLATFORM, LAW, T, grid, **args)


@pytest.mark.parametrize("t", [np.array([0.0, np.nan]), np.array([0.0, np.inf]), np.zeros((2, 2)),
                               np.array([])])
def test_bad_times_raise_before_a_store_is_created(t: np.ndarray, tmp_path: Path) -> None:
    with pytest.raises(ParameterError, match="t"):
        sweep(ARM, PLATFORM, LAW, t, {"m2": [1.0]}, store=tmp_path / "s.zarr")
    assert not (tmp_path / "s.zarr").exists()


def test_station_parameters_follow_the_altitude() -> None:
    with pytest.raises(ParameterError, match="altitude"):
        sweep(ARM, Platform.station(400e3), LAW, T, {"omega": [0.1]})
    with pytest.raises(ParameterError, match="below the Earth's surface"):
        sweep(ARM, Platform.station(400e3), LAW, T, {"altitude": [1e5, -1.0]})


def test_fixed_parameters_must_be_single_values() -> None:
    with pytest.raises(ParameterError, match=r"arm.m1 has shape \(2,\)"):
        sweep(Arm(1.0, 1.0, np.array([1.0, 2.0]), 1.0), PLATFORM, LAW, T, {"m2": [1.0]})
    # an array parameter that is swept is replaced by the grid
    ds = sweep(Arm(1.0, 0.8, 1.2, np.array([3.0, 4.0])), PLATFORM, LAW, T, {"m2": [0.9]})
    assert np.array_equal(ds["M1_peak"].values,
                          sweep(ARM, PLATFORM, LAW, T, {"m2": [0.9]})["M1_peak"].values)


# --------------------------------------------------------------------------------------------
# stores: write, reuse, resume, refuse


GRID = {"m2": np.linspace(0.5, 2.0, 6), "omega": np.linspace(0.0, 2.0, 5)}


def test_store_written_then_reused_without_computing(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    store = tmp_path / "s.zarr"
    plain = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=4)
    first = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=4, store=store)
    assert identical(first, plain)
    assert first.attrs == plain.attrs
    counter = CountingChunks(monkeypatch)
    again = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=4, store=str(store))
    assert counter.calls == []
    assert identical(again, plain)
    read = open_sweep(store)
    assert identical(read, plain)
    assert read.attrs["chunks_done"] == "12/12"  # 6 rows of omega in pieces of 3 and 2
    assert read.attrs["frame"] == "inertial"


def test_resume_computes_only_the_missing_chunks(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    store = tmp_path / "s.zarr"
    plain = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=4)
    sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=4, store=store)
    group = zarr.open_group(str(store), mode="r+")
    # chunks of (1, 3) designs: (m2 row, omega 0..2 or 3..4); chunks 2 and 5 lost (never
    # marked done), chunk 6 written with garbage but not marked
    group["_sweep/done"][2] = False
    group["_sweep/done"][5] = False
    group["_sweep/done"][6] = False
    group["M1_peak"][3, 0:3] = -1.0
    # the Dataset would show chunk 6's file: not the one this sweep wrote, so refused
    with pytest.raises(SweepStoreError, match="chunk 6 .* M1_peak/c/3/0 is not the file"):
        open_sweep(store)
    assert open_sweep(store, verify=False).attrs["chunks_done"] == "9/12"
    counter = CountingChunks(monkeypatch)
    resumed = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=4, store=store)
    assert sorted(counter.calls) == [(5, 8), (13, 15), (15, 18)]
    assert identical(resumed, plain)
    assert identical(open_sweep(store), plain)


@pytest.mark.parametrize(
    ("change", "differs"),
    [
        ({"grid": {"m2": np.linspace(0.5, 2.0, 6), "omega": np.linspace(0.0, 2.5, 5)}}, "grid"),
        ({"grid": {"omega": np.linspace(0.0, 2.0, 5), "m2": np.linspace(0.5, 2.0, 6)}}, "grid"),
        ({"t": T[:-1]}, "t"),
        ({"chunk_size": 5}, "chunk_size"),
        ({"frame": "platform"}, "frame"),
        ({"reduce": ["M1_peak"]}, "reduce"),
        ({"arm": Arm(1.0, 0.8, 1.25, 0.9)}, "fixed parameters"),
        ({"platform": Platform(0.7, 0.5, (0.3, -9.8))}, "fixed parameters"),
        ({"motion": Cycloidal(1.0, 2.5, 2 * math.pi)}, "fixed parameters"),
    ],
)
def test_different_arguments_against_a_store_raise(tmp_path: Path, change: dict[str, Any],
                                                   differs: str) -> None:
    store = tmp_path / "s.zarr"
    args: dict[str, Any] = {"arm": ARM, "platform": PLATFORM, "motion": LAW, "t": T,
                            "grid": GRID, "chunk_size": 4}
    sweep(**args, store=store, window=True)
    before = open_sweep(store)
    with pytest.raises(SweepStoreError, match=f"differs in: {differs}"):
        sweep(**{**args, **change}, store=store, window=True)
    assert identical(open_sweep(store), before)  # untouched


def test_a_directory_that_is_not_a_sweep_store_is_refused(tmp_path: Path) -> None:
    other = tmp_path / "notes"
    other.mkdir()
    (other / "README").write_text("mine")
    with pytest.raises(SweepStoreError, match="not an rrplane sweep store"):
        sweep(ARM, PLATFORM, LAW, T, GRID, store=other)
    assert sorted(p.name for p in other.iterdir()) == ["README"]
    plain_zarr = tmp_path / "plain.zarr"
    zarr.open_group(str(plain_zarr), mode="w").create_array("x", shape=(3,), dtype="f8")
    with pytest.raises(SweepStoreError, match="not an rrplane sweep store"):
        sweep(ARM, PLATFORM, LAW, T, GRID, store=plain_zarr)
    empty = tmp_path / "empty"
    empty.mkdir()  # an empty directory is fine
    assert identical(sweep(ARM, PLATFORM, LAW, T, GRID, store=empty),
                     sweep(ARM, PLATFORM, LAW, T, GRID))


def test_zarr_store_object() -> None:
    mem = zarr.storage.MemoryStore()
    a = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=7, store=mem)
    b = sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=7, store=mem)
    assert identical(a, b)
    assert identical(open_sweep(mem), a)
    with pytest.raises(SweepStoreError, match="chunk_size"):
        sweep(ARM, PLATFORM, LAW, T, GRID, chunk_size=8, store=mem)


#: The sweep killed with SIGKILL; run in a subprocess, and here to resume it.
KILLED_SWEEP = textwrap.dedent("""
    import numpy as np
    import rrplane

    def arguments():
        arm = rrplane.Arm(1.0, 0.8, 1.2, 0.9)
        platform = rrplane.Platform(0.3, 0.5, (0.0, -9.81))
        law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
        t = np.linspace(0.0, 1.0, 20000)
        grid = {"m2": np.linspace(0.5, 2.0, 40), "omega": np.linspace(-1.0, 2.0, 50),
                "A2": [1.0, 2.0, 3.0, 4.0]}
        return (arm, platform, law, t, grid), {"chunk_size": 200, "threads": 1}
""")


def _done_count(store: Path) -> int:
    try:
        return int(np.sum(zarr.open_group(str(store), mode="r")["_sweep/done"][:]))
    except Exception:  # noqa: BLE001 - not created yet
        return 0


def _signal_after_chunks(proc: subprocess.Popen[str], store: Path, chunks: int,
                         sig: signal.Signals) -> tuple[str, str]:
    """Send ``sig`` to the sweep running in ``proc`` once ``store`` has ``chunks`` chunks done
    (within 60 s, the process still running); its stdout and stderr. Never leaves it running."""
    try:
        deadline = time.monotonic() + 60
        while _done_count(store) < chunks:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the subprocess made no progress"
            time.sleep(0.01)
        proc.send_signal(sig)
        return proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_sweep_killed_mid_way_resumes_and_matches(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    store = tmp_path / "killed.zarr"
    script = KILLED_SWEEP + textwrap.dedent("""
        import sys
        args, kwargs = arguments()
        rrplane.sweep(*args, store=sys.argv[1], **kwargs)
        print("finished")
    """)
    proc = subprocess.Popen([sys.executable, "-c", script, str(store)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out, _ = _signal_after_chunks(proc, store, 3, signal.SIGKILL)
    assert proc.returncode == -signal.SIGKILL
    assert "finished" not in out
    done = _done_count(store)
    total = 40 * 50 * 4 // 200
    assert 3 <= done < total, (done, total)
    # the killed store opens (or, killed between a chunk's files and their digests, says so
    # and what to do) and shows the chunks done so far
    try:
        partial = open_sweep(store)
    except SweepStoreError as exc:
        assert "was being written when the sweep stopped" in str(exc), exc
        partial = open_sweep(store, verify=False)
    assert partial.attrs["chunks_done"] == f"{done}/{total}"

    namespace: dict[str, Any] = {}
    exec(KILLED_SWEEP, namespace)  # noqa: S102 - our own code, shared with the subprocess
    args, kwargs = namespace["arguments"]()
    kwargs["threads"] = None  # all cores here: the results do not depend on it
    counter = CountingChunks(monkeypatch)
    resumed = sweep(*args, store=store, **kwargs)
    assert len(counter.calls) == total - done
    monkeypatch.undo()
    uninterrupted = sweep(*args, **kwargs)
    assert identical(resumed, uninterrupted)
    assert not np.isnan(resumed["M1_peak"].values).any()
    assert open_sweep(store).attrs["chunks_done"] == f"{total}/{total}"


# --------------------------------------------------------------------------------------------
# dynamics="forward"


def test_forward_feedforward_planned_for_a_fixed_platform_drifts_with_omega() -> None:
    t = np.linspace(0.0, 1.0, 101)
    torque = Feedforward(LAW, platform=Platform.fixed())
    omega = [0.0, 0.2, 1.0]
    ds = sweep(ARM, Platform.fixed(), None, t, {"omega": omega}, dynamics="forward", torque=torque,
               chunk_size=2)
    assert list(ds.data_vars) == list(FORWARD_REDUCTIONS)
    assert ds.attrs["kind"] == "forward" and "frame" not in ds.attrs
    assert "Feedforward planned for the simulated arm on Platform(kind='fixed'" in \
        ds.attrs["torque"]
    # against simulate() and numpy, design by design
    for i, w in enumerate(omega):
        r = simulate(ARM, Platform.rotating(w), torque, t)
        ref = LAW.states(t)
        assert ds["phi1_err_peak"].values[i] == pytest.approx(
            np.max(np.abs(r.phi1 - ref.phi1)), rel=1e-9, abs=1e-15)
        assert ds["phi2_err_peak"].values[i] == pytest.approx(
            np.max(np.abs(r.phi2 - ref.phi2)), rel=1e-9, abs=1e-15)
        for k in ("phi1", "phi2", "dphi1", "dphi2"):
            assert ds[f"{k}_final"].values[i] == pytest.approx(getattr(r, k)[-1], rel=1e-9,
                                                                 abs=1e-12)
    err = ds["phi2_err_peak"].values
    assert err[0] < 1e-8  # planned for what it runs on: it follows the law
    assert err[0] < err[1] < err[2]  # and drifts more the faster the platform turns


def test_forward_sweeps_the_reference_law_and_the_arm() -> None:
    t = np.linspace(0.0, 1.0, 51)
    torque = Tracking(LAW, kp=400.0, kd=40.0, platform=Platform.fixed())
    grid = {"A2": [1.0, 3.0], "m2": [0.9, 1.8]}
    opts = {"method": "rk4", "step": 0.005}
    ds = sweep(ARM, Platform.rotating(0.5), LAW, t, grid, dynamics="forward", torque=torque,
               simulate_options=opts, reduce=["phi2_err_peak", "phi2_final"])
    assert list(ds.data_vars) == ["phi2_err_peak", "phi2_final"]
    assert ds.attrs["simulate_method"] == "rk4"
    for i, a2 in enumerate(grid["A2"]):
        for j, m2 in enumerate(grid["m2"]):
            law = Cycloidal(1.0, a2, 2 * math.pi)
            src = Tracking(law, kp=400.0, kd=40.0, platform=Platform.fixed())
            r = simulate(Arm(1.0, 0.8, 1.2, m2), Platform.rotating(0.5), src, t, **opts)
            assert ds["phi2_err_peak"].values[i, j] == pytest.approx(
                np.max(np.abs(r.phi2 - law.states(t).phi2)), rel=1e-9)
            assert ds["phi2_final"].values[i, j] == pytest.approx(r.phi2[-1], rel=1e-9)


def test_forward_free_motion_and_sampled_torques() -> None:
    t = np.linspace(0.0, 0.5, 26)
    free = sweep(ARM, Platform.fixed(), LAW, t, {"omega": [0.0, 1.0]}, dynamics="forward",
                 torque=None, window=True)
    # at rest on the law's start (phi = 0): a fixed platform leaves the arm at rest
    assert free["phi1_final"].values[0] == 0.0
    assert free["phi1_err_peak"].values[0] == pytest.approx(
        np.max(np.abs(LAW.states(t).phi1)), rel=1e-12)
    plan = inverse_dynamics(ARM, Platform.fixed(), LAW, t)
    sampled = SampledTorque(t, plan.M1, plan.M2, interpolation="cubic")
    ds = sweep(ARM, Platform.fixed(), LAW, t, {"m1": [1.2, 2.4]}, dynamics="forward",
               torque=sampled, window=True)
    assert ds["phi1_err_peak"].values[0] < 1e-3 < ds["phi1_err_peak"].values[1]


def test_forward_bad_arguments() -> None:
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ParameterError, match="differ"):
        sweep(ARM, PLATFORM, Cycloidal(1.0, 3.0, 2 * math.pi), t, {"m2": [1.0]},
              dynamics="forward", torque=Feedforward(LAW))
    with pytest.raises(ParameterError, match="reference"):
        sweep(ARM, PLATFORM, None, t, {"m2": [1.0]}, dynamics="forward", torque=None)
    with pytest.raises(ParameterError, match="unknown option 'tol'"):
        sweep(ARM, PLATFORM, LAW, t, {"m2": [1.0]}, dynamics="forward", torque=None,
              simulate_options={"tol": 1e-3})
    with pytest.raises(ParameterError, match="simulate_options"):
        sweep(ARM, PLATFORM, LAW, t, {"m2": [1.0]}, simulate_options={"rtol": 1e-3})
    with pytest.raises(ParameterError, match="torque"):
        sweep(ARM, PLATFORM, LAW, t, {"m2": [1.0]}, dynamics="forward", torque="feedforward")


# --------------------------------------------------------------------------------------------
# the command line


CONFIG = """
# a small sweep: 3 masses x 4 platform rates
frame = "inertial"
reduce = ["M1_peak", "M2_peak", "work"]
chunk_size = 5

[arm]
l1 = 1.0
l2 = 0.8
m1 = 1.2

[platform]
kind = "general"
radius = 0.5
gravity = [0.3, -9.81]

[motion]
A1 = 1.0
A2 = 2.0

[t]
count = 151

[grid]
m2 = [0.5, 1.0, 2.0]
omega = { start = 0.0, stop = 1.5, num = 4 }
"""


def run_cli(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = rrplane_main(["sweep", *argv])
    return code, out.getvalue(), err.getvalue()


def test_cli_sweep_writes_the_store_and_prints_a_summary(tmp_path: Path) -> None:
    config = tmp_path / "small.toml"
    config.write_text(CONFIG)
    store = tmp_path / "results.zarr"
    code, out, err = run_cli([str(config), "--out", str(store)])
    assert code == 0, err
    assert "chunk" in err  # the progress bar is on by default
    t = np.linspace(0.0, 1.0, 151)
    want = sweep(ARM, Platform(0.0, 0.5, (0.3, -9.81)), LAW, t,
                 {"m2": [0.5, 1.0, 2.0], "omega": np.linspace(0.0, 1.5, 4)},
                 reduce=["M1_peak", "M2_peak", "work"], chunk_size=5)
    got = open_sweep(store)
    assert identical(got, want)
    assert "12 designs (m2 3 x omega 4), 151 samples" in out
    lines = out.splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("variable"))
    rows = {line.split()[0]: line.split() for line in lines[header + 1:]}
    assert list(rows) == ["M1_peak", "M2_peak", "work"]
    for name, row in rows.items():
        assert float(row[-2]) == pytest.approx(float(want[name].min()), rel=1e-5)
        assert float(row[-1]) == pytest.approx(float(want[name].max()), rel=1e-5)
    # run again: resumed (nothing to do), same summary; --no-progress silences the bar
    code, out2, err2 = run_cli([str(config), "--out", str(store), "--no-progress"])
    assert code == 0 and err2 == "" and out2 == out


def test_cli_forward_config(tmp_path: Path) -> None:
    config = tmp_path / "forward.toml"
    config.write_text(textwrap.dedent("""
        dynamics = "forward"
        [platform]
        kind = "rotating"
        [t]
        stop = 0.5
        count = 21
        window = true
        [grid]
        omega = [0.0, 1.0]
        [forward]
        torque = "feedforward"
        method = "rk4"
        [forward.plan_platform]
        kind = "fixed"
    """))
    store = tmp_path / "f.zarr"
    code, out, err = run_cli([str(config), "--out", str(store), "--no-progress"])
    assert code == 0, err
    t = np.linspace(0.0, 0.5, 21)
    want = sweep(Arm(1.0, 1.0, 1.0, 1.0), Platform.rotating(1.0), LAW, t, {"omega": [0.0, 1.0]},
                 dynamics="forward", torque=Feedforward(LAW, platform=Platform.fixed()),
                 simulate_options={"method": "rk4"}, window=True)
    assert identical(open_sweep(store), want)
    assert "phi1_err_peak" in out and "forward dynamics" in out


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("[grid]\nmass = [1.0]\n", "unknown parameter 'mass'"),
        ("[grid]\nm2 = []\n", "empty list"),
        ("[grid]\nm2 = {start = 1.0, stop = 2.0}\n", "missing num"),
        ("[arm]\nl3 = 1.0\n", "unknown key 'l3'"),
        ("[platform]\nkind = \"fixed\"\nomega = 1.0\n", "does not apply"),
        ("dynamics = \"inverse\"\n[forward]\ntorque = \"none\"\n", "only for dynamics"),
        ("reduce = [\"M9\"]\n", "M9"),
        ("[t]\nstart = 1.0\nstop = 0.5\n", "greater than"),
        ("[grid]\nm2 = [1.0, -2.0]\n", "m2"),
        ("frame = \n", "not valid TOML"),
    ],
)
def test_cli_config_errors_are_one_line(tmp_path: Path, text: str, match: str) -> None:
    config = tmp_path / "bad.toml"
    config.write_text(text)
    code, out, err = run_cli([str(config), "--out", str(tmp_path / "x.zarr"), "--no-progress"])
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("rrplane sweep: error:"), err
    assert match in err
    assert not (tmp_path / "x.zarr").exists()


def test_cli_interrupted_with_ctrl_c_resumes(tmp_path: Path) -> None:
    config = tmp_path / "long.toml"
    config.write_text(textwrap.dedent("""
        chunk_size = 500
        threads = 1
        [t]
        count = 20000
        [grid]
        m2 = { start = 0.5, stop = 2.0, num = 50 }
        omega = { start = 0.0, stop = 2.0, num = 200 }
    """))
    store = tmp_path / "long.zarr"
    proc = subprocess.Popen([sys.executable, "-m", "rrplane", "sweep", str(config), "--out",
                             str(store), "--no-progress"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=interruptible)
    out, err = _signal_after_chunks(proc, store, 2, signal.SIGINT)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "run the same command again to resume" in err
    done = _done_count(store)
    assert 2 <= done < 20
    code, out, err = run_cli([str(config), "--out", str(store), "--no-progress"])
    assert code == 0, err
    want = sweep(Arm(1.0, 1.0, 1.0, 1.0), Platform.fixed(), LAW, np.linspace(0.0, 1.0, 20000),
                 {"m2": np.linspace(0.5, 2.0, 50), "omega": np.linspace(0.0, 2.0, 200)})
    assert identical(open_sweep(store), want)


def test_cli_store_of_another_sweep_is_an_error(tmp_path: Path) -> None:
    config = tmp_path / "small.toml"
    config.write_text(CONFIG)
    store = tmp_path / "results.zarr"
    assert run_cli([str(config), "--out", str(store), "--no-progress"])[0] == 0
    config.write_text(CONFIG.replace("count = 151", "count = 152"))
    code, _, err = run_cli([str(config), "--out", str(store), "--no-progress"])
    assert code == 2 and "differs in: t" in err


def test_rrplane_command_line_has_the_sweep_subcommand(tmp_path: Path) -> None:
    """``rrplane sweep`` itself (rrplane.cli registers sweep_cli.add_parser)."""
    from rrplane import cli

    config = tmp_path / "small.toml"
    config.write_text(CONFIG)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(["sweep", str(config), "--out", str(tmp_path / "r.zarr"),
                         "--no-progress"])
    assert code == 0, err.getvalue()
    assert "M1_peak" in out.getvalue()


def test_a_chunk_error_names_its_designs_and_keeps_the_core_error_fields() -> None:
    """An error inside a chunk is re-raised with the chunk's designs in the message and the
    core's fields (index, t, reason) unchanged. Reference: the core's own error."""
    law, t = Cycloidal(1.0, 2.0, 2 * np.pi), np.linspace(0, 1, 11)
    with pytest.raises(rrplane.IntegrationError) as info:
        sweep(Arm(1.0, 1.0, 1.0, 1.0), Platform.rotating(1.0), law, t,
              {"omega": [1.0, 1e200]}, dynamics="forward", torque=None, chunk_size=1)
    e = info.value
    assert str(e).startswith("designs 1..1 of the sweep: ")
    assert (e.index, e.t) == (0, 0.0) and "omega = 1e200" in e.reason
