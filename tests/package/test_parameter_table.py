"""The parameter table reaches everywhere: constructors, the sweep grid, TOML, the CLI, docs.

Reference: these tests use rrplane's single-design calls (``inverse_dynamics``, ``simulate``)
as the reference for the sweep path, with the reductions recomputed in numpy
(tests/oracles/reductions.py); the physics itself is checked against the independent oracles
in tests/oracles (SymPy, Pinocchio, mpmath).
"""

from __future__ import annotations

import inspect
from pathlib import Path

import numpy as np
import pytest

import rrplane
from oracles.reductions import reductions, trapezoid
from rrplane import grid as sweeps
from rrplane import parameters
from rrplane.cli import arm_from_args, build_parser, law_from_args, platform_from_args
from rrplane.grid.config import parse_config
from rrplane.model import build
from rrplane.parameters import BY_NAME, PARAMETERS, PLATFORM_KINDS

ROOT = Path(__file__).resolve().parents[2]

#: Constructor arguments that are spelled differently from the table (the constructor's own
#: keyword: the table's name). Everything else must be a table name.
ALIASES = {
    ("spin_up", "omega_final"): "omega",
    ("spin_up", "duration"): "spin_duration",
    ("station", "gravity"): "field",
    ("Platform", "kind"): None,  # the platform's label, not a parameter
}


#: Keywords that take objects of a class whose own constructor is checked here (every number of
#: theirs is a table row): the Arm's drives are a pair of rrplane.Drive.
OBJECTS = {("Arm", "drives"): "Drive"}


def _constructors() -> list[tuple[str, object]]:
    p = rrplane.Platform
    return [("Arm", rrplane.Arm), ("Platform", p), ("rotating", p.rotating),
            ("spin_up", p.spin_up), ("station", p.station), ("free", p.free),
            ("Cycloidal", rrplane.Cycloidal), ("PointToPoint", rrplane.PointToPoint),
            ("Tracking", rrplane.Tracking), ("Drive", rrplane.Drive)]


@pytest.mark.parametrize("owner, ctor", _constructors(), ids=[c[0] for c in _constructors()])
def test_every_constructor_parameter_is_in_the_table(owner: str, ctor: object) -> None:
    for name in inspect.signature(ctor).parameters:  # type: ignore[arg-type]
        if name in ("self", "motion", "arm", "platform", "feedforward"):
            continue
        if name in parameters.RENAMED:  # a deprecated spelling (tests/package/test_renamed.py)
            continue
        if (owner, name) in OBJECTS:  # checked through that class's constructor
            assert OBJECTS[owner, name] in [c[0] for c in _constructors()]
            continue
        if owner == "Drive":  # a drive's keyword is the rows of both joints, gear1 and gear2
            for joint in (1, 2):
                row = BY_NAME.get(f"{name}{joint}")
                assert row is not None and row.owner == "drive", (
                    f"Drive({name}=...) has no row {name}{joint} in the parameter table")
            continue
        name = ALIASES.get((owner, name), name)
        if name is None or name == "field":
            continue
        known = set(BY_NAME) | {p.vector for p in PARAMETERS if p.vector}
        assert name in known, f"{owner}({name}=...) is not in rrplane.parameters.PARAMETERS"


def test_terms_table_matches_the_core() -> None:
    assert tuple(t.name for t in parameters.TERMS) == rrplane.TERM_NAMES


def test_docs_parameter_reference_is_generated_from_the_table() -> None:
    text = (ROOT / "docs" / "parameters.md").read_text()
    assert text == parameters.markdown_table(), (
        "docs/parameters.md is stale: regenerate it as its first line says")


def test_grid_names_are_the_sweepable_parameters_with_units() -> None:
    sweepable = {p.name for p in PARAMETERS if p.sweepable}
    assert set(sweeps.GRID_NAMES) == sweepable
    for name in sweeps.GRID_NAMES:
        assert sweeps.COORD_UNITS[name] == BY_NAME[name].unit


# --------------------------------------------------------------------------------------------
# TOML and CLI: every parameter, on every kind it applies to

VALUE = {"l1": 1.3, "l2": 0.7, "m1": 2.5, "m2": 0.4, "c1": 0.6, "c2": 0.3, "J1": 0.2, "J2": 0.05,
         "payload": 0.8, "omega": 0.9, "omega_dot": 0.05, "radius": 2.0, "gravity_x": 1.5,
         "gravity_y": -9.81, "spin_duration": 3.0, "central_mu": 1e12, "altitude": 5e5,
         "mu": 3.9e14, "earth_radius": 6.4e6, "A1": 0.7, "A2": -1.2, "omega0": 3.0,
         "phi10": 0.4, "phi20": -0.3, "duration": 1.7, "profile": "poly345",
         "accel_fraction": 0.25, "kp": 50.0, "kd": 10.0, "inertia": 4.5,
         "gear1": 80.0, "gear2": 50.0, "rotor_inertia1": 2e-4, "rotor_inertia2": 1e-4,
         "viscous1": 1e-3, "viscous2": 2e-3, "coulomb1": 0.01, "coulomb2": 0.02,
         "efficiency1": 0.9, "efficiency2": 0.85, "torque_max1": 3.0, "torque_max2": 1.5,
         "speed_max1": 400.0, "speed_max2": 500.0, "torque_rms_max1": 1.2,
         "torque_rms_max2": 0.7}


def _platform_cases() -> list[tuple[str, str]]:
    return [(kind, name) for name in parameters.names("platform") for kind in BY_NAME[name].kinds]


def _expected_platform(kind: str, values: dict[str, float]) -> rrplane.Platform:
    """The platform the API builds for these values (the reference for TOML and the CLI)."""
    v = dict(values)
    if kind == "rotating":
        return rrplane.Platform.rotating(v.get("omega", 1.0))
    if kind == "spin-up":
        return rrplane.Platform.spin_up(v["omega"], v["spin_duration"], radius=v.get("radius", 0.0),
                                        gravity=(v.get("gravity_x", 0.0), v.get("gravity_y", 0.0)),
                                        inertia=v.get("inertia", 0.0))
    if kind == "station":
        if "radius" in v:
            return rrplane.Platform.station(radius=7e6, mu=v.get("mu", rrplane.MU_EARTH),
                                            earth_radius=v.get("earth_radius",
                                                               rrplane.EARTH_RADIUS))
        return rrplane.Platform.station(v.get("altitude", 400e3), mu=v.get("mu", rrplane.MU_EARTH),
                                        earth_radius=v.get("earth_radius", rrplane.EARTH_RADIUS))
    if kind == "free":
        return rrplane.Platform.free(v["inertia"], v.get("omega", 0.0), v.get("radius", 0.0),
                                     (v.get("gravity_x", 0.0), v.get("gravity_y", 0.0)))
    return rrplane.Platform(v.get("omega", 0.0), v.get("radius", 0.0),
                            (v.get("gravity_x", 0.0), v.get("gravity_y", 0.0)),
                            omega_dot=v.get("omega_dot", 0.0),
                            spin_duration=v.get("spin_duration", 0.0),
                            central_mu=v.get("central_mu", 0.0),
                            inertia=v.get("inertia", 0.0))


def _case_values(kind: str, name: str) -> dict[str, float]:
    values = {name: VALUE[name]}
    if kind == "spin-up":
        values.setdefault("omega", VALUE["omega"])
        values.setdefault("spin_duration", VALUE["spin_duration"])
    if name == "central_mu":
        values["radius"] = 7e6
    if kind == "station" and name == "radius":
        values["radius"] = 7e6
    if kind == "free":
        values.setdefault("inertia", VALUE["inertia"])
    return values


def _same_platform(a: rrplane.Platform, b: rrplane.Platform) -> None:
    for (k, x), y in zip(a.params().items(), b.params().values()):
        assert float(np.asarray(x)) == pytest.approx(float(np.asarray(y)), rel=1e-15), k


@pytest.mark.parametrize("kind, name", _platform_cases())
def test_toml_reaches_every_platform_parameter(kind: str, name: str) -> None:
    values = _case_values(kind, name)
    table: dict[str, object] = {"kind": kind}
    for k, v in values.items():
        row = BY_NAME[k]
        if row.vector:
            g = list(table.get(row.vector, [0.0, 0.0]))  # type: ignore[arg-type]
            g[row.component] = v
            table[row.vector] = g
        else:
            table[k] = v
    cfg = parse_config({"platform": table}, "test")
    _same_platform(cfg.platform, _expected_platform(kind, values))


@pytest.mark.parametrize("kind, name", _platform_cases())
def test_cli_reaches_every_platform_parameter(kind: str, name: str) -> None:
    values = _case_values(kind, name)
    argv = ["torques", "--platform", kind, "--out", "x.csv"]
    gravity = [0.0, 0.0]
    for k, v in values.items():
        row = BY_NAME[k]
        if row.vector:
            gravity[row.component] = v
        else:
            argv += [row.option, repr(v)]
    if any(BY_NAME[k].vector for k in values):
        argv += ["--gravity", *map(repr, gravity)]
    args = build_parser().parse_args(argv)
    _same_platform(platform_from_args(args), _expected_platform(kind, values))


@pytest.mark.parametrize("name", parameters.names("arm") + parameters.names("motion"))
def test_toml_and_cli_reach_every_arm_and_law_parameter(name: str) -> None:
    owner = BY_NAME[name].owner
    cfg = parse_config({owner: {name: VALUE[name]}}, "test")
    text = VALUE[name] if isinstance(VALUE[name], str) else repr(VALUE[name])
    args = build_parser().parse_args(["torques", BY_NAME[name].option, text, "--out", "x.csv"])
    obj = arm_from_args(args) if owner == "arm" else law_from_args(args)
    for got in (getattr(cfg, owner), obj):
        if isinstance(VALUE[name], str):  # a name (profile): the law is a point-to-point move
            assert isinstance(got, rrplane.PointToPoint) and got.profile == VALUE[name]
        else:
            assert float(np.asarray(getattr(got, name))) == VALUE[name]
        # duration, profile and accel_fraction make a point-to-point move, the rest keep the
        # paper's law
        want = (rrplane.PointToPoint if name in parameters.POINT_TO_POINT_ONLY
                else rrplane.Cycloidal)
        assert owner == "arm" or isinstance(got, want)


@pytest.mark.parametrize("name", parameters.names("drive"))
def test_toml_and_cli_reach_every_drive_parameter(name: str) -> None:
    cfg = parse_config({"drives": {name: VALUE[name]}}, "test")
    args = build_parser().parse_args(["torques", BY_NAME[name].option, repr(VALUE[name]),
                                      "--out", "x.csv"])
    field, joint = name[:-1], int(name[-1])
    for arm in (cfg.arm, arm_from_args(args)):
        assert arm.drives is not None
        d = arm.drives[joint - 1]
        assert float(np.asarray(getattr(d, field))) == VALUE[name]
        # every other number of both drives is the table's default
        for other in parameters.names("drive"):
            if other != name:
                got = float(np.asarray(getattr(arm.drives[int(other[-1]) - 1], other[:-1])))
                assert got == BY_NAME[other].default, other
    # no drive option: no drive trains
    assert arm_from_args(build_parser().parse_args(["torques", "--out", "x.csv"])).drives is None


def test_station_field_reaches_toml_and_cli() -> None:
    cfg = parse_config({"platform": {"kind": "station", "field": "central"}}, "test")
    args = build_parser().parse_args(["torques", "--platform", "station", "--field", "central",
                                      "--out", "x.csv"])
    want = rrplane.Platform.station(400e3, field="central")
    _same_platform(cfg.platform, want)
    _same_platform(platform_from_args(args), want)


def test_tracking_gains_reach_toml_and_cli() -> None:
    cfg = parse_config({"kind": "forward", "forward": {"torque": "tracking", "kp": VALUE["kp"],
                                                       "kd": VALUE["kd"]}}, "test")
    assert float(cfg.torque.kp) == VALUE["kp"] and float(cfg.torque.kd) == VALUE["kd"]
    args = build_parser().parse_args(["simulate", "--torque", "tracking", "--kp", "50",
                                      "--kd", "10", "--out", "x.csv"])
    assert (args.kp, args.kd) == (50.0, 10.0)


def test_a_parameter_that_does_not_apply_is_refused_everywhere() -> None:
    with pytest.raises(rrplane.ParameterError, match="spin_duration"):
        parse_config({"platform": {"kind": "rotating", "spin_duration": 2.0}}, "test")
    from rrplane.cli import UsageError
    args = build_parser().parse_args(["torques", "--platform", "rotating", "--spin-duration", "2",
                                      "--out", "x.csv"])
    with pytest.raises(UsageError, match="--spin-duration"):
        platform_from_args(args)


# --------------------------------------------------------------------------------------------
# a sweep over each sweepable name equals a loop of single calls

GENERAL = dict(omega=0.7, radius=0.3, gravity=(0.5, -9.81), omega_dot=0.1)
SWEEP_VALUES = {
    "l1": [0.5, 1.0, 1.5], "l2": [0.6, 1.0, 1.4], "m1": [0.5, 1.0, 3.0], "m2": [0.2, 1.0, 2.0],
    "c1": [0.2, 0.5, 0.8], "c2": [0.1, 0.5, 0.9], "J1": [0.01, 0.1, 0.3],
    "J2": [0.02, 0.08, 0.2], "payload": [0.0, 0.5, 2.0], "omega": [0.0, 0.5, 2.0],
    "omega_dot": [-0.2, 0.0, 0.3], "radius": [0.0, 1.0, 5.0], "gravity_x": [-9.81, 0.0, 2.0],
    "gravity_y": [-9.81, 0.0, 2.0], "spin_duration": [0.0, 0.5, 2.0],
    "central_mu": [0.0, 1e14, 3.986e14], "altitude": [3e5, 4e5, 1e6], "inertia": [0.0, 1.0, 5.0],
    "A1": [-1.0, 0.5, 1.0], "A2": [-2.0, 0.3, 2.0], "omega0": [np.pi, 2 * np.pi, 4 * np.pi],
    "phi10": [-1.0, 0.0, 2.0], "phi20": [-2.5, 0.3, 1.0], "duration": [0.5, 1.0, 2.0],
    "profile": ["modified_sine", "trapezoidal", "harmonic"], "accel_fraction": [0.1, 0.3, 0.5],
    "gear1": [10.0, 30.0, 100.0], "gear2": [5.0, 20.0, 60.0],
    "rotor_inertia1": [0.0, 1e-4, 1e-3], "rotor_inertia2": [0.0, 5e-5, 5e-4],
    "viscous1": [0.0, 1e-3, 1e-2], "viscous2": [0.0, 2e-3, 2e-2],
    "coulomb1": [0.0, 0.01, 0.05], "coulomb2": [0.0, 0.02, 0.04],
    "efficiency1": [0.5, 0.8, 1.0], "efficiency2": [0.6, 0.9, 1.0],
    "torque_max1": [0.5, 1.0, np.inf], "torque_max2": [0.2, 0.5, 2.0],
    "speed_max1": [50.0, 100.0, 300.0], "speed_max2": [60.0, 200.0, np.inf],
    "torque_rms_max1": [0.2, 0.6, 1.0], "torque_rms_max2": [0.1, 0.3, np.inf],
}
#: The drives of the sweeps over a drive parameter (the swept one replaced).
DRIVES = dict(gear1=40.0, gear2=25.0, rotor_inertia1=2e-4, rotor_inertia2=1e-4, viscous1=1e-3,
              viscous2=2e-3, coulomb1=0.01, coulomb2=0.02, efficiency1=0.9, efficiency2=0.85,
              torque_max1=1.0, torque_max2=0.5, speed_max1=200.0, speed_max2=250.0,
              torque_rms_max1=0.5, torque_rms_max2=0.3)
ARM = dict(l1=1.0, l2=1.0, m1=1.0, m2=1.0)
LAW = dict(A1=1.0, A2=2.0, omega0=2 * np.pi)
#: The point-to-point move of the sweeps over its own parameters.
MOVE = dict(A1=1.0, A2=2.0, duration=0.8, profile="poly4567")


def _design(name: str, value: float | str
            ) -> tuple[rrplane.Arm, rrplane.Platform, rrplane.Cycloidal | rrplane.PointToPoint]:
    move = name in parameters.POINT_TO_POINT_ONLY
    arm, law = dict(ARM), dict(MOVE if move else LAW)
    if name in ("phi10", "phi20"):
        law[name] = value
    if name in arm or name in parameters.names("arm"):
        arm[name] = value
    if name in law:
        law[name] = value
    if name == "altitude":
        platform = rrplane.Platform.station(value)
    elif name == "central_mu":
        platform = rrplane.Platform(1e-3, 7e6, central_mu=value)
    else:
        g = dict(GENERAL)
        if name in ("gravity_x", "gravity_y"):
            gx, gy = g["gravity"]  # type: ignore[misc]
            g["gravity"] = (value, gy) if name == "gravity_x" else (gx, value)
        elif name in ("omega", "omega_dot", "radius", "spin_duration", "inertia"):
            g[name] = value
        platform = rrplane.Platform(g["omega"], g["radius"], g["gravity"],  # type: ignore[arg-type]
                                    omega_dot=g["omega_dot"], spin_duration=g.get("spin_duration",
                                                                                  0.0),
                                    inertia=g.get("inertia", 0.0))
    a = dict(arm)
    drives = None
    if name in parameters.names("drive"):
        drives = build.make_drives({**DRIVES, name: value})
    return (rrplane.Arm(a.pop("l1"), a.pop("l2"), a.pop("m1"), a.pop("m2"), **a,
                        drives=drives), platform,
            rrplane.PointToPoint(**law) if move else rrplane.Cycloidal(**law))  # type: ignore


@pytest.mark.parametrize("name", sweeps.GRID_NAMES)
def test_a_sweep_over_each_name_equals_a_loop_of_single_calls(name: str) -> None:
    values = np.array(SWEEP_VALUES[name])
    value = (lambda v: str(v)) if name == "profile" else float
    arm, platform, law = _design(name, value(values[1]))
    # a window of the moves (window=True), then each design over its own move (t=None): the
    # times of design i are 257 samples from 0 to the end of its own move, computed here
    t = np.linspace(0.0, 1.0, 257)
    windowed = rrplane.sweep(arm, platform, law, t, {name: values}, window=True)
    own = rrplane.sweep(arm, platform, law, None, {name: values}, samples=257)
    for ds in (windowed, own):
        assert ds[name].attrs["units"] == BY_NAME[name].unit
        assert list(ds[name].values) == list(values)  # a profile sweep shows the names
    for i, v in enumerate(values):
        a, p, m = _design(name, value(v))
        end = float(m.period)
        for ds, tt in ((windowed, t), (own, np.linspace(0.0, end, 257))):
            r = rrplane.inverse_dynamics(a, p, m, tt)
            s = m.states(tt)
            want = reductions(r.M1, r.M2, s.dphi1, s.dphi2, tt)
            if a.drives is not None:  # the drives' reductions too, recomputed in numpy
                want.update(_drive_reductions(r, a.drives, tt))
            for k, w in want.items():
                got = float(ds[k].values[i])
                assert got == pytest.approx(w, rel=1e-11, abs=1e-11 * want["M1_peak"]), (
                    name, v, k)
        if "t_stop" in own:  # the times it used: each design's own move's end
            assert float(own["t_stop"].values[i]) == end
        else:
            assert own.attrs["t_stop"] == end


def _drive_reductions(r: rrplane.InverseResult, drives: tuple[rrplane.Drive, rrplane.Drive],
                      t: np.ndarray) -> dict[str, float]:
    """Peaks, RMS (trapezoid rule) and margin of the drives' series, in numpy."""
    def rms(x: np.ndarray) -> float:
        return float(np.sqrt(trapezoid(x * x, t) / (t[-1] - t[0])))

    out = {"tau1_peak": float(np.max(np.abs(r.tau1))), "tau2_peak": float(np.max(np.abs(r.tau2))),
           "tau1_rms": rms(r.tau1), "tau2_rms": rms(r.tau2),  # type: ignore[arg-type]
           "w1_peak": float(np.max(np.abs(r.w1))), "w2_peak": float(np.max(np.abs(r.w2)))}
    d1, d2 = drives
    ratios = [float(d1.torque_max) / out["tau1_peak"], float(d2.torque_max) / out["tau2_peak"],
              float(d1.torque_rms_max) / out["tau1_rms"],
              float(d2.torque_rms_max) / out["tau2_rms"],
              float(d1.speed_max) / out["w1_peak"], float(d2.speed_max) / out["w2_peak"]]
    out["margin"] = min(ratios)
    return out


@pytest.mark.parametrize("name", ["payload", "spin_duration", "central_mu", "J2", "altitude"])
def test_a_forward_sweep_over_each_name_equals_a_loop_of_simulations(name: str) -> None:
    values = np.array(SWEEP_VALUES[name])
    arm, platform, law = _design(name, float(values[1]))
    t = np.linspace(0.0, 1.0, 51)
    planned = rrplane.Feedforward(law, platform=rrplane.Platform.fixed())
    ds = rrplane.sweep(arm, platform, None, t, {name: values}, dynamics="forward", torque=planned)
    for i, v in enumerate(values):
        a, p, m = _design(name, float(v))
        sim = rrplane.simulate(a, p, rrplane.Feedforward(m, platform=rrplane.Platform.fixed()), t)
        ref = m.states(t)
        assert float(ds["phi2_err_peak"].values[i]) == pytest.approx(
            np.max(np.abs(sim.phi2 - ref.phi2)), rel=1e-9, abs=1e-12)
        assert float(ds["dphi1_final"].values[i]) == pytest.approx(
            float(sim.dphi1[-1]), rel=1e-9, abs=1e-12)


def test_every_platform_kind_is_buildable_from_the_table() -> None:
    for kind in PLATFORM_KINDS:
        values = ({"omega": 1.0, "spin_duration": 2.0} if kind == "spin-up" else
                  {"inertia": 1.0} if kind == "free" else {})
        assert isinstance(build.make_platform(kind, values), rrplane.Platform)


def test_plot_torques_terms_on_a_central_field_station_has_every_term() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from rrplane import plot

    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 101)
    r = rrplane.inverse_dynamics(rrplane.Arm(1, 1, 1, 1),
                                 rrplane.Platform.station(400e3, field="central"), law, t,
                                 frame="platform")
    fig = plot.plot_torques(r, terms=True)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "total" in labels
    # the central field's term (4.7e-6 N m of 22 N m here) is below the drawing threshold: it
    # is named by its API name with its peak in the note, not drawn
    import matplotlib.text as mtext

    notes = " ".join(x.get_text() for x in fig.findobj(mtext.Text))
    peak = float(np.max(np.abs(r.terms["central_field"].M1)))
    assert f"central_field (peak {peak:.2g} N m)" in notes, notes


def test_plot_motion_takes_a_simulation_result() -> None:
    import matplotlib

    matplotlib.use("Agg")
    from rrplane import plot

    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 51)
    m = rrplane.simulate(rrplane.Arm(1, 1, 1, 1), rrplane.Platform.rotating(1.0),
                         rrplane.Feedforward(law), t)
    fig = plot.plot_motion(m)
    lines = fig.axes[0].get_lines()
    np.testing.assert_array_equal(lines[0].get_ydata(), m.phi1)
    with pytest.raises(rrplane.ParameterError, match="accelerations"):
        plot.plot_motion(m, quantities="accelerations")


def test_station_gravity_keyword_is_deprecated_for_field() -> None:
    with pytest.warns(DeprecationWarning, match="field"):
        old = rrplane.Platform.station(400e3, gravity="central")
    _same_platform(old, rrplane.Platform.station(400e3, field="central"))
    with pytest.raises(rrplane.ParameterError, match="field"):
        rrplane.Platform.station(400e3, field="radial")


def test_platforms_remember_how_they_were_built() -> None:
    s = rrplane.Platform.station(500e3, mu=3.9e14, field="central")
    assert dict(s.recipe) == {"altitude": 500e3, "mu": 3.9e14,
                              "earth_radius": rrplane.EARTH_RADIUS, "field": "central"}
    r = rrplane.Platform.station(radius=7e6)
    assert r.recipe["radius"] == 7e6 and "altitude" not in r.recipe
    u = rrplane.Platform.spin_up(2.0, 5.0, radius=1.0)
    assert (u.recipe["omega_final"], u.recipe["duration"], u.recipe["radius"]) == (2.0, 5.0, 1.0)
    assert rrplane.Platform.rotating(0.5).recipe["omega"] == 0.5
    assert dict(rrplane.Platform(0.5).recipe) == {}
    with pytest.raises(TypeError):
        s.recipe["mu"] = 1.0  # type: ignore[index]


def test_an_altitude_sweep_builds_each_station_from_the_base_station_recipe() -> None:
    """A station with its own mu and the central field: every swept altitude is built the same
    way (the recipe), equal to single calls on Platform.station(altitude, mu=..., field=...)."""
    mu = 4.9048695e12  # the Moon's
    base = rrplane.Platform.station(100e3, mu=mu, earth_radius=1737.4e3, field="central")
    law = rrplane.Cycloidal(1.0, 2.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 101)
    arm = rrplane.Arm(1, 1, 1, 1)
    altitudes = np.array([100e3, 200e3, 500e3])
    ds = rrplane.sweep(arm, base, law, t, {"altitude": altitudes})
    for i, h in enumerate(altitudes):
        p = rrplane.Platform.station(h, mu=mu, earth_radius=1737.4e3, field="central")
        r = rrplane.inverse_dynamics(arm, p, law, t)
        assert float(ds["M1_peak"].values[i]) == pytest.approx(np.max(np.abs(r.M1)), rel=1e-12)
        assert float(ds["M2_peak"].values[i]) == pytest.approx(np.max(np.abs(r.M2)), rel=1e-12)
