"""The live view in real headless Chromium (issue 20, "Live view").

The real :class:`InspectorServer` runs in this process over the fake node of
:mod:`test_access` (no ROS): each test feeds the node the items its ROS side would hand over
(statuses, events, memory, dialogue) and watches the page. So each test is fast and says
exactly what the robot did.
"""
from __future__ import annotations

import itertools
import os
import time

import pytest

from taig_core import Graph, save_graph
from taig_interfaces_py import ExecutionEvent, ExecutorStatus, MemorySnapshot
from taig_ros.tools.inspector.state import Item
from tests.inspector.test_access_browser import CHROMIUM, LAUNCH_ARGS, Loop, _inspector

if not os.access(CHROMIUM, os.X_OK):
    pytest.skip(f"{CHROMIUM} is not installed", allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")

WAIT_MS = 15_000
RED = "rgb(213, 0, 0)"
_seq = itertools.count(1)


@pytest.fixture(scope="module")
def browser():
    loop = Loop()
    playwright = sync_api.sync_playwright().start()
    chromium = None
    try:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=LAUNCH_ARGS,
                                              headless=True)
        yield loop, chromium
    finally:
        if chromium is not None:
            chromium.close()
        playwright.stop()
        loop.close()


class Live:
    """One inspector (fake node, graphs in ``graph_dir``) and a page open on it."""

    def __init__(self, loop, chromium, graph_dir) -> None:
        self.graph_dir = graph_dir
        self.server, _posted, _log, port = _inspector(loop, graph_dir)
        self.feed(Item("presence", 1))
        self.context = chromium.new_context(viewport={"width": 1400, "height": 1000},
                                            bypass_csp=True)
        self.page = self.context.new_page()
        self.page.set_default_timeout(WAIT_MS)
        self.errors: list[str] = []
        self.page.on("pageerror", lambda exc: self.errors.append(str(exc)))
        self.page.goto(f"http://127.0.0.1:{port}/")
        self.page.wait_for_selector("#connection.up")

    def feed(self, *items: Item) -> None:
        for item in items:
            item.stamp = item.stamp or time.time()
            self.server.node.items.append(item)

    def event(self, kind: str, graph: str, **kw) -> None:
        self.feed(Item("event", ExecutionEvent(run_id=kw.pop("run_id", "r1"), seq=next(_seq),
                                               kind=kind, graph=graph, **kw)))

    def start(self, graph: str, run_id: str = "r1") -> None:
        self.feed(Item("status", ExecutorStatus(state="running", seq=next(_seq), run_id=run_id,
                                                graph=graph, stamp=time.time())))
        self.event("graph_started", graph, run_id=run_id)
        self.page.wait_for_selector(f"#graphs .graph-panel.top[data-graph='{graph}'] svg")

    def ended(self, graph: str, run_id: str, outcome: str, error: str | None = None,
              duration: float = 1.0) -> None:
        now = time.time()
        self.feed(Item("status", ExecutorStatus(state="running", seq=next(_seq), run_id=run_id,
                                                graph=graph, stamp=now - duration)),
                  Item("status", ExecutorStatus(state="idle", seq=next(_seq), last_run_id=run_id,
                                                last_graph=graph, last_outcome=outcome,
                                                last_error=error, last_steps=3, stamp=now)))

    def lit(self) -> list[str]:
        return self.page.eval_on_selector_all("#graphs g.node.current title",
                                              "ts => ts.map(t => t.textContent)")

    def close(self) -> None:
        self.context.close()
        assert not self.errors


@pytest.fixture
def live(browser, tmp_path):
    loop, chromium = browser
    view = Live(loop, chromium, tmp_path)
    yield view
    view.close()


def _save(graph_dir, graph: Graph) -> None:
    save_graph(graph_dir / f"{graph.name}.yaml", graph)


def test_a_node_running_again_in_a_loop_keeps_its_red_outline(live):
    g = Graph("looper")
    g.add_node("WHILE", pid="always")
    g.add_action("step")
    g.add_node("END_WHILE")
    _save(live.graph_dir, g)
    live.start("looper")
    live.event("node_started", "looper", node_index=0, node_type="WHILE", pid="always")
    live.event("node_finished", "looper", node_index=0, node_type="WHILE", pid="always",
               result=True)
    live.event("node_started", "looper", node_index=1, node_type="ACTION", pid="step")
    live.event("node_started", "looper", node_index=0, node_type="WHILE", pid="always")
    live.page.wait_for_function("document.body.dataset.currentNode === 'looper#0'")
    assert live.lit() == ["n0"]
    stroke = live.page.evaluate(
        "() => { const g = Array.from(document.querySelectorAll('#graphs g.node')).find("
        "n => n.querySelector('title').textContent === 'n0');"
        " return [g.classList.contains('visited'), getComputedStyle(g.querySelector("
        "'polygon')).stroke]; }")
    assert stroke == [True, RED]  # visited before, running now: red, not the visited blue


def _big_graph() -> Graph:
    g = Graph("matching_game")
    for i in range(33):
        g.add_action("say", args=[f"step {i}"])
    return g


VIEW = "#graphs .graph-panel.top .viewport"


def _view(page) -> dict:
    return page.eval_on_selector(VIEW, "v => ({...v.dataset})")


def _node_inside(page, index: int) -> bool:
    return page.evaluate(
        "([sel, index]) => { const vp = document.querySelector(sel).getBoundingClientRect();"
        " const g = Array.from(document.querySelectorAll('#graphs g.node')).find("
        "n => n.querySelector('title').textContent === 'n' + index).getBoundingClientRect();"
        " return g.top >= vp.top && g.bottom <= vp.bottom && g.left >= vp.left"
        " && g.right <= vp.right; }", [VIEW, index])


def test_a_big_graph_is_readable_zooms_pans_and_follows_the_running_node(live):
    _save(live.graph_dir, _big_graph())
    live.start("matching_game")
    page = live.page
    assert _view(page)["scale"] == "1" and _view(page)["follow"] == "true"
    label = page.evaluate("document.querySelector('#graphs g.node text').getBoundingClientRect()"
                          ".height")
    assert label >= 11, label  # Graphviz's 10 pt labels at their size, not 0.76 of it
    live.event("node_started", "matching_game", node_index=30, node_type="ACTION", pid="say")
    page.wait_for_function("document.body.dataset.currentNode === 'matching_game#30'")
    page.wait_for_function(f"() => {{ const r = document.querySelector('{VIEW}')"
                           ".getBoundingClientRect(); return r.height > 0; }")
    assert _node_inside(page, 30)  # followed down the long graph
    assert not _node_inside(page, 0)
    # zoom: the wheel and the buttons
    box = page.eval_on_selector(VIEW, "v => { const r = v.getBoundingClientRect();"
                                " return [r.left + r.width / 2, r.top + r.height / 2]; }")
    page.mouse.move(*box)
    page.mouse.wheel(0, -200)
    page.wait_for_function(f"Number(document.querySelector('{VIEW}').dataset.scale) > 1")
    page.click("#graphs .graph-panel.top .view-zoom")  # "Zoom in"
    zoomed = float(_view(page)["scale"])
    assert zoomed > 1.3
    page.click("#graphs .graph-panel.top button[title='Zoom out']")
    assert float(_view(page)["scale"]) < zoomed
    # pan by dragging: following stops, and the next node does not move the picture
    page.mouse.move(*box)
    page.mouse.down()
    page.mouse.move(box[0] + 60, box[1] + 80, steps=5)
    page.mouse.up()
    after = _view(page)
    assert after["follow"] == "false"
    assert not page.is_checked("#graphs .graph-panel.top input.view-follow")
    live.event("node_started", "matching_game", node_index=2, node_type="ACTION", pid="say")
    page.wait_for_function("document.body.dataset.currentNode === 'matching_game#2'")
    assert (_view(page)["x"], _view(page)["y"]) == (after["x"], after["y"])
    page.check("#graphs .graph-panel.top input.view-follow")
    page.wait_for_function(f"document.querySelector('{VIEW}').dataset.follow === 'true'")
    assert _node_inside(page, 2)


def test_an_opened_nested_graph_lights_its_running_node_during_a_long_primitive(live):
    parent = Graph("parent")
    parent.add_action("say", args=["hello"])
    parent.add_action("run_ig", args=["long_child"])
    _save(live.graph_dir, parent)
    child = Graph("long_child")
    child.add_action("sleep", args=[60])
    _save(live.graph_dir, child)
    live.start("parent")
    live.event("node_started", "parent", node_index=1, node_type="ACTION", pid="run_ig")
    live.event("graph_started", "long_child", depth=1)
    live.event("node_started", "long_child", depth=1, node_index=0, node_type="ACTION",
               pid="sleep")
    # no further event comes while the 60 s primitive runs: the page must light it anyway
    live.page.wait_for_selector("#graphs details[data-graph='long_child'][open].active "
                                "g.node.current")
    assert sorted(live.lit()) == ["n0", "n1"]  # the child's node and the parent's run_ig
    assert live.page.evaluate("document.body.dataset.currentNode") == "long_child#0"


def test_the_runs_table_keeps_one_line_per_run_and_opens_on_a_click(live):
    long_error = "RemotePrimitiveError: " + "the card could not be found on the table " * 15
    live.ended("matching_game", "r1", "completed", duration=123.456)
    live.ended("matching_game", "r2", "failed", error=long_error, duration=4.5)
    page = live.page
    page.wait_for_function("document.querySelectorAll('#history tbody tr').length === 2")
    rows = page.evaluate(
        "Array.from(document.querySelectorAll('#history tbody tr')).map(tr => Array.from("
        "tr.cells).map(td => ({text: td.textContent, title: td.title, h: td.clientHeight,"
        " cut: td.scrollWidth > td.clientWidth})))")
    line = page.evaluate("parseFloat(getComputedStyle(document.querySelector("
                         "'#history td')).fontSize) * 2")
    failed, completed = rows
    for cell in failed + completed:
        assert cell["h"] < line, (cell, line)  # one line: no column squeezed to wrap
    assert failed[0]["text"] == "matching_game" and completed[3]["text"] == "123"
    assert failed[4]["cut"] and failed[4]["title"] == long_error
    first = page.locator("#history tbody tr").first
    first.click()
    assert "expanded" in first.get_attribute("class")
    assert page.evaluate("document.querySelector('#history tbody tr td:last-child')"
                         ".clientHeight") > 3 * line


def test_a_graph_taught_while_the_page_is_open_joins_the_list(live):
    page = live.page
    page.wait_for_function("document.body.dataset.graphCount === '0'")
    g = Graph("wave_twice")
    g.add_action("wave")
    _save(live.graph_dir, g)
    live.feed(Item("teaching", ""))  # the manager's teaching topic: done, the graph saved
    page.wait_for_function("Array.from(document.querySelectorAll('#graph-select option'))"
                           ".some(o => o.value === 'wave_twice')")


def test_memory_values_read_plainly_and_long_ones_expand(live):
    cards = [{"rank": i, "seen": i % 2 == 0, "x": 0.1 * i} for i in range(12)]
    live.feed(Item("memory", MemorySnapshot(server="/pepper", memory="PepperMemory", seq=1,
                                            values={
        "game": "<sim_robots.tasks.matching_game.memory.PepperMemory object at 0x7f3a2c1d9e50>",
        "noise": 9.36e-21, "angle": 1.2345678912, "turns": 7, "cards": cards,
        "log": "x" * 200 + "... (977 chars)", "small": 0.000123456, "big": 12345678.9,
        "report": "line of the game report\n" * 40,
        "state": {"__object__": "GameState", "turn": "robot", "score": 0.1 + 0.2,
                  "card": {"__object__": "Card", "rank": 3, "face_up": False}}})))
    page = live.page
    page.wait_for_selector("#memory tr[data-key='cards']")
    cell = {key: page.text_content(f"#memory tr[data-key='{key}'] td:last-child")
            for key in ("game", "noise", "angle", "turns", "small", "big", "state")}
    assert cell == {"game": "<PepperMemory object>", "noise": "0", "angle": "1.23457",
                    "turns": "7", "small": "0.000123", "big": "12345679",
                    "state": 'GameState {turn: "robot", score: 0.3, card: Card {rank: 3, '
                             'face_up: false}}'}  # an object: its attributes, floats plain
    # a long text opens to all of it, not to a cut
    page.click("#memory tr[data-key='report'] summary")
    assert page.text_content("#memory tr[data-key='report'] .full-value") == \
        "line of the game report\n" * 40
    summary = page.text_content("#memory tr[data-key='cards'] summary")
    assert summary.startswith("[12 items]")
    full = "#memory tr[data-key='cards'] .full-value"
    assert not page.is_visible(full)
    page.click("#memory tr[data-key='cards'] summary")
    assert page.is_visible(full) and '"rank": 11' in page.text_content(full)
    assert '"x": 0.3' in page.text_content(full)  # not 0.30000000000000004
    assert "977 characters" in page.text_content("#memory tr[data-key='log'] .cut-note")
    live.feed(Item("memory", MemorySnapshot(server="/pepper", memory="PepperMemory", seq=2,
                                            values={"cards": cards, "turns": 8})))
    page.wait_for_function("document.querySelector('#memory-source').textContent.includes('#2')")
    assert page.is_visible(full)  # an opened value stays open as the memory changes


def test_a_halt_says_plainly_that_the_user_halted_the_run_and_where(live):
    g = Graph("slow_turn")
    g.add_action("rotate", args=[90])
    _save(live.graph_dir, g)
    live.start("slow_turn", run_id="h1")
    live.event("node_started", "slow_turn", run_id="h1", node_index=0, node_type="ACTION",
               pid="rotate", args=(90,))
    live.page.click("#halt-button")
    assert ("halt",) in live.server.node.calls
    live.feed(Item("service", {"service": "halt", "success": True, "message": "halting"}))
    live.ended("slow_turn", "h1", "cancelled", error=(
        "cancelled by Executor.cancel(); graph 'slow_turn' stopped before node 0 (its "
        "primitive then raised RemotePrimitiveError: cancelled)"))
    cell = live.page.wait_for_selector("#history tbody tr:first-child td.run-error")
    assert cell.text_content() == "You halted the run (Halt) in graph 'slow_turn' at node 0 " \
        "(rotate [90])."
    assert "Executor.cancel()" in cell.get_attribute("title")  # the details on hover


def test_the_dialogue_panel_warns_without_a_manager_and_shows_the_robots_speech(live):
    page = live.page
    assert page.is_hidden("#dialogue-warning")
    live.feed(Item("dialogue_presence", 0))
    page.wait_for_selector("#dialogue-warning:not([hidden])")
    assert "no dialogue manager runs" in page.text_content("#dialogue-warning")
    page.fill("#say-text", "hello robot")
    page.press("#say-text", "Enter")
    page.wait_for_function("document.querySelector('#notice').textContent.includes("
                           "'no dialogue manager')")
    live.feed(Item("speech", "Your turn! Pick a card."))
    page.wait_for_selector("#transcript li.spoken")
    assert page.text_content("#transcript li.spoken") == "Your turn! Pick a card."
    live.feed(Item("dialogue_presence", 1))
    page.wait_for_selector("#dialogue-warning", state="hidden")


def test_a_registered_block_draws_and_highlights_with_no_inspector_code(live):
    from taig_core.blocks import register_block, unregister_block  # deferred: beside the block
    from tests.core.test_block_registry import RepeatBlock  # deferred: the tests' own block
    register_block(RepeatBlock)
    try:
        g = Graph("repeater")
        g.add_action("set", args=["n", 0])
        g.add_node("REPEAT", args=[3])
        g.add_action("inc", args=["n"])
        g.add_node("END_REPEAT")
        _save(live.graph_dir, g)
        live.start("repeater")
        live.event("node_started", "repeater", node_index=1, node_type="REPEAT")
        live.event("node_finished", "repeater", node_index=1, node_type="REPEAT", result=2)
        live.event("node_started", "repeater", node_index=2, node_type="ACTION", pid="inc")
        live.event("node_started", "repeater", node_index=1, node_type="REPEAT")
        live.page.wait_for_function("document.body.dataset.currentNode === 'repeater#1'")
        assert live.lit() == ["n1"]
        live.page.wait_for_function("Array.from(document.querySelectorAll('text.cond-value'))"
                                    ".some(t => t.textContent === '= 2')")
        assert "REPEAT" in live.page.text_content("#graphs svg")
    finally:
        unregister_block(RepeatBlock)
