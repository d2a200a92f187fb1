"""Everything documented runs as written (issue 25, item 3).

Every Python block of the user guide (``docs/guide/*.rst``), of ``docs/getting-started.rst``
and of the markdown pages ``docs/*.md`` runs, a page's blocks in order in one fresh interpreter
(a later block may use an earlier block's names, as a reader would), in an empty temporary
directory, with ``MPLBACKEND=Agg``. Every ``rrplane ...`` command of those pages and of
README.md runs in its own empty temporary directory and exits 0: the lines of shell blocks
(rst ``::`` literal blocks, ``.. code-block:: sh``/``bash``/``console``, fenced ```sh), the
``rrplane`` step of a ``&&`` chain (``pip install . && rrplane paper ...``), and, in README.md
and the rst pages, inline code spans that are complete commands (a command and at least one
argument). (README's Python blocks each run on their own:
tests/package/test_readme.py.)

Nothing is skipped silently. A Python block that is deliberately not runnable (a Dask cluster's
address, a signature) is marked just before it, ``.. not-run: REASON`` in rst or
``<!-- not-run: REASON -->`` in markdown, or written in another language (``text``); every
fenced or ``code-block`` block must have a language the test knows. An inline span that is a
synopsis (``rrplane sweep CONFIG.toml --out results.zarr [--scheduler ADDRESS]``: an
upper-case placeholder, brackets, braces, ``|`` or ``...``) or a command's bare name
(``rrplane size``) is not a command; a synopsis in a shell block is an error (write it as
``text``). The test counts
what it ran and asserts minimums, so it cannot pass by running nothing.

Reference: the documentation itself (the blocks and commands are run, not compared).
"""

from __future__ import annotations

import json
import os
import re
import shlex
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
#: The pages whose Python blocks run (theory.md has math, no code; it is scanned all the same).
PAGES = sorted(DOCS.glob("guide/*.rst")) + [DOCS / "getting-started.rst"] + sorted(
    DOCS.glob("*.md"))
#: Pages scanned for commands only (their Python blocks: test_readme.py).
COMMAND_ONLY = [ROOT / "README.md"]
#: Seconds a page's blocks, or one command, may take.
TIMEOUT = 300

PYTHON = {"python", "py", "python3"}
SHELL = {"sh", "bash", "console", "shell"}
#: Languages that are never run: data, listings and synopses.
INERT = {"text", "toml", "none", "ini", "json", "csv", "latex", "math", "rst", "md"}
#: An rst directive whose body is Python source (matplotlib's plot directive).
PLOT = "plot"


@dataclass(frozen=True)
class Block:
    page: str
    line: int  # 1-based line of the block's first line of code
    language: str  # "python", "shell", or an inert language
    code: str
    not_run: str | None  # the reason given by a ``not-run`` marker


def _dedent(lines: list[str]) -> str:
    body = [ln for ln in lines]
    while body and not body[-1].strip():
        body.pop()
    indent = min((len(ln) - len(ln.lstrip()) for ln in body if ln.strip()), default=0)
    return "\n".join(ln[indent:] for ln in body) + "\n"


#: A block that starts at a line: its code's lines ``[start, stop)`` (0-based) and language, or
#: None when it has no code; and the line the scan resumes at.
Found = tuple[tuple[int, int, str] | None, int]


def _scan(page: str, text: str, mark: str,
          block_at: Callable[[list[str], int], Found | None]) -> list[Block]:
    """The code blocks of a page: ``block_at(lines, i)`` finds the block that starts at line
    ``i``, if any. A ``not-run`` marker (the pattern ``mark``, its group the reason) applies to
    the next block when only blank lines come between."""
    lines = text.splitlines()
    blocks: list[Block] = []
    marker: str | None = None
    i = 0
    while i < len(lines):
        stripped = lines[i].strip()
        m_mark = re.match(mark, stripped)
        if m_mark:
            marker = m_mark.group(1) or "(no reason)"
            i += 1
            continue
        found = block_at(lines, i)
        if found is not None:
            code, i = found
            if code is not None:
                start, stop, language = code
                blocks.append(Block(page, start + 1, language, _dedent(lines[start:stop]),
                                    marker))
            marker = None
            continue
        if stripped:
            marker = None
        i += 1
    return blocks


def _rst_block_at(lines: list[str], i: int) -> Found | None:
    """A code-block, code, sourcecode or plot directive, or a ``::`` literal block, at line i."""
    line = lines[i]
    stripped = line.strip()
    directive = re.match(r"^(\s*)\.\. (code-block|code|sourcecode|plot)::\s*(\S*)", line)
    literal = not directive and stripped.endswith("::") and not stripped.startswith("..")
    if not (directive or literal):
        return None
    base = len(line) - len(line.lstrip())
    if directive:
        kind = directive.group(2)
        language = PLOT if kind == PLOT else (directive.group(3) or "")
    else:
        language = "literal"
    j = i + 1
    # options (":include-source: true") and blank lines before the body
    while j < len(lines) and (not lines[j].strip() or (
            directive and lines[j].strip().startswith(":")
            and len(lines[j]) - len(lines[j].lstrip()) > base)):
        j += 1
    start = j
    while j < len(lines) and (not lines[j].strip()
                              or len(lines[j]) - len(lines[j].lstrip()) > base):
        j += 1
    if start == j:
        return None, j
    return (start, j, "python" if language == PLOT else language), j


def _md_block_at(lines: list[str], i: int) -> Found | None:
    """A fenced block (its language after the opening fence) at line i."""
    fence = re.match(r"^(\s*)```(\S*)\s*$", lines[i])
    if not fence:
        return None
    j = i + 1
    while j < len(lines) and lines[j].strip() != "```":
        j += 1
    return (i + 1, j, fence.group(2)), j + 1


def _rst_blocks(page: str, text: str) -> list[Block]:
    return _scan(page, text, r"^\.\. not-run:\s*(.*)$", _rst_block_at)


def _md_blocks(page: str, text: str) -> list[Block]:
    return _scan(page, text, r"^<!--\s*not-run:\s*(.*?)\s*-->$", _md_block_at)


def blocks_of(path: Path) -> list[Block]:
    text = path.read_text(encoding="utf-8")
    page = str(path.relative_to(ROOT))
    return _rst_blocks(page, text) if path.suffix == ".rst" else _md_blocks(page, text)


PLACEHOLDER = re.compile(r"\.\.\.|[\[\]{}|<>]|(?<![-\w])[A-Z][A-Z0-9_]*(?:\.\w+)?(?![\w-])")


def _rrplane_steps(line: str) -> list[str]:
    """The ``rrplane ...`` steps of one shell line (``a && rrplane b`` gives ``rrplane b``)."""
    line = line.strip().removeprefix("$ ").strip()
    return [s.strip() for s in line.split("&&") if s.strip().startswith("rrplane ")]


def commands_of(path: Path) -> list[tuple[str, int, str]]:
    """``(page, line, command)`` for every runnable ``rrplane`` command of a page."""
    page = str(path.relative_to(ROOT))
    found = []
    for b in blocks_of(path):
        if b.language in SHELL or b.language == "literal":
            for k, line in enumerate(b.code.splitlines()):
                for step in _rrplane_steps(line):
                    found.append((page, b.line + k, step))
    if path.suffix == ".md" and path != ROOT / "README.md":
        return found  # the markdown pages' inline spans are fragments (``--wrt m2,omega``)
    text = path.read_text(encoding="utf-8")
    for m in re.finditer(r"``(rrplane [^`]+)``|(?<!`)`(rrplane [^`]+)`(?!`)", text):
        span = " ".join((m.group(1) or m.group(2)).split())
        if PLACEHOLDER.search(span.removeprefix("rrplane ")) or len(span.split()) < 3:
            continue  # a synopsis or a command's name (``rrplane size``), not a command
        found.append((page, text.count("\n", 0, m.start()) + 1, span))
    return found


def _known_language(b: Block) -> bool:
    return b.language in PYTHON | SHELL | INERT | {"literal"}


ALL_BLOCKS = [b for p in PAGES for b in blocks_of(p)]
RUN_PAGES = {p: [b for b in blocks_of(p) if b.language in PYTHON and b.not_run is None]
             for p in PAGES}
RUN_PAGES = {p: bs for p, bs in RUN_PAGES.items() if bs}
COMMANDS: dict[str, list[tuple[str, int]]] = {}
for _p in PAGES + COMMAND_ONLY:
    for _page, _line, _cmd in commands_of(_p):
        COMMANDS.setdefault(_cmd, []).append((_page, _line))


def _env() -> dict[str, str]:
    """The environment of a block or command: the installed rrplane (the checkout's python/
    folder holds no built extension after ``pip install .``, so it must not come first)."""
    return {**os.environ, "MPLBACKEND": "Agg"}


def test_every_block_has_a_known_language() -> None:
    unknown = [(b.page, b.line, b.language) for b in ALL_BLOCKS if not _known_language(b)]
    assert not unknown, f"blocks in a language the test neither runs nor knows: {unknown}"


def test_literal_blocks_are_commands() -> None:
    """An rst ``::`` block is a shell command (``rrplane ...``); Python uses code-block."""
    stray = [(b.page, b.line) for b in ALL_BLOCKS if b.language == "literal"
             and b.not_run is None and not all(
                 _rrplane_steps(ln) for ln in b.code.splitlines() if ln.strip())]
    assert not stray, f"literal blocks that are not rrplane commands: {stray}"


def test_the_test_runs_something() -> None:
    """Minimums, so that a broken extraction cannot pass by running nothing."""
    python = sum(len(bs) for bs in RUN_PAGES.values())
    assert python >= 25, python
    assert len(RUN_PAGES) >= 11, sorted(str(p) for p in RUN_PAGES)
    assert len(COMMANDS) >= 4, sorted(COMMANDS)  # distinct commands; each runs once
    assert sum(len(where) for where in COMMANDS.values()) >= 5, COMMANDS
    marked = [b for b in ALL_BLOCKS if b.language in PYTHON and b.not_run is not None]
    assert all(b.not_run != "(no reason)" for b in marked), "a not-run marker needs a reason"


_DRIVER = r"""
import json, sys, traceback
blocks = json.load(open(sys.argv[1], encoding="utf-8"))
namespace = {"__name__": "__main__"}
for b in blocks:
    code = compile(b["code"], f"{b['page']}:{b['line']}", "exec")
    try:
        exec(code, namespace)
    except BaseException:
        traceback.print_exc()
        print(f"FAILED: the block at {b['page']}:{b['line']}", file=sys.stderr)
        raise SystemExit(1)
    print(f"ran the block at {b['page']}:{b['line']}", file=sys.stderr)
"""


@pytest.mark.parametrize("page", list(RUN_PAGES), ids=[p.stem for p in RUN_PAGES])
def test_python_blocks_of_a_page_run_in_order(page: Path, tmp_path: Path) -> None:
    work = tmp_path / "work"
    work.mkdir()
    spec = tmp_path / "blocks.json"
    spec.write_text(json.dumps([b.__dict__ for b in RUN_PAGES[page]]), encoding="utf-8")
    driver = tmp_path / "driver.py"
    driver.write_text(_DRIVER, encoding="utf-8")
    done = subprocess.run([sys.executable, str(driver), str(spec)], cwd=work,
                          capture_output=True, text=True, timeout=TIMEOUT, env=_env())
    assert done.returncode == 0, f"stdout:\n{done.stdout[-3000:]}\nstderr:\n{done.stderr[-4000:]}"


@pytest.mark.parametrize("command", list(COMMANDS), ids=[f"cmd{i}" for i in range(len(COMMANDS))])
def test_documented_command_runs(command: str, tmp_path: Path) -> None:
    argv = shlex.split(command)
    assert argv[0] == "rrplane"
    done = subprocess.run([sys.executable, "-m", "rrplane", *argv[1:]], cwd=tmp_path,
                          capture_output=True, text=True, timeout=TIMEOUT, env=_env())
    where = ", ".join(f"{p}:{n}" for p, n in COMMANDS[command])
    assert done.returncode == 0, (f"{command} ({where}) exited {done.returncode}:\n"
                                  f"{done.stderr[-3000:]}")


def test_the_extraction() -> None:
    rst = ("Text::\n\n   rrplane demo\n\n.. not-run: needs a cluster\n\n.. code-block:: python\n\n"
           "   x = 1\n\n   y = 2\n\nMore.\n\n.. plot::\n   :include-source: true\n\n   z = 3\n")
    got = _rst_blocks("p.rst", rst)
    assert [(b.language, b.code, b.not_run) for b in got] == [
        ("literal", "rrplane demo\n", None), ("python", "x = 1\n\ny = 2\n", "needs a cluster"),
        ("python", "z = 3\n", None)]
    md = "<!-- not-run: a signature -->\n```python\nf(x)\n```\n\n```sh\nrrplane demo\n```\n"
    assert [(b.language, b.code, b.not_run) for b in _md_blocks("p.md", md)] == [
        ("python", "f(x)\n", "a signature"), ("sh", "rrplane demo\n", None)]
    assert _rrplane_steps("pip install -v . && rrplane paper --out paper") == [
        "rrplane paper --out paper"]
    assert PLACEHOLDER.search("sweep CONFIG.toml --out results.zarr")
    assert PLACEHOLDER.search("size ...")
    assert not PLACEHOLDER.search("optimize --platform rotating --omega 0.5 --A1 1 --A2 -0.8")
