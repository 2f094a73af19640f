"""The taig command, rendering, and validate() reporting every problem."""
from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

from taig_core import (
    ExamplePrimitiveLibrary,
    Graph,
    GraphStore,
    graph_to_dot,
    render_graph,
    save_graph,
    validate,
)
from taig_core.cli import main


def quickstart() -> Graph:
    g = Graph("quick")
    g.add_action("fun_set", args=["count", 5])
    g.add_loop("less", args=["count", 1], negation=True)
    g.add_if("less", args=["count", 3])
    g.add_action("print_args", args=["small %d", 3])
    g.add_else()
    g.add_action("dec", args=["count"])
    g.add_end_if()
    g.add_action("dec", args=["count"])
    g.add_end_loop()
    return g


def test_validate_returns_every_problem(tmp_path):
    g = Graph("bad")
    g.set_halt_condition("fun_set", args=["a", 1])
    g.add_action("nope")
    g.add_if("print_args", args=["x", 1])
    g.add_action("fun_set", args=["only"])
    g.add_action("run_ig", args=["missing_child"])
    g.add_loop("less", args=["k", 1])
    problems = validate(g, ExamplePrimitiveLibrary(), GraphStore(tmp_path))
    codes = [p.code for p in problems]
    assert codes.count("structure") == 1
    assert sorted(codes) == ["arity", "child_graph", "structure", "unknown_pid", "wrong_kind",
                             "wrong_kind"]
    messages = " | ".join(p.message for p in problems)
    assert "halt condition: 'fun_set' is an action primitive, used as a condition" in messages
    assert "node 2 (ACTION): 'fun_set' takes 2 argument(s), given 1" in messages
    assert validate(quickstart(), ExamplePrimitiveLibrary()) == []


def test_dot_shows_nesting_negation_and_branches():
    dot = graph_to_dot(quickstart(), ExamplePrimitiveLibrary())
    assert dot.count("subgraph cluster_") == 2
    assert "WHILE NOT is less" in dot
    assert 'label="true"' in dot and 'label="false"' in dot
    assert "style=\"filled,dashed\"" in dot  # negated condition drawn dashed


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz not installed")
def test_render_svg_and_png(tmp_path):
    svg = render_graph(quickstart(), tmp_path / "g.svg")
    assert svg.read_text().lstrip().startswith(("<?xml", "<svg"))
    png = render_graph(quickstart(), tmp_path / "g.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_validate_convert_render_run(tmp_path, capsys):
    path = save_graph(tmp_path / "quick.yaml", quickstart())
    lib = "taig_core:ExamplePrimitiveLibrary"
    assert main(["validate", str(path), "--library", lib]) == 0
    assert "valid for Example_Primitive_Library (9 nodes)" in capsys.readouterr().out
    assert main(["convert", str(path), "-o", str(tmp_path / "quick.listing")]) == 0
    assert "WHILE NOT less" in (tmp_path / "quick.listing").read_text()
    assert main(["render", str(path), "-o", str(tmp_path / "quick.dot")]) == 0
    capsys.readouterr()
    assert main(["run", str(tmp_path / "quick.listing"), "--library", lib, "--trace"]) == 0
    out = capsys.readouterr().out
    assert "count set to 5" in out and "quick: completed after" in out

    bad = Graph("bad")
    bad.add_action("ghost")
    save_graph(tmp_path / "bad.json", bad)
    assert main(["validate", str(tmp_path / "bad.json"), "--library", lib]) == 1
    assert "unknown primitive 'ghost'" in capsys.readouterr().err
    assert main(["run", str(tmp_path / "nope.yaml"), "--library", lib]) == 2
    assert main(["validate", str(path), "--library", "taig_core:Manager"]) == 2
    assert "is not a primitive library" in capsys.readouterr().err


def test_cli_is_installed_as_a_console_script(tmp_path):
    path = save_graph(tmp_path / "quick.yaml", quickstart())
    exe = shutil.which("taig") or str(__import__("pathlib").Path(sys.executable).with_name("taig"))
    proc = subprocess.run([exe, "validate", str(path), "--library",
                           "taig_core:ExamplePrimitiveLibrary"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
