"""``taig replay --serve`` in real headless Chromium (issue 20, "Replay").

Each recording is written here by the recorder's own file writer (:class:`_RunFile`) with
chosen log times, so a test knows what the page must show at every moment: a run of graph
``tour`` (say, a nested ``run_ig`` of ``inner``, rotate) over 4 s, with camera images, and
the graph files stored in the recording as the recorder stores them. The
:class:`ReplayServer` serves it in this process (no ROS).
"""
from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from taig_core import Graph, save_graph
from taig_interfaces_py import ExecutionEvent, ExecutorStatus, encode
from taig_ros.nodes.recorder import GRAPH_ATTACHMENT, GRAPH_MEDIA_TYPE, IMAGE, _RunFile
from tests.inspector.test_access_browser import CHROMIUM, LAUNCH_ARGS, Loop

if not os.access(CHROMIUM, os.X_OK):
    pytest.skip(f"{CHROMIUM} is not installed", allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")

WAIT_MS = 15_000
NS = "/demo"
SPAN = 4.0
T0 = 1_700_000_000.0
ROOT = Path(__file__).resolve().parents[2]


def _string(text: str) -> bytes:
    from rclpy.serialization import serialize_message  # deferred: conftest checks rclpy
    from std_msgs.msg import String  # deferred: conftest checks rclpy

    return serialize_message(String(data=text))


def _image(shade: int) -> bytes:
    from rclpy.serialization import serialize_message  # deferred: conftest checks rclpy
    from sensor_msgs.msg import Image  # deferred: conftest checks rclpy

    return serialize_message(Image(height=24, width=32, encoding="rgb8", step=96,
                                   data=bytes([shade, 40, 200 - shade]) * (24 * 32)))


def _graphs(graph_dir) -> tuple[Graph, Graph]:
    tour = Graph("tour")
    tour.add_action("say", args=["hello"])
    tour.add_action("run_ig", args=["inner"])
    tour.add_action("rotate", args=[90])
    inner = Graph("inner")
    inner.add_action("wave")
    for g in (tour, inner):
        save_graph(graph_dir / f"{g.name}.yaml", g)
    return tour, inner


def _record(tmp_path, with_graphs: bool = True, with_camera: bool = True):
    """A recording of one run of ``tour``; its path. Node starts at 0.5, 1.0 (run_ig),
    1.2 (inner's wave, depth 1) and 2.5 s; the run ends at 3.5 s; the file at 4 s."""
    graph_dir = tmp_path / "graphs"
    graph_dir.mkdir()
    _graphs(graph_dir)
    run = _RunFile(tmp_path, "run1")
    seq = iter(range(1, 1000))
    writes: list[tuple[float, str, str, bytes]] = []  # written in time order at the end

    def status(t: float, **kw) -> None:
        writes.append((t, f"{NS}/executor/status", "std_msgs/msg/String",
                       _string(encode(ExecutorStatus(seq=next(seq), stamp=T0 + t, **kw)))))

    def event(t: float, kind: str, graph: str = "tour", **kw) -> None:
        writes.append((t, f"{NS}/executor/events", "std_msgs/msg/String", _string(encode(
            ExecutionEvent(run_id="run1", seq=next(seq), kind=kind, graph=graph,
                           stamp=T0 + t, **kw)))))

    writes.append((0.0, f"{NS}/dialogue/utterance", "std_msgs/msg/String", _string("run tour")))
    status(0.1, state="running", run_id="run1", graph="tour")
    event(0.1, "graph_started")
    nodes = [(0.5, 0, "say", 0), (1.0, 1, "run_ig", 0), (1.2, 0, "wave", 1), (2.5, 2, "rotate", 0)]
    for t, index, pid, depth in nodes:
        if pid == "wave":
            event(t - 0.05, "graph_started", graph="inner", depth=1)
        event(t, "node_started", graph="inner" if depth else "tour", node_index=index,
              node_type="ACTION", pid=pid, depth=depth)
        event(t + 0.2, "node_finished", graph="inner" if depth else "tour", node_index=index,
              node_type="ACTION", pid=pid, depth=depth, result=True)
        if pid == "wave":
            event(t + 0.25, "graph_finished", graph="inner", depth=1, result="completed")
    writes.append((0.55, f"{NS}/pepper/speech", "std_msgs/msg/String", _string("Hello!")))
    if with_camera:
        for i, t in enumerate((0.7, 2.4)):
            writes.append((t, f"{NS}/pepper/camera/image_raw", IMAGE, _image(60 * i)))
    event(3.5, "graph_finished", result="completed")
    status(3.5, state="idle", last_run_id="run1", last_graph="tour", last_outcome="completed",
           last_steps=4)
    writes.append((SPAN, f"{NS}/dialogue/reply", "std_msgs/msg/String", _string("done")))
    if with_graphs:
        for name in ("tour", "inner"):
            run.attach(GRAPH_ATTACHMENT.format(name), GRAPH_MEDIA_TYPE,
                       (graph_dir / f"{name}.yaml").read_bytes(), int(T0 * 1e9))
    for t, topic, ros_type, data in sorted(writes, key=lambda w: w[0]):
        run.write(topic, ros_type, data, int((T0 + t) * 1e9))
    return run.finish(), graph_dir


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


def _open(browser, path, graph_dir=None):
    from taig_ros.tools.inspector.replay_server import ReplayServer  # deferred: aiohttp

    loop, chromium = browser
    server = ReplayServer(path, graph_dir)
    port = loop.serve(server.app)

    async def configure() -> None:
        server.access.configure("127.0.0.1", port)
    loop.call(configure())
    context = chromium.new_context(viewport={"width": 1400, "height": 1000}, bypass_csp=True)
    page = context.new_page()
    page.set_default_timeout(WAIT_MS)
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(f"http://127.0.0.1:{port}/")
    page.wait_for_selector("#connection.replay")
    return server, context, page, errors


def _at(page) -> float:
    return float(page.evaluate("document.body.dataset.replayT"))


def _lit(page) -> list[str]:
    return sorted(page.eval_on_selector_all(
        "#graphs g.node.current title", "ts => ts.map(t => t.textContent)"))


def test_replay_opens_at_the_start_with_the_graph_from_the_recording(browser, tmp_path):
    path, graph_dir = _record(tmp_path)
    for f in graph_dir.iterdir():
        f.unlink()  # the files are gone: the drawing must come from the recording itself
    _server, context, page, errors = _open(browser, path)
    try:
        assert page.text_content("#connection") == "replay"
        assert _at(page) == 0.0
        page.wait_for_selector("#graphs .graph-panel.top[data-graph='tour'] svg g.node")
        assert page.is_hidden("#banner")
        assert _lit(page) == [] and page.text_content("#current-node") == "–"
        assert page.text_content("#transcript li.person") == "run tour"  # said before the run
        assert page.is_disabled("#run-button") and page.is_disabled("#say-text")
        assert "no camera image yet" in page.text_content("#camera-none")
        # step: node by node, into the nested graph and out of it
        page.click("#replay-step")
        page.wait_for_function("document.body.dataset.currentNode === 'tour#0'")
        assert abs(_at(page) - 0.5) < 1e-3 and _lit(page) == ["n0"]
        assert page.query_selector("#transcript li.spoken") is None  # said at 0.55 s
        page.click("#replay-step")
        page.wait_for_function("document.body.dataset.currentNode === 'tour#1'")
        assert page.text_content("#transcript li.spoken") == "Hello!"  # the robot's speech
        page.click("#replay-step")
        page.wait_for_function("document.body.dataset.currentNode === 'inner#0'")
        page.wait_for_selector("#graphs details[data-graph='inner'][open] g.node.current")
        assert _lit(page) == ["n0", "n1"]  # inner's wave and tour's run_ig
        assert page.is_visible("#camera")  # the image recorded at 0.7 s
        first = page.get_attribute("#camera", "src")
        page.click("#replay-step")
        page.wait_for_function("document.body.dataset.currentNode === 'tour#2'")
        page.wait_for_function(f"document.querySelector('#camera').src !== {first!r}")
        page.click("#replay-back")
        page.wait_for_function("document.body.dataset.currentNode === 'inner#0'")
        # scrub back to 0 s: nothing runs, nothing is left lit, the memory of later is gone
        page.eval_on_selector("#time-slider", "s => { s.value = '1000';"
                              " s.dispatchEvent(new Event('input')); }")
        page.wait_for_function(f"Number(document.body.dataset.replayT) > {SPAN - 1e-3}")
        page.wait_for_selector("#history tbody tr td.outcome-completed")
        assert page.text_content("#transcript li.robot") == "done"
        page.eval_on_selector("#time-slider", "s => { s.value = '0';"
                              " s.dispatchEvent(new Event('input')); }")
        page.wait_for_function("Number(document.body.dataset.replayT) === 0")
        page.wait_for_function("document.body.dataset.currentNode === ''")
        assert _lit(page) == [] and page.text_content("#current-node") == "–"
        assert page.eval_on_selector_all("#history tbody tr", "rs => rs.length") == 0
        assert page.is_hidden("#camera")
    finally:
        context.close()
    assert not errors


def test_replay_plays_pauses_and_plays_faster(browser, tmp_path):
    path, _graph_dir = _record(tmp_path)
    _server, context, page, errors = _open(browser, path)
    try:
        page.click("#replay-play")
        page.wait_for_function("Number(document.body.dataset.replayT) > 0.3")
        page.click("#replay-play")  # pause
        assert page.evaluate("document.body.dataset.playing") == "false"
        paused = _at(page)
        assert paused < SPAN
        page.wait_for_timeout(400)  # paused: the time must not move meanwhile
        assert _at(page) == paused
        page.eval_on_selector("#time-slider", "s => { s.value = '0';"
                              " s.dispatchEvent(new Event('input')); }")
        page.wait_for_function("Number(document.body.dataset.replayT) === 0")
        page.select_option("#replay-speed", "10")
        began = time.monotonic()
        page.click("#replay-play")
        page.wait_for_function(f"Number(document.body.dataset.replayT) > {SPAN - 1e-3}"
                               " && document.body.dataset.playing === 'false'")
        took = time.monotonic() - began
        assert took < 0.75 * SPAN, took  # ten times as fast: 0.4 s, with room to spare
        page.wait_for_selector("#history tbody tr td.outcome-completed")
    finally:
        context.close()
    assert not errors


def test_a_recording_without_graphs_warns_or_draws_from_graph_dir(browser, tmp_path):
    path, graph_dir = _record(tmp_path, with_graphs=False, with_camera=False)
    _server, context, page, errors = _open(browser, path)
    try:
        page.wait_for_selector("#banner.warning")
        assert "holds no graph file" in page.text_content("#banner")
        assert "--graph-dir" in page.text_content("#banner")
        assert "the recording holds none" in page.text_content("#camera-none")
    finally:
        context.close()
    _server, context, page, errors2 = _open(browser, path, graph_dir)
    try:
        page.wait_for_selector("#graphs .graph-panel.top[data-graph='tour'] svg g.node")
        assert "drawn from" in page.text_content("#banner.info")
    finally:
        context.close()
    assert not errors and not errors2


@pytest.mark.parametrize("content", [b"this is not a recording at all\n", "truncated"])
def test_taig_replay_on_a_bad_file_is_one_sentence_and_exit_2(tmp_path, content):
    bad = tmp_path / "bad.mcap"
    if content == "truncated":
        path, _graph_dir = _record(tmp_path)
        data = path.read_bytes()
        content = data[:len(data) // 2]
    bad.write_bytes(content)
    for extra in ([], ["--serve", "--port", "0"]):
        done = subprocess.run([sys.executable, "-m", "taig_ros.tools.recording.replay",
                               str(bad), *extra], capture_output=True, text=True, timeout=60,
                              env={**os.environ, "PYTHONPATH": str(ROOT)})
        assert done.returncode == 2, done
        assert done.stdout == ""
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("taig replay: "), done.stderr
        assert "Traceback" not in done.stderr
