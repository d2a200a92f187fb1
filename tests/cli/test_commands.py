"""The command line: every command's outputs against the API, --help, and one-line errors.

Most commands run in-process through ``rrplane.cli.main`` (fast); a few run as
``python -m rrplane`` / the ``rrplane`` script in a subprocess, in a temporary directory.
Numbers written to CSV are compared with ``rrplane.inverse_dynamics`` computed here.

Reference: rrplane's own API (CLI vs API, plots vs data); the physics is checked against the
independent oracles in tests/oracles.
"""

from __future__ import annotations

import csv
import io
import math
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np
import pytest
from cli_runner import run, run_module
from matplotlib import image as mpimg

import rrplane
from rrplane import Arm, Cycloidal, Platform, inverse_dynamics
from rrplane import paper as report

ARM = Arm(1.0, 1.0, 1.0, 1.0)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
T_PAPER = np.linspace(0.0, 1.0, 2001)  # the report's default samples over one period
DPI = 150
#: Pixel sizes (width, height) of the report's figures at 150 dpi.
PNG_SIZES = {
    "fig4_angles.png": (1050, 480),
    "fig5_rates.png": (1050, 480),
    "fig6_accelerations.png": (1050, 480),
    "fig7_torques.png": (1050, 540),
    "fig8_terms.png": (1050, 960),
    "fig9_conclusions.png": (1050, 840),
    "fig9b_conclusions_sweep.png": (1560, 870),
    "fig10_amplitudes.png": (1050, 870),
    "fig11_loads.png": (1200, 1500),
}


def read_csv(path: Path) -> tuple[list[str], list[dict[str, str]]]:
    """The header as written and the rows keyed by the bare column names (``M1_peak`` for the
    column ``M1_peak (N m)``)."""
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        rows = [{k.split(" (")[0]: v for k, v in row.items()} for row in reader]
        return list(reader.fieldnames or []), rows


def read_columns(path: Path) -> dict[str, np.ndarray]:
    header, rows = read_csv(path)
    names = [h.split(" (")[0] for h in header]
    return {h: np.array([float(r[h]) for r in rows]) for h in names}


def peak(m: np.ndarray) -> float:
    return float(np.max(np.abs(m)))


# --------------------------------------------------------------------------------------------
# rrplane paper


@pytest.fixture(scope="module")
def paper_dir(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, int, str, str]:
    out = tmp_path_factory.mktemp("paper") / "report"
    code, stdout, stderr = run(["paper", "--out", str(out)])
    return out, code, stdout, stderr


def test_paper_writes_every_output_with_one_progress_line_each(paper_dir) -> None:
    out, code, stdout, stderr = paper_dir
    assert code == 0, stderr
    assert stderr == ""
    wrote = [line for line in stdout.splitlines() if line.startswith("wrote ")]
    assert wrote == [f"wrote {out / name}" for name in report.OUTPUTS]
    assert sorted(p.name for p in out.iterdir()) == sorted(report.OUTPUTS)
    # the peak table is printed too: a header and one row per case
    assert "M1_peak (N m)" in stdout
    cases = [line.split()[0] for line in stdout.splitlines()
             if line.split() and line.split()[0] in ("fixed", "rotating", "station")]
    assert cases == ["fixed", "rotating", "rotating", "rotating", "station"]


@pytest.mark.parametrize("name", sorted(PNG_SIZES))
def test_paper_figures_decode_with_the_expected_size(paper_dir, name: str) -> None:
    out = paper_dir[0]
    img = mpimg.imread(out / name)
    width, height = PNG_SIZES[name]
    assert img.shape[:2] == (height, width)
    assert img.shape[2] in (3, 4)
    assert float(np.std(img[..., :3])) > 0.05  # not blank


def test_peaks_csv_equals_the_api(paper_dir) -> None:
    header, rows = read_csv(paper_dir[0] / "peaks.csv")
    assert header == ["case", "omega (rad/s)", "M1_peak (N m)", "M2_peak (N m)"]
    station = Platform.station(400e3)
    platforms = [Platform.fixed(), Platform.rotating(0.5), Platform.rotating(1.0),
                 Platform.rotating(2.0), station]
    assert [r["case"] for r in rows] == ["fixed", "rotating", "rotating", "rotating", "station"]
    for row, platform in zip(rows, platforms):
        r = inverse_dynamics(ARM, platform, LAW, T_PAPER)
        assert float(row["omega"]) == float(platform.omega)
        assert float(row["M1_peak"]) == peak(r.M1)
        assert float(row["M2_peak"]) == peak(r.M2)
    # the printed table carries the same numbers
    stdout = paper_dir[2]
    assert f"{float(rows[-1]['M1_peak']):.6f}" in stdout


def test_equivalence_csv_equals_the_api(paper_dir) -> None:
    header, rows = read_csv(paper_dir[0] / "equivalence.csv")
    assert header == ["case", "omega (rad/s)", "inertial_vs_platform_M1 (N m)",
                      "inertial_vs_platform_M2 (N m)", "inertial_vs_platform_rel (1)",
                      "vs_rotating_same_omega_M1 (N m)", "vs_rotating_same_omega_M2 (N m)"]
    assert [r["case"] for r in rows] == ["fixed", "rotating", "rotating", "rotating", "station"]
    for row in rows:
        omega = float(row["omega"])
        platform = Platform.station(400e3) if row["case"] == "station" else (
            Platform.rotating(omega) if omega else Platform.fixed())
        e = rrplane.equivalence(ARM, platform, LAW, T_PAPER)
        assert float(row["inertial_vs_platform_M1"]) == e.M1_max_abs
        assert float(row["inertial_vs_platform_M2"]) == e.M2_max_abs
        assert float(row["inertial_vs_platform_rel"]) == e.max_rel
        assert e.max_rel < 1e-13
        a = inverse_dynamics(ARM, platform, LAW, T_PAPER)
        b = inverse_dynamics(ARM, Platform.rotating(omega), LAW, T_PAPER)
        assert float(row["vs_rotating_same_omega_M1"]) == peak(a.M1 - b.M1)
        assert float(row["vs_rotating_same_omega_M2"]) == peak(a.M2 - b.M2)
        assert float(row["vs_rotating_same_omega_M1"]) < 1e-12  # weightlessness on the station


def test_loads_csv_equals_the_api(paper_dir) -> None:
    """loads.csv: the peaks of the loads of each of the paper's cases equal the API's, the
    angular impulse is the core's reduction of M0, and the computed statements of loads.md
    name what dominates (the station: weightless, M0 carried by R Fy)."""
    header, rows = read_csv(paper_dir[0] / "loads.csv")
    assert header == ["case", "omega (rad/s)", "F_peak (N)", "Fx_peak (N)", "Fy_peak (N)",
                      "Mz_peak (N m)", "M0_peak (N m)", "angular_impulse (N m s)",
                      "RFy_peak (N m)", "F_dominant", "F_dominant_share (1)", "M0_dominant",
                      "M0_dominant_share (1)"]
    platforms = [Platform.fixed(), Platform.rotating(0.5), Platform.rotating(1.0),
                 Platform.rotating(2.0), Platform.station(400e3)]
    assert [r["case"] for r in rows] == ["fixed", "rotating", "rotating", "rotating", "station"]
    for row, platform in zip(rows, platforms):
        lo = inverse_dynamics(ARM, platform, LAW, T_PAPER, loads=True).loads
        assert float(row["F_peak"]) == pytest.approx(peak(np.hypot(lo.Fx, lo.Fy)), rel=1e-14)
        assert float(row["Mz_peak"]) == pytest.approx(peak(lo.Mz), rel=1e-13)
        assert float(row["M0_peak"]) == pytest.approx(peak(lo.M0), rel=1e-12)
        ds = rrplane.sweep(ARM, platform, LAW, T_PAPER, {"m2": [1.0]},
                           reduce=["angular_impulse"])
        assert float(row["angular_impulse"]) == pytest.approx(
            float(ds["angular_impulse"].values[0]), rel=1e-9, abs=1e-9)
    # On R = 0 platforms the drive holds -Mz; the station's M0 is R Fy, 10^6 times larger.
    assert all(float(r["M0_peak"]) == float(r["Mz_peak"]) for r in rows[:4])
    assert float(rows[-1]["M0_peak"]) > 1e6 * float(rows[-1]["Mz_peak"])
    text = (paper_dir[0] / "loads.md").read_text()
    assert "origin and field forces cancel" in text and "R Fy" in text
    assert text.count("M0 = -Mz") == 4


def test_conclusions_md_reports_the_sweep(paper_dir) -> None:
    text = (paper_dir[0] / "conclusions.md").read_text()
    for heading in ("## Method", "## Conclusion 1", "## Conclusion 2", "## The station",
                    "## Verdict", "Where it holds", "Where it fails"):
        assert heading in text
    # the table at the paper's amplitudes: peaks over 801 samples per period, from the API
    t = np.linspace(0.0, 1.0, report.SWEEP_SAMPLES)
    fixed = inverse_dynamics(ARM, Platform.fixed(), LAW, t)
    rot = inverse_dynamics(ARM, Platform.rotating(1.0), LAW, t)
    change = peak(rot.M1) / peak(fixed.M1) - 1
    assert f"| 6.283 | 1 | 0.159 | {peak(rot.M1):.4f} | {100 * change:+.2f} % |" in text
    # the finding for the paper's own example: M1 below the fixed value at every paper rate
    assert change < 0
    assert "the conclusion fails for M1 in the paper's own example" in text
    assert "fig9_conclusions.png" in text


def test_sweep_dataset_equals_the_api() -> None:
    ds = report.sweep(ARM, A1=np.array([0.5, 1.0]), A2=np.array([2.0, 3.0]),
                      omega=np.array([-1.0, 0.0, 2.0]), omega0=(math.pi, 2 * math.pi),
                      samples=101)
    assert dict(ds.sizes) == {"omega0": 2, "A1": 2, "A2": 2, "omega": 3}
    law = Cycloidal(0.5, 3.0, math.pi)
    r = inverse_dynamics(ARM, Platform.rotating(2.0), law, np.linspace(0, 1, 101) * 2.0)
    at = ds.sel(omega0=math.pi, A1=0.5, A2=3.0, omega=2.0)
    assert float(at["M1_peak"]) == peak(r.M1)
    assert float(at["M2_peak"]) == peak(r.M2)
    assert ds["M1_peak"].attrs["units"] == "N m"


def test_errata_md_gives_the_printed_d2_error_from_the_term_table(paper_dir) -> None:
    text = (paper_dir[0] / "errata.md").read_text()
    station = Platform.station(400e3)
    r = inverse_dynamics(ARM, station, LAW, T_PAPER, frame="platform")
    d2 = peak(r.terms["gravity"].M2)
    assert d2 == pytest.approx(0.5 * -float(station.gravity[0]), rel=1e-6)  # K2 g_h
    assert f"peak |ΔM2| = {d2:.6f} N m" in text
    # the A22 misprint: A22 max|phi1''| = (1/3) (A1 omega0^2 / 2 pi)
    assert f"{(1 / 3) * 2 * math.pi:.4f} N m on both motors" in text
    for section in ("(27)", "(30)", "(6) and (11)", "(23)", "Absolute angles"):
        assert section in text


def test_errata_md_gives_the_gravity_gradient_from_the_api(paper_dir) -> None:
    text = (paper_dir[0] / "errata.md").read_text()
    assert "## Gravity gradient" in text
    stations = {"400 km": Platform.station(400e3, field="central"),
                "geostationary": Platform.station(radius=report.GEO_RADIUS, field="central")}
    for orbit, station in stations.items():
        r = inverse_dynamics(ARM, station, LAW, T_PAPER, frame="platform")
        g = r.terms["central_field"]
        d1, d2, p1, p2 = peak(g.M1), peak(g.M2), peak(r.M1), peak(r.M2)
        assert 0 < max(d1 / p1, d2 / p2) < 1e-6  # the neglected term is tiny
        assert (f"| {orbit} | {float(station.radius) / 1e3:.6g} | {float(station.omega):.4g} | "
                f"{d1:.3e} | {d2:.3e} | {p1:.6f} | {p2:.6f} | {d1 / p1:.2e} | {d2 / p2:.2e} |"
                ) in text


def test_paper_omega0_option_via_python_m(tmp_path: Path) -> None:
    proc = run_module(["paper", "--out", "rep", "--omega0", "4", "--samples", "301"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("wrote ") == len(report.OUTPUTS)
    _, rows = read_csv(tmp_path / "rep" / "peaks.csv")
    law = Cycloidal(1.0, 2.0, 4.0)
    r = inverse_dynamics(ARM, Platform.rotating(2.0), law, np.linspace(0, float(law.period), 301))
    assert float(rows[3]["M1_peak"]) == peak(r.M1)
    assert "ω0 = 4 rad/s" in (tmp_path / "rep" / "conclusions.md").read_text()


# --------------------------------------------------------------------------------------------
# rrplane torques

LAW_ARGS = ["--A1", "0.5", "--A2", "-1", "--omega0", "3", "--l1", "0.8", "--l2", "1.2",
            "--m1", "1.5", "--m2", "2", "--samples", "51", "--t-end", "1.5"]
LAW_OWN = Cycloidal(0.5, -1.0, 3.0)
ARM_OWN = Arm(0.8, 1.2, 1.5, 2.0)
T_OWN = np.linspace(0.0, 1.5, 51)


@pytest.mark.parametrize(
    ("options", "platform"),
    [
        (["--platform", "fixed"], Platform.fixed()),
        (["--platform", "rotating", "--omega", "0.7"], Platform.rotating(0.7)),
        (["--platform", "station", "--altitude", "500e3"], Platform.station(500e3)),
        (["--platform", "station", "--radius", "7e6"], Platform.station(radius=7e6)),
        (["--platform", "general", "--omega", "0.3", "--omega-dot", "0.1", "--radius", "2",
          "--gravity", "0", "-9.81"], Platform(0.3, 2.0, (0.0, -9.81), omega_dot=0.1)),
    ],
    ids=["fixed", "rotating", "station-altitude", "station-radius", "general"],
)
@pytest.mark.parametrize("frame", ["inertial", "platform"])
def test_torques_csv_equals_the_api(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, options: list[str], platform: Platform,
    frame: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = run(["torques", *options, *LAW_ARGS, "--frame", frame,
                                "--out", "torques.csv"])
    assert code == 0, stderr
    assert stdout.startswith("wrote torques.csv (51 samples")
    cols = read_columns(tmp_path / "torques.csv")
    assert list(cols) == ["t", "M1", "M2"]
    r = inverse_dynamics(ARM_OWN, platform, LAW_OWN, T_OWN, frame=frame)
    np.testing.assert_array_equal(cols["t"], T_OWN)
    np.testing.assert_array_equal(cols["M1"], r.M1)
    np.testing.assert_array_equal(cols["M2"], r.M2)


def test_torques_terms_and_plot(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = run(["torques", "--platform", "station", "--terms", "--samples",
                                "101", "--out", "t.csv", "--plot", "t.png"])
    assert code == 0, stderr
    assert stdout.splitlines()[-1] == "wrote t.png"
    cols = read_columns(tmp_path / "t.csv")
    expected = ["t", "M1", "M2"] + [f"{k}_{m}" for k in rrplane.TERM_NAMES for m in ("M1", "M2")]
    assert list(cols) == expected
    law = LAW
    t = np.linspace(0.0, float(law.period), 101)
    r = inverse_dynamics(ARM, Platform.station(400e3), law, t, frame="platform")
    for k in rrplane.TERM_NAMES:
        np.testing.assert_array_equal(cols[f"{k}_M1"], r.terms[k].M1)
        np.testing.assert_array_equal(cols[f"{k}_M2"], r.terms[k].M2)
    total = sum(cols[f"{k}_M1"] for k in rrplane.TERM_NAMES)
    np.testing.assert_allclose(total, cols["M1"], atol=1e-12)
    img = mpimg.imread(tmp_path / "t.png")
    assert img.shape[:2] == (540, 1050)  # 7 x 3.6 in at 150 dpi (terms legend and title)


def test_torques_defaults_and_stdout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, stdout, stderr = run(["torques", "--out", "-"])
    assert code == 0, stderr
    lines = stdout.splitlines()
    assert lines[0] == "t (s),M1 (N m),M2 (N m)" and len(lines) == 1 + 1001
    assert stderr.startswith("wrote stdout (1001 samples, inertial frame")
    data = np.loadtxt(io.StringIO(stdout), delimiter=",", skiprows=1)
    t = np.linspace(0.0, 1.0, 1001)  # default: the paper's law, one period, fixed platform
    r = inverse_dynamics(ARM, Platform.fixed(), LAW, t)
    np.testing.assert_array_equal(data[:, 0], t)
    np.testing.assert_array_equal(data[:, 1], r.M1)
    assert list(tmp_path.iterdir()) == []


def test_torques_rotating_default_rate_and_plot(tmp_path: Path) -> None:
    proc = run_module(["torques", "--platform", "rotating", "--samples", "11",
                       "--out", "r.csv", "--plot", "r.png"], tmp_path)
    assert proc.returncode == 0, proc.stderr
    cols = read_columns(tmp_path / "r.csv")
    r = inverse_dynamics(ARM, Platform.rotating(1.0), LAW, np.linspace(0.0, 1.0, 11))
    np.testing.assert_array_equal(cols["M2"], r.M2)
    assert mpimg.imread(tmp_path / "r.png").shape[:2] == (465, 1050)


# --------------------------------------------------------------------------------------------
# help, demo, equations


@pytest.mark.parametrize("command", [[], ["demo"], ["paper"], ["torques"], ["equations"]])
def test_help(command: list[str]) -> None:
    code, stdout, stderr = run([*command, "--help"])
    assert code == 0
    assert stdout.startswith("usage: rrplane")
    assert stderr == ""


def test_help_lists_the_commands() -> None:
    _, stdout, _ = run(["--help"])
    for name in ("demo", "paper", "torques", "equations"):
        assert name in stdout


def test_demo_still_works() -> None:
    code, stdout, _ = run(["demo", "--samples", "201"])
    assert code == 0
    assert "station 400 km" in stdout
    r = inverse_dynamics(ARM, Platform.fixed(), LAW, np.linspace(0.0, 1.0, 201))
    assert f"{peak(r.M1):.6f}" in stdout


def test_equations_text_and_latex() -> None:
    code, stdout, stderr = run(["equations", "--platform", "fixed", "--width", "200"])
    assert code == 0, stderr
    assert "fixed platform" in stdout and "M₁ =" in stdout and "M₂ =" in stdout
    assert "Ω" not in stdout  # no platform rate on a fixed platform
    code, stdout, _ = run(["equations", "--platform", "station", "--latex"])
    assert code == 0
    assert stdout.startswith("\\begin{aligned}") and "\\Omega" in stdout and "g_{h}" in stdout


def test_equations_without_the_symbolic_module(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "rrplane.symbolic", None)
    monkeypatch.delattr(rrplane, "symbolic", raising=False)
    code, stdout, stderr = run(["equations"])
    assert code == 2
    assert stdout == ""
    assert stderr.count("\n") == 1 and stderr.startswith("rrplane equations: error:")


def test_importing_the_cli_is_light() -> None:
    code = ("import sys, rrplane.cli, rrplane.plot; "
            "print(sorted(m for m in ('matplotlib.pyplot', 'sympy', 'xarray') "
            "if m in sys.modules))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.stdout.strip() == "[]", proc.stderr


# --------------------------------------------------------------------------------------------
# errors: status 2, one line on stderr, nothing on stdout, no file

BAD = [
    ["torques", "--platform", "moon", "--out", "x.csv"],
    ["torques", "--samples", "1", "--out", "x.csv"],
    ["torques", "--samples", "many", "--out", "x.csv"],
    ["torques", "--l1", "-1", "--out", "x.csv"],
    ["torques", "--m2", "0", "--out", "x.csv"],
    ["torques", "--A1", "nan", "--out", "x.csv"],
    ["torques", "--omega0", "inf", "--out", "x.csv"],
    ["torques", "--t-end", "0", "--out", "x.csv"],
    ["torques", "--platform", "fixed", "--omega", "1", "--out", "x.csv"],
    ["torques", "--platform", "rotating", "--gravity", "0", "-9.81", "--out", "x.csv"],
    ["torques", "--platform", "station", "--omega", "1", "--out", "x.csv"],
    ["torques", "--platform", "station", "--altitude", "1e5", "--radius", "7e6", "--out", "x.csv"],
    ["torques", "--platform", "station", "--radius", "10", "--out", "x.csv"],
    ["torques", "--platform", "station", "--altitude", "-5", "--out", "x.csv"],
    ["torques", "--platform", "general", "--gravity", "1", "--out", "x.csv"],
    ["torques", "--platform", "general", "--altitude", "1", "--out", "x.csv"],
    ["torques", "--frame", "inertial", "--terms", "--out", "x.csv"],
    ["torques", "--frame", "moving", "--out", "x.csv"],
    ["torques", "--out", "no/such/dir/x.csv"],
    ["torques", "--out", "x.csv", "--plot", "no/such/dir/x.png"],
    ["torques"],
    ["paper", "--omega0", "0"],
    ["paper", "--samples", "1"],
    ["paper", "--altitude", "-1"],
    ["paper", "--out", "x.csv"],  # an existing file, see below
    ["equations", "--platform", "moon"],
    ["equations", "--width", "5"],
    ["demo", "--samples", "0"],
    ["simulate"],
    ["sweep"],
    ["frobnicate"],
    [],
]


@pytest.mark.parametrize("argv", BAD, ids=[" ".join(a) or "(none)" for a in BAD])
def test_bad_options_exit_2_with_one_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, argv: list[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.csv").write_text("")  # for `paper --out x.csv`
    code, stdout, stderr = run(argv)
    assert code == 2
    assert stdout == ""
    assert stderr.count("\n") == 1, stderr
    assert stderr.startswith("rrplane")
    assert ": error: " in stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.csv"]


def test_bad_option_via_python_m(tmp_path: Path) -> None:
    proc = run_module(["torques", "--samples", "1", "--out", "x.csv"], tmp_path)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.splitlines() == [
        "rrplane torques: error: argument --samples: 1 is fewer than 2 samples "
        "(see rrplane torques --help)"
    ]
    proc = run_module(["torques", "--platform", "station", "--radius", "10", "--out", "x.csv"],
                      tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.splitlines() == [
        "rrplane torques: error: radius = 10.0: below the Earth's surface "
        "(radius < earth_radius)"
    ]
    assert list(tmp_path.iterdir()) == []


def test_console_script(tmp_path: Path) -> None:
    # pip installs the script beside the interpreter's other scripts (PATH need not hold them).
    scripts = Path(sysconfig.get_path("scripts"))
    exe = shutil.which("rrplane", path=str(scripts)) or shutil.which("rrplane")
    assert exe is not None, f"the rrplane script is neither in {scripts} nor on PATH"
    proc = subprocess.run([exe, "demo", "--samples", "101"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "fixed" in proc.stdout
    proc = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.startswith("rrplane ")
