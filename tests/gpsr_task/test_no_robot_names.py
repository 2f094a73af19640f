"""No GPSR module branches on a robot's name: every robot difference comes from its profile.

An AST scan of every module of :mod:`sim_robots.tasks.gpsr` (and the ``make gpsr`` script) for
string constants equal to a registered robot's name (or its namespace, ``/pepper``) where a
program decides with them: in a comparison (``==``, ``!=``, ``in``, ``not in``, ``match``
cases), or as a default (a parameter's default, a keyword argument, a dict value, a class or
module attribute). Docstrings and other prose are not code and are not scanned.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

import sim_robots.robots  # noqa: F401 - registers the robots
from sim_robots.robots.profiles import robot_names

ROOT = Path(__file__).resolve().parents[2]
GPSR_FILES = sorted((ROOT / "sim_robots" / "tasks" / "gpsr").rglob("*.py")) + [
    ROOT / "examples" / "gpsr_demo.py"]


def _is_name(node: ast.AST) -> bool:
    """A string constant that names a registered robot (or its namespace)."""
    return isinstance(node, ast.Constant) and isinstance(node.value, str) and \
        node.value.strip().strip("/").lower() in robot_names()


def _named(node: ast.AST | None) -> list[ast.Constant]:
    """The robot-name constants of ``node``: itself, or the items of a tuple, list or set."""
    if node is None:
        return []
    if isinstance(node, (ast.Tuple, ast.List, ast.Set)):
        return [item for item in node.elts if _is_name(item)]
    return [node] if _is_name(node) else []


def robot_name_uses(source: str) -> list[tuple[int, str, str]]:
    """(line, what, name) for every comparison with, or default of, a robot's name."""
    found = []

    def add(nodes: list[ast.Constant], what: str) -> None:
        found.extend((n.lineno, what, n.value) for n in nodes)

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Compare):
            for operand in (node.left, *node.comparators):
                add(_named(operand), "comparison")
        elif isinstance(node, ast.match_case) and isinstance(node.pattern, ast.MatchValue):
            add(_named(node.pattern.value), "match case")
        elif isinstance(node, ast.arguments):
            for default in (*node.defaults, *node.kw_defaults):
                add(_named(default), "parameter default")
        elif isinstance(node, ast.keyword):
            add(_named(node.value), f"keyword {node.arg}=")
        elif isinstance(node, ast.Dict):
            for value in node.values:
                add(_named(value), "dict value")
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            add(_named(node.value), "assigned default")
        elif isinstance(node, ast.Call):
            for arg in node.args:
                add(_named(arg), "call argument")
    return found


def test_the_scan_finds_what_it_looks_for():
    source = ('def f(robot="pepper"): ...\n'
              'if robot == "tiago" or name in ("pepper", "x"): ...\n'
              'DEFAULTS = {"robot": "pepper"}\n'
              'NAMESPACE = "/pepper"\n'
              'node.declare_parameter("robot", "tiago")\n'
              'g(robot="tiago")\n'
              '"""the Pepper-like robot says pepper"""\n')
    assert sorted(line for line, _, _ in robot_name_uses(source)) == [1, 2, 2, 3, 4, 5, 6]


@pytest.mark.parametrize("path", GPSR_FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_no_gpsr_module_compares_or_defaults_a_robot_name(path):
    uses = robot_name_uses(path.read_text(encoding="utf-8"))
    assert not uses, f"{path.relative_to(ROOT)}: " + "; ".join(
        f"line {line}: {name!r} as a {what}" for line, what, name in uses)
