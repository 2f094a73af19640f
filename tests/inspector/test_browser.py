"""The inspector in real headless Chromium, over a fake robot fleet.

Chromium is Debian's (``make system-deps`` installs it); Playwright drives it without
downloading a browser of its own. Without /usr/bin/chromium the module is skipped, saying so.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

import pytest

from taig_ros.testing.waiting import poll, wait_for
from tests.fleet import MEMORY, PEPPER, make_fleet

pytestmark = pytest.mark.ros

CHROMIUM = "/usr/bin/chromium"
LAUNCH_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--no-first-run"]
OUT = Path(__file__).resolve().parents[2] / "out"
WAIT_MS = 30_000

if not os.access(CHROMIUM, os.X_OK):
    pytest.skip(f"{CHROMIUM} is not installed (make system-deps installs Debian's chromium)",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api", reason="playwright is not installed")


def _url(proc, timeout: float = 60.0) -> str:
    found = wait_for(
        lambda: re.search(r"inspector: serving (http://127\.0\.0\.1:\d+/)", proc.log()),
        timeout, lambda: f"the inspector to print its URL:\n{proc.log()}")
    return found.group(1)


def _run_and_wait(page, graph: str, outcome: str) -> None:
    """Run ``graph`` from the page and wait until its run heads the history with ``outcome``."""
    before = page.eval_on_selector_all("#history tbody tr", "rows => rows.length")
    page.select_option("#graph-select", graph)
    page.click("#run-button")
    page.wait_for_function(
        "([before, graph, outcome]) => { const rows = document.querySelectorAll("
        "'#history tbody tr'); if (rows.length <= before) return false;"
        " const cells = rows[0].querySelectorAll('td');"
        " return cells[0].textContent === graph && cells[1].textContent === outcome; }",
        arg=[before, graph, outcome])


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    """A fleet (pepper, executor, interactive manager), an inspector recording to a directory,
    and a Chromium page open on it."""
    tmp = tmp_path_factory.mktemp("inspector")
    fleet = make_fleet(tmp)
    pepper = f"{fleet.ns}/pepper"
    fleet.server("pepper", pepper, PEPPER)
    common = {"library": pepper, "graph_dir": str(fleet.graph_dir)}
    fleet.start("executor", "executor", namespace=fleet.ns, params={**common, "memory": MEMORY})
    fleet.start("im", "interactive_manager", namespace=fleet.ns, params=common)
    inspector = fleet.start("inspector", "inspector", params={
        "executor_ns": fleet.ns, "graph_dir": str(fleet.graph_dir), "port": 0,
        "record_dir": str(tmp / "recordings")})
    fleet.ready_or_stopped(dialogue=True)
    playwright = sync_api.sync_playwright().start()
    browser = None
    try:
        url = _url(inspector)
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=LAUNCH_ARGS,
                                             headless=True)
        # bypass_csp: Playwright's waits evaluate strings, which the page's CSP forbids; it
        # also means the escaping test below does not lean on the CSP
        context = browser.new_context(viewport={"width": 1400, "height": 1000}, bypass_csp=True)
        page = context.new_page()
        page.set_default_timeout(WAIT_MS)
        errors: list[str] = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.goto(url)
        page.wait_for_selector("#connection.up")
        yield fleet, page, errors, tmp / "recordings"
    finally:
        if browser is not None:
            browser.close()
        playwright.stop()
        codes = fleet.stop_all()
    assert codes.get("inspector") == 0, f"inspector exit {codes}\n{fleet.logs()}"


def test_the_page_lists_the_graphs_and_the_live_executor(setup):
    fleet, page, errors, _rec = setup
    try:
        page.wait_for_function("document.querySelector('#banner').hidden")
    except sync_api.TimeoutError:
        raise AssertionError(f"banner: {page.text_content('#banner')}\n{fleet.logs()}") from None
    options = page.eval_on_selector_all("#graph-select option", "os => os.map(o => o.value)")
    assert {"count", "spin_forever", "nested", "nap_until_counted"} <= set(options)
    assert page.text_content("#status-state") == "idle"
    assert not errors


def test_the_highlighted_node_follows_the_run_and_halt_stops_it(setup):
    fleet, page, errors, recordings = setup
    page.select_option("#graph-select", "spin_forever")
    page.click("#run-button")
    # spin_forever: node 0 is WHILE always, node 1 sleeps 0.05 s; the highlight moves between
    seen = set()

    def both_seen() -> bool:
        # read the page's current node and the lit SVG node in one go (the run moves on)
        current, lit = page.evaluate(
            "[document.body.dataset.currentNode || '', Array.from(document.querySelectorAll("
            "'#graphs g.node.current title')).map(t => t.textContent)]")
        if current.startswith("spin_forever#"):
            seen.add(current)
            assert lit in ([], [f"n{current.split('#')[1]}"])
        return len(seen) >= 2

    poll(both_seen, 30, interval=0.02)
    assert seen == {"spin_forever#0", "spin_forever#1"}, (seen, fleet.logs())
    page.wait_for_selector("#graphs g.node.current")
    page.wait_for_function("document.body.dataset.state === 'running'")
    page.wait_for_selector("text.cond-value.true")  # the WHILE's last value, on its node
    OUT.mkdir(exist_ok=True)
    page.screenshot(path=str(OUT / "inspector.png"), full_page=True)
    page.click("#halt-button")
    page.wait_for_function("document.body.dataset.state === 'idle'")
    # executor/halt stops the whole run: its outcome is 'cancelled' (a halt condition 'halts')
    row = page.wait_for_selector("#history tbody tr:first-child td.outcome-cancelled")
    assert row.text_content() == "cancelled"
    status = fleet.probe.latest_status()
    assert status.state == "idle" and status.last_outcome == "cancelled"
    assert fleet.probe.wait_for(lambda: (recordings / f"{status.last_run_id}.mcap").exists(), 10)
    assert not errors


def test_halt_subtask_stops_the_nested_graph_and_the_parent_goes_on(setup):
    fleet, page, errors, _rec = setup
    page.select_option("#graph-select", "subtask_parent")
    page.click("#run-button")
    # subtask_parent runs long_nap (a 60 s sleep, node 0 of long_nap) as its node 1
    page.wait_for_function("document.body.dataset.currentNode === 'long_nap#0'")
    page.wait_for_selector("#graphs details[data-graph='long_nap'][open].active")
    page.click("#halt-subtask-button")
    page.wait_for_function("document.body.dataset.currentNode === 'subtask_parent#2'")
    page.wait_for_function(
        "() => { const cells = document.querySelectorAll('#history tbody tr:first-child td');"
        " return cells.length && cells[0].textContent === 'subtask_parent'"
        " && cells[1].textContent === 'completed'; }")
    assert "halting subtask 'long_nap'" in page.text_content("#notice")
    assert not errors


def test_a_recording_replays_in_the_page_with_a_time_slider(setup, tmp_path):
    import subprocess
    import sys

    fleet, page, errors, recordings = setup
    files = sorted(recordings.glob("*.mcap"), key=lambda p: p.stat().st_mtime)
    assert files, "no recording yet"
    log = tmp_path / "replay.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "taig_ros.tools.recording.replay", str(files[-1]), "--serve",
             "--port", "0"], stdout=out, stderr=out)  # the graphs: the recording's own
    other = page.context.new_page()
    try:
        def served():
            found = re.search(r"serving (http://\S+/)", log.read_text())
            assert found or proc.poll() is None, log.read_text()  # it has not died
            return found

        url = wait_for(served, 60, lambda: f"the replay server to print its URL:\n"
                       f"{log.read_text()}").group(1)
        other.goto(url)
        other.wait_for_selector("#replay:not([hidden])")
        assert other.is_disabled("#run-button")
        other.wait_for_selector("#connection.replay")
        # it opens at the start, the graph drawn from the recording, nothing run yet
        other.wait_for_function("document.body.dataset.replayT === '0'")
        other.wait_for_selector("#graphs .graph-panel.top svg g.node")
        assert other.is_hidden("#banner")
        run_ids = other.eval_on_selector_all("#history tbody tr", "rs => rs.map(r => r.dataset.runId)")
        assert files[-1].stem not in run_ids  # the recorded run has not ended yet (earlier
        # runs may show: the executor's first status in the file names its last run)
        other.eval_on_selector("#time-slider", "s => { s.value = '1000'; "
                               "s.dispatchEvent(new Event('input')); }")
        other.wait_for_function("document.body.dataset.state === 'idle'")
    finally:
        other.close()
        proc.terminate()
        proc.wait(10)
    assert not errors


def test_a_finished_run_shows_in_the_history_with_its_conditions(setup):
    fleet, page, errors, _rec = setup
    _run_and_wait(page, "count", "completed")
    # count: WHILE counter_less 5 (node 1) ends false; the page shows it on the node
    page.wait_for_function(
        "Array.from(document.querySelectorAll('text.cond-value')).some(t => t.textContent === '= false')")
    page.wait_for_function("document.querySelector('#memory').textContent.includes('counter')")
    assert "5" in page.text_content("#memory")
    assert not errors


def test_nested_graphs_expand_as_they_run(setup):
    fleet, page, errors, _rec = setup
    _run_and_wait(page, "nested", "completed")
    page.wait_for_function("document.querySelector('#graphs .graph-panel.top').dataset.graph "
                           "=== 'nested'")
    opened = page.wait_for_selector("#graphs details[data-graph='count'][open] svg")
    assert opened is not None
    assert not errors


def test_an_utterance_gets_its_reply_and_html_stays_text(setup):
    fleet, page, errors, _rec = setup
    page.fill("#say-text", "what can you do")
    page.press("#say-text", "Enter")
    page.wait_for_selector("#transcript li.robot")
    hostile = "<b>bold</b><img src=x onerror=\"document.body.dataset.pwned=1\">"
    page.fill("#say-text", hostile)
    page.click("#say-form button")
    # the utterance as the manager heard it, then a reply after it
    page.wait_for_function(
        "text => Array.from(document.querySelectorAll('#transcript li.person'))"
        ".some(l => l.textContent === text)", arg=hostile)
    page.wait_for_function(
        "text => { const ls = Array.from(document.querySelectorAll('#transcript li'));"
        " const i = ls.findIndex(l => l.textContent === text);"
        " return ls.slice(i + 1).some(l => l.classList.contains('robot')); }", arg=hostile)
    assert page.eval_on_selector_all("#transcript b, #transcript img", "e => e.length") == 0
    assert page.evaluate("document.body.dataset.pwned") is None
    assert not errors


def test_the_graph_being_taught_is_drawn_as_it_grows(setup):
    fleet, page, errors, _rec = setup
    for line in ("I will teach you to wave twice", "yes", "greet Bob", "yes"):
        assert fleet.probe.say(line), line
    page.wait_for_function("document.body.dataset.teaching === 'wave_twice:1'")
    for line in ("while counter is less than 2", "yes"):
        assert fleet.probe.say(line), line
    page.wait_for_function("document.body.dataset.teaching === 'wave_twice:2'")
    assert "1 block(s) still open" in page.text_content("#teaching-note")
    titles = page.eval_on_selector_all("#teaching-graph svg g.node title",
                                       "ts => ts.map(t => t.textContent)")
    assert {"n0", "n1"} <= set(titles), titles
    assert "greet" in page.text_content("#teaching-graph svg")
    for line in ("end loop", "yes", "done learning"):
        assert fleet.probe.say(line), line
    page.wait_for_selector("#teaching", state="hidden")
    assert (fleet.graph_dir / "wave_twice.yaml").is_file()
    assert not errors


def test_malformed_messages_show_a_banner(setup):
    fleet, page, errors, _rec = setup
    fleet.probe.publish_text(f"{fleet.ns}/executor/events", "{not json")
    page.wait_for_selector("#banner.warning")
    assert "malformed" in page.text_content("#banner")
    assert not errors


def test_a_dead_executor_shows_a_banner(setup, tmp_path):
    fleet, page, errors, _rec = setup
    lonely = fleet.start("inspector_alone", "inspector", params={
        "executor_ns": f"{fleet.ns}/nobody", "graph_dir": str(fleet.graph_dir), "port": 0})
    other = page.context.new_page()
    try:
        other.goto(_url(lonely))
        other.wait_for_selector("#banner.error")
        assert "no executor answers" in other.text_content("#banner")
    finally:
        other.close()
