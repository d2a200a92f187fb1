"""Sphinx configuration of rrplane's documentation site.

Build it with (from the repository root)::

    pip install -e ".[docs]" && sphinx-build -W --keep-going -b html docs docs/_build/html

The API reference is written from the packages' public names at build time
(``_ext/apigen.py``), the command-line reference from the argparse parser
(``rrplane.cli.build_parser``, by sphinx-argparse), and the gallery runs the scripts of
``examples/gallery`` (sphinx-gallery). The formulas render offline: MathJax is copied into
the site from the docs extra's ``django-static-mathjax`` (``_ext/offline_math.py``), and the
citations of the theory by section (as "docs/theory.md §6.3") become links to the theory
page's sections (``_ext/theorylinks.py``). Every public docstring is validated by numpydoc
(``numpydoc_validation_checks`` below); with ``-W`` a missing or malformed one fails the build.
"""

from __future__ import annotations

import sys
from pathlib import Path

import rrplane

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "rrplane"
author = "the rrplane authors"
copyright = "rrplane authors, MIT licence"  # noqa: A001 (Sphinx's name)
release = rrplane.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "offline_math",  # sphinx.ext.mathjax with MathJax served from the site (offline)
    "matplotlib.sphinxext.plot_directive",
    "numpydoc",
    "myst_parser",
    "sphinxarg.ext",
    "sphinx_gallery.gen_gallery",
    "apigen",
    "theorylinks",  # "docs/theory.md §15.4" in docstrings and pages: a link to the section
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.md5",
                    "auto_examples/*.py", "auto_examples/*.zip", "auto_examples/*.json"]
templates_path = ["_templates"]

# matplotlib's plot directive (getting started): the figure only, no source links.
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 90)]

# --- theme ----------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"rrplane {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path: list[str] = []
html_show_sourcelink = False

# --- MyST: docs/theory.md, docs/sweep.md and docs/parameters.md are pages ---------------------
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
# The markdown pages cite source files by their repository path (``docs/theory.md``) in code
# spans; only real links are resolved.

# --- autodoc, autosummary, numpydoc -----------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types, with units
autodoc_preserve_defaults = True

numpydoc_show_class_members = False  # the class template lists the members
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True
numpydoc_xref_param_type = False

#: Every check of numpydoc's validator, less these (each a choice of style, not of content):
#:
#: - GL01, GL02: where the summary starts and the closing quotes sit in the source
#:   (``"""Summary.`` on the first line is PEP 257's and the project's layout); invisible
#:   in the rendered page.
#: - ES01: an extended summary is written where there is more to say, not everywhere.
#: - SA01: "See Also" sections; cross-references are in the text where they help.
#: - EX01: "Examples" sections; the examples are the gallery and the user guide.
numpydoc_validation_checks = {"all", "GL01", "GL02", "ES01", "SA01", "EX01"}
# No intersphinx: the build must work offline (CI reaches package registries only).

# --- sphinx-gallery: the scripts of examples/gallery, run at build time -----------------------
sphinx_gallery_conf = {
    "examples_dirs": [str(HERE.parent / "examples" / "gallery")],
    "gallery_dirs": ["auto_examples"],
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "matplotlib_animations": (True, "jshtml"),
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    "abort_on_example_error": False,
    "only_warn_on_example_error": False,
    "show_memory": False,
    "plot_gallery": "True",
    "write_computation_times": False,
}
