"""Issue 19 item 5: block nesting is limited at validation, so a graph that validates also binds,
runs and draws; a NUL byte in a YAML graph file is a clear error, not a traceback."""
from __future__ import annotations

import subprocess
import sys
import threading

import pytest

from taig_core import (
    DefaultMemory,
    ExamplePrimitiveLibrary,
    Executor,
    Graph,
    graph_to_dot,
    validate,
)
from taig_core.errors import ValidationError
from taig_core.formats import save_graph
from taig_core.limits import MAX_BLOCK_DEPTH

LIBRARY = "taig_core.example_library:ExamplePrimitiveLibrary"


def nested(levels: int, kind: str = "IF") -> Graph:
    """``levels`` nested IF (or WHILE) blocks around one ``inc`` of counter ``c``."""
    graph = Graph("deep")
    for _ in range(levels):
        (graph.add_if if kind == "IF" else graph.add_loop)("less_or_no_key", ["c", 1])
    graph.add_action("inc", ["c"])
    for _ in range(levels):
        graph.add_end_if() if kind == "IF" else graph.add_end_loop()
    return graph


def run_in_thread(graph: Graph):
    """Run ``graph`` on a worker thread, as the executor node does; the result or the error."""
    out: dict = {}

    def go() -> None:
        try:
            out["result"] = Executor(ExamplePrimitiveLibrary(), DefaultMemory()).run(graph)
        except BaseException as exc:  # noqa: BLE001 - the test reports it
            out["result"] = exc

    thread = threading.Thread(target=go)
    thread.start()
    thread.join(60)
    return out["result"]


@pytest.mark.parametrize("kind", ["IF", "WHILE"])
def test_nesting_beyond_the_limit_is_a_validation_problem(kind):
    problems = validate(nested(1000, kind), ExamplePrimitiveLibrary())
    assert [p.code for p in problems] == ["nesting"]
    assert problems[0].node_index == MAX_BLOCK_DEPTH
    assert f"nested deeper than {MAX_BLOCK_DEPTH} levels" in problems[0].message
    result = run_in_thread(nested(1000, kind))
    assert isinstance(result, ValidationError), result


@pytest.mark.parametrize("kind", ["IF", "WHILE"])
def test_the_deepest_valid_graph_runs_and_draws(kind):
    graph = nested(MAX_BLOCK_DEPTH, kind)
    assert validate(graph, ExamplePrimitiveLibrary()) == []
    result = run_in_thread(graph)
    assert getattr(result, "error", result) is None
    assert result.outcome.ok, result
    assert "digraph" in graph_to_dot(graph, ExamplePrimitiveLibrary())


def taig(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "taig_core.cli", *args], capture_output=True,
                          text=True, timeout=120)


@pytest.mark.parametrize("command", ["validate", "run", "render"])
def test_taig_refuses_3000_levels_with_one_clear_line(tmp_path, command):
    path = save_graph(tmp_path / "deep.yaml", nested(3000))
    extra = ["-o", str(tmp_path / "deep.dot")] if command == "render" else []
    if command != "render":
        extra = ["--library", LIBRARY]
    done = taig(command, str(path), *extra)
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr and "RecursionError" not in done.stderr
    assert f"blocks nested deeper than {MAX_BLOCK_DEPTH} levels" in done.stderr
    assert not (tmp_path / "deep.dot").exists()


def test_a_nul_byte_in_yaml_is_a_clear_error(tmp_path):
    path = tmp_path / "nul.yaml"
    path.write_text('name: x\nnodes:\n  - {type: ACTION, pid: inc, args: ["a\0b"]}\n')
    done = taig("validate", str(path), "--library", LIBRARY)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert done.stderr.strip() == (f"taig: {path}:3: invalid YAML: character U+0000 is not "
                                   "allowed in YAML (column 39)")


@pytest.mark.ros
def test_the_executor_node_runs_the_deepest_graph_and_refuses_deeper(tmp_path):

    from taig_core.formats import graph_to_yaml
    from taig_interfaces_py import RunRequest
    from tests.fleet import PEPPER, make_fleet

    def deep(levels: int) -> str:
        graph = Graph("deep")
        for _ in range(levels):
            graph.add_if("counter_less", [1000])
        graph.add_action("say", ["deep"])
        for _ in range(levels):
            graph.add_end_if()
        return graph_to_yaml(graph)

    f = make_fleet(tmp_path)
    f.server("robot", f"{f.ns}/robot", PEPPER)
    f.start("executor", "executor", ["-r", f"__ns:={f.ns}", "-p", f"library:={f.ns}/robot",
                                     "-p", f"graph_dir:={f.graph_dir}"])
    f.ready_or_stopped()
    try:
        ended = {}
        for levels in (MAX_BLOCK_DEPTH, 1000):
            after = f.probe.mark()
            run_id = f"deep-{levels}"
            f.probe.run_request(RunRequest(request_id=run_id, graph_text=deep(levels)))
            ended[levels] = f.probe.wait_status(
                lambda s, run_id=run_id, seq=after[0]: s.seq > seq and s.last_run_id == run_id
                and s.state == "idle", 60.0)
            assert ended[levels] is not None, f.logs()
        assert ended[MAX_BLOCK_DEPTH].last_outcome == "completed", ended[MAX_BLOCK_DEPTH]
        assert ended[1000].last_outcome == "rejected"
        assert f"blocks nested deeper than {MAX_BLOCK_DEPTH} levels" in ended[1000].last_error
    finally:
        f.stop_all()
