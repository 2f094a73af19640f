"""The architecture holds: the import contracts of ``.importlinter``, no import cycles, and no
import inside a function that is not marked as deferred on purpose.

A function-level import of our own packages is allowed only for start-up time or an optional
dependency (rclpy after ``configure_environment()``, aiohttp, the simulator ...), and says so
with a ``# deferred: <why>`` comment on its line or the line above. Hiding a circle is not such
a reason: the cycle test sees function-level imports too (grimp reads every import).
"""
from __future__ import annotations

import ast
import os
import re
import subprocess
import sys
from pathlib import Path

import grimp
import networkx as nx

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("taig_core", "taig_interfaces_py", "taig_ros", "sim_robots", "cqi_learning")
DEFERRED = re.compile(r"#\s*deferred:\s*\S")

# Cycles tolerated for now, each with the reason and who removes it; the test fails once one is
# gone, so the list only shrinks.
KNOWN_CYCLES: set[frozenset[str]] = set()


def _module_name(path: Path) -> str:
    parts = list(path.with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imported(node: ast.Import | ast.ImportFrom, relative: Path) -> list[str]:
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if not node.level:
        return [node.module or ""]
    package = _module_name(relative).split(".")
    if relative.name != "__init__.py":
        package.pop()
    base = package[:len(package) - node.level + 1]
    return [".".join(base + ([node.module] if node.module else []))]


def _function_imports(root: Path, relative: Path) -> list[tuple[int, str]]:
    """``(line, module)`` of every import of ours inside a function of ``root / relative``."""
    path = root / relative
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    found = []
    for function in ast.walk(tree):
        if not isinstance(function, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        for node in ast.walk(function):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                found += [(node.lineno, name) for name in _imported(node, relative)
                          if name.split(".")[0] in PACKAGES]
    return sorted(set(found))


def _source_files() -> list[Path]:
    return [path.relative_to(ROOT) for package in PACKAGES
            for path in sorted((ROOT / package).rglob("*.py"))]


def test_function_level_imports_of_ours_say_why_they_are_deferred():
    unmarked = []
    for relative in _source_files():
        path = ROOT / relative
        lines = path.read_text(encoding="utf-8").splitlines()
        for line, module in _function_imports(ROOT, relative):
            here, above = lines[line - 1], lines[line - 2] if line > 1 else ""
            if not (DEFERRED.search(here) or DEFERRED.search(above)):
                unmarked.append(f"{relative}:{line}: import of {module}")
    assert not unmarked, (
        "imports inside functions without a '# deferred: <why>' comment (move them to the "
        "top of the module, or say why they wait):\n" + "\n".join(unmarked))


def test_the_scan_sees_a_function_level_import(tmp_path):
    package = tmp_path / "taig_ros"
    package.mkdir()
    (package / "sample.py").write_text(
        "def f():\n    from taig_core import Graph\n    from . import runtime\n    import os\n")
    found = _function_imports(tmp_path, Path("taig_ros/sample.py"))
    assert found == [(2, "taig_core"), (3, "taig_ros")]


def _import_graph() -> nx.DiGraph:
    graph = grimp.build_graph(*PACKAGES, cache_dir=None, exclude_type_checking_imports=False)
    edges = nx.DiGraph()
    for module in graph.modules:
        for imported in graph.find_modules_directly_imported_by(module):
            edges.add_edge(module, imported)
    return edges


def test_no_two_modules_import_each_other_in_a_cycle():
    edges = _import_graph()
    cycles = {frozenset(c) for c in nx.strongly_connected_components(edges) if len(c) > 1}
    cycles |= {frozenset({m}) for m in nx.nodes_with_selfloops(edges)}
    new = cycles - KNOWN_CYCLES
    report = []
    for cycle in sorted(new, key=sorted):
        loop = nx.find_cycle(edges.subgraph(cycle))
        path = " -> ".join([a for a, _ in loop] + [loop[0][0]])
        report.append(f"{path}  ({len(cycle)} modules import each other around it)")
    assert not new, "import cycles:\n" + "\n".join(report)
    stale = KNOWN_CYCLES - cycles
    assert not stale, f"known cycles that are gone (remove them from KNOWN_CYCLES): {stale}"


def test_import_contracts_hold():
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    code = "from importlinter.cli import lint_imports_command; lint_imports_command()"
    done = subprocess.run(
        [sys.executable, "-c", code, "--config", str(ROOT / ".importlinter"), "--no-cache"],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, f"import-linter:\n{done.stdout}\n{done.stderr}"
