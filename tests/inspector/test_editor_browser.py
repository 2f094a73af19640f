"""The graph editor in real headless Chromium (issue 20, item 1): build, save, run, see it lit.

The real :class:`InspectorServer` runs in this process over the fake node of
:mod:`tests.inspector.fake_node` (no ROS), with the fake Pepper's library description. Its
``run_graph`` runs the saved graph on the fake Pepper (:mod:`taig_ros.testing.fake_robots`)
with the core's executor and hands the page the statuses and events a ROS executor would
publish, so the live view lights the run as it does on a robot. The graph is built by mouse
(palette, rows, drag) and keyboard (arguments, Ctrl+D, Delete, Ctrl+Z / Ctrl+Y, Alt+arrows,
Ctrl+S). The editor's screenshot goes to ``out/editor.png`` (``docs/editor.png`` is a copy).
"""
from __future__ import annotations

import itertools
import os
import threading
import time
from pathlib import Path

import pytest

from taig_core import Executor, Graph, GraphStore, load_graph, save_graph
from taig_interfaces_py import ExecutionEvent, ExecutorStatus
from taig_ros.testing.fake_robots import FakePepperLibrary, FakeRobotMemory
from taig_ros.testing.waiting import poll
from taig_ros.tools.inspector.edit import describe
from taig_ros.tools.inspector.state import Item
from tests.inspector.test_access_browser import CHROMIUM, LAUNCH_ARGS, Loop, _inspector

if not os.access(CHROMIUM, os.X_OK):
    pytest.skip(f"{CHROMIUM} is not installed (make system-deps installs Debian's chromium)",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")

WAIT_MS = 20_000
OUT = Path(__file__).resolve().parents[2] / "out"
PEPPER = "taig_ros.testing.fake_robots:FakePepperLibrary"
STEP_PAUSE = 0.04
"""Seconds the fake run waits after each node starts, so the page sees the node lit."""


class FakeRun:
    """``run_graph`` for the fake node: the graph runs on the fake Pepper in a thread, and its
    core events go to the page as the ROS executor's wire statuses and events."""

    def __init__(self, node, graph_dir) -> None:
        self.node, self.store = node, GraphStore(graph_dir)
        self.memory = FakeRobotMemory()
        self.seq = itertools.count(1)
        self.results: list = []
        self.thread: threading.Thread | None = None

    def feed(self, kind: str, message) -> None:
        self.node.items.append(Item(kind, message, time.time()))

    def __call__(self, name: str) -> str:
        self.node.calls.append(("run", name))
        run_id = f"edit{next(self.seq)}"
        graph = self.store.load(name)

        def observe(event) -> None:
            self.feed("event", ExecutionEvent(
                run_id=run_id, seq=next(self.seq), kind=event.kind.value, graph=str(event.graph),
                depth=event.depth, node_index=event.node_index, node_type=event.node_type,
                pid=event.pid, args=tuple(event.args), result=event.result,
                message=event.message or "", robot="/pepper"))
            if event.kind.value == "node_started":
                time.sleep(STEP_PAUSE)

        def run() -> None:
            self.feed("status", ExecutorStatus(state="running", seq=next(self.seq),
                                               run_id=run_id, graph=name, robot="/pepper"))
            result = Executor(FakePepperLibrary(), self.memory, self.store,
                              observers=[observe]).run(graph)
            self.results.append(result)
            self.feed("status", ExecutorStatus(
                state="idle", seq=next(self.seq), robot="/pepper", last_run_id=run_id,
                last_graph=name, last_outcome=result.outcome.value, last_error=result.error,
                last_steps=result.steps))

        self.thread = threading.Thread(target=run, daemon=True)
        self.thread.start()
        return run_id


@pytest.fixture
def editor(tmp_path):
    count = Graph("count")
    count.add_action("inc_counter")
    save_graph(tmp_path / "count.yaml", count)
    loop = Loop()
    playwright = sync_api.sync_playwright().start()
    browser = None
    try:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=LAUNCH_ARGS,
                                             headless=True)
        server, _posted, _log, port = _inspector(loop, tmp_path)
        server.node.library_description = describe(PEPPER)
        runner = FakeRun(server.node, tmp_path)
        server.node.run_graph = runner
        server.node.items.append(Item("presence", 1, time.time()))
        context = browser.new_context(viewport={"width": 1400, "height": 1000}, bypass_csp=True)
        page = context.new_page()
        page.set_default_timeout(WAIT_MS)
        errors: list[str] = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.goto(f"http://127.0.0.1:{port}/editor")
        page.wait_for_selector("body[data-palette=ready]")
        yield page, tmp_path, runner, errors
        context.close()
    finally:
        if browser is not None:
            browser.close()
        playwright.stop()
        loop.close()


def _rows(page) -> list[str]:
    return page.eval_on_selector_all("#ed-rows .ed-words", "ws => ws.map(w => w.textContent)")


def _arg(page, index: int, text: str) -> None:
    page.click(f"#ed-node-fields .ed-arg[data-arg='{index}']")
    page.keyboard.press("Control+A")
    page.keyboard.type(text)
    page.keyboard.press("Enter")


def _select(page, row: int) -> None:
    page.click(f"#ed-rows .ed-row[data-index='{row}'] .ed-words")


def test_build_an_if_and_a_while_by_mouse_and_keyboard_save_and_run_it(editor):
    page, graph_dir, runner, errors = editor
    page.click("#ed-new-name")
    page.keyboard.type("patrol")
    page.keyboard.press("Enter")
    page.wait_for_function("document.body.dataset.nodes === '0'")
    # WHILE counter_less 3 (the palette's block; the condition's one argument typed)
    page.click(".ed-block[data-kind='WHILE']")
    assert _rows(page) == ["WHILE counter_less", "END_WHILE"]
    _arg(page, 0, "3")
    # inside the loop: inc_counter, then an IF on a condition picked from the palette
    page.click(".ed-prim[data-pid='inc_counter']")
    page.click(".ed-block[data-kind='IF']")
    page.click(".ed-prim.ed-condition[data-pid='counter_less']")
    _arg(page, 0, "2")
    page.focus("#ed-node-fields .ed-negate")
    page.keyboard.press("Space")  # NOT: the IF holds once the counter reached 2
    page.click(".ed-prim[data-pid='say']")
    _arg(page, 0, "big")
    _select(page, 2)
    page.click("#ed-node-fields .ed-add-middle")  # "add ELSE"
    page.click(".ed-prim[data-pid='say']")
    _arg(page, 0, "small")
    assert _rows(page) == ["WHILE counter_less 3", "ACTION inc_counter",
                           "IF NOT counter_less 2", "ACTION say big", "ELSE",
                           "ACTION say small", "END_IF", "END_WHILE"]
    # keyboard: duplicate, delete, undo, redo
    page.click("#ed-rows .ed-row[data-index='5'] .ed-index")
    page.keyboard.press("Control+D")
    assert _rows(page)[6] == "ACTION say small" and len(_rows(page)) == 9
    page.keyboard.press("Delete")
    assert len(_rows(page)) == 8
    page.keyboard.press("Control+Z")
    assert len(_rows(page)) == 9
    page.keyboard.press("Control+Y")
    assert len(_rows(page)) == 8
    # Alt+arrows step a whole block: the IF out of the loop's end and back
    _select(page, 2)
    page.keyboard.press("Alt+ArrowDown")
    assert _rows(page)[2:4] == ["END_WHILE", "IF NOT counter_less 2"]
    page.keyboard.press("Alt+ArrowUp")
    assert _rows(page)[2] == "IF NOT counter_less 2" and _rows(page)[7] == "END_WHILE"
    # deleting a closing node deletes its whole block; undo brings it back
    _select(page, 6)
    page.keyboard.press("Delete")
    assert _rows(page) == ["WHILE counter_less 3", "ACTION inc_counter", "END_WHILE"]
    page.click("#ed-undo")
    assert len(_rows(page)) == 8
    # set_counter 0 added at the end, then dragged by its handle to the top
    _select(page, 7)
    page.click(".ed-prim[data-pid='set_counter']")
    _arg(page, 0, "0")
    assert _rows(page)[8] == "ACTION set_counter 0"
    handle = page.locator("#ed-rows .ed-row[data-index='8'] .ed-handle").bounding_box()
    top = page.locator("#ed-rows .ed-row[data-index='0']").bounding_box()
    page.mouse.move(handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2)
    page.mouse.down()
    page.mouse.move(top["x"] + 40, top["y"] + top["height"] * 0.6, steps=6)
    page.mouse.move(top["x"] + 40, top["y"] + 2, steps=3)
    page.mouse.up()
    assert _rows(page)[:2] == ["ACTION set_counter 0", "WHILE counter_less 3"], _rows(page)
    # the halt condition: stop when the robot is Baxter (never, on Pepper)
    page.check("#ed-halt-on")
    page.select_option("#ed-halt-fields select.ed-pid", "is_robot")
    field = page.locator("#ed-halt-fields .ed-arg").first
    field.click()
    page.keyboard.type("baxter")
    page.keyboard.press("Enter")
    # the server's check: no problems, and the drawing has both blocks and every node
    page.wait_for_function("document.querySelector('#ed-problems').textContent.includes("
                           "'the library accepts this graph')")
    page.wait_for_function("document.querySelectorAll('#ed-drawing g.node').length >= 8")
    drawn = set(page.eval_on_selector_all("#ed-drawing g.node title",
                                          "ts => ts.map(t => t.textContent)"))
    assert {"n0", "n1", "n2", "n3", "n4", "n6"} <= drawn, drawn
    assert page.eval_on_selector_all("#ed-drawing g.cluster", "cs => cs.length") >= 2
    OUT.mkdir(exist_ok=True)
    page.screenshot(path=str(OUT / "editor.png"), full_page=True)
    # Ctrl+S saves through the endpoint
    page.click("#ed-rows .ed-row[data-index='0'] .ed-index")
    page.keyboard.press("Control+S")
    page.wait_for_function("document.body.dataset.saved === 'patrol.yaml'")
    saved = load_graph(graph_dir / "patrol.yaml")
    assert [(n.type.value, n.pid, list(n.args), n.negate) for n in saved.nodes] == [
        ("ACTION", "set_counter", [0], False), ("WHILE", "counter_less", [3], False),
        ("ACTION", "inc_counter", [], False), ("IF", "counter_less", [2], True),
        ("ACTION", "say", ["big"], False), ("ELSE", None, [], False),
        ("ACTION", "say", ["small"], False), ("END_IF", None, [], False),
        ("END_WHILE", None, [], False)]
    assert (saved.halt_condition.pid, list(saved.halt_condition.args)) == ("is_robot", ["baxter"])
    # run it from the live view on the fake Pepper and see the run lit
    page.click("a.header-link")
    page.wait_for_selector("#connection.up")
    page.wait_for_function("Array.from(document.querySelectorAll('#graph-select option'))"
                           ".some(o => o.value === 'patrol')")
    page.select_option("#graph-select", "patrol")
    page.click("#run-button")
    seen: set[str] = set()

    def lit() -> bool:
        seen.update(page.eval_on_selector_all(
            "#graphs .graph-panel.top[data-graph='patrol'] g.node.current title",
            "ts => ts.map(t => t.textContent)"))
        return {"n3", "n4", "n6"} <= seen
    poll(lit, 20, interval=0.02)
    page.wait_for_function("() => { const r = document.querySelector('#history tbody tr');"
                           " return r && r.textContent.includes('completed'); }")
    assert runner.memory.said == ["pepper: small", "pepper: big", "pepper: big"]
    assert runner.results[0].outcome.value == "completed"
    assert not errors


def test_a_refused_save_shows_the_reason_and_keeps_the_edits(editor):
    page, graph_dir, _runner, errors = editor
    page.select_option("#ed-open", "count")
    page.wait_for_function("document.body.dataset.nodes === '1'")
    page.click(".ed-prim[data-pid='say']")   # say with no text: the library refuses it
    save_graph(graph_dir / "count.yaml", Graph("count"))  # ... and the file changes meanwhile
    page.click("#ed-save")
    page.wait_for_function("document.body.dataset.refused === '422'")
    assert "not saved: 1 problem(s)" in page.text_content("#ed-notice")
    assert "'say' takes 1 argument(s), given 0" in page.text_content("#ed-problems")
    _arg(page, 0, "hello")
    page.click("#ed-save")
    page.wait_for_function("document.body.dataset.refused === '409'")
    assert "changed on disk since it was opened" in page.text_content("#ed-notice")
    assert load_graph(graph_dir / "count.yaml").nodes == []
    assert _rows(page) == ["ACTION inc_counter", "ACTION say hello"]  # nothing lost
    assert not errors


def test_a_registered_block_is_offered_and_saved_with_no_editor_code(editor):
    from taig_core.blocks import register_block, unregister_block  # deferred: beside the block
    from tests.core.test_block_registry import RepeatBlock

    page, graph_dir, _runner, errors = editor
    register_block(RepeatBlock)
    try:
        page.reload()
        page.wait_for_selector("body[data-palette=ready]")
        page.fill("#ed-new-name", "thrice")
        page.press("#ed-new-name", "Enter")
        page.click(".ed-block[data-kind='REPEAT']")
        page.click("#ed-node-fields .ed-arg-add")
        _arg(page, 0, "3")
        page.click(".ed-prim[data-pid='inc_counter']")
        assert _rows(page) == ["REPEAT 3", "ACTION inc_counter", "END_REPEAT"]
        page.wait_for_function("document.querySelector('#ed-problems').textContent.includes("
                               "'the library accepts this graph')")
        page.click("#ed-save")
        page.wait_for_function("document.body.dataset.saved === 'thrice.yaml'")
        saved = load_graph(graph_dir / "thrice.yaml")
        assert [(n.type.value, list(n.args)) for n in saved.nodes] == [
            ("REPEAT", [3]), ("ACTION", []), ("END_REPEAT", [])]
    finally:
        unregister_block(RepeatBlock)
    assert not errors
