"""sitl/fc's layout, read from its modules' imports: each package imports only the ones below
it (docs/developers.md, "Rules the packages keep"), no circle, no import hidden in a function, and
no hand-written module over 400 lines."""

from __future__ import annotations

import ast
from pathlib import Path

import sitl.fc

FC = Path(sitl.fc.__file__).parent
MAX_LINES = 400
BELOW_COMMANDER = frozenset({"navigator", "control", "estimation", "topics", "params"})
ALLOWED: dict[str, frozenset[str]] = {
    "params": frozenset(),
    "topics": frozenset({"params"}),
    "estimation": frozenset({"topics", "params"}),
    "control": frozenset({"topics", "params"}),
    "navigator": frozenset({"topics", "params"}),
    "simulator": frozenset({"topics", "params"}),
    "commander": BELOW_COMMANDER,
    "mavlink": BELOW_COMMANDER | {"commander"},
}
"""What each layer of sitl/fc may import besides itself; the root (the process, the parameter
table, the startup configuration, the stage timer) may import every layer."""


def _module_name(path: Path) -> str:
    parts = path.relative_to(FC).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(("sitl.fc", *parts))


MODULES = {_module_name(path): path for path in sorted(FC.rglob("*.py"))}


def _layer(module: str) -> str:
    """The package a module of sitl/fc belongs to ("root" for the root's own modules)."""
    parts = module.split(".")[2:]
    if not parts:
        return "root"
    if len(parts) == 1 and not (FC / parts[0]).is_dir():
        return "params" if parts[0] == "params" else "root"
    return parts[0]


def _targets(module: str, node: ast.Import | ast.ImportFrom) -> list[str]:
    """The sitl.fc modules an import statement names (others are left out)."""
    if isinstance(node, ast.Import):
        names = [alias.name for alias in node.names]
    else:
        base = node.module or ""
        if node.level:
            package = module if MODULES[module].name == "__init__.py" else module.rsplit(".", 1)[0]
            anchor = package.split(".")
            anchor = anchor[: len(anchor) - node.level + 1]
            base = ".".join([*anchor, base]) if base else ".".join(anchor)
        names = [
            f"{base}.{alias.name}" for alias in node.names if f"{base}.{alias.name}" in MODULES
        ]
        names = names or [base]
    return [name for name in names if name in MODULES]


def _imports(module: str) -> tuple[list[str], list[tuple[int, str]]]:
    """The sitl.fc modules `module` imports at its top level, and those imported anywhere
    else (line, module): inside a function, a class or a conditional block."""
    tree = ast.parse(MODULES[module].read_text(), str(MODULES[module]))
    top = [node for node in tree.body if isinstance(node, ast.Import | ast.ImportFrom)]
    nested = [
        node
        for node in ast.walk(tree)
        if isinstance(node, ast.Import | ast.ImportFrom) and node not in top
    ]
    top_targets = [target for node in top for target in _targets(module, node)]
    nested_targets = [(node.lineno, t) for node in nested for t in _targets(module, node)]
    return top_targets, nested_targets


GRAPH = {module: _imports(module)[0] for module in MODULES}


def test_every_package_of_sitl_fc_imports_only_the_packages_below_it():
    upward = [
        f"{module} -> {target}"
        for module, targets in GRAPH.items()
        for target in targets
        if (layer := _layer(module)) != "root"
        and _layer(target) != layer
        and _layer(target) not in ALLOWED[layer]
    ]
    assert upward == []


def test_every_module_of_sitl_fc_is_in_a_known_layer():
    assert {_layer(module) for module in MODULES} <= {"root", *ALLOWED}


def _circle() -> list[str] | None:
    """The first circle of imports found among sitl/fc's modules (None: there is none)."""
    done: set[str] = set()

    def visit(module: str, path: list[str]) -> list[str] | None:
        if module in path:
            return [*path[path.index(module) :], module]
        if module in done:
            return None
        for target in GRAPH[module]:
            circle = visit(target, [*path, module])
            if circle is not None:
                return circle
        done.add(module)
        return None

    return next((c for module in MODULES if (c := visit(module, [])) is not None), None)


def test_the_modules_of_sitl_fc_import_each_other_in_no_circle():
    assert _circle() is None


def test_no_module_of_sitl_fc_imports_sitl_fc_inside_a_function_or_block():
    hidden = [
        f"{module}:{line} imports {target}"
        for module in MODULES
        for line, target in _imports(module)[1]
    ]
    assert hidden == []


def test_every_module_of_sitl_fc_has_at_most_400_lines():
    long = {
        module: lines
        for module, path in MODULES.items()
        if (lines := len(path.read_text().splitlines())) > MAX_LINES
    }
    assert long == {}
