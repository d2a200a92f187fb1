"""The package's layers (docs/architecture.md): each module imports only the layers below it or
its own package's modules, no import runs in a circle, the top holds at most eight modules
besides ``__init__`` and ``__main__``, and every module is listed in docs/architecture.md.

Imports are read from the source (every ``import`` and ``from ... import`` statement, those
inside functions too, but not the ``if __name__ == "__main__":`` block of a runnable module).
"""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SOURCE = ROOT / "python"
PACKAGE = SOURCE / "rrplane"

#: The layers, lowest first: a module of layer k imports only modules of layers below k and
#: modules of its own package (a folder, or the top for the top-level modules).
LAYERS: tuple[tuple[str, ...], ...] = (
    ("rrplane._core", "rrplane._version", "rrplane._io", "rrplane.errors", "rrplane.symbolic"),
    ("rrplane._params", "rrplane.parameters"),
    ("rrplane.model",),
    ("rrplane.dynamics",),
    ("rrplane.design",),
    ("rrplane.grid",),
    ("rrplane.plot",),
    ("rrplane.paper",),
    ("rrplane.cli",),
    ("rrplane", "rrplane.__main__"),
)


def modules() -> dict[str, Path]:
    """Every module of the package by its dotted name."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        name = ".".join(path.relative_to(SOURCE).with_suffix("").parts)
        out[name.removesuffix(".__init__")] = path
    return out


def _is_main_block(node: ast.AST) -> bool:
    return (isinstance(node, ast.If) and isinstance(node.test, ast.Compare)
            and isinstance(node.test.left, ast.Name) and node.test.left.id == "__name__")


def imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that ``name`` imports."""
    tree = ast.parse(path.read_text())
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    skip = {id(n) for top in tree.body if _is_main_block(top) for n in ast.walk(top)}
    out: set[str] = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name.split(".")[0] == "rrplane")
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) - node.level + 1])
                target = f"{base}.{node.module}" if node.module else base
            else:
                target = node.module or ""
                if target.split(".")[0] != "rrplane":
                    continue
            for a in node.names:
                full = f"{target}.{a.name}"
                out.add(full if full in known else target)
    return out - {name}


def layer(name: str) -> tuple[int, str]:
    """The module's layer and the package it belongs to."""
    best = (-1, "")
    for i, group in enumerate(LAYERS):
        for prefix in group:
            if (name == prefix or name.startswith(prefix + ".")) and len(prefix) > len(best[1]):
                best = (i, prefix)
    assert best[0] >= 0, f"{name} is in no layer of LAYERS"
    return best


def graph() -> dict[str, set[str]]:
    mods = modules()
    known = set(mods) | {"rrplane._core"}
    return {name: imports(name, path, known) for name, path in mods.items()}


def test_every_import_runs_down() -> None:
    up = []
    for name, deps in graph().items():
        mine, home = layer(name)
        for d in deps:
            theirs, their_home = layer(d)
            same_package = their_home == home and home != "rrplane"
            if theirs > mine or (theirs == mine and not same_package and d != "rrplane._core"
                                 and home != their_home):
                up.append(f"{name} (layer {mine}) imports {d} (layer {theirs})")
    assert not up, "\n".join(sorted(up))


def test_no_circle_of_imports() -> None:
    g = graph()
    state: dict[str, int] = {}
    circles: list[str] = []

    def visit(node: str, stack: list[str]) -> None:
        state[node] = 1
        for d in sorted(g.get(node, ())):
            if d == "rrplane" or d not in g:
                continue  # the package itself is the top; _core is compiled
            if state.get(d) == 1:
                circles.append(" -> ".join(stack[stack.index(d):] + [d]) if d in stack
                               else f"{node} -> {d}")
            elif d not in state:
                visit(d, [*stack, d])
        state[node] = 2

    for m in sorted(g):
        if m not in state:
            visit(m, [m])
    assert not circles, "\n".join(circles)


def test_the_top_is_small() -> None:
    top = sorted(p.stem for p in PACKAGE.glob("*.py")
                 if p.stem not in ("__init__", "__main__"))
    assert len(top) <= 8, top


def test_every_module_is_in_the_architecture_page() -> None:
    page = (ROOT / "docs" / "architecture.md").read_text()
    missing = [name for name in modules() if f"`{name}`" not in page]
    assert not missing, f"docs/architecture.md does not list {missing}"


def test_no_source_file_over_500_lines() -> None:
    """The Python package and the Rust crates, tests aside (``*tests.rs``, ``benches/``)."""
    rust = [p for p in (ROOT / "crates").rglob("src/**/*.rs") if not p.stem.endswith("tests")]
    long = {str(p.relative_to(ROOT)): n for p in [*PACKAGE.rglob("*.py"), *rust]
            if (n := len(p.read_text().splitlines())) > 500}
    assert not long, long


def test_no_module_is_named_like_a_name_its_package_exports() -> None:
    """``import rrplane.dynamics.X`` sets the package's attribute X to the module: a module
    named like a function of the package's ``__all__`` would replace that function."""
    import importlib

    clashes = []
    for name, path in modules().items():
        if path.name != "__init__.py":
            continue
        package = importlib.import_module(name)
        subs = {p.stem for p in path.parent.glob("*.py")} | {
            p.name for p in path.parent.iterdir() if (p / "__init__.py").exists()}
        clashes += [f"{name}.{n}" for n in getattr(package, "__all__", ()) if n in subs]
    assert not clashes, clashes
