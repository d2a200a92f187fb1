"""The repository is self-contained: no tracked file points outside it, and every citation of
the theory chapter names a section that exists.

Citation format: a section of ``docs/theory.md`` is cited as the section sign (U+00A7)
followed at once by the number that starts one of its headings, e.g. ``docs/theory.md §6.3``
for ``### 6.3 The closed form`` or ``docs/theory.md §11`` for ``## 11. Errata of the paper``
(several as ``§6.3, §7.2`` or ``§6.3 and §7.2``). The sign is kept for that purpose throughout
the repository: every sign followed by a number, in any tracked text file, must resolve to a
heading of ``docs/theory.md``, and a sign followed by anything else is a malformed citation.
The paper's own equation numbers are written ``(28)``, its sections ``section 2.3``.

Outside paths: the spellings of a specification kept outside the repository, absolute paths of
the machines the project was written on, and relative paths that climb out of the checkout.
The patterns are assembled from pieces so that this file does not match them itself.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
THEORY = "docs/theory.md"

#: Text that names something outside the repository.
OUTSIDE = [
    re.compile(re.escape("shared" + "/design")),
    re.compile(re.escape(".." + "/shared")),
    re.compile(re.escape("equations" + ".md")),
    # Absolute paths of the development machines (a command's ``--out /tmp/x`` is fine).
    re.compile(r"(?<![\w.~-])/(?:" + "|".join(["work", "home", "root", "Users", "mnt"]) + r")/"),
    re.compile(r"[A-Za-z]:\\" + "Users"),
]
#: A relative path climbing at least one level (``../x``), resolved against its file's folder.
CLIMB = re.compile(r"(?:\.\./)+[\w.-]+")
#: The section sign, spelled by its code point so that this file's own text cites nothing.
SIGN = "\u00a7"
#: A section citation, the sign and a number ``6`` or ``6.3``; the sign before anything else
#: is malformed.
SECTION = re.compile(SIGN + r"(\d+(?:\.\d+)*)")
MALFORMED = re.compile(SIGN + r"(?!\d)")
#: A numbered heading of docs/theory.md: ``## 7. Title`` or ``### 7.2 Title``.
HEADING = re.compile(r"^(#{1,6})\s+(\d+(?:\.\d+)*)\.?\s+\S")


def tracked_text_files() -> dict[str, str]:
    """Every file ``git ls-files`` lists, by its path, with its text; binary files (a NUL byte,
    or not UTF-8) are skipped."""
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True,
                             check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("not a git checkout (e.g. an sdist): no tracked-file list")
    files = {}
    for name in out.decode().split("\0"):
        if not name or not (ROOT / name).is_file():
            continue
        data = (ROOT / name).read_bytes()
        if b"\0" in data:
            continue
        try:
            files[name] = data.decode("utf-8")
        except UnicodeDecodeError:
            continue
    return files


def theory_sections(text: str) -> list[str]:
    """The section numbers that start the headings of the theory chapter, in order."""
    return [m.group(2) for line in text.splitlines() if (m := HEADING.match(line))]


def outside_references(name: str, text: str) -> list[str]:
    """``path:line: match`` for every reference to a location outside the repository."""
    found = []
    folder = (ROOT / name).parent
    for number, line in enumerate(text.splitlines(), 1):
        hits = [m.group(0) for rx in OUTSIDE for m in rx.finditer(line)]
        for m in CLIMB.finditer(line):
            target = (folder / m.group(0)).resolve()
            if not target.is_relative_to(ROOT):
                hits.append(m.group(0))
        found += [f"{name}:{number}: {h}" for h in hits]
    return found


def bad_citations(name: str, text: str, sections: set[str]) -> list[str]:
    """``path:line: citation`` for every section citation that names no heading of the theory
    chapter, and every malformed one."""
    bad = []
    for number, line in enumerate(text.splitlines(), 1):
        bad += [f"{name}:{number}: {SIGN}{m.group(1)}" for m in SECTION.finditer(line)
                if m.group(1) not in sections]
        bad += [f"{name}:{number}: malformed {line.strip()!r}" for _ in MALFORMED.finditer(line)]
    return bad


def test_no_tracked_file_names_a_path_outside_the_repository() -> None:
    files = tracked_text_files()
    assert "README.md" in files and THEORY in files
    found = [hit for name, text in files.items() for hit in outside_references(name, text)]
    assert not found, "paths outside the repository:\n" + "\n".join(found)


def test_theory_sections_are_numbered_once_under_their_parents() -> None:
    numbers = theory_sections((ROOT / THEORY).read_text(encoding="utf-8"))
    assert len(numbers) == len(set(numbers)), f"duplicate section numbers: {numbers}"
    for n in numbers:
        parent = n.rpartition(".")[0]
        assert not parent or parent in numbers, f"section {n} has no parent section {parent}"
    # The chapter's main parts (the citations in the code rely on them).
    assert {"2.2", "3.1", "6.3", "7.2", "7.4", "9.3", "10.1", "11"} <= set(numbers)


def test_every_section_citation_resolves() -> None:
    files = tracked_text_files()
    sections = set(theory_sections(files[THEORY]))
    bad = [b for name, text in files.items() for b in bad_citations(name, text, sections)]
    assert not bad, f"citations of {THEORY} that name no section:\n" + "\n".join(bad)
    # The code does cite the chapter: the check above had something to check.
    citing = {name for name, text in files.items()
              if name != THEORY and f"{THEORY} {SIGN}" in text}
    assert len(citing) >= 10, sorted(citing)


def test_the_checks_flag_what_they_should() -> None:
    """The helpers on made-up text: a missing section, a malformed sign, each outside path."""
    sections = {"1", "6", "6.3"}
    s = SIGN
    assert not bad_citations("x.py", f"see {THEORY} {s}6.3 and {s}6, {s}1.", sections)
    assert bad_citations("x.py", f"see {THEORY} {s}6.4", sections) == [f"x.py:1: {s}6.4"]
    assert bad_citations("x.py", f"{THEORY} {s}7.", sections) == [f"x.py:1: {s}7"]
    assert len(bad_citations("x.py", f"see {s} 6", sections)) == 1
    for text in ("shared" + "/design/x", ".." + "/shared/x", "equations" + ".md",
                 "/" + "work/main/x", "../" * 3 + "outside"):
        assert outside_references("tests/x.py", text), text
    assert not outside_references("docs/x.md", "[readme](../README.md), --out /tmp/paper")
