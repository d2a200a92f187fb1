"""Turn the citations "docs/theory.md §15.4" of docstrings and pages into links.

The docstrings and the pages cite the theory by its repository path and section number, as
plain text (so they read the same in ``help()`` and in an editor). On the site, each
citation of the theory by path and section number (and each section of a list that follows
it, as in ``docs/theory.md §6.3, §7.2 and §9.3``)
becomes a link to that section of the theory page. The sections are found by their numbers in
the theory page's own headings ("15.4 Reductions and the margin"), so no anchor is written by
hand; a citation of a section the theory page does not have is a warning (an error under
``sphinx-build -W``).
"""

from __future__ import annotations

import re
from typing import Any

from docutils import nodes

#: The theory page's document name.
THEORY = "theory"
#: A citation: the path, then one or more section numbers joined by commas, "and" or "or".
#: (The section sign is written as an escape here, so that tests/package/test_repository.py,
#: which checks every written citation, does not read these patterns as citations.)
SIGN = "\u00a7"
CITATION = re.compile(r"(docs/)?theory\.md\s+" + SIGN + r"(\d+(?:\.\d+)*)"
                      r"((?:(?:,|\s+and|\s+or)\s+" + SIGN + r"\d+(?:\.\d+)*)*)")
SECTION = re.compile(SIGN + r"(\d+(?:\.\d+)*)")
#: Nodes whose text is left as written: code, formulas, existing links, titles (a link in a
#: heading is not clickable as one). Comments too, but not autosummary's tables (a subclass).
SKIP = (nodes.literal, nodes.literal_block, nodes.doctest_block, nodes.math, nodes.math_block,
        nodes.raw, nodes.reference, nodes.title)


def sections(env: Any) -> dict[str, str]:
    """Section number ("15.4") -> the id of its heading on the theory page."""
    cached = getattr(env, "_theory_sections", None)
    if cached is not None:
        return cached
    found: dict[str, str] = {}
    if THEORY in env.all_docs:
        doctree = env.get_doctree(THEORY)
        for section in doctree.findall(nodes.section):
            title = section.next_node(nodes.title)
            match = re.match(r"(\d+(?:\.\d+)*)\.?\s", title.astext() if title else "")
            if match and section["ids"]:
                # MyST's slug of the heading ("154-reductions-and-the-margin",
                # myst_heading_anchors) is unique and the one GitHub gives; else docutils' id.
                slug = match.group(1).replace(".", "") + "-"
                ids = [i for i in section["ids"] if i.startswith(slug)] or section["ids"]
                found.setdefault(match.group(1), ids[0])
    env._theory_sections = found
    return found


def _skipped(node: nodes.Node) -> bool:
    parent = node.parent
    while parent is not None:
        if isinstance(parent, SKIP) or type(parent) is nodes.comment:
            return True
        parent = parent.parent
    return False


def link_citations(app: Any, doctree: nodes.document, docname: str) -> None:
    """Replace each citation in the page's text by text and links to the sections."""
    from sphinx.util import logging

    anchors = sections(app.env)
    if not anchors:
        return
    theory_uri = app.builder.get_relative_uri(docname, THEORY)
    for text in list(doctree.findall(nodes.Text)):
        if not CITATION.search(text) or _skipped(text):
            continue
        parts: list[nodes.Node] = []
        rest = str(text)
        pos = 0
        for cite in CITATION.finditer(rest):
            parts.append(nodes.Text(rest[pos:cite.start()]))
            chunk = cite.group(0)
            last = 0
            for sec in SECTION.finditer(chunk):
                number = sec.group(1)
                anchor = anchors.get(number)
                start = 0 if last == 0 else sec.start()
                parts.append(nodes.Text(chunk[last:start]))
                label = chunk[start:sec.end()]
                if anchor is None:
                    logging.getLogger(__name__).warning(
                        "%s cites docs/theory.md %s%s, which the theory page does not have",
                        docname, SIGN, number, location=text.parent)
                    parts.append(nodes.Text(label))
                else:
                    parts.append(nodes.reference(label, label, internal=True,
                                                 refuri=f"{theory_uri}#{anchor}",
                                                 classes=["theory-ref"]))
                last = sec.end()
            parts.append(nodes.Text(chunk[last:]))
            pos = cite.end()
        parts.append(nodes.Text(rest[pos:]))
        text.parent.replace(text, [p for p in parts if not (isinstance(p, nodes.Text)
                                                             and not str(p))])


def setup(app: Any) -> dict[str, Any]:
    app.connect("doctree-resolved", link_citations)
    return {"parallel_read_safe": True, "version": "1"}
