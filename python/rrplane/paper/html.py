"""``index.html``: the report of ``rrplane paper`` as one page, readable offline and printable.

The page lists what :func:`rrplane.paper.write_report` wrote, in order: each CSV table as an
HTML table (its numbers to six significant digits; the CSV beside it keeps full precision) and
the markdown files (conclusions, errata, loads) rendered, each figure in the section whose text
discusses it (:data:`FIGURE_SECTIONS`; the files beside the page, linked by relative paths, so
the directory can be copied or zipped as it is). A CSV whose table a page already shows
(loads.csv in loads.md) is linked there, not shown twice. The parameters
the report was computed with and the package version head the page. No script, no web font,
no network access: a browser opens it from the file system.

The markdown renderer covers the subset rrplane's own writers produce (headings, paragraphs,
one level of bullets, pipe tables, inline code); it is not a general markdown implementation.
"""

from __future__ import annotations

import csv
import html
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

from .._io import write_text
from .._version import __version__

#: Captions of the figures ``rrplane paper`` draws; a figure not listed gets its file name.
CAPTIONS: dict[str, str] = {
    "fig4_angles.png": "Fig. 4: the prescribed angles of both bars (relative to the platform).",
    "fig5_rates.png": "Fig. 5: their rates.",
    "fig6_accelerations.png": "Fig. 6: their accelerations.",
    "fig7_torques.png": "Fig. 7: the motor torques on every platform.",
    "fig8_terms.png": "Fig. 8: the motor torques split into the platform-frame terms.",
    "fig9_conclusions.png": "Fig. 9: the rate conclusion at the paper's amplitudes and rates.",
    "fig9b_conclusions_sweep.png": "Fig. 9b: the rate conclusion over the whole sweep.",
    "fig10_amplitudes.png": "Fig. 10: the amplitude conclusion.",
    "fig11_loads.png": "Fig. 11: the loads the arm puts on its platform (force at O, M0).",
}

#: The section each figure goes in, beside the text about it (a figure not listed: a section
#: of its own at the end).
FIGURE_SECTIONS: dict[str, str] = {
    "fig4_angles.png": "peaks.csv",
    "fig5_rates.png": "peaks.csv",
    "fig6_accelerations.png": "peaks.csv",
    "fig7_torques.png": "peaks.csv",
    "fig8_terms.png": "peaks.csv",
    "fig9_conclusions.png": "conclusions.md",
    "fig9b_conclusions_sweep.png": "conclusions.md",
    "fig10_amplitudes.png": "conclusions.md",
    "fig11_loads.png": "loads.md",
}

#: Text shown above a CSV table (the figures of its section are discussed here).
TABLE_TEXT: dict[str, str] = {
    "peaks.csv": ("The paper's cases: the prescribed motion relative to the platform, the same "
                  "on every platform (fig4_angles.png, fig5_rates.png, "
                  "fig6_accelerations.png), the motor torques on each platform "
                  "(fig7_torques.png), the torques split into the platform-frame terms "
                  "(fig8_terms.png), and the peak torques in the table below."),
}

#: A CSV whose table a markdown page already shows: linked from that page's section, not
#: shown twice.
SHOWN_BY: dict[str, str] = {"loads.csv": "loads.md"}

#: Significant digits of the numbers in the page's tables (the CSVs keep full precision).
DIGITS = 6

#: Headings of the CSV tables; a table not listed gets its file name.
TABLES: dict[str, str] = {
    "peaks.csv": "Peak torques of the paper's cases",
    "equivalence.csv": "Inertial against platform-frame formulation",
    "loads.csv": "Loads on the platform of the paper's cases",
}

_STYLE = """
body { font-family: Georgia, 'DejaVu Serif', serif; max-width: 60rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.45; color: #222; }
h1 { font-size: 1.6rem; } h2 { font-size: 1.3rem; margin-top: 2rem; }
h3 { font-size: 1.1rem; }
table { border-collapse: collapse; margin: 0.8rem 0; font-size: 0.9rem; }
th, td { border: 1px solid #bbb; padding: 0.2rem 0.5rem; text-align: right; }
th { background: #f0f0f0; } td:first-child, th:first-child { text-align: left; }
table.text td, table.text th { text-align: left; }
.scroll { overflow-x: auto; }
figure { margin: 1.2rem 0; page-break-inside: avoid; break-inside: avoid; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9rem; color: #444; }
code { font-size: 0.9em; background: #f5f5f5; padding: 0 0.15rem; }
nav li { margin: 0.1rem 0; }
@media print { body { max-width: none; margin: 0; } nav { display: none; }
               h2 { page-break-before: auto; } table, figure { page-break-inside: avoid; } }
"""


def _inline(text: str) -> str:
    """Escape ``text`` and render inline code spans."""
    parts = re.split(r"(`[^`]*`)", text)
    out = []
    for p in parts:
        if len(p) >= 2 and p.startswith("`") and p.endswith("`"):
            out.append(f"<code>{html.escape(p[1:-1])}</code>")
        else:
            out.append(html.escape(p))
    return "".join(out)


def _cells(line: str) -> list[str]:
    """The cells of a pipe-table row (``\\|`` is a literal bar)."""
    body = line.strip()
    body = body[1:] if body.startswith("|") else body
    body = body[:-1] if body.endswith("|") and not body.endswith("\\|") else body
    return [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", body)]


_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def _number(cell: str) -> str:
    """A cell that is a number, to :data:`DIGITS` significant digits (no ``-0``); any other
    cell as it is."""
    text = cell.strip()
    if not _NUMBER.match(text):
        return cell
    value = float(text) + 0.0  # a negative zero prints as 0
    return f"{value:.{DIGITS}g}"


def _table(header: Sequence[str], rows: Iterable[Sequence[str]], inline: bool = True,
           cls: str = "") -> str:
    fmt = _inline if inline else html.escape
    head = "".join(f"<th>{fmt(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{fmt(_number(c))}</td>" for c in row) + "</tr>\n"
                   for row in rows)
    attr = f' class="{cls}"' if cls else ""
    return (f'<div class="scroll"><table{attr}>\n<thead><tr>{head}</tr></thead>\n<tbody>\n'
            f"{body}</tbody>\n</table></div>")


def markdown_to_html(text: str, shift: int = 1) -> str:
    """HTML of the markdown subset rrplane writes; headings move down ``shift`` levels (the
    file's ``#`` title becomes the page's ``<h2>``)."""
    lines = text.splitlines()
    out: list[str] = []
    para: list[str] = []
    items: list[str] = []

    def flush() -> None:
        if para:
            out.append(f"<p>{_inline(' '.join(para))}</p>")
            para.clear()
        if items:
            out.append("<ul>\n" + "\n".join(f"<li>{_inline(i)}</li>" for i in items) + "\n</ul>")
            items.clear()

    i = 0
    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        heading = re.match(r"^(#{1,6})\s+(.*)$", stripped)
        if not stripped:
            flush()
        elif heading:
            flush()
            level = min(6, len(heading.group(1)) + shift)
            out.append(f"<h{level}>{_inline(heading.group(2))}</h{level}>")
        elif stripped.startswith("|") and i + 1 < len(lines) and \
                re.match(r"^\|?\s*:?-{3,}", lines[i + 1].strip()):
            flush()
            header = _cells(stripped)
            rows = []
            i += 2
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_cells(lines[i]))
                i += 1
            out.append(_table(header, rows))
            continue
        elif stripped.startswith("- "):
            if para:
                flush()
            items.append(stripped[2:])
        elif items and line.startswith("  "):  # continuation of a bullet
            items[-1] += " " + stripped
        else:
            if items:
                flush()
            para.append(stripped)
        i += 1
    flush()
    return "\n".join(out)


def _csv_table(path: Path) -> str:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return "<p>(empty table)</p>"
    return _table(rows[0], rows[1:], inline=False)


def _anchor(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")


def index_html(out: Path, files: Sequence[Path], parameters: Mapping[str, str]) -> str:
    """The page for the report in ``out`` made of ``files`` (in the order written), headed by
    ``parameters`` (name -> value with units) and the package version."""
    sections: list[tuple[str, str, str]] = []  # (anchor, heading, body)
    names = {p.name for p in files}
    figures: dict[str, list[str]] = {}  # section's file -> its figures
    links: dict[str, list[str]] = {}  # section's file -> CSVs it links (tables shown there)
    for path in files:
        name = path.name
        if path.suffix == ".png":
            caption = CAPTIONS.get(name, name)
            home = FIGURE_SECTIONS.get(name, name)
            figures.setdefault(home if home in names else name, []).append(
                f'<figure id="{_anchor(name)}"><img src="{html.escape(name)}" '
                f'alt="{html.escape(caption)}">\n<figcaption>{html.escape(caption)} '
                f'(<a href="{html.escape(name)}">{html.escape(name)}</a>)</figcaption></figure>')
        elif path.suffix == ".csv" and SHOWN_BY.get(name) in names:
            links.setdefault(SHOWN_BY[name], []).append(name)
    for path in files:
        name = path.name
        here = "\n".join(figures.get(name, []))
        if path.suffix == ".png" and name in figures:  # a figure with no section of its own
            sections.append((_anchor(name), CAPTIONS.get(name, name), here))
        elif path.suffix == ".csv" and name not in {c for v in links.values() for c in v}:
            title = TABLES.get(name, name)
            text = f"<p>{_inline(TABLE_TEXT[name])}</p>\n" if name in TABLE_TEXT else ""
            body = (text + here + ("\n" if here else "") + _csv_table(path)
                    + f'\n<p>Download: <a href="{html.escape(name)}">{html.escape(name)}</a></p>')
            sections.append((_anchor(name), title, body))
        elif path.suffix == ".md":
            text = path.read_text(encoding="utf-8")
            first = text.lstrip().splitlines()[0] if text.strip() else name
            title = first.lstrip("# ").strip() if first.startswith("#") else name
            rest = text.lstrip().split("\n", 1)[1] if first.startswith("#") else text
            also = "".join(f', <a href="{html.escape(c)}">{html.escape(c)}</a> (the table '
                           "above, at full precision)" for c in links.get(name, []))
            body = (markdown_to_html(rest, shift=1) + ("\n" + here if here else "")
                    + f'\n<p>Source: <a href="{html.escape(name)}">{html.escape(name)}</a>'
                    + also + "</p>")
            sections.append((_anchor(name), title, body))
    params = _table(["parameter", "value"], [[k, v] for k, v in parameters.items()],
                    cls="text")
    toc = [("parameters", "Parameters")] + [
        (a, h) for a, h, _ in sections]
    nav = "".join(f'<li><a href="#{a}">{html.escape(h)}</a></li>' for a, h in toc)
    body = "\n".join(f'<section id="{a}"><h2>{html.escape(h)}</h2>\n{b}\n</section>'
                     for a, h, b in sections)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>rrplane: the paper's numerical applications, reproduced</title>
<style>{_STYLE}</style>
</head>
<body>
<h1>Rotation-rotation mechanism moving with respect to a plane: the paper's numerical
applications, reproduced</h1>
<p>Petre, Stroe, Craifaleanu, <i>INCAS Bulletin</i> 11(4), 2019, section 3, recomputed with the
paper's errors corrected by rrplane {html.escape(__version__)} (<code>rrplane paper</code>). Every
number and figure on this page was computed by that command; the files are beside this page.</p>
<nav><ul>{nav}</ul></nav>
<section id="parameters"><h2>Parameters</h2>
{params}
</section>
{body}
</body>
</html>
"""


def write_index(out: Path, files: Sequence[Path], parameters: Mapping[str, str]) -> Path:
    """Write ``out/index.html`` (see :func:`index_html`) atomically and return its path."""
    path = Path(out) / "index.html"
    write_text(path, index_html(Path(out), files, parameters))
    return path
