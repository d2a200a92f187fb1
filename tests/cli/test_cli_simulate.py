"""``rrplane simulate``: the CSV against ``rrplane.simulate``, the figure, the planned-on and
tracking comparisons, --help, and one-line errors (status 2).

The command runs in-process through ``rrplane.cli.main`` in ``tmp_path``; ``python -m rrplane``
runs once in a subprocess. Every number written is compared with ``rrplane.simulate`` (and
``rrplane.Cycloidal.states`` for the reference) computed here with the same arguments.

Reference: rrplane's own API (CLI vs API, plots vs data); the physics is checked against the
independent oracles in tests/oracles.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cli_runner import run, run_module
from matplotlib import image as mpimg

import rrplane
from rrplane import Arm, Cycloidal, Feedforward, Platform, Tracking, cli

ARM = Arm(1.0, 1.0, 1.0, 1.0)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
T = np.linspace(0.0, 1.0, 1001)  # the default: one period of the paper's law, 1001 samples
STATE = ["t", "phi1", "phi2", "dphi1", "dphi2", "H", "work"]
REFERENCE = ["phi1_ref", "phi2_ref", "e1", "e2"]

# a design of its own: arm, law, times
OWN = ["--A1", "0.5", "--A2", "-1", "--omega0", "3", "--l1", "0.8", "--l2", "1.2",
       "--m1", "1.5", "--m2", "2", "--samples", "51", "--t-end", "1.5"]
ARM_OWN = Arm(0.8, 1.2, 1.5, 2.0)
LAW_OWN = Cycloidal(0.5, -1.0, 3.0)
T_OWN = np.linspace(0.0, 1.5, 51)


def read_columns(path: Path) -> dict[str, np.ndarray]:
    """The CSV's columns by name (the header's ``name (unit)`` without its unit)."""
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        rows = list(reader)
        header = list(reader.fieldnames or [])
    assert all(h.endswith(")") and " (" in h for h in header), header  # every unit given
    return {h.split(" (")[0]: np.array([float(r[h]) for r in rows]) for h in header}


def simulate_here(argv: list[str], tmp_path: Path) -> tuple[dict[str, np.ndarray], str]:
    """Run ``simulate argv --out motion.csv`` in tmp_path: (the CSV's columns, stdout)."""
    code, stdout, stderr = run(["simulate", *argv, "--out", str(tmp_path / "motion.csv")])
    assert code == 0, stderr
    assert stderr == ""
    return read_columns(tmp_path / "motion.csv"), stdout


def peak(x: np.ndarray) -> float:
    return float(np.max(np.abs(x)))


# --------------------------------------------------------------------------------------------
# the CSV equals the API

STATION = Platform.station(400e3)
GENERAL = Platform(0.3, 2.0, (0.0, -9.81), omega_dot=0.1)
GENERAL_ARGS = ["--platform", "general", "--omega", "0.3", "--omega-dot", "0.1", "--radius", "2",
                "--gravity", "0", "-9.81"]

CASES: list[tuple[str, list[str], Arm, Platform, Any, Cycloidal, np.ndarray, dict[str, Any]]] = [
    ("fixed-defaults", [], ARM, Platform.fixed(), Feedforward(LAW), LAW, T, {}),
    ("rotating-same", ["--platform", "rotating", "--omega", "0.7", *OWN], ARM_OWN,
     Platform.rotating(0.7), Feedforward(LAW_OWN), LAW_OWN, T_OWN, {}),
    ("rotating-planned-fixed", ["--platform", "rotating", "--planned-on", "fixed"], ARM,
     Platform.rotating(1.0), Feedforward(LAW, platform=Platform.fixed()), LAW, T, {}),
    # a rotating plan takes the station's orbital rate by default: weightlessness only differs
    ("station-planned-rotating", ["--platform", "station", "--planned-on", "rotating", *OWN],
     ARM_OWN, STATION, Feedforward(LAW_OWN, platform=Platform.rotating(float(STATION.omega))),
     LAW_OWN, T_OWN, {}),
    ("station-planned-station", ["--platform", "station", "--planned-on", "station",
                                 "--planned-altitude", "1e6"], ARM, STATION,
     Feedforward(LAW, platform=Platform.station(1e6)), LAW, T, {}),
    # same kind: the planned platform keeps the options not given (here: all but gravity)
    ("general-tracking", [*GENERAL_ARGS, "--torque", "tracking", "--kp", "50", "--kd", "5",
                          "--planned-on", "general", "--planned-gravity", "0", "0", *OWN],
     ARM_OWN, GENERAL,
     Tracking(LAW_OWN, 50.0, 5.0, platform=Platform(0.3, 2.0, (0.0, 0.0), omega_dot=0.1)),
     LAW_OWN, T_OWN, {}),
    ("tracking-default-gains", ["--platform", "rotating", "--torque", "tracking",
                                "--planned-on", "fixed", "--samples", "101"], ARM,
     Platform.rotating(1.0), Tracking(LAW, cli.KP, cli.KD, platform=Platform.fixed()), LAW,
     np.linspace(0.0, 1.0, 101), {}),
    ("rk4-step", ["--platform", "rotating", "--method", "rk4", "--step", "0.0004", *OWN],
     ARM_OWN, Platform.rotating(1.0), Feedforward(LAW_OWN), LAW_OWN, T_OWN,
     {"method": "rk4", "step": 0.0004}),
    ("dopri5-tolerances", ["--rtol", "1e-6", "--atol", "1e-8", "--max-step", "0.01",
                           "--q0", "0.1", "-2e-1", "--dq0", "-5E-1", "0"], ARM, Platform.fixed(),
     Feedforward(LAW), LAW, T,
     {"rtol": 1e-6, "atol": 1e-8, "max_step": 0.01, "q0": (0.1, -0.2), "dq0": (-0.5, 0.0)}),
]


@pytest.mark.parametrize(("argv", "arm", "platform", "torque", "law", "t", "options"),
                         [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_csv_equals_the_api(
    tmp_path: Path, argv: list[str], arm: Arm, platform: Platform, torque: Any, law: Cycloidal,
    t: np.ndarray, options: dict[str, Any],
) -> None:
    cols, stdout = simulate_here(argv, tmp_path)
    assert list(cols) == STATE + REFERENCE
    r = rrplane.simulate(arm, platform, torque, t, **options)
    np.testing.assert_array_equal(cols["t"], t)
    for name in STATE[1:]:
        np.testing.assert_array_equal(cols[name], getattr(r, name), err_msg=name)
    ref = law.states(t)
    np.testing.assert_array_equal(cols["phi1_ref"], ref.phi1)
    np.testing.assert_array_equal(cols["phi2_ref"], ref.phi2)
    np.testing.assert_array_equal(cols["e1"], ref.phi1 - r.phi1)
    np.testing.assert_array_equal(cols["e2"], ref.phi2 - r.phi2)
    # the one-line summary: peak errors and the integrator's steps
    assert stdout.count("\n") == 1
    assert stdout.startswith(f"wrote {tmp_path / 'motion.csv'} ({t.size} samples, ")
    assert f"peak |e1| = {peak(cols['e1']):.6g} rad" in stdout
    assert f"peak |e2| = {peak(cols['e2']):.6g} rad" in stdout
    assert f"; {int(r.accepted)} steps, {int(r.rejected)} rejected)" in stdout


def test_zero_torque_starts_on_the_law_and_has_no_reference(tmp_path: Path) -> None:
    cols, stdout = simulate_here(["--platform", "rotating", "--torque", "zero",
                                  "--dq0", "1", "-1", *OWN], tmp_path)
    assert list(cols) == STATE
    start = LAW_OWN.states(T_OWN[:1])  # the law at t = 0: q0 by default, dq0 given
    r = rrplane.simulate(ARM_OWN, Platform.rotating(1.0), None, T_OWN,
                         q0=(start.phi1[0], start.phi2[0]), dq0=(1.0, -1.0))
    for name in STATE[1:]:
        np.testing.assert_array_equal(cols[name], getattr(r, name), err_msg=name)
    np.testing.assert_array_equal(cols["work"], 0.0)  # no motor, no work
    assert "free motion" in stdout and f"{int(r.accepted)} steps" in stdout


def test_csv_to_stdout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = run(["simulate", "--samples", "11", "--out", "-"])
    assert code == 0, stderr
    lines = stdout.splitlines()
    from rrplane.cli.output import csv_unit

    header = ",".join(f"{n} ({csv_unit(n)})" for n in STATE + REFERENCE)
    assert lines[0] == header and len(lines) == 12
    assert stderr.startswith("wrote stdout (11 samples, feedforward; peak |e1| = ")
    data = np.loadtxt(io.StringIO(stdout), delimiter=",", skiprows=1)
    t = np.linspace(0.0, 1.0, 11)
    r = rrplane.simulate(ARM, Platform.fixed(), Feedforward(LAW), t)
    np.testing.assert_array_equal(data[:, 1], r.phi1)
    assert list(tmp_path.iterdir()) == []


# --------------------------------------------------------------------------------------------
# what the command shows: torques planned for another platform, tracking


def test_planned_on_fixed_misses_on_a_rotating_platform_and_tracking_recovers(
    tmp_path: Path,
) -> None:
    base = ["--platform", "rotating", "--omega", "1", "--samples", "201"]
    same, _ = simulate_here(base, tmp_path)
    fixed, _ = simulate_here([*base, "--planned-on", "fixed"], tmp_path)
    track, _ = simulate_here([*base, "--planned-on", "fixed", "--torque", "tracking"], tmp_path)
    for e in ("e1", "e2"):
        assert peak(same[e]) < 1e-8  # the platform's own inverse dynamics: on the law
        assert peak(fixed[e]) > 0.1  # the rotating platform's inertial torques are missing
        assert peak(track[e]) < 0.5 * peak(fixed[e])  # feedback makes up most of it
        assert peak(track[e]) > 10 * peak(same[e])
    # stiffer gains track closer
    stiff, _ = simulate_here([*base, "--planned-on", "fixed", "--torque", "tracking",
                              "--kp", "900", "--kd", "60"], tmp_path)
    assert peak(stiff["e2"]) < peak(track["e2"])


def test_planned_platform_defaults() -> None:
    parser = cli.build_parser()

    def planned(argv: list[str]) -> Platform | None:
        args = parser.parse_args(["simulate", "--out", "x.csv", *argv])
        return cli.planned_platform_from_args(args, cli.platform_from_args(args))

    assert planned(["--platform", "rotating"]) is None
    assert planned(["--planned-on", "fixed"]).kind == "fixed"
    # rotating: --planned-omega, else the simulated platform's rate, else 1 rad/s
    assert float(planned(["--planned-on", "rotating"]).omega) == 1.0
    assert float(planned(["--planned-on", "rotating", "--planned-omega", "3"]).omega) == 3.0
    p = planned(["--platform", "rotating", "--omega", "0.4", "--planned-on", "rotating"])
    assert float(p.omega) == 0.4
    p = planned(["--platform", "general", "--omega", "0.2", "--planned-on", "rotating"])
    assert float(p.omega) == 0.2
    p = planned(["--platform", "station", "--planned-on", "general"])
    assert float(p.omega) == float(STATION.omega) and float(p.radius) == 0.0
    # station: its own options, else the simulated station's, else 400 km
    assert float(planned(["--planned-on", "station"]).radius) == float(STATION.radius)
    p = planned(["--platform", "station", "--altitude", "1e6", "--planned-on", "station"])
    assert float(p.radius) == float(Platform.station(1e6).radius)
    p = planned(["--platform", "station", "--altitude", "1e6", "--planned-on", "station",
                 "--planned-radius", "8e6"])
    assert float(p.radius) == 8e6


# --------------------------------------------------------------------------------------------
# the figure


@pytest.mark.parametrize(
    ("argv", "size"),
    [(["--planned-on", "fixed"], (1050, 840)),  # angles with the law, and the errors
     (["--torque", "zero"], (1050, 405))],  # the angles only
    ids=["feedforward", "zero"],
)
def test_plot_decodes_with_the_expected_size(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, argv: list[str], size: tuple[int, int]
) -> None:
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = run(["simulate", "--platform", "rotating", *argv, "--samples", "201",
                                "--out", "m.csv", "--plot", "m.png"])
    assert code == 0, stderr
    assert stdout.splitlines()[-1] == "wrote m.png"
    img = mpimg.imread(tmp_path / "m.png")
    width, height = size  # 7 in wide at 150 dpi; 2.4 in per row, the legend and the title
    assert img.shape[:2] == (height, width)
    assert img.shape[2] in (3, 4)
    assert float(np.std(img[..., :3])) > 0.05  # not blank


# --------------------------------------------------------------------------------------------
# help and errors


def test_help() -> None:
    code, stdout, stderr = run(["simulate", "--help"])
    assert code == 0 and stderr == ""
    assert stdout.startswith("usage: rrplane simulate")
    for option in ("--torque", "--planned-on", "--planned-omega", "--kp", "--kd", "--method",
                   "--rtol", "--atol", "--step", "--q0", "--dq0", "--out", "--plot",
                   "--platform", "--A1", "--l1", "--t-end", "--samples"):
        assert option in stdout
    _, stdout, _ = run(["--help"])
    assert "simulate" in stdout


def test_python_m_help_and_error(tmp_path: Path) -> None:
    proc = run_module(["simulate", "--help"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("usage: rrplane simulate")
    proc = run_module(["simulate", "--max-steps", "3", "--out", "x.csv"], tmp_path)
    assert proc.returncode == 1  # a runtime failure (issue 10: usage errors are 2)
    assert proc.stdout == ""
    [line] = proc.stderr.splitlines()
    assert line.startswith("rrplane simulate: error: integration failed for batch index 0 at t")
    assert "max_steps = 3 exceeded" in line
    assert list(tmp_path.iterdir()) == []


BAD = [
    ["--torque", "pd"],
    ["--planned-on", "moon"],
    ["--kp", "-1", "--torque", "tracking"],
    ["--kd", "nan", "--torque", "tracking"],
    ["--kp", "5"],  # gains need --torque tracking
    ["--torque", "zero", "--kd", "5"],
    ["--planned-omega", "1"],  # needs --planned-on
    ["--planned-on", "fixed", "--planned-omega", "1"],
    ["--planned-on", "rotating", "--planned-gravity", "0", "-9.81"],
    ["--planned-on", "station", "--planned-altitude", "1e5", "--planned-radius", "7e6"],
    ["--planned-on", "station", "--planned-radius", "10"],  # ParameterError from the core
    ["--planned-on", "general", "--planned-altitude", "1"],
    ["--torque", "zero", "--planned-on", "fixed"],
    ["--method", "euler"],
    ["--step", "0.01"],  # rk4 only
    ["--method", "rk4", "--rtol", "1e-6"],
    ["--method", "rk4", "--max-steps", "10"],
    ["--rtol", "0"],
    ["--atol", "-1e-9"],
    ["--max-steps", "0"],
    ["--method", "rk4", "--step", "inf"],
    ["--q0", "1"],
    ["--q0", "nan", "0"],
    ["--dq0", "0", "x"],
    ["--samples", "1"],
    ["--t-end", "-1"],
    ["--omega0", "0"],
    ["--m1", "0"],
    ["--platform", "fixed", "--omega", "1"],
    ["--platform", "station", "--radius", "10"],
    ["--out", "no/such/dir/m.csv"],
    ["--plot", "no/such/dir/m.png"],
    [],  # no --out
]


@pytest.mark.parametrize("argv", BAD, ids=[" ".join(a) or "(no --out)" for a in BAD])
def test_bad_values_exit_2_with_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, argv: list[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    out = [] if not argv or "--out" in argv else ["--out", "m.csv"]
    code, stdout, stderr = run(["simulate", *argv, *out])
    assert code == 2
    assert stdout == ""
    assert stderr.count("\n") == 1, stderr
    assert stderr.startswith("rrplane simulate: error: ")
    assert list(tmp_path.iterdir()) == []  # nothing written
