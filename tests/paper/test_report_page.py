"""``rrplane paper``'s index.html, opened in a real browser (headless Chromium via Selenium).

The page must load with no console errors, every image must load (naturalWidth > 0), every
table must have the rows of the file it shows, and a screenshot is written as a test artifact
(``$RRPLANE_TEST_ARTIFACTS``, default ``target/test-artifacts`` in the repository).

Reference: the files ``rrplane paper`` wrote beside the page (CSV rows, markdown table rows,
the PNGs), read here with the standard library; the browser is the independent renderer.
Needs Chromium and chromedriver: ``sh tools/install-browser`` (the README's test command runs
it) installs both from the Debian packages. Without them the test fails saying so.
"""

from __future__ import annotations

import csv
import os
import re
import shutil
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

from rrplane.paper import html as page  # noqa: E402
from rrplane.paper import write_report  # noqa: E402
from rrplane.paper.cases import OUTPUTS  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
INSTALL = ("install them with `sh tools/install-browser` (Debian: apt-get install chromium "
           "chromium-driver)")


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    write_report(out, samples=201, echo=lambda s: None)
    return out


@pytest.fixture(scope="module")
def browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_path = shutil.which("chromedriver")
    if chromium is None or driver_path is None:
        pytest.fail(f"the report-page test needs Chromium and chromedriver: {INSTALL}")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:  # pragma: no cover - selenium is a test dependency
        pytest.fail('the report-page test needs selenium: pip install ".[test]"')
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1200,1600", "--allow-file-access-from-files"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(driver_path))
    driver.set_page_load_timeout(60)
    yield driver
    driver.quit()


def md_table_rows(text: str) -> list[int]:
    """Body rows of each pipe table in a markdown file."""
    counts: list[int] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("|") and i + 1 < len(lines) and \
                re.match(r"^\|\s*:?-{3,}", lines[i + 1]):
            n = 0
            i += 2
            while i < len(lines) and lines[i].startswith("|"):
                n += 1
                i += 1
            counts.append(n)
        else:
            i += 1
    return counts


def test_the_page_loads_with_every_image_and_table(report_dir: Path, browser) -> None:
    index = report_dir / "index.html"
    assert index.is_file()
    browser.get(index.as_uri())
    assert browser.title.startswith("rrplane")
    # every image finished loading and decoded to a picture
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, "
        "i.naturalWidth, i.naturalHeight])")
    pngs = sorted(p.name for p in report_dir.glob("*.png"))
    assert sorted(src for src, *_ in images) == pngs and len(pngs) >= 8
    for src, complete, width, height in images:
        assert complete and width > 0 and height > 0, src
    # every table has the rows of the file it shows, in the page's order
    rows = browser.execute_script(
        "return Array.from(document.querySelectorAll('table')).map(t => "
        "[t.closest('section').id, t.tBodies[0].rows.length, t.tHead.rows[0].cells.length])")
    expected: list[tuple[str, int, int]] = [("parameters", 6, 2)]
    for name in OUTPUTS:  # the page shows the tables in the order the report wrote them
        anchor = name.replace(".", "-")
        if name.endswith(".csv"):
            with (report_dir / name).open(newline="") as f:
                table = list(csv.reader(f))
            expected.append((anchor, len(table) - 1, len(table[0])))
        elif name.endswith(".md"):
            text = (report_dir / name).read_text(encoding="utf-8")
            expected += [(anchor, n, -1) for n in md_table_rows(text)]
    assert {"peaks-csv", "equivalence-csv", "conclusions-md"} <= {a for a, _, _ in expected}
    assert [(s, n) for s, n, _ in rows] == [(s, n) for s, n, _ in expected]
    for (s, _, cells), (_, _, want) in zip(rows, expected):
        if want >= 0:
            assert cells == want, s
    # units in the table headers
    heads = browser.execute_script(
        "return Array.from(document.querySelectorAll('#peaks-csv th')).map(c => c.textContent)")
    assert heads == ["case", "omega (rad/s)", "M1_peak (N m)", "M2_peak (N m)"]
    # no console errors (a missing image or a script error would be one)
    errors = [e for e in browser.get_log("browser") if e.get("level") == "SEVERE"]
    assert errors == []
    artifacts = Path(os.environ.get("RRPLANE_TEST_ARTIFACTS", ROOT / "target" / "test-artifacts"))
    artifacts.mkdir(parents=True, exist_ok=True)
    shot = artifacts / "report-page.png"
    assert browser.save_screenshot(str(shot))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_missing_image_is_a_console_error(report_dir: Path, browser, tmp_path: Path) -> None:
    """The check above can fail: the same page with one figure removed logs an error and
    reports naturalWidth 0 for it."""
    copy = tmp_path / "copy"
    shutil.copytree(report_dir, copy)
    (copy / "fig7_torques.png").unlink()
    browser.get((copy / "index.html").as_uri())
    widths = dict(browser.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.naturalWidth])"))
    assert widths["fig7_torques.png"] == 0 and widths["fig4_angles.png"] > 0
    errors = [e for e in browser.get_log("browser") if e.get("level") == "SEVERE"]
    assert any("fig7_torques.png" in e.get("message", "") for e in errors)


def test_markdown_subset() -> None:
    text = ("# Title\n\nA paragraph with `code <b>` and\na second line.\n\n## Part\n\n"
            "- one `x`\n- two\n  continued\n\n| a | b \\| c |\n|---|---|\n| 1 | 2 |\n| 3 | 4 |\n")
    out = page.markdown_to_html(text)
    assert "<h2>Title</h2>" in out and "<h3>Part</h3>" in out
    assert "<p>A paragraph with <code>code &lt;b&gt;</code> and a second line.</p>" in out
    assert "<li>one <code>x</code></li>" in out and "<li>two continued</li>" in out
    assert "<th>b | c</th>" in out and out.count("<tr>") == 3
