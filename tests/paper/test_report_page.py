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
from html.parser import HTMLParser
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
        if name in page.SHOWN_BY:
            continue  # its table is the markdown page's (one loads table)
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


# --------------------------------------------------------------------------------------------
# the page's numbers, figures and tables, and the CSVs, read with the standard library


class Sections(HTMLParser):
    """Per ``<section>``: its paragraphs' text, its images, its tables' cells."""

    def __init__(self) -> None:
        super().__init__()
        self.sections: dict[str, dict[str, list]] = {}
        self.now: str | None = None
        self.where: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self.now = a["id"]
            self.sections[self.now] = {"p": [], "img": [], "td": [], "table": []}
        elif self.now is not None:
            if tag == "img":
                self.sections[self.now]["img"].append(a["src"])
            elif tag == "table":
                self.sections[self.now]["table"].append(a)
            elif tag in ("p", "li", "td"):
                self.sections[self.now][tag if tag != "li" else "p"].append("")
        self.where.append(tag)

    def handle_endtag(self, tag):
        if tag == "section":
            self.now = None
        if self.where:
            self.where.pop()

    def handle_data(self, data):
        if self.now is None:
            return
        for tag in reversed(self.where):
            if tag in ("p", "li", "td"):
                key = "p" if tag == "li" else tag
                self.sections[self.now][key][-1] += data
                break
            if tag in ("figcaption", "figure"):
                break


NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def significant(text: str) -> int:
    mantissa = text.lstrip("+-").split("e")[0].split("E")[0].replace(".", "").lstrip("0")
    return len(mantissa.rstrip("0")) if "." not in text.split("e")[0] else len(mantissa)


def parsed(report_dir: Path) -> dict[str, dict[str, list]]:
    parser = Sections()
    parser.feed((report_dir / "index.html").read_text(encoding="utf-8"))
    return parser.sections


def test_table_numbers_have_at_most_six_significant_digits(report_dir: Path) -> None:
    cells = [c.strip() for sec in parsed(report_dir).values() for c in sec["td"]]
    numbers = [c for c in cells if NUMBER.match(c)]
    assert len(numbers) > 50
    long = [c for c in numbers if significant(c) > 6]
    assert long == []
    assert not any(re.fullmatch(r"-0(\.0*)?(e[+-]?\d+)?", c) for c in numbers)
    # the CSVs keep full precision: some field has more than six digits
    fields = [f for p in report_dir.glob("*.csv") for row in csv.reader(p.open())
              for f in row if NUMBER.match(f)]
    assert any(significant(f) > 6 for f in fields)


def test_each_figure_is_in_the_section_that_discusses_it(report_dir: Path) -> None:
    sections = parsed(report_dir)
    pngs = sorted(p.name for p in report_dir.glob("*.png"))
    seen = []
    for sid, sec in sections.items():
        text = " ".join(sec["p"])
        for src in sec["img"]:
            seen.append(src)
            assert src in text, (src, sid)  # a paragraph of the same section names it
    assert sorted(seen) == pngs


def test_one_loads_table(report_dir: Path) -> None:
    html = (report_dir / "index.html").read_text(encoding="utf-8")
    heads = re.findall(r"<thead><tr>(.*?)</tr></thead>", html)
    loads = [h for h in heads if "M0" in h]
    assert len(loads) == 1
    assert 'href="loads.csv"' in html  # the full-precision file is linked


def check_csv(path: Path) -> None:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    for h, column in zip(header, zip(*rows[1:])):
        if all(NUMBER.match(v) for v in column):  # a numeric column names its unit
            assert re.search(r"\([^()]+\)$", h), (path.name, h)
    bad = [v for row in rows[1:] for v in row if NUMBER.match(v) and float(v) == 0
           and v.startswith("-")]
    assert bad == [], path.name


def test_every_csv_header_has_its_unit_and_no_negative_zero(report_dir: Path, tmp_path: Path,
                                                           monkeypatch) -> None:
    from rrplane.cli import main

    for p in sorted(report_dir.glob("*.csv")):
        check_csv(p)
    monkeypatch.chdir(tmp_path)
    assert main(["torques", "--platform", "rotating", "--omega", "1", "--out", "torques.csv",
                 "--samples", "21"]) == 0
    # the terms on a rotating platform: the Euler term is zero, and was written -0
    assert main(["torques", "--terms", "--platform", "rotating", "--omega", "1", "--out",
                 "terms.csv", "--samples", "21"]) == 0
    assert main(["simulate", "--out", "sim.csv", "--samples", "21"]) == 0
    for name in ("torques.csv", "terms.csv", "sim.csv"):
        check_csv(tmp_path / name)
    with (tmp_path / "torques.csv").open() as f:
        assert f.readline().strip() == "t (s),M1 (N m),M2 (N m)"
