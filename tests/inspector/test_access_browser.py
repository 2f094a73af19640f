"""Another site cannot use the inspector, in real headless Chromium.

The real :class:`InspectorServer` (over the fake node of :mod:`tests.inspector.fake_node`, no ROS) and a
hostile page run in this process on two ports of 127.0.0.1. The hostile page opens the
inspector's WebSocket and asks it to run a graph, and POSTs to it; the inspector's own page,
in the same browser, connects and runs. Chromium maps ``rebind.attacker.test`` to 127.0.0.1,
as a DNS-rebinding attacker's resolver would.
"""
from __future__ import annotations

import json

import pytest
from aiohttp import web

from taig_core import Graph, save_graph
from tests.inspector.browser import REBIND, Loop, playwright_or_skip, served
from tests.inspector.fake_node import inspector_app

WAIT_MS = 30_000
sync_api = playwright_or_skip()

HOSTILE_PAGE = """<!doctype html><html><head><title>cat pictures</title></head><body><script>
const target = "TARGET";
const result = {ws: "pending", heard: 0, post: "pending", json_post: "pending"};
const show = () => { document.body.dataset.result = JSON.stringify(result); };
const ws = new WebSocket(`ws://${target}/ws`);
ws.onopen = () => { result.ws = "open"; ws.send(JSON.stringify({op: "run", graph: "count"}));
                    show(); };
ws.onmessage = () => { result.heard += 1; show(); };
ws.onclose = (e) => { if (result.ws !== "open") result.ws = "refused " + e.code; show(); };
// a simple request (no preflight): the browser sends it, the answer is opaque to this page
fetch(`http://${target}/api/_probe`, {method: "POST", mode: "no-cors", body: "hostile"})
  .then(r => { result.post = "sent " + r.type; show(); },
        () => { result.post = "failed"; show(); });
fetch(`http://${target}/api/_probe`, {method: "POST", body: "{}",
                                     headers: {"Content-Type": "application/json"}})
  .then(r => { result.json_post = "answered " + r.status; show(); },
        () => { result.json_post = "failed"; show(); });
</script></body></html>"""


def _hostile_app(target: str) -> web.Application:
    async def page(request: web.Request) -> web.Response:
        return web.Response(text=HOSTILE_PAGE.replace("TARGET", target), content_type="text/html")
    app = web.Application()
    app.router.add_get("/", page)
    return app


def _inspector(loop: Loop, graph_dir, **configure):
    server, posted = inspector_app(graph_dir)
    log: list[str] = []
    port = loop.serve(server.app)
    loop.call(_configure(server, port, log, configure))
    return server, posted, log, port


async def _configure(server, port, log, configure) -> None:
    server.access.configure("127.0.0.1", port, log=log.append, **configure)


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    graph_dir = tmp_path_factory.mktemp("graphs")
    graph = Graph("count")
    graph.add_action("inc_counter")
    save_graph(graph_dir / "count.yaml", graph)
    with served() as (loop, browser):
        yield loop, browser, graph_dir


def _hostile_result(page, url: str) -> dict:
    page.goto(url)
    page.wait_for_function(
        "() => { const r = JSON.parse(document.body.dataset.result || '{}');"
        " return r.ws && r.ws !== 'pending' && r.post !== 'pending'"
        " && r.json_post !== 'pending'; }")
    page.wait_for_timeout(300)  # a late message would still be counted
    return json.loads(page.evaluate("document.body.dataset.result"))


def _own_page_runs(page, port: int, server, posted: list[str], url: str | None = None) -> None:
    page.goto(url or f"http://127.0.0.1:{port}/")
    page.wait_for_selector("#connection.up")
    page.wait_for_function("document.querySelectorAll('#graph-select option').length > 0")
    page.select_option("#graph-select", "count")
    page.click("#run-button")
    page.wait_for_function("document.querySelector('#notice').textContent.includes('count')")
    assert ("run", "count") in server.node.calls
    status = page.evaluate("fetch('/api/_probe', {method: 'POST', body: 'own'})"
                           ".then(r => r.status)")
    assert status == 200 and posted[-1] == "own"


def test_a_page_from_another_origin_cannot_connect_or_post(world):
    loop, browser, graph_dir = world
    server, posted, log, port = _inspector(loop, graph_dir)
    hostile_port = loop.serve(_hostile_app(f"127.0.0.1:{port}"))
    context = browser.new_context(bypass_csp=True)  # bypass_csp: Playwright's waits use eval
    context.set_default_timeout(WAIT_MS)
    try:
        hostile = context.new_page()
        result = _hostile_result(hostile, f"http://127.0.0.1:{hostile_port}/")
        assert result["ws"].startswith("refused"), result
        assert result["heard"] == 0 and result["json_post"] == "failed", result
        assert server.node.calls == [] and posted == [] and not server.sockets
        assert server.access.refused["origin"] >= 3, server.access.refused  # ws, post, preflight
        assert any(f"Origin 'http://127.0.0.1:{hostile_port}' is not this page's origin" in line
                   for line in log), log
        # the inspector's own page, in the same browser, works
        _own_page_runs(context.new_page(), port, server, posted)
        assert server.node.calls == [("run", "count")] and posted == ["own"]
    finally:
        context.close()


def test_a_rebinding_name_gets_403_with_the_reason(world):
    loop, browser, graph_dir = world
    server, posted, log, port = _inspector(loop, graph_dir)
    context = browser.new_context()
    context.set_default_timeout(WAIT_MS)
    try:
        page = context.new_page()
        response = page.goto(f"http://{REBIND}:{port}/")
        assert response.status == 403
        assert f"Host '{REBIND}:{port}' is not an address this inspector serves" in \
            page.text_content("body")
        # the attacker's own page on that name, talking to "its" origin, is refused as well
        hostile_port = loop.serve(_hostile_app(f"{REBIND}:{port}"))
        result = _hostile_result(page, f"http://{REBIND}:{hostile_port}/")
        assert result["ws"].startswith("refused") and result["heard"] == 0, result
        assert server.node.calls == [] and posted == []
    finally:
        context.close()


def test_remote_access_needs_the_printed_token_and_keeps_it_from_other_sites(world):
    loop, browser, graph_dir = world
    token = "browser-token-" + "k" * 24
    server, posted, log, port = _inspector(loop, graph_dir, allow_remote=True, token=token)
    url = server.access.url()
    assert url == f"http://127.0.0.1:{port}/?token={token}"
    context = browser.new_context(bypass_csp=True)
    context.set_default_timeout(WAIT_MS)
    try:
        page = context.new_page()
        response = page.goto(f"http://127.0.0.1:{port}/")
        assert response.status == 403 and "needs its token" in page.text_content("body")
        _own_page_runs(page, port, server, posted, url=url)
        assert page.url == f"http://127.0.0.1:{port}/"  # the token left the address bar
        cookie = next(c for c in context.cookies() if c["name"] == f"taig_inspector_{port}")
        assert cookie["httpOnly"] and cookie["sameSite"] == "Strict"
        assert page.evaluate("document.cookie") == ""
        # a page on another port is the same *site*: the browser sends it the cookie, and the
        # Origin check still refuses it
        calls = list(server.node.calls)
        hostile_port = loop.serve(_hostile_app(f"127.0.0.1:{port}"))
        result = _hostile_result(context.new_page(), f"http://127.0.0.1:{hostile_port}/")
        assert result["ws"].startswith("refused") and result["heard"] == 0, result
        assert server.node.calls == calls and posted == ["own"]
    finally:
        context.close()
