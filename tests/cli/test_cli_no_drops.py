"""Issue 25 items 9 and 11 on the command line: no option is dropped silently (``rrplane size
--config`` with the design's options refuses them), no option value or configuration entry is
an "internal error" (oversized counts, a malformed ``--scheduler``), a missing ``--config`` is
bad input (status 2) as for ``sweep``, a warning is printed once, and every ``--help`` states
the exit statuses. In-process through :func:`rrplane.cli.main`.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from rrplane.cli import main
from rrplane.cli.app import EXIT_HELP, build_parser

DRIVES = "[drives]\ntorque_max1 = 50.0\ntorque_max2 = 50.0\n"
GRID = "[t]\ncount = 21\n[grid]\nm2 = [0.5, 1.0]\n"


def _status(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    rc = main(argv)
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return rc, out, err


def _usage(capsys: pytest.CaptureFixture[str], argv: list[str], match: str) -> str:
    rc, _, err = _status(capsys, argv)
    lines = [ln for ln in err.splitlines() if ": warning: " not in ln]
    assert rc == 2 and len(lines) == 1, err
    assert match in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("option", [["--l1", "5"], ["--platform", "fixed"], ["--omega", "2"],
                                    ["--omega-dot", "1"], ["--duration", "1"], ["--A1", "1"],
                                    ["--gear1", "10"], ["--gravity", "0", "-9.81"],
                                    ["--profile", "poly345"], ["--payload", "0.5"]])
def test_size_refuses_the_designs_options_with_config(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str],
                                                      option: list[str]) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text(DRIVES)
    # before: exit 0 with the file's arm and platform, the option dropped
    _usage(capsys, ["size", "--config", str(cfg), *option], f"{option[0]}: not with --config")


def test_size_with_config_alone_or_options_alone_still_answers(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text("[arm]\nl1 = 1.2\n" + DRIVES)
    rc, from_file, _ = _status(capsys, ["size", "--config", str(cfg), "--samples", "201"])
    assert rc == 0 and "shortest" in from_file
    rc, from_options, _ = _status(capsys, ["size", "--l1", "1.2", "--torque-max1", "50",
                                           "--torque-max2", "50", "--samples", "201"])
    assert rc == 0 and from_options == from_file
    rc, defaults, _ = _status(capsys, ["size", "--torque-max1", "50", "--torque-max2", "50",
                                       "--samples", "201"])
    assert rc == 0 and defaults != from_file  # --l1 applied, and its default when not given


def test_size_refuses_a_configs_grid(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text(DRIVES + GRID)
    _usage(capsys, ["size", "--config", str(cfg)], "[grid] (m2) does not apply")


@pytest.mark.parametrize("argv", [["size", "--config", "{tmp}/nope.toml"],
                                  ["sweep", "{tmp}/nope.toml", "--out", "{tmp}/s.zarr"]])
def test_a_missing_config_is_bad_input_for_every_command(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    _usage(capsys, [a.replace("{tmp}", str(tmp_path)) for a in argv], "cannot read")


@pytest.mark.parametrize("argv", [
    ["torques", "--out", "{tmp}/a.csv", "--samples", str(2**63)],
    ["demo", "--samples", str(2**63)],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "9" * 30],
    ["optimize", "--knots", str(2**63)],
    ["size", "--torque-max1", "5", "--samples", str(2**41)],
    ["paper", "--out", "{tmp}/p", "--dpi", "1e30"],
    ["animate", "--out", "{tmp}/a.gif", "--dpi", "5e-324"],
])
def test_oversized_values_are_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                           argv: list[str]) -> None:
    _usage(capsys, [a.replace("{tmp}", str(tmp_path)) for a in argv], "error: argument")


@pytest.mark.parametrize("toml", [GRID.replace("count = 21", f"count = {2**63}"),
                                  GRID.replace("[0.5, 1.0]", f"{{start = 1, stop = 2, num = "
                                                             f"{2**63}}}"),
                                  f"chunk_size = {2**64}\n" + GRID])
def test_oversized_config_counts_are_usage_errors(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str],
                                                  toml: str) -> None:
    (tmp_path / "c.toml").write_text(toml)
    _usage(capsys, ["sweep", str(tmp_path / "c.toml"), "--out", str(tmp_path / "s.zarr"),
                    "--no-progress"], "is too large (at most 2**40")


@pytest.mark.parametrize(("option", "match"), [
    (["--scheduler", "::::"], "not a scheduler address"),
    (["--scheduler", "tcp://["], "not a scheduler address"),
    (["--scheduler", ""], "--scheduler ''"),
    (["--wrt", ""], "--wrt ''"),
    (["--wrt", " , "], "--wrt ''"),
])
def test_bad_sweep_options_are_usage_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                            option: list[str], match: str) -> None:
    (tmp_path / "c.toml").write_text(GRID)
    _usage(capsys, ["sweep", str(tmp_path / "c.toml"), "--out", str(tmp_path / "s.zarr"),
                    "--no-progress", *option], match)
    assert not (tmp_path / "s.zarr").exists()


def test_a_warning_is_printed_once(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "c.toml").write_text('[platform]\nkind = "station"\n[t]\ncount = 21\n'
                                     "[grid]\naltitude = [400.0, 500.0]\n")
    rc, _, err = _status(capsys, ["sweep", str(tmp_path / "c.toml"), "--out",
                                  str(tmp_path / "s.zarr"), "--no-progress"])
    warnings = [ln for ln in err.splitlines() if ": warning: " in ln]
    assert rc == 0 and warnings and len(warnings) == len(set(warnings)), err


def test_every_help_states_the_exit_statuses() -> None:
    parser = build_parser()
    sub = next(a for a in parser._actions if hasattr(a, "choices") and a.dest == "command")
    for p in (parser, *sub.choices.values()):
        assert p.epilog == EXIT_HELP
    for status in ("0 on success", "2 for a usage error", "1 for a failure", "130 for Ctrl-C"):
        assert status in EXIT_HELP
