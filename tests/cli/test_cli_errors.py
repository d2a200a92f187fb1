"""Class 7 of issue 10 on the command line (and class 2's atomic writes).

A usage error or bad input is exactly one line on stderr with exit status 2; a failure while
running (integration, I/O, memory, anything unexpected) one line with status 1; Ctrl-C one line
with status 130; never a traceback. Every file written goes to a temporary file beside it and
is renamed into place, so a failure (a full disk simulated with RLIMIT_FSIZE, a write error, an
interrupt) leaves no truncated file and keeps an older file as it was.
"""

from __future__ import annotations

import errno
import os
import resource
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from cli_runner import interruptible, run, run_module
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rrplane import _io
from rrplane.cli import commands as cli_commands
from rrplane.cli import simulate as cli_simulate


def _one_error_line(stderr: str, command: str, kind: str = "error") -> str:
    assert "Traceback" not in stderr, stderr
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith(f"rrplane {command}: {kind}: "), stderr
    return lines[0]


def _files(path: Path) -> set[str]:
    """Every name in ``path``, hidden ones (temporary files) included."""
    return {p.name for p in path.iterdir()}


# --------------------------------------------------------------------------------------------
# usage errors and bad input: status 2, one line, nothing written

USAGE = [
    ["torques", "--out", "m.csv", "--plot", "m.txt"],
    ["torques", "--out", "m.csv", "--plot", "m.TXT"],
    ["torques", "--out", "m.csv", "--plot", "figure.docx"],
    ["torques", "--out", "m.csv", "--plot", "m.csv"],
    ["torques", "--out", "m.csv", "--plot", "sub"],  # sub is a directory: sub.png is fine...
    ["simulate", "--out", "m.csv", "--plot", "m.csv.bak"],
    ["simulate", "--out", "m.csv", "--plot", "m."],
    ["torques", "--out", "sub"],  # a directory where the file should go
    ["simulate", "--out", "sub"],
    ["torques", "--out", "m.csv", "--plot", "sub/"],
    ["torques", "--out", "no/such/m.csv"],
    ["torques", "--out", "m.csv", "--samples", "2.5"],
    ["torques", "--out", "m.csv", "--samples", "1"],
    ["torques", "--out", "m.csv", "--l1", "True"],
    ["torques", "--out", "m.csv", "--l1", "1e400"],
    ["torques", "--out", "m.csv", "--omega0", "0x10"],
    ["torques", "--out", "m.csv", "--platform", "station", "--radius", "10"],
    ["torques", "--out", "m.csv", "--platform", "moon"],
    ["torques", "--out", "m.csv", "--frame", "Inertial"],
    ["torques", "--out", "m.csv", "--terms", "--frame", "inertial"],
    ["simulate", "--out", "m.csv", "--max-steps", "2.5"],
    ["simulate", "--out", "m.csv", "--max-steps", "true"],
    ["simulate", "--out", "m.csv", "--rtol", "None"],
    ["simulate", "--out", "m.csv", "--method", "euler"],
    ["simulate", "--out", "m.csv", "--q0", "1", "1j"],
    ["demo", "--samples", "1"],
    ["paper", "--out", "m.csv.file", "--dpi", "0"],
    ["equations", "--width", "5"],
    ["sweep", "missing.toml", "--out", "s.zarr"],
    ["sweep", "bad.toml", "--out", "s.zarr"],
    ["sweep", "unknown.toml", "--out", "s.zarr"],
    ["sweep", "--out", "s.zarr"],
    ["nosuchcommand"],
    [],
]


#: The last bytes of every complete PNG file (its IEND chunk and CRC).
PNG_END = b"IEND\xaeB`\x82"
COMMANDS = ("torques", "simulate", "demo", "paper", "equations", "sweep")


@pytest.fixture
def workdir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    (tmp_path / "bad.toml").write_text("[arm\nl1 = 1\n")
    (tmp_path / "unknown.toml").write_text("[arm]\nlength = 1.0\n")
    return tmp_path


@pytest.mark.parametrize("argv", USAGE, ids=[" ".join(a) or "(nothing)" for a in USAGE])
def test_usage_errors_are_one_line_with_status_2(workdir: Path, argv: list[str]) -> None:
    before = _files(workdir)
    if argv == ["torques", "--out", "m.csv", "--plot", "sub"]:
        # a name without a suffix is the figure name + .png, beside the directory: accepted
        code, stdout, stderr = run(argv)
        assert code == 0, stderr
        assert _files(workdir) == before | {"m.csv", "sub.png"}
        assert stdout.splitlines()[-1] == "wrote sub.png"
        return
    code, stdout, stderr = run(argv)
    assert code == 2, stderr
    command = argv[0] if argv and argv[0] in COMMANDS else None
    if command is not None:
        _one_error_line(stderr, command)
    else:
        assert len(stderr.splitlines()) == 1 and "Traceback" not in stderr, stderr
    assert _files(workdir) == before  # refused before anything was written
    assert list((workdir / "sub").iterdir()) == []


def test_unsupported_plot_suffix_lists_matplotlibs_formats(workdir: Path) -> None:
    code, _, stderr = run(["torques", "--out", "m.csv", "--plot", "m.txt"])
    line = _one_error_line(stderr, "torques")
    assert code == 2
    from matplotlib.backend_bases import FigureCanvasBase

    for ext in FigureCanvasBase.get_supported_filetypes():
        assert f".{ext}" in line
    assert "'.txt'" in line


@pytest.mark.parametrize("name", ["fig", "out/fig", "fig.v2.pdf", "FIG.SVG", "fig.png"])
def test_plot_writes_exactly_the_name_it_prints(workdir: Path, name: str) -> None:
    (workdir / "out").mkdir()
    expected = name if Path(name).suffix.lower() in (".pdf", ".svg", ".png") else name + ".png"
    code, stdout, stderr = run(["torques", "--samples", "50", "--out", "m.csv", "--plot", name])
    assert code == 0, stderr
    assert stdout.splitlines()[-1] == f"wrote {expected}"
    written = workdir / expected
    assert written.is_file() and written.stat().st_size > 0
    head = written.read_bytes()[:8]
    suffix = Path(expected).suffix.lower()
    assert {".png": head.startswith(b"\x89PNG"), ".pdf": head.startswith(b"%PDF"),
            ".svg": b"<" in head}[suffix]
    assert not any(n.startswith(".") for n in _files(workdir))  # no temporary file left


@given(option=st.sampled_from(["--l1", "--m2", "--A1", "--omega0", "--t-end", "--samples"]),
       text=st.one_of(st.sampled_from(["nan", "inf", "-inf", "True", "None", "1e999", "1j",
                                       "0x1p3", "", " ", "1,5", "--"]),
                      st.text(alphabet="abcxyz_!?", min_size=1, max_size=6)))
@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_any_bad_number_is_one_line_status_2(workdir: Path, option: str, text: str) -> None:
    code, _, stderr = run(["torques", "--out", "m.csv", option, text])
    assert code == 2
    assert len(stderr.splitlines()) == 1 and "Traceback" not in stderr, stderr
    assert not (workdir / "m.csv").exists()


def test_python_m_usage_error_has_no_traceback(tmp_path: Path) -> None:
    for args in (["torques", "--out", "m.csv", "--plot", "x.txt"], ["simulate"],
                 ["sweep", "nothing.toml", "--out", "s.zarr"]):
        proc = run_module(args, tmp_path)
        assert proc.returncode == 2, proc.stderr
        _one_error_line(proc.stderr, args[0])
        assert _files(tmp_path) == set()
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    proc = subprocess.run([sys.executable, "-m", "rrplane", "sweep", "nothing.toml", "--out",
                           "s.zarr"], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2
    _one_error_line(proc.stderr, "sweep")


def test_unit_slip_warning_is_one_line(workdir: Path) -> None:
    code, _, stderr = run(["torques", "--out", "m.csv", "--samples", "20", "--platform",
                           "station", "--altitude", "400"])
    assert code == 0
    line = _one_error_line(stderr, "torques", kind="warning")
    assert "altitude is in metres: did you mean 400000 m?" in line


# --------------------------------------------------------------------------------------------
# failures while running: status 1, one line


def test_integration_failure_is_status_1(workdir: Path) -> None:
    code, stdout, stderr = run(["simulate", "--out", "m.csv", "--max-steps", "3"])
    assert code == 1 and stdout == ""
    assert "max_steps = 3 exceeded" in _one_error_line(stderr, "simulate")
    assert _files(workdir) == {"sub", "bad.toml", "unknown.toml"}


@pytest.mark.parametrize(
    ("exc", "status", "needle"),
    [
        (RuntimeError("boom"), 1, "internal error: RuntimeError: boom"),
        (ValueError("raw\nmulti-line"), 1, "internal error: ValueError: raw multi-line"),
        (KeyError("x"), 1, "internal error: KeyError"),
        (MemoryError("Unable to allocate 8 TiB"), 1, "out of memory: Unable to allocate 8 TiB"),
        (MemoryError(), 1, "out of memory"),
        (OSError(errno.ENOSPC, "No space left on device", "m.csv"), 1,
         "m.csv: No space left on device"),
        (KeyboardInterrupt(), 130, "interrupted"),
    ],
    ids=["RuntimeError", "ValueError", "KeyError", "MemoryError", "bare MemoryError", "ENOSPC",
         "Ctrl-C"],
)
def test_every_failure_is_one_line(workdir: Path, monkeypatch: pytest.MonkeyPatch,
                                   exc: BaseException, status: int, needle: str) -> None:
    def fail(*args: Any, **kwargs: Any) -> None:
        raise exc

    monkeypatch.setattr(cli_commands, "inverse_dynamics", fail)
    code, _, stderr = run(["torques", "--out", "m.csv"])
    assert code == status
    assert "Traceback" not in stderr and len(stderr.splitlines()) == 1, stderr
    assert needle in stderr
    assert not (workdir / "m.csv").exists()


def _limited(fsize: int | None = None, address_space: int | None = None) -> Any:
    def limit() -> None:
        if fsize is not None:  # a full disk: writes beyond fsize fail with EFBIG, not a signal
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
        if address_space is not None:
            resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))

    return limit


def _run_limited(args: list[str], cwd: Path, **limits: int) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "DISPLAY")}
    return subprocess.run([sys.executable, "-m", "rrplane", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300,
                          preexec_fn=_limited(**limits))


def test_memory_error_is_status_1(tmp_path: Path) -> None:
    proc = _run_limited(["torques", "--out", "m.csv", "--samples", str(10**11)], tmp_path,
                        address_space=4 << 30)
    assert proc.returncode == 1, proc.stderr
    assert "out of memory" in _one_error_line(proc.stderr, "torques")
    assert _files(tmp_path) == set()


# --------------------------------------------------------------------------------------------
# atomic writes


@pytest.mark.parametrize(
    ("args", "target"),
    [
        (["torques", "--out", "m.csv"], "m.csv"),  # 1001 rows: ~70 kB of CSV
        (["simulate", "--out", "m.csv", "--samples", "2001"], "m.csv"),
        (["torques", "--samples", "40", "--out", "small.csv", "--plot", "m.png"], "m.png"),
        (["torques", "--samples", "40", "--out", "small.csv", "--plot", "m.pdf"], "m.pdf"),
    ],
    ids=["torques csv", "simulate csv", "png", "pdf"],
)
def test_full_disk_leaves_no_partial_file(tmp_path: Path, args: list[str], target: str) -> None:
    old = b"t,M1,M2\nan older complete file\n"
    (tmp_path / target).write_bytes(old)
    proc = _run_limited(args, tmp_path, fsize=16_000)
    assert proc.returncode == 1, proc.stderr
    line = _one_error_line(proc.stderr, args[0])
    assert f"{target}: File too large" in line
    assert (tmp_path / target).read_bytes() == old  # the older file, untouched
    assert not any(n.startswith(".") for n in _files(tmp_path))  # no temporary file left
    if "small.csv" in args:  # written completely before the figure failed
        rows = np.loadtxt(tmp_path / "small.csv", delimiter=",", skiprows=1)
        assert rows.shape == (40, 3)


def test_paper_on_a_full_disk_leaves_no_partial_file(tmp_path: Path) -> None:
    """Small figures (--dpi 10) fit under the limit, the markdown report does not: the file
    that failed is not there at all, the ones before it are complete."""
    proc = _run_limited(["paper", "--out", "report", "--samples", "201", "--dpi", "10"],
                        tmp_path, fsize=9_000)
    assert proc.returncode == 1, proc.stderr
    # matplotlib warns that such small figures cannot be laid out: one line per warning
    lines = proc.stderr.splitlines()
    assert all(w.startswith("rrplane paper: warning: ") for w in lines[:-1]), proc.stderr
    line = _one_error_line(lines[-1], "paper")
    assert line.endswith(": File too large"), line
    failed = Path(line.removeprefix("rrplane paper: error: ").removesuffix(": File too large"))
    assert failed.parent.name == "report", line
    report = tmp_path / "report"
    assert not (report / failed.name).exists(), f"{failed.name} left behind"
    written = [Path(w.removeprefix("wrote ")).name for w in proc.stdout.splitlines()
               if w.startswith("wrote ")]
    assert _files(report) == set(written)  # exactly the files reported, no temporary ones
    for name in written:
        data = (report / name).read_bytes()
        assert data.endswith(PNG_END) if name.endswith(".png") else data.endswith(b"\n")


def test_interrupted_paper_is_130_and_leaves_no_partial_file(tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "DISPLAY")}
    proc = subprocess.Popen([sys.executable, "-m", "rrplane", "paper", "--out", "report",
                             "--samples", "201"], cwd=tmp_path, env=env, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=interruptible)
    assert proc.stdout is not None
    first = proc.stdout.readline()  # the first figure is written: now in the middle
    assert first.startswith("wrote "), first
    proc.send_signal(signal.SIGINT)
    try:
        _, stderr = proc.communicate(timeout=120)
    finally:
        proc.kill()
    if proc.returncode == 0:  # finished before the signal landed: nothing to check
        pytest.skip("rrplane paper finished before the interrupt")
    assert proc.returncode == 130, stderr
    assert stderr.strip() == "rrplane paper: interrupted", stderr
    for path in (tmp_path / "report").iterdir():
        assert not path.name.startswith("."), path
        if path.suffix == ".png":
            assert path.read_bytes().endswith(PNG_END), f"{path} is truncated"


def test_write_error_midway_removes_the_temporary_file(
    workdir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real = np.savetxt

    def half_then_enospc(f: Any, table: np.ndarray, **kwargs: Any) -> None:
        real(f, table[: len(table) // 2], **kwargs)
        f.flush()
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savetxt", half_then_enospc)
    code, _, stderr = run(["torques", "--out", "m.csv"])
    assert code == 1
    assert "m.csv: No space left on device" in _one_error_line(stderr, "torques")
    assert _files(workdir) == {"sub", "bad.toml", "unknown.toml"}


def test_failed_rename_removes_the_temporary_file(
    workdir: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def refuse(src: Any, dst: Any) -> None:
        raise OSError(errno.EXDEV, "Invalid cross-device link")

    monkeypatch.setattr(_io.os, "replace", refuse)
    code, _, stderr = run(["torques", "--out", "m.csv"])
    assert code == 1
    assert "m.csv: Invalid cross-device link" in _one_error_line(stderr, "torques")
    assert _files(workdir) == {"sub", "bad.toml", "unknown.toml"}


def test_atomic_path_keeps_mode_and_writes_devices_in_place(tmp_path: Path) -> None:
    target = tmp_path / "kept.csv"
    target.write_text("old")
    target.chmod(0o640)
    _io.write_text(target, "new")
    assert target.read_text() == "new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    fresh = tmp_path / "fresh.md"
    _io.write_text(fresh, "x")
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(fresh.stat().st_mode) == 0o666 & ~umask
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    _io.write_text(link, "via link")
    assert link.is_symlink() and target.read_text() == "via link"
    with pytest.raises(RuntimeError), _io.atomic_open(target) as f:
        f.write("half")
        raise RuntimeError("stop")
    assert target.read_text() == "via link"
    assert _files(tmp_path) == {"kept.csv", "fresh.md", "link.csv"}
    _io.write_text(os.devnull, "discarded")  # a device is written in place, never replaced
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_out_to_a_device_writes_in_place(workdir: Path) -> None:
    code, _, stderr = run(["torques", "--samples", "20", "--out", os.devnull])
    assert code == 0, stderr
    assert stat.S_ISCHR(os.stat(os.devnull).st_mode)


def test_interrupt_before_any_output_is_130(workdir: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    t0 = time.monotonic()

    def interrupted(*args: Any, **kwargs: Any) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(cli_simulate, "simulate", interrupted)
    code, stdout, stderr = run(["simulate", "--out", "m.csv"])
    assert code == 130 and stdout == ""
    assert stderr == "rrplane simulate: interrupted\n"
    assert time.monotonic() - t0 < 60
