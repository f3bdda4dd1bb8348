"""The import graph and the size of functions: the layering docs/architecture.md states."""

from __future__ import annotations

import ast
import pathlib

import motioncone

PACKAGE = pathlib.Path(motioncone.__file__).parent


def _modules() -> dict[str, ast.Module]:
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        name = ".".join(path.relative_to(PACKAGE.parent).with_suffix("").parts)
        out[name.removesuffix(".__init__")] = ast.parse(path.read_text())
    return out


def _imports(name: str, tree: ast.Module) -> list[tuple[str, list[str]]]:
    """(module imported, names) for every motioncone import of a module, at any depth."""
    package = name if name in _PACKAGES else name.rpartition(".")[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.startswith("motioncone"):
                found.append((mod, [a.name for a in node.names]))
    return found


_PACKAGES = {"motioncone", "motioncone.sim", "motioncone.planning", "motioncone.validation"}

#: Known violations of the simulator package (long functions, private imports), listed
#: here so that nothing else can join them; empty: there are none.
_SIM_PENDING: set[str] = set()


def test_no_module_imports_another_modules_private_names():
    bad = []
    for name, tree in _modules().items():
        for mod, names in _imports(name, tree):
            for n in names:
                private = n.startswith("_") and not n.startswith("__")
                if (private and not mod.endswith("._checks") and mod != name
                        and name not in _SIM_PENDING):
                    bad.append(f"{name} imports {n} from {mod}")
    assert not bad, bad


def test_the_import_graph_has_no_cycle():
    modules = _modules()
    graph = {
        name: {m for m, _ in _imports(name, tree) if m in modules and m != name}
        for name, tree in modules.items()
    }
    # the package __init__ files re-export; they are the top, not a layer
    for pkg in _PACKAGES:
        for deps in graph.values():
            deps.discard(pkg)
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in graph.get(node, ()):
            assert state.get(nxt) != 1, "import cycle: " + " -> ".join(path + [nxt])
            if nxt not in state:
                visit(nxt, path + [nxt])
        state[node] = 2

    for node in graph:
        if node not in state:
            visit(node, [node])


def test_lower_layers_do_not_import_higher_ones():
    above_bounds = {"motioncone.cli", "motioncone.plot", "motioncone.sim", "motioncone.robust",
                    "motioncone.symbolic", "motioncone.planning", "motioncone.validation"}
    core = ["motioncone.friction_cone", "motioncone.contact", "motioncone.wrench_cone",
            "motioncone.limit_surface", "motioncone.exact_limit_surface",
            "motioncone.pressure", "motioncone.polyhedral_cone", "motioncone.motion_cone",
            "motioncone.closed_form", "motioncone.push", "motioncone.bounds",
            "motioncone.steady_turn"]
    modules = _modules()
    for name in core:
        deps = {m for m, _ in _imports(name, modules[name])}
        higher = {m for m in deps if any(m == h or m.startswith(h + ".") for h in above_bounds)}
        assert not higher, (name, higher)
    pressure = {m for m, _ in _imports("motioncone.pressure", modules["motioncone.pressure"])}
    assert not pressure & {"motioncone.exact_limit_surface", "motioncone.push",
                           "motioncone.bounds"}, pressure  # a load knows no robot


def test_no_function_is_longer_than_80_lines_of_code():
    long = []
    for name, tree in _modules().items():
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                body = node.body
                if (body and isinstance(body[0], ast.Expr)
                        and isinstance(getattr(body[0], "value", None), ast.Constant)):
                    body = body[1:]  # the docstring
                if not body:
                    continue
                lines = body[-1].end_lineno - body[0].lineno + 1
                if lines > 80 and name not in _SIM_PENDING:
                    long.append(f"{name}.{node.name}: {lines} lines")
    assert not long, long


def test_the_top_level_is_curated():
    public = [n for n in motioncone.__all__ if not n.startswith("_")]
    assert 20 <= len(public) <= 32, len(public)
    for n in motioncone.__all__:
        assert getattr(motioncone, n) is not None
    # the cross-check routes live in motioncone.reference, not at the top level
    for n in ("lp_curvature_bounds", "robot_half_planes", "object_motion_cone"):
        assert n not in motioncone.__all__
        assert hasattr(motioncone.reference, n)


def test_dir_lists_the_public_names_and_no_import_helpers():
    names = dir(motioncone)
    for helper in ("Any", "TYPE_CHECKING", "annotations", "importlib"):
        assert helper not in names
    assert set(motioncone.__all__) <= set(names)
    assert {"sim", "cases", "numerics"} <= set(names)
