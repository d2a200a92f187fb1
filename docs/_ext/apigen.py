"""Write the API reference pages from the packages' public names, so they cannot go stale.

When the configuration is read (``config-inited``) this extension writes
``api/<namespace>.rst`` for each documented namespace (:data:`NAMESPACES`): the namespace's
docstring, then one ``autosummary`` table per kind (classes, exceptions and warnings,
functions) with a generated page per name, and the constants with their ``#:`` comments.
The names are :data:`PUBLIC`'s list, the namespace's ``__all__`` or, for a module without
one, the functions and classes defined in it and the constants assigned at its top level. A
function or class is documented once, under the first namespace that lists it; later
namespaces link to it.

Only the public API is documented: the namespaces of :data:`NAMESPACES`, with the names of
:data:`PUBLIC` where a namespace's ``__all__`` also serves its sibling modules (``rrplane.cli``
exports its option helpers to its commands; the user's entry is ``main``). The extension then
checks that every one of these names is documented somewhere (by identity), and emits a
warning otherwise: under ``sphinx-build -W`` a public name that the reference forgets fails the
build.
"""

from __future__ import annotations

import ast
import importlib
import inspect
import pkgutil
from pathlib import Path
from types import ModuleType
from typing import Any

#: The documented namespaces, in the order of the reference (a name is documented under the
#: first that lists it), with a one-line title each. These are the public API: what a user
#: imports. Every other module (the layers' implementation modules, ``rrplane.parameters`` and
#: the paper's machinery) is internal, even where it has an ``__all__`` for its siblings.
NAMESPACES: list[tuple[str, str]] = [
    ("rrplane", "rrplane: models, dynamics, simulation, sweeps, errors"),
    ("rrplane.model", "rrplane.model: the model objects (arm, platform, laws, drives, torque "
     "sources)"),
    ("rrplane.dynamics", "rrplane.dynamics: inverse and forward dynamics, loads, kinematics, "
     "derivatives"),
    ("rrplane.design", "rrplane.design: sizing, optimal motions, identification"),
    ("rrplane.grid", "rrplane.grid: sweeps, stores, configurations"),
    ("rrplane.plot", "rrplane.plot: figures"),
    ("rrplane.errors", "rrplane.errors: the exceptions"),
    ("rrplane.paper.presets", "rrplane.paper.presets: the paper's parameters"),
    ("rrplane.paper", "rrplane.paper: the paper's report"),
    ("rrplane.cli", "rrplane.cli: the command line"),
    ("rrplane.symbolic", "rrplane.symbolic: equations of motion by SymPy"),
]
#: The public names of the namespaces whose ``__all__`` also serves their siblings: the sweep
#: machinery a user touches (the chunk and plan functions are what ``sweep`` runs), the
#: report ``rrplane paper`` writes, and the command line's entry point. Other namespaces: their
#: ``__all__`` (or, without one, what the module defines).
PUBLIC: dict[str, list[str]] = {
    "rrplane.grid": [
        "ARM_NAMES", "COORD_UNITS", "DRIVE_NAMES", "DRIVE_REDUCTIONS", "FORWARD_REDUCTIONS",
        "GRADIENT_REDUCTIONS", "GRID_NAMES", "INVERSE_REDUCTIONS", "KINDS", "PEAK_REDUCTIONS",
        "LOAD_REDUCTIONS", "MOTION_NAMES", "PLATFORM_NAMES", "REFERENCES", "SIMULATE_OPTIONS",
        "SIZING_REDUCTIONS", "STORE_FORMAT", "VARIABLES", "ConfigError",
        "MissingDependencyError", "SweepConfig", "SweepStoreError", "load_config", "open_sweep",
        "parse_config", "sweep"],
    "rrplane.paper": ["write_report"],
    "rrplane.cli": ["main"],
}
#: Modules kept only so that old imports work (none: old paths are aliases in rrplane/__init__).
SHIMS: set[str] = set()

KINDS = [("Classes", "class"), ("Exceptions and warnings", "class"), ("Functions", "function"),
         ("Constants", "data")]


def _module(name: str) -> ModuleType:
    importlib.import_module(name)
    import sys

    return sys.modules[name]


def _top_level_assignments(mod: ModuleType) -> set[str]:
    try:
        tree = ast.parse(inspect.getsource(mod))
    except (OSError, TypeError):
        return set()
    names: set[str] = set()
    for node in tree.body:
        targets = node.targets if isinstance(node, ast.Assign) else (
            [node.target] if isinstance(node, ast.AnnAssign) and node.value is not None else [])
        for t in targets:
            for n in ast.walk(t):
                if isinstance(n, ast.Name):
                    names.add(n.id)
    return names


def public_names(mod: ModuleType) -> list[str]:
    """The documented names of a namespace: :data:`PUBLIC`'s list, else the module's
    ``__all__``, else the public functions, classes and constants defined in it."""
    if mod.__name__ in PUBLIC:
        return list(PUBLIC[mod.__name__])
    if hasattr(mod, "__all__"):
        return [n for n in mod.__all__ if n != "__version__"]
    assigned = _top_level_assignments(mod)
    out = []
    for name, obj in vars(mod).items():
        if name.startswith("_") or inspect.ismodule(obj):
            continue
        if inspect.isclass(obj) or inspect.isfunction(obj):
            if obj.__module__ == mod.__name__:
                out.append(name)
        elif name in assigned and not callable(obj):
            # TypeVars and aliases of types are not constants of the API.
            if type(obj).__module__ != "typing" and not isinstance(obj, type):
                out.append(name)
    return out


def _modules() -> list[ModuleType]:
    import rrplane

    mods = [rrplane]
    for info in pkgutil.walk_packages(rrplane.__path__, "rrplane."):
        if info.name not in SHIMS and info.name not in ("rrplane._core", "rrplane.__main__"):
            mods.append(_module(info.name))
    return mods


def constant_doc(name: str, obj: Any) -> list[str] | None:
    """The ``#:`` comment of the module that assigns ``name`` to ``obj``, as lines."""
    from sphinx.pycode import ModuleAnalyzer

    for mod in _modules():
        if vars(mod).get(name) is not obj or name not in _top_level_assignments(mod):
            continue
        try:
            docs = ModuleAnalyzer.for_module(mod.__name__).find_attr_docs()
        except Exception:  # noqa: BLE001 (no source: no comment)
            continue
        lines = docs.get(("", name))
        if lines:
            return list(lines)
    return None


def constant_entry(ns: str, name: str, obj: Any, missing: list[str]) -> list[str]:
    """A ``py:data`` entry of a constant: its comment and (shortened) value."""
    doc = constant_doc(name, obj)
    if doc is None:
        missing.append(f"{ns}.{name}")
        doc = []
    value = repr(obj)
    if len(value) > 90:
        value = value[:85] + " ..."
    out = [f".. py:data:: {name}", f"   :value: {value}", ""]
    out += [f"   {line}" if line.strip() else "" for line in doc]
    return out + [""]


def _kind(obj: Any) -> str:
    if inspect.isclass(obj):
        return "Exceptions and warnings" if issubclass(obj, BaseException) else "Classes"
    if callable(obj):
        return "Functions"
    return "Constants"


def _underline(text: str, char: str) -> str:
    return f"{text}\n{char * len(text)}\n"


def write_pages(outdir: Path) -> tuple[list[str], dict[int, str], list[str]]:
    """Write the pages; the page names, by id where each object is documented, and the
    constants that have no ``#:`` comment."""
    import shutil

    shutil.rmtree(outdir / "generated", ignore_errors=True)  # stale pages of removed names
    for old in outdir.glob("rrplane*.rst"):
        old.unlink()
    outdir.mkdir(parents=True, exist_ok=True)
    documented: dict[int, str] = {}
    pages = []
    missing: list[str] = []
    for ns, title in NAMESPACES:
        mod = _module(ns)
        groups: dict[str, list[str]] = {k: [] for k, _ in KINDS}
        links: list[tuple[str, str]] = []
        for name in public_names(mod):
            obj = getattr(mod, name)
            kind = _kind(obj)
            if kind != "Constants" and id(obj) in documented:
                links.append((name, documented[id(obj)]))
                continue
            if kind != "Constants":
                documented[id(obj)] = f"{ns}.{name}"
            groups[kind].append(name)
        lines = [_underline(title, "="), f".. automodule:: {ns}", "   :no-members:",
                 "   :no-index:", "", f".. currentmodule:: {ns}", ""]
        for kind, directive in KINDS:
            names = sorted(groups[kind], key=str.lower)
            if not names:
                continue
            if directive == "data":
                lines += [_underline(kind, "-")]
                for name in names:
                    lines += constant_entry(ns, name, getattr(mod, name), missing)
                continue
            # Pages from _templates/autosummary/{class,base}.rst (classes with their members).
            lines += [_underline(kind, "-"), ".. autosummary::", "   :toctree: generated", "",
                      *(f"   {n}" for n in names), ""]
        if links:
            lines += [_underline("Also here", "-"),
                      "Documented under another namespace, and importable from this one:", ""]
            lines += [f"- ``{ns}.{n}``: :obj:`{target}`" for n, target in sorted(links)]
            lines.append("")
        page = ns
        (outdir / f"{page}.rst").write_text("\n".join(lines), encoding="utf-8")
        pages.append(page)
    return pages, documented, missing


def undocumented(documented: dict[int, str]) -> list[str]:
    """``namespace.name`` of every public name (:func:`public_names` of each namespace of
    :data:`NAMESPACES`, and each name of its ``__all__`` that is the same object as a public
    name elsewhere) documented nowhere."""
    found = []
    for ns, _ in NAMESPACES:
        mod = _module(ns)
        for attr in public_names(mod):
            if ns in PUBLIC and attr not in getattr(mod, "__all__", []):
                found.append(f"{ns}.{attr} (apigen.PUBLIC names it; the module does not)")
                continue
            obj = getattr(mod, attr)
            # A constant is a value: it counts as documented where its namespace is.
            if _kind(obj) != "Constants" and id(obj) not in documented:
                found.append(f"{ns}.{attr}")
    return found


def internal(names: list[str]) -> list[str]:
    """Those of ``names`` (``module.name``, as the generated pages are named) that are not a
    public name of a documented namespace, or have a part starting with an underscore."""
    public = {f"{ns}.{n}" for ns, _ in NAMESPACES for n in public_names(_module(ns))}
    return [n for n in names
            if n not in public or any(p.startswith("_") for p in n.split("."))]


def write_api(app: Any) -> None:
    """Write the pages into the source folder's api/ and warn about what is missing."""
    from sphinx.util import logging

    pages, documented, missing = write_pages(Path(app.srcdir) / "api")
    for name in missing:
        logging.getLogger(__name__).warning(
            "public constant %s has no '#:' comment where it is assigned", name)
    for miss in undocumented(documented):
        logging.getLogger(__name__).warning(
            "public name %s is in no namespace of the API reference (docs/_ext/apigen.py)", miss)


def setup(app: Any) -> dict[str, Any]:
    # config-inited: before Sphinx lists the source files (autosummary reads that list).
    app.connect("config-inited", lambda app, config: write_api(app))
    return {"parallel_read_safe": True, "version": "1"}
