"""A reduction named for a move covers the move (docs/sweep.md, "Times").

The trap: a sweep over ``duration`` (or a Cycloidal's ``omega0``) evaluated every design over
the same ``t``, so a design whose move outlasted ``t`` was reduced over part of its move,
silently. Now an explicit ``t`` that ends before (or starts after) a design's move is refused
with the designs named, unless ``window=True``; ``t=None`` samples each design over its own
move. Every expected value here is an independent single call (``inverse_dynamics``,
``simulate``) over the times the design should have, reduced with numpy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from cli_runner import run

import rrplane
from rrplane import Arm, Cycloidal, Platform, PointToPoint
from rrplane.model.spline import rest_to_rest

ARM = Arm(1.0, 0.8, 1.2, 0.9)
ROT = Platform.rotating(0.7)


def _peak_rms(m: np.ndarray, t: np.ndarray) -> tuple[float, float]:
    w = np.full(t.size, t[1] - t[0])
    w[[0, -1]] /= 2
    return float(np.max(np.abs(m))), float(np.sqrt(np.sum(w * m * m) / (t[-1] - t[0])))


def test_a_t_shorter_than_a_move_is_refused_with_the_designs_named() -> None:
    law = PointToPoint(1.0, -0.8, 1.0)
    t = np.linspace(0.0, 1.0, 101)
    with pytest.raises(rrplane.ParameterError, match=r"duration = 2, 3 end") as info:
        rrplane.sweep(ARM, ROT, law, t, {"duration": [0.5, 1.0, 2.0, 3.0]})
    assert info.value.name == "t" and "window=True" in str(info.value)
    with pytest.raises(rrplane.ParameterError, match=r"omega0 = 3"):
        rrplane.sweep(ARM, ROT, Cycloidal(1.0, 0.5, 2 * np.pi), t, {"omega0": [3.0, 7.0]})
    with pytest.raises(rrplane.ParameterError, match="starts at 0.1 s"):
        rrplane.sweep(ARM, ROT, law, np.linspace(0.1, 3.0, 11), {"m2": [1.0]})
    # a move that is not swept is checked too (the base law's own duration)
    with pytest.raises(rrplane.ParameterError, match="duration = 2 end"):
        rrplane.sweep(ARM, ROT, PointToPoint(1.0, -0.8, 2.0), t, {"m2": [1.0, 2.0]})
    # covering every move is fine, and so is a window asked for
    rrplane.sweep(ARM, ROT, law, np.linspace(0.0, 3.0, 31), {"duration": [1.0, 3.0]})
    rrplane.sweep(ARM, ROT, law, t, {"duration": [1.0, 3.0]}, window=True)
    # explicit joint states have no move to cover
    states = law.states(t)
    rrplane.sweep(ARM, ROT, states, t, {"m2": [1.0, 2.0]})


# two rest-to-rest profiles of 5 knot intervals (free interior values from a seeded Generator)
_COEF1, _COEF2 = (rest_to_rest(np.random.default_rng(s).normal(0.5, 0.4, 4), 5, False)
                  for s in (3, 4))
#: A law of each kind, by the value of the parameter that sets its move's end.
LAWS = {
    "point_to_point": ("duration", [0.5, 1.3, 2.0],
                       lambda v: PointToPoint(1.0, -0.8, v, profile="cycloidal")),
    "cycloidal": ("omega0", [2.0, 5.0, 9.0], lambda v: Cycloidal(1.0, -0.6, v)),
    "spline": ("duration", [0.8, 1.6],
               lambda v: rrplane.SplineLaw(0.7, -0.5, v, _COEF1, _COEF2)),
}


@pytest.mark.parametrize("kind", sorted(LAWS))
@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_t_none_samples_each_design_over_its_own_move(kind: str, frame: str) -> None:
    name, values, make = LAWS[kind]
    law = make(values[0])
    grid = {name: values, "m2": [0.6, 1.4]}
    ds = rrplane.sweep(ARM, ROT, law, None, grid, samples=301, frame=frame)
    assert ds["t_stop"].attrs["units"] == "s"
    for i, v in enumerate(values):
        one = make(v)
        end = float(one.period)
        t = np.linspace(0.0, end, 301)
        for j, m2 in enumerate(grid["m2"]):
            arm = Arm(1.0, 0.8, 1.2, m2)
            r = rrplane.inverse_dynamics(arm, ROT, one, t, frame=frame)
            peak, rms = _peak_rms(r.M1, t)
            assert float(ds["t_stop"].values[i, j]) == end
            assert float(ds["M1_peak"].values[i, j]) == pytest.approx(peak, rel=1e-13)
            assert float(ds["M1_rms"].values[i, j]) == pytest.approx(rms, rel=1e-12)
    # the same bits whatever the chunking (each chunk groups its designs by their times)
    small = rrplane.sweep(ARM, ROT, law, None, grid, samples=301, frame=frame, chunk_size=1)
    for k in ds.data_vars:
        np.testing.assert_array_equal(ds[k].values, small[k].values)


def test_the_users_case_a_longer_move_is_no_longer_cut_short() -> None:
    """A duration sweep at the base move's t: the 2 s move's RMS was that of its first half.
    Its own move's RMS differs, and is what t=None reports."""
    law = PointToPoint(1.2, -0.8, 1.0)
    plat = Platform(0.5, 0.4, (0.0, -9.81))
    cut = rrplane.sweep(ARM, plat, law, np.linspace(0, 1, 201), {"duration": [2.0]},
                        window=True)
    own = rrplane.sweep(ARM, plat, law, None, {"duration": [2.0]}, samples=201)
    t = np.linspace(0.0, 2.0, 201)
    whole = rrplane.inverse_dynamics(ARM, plat, PointToPoint(1.2, -0.8, 2.0), t)
    assert float(own["M1_rms"][0]) == pytest.approx(_peak_rms(whole.M1, t)[1], rel=1e-12)
    window = np.linspace(0, 1, 201)  # what the cut sweep reduced: the move's first half
    first = rrplane.inverse_dynamics(ARM, plat, PointToPoint(1.2, -0.8, 2.0), window)
    assert float(cut["M1_rms"][0]) == pytest.approx(_peak_rms(first.M1, window)[1], rel=1e-12)
    assert abs(float(own["M1_rms"][0]) / float(cut["M1_rms"][0]) - 1) > 0.05


def test_forward_sweeps_follow_the_same_rule() -> None:
    law = PointToPoint(0.6, -0.4, 1.0)
    source = rrplane.Feedforward(law, platform=Platform.fixed())
    with pytest.raises(rrplane.ParameterError, match="duration = 1.5 end"):
        rrplane.sweep(ARM, ROT, None, np.linspace(0, 1, 41), {"duration": [0.8, 1.5]},
                      dynamics="forward", torque=source, simulate_options={"method": "rk4"})
    ds = rrplane.sweep(ARM, ROT, None, None, {"duration": [0.8, 1.5]}, samples=81,
                       dynamics="forward", torque=source, simulate_options={"method": "rk4"})
    for i, d in enumerate((0.8, 1.5)):
        one = PointToPoint(0.6, -0.4, d)
        t = np.linspace(0.0, d, 81)
        ref = one.states(t)
        sim = rrplane.simulate(ARM, ROT, rrplane.Feedforward(one, platform=Platform.fixed()),
                               t, method="rk4", q0=(ref.phi1[0], ref.phi2[0]),
                               dq0=(ref.dphi1[0], ref.dphi2[0]))
        assert float(ds["phi1_err_peak"][i]) == float(np.max(np.abs(sim.phi1 - ref.phi1)))
        assert float(ds["t_stop"][i]) == d


def test_refusals_name_the_parameter() -> None:
    law = PointToPoint(1.0, -0.8, 1.0)
    cases = [
        (dict(t=np.linspace(0, 1, 5), samples=11), "samples"),
        (dict(t=None, window=True), "window"),
        (dict(t=None, samples=1), "samples"),
        (dict(t=None, samples=2.5), "samples"),
        (dict(t=None, samples=10**12), "samples"),
        (dict(t=None, wrt=["duration"]), "wrt"),
        # fixed too: the one t still stretches with it (the core's gradient would not)
        (dict(t=None, wrt=["duration"], grid={"m2": [1.0, 2.0]}), "wrt"),
        (dict(t=np.linspace(0, 1, 5), window="yes"), "window"),
    ]
    for kw, name in cases:
        t = kw.pop("t")
        grid = kw.pop("grid", {"duration": [1.0, 2.0]})
        with pytest.raises(rrplane.ParameterError) as info:
            rrplane.sweep(ARM, ROT, law, t, grid, **kw)
        assert info.value.name == name or str(info.value).startswith(name), (kw, info.value)
    with pytest.raises(rrplane.ParameterError, match="joint states need their times"):
        rrplane.sweep(ARM, ROT, law.states(np.linspace(0, 1, 5)), None, {"m2": [1.0]})
    # a gradient with respect to another parameter is fine with per-design times
    ds = rrplane.sweep(ARM, ROT, law, None, {"duration": [1.0, 2.0]}, samples=51, wrt=["m2"],
                       reduce=["M1_rms"])
    assert "dM1_rms_dm2" in ds and "t_stop" in ds


def test_store_and_resume_with_per_design_times(tmp_path: Path) -> None:
    law = PointToPoint(1.0, -0.8, 1.0)
    grid = {"duration": [0.5, 1.0, 2.0], "m2": [1.0, 2.0]}
    ds = rrplane.sweep(ARM, ROT, law, None, grid, samples=51, store=tmp_path / "s.zarr",
                       chunk_size=2)
    back = rrplane.open_sweep(tmp_path / "s.zarr")
    for k in ds.data_vars:
        np.testing.assert_array_equal(back[k].values, ds[k].values)
    assert back.attrs["t_size"] == 51 and "per design" in back.attrs["times"]
    # the same call resumes; other samples are another sweep
    rrplane.sweep(ARM, ROT, law, None, grid, samples=51, store=tmp_path / "s.zarr",
                  chunk_size=2)
    with pytest.raises(rrplane.SweepStoreError):
        rrplane.sweep(ARM, ROT, law, None, grid, samples=52, store=tmp_path / "s.zarr",
                      chunk_size=2)


def test_toml_and_cli(tmp_path: Path) -> None:
    from rrplane.grid.config import parse_config

    base = {"motion": {"A1": 1.0, "A2": -0.8, "duration": 1.0},
            "platform": {"kind": "rotating", "omega": 0.7}}
    swept = parse_config({**base, "grid": {"duration": [1.0, 2.0]}, "t": {"count": 51}})
    assert swept.t is None and swept.samples == 51
    fixed = parse_config({**base, "grid": {"m2": [1.0, 2.0]}, "t": {"count": 51}})
    assert fixed.t is not None and fixed.t[-1] == 1.0  # one move: its own t, as before
    with pytest.raises(rrplane.ParameterError, match="duration = 2 end"):
        parse_config({**base, "grid": {"duration": [1.0, 2.0]},
                      "t": {"stop": 1.0}}).run()
    win = parse_config({**base, "grid": {"duration": [1.0, 2.0]},
                        "t": {"stop": 1.0, "window": True, "count": 51}})
    direct = rrplane.sweep(win.arm, win.platform, win.motion, np.linspace(0, 1, 51),
                           {"duration": [1.0, 2.0]}, window=True)
    np.testing.assert_array_equal(win.run()["M1_peak"].values, direct["M1_peak"].values)
    with pytest.raises(rrplane.ConfigError, match="need a stop"):
        parse_config({**base, "t": {"window": True}})
    with pytest.raises(rrplane.ConfigError, match="window"):
        parse_config({**base, "t": {"stop": 1.0, "window": "yes"}})
    path = tmp_path / "s.toml"
    path.write_text('[motion]\nA1 = 1.0\nA2 = -0.8\nduration = 1.0\n[t]\ncount = 41\n'
                    '[grid]\nduration = [1.0, 2.0]\n')
    code, out, err = run(["sweep", str(path), "--out", str(tmp_path / "c.zarr"),
                          "--no-progress"])
    assert code == 0, err
    assert "41 samples over each design's move" in out
    cli = rrplane.open_sweep(tmp_path / "c.zarr")
    np.testing.assert_array_equal(cli["t_stop"].values, [1.0, 2.0])
