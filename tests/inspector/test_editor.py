"""The graph editor's server side (issue 20, item 1): palette, open, check and save.

The real :class:`InspectorServer` over the fake node (no ROS) with the fake Pepper's library
description, driven through aiohttp's test client with the page's own Host and Origin.
"""
from __future__ import annotations

import asyncio
import json
import threading

import pytest
from aiohttp.test_utils import TestClient, TestServer

from taig_core import Graph, load_graph, save_graph
from taig_core.blocks import register_block, unregister_block
from taig_core.formats import graph_to_dict
from taig_ros.tools.inspector.edit import describe, main, read_description
from taig_ros.tools.inspector.editor import content_hash
from tests.core.test_block_registry import RepeatBlock
from tests.inspector.fake_node import inspector_app

PEPPER = "taig_ros.testing.fake_robots:FakePepperLibrary"


def _count() -> Graph:
    g = Graph("count")
    g.add_loop("counter_less", [3])
    g.add_action("inc_counter")
    g.add_end_loop()
    return g


@pytest.fixture
def site(tmp_path):
    """(graph_dir, call): ``call(method, path, json=..., headers=...)`` -> (status, body)."""
    save_graph(tmp_path / "count.yaml", _count())
    server, _posted = inspector_app(tmp_path)
    server.node.library_description = describe(PEPPER)
    loop = asyncio.new_event_loop()
    client = TestClient(TestServer(server.app, host="127.0.0.1"), loop=loop)
    loop.run_until_complete(client.start_server())
    port = client.server.port
    server.access.configure("127.0.0.1", port, log=lambda line: None)
    own = {"Origin": f"http://127.0.0.1:{port}"}

    def call(method, path, json_body=None, headers=None):
        async def go():
            response = await client.request(method, path, json=json_body,
                                            headers=own if headers is None else headers)
            text = await response.text()
            try:
                return response.status, json.loads(text)
            except ValueError:
                return response.status, text
        return loop.run_until_complete(go())

    yield tmp_path, call, server
    loop.run_until_complete(client.close())
    loop.close()


def _opened(call, name="count"):
    status, body = call("GET", f"/api/editor/graph/{name}")
    assert status == 200, body
    return body


def test_the_palette_lists_primitives_blocks_and_graphs(site):
    graph_dir, call, _server = site
    status, body = call("GET", "/api/editor/palette")
    assert status == 200
    prims = {p["pid"]: p for p in body["library"]["primitives"]}
    assert prims["say"]["kind"] == "action" and prims["say"]["description"] == "Say the text."
    assert prims["say"]["names"] == ["text"] and prims["say"]["min_args"] == 1
    assert prims["counter_less"]["kind"] == "condition"
    assert prims["run_ig"]["runs_graph"]
    kinds = {b["kind"]: b for b in body["blocks"]}
    assert set(kinds) == {"ACTION", "IF", "WHILE"}
    assert [f["name"] for f in kinds["IF"]["forms"]] == ["IF", "ELSE", "END_IF"]
    assert body["graphs"] == ["count"]


def test_a_registered_block_appears_in_the_palette_and_saves(site):
    graph_dir, call, _server = site
    register_block(RepeatBlock)
    try:
        status, body = call("GET", "/api/editor/palette")
        forms = next(b for b in body["blocks"] if b["kind"] == "REPEAT")["forms"]
        assert [(f["name"], f["role"]) for f in forms] == [("REPEAT", "open"),
                                                             ("END_REPEAT", "close")]
        g = Graph("thrice")
        g.add_node("REPEAT", args=[3])
        g.add_action("inc_counter")
        g.add_node("END_REPEAT")
        status, body = call("POST", "/api/editor/save",
                            {"name": "thrice", "graph": graph_to_dict(g), "hash": None})
        assert status == 200, body
        assert [n.type.value for n in load_graph(graph_dir / "thrice.yaml").nodes] == \
            ["REPEAT", "ACTION", "END_REPEAT"]
    finally:
        unregister_block(RepeatBlock)


def test_open_gives_the_graph_and_its_file_hash(site):
    graph_dir, call, _server = site
    body = _opened(call)
    assert body["hash"] == content_hash((graph_dir / "count.yaml").read_bytes())
    assert [n["type"] for n in body["graph"]["nodes"]] == ["WHILE", "ACTION", "END_WHILE"]
    status, body = call("GET", "/api/editor/graph/nothing_here")
    assert status == 404 and "no graph named 'nothing_here'" in body["error"]


def test_save_validates_against_the_library_first_and_writes_nothing_when_invalid(site):
    graph_dir, call, _server = site
    before = (graph_dir / "count.yaml").read_bytes()
    opened = _opened(call)
    graph = opened["graph"]
    graph["nodes"][0].update(pid="inc_counter", args=[])  # an action used as a condition
    graph["nodes"][1]["args"] = ["too", "many"]    # inc_counter takes none
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": graph, "hash": opened["hash"]})
    assert status == 422
    assert body["error"].startswith("not saved: 2 problem(s) with library Fake_Pepper_Library")
    assert [(p["code"], p["node_index"]) for p in body["problems"]] == \
        [("wrong_kind", 0), ("arity", 1)]
    assert (graph_dir / "count.yaml").read_bytes() == before
    # unbalanced blocks are the compiler's refusal, also before any write
    graph = _opened(call)["graph"]
    del graph["nodes"][2]
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": graph, "hash": opened["hash"]})
    assert status == 422 and body["problems"][0]["code"] == "structure", body
    # a nested graph missing from the directory
    graph = _opened(call)["graph"]
    graph["nodes"].insert(1, {"type": "ACTION", "pid": "run_ig", "args": ["nowhere"]})
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": graph, "hash": opened["hash"]})
    assert status == 422 and body["problems"][0]["code"] == "child_graph", body
    # malformed documents are a 400 with the parser's reason
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": {"nodes": [{"type": "LOOPY"}]}, "hash": None})
    assert status == 400 and "'type' must be one of" in body["error"]
    assert (graph_dir / "count.yaml").read_bytes() == before
    assert sorted(p.name for p in graph_dir.iterdir()) == ["count.yaml"]


def test_save_writes_atomically_and_answers_the_new_hash(site, monkeypatch):
    graph_dir, call, _server = site
    opened = _opened(call)
    graph = opened["graph"]
    graph["nodes"].insert(1, {"type": "ACTION", "pid": "say", "args": ["again"]})
    graph["halt_condition"] = {"pid": "counter_less", "args": [0], "negate": True}
    import taig_core.store as store_module  # deferred: to watch the core's writer in this test
    written = []
    real = store_module.atomic_write_text

    def watched(path, text):
        written.append(path)
        real(path, text)
    monkeypatch.setattr(store_module, "atomic_write_text", watched)
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": graph, "hash": opened["hash"]})
    assert status == 200, body
    assert written == [graph_dir / "count.yaml"]  # the core's atomic writer, once
    saved = load_graph(graph_dir / "count.yaml")
    assert [n.pid for n in saved.nodes] == ["counter_less", "say", "inc_counter", None]
    assert saved.halt_condition.pid == "counter_less" and saved.halt_condition.negate
    assert body["hash"] == content_hash((graph_dir / "count.yaml").read_bytes())
    assert not [p for p in graph_dir.iterdir() if p.name.endswith(".tmp")]
    # a second save from the same page goes on from the new hash
    status, again = call("POST", "/api/editor/save",
                         {"name": "count", "graph": graph, "hash": body["hash"]})
    assert status == 200 and again["hash"] == body["hash"]


def test_a_file_changed_on_disk_since_it_was_opened_is_not_overwritten(site):
    graph_dir, call, _server = site
    opened = _opened(call)
    other = _count()
    other.add_action("say", ["taught meanwhile"])
    save_graph(graph_dir / "count.yaml", other)  # the dialogue saves meanwhile
    theirs = (graph_dir / "count.yaml").read_bytes()
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": opened["graph"], "hash": opened["hash"]})
    assert status == 409
    assert body["error"] == ("not saved: count.yaml changed on disk since it was opened: "
                             "reload it first")
    assert (graph_dir / "count.yaml").read_bytes() == theirs
    (graph_dir / "count.yaml").unlink()
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": opened["graph"], "hash": opened["hash"]})
    assert status == 409 and "was deleted on disk" in body["error"]
    assert not (graph_dir / "count.yaml").exists()


def test_a_new_graph_does_not_overwrite_one_of_the_same_name(site):
    graph_dir, call, _server = site
    before = (graph_dir / "count.yaml").read_bytes()
    g = Graph("count")
    g.add_action("say", ["hello"])
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": graph_to_dict(g), "hash": None})
    assert status == 409 and "a graph named 'count' exists already" in body["error"]
    assert (graph_dir / "count.yaml").read_bytes() == before
    status, body = call("POST", "/api/editor/save",
                        {"name": "hello", "graph": graph_to_dict(g), "hash": None})
    assert status == 200 and body["file"] == "hello.yaml"
    assert load_graph(graph_dir / "hello.yaml").name == "hello"
    status, body = call("POST", "/api/editor/save",
                        {"name": "../escape", "graph": graph_to_dict(g), "hash": None})
    assert status == 400 and "'..'" in body["error"]


def test_two_saves_of_one_version_race_and_only_one_is_written(site):
    graph_dir, call, server = site
    opened = _opened(call)
    results = []

    def save(text):
        graph = json.loads(json.dumps(opened["graph"]))
        graph["nodes"].insert(1, {"type": "ACTION", "pid": "say", "args": [text]})
        results.append(server.editor.save({"name": "count", "graph": graph,
                                           "hash": opened["hash"]})[0])
    threads = [threading.Thread(target=save, args=(f"t{i}",)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(10)
    assert sorted(results) == [200, 409, 409, 409]


def test_a_save_from_another_origin_is_refused_before_it_is_read(site):
    graph_dir, call, server = site
    before = (graph_dir / "count.yaml").read_bytes()
    opened = _opened(call)
    graph = opened["graph"]
    graph["nodes"] = [{"type": "ACTION", "pid": "say", "args": ["pwned"]}]
    port = server.access.port
    save = {"name": "count", "graph": graph, "hash": opened["hash"]}
    for headers in ({"Origin": "http://evil.example"}, {"Origin": "null"}, {},
                    {"Origin": f"http://127.0.0.1:{port + 1}"},
                    {"Origin": f"http://127.0.0.1:{port}", "Host": f"rebind.test:{port}"}):
        status, text = call("POST", "/api/editor/save", save, headers=headers)
        assert status == 403 and text.startswith("403 refused"), (headers, status, text)
        status, text = call("POST", "/api/editor/check", save, headers=headers)
        assert status == 403, headers
    assert (graph_dir / "count.yaml").read_bytes() == before
    assert server.access.refused["origin"] >= 8 and server.access.refused["host"] >= 2


def test_check_answers_problems_and_the_drawing(site):
    graph_dir, call, _server = site
    graph = _opened(call)["graph"]
    graph["nodes"][1]["pid"] = "no_such"
    status, body = call("POST", "/api/editor/check", {"graph": graph})
    assert status == 200
    assert [p["code"] for p in body["problems"]] == ["unknown_pid"]
    drawing = body["drawing"]
    assert [n["pid"] for n in drawing["nodes"]] == ["counter_less", "no_such", None]
    assert "svg" in drawing or "dot" in drawing


def test_without_a_library_nothing_is_saved_and_the_page_is_told_why(site):
    graph_dir, call, server = site
    server.node.library_description = None
    status, body = call("GET", "/api/editor/palette")
    assert status == 200 and body["library"] is None
    opened = _opened(call)
    status, body = call("POST", "/api/editor/save",
                        {"name": "count", "graph": opened["graph"], "hash": opened["hash"]})
    assert status == 503 and "no library description yet" in body["error"]


def test_taig_edit_writes_and_reads_a_description_file(tmp_path, capsys):
    out = tmp_path / "pepper.json"
    assert main(["--graph-dir", str(tmp_path), "--library", PEPPER,
                 "--write-description", str(out)]) == 0
    description = read_description(out)
    assert description.library == "Fake_Pepper_Library"
    assert description.get("counter_less").kind == "condition"
    out.write_text("{}", encoding="utf-8")
    assert main(["--graph-dir", str(tmp_path), "--library-description", str(out)]) == 2
    assert "is not a library description" in capsys.readouterr().err


def test_taig_edit_serves_the_editor_with_no_robot_and_refuses_other_origins(tmp_path):
    import re
    import signal
    import subprocess
    import sys
    import urllib.error
    import urllib.request
    from pathlib import Path

    from taig_ros.testing.waiting import wait_for

    save_graph(tmp_path / "count.yaml", _count())
    root = Path(__file__).resolve().parents[2]
    log = tmp_path / "edit.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "taig_ros.tools.inspector.edit", "--graph-dir", str(tmp_path),
             "--library", PEPPER, "--port", "0"], cwd=root, stdout=out, stderr=subprocess.STDOUT)
    try:
        found = wait_for(lambda: re.search(r"serving (http://127\.0\.0\.1:(\d+)/)editor",
                                           log.read_text()), 60, lambda: log.read_text())
        base, port = found.group(1), found.group(2)
        with urllib.request.urlopen(base + "editor") as page:
            assert b"TAIG graph editor" in page.read()
        with urllib.request.urlopen(base + "api/editor/palette") as answer:
            assert json.load(answer)["library"]["name"] == "Fake_Pepper_Library"

        def post(origin):
            body = json.dumps({"name": "count", "hash": None, "graph": {"nodes": []}}).encode()
            request = urllib.request.Request(base + "api/editor/save", body, method="POST",
                                             headers={"Content-Type": "application/json",
                                                      "Origin": origin})
            try:
                with urllib.request.urlopen(request) as answer:
                    return answer.status, json.load(answer)
            except urllib.error.HTTPError as exc:
                text = exc.read().decode()
                return exc.code, json.loads(text) if text.startswith("{") else text
        status, text = post("http://evil.example")
        assert status == 403 and "is not this page's origin" in text
        status, body = post(f"http://127.0.0.1:{port}")
        assert status == 409 and "exists already" in body["error"]  # admitted, and checked
    finally:
        proc.send_signal(signal.SIGINT)
        assert proc.wait(20) == 0, log.read_text()


def test_the_drawing_is_the_picture_taig_render_draws(site, tmp_path_factory):
    import shutil

    from taig_core.cli import main as taig

    if shutil.which("dot") is None:
        pytest.skip("Graphviz 'dot' is not installed")
    graph_dir, call, _server = site
    status, body = call("POST", "/api/editor/check", {"graph": _opened(call)["graph"]})
    out = tmp_path_factory.mktemp("render") / "count.svg"
    assert taig(["render", str(graph_dir / "count.yaml"), "-o", str(out)]) == 0
    assert body["drawing"]["svg"] == out.read_text(encoding="utf-8")
