"""The README is a front door that works as written.

Every ```python block of README.md runs on its own in a fresh interpreter, in an empty
temporary directory, and exits 0: a block may not lean on a name another block defined. The
README stays at most 150 lines, and its first two ```sh blocks are the two commands CI relies
on: the install-and-run command, and the test command that ``.ci/run`` extracts (the second
block) and that must run both the Rust and the Python suites.

Reference: the README itself (the blocks are run, not compared with anything).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
MAX_LINES = 150
#: Seconds one block may take: each is meant to run in well under 10 s.
TIMEOUT = 120


def fenced(language: str, text: str | None = None) -> list[str]:
    """The bodies of the fenced blocks of ``language`` in the README, in order."""
    text = README.read_text(encoding="utf-8") if text is None else text
    return re.findall(rf"^```{language}\n(.*?)^```$", text, re.S | re.M)


BLOCKS = fenced("python")


def test_readme_has_python_blocks() -> None:
    assert len(BLOCKS) >= 3, "a first result, a design study and a sweep"


@pytest.mark.parametrize("code", BLOCKS, ids=[f"block{i}" for i in range(1, len(BLOCKS) + 1)])
def test_python_block_runs_on_its_own(code: str, tmp_path: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                          text=True, timeout=TIMEOUT, env=env)
    assert done.returncode == 0, f"stdout:\n{done.stdout[-3000:]}\nstderr:\n{done.stderr[-3000:]}"
    assert not list(tmp_path.iterdir()), "a README block wrote files in its working directory"


def test_readme_is_at_most_150_lines() -> None:
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= MAX_LINES, f"README.md has {len(lines)} lines"


def test_the_first_two_shell_blocks_are_install_and_test() -> None:
    sh = [block.strip() for block in fenced("sh")]
    assert len(sh) >= 2
    assert sh[0] in ("pip install . && rrplane paper --out paper",
                     "pip install -v . && rrplane paper --out paper")
    assert "cargo test" in sh[1] and "pytest" in sh[1], sh[1]


def test_ci_runs_the_second_shell_block() -> None:
    """``.ci/run``'s extraction (awk over the ```sh fences) gives the README's test command."""
    awk = r"/^```sh$/{n++; next} /^```$/{if (n==2) exit} n==2"
    try:
        done = subprocess.run(["awk", awk, str(README)], capture_output=True, text=True,
                              check=True)
    except FileNotFoundError:
        pytest.skip("no awk")
    assert done.stdout.strip() == fenced("sh")[1].strip()
    assert awk in (ROOT / ".ci" / "run").read_text(encoding="utf-8")


def test_the_extraction_helper() -> None:
    text = "x\n```python\na = 1\n```\n```sh\nls\n```\n```python\nb = 2\nc = 3\n```\n"
    assert fenced("python", text) == ["a = 1\n", "b = 2\nc = 3\n"]
    assert fenced("sh", text) == ["ls\n"]
