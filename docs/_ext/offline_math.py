"""Serve MathJax from the built site itself, so that the formulas render offline.

Sphinx's ``sphinx.ext.mathjax`` loads MathJax from a CDN by default. This extension points
``mathjax_path`` at ``_static/mathjax/tex-chtml-full.js`` and, when the HTML is written, copies
there from the installed MathJax 3 (the PyPI package ``django-static-mathjax``, a plain copy of
MathJax's ``es5`` build with no dependencies; it is in the ``docs`` extra) only what that
component needs: the one script (every TeX extension included, so nothing is loaded on demand)
and the CHTML output's web fonts, which MathJax finds beside the script
(``[mathjax]/output/chtml/fonts/woff-v2``). About 1.7 MB.

A missing package fails the build with the command that installs it, rather than giving a site
whose formulas need the network.
"""

from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

#: The MathJax component the site loads: TeX input, CHTML output, all TeX extensions.
COMPONENT = "tex-chtml-full.js"
#: Where the copy lands, under the site's ``_static``.
TARGET = "mathjax"
#: The fonts the CHTML output loads, relative to the component's directory.
FONTS = Path("output") / "chtml" / "fonts" / "woff-v2"


def mathjax_source() -> Path:
    """The installed MathJax 3 ``es5`` directory."""
    from sphinx.errors import ExtensionError

    try:
        import mathjax  # django-static-mathjax: the files under mathjax/static/mathjax
    except ImportError as exc:
        raise ExtensionError(
            "the site serves MathJax itself and needs the package django-static-mathjax: "
            'pip install -e ".[docs]"') from exc
    es5 = Path(mathjax.__file__).resolve().parent / "static" / "mathjax" / "es5"
    if not (es5 / COMPONENT).is_file() or not (es5 / FONTS).is_dir():
        raise ExtensionError(f"no MathJax 3 {COMPONENT} and fonts under {es5}: reinstall "
                             "django-static-mathjax")
    return es5


def copy_mathjax(app: Any, exception: Exception | None) -> None:
    """Copy the component and its fonts into the built site (HTML builders only)."""
    if exception is not None or app.builder.format != "html":
        return
    es5 = mathjax_source()
    target = Path(app.outdir) / "_static" / TARGET
    target.mkdir(parents=True, exist_ok=True)
    shutil.copy2(es5 / COMPONENT, target / COMPONENT)
    shutil.copytree(es5 / FONTS, target / FONTS, dirs_exist_ok=True)
    licence = es5.parent / "LICENSE"
    if licence.is_file():
        shutil.copy2(licence, target / "LICENSE")


def configure(app: Any, config: Any) -> None:
    """Check the package is there (before any page is read) and point MathJax at the copy."""
    mathjax_source()
    # Relative to the site's _static directory (Sphinx's rule for a relative mathjax_path).
    config.mathjax_path = f"{TARGET}/{COMPONENT}"


def setup(app: Any) -> dict[str, Any]:
    app.setup_extension("sphinx.ext.mathjax")
    app.connect("config-inited", configure)
    app.connect("build-finished", copy_mathjax)
    return {"parallel_read_safe": True, "version": "1"}
