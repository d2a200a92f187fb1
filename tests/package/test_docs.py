"""The documentation site builds with warnings as errors (the README's documentation command).

The build runs in a temporary copy of ``docs/`` and ``examples/gallery/`` (so the generated API
pages and gallery outputs never land in the checkout) with ``sphinx-build -W --keep-going``: a
public function or class whose docstring is missing or fails numpydoc's validation, a page that
does not parse, a gallery example that raises, or a public name the API reference forgets
(``docs/_ext/apigen.py``) fails the test. The site's own pages are then checked for the things a
reader needs: the API page of a function with its parameters, the command-line reference with
every command of the parser, the theory page with its equations, and the gallery with each
example's figure.

The site is read offline: its pages load no script from the network (MathJax is served from
the site, ``docs/_ext/offline_math.py``, and a headless Chromium typesets the theory page's
formulas from it), the API reference has pages for the public names only
(``docs/_ext/apigen.py``), and each citation of a theory section (as "docs/theory.md §6.3")
of a docstring or page is a link to an existing section of the theory page
(``docs/_ext/theorylinks.py``).

Reference: Sphinx's and numpydoc's own checks, and rrplane's parser for the list of commands.
"""

from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
INSTALL = 'pip install -e ".[docs]"  (or the README\'s test command, which installs it)'


def _require_sphinx() -> None:
    """Fail, not skip, when the docs extra is missing: CI must build the site."""
    missing = []
    for module in ("sphinx", "numpydoc", "myst_parser", "sphinx_gallery", "sphinxarg",
                   "pydata_sphinx_theme"):
        try:
            __import__(module)
        except ImportError:
            missing.append(module)
    if missing:
        pytest.fail(f"the documentation build needs {', '.join(missing)}: {INSTALL}")


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Build the site once for this module; the HTML directory."""
    _require_sphinx()
    work = tmp_path_factory.mktemp("site")
    ignore = shutil.ignore_patterns("_build", "auto_examples", "generated", "rrplane*.rst",
                                    "__pycache__")
    shutil.copytree(ROOT / "docs", work / "docs", ignore=ignore)
    shutil.copytree(ROOT / "examples" / "gallery", work / "examples" / "gallery",
                    ignore=ignore)
    html = work / "html"
    done = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(work / "doctrees"), str(work / "docs"), str(html)],
        cwd=work, capture_output=True, text=True, timeout=600,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, f"sphinx-build failed:\n{done.stderr[-6000:]}"
    return html


def test_site_builds_with_its_pages(site: Path) -> None:
    for page in ("index", "getting-started", "guide/platforms", "guide/motions",
                 "guide/forward", "guide/sweeps", "guide/optimal", "guide/cli", "theory", "sweep",
                 "parameters", "validation",
                 "api/index", "api/rrplane", "auto_examples/index"):
        assert (site / f"{page}.html").is_file(), page


def test_getting_started_quotes_the_readme_commands() -> None:
    """The getting-started page's two commands are the README's (install and run, test)."""
    readme = re.findall(r"^```sh\n(.*?)\n```$", (ROOT / "README.md").read_text(), re.S | re.M)
    page = re.findall(r"^\.\. code-block:: sh\n\n   (.*)$",
                      (ROOT / "docs" / "getting-started.rst").read_text(), re.M)
    assert page == readme[:2]


def test_api_page_shows_numpydoc_sections(site: Path) -> None:
    text = (site / "api" / "generated" / "rrplane.inverse_dynamics.html").read_text()
    for needle in ("Parameters", "Returns", "Raises", "InverseResult", "frame"):
        assert needle in text, needle


def test_every_public_name_of_rrplane_has_a_page(site: Path) -> None:
    import rrplane

    pages = {p.stem for p in (site / "api" / "generated").glob("rrplane.*.html")}
    classes_and_functions = [n for n in rrplane.__all__
                             if n != "__version__" and callable(getattr(rrplane, n))]
    missing = [n for n in classes_and_functions if f"rrplane.{n}" not in pages]
    assert not missing, missing
    constants = (site / "api" / "rrplane.html").read_text()
    for n in ("EARTH_RADIUS", "MU_EARTH", "TERM_NAMES"):
        assert n in constants, n


def test_cli_reference_lists_every_command(site: Path) -> None:
    from rrplane.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    commands = list(sub.choices)  # type: ignore[union-attr]
    assert {"demo", "paper", "torques", "simulate", "equations", "sweep"} <= set(commands)
    html = (site / "guide" / "cli.html").read_text()
    text = re.sub(r"<[^>]+>", "", html)  # the usage lines are syntax-highlighted
    for command in commands:
        assert f"<h3>{command}" in html, command  # a section per command
        assert f"rrplane {command}" in text, command  # with its usage line
    assert "--altitude" in text and "--scheduler" in text


def test_theory_page_renders_its_equations(site: Path) -> None:
    text = (site / "theory.html").read_text()
    assert "6.3 The closed form" in text
    assert 'class="math' in text  # dollarmath: $...$ and $$...$$ became math nodes


SCRIPT_SRC = re.compile(r"<script[^>]*\bsrc=\"([^\"]*)\"")


def test_no_page_loads_a_script_from_the_network(site: Path) -> None:
    """Every page's scripts are the site's own files (no CDN): the formulas render offline."""
    remote = []
    for page in site.rglob("*.html"):
        for src in SCRIPT_SRC.findall(page.read_text(encoding="utf-8")):
            if re.match(r"(https?:)?//", src) or "cdn" in src or "jsdelivr" in src:
                remote.append(f"{page.relative_to(site)}: {src}")
    assert not remote, remote[:10]


def test_theory_page_loads_the_local_mathjax(site: Path) -> None:
    text = (site / "theory.html").read_text(encoding="utf-8")
    scripts = [s for s in SCRIPT_SRC.findall(text) if "mathjax" in s.lower()]
    assert scripts == ["_static/mathjax/tex-chtml-full.js"], scripts
    assert (site / scripts[0]).stat().st_size > 500_000  # the component, not a stub
    fonts = site / "_static" / "mathjax" / "output" / "chtml" / "fonts" / "woff-v2"
    assert (fonts / "MathJax_Main-Regular.woff").is_file()
    # an equation of docs/theory.md §2.1, as MathJax's input in a display-math element
    assert re.search(r'<div class="math[^"]*">\s*\\\[\s*\\mathbf\{u\}_i=\\cos\\varphi_i', text)
    size = sum(f.stat().st_size for f in (site / "_static" / "mathjax").rglob("*") if f.is_file())
    assert size < 3_000_000  # only what the component needs


def test_mathjax_typesets_the_theory_page_offline(site: Path) -> None:
    """Headless Chromium opens the built page from disk: MathJax (the site's copy) typesets its
    formulas, and the page requests nothing but local files."""
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver_path = shutil.which("chromedriver")
    if chromium is None or driver_path is None:
        pytest.fail("this test needs Chromium and chromedriver: sh tools/install-browser")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.support.ui import WebDriverWait

    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--allow-file-access-from-files"):
        options.add_argument(arg)
    driver = webdriver.Chrome(options=options, service=Service(driver_path))
    try:
        driver.set_page_load_timeout(60)
        driver.get((site / "theory.html").as_uri())
        WebDriverWait(driver, 60).until(lambda d: d.execute_script(
            "return document.querySelectorAll('mjx-container').length") > 100)
        rendered = driver.execute_script(
            "return document.querySelectorAll('mjx-container mjx-math').length")
        errors = driver.execute_script(
            "return document.querySelectorAll('mjx-merror, [data-mjx-error]').length")
        version = driver.execute_script("return window.MathJax && MathJax.version")
        # what the page fetched (Chromium lists network requests here, not file:// ones)
        urls = driver.execute_script(
            "return performance.getEntriesByType('resource').map(e => e.name)")
    finally:
        driver.quit()
    assert rendered > 100
    assert errors == 0
    assert str(version).startswith("3."), version
    assert all(u.startswith("file:") for u in urls), [u for u in urls if not u.startswith("file:")]


def _generated_pages(site: Path) -> list[str]:
    return sorted(p.stem for p in (site / "api" / "generated").glob("*.html"))


def test_api_reference_lists_only_the_public_api(site: Path) -> None:
    """A page per public name, none for an internal one: a name outside the documented
    namespaces' public names (``apigen.public_names``), or with an underscore part."""
    apigen = _apigen()
    pages = _generated_pages(site)
    assert apigen.internal(pages) == []
    for name in ("rrplane.cli.add_arm_options", "rrplane.cli.build_parser",
                 "rrplane.paper.analyse", "rrplane.grid.make_plan", "rrplane.grid.run_chunk"):
        assert name not in pages, name
    assert {"rrplane.cli.main", "rrplane.paper.write_report", "rrplane.grid.SweepConfig",
            "rrplane.grid.load_config", "rrplane.sweep", "rrplane.open_sweep"} <= set(pages)
    cli = re.sub(r"<[^>]+>", "", (site / "api" / "rrplane.cli.html").read_text())
    assert "add_arm_options" not in cli and "main" in cli
    # the internal checks' own test: these are flagged
    assert apigen.internal(["rrplane.cli.add_arm_options", "rrplane.paper.sweep",
                            "rrplane.model._checks.finite", "rrplane.sweep"]) == [
        "rrplane.cli.add_arm_options", "rrplane.paper.sweep", "rrplane.model._checks.finite"]


THEORY_LINK = re.compile(r'<a class="[^"]*theory-ref[^"]*" href="([^"#]*)#([^"]+)"[^>]*>'
                         r"(.*?)</a>", re.S)


def test_theory_citations_are_links_to_its_sections(site: Path) -> None:
    """A citation such as "docs/theory.md §6.3" in docstrings and pages links to the section's
    heading; every such link, site-wide, points at an anchor the theory page has."""
    ids = set(re.findall(r'id="([^"]+)"', (site / "theory.html").read_text(encoding="utf-8")))
    arm = (site / "api" / "generated" / "rrplane.Arm.html").read_text(encoding="utf-8")
    links = THEORY_LINK.findall(arm)  # the docstring of rrplane.Arm cites §15 and §3.1
    assert ("../../theory.html", "31-inertia-coefficients", "docs/theory.md §3.1") in links, links
    assert any(a == "15-drive-trains" for _, a, _ in links), links
    # "docs/theory.md §6.3, §7.2, §9.3" (a guide page): each section is a link
    validation = THEORY_LINK.findall((site / "validation.html").read_text(encoding="utf-8"))
    assert [(a, t) for _, a, t in validation[:3]] == [
        ("63-the-closed-form", "docs/theory.md §6.3"), ("72-generalized-inertial-forces", "§7.2"),
        ("93-the-jacobi-integral", "§9.3")], validation[:3]
    count = 0
    for page in site.rglob("*.html"):
        for href, anchor, _ in THEORY_LINK.findall(page.read_text(encoding="utf-8")):
            count += 1
            assert href.endswith("theory.html") and anchor in ids, (page, href, anchor)
    assert count > 50


def test_gallery_examples_ran_and_drew(site: Path) -> None:
    scripts = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))
    assert len(scripts) >= 10
    # the list: the paper's figures, the station's terms, tracking, a sweep map, sizing,
    # an optimal motion, the free platform, identification (and the animation, the loads)
    assert "plot_optimal_motion" in {s.stem for s in scripts}
    images = site / "_images"
    for script in scripts:
        page = site / "auto_examples" / f"{script.stem}.html"
        assert page.is_file(), script.name
        drawn = list(images.glob(f"sphx_glr_{script.stem}_*.png"))
        # an animation is embedded in the page (matplotlib's jshtml player), not as a PNG
        animations = page.read_text(encoding="utf-8").count('class="animation"')
        assert drawn or animations, f"{script.name} drew no figure"
    # the animation example shows the arm in each frame (platform and inertial)
    page = (site / "auto_examples" / "plot_animation.html").read_text(encoding="utf-8")
    assert page.count('class="animation"') == 2


def _validation_checks() -> set[str]:
    """``numpydoc_validation_checks`` as docs/conf.py sets it (read from its source)."""
    tree = ast.parse((ROOT / "docs" / "conf.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
                isinstance(t, ast.Name) and t.id == "numpydoc_validation_checks"
                for t in node.targets):
            return set(ast.literal_eval(node.value))
    raise AssertionError("docs/conf.py sets no numpydoc_validation_checks")


BAD = '''
def no_parameters(x, y):
    """Add two numbers."""
    return x + y


def documented(x):
    """Double a number.

    Parameters
    ----------
    x : float
        The number (m).

    Returns
    -------
    float
        Twice ``x`` (m).
    """
    return 2 * x
'''


def test_a_malformed_docstring_fails_the_build(tmp_path: Path) -> None:
    """The site's numpydoc checks, on a module with one good and one bad docstring: the bad
    one (no Parameters, no Returns) fails ``-W``, naming the checks; the good one alone
    passes."""
    _require_sphinx()
    checks = _validation_checks()
    assert "all" in checks  # every check, less the documented exclusions
    (tmp_path / "mod.py").write_text(BAD)
    (tmp_path / "conf.py").write_text(
        "extensions = ['sphinx.ext.autodoc', 'numpydoc']\n"
        f"numpydoc_validation_checks = {checks!r}\n")  # a set, as numpydoc wants

    def build(names: list[str]) -> subprocess.CompletedProcess[str]:
        (tmp_path / "index.rst").write_text(
            "Test\n====\n\n" + "".join(f".. autofunction:: mod.{n}\n\n" for n in names))
        return subprocess.run(
            [sys.executable, "-m", "sphinx", "-W", "-q", "-E", "-b", "html",
             str(tmp_path), str(tmp_path / "html")],
            cwd=tmp_path, capture_output=True, text=True, timeout=300,
            env={**os.environ, "PYTHONPATH": str(tmp_path)})

    bad = build(["no_parameters", "documented"])
    assert bad.returncode != 0
    assert "mod.no_parameters" in bad.stderr and "PR01" in bad.stderr and "RT01" in bad.stderr
    assert "mod.documented" not in bad.stderr
    good = build(["documented"])
    assert good.returncode == 0, good.stderr


def _apigen():
    sys.path.insert(0, str(ROOT / "docs" / "_ext"))
    try:
        import apigen
    finally:
        sys.path.remove(str(ROOT / "docs" / "_ext"))
    return apigen


def test_the_api_reference_covers_every_public_name(tmp_path: Path) -> None:
    """docs/_ext/apigen.py: every public name is on a page, no internal one is, and the check
    does flag names when nothing is documented."""
    apigen = _apigen()
    pages, documented, missing = apigen.write_pages(tmp_path)
    assert not missing, missing  # every public constant has its #: comment
    assert apigen.undocumented(documented) == []
    flagged = apigen.undocumented({})
    assert "rrplane.dynamics.inverse_dynamics" in flagged and "rrplane.plot.plot_sweep" in flagged
    assert {"rrplane", "rrplane.plot", "rrplane.grid", "rrplane.cli"} <= set(pages)
    text = (tmp_path / "rrplane.rst").read_text()
    assert "   inverse_dynamics" in text and ".. py:data:: MU_EARTH" in text
    listed = [f"{page}.{name}" for page in pages
              for name in re.findall(r"^   (\w+)$", (tmp_path / f"{page}.rst").read_text(), re.M)]
    assert "rrplane.cli.main" in listed and apigen.internal(listed) == []
    assert "rrplane.cli.add_arm_options" not in listed
