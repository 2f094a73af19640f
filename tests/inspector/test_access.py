"""The inspector's admission checks (:mod:`taig_ros.tools.inspector.access`) with forged headers.

An aiohttp test server runs the real :class:`InspectorServer` over a fake node; each request
claims its own ``Host`` and ``Origin``, as a page on another site or a DNS-rebinding attacker
would. ``/api/_probe`` is a POST route added here to stand for any state-changing request.
"""
from __future__ import annotations

import asyncio
import contextlib
import json
from collections import deque

import aiohttp
import pytest
from aiohttp import web
from aiohttp.test_utils import TestClient, TestServer

from taig_ros.tools.inspector.access import AccessPolicy, split_host
from taig_ros.tools.inspector.server import InspectorServer

EVIL = "http://evil.example"
REBIND = "rebind.attacker.test"


class FakeNode:
    """What InspectorServer reads of the ROS node; records the controls it is asked for."""

    executor_ns = manager_ns = "/demo"
    camera_rate = 0.0

    def __init__(self, graph_dir) -> None:
        self.graph_dir = str(graph_dir)
        self.items: deque = deque()
        self.calls: list[tuple] = []

    def run_graph(self, graph):
        self.calls.append(("run", graph))
        return "inspector-1"

    def call_halt(self, which):
        self.calls.append((which,))

    def say(self, text):
        self.calls.append(("say", text))


def inspector_app(graph_dir) -> tuple[InspectorServer, list[str]]:
    """An InspectorServer over a FakeNode, with a POST route that counts its calls."""
    server = InspectorServer(FakeNode(graph_dir))
    posted: list[str] = []

    async def probe(request: web.Request) -> web.Response:
        posted.append(await request.text())
        return web.json_response({"ok": True})

    server.app.router.add_post("/api/_probe", probe)
    return server, posted


@contextlib.asynccontextmanager
async def serving(tmp_path, **configure):
    """(server, client, own host, log lines, posted bodies) for one test."""
    server, posted = inspector_app(tmp_path)
    client = TestClient(TestServer(server.app, host="127.0.0.1"))
    await client.start_server()
    log: list[str] = []
    server.access.configure("127.0.0.1", client.port, log=log.append, **configure)
    try:
        yield server, client, f"127.0.0.1:{client.port}", log, posted
    finally:
        await client.close()


def run(coro):
    return asyncio.run(coro)


async def _ws_status(client, host: str, origin: str | None, **headers) -> int:
    """101 when the WebSocket opens (and closes it), else the handshake's HTTP status."""
    headers = {"Host": host, **headers}
    if origin is not None:
        headers["Origin"] = origin
    try:
        ws = await client.ws_connect("/ws", headers=headers)
    except aiohttp.WSServerHandshakeError as exc:
        return exc.status
    await ws.close()
    return 101


def test_the_own_page_and_its_requests_are_admitted(tmp_path):
    async def scenario():
        async with serving(tmp_path) as (server, client, host, log, posted):
            for name in (host, f"localhost:{client.port}", f"LOCALHOST:{client.port}"):
                for path in ("/", "/api/state", "/api/graphs", "/static/app.js"):
                    response = await client.get(path, headers={"Host": name})
                    assert response.status == 200, (name, path, await response.text())
            ws = await client.ws_connect("/ws", headers={"Host": host,
                                                         "Origin": f"http://{host}"})
            hello = await ws.receive_json()
            assert "status" in hello
            await ws.send_str(json.dumps({"op": "run", "graph": "count"}))
            answer = await ws.receive_json()
            assert answer["notice"]["success"], answer
            await ws.close()
            response = await client.post("/api/_probe", data="x",
                                          headers={"Host": host, "Origin": f"http://{host}"})
            assert response.status == 200 and posted == ["x"]
            assert server.node.calls == [("run", "count")]
            assert not log and not server.access.refused
    run(scenario())


def test_a_websocket_from_another_origin_null_or_none_is_refused(tmp_path):
    async def scenario():
        async with serving(tmp_path) as (server, client, host, log, posted):
            port = client.port
            for origin in (EVIL, "null", None, f"http://127.0.0.1:{port + 1}",
                           f"http://localhost:{port}", f"https://{host}", f"ws://{host}",
                           f"http://{host}/path", f"http://user@{host}", "garbage"):
                assert await _ws_status(client, host, origin) == 403, origin
            assert server.access.refused["origin"] == 10
            assert server.node.calls == [] and not server.sockets
    run(scenario())


def test_a_state_changing_request_from_another_origin_is_refused(tmp_path):
    async def scenario():
        async with serving(tmp_path) as (server, client, host, log, posted):
            for origin in (EVIL, "null", None, f"http://127.0.0.1:{client.port + 1}"):
                headers = {"Host": host, "Content-Type": "text/plain"}
                if origin is not None:
                    headers["Origin"] = origin
                for method in ("POST", "PUT", "DELETE", "OPTIONS"):
                    response = await client.request(method, "/api/_probe", data="run",
                                                    headers=headers)
                    text = await response.text()
                    assert response.status == 403, (origin, method)
                    assert text.startswith("403 refused: ") and text.count("\n") == 1, text
            assert posted == []
            # a cross-origin read is refused too, though the browser would hide the answer
            response = await client.get("/api/state", headers={"Host": host, "Origin": EVIL})
            assert response.status == 403
            assert f"'{EVIL}' is not this page's origin (http://{host})" in await response.text()
    run(scenario())


def test_a_rebinding_host_is_refused_on_every_route(tmp_path):
    async def scenario():
        async with serving(tmp_path) as (server, client, host, log, posted):
            port = client.port
            for name in (f"{REBIND}:{port}", f"{REBIND}:8080", REBIND, f"127.0.0.1:{port + 1}",
                         f"[::1]:{port}", f"127.0.0.1.{REBIND}:{port}", f"localhost.:{port}",
                         "", ":"):
                for path in ("/", "/api/state", "/static/app.js", "/nowhere"):
                    response = await client.get(path, headers={"Host": name})
                    assert response.status == 403, (name, path)
                    assert "is not an address this inspector serves" in await response.text()
            assert await _ws_status(client, f"{REBIND}:{port}", f"http://{REBIND}:{port}") == 403
            response = await client.post("/api/_probe", headers={
                "Host": f"{REBIND}:{port}", "Origin": f"http://{REBIND}:{port}"})
            assert response.status == 403 and posted == []
    run(scenario())


def test_a_refusal_is_logged_once_not_per_attempt(tmp_path):
    async def scenario():
        async with serving(tmp_path) as (server, client, host, log, posted):
            for _ in range(5):  # the page retries its WebSocket every second
                assert await _ws_status(client, host, EVIL) == 403
            assert server.access.refused["origin"] == 5
            assert len(log) == 1, log
            assert log[0].startswith("inspector: refused GET /ws from 127.0.0.1: Origin "
                                     f"'{EVIL}' is not this page's origin")
            await client.get("/", headers={"Host": f"{REBIND}:{client.port}"})
            assert len(log) == 2 and "rebind.attacker.test" in log[1]
    run(scenario())


def test_remote_access_asks_the_token_and_keeps_it_in_a_strict_cookie(tmp_path):
    token = "t0ken-" + "x" * 30

    async def scenario():
        async with serving(tmp_path, allow_remote=True, token=token,
                           host_names=["robot.example"]) as (server, client, host, log, posted):
            port = client.port
            assert server.access.url() == f"http://127.0.0.1:{port}/?token={token}"
            for path in ("/", "/api/state", "/static/app.js"):
                response = await client.get(path, headers={"Host": host})
                assert response.status == 403, path
                assert "needs its token" in await response.text()
            assert await _ws_status(client, host, f"http://{host}") == 403
            response = await client.get("/?token=wrong", headers={"Host": host},
                                        allow_redirects=False)
            assert response.status == 403 and "wrong token" in await response.text()
            # a foreign page that knows the token still may not use it
            response = await client.get(f"/?token={token}", allow_redirects=False,
                                        headers={"Host": host, "Origin": EVIL})
            assert response.status == 403
            response = await client.get(f"/?token={token}", headers={"Host": host},
                                        allow_redirects=False)
            assert response.status == 303 and response.headers["Location"] == "/"
            cookie = response.cookies[f"taig_inspector_{port}"]
            assert cookie.value == token and cookie["httponly"]
            assert cookie["samesite"] == "Strict" and cookie["path"] == "/"
            client.session.cookie_jar.clear()  # each request below says which cookie it has
            jar = {"Cookie": f"taig_inspector_{port}={token}"}
            response = await client.get("/", headers={"Host": host, **jar})
            assert response.status == 200
            assert await _ws_status(client, host, f"http://{host}", **jar) == 101
            assert await _ws_status(client, host, EVIL, **jar) == 403
            bad_jar = {"Cookie": f"taig_inspector_{port}={token[:-1]}y"}
            assert await _ws_status(client, host, f"http://{host}", **bad_jar) == 403
            # a tool sends the token in a header instead
            response = await client.get("/api/state", headers={
                "Host": host, "Authorization": f"token {token}"})
            assert response.status == 200
            # the configured name is served; the rebinding one is not, token or not
            robot = f"robot.example:{port}"
            response = await client.get("/", headers={"Host": robot, **jar})
            assert response.status == 200
            response = await client.get("/", headers={"Host": f"{REBIND}:{port}", **jar})
            assert response.status == 403
            response = await client.post("/api/_probe", data="y", headers={
                "Host": robot, "Origin": f"http://{robot}", **jar})
            assert response.status == 200 and posted == ["y"]
    run(scenario())


def test_nothing_is_admitted_before_the_address_is_known(tmp_path):
    async def scenario():
        server, _posted = inspector_app(tmp_path)
        async with TestClient(TestServer(server.app, host="127.0.0.1")) as client:
            response = await client.get("/", headers={"Host": f"127.0.0.1:{client.port}"})
            assert response.status == 403 and "not serving yet" in await response.text()
    run(scenario())


def test_configure_refuses_remote_without_token_and_a_public_host_without_remote():
    policy = AccessPolicy()
    with pytest.raises(ValueError, match="allow_remote needs a token"):
        policy.configure("0.0.0.0", 8080, allow_remote=True)
    with pytest.raises(ValueError, match="not a loopback address"):
        policy.configure("0.0.0.0", 8080)
    policy.configure("::1", 8080)
    assert policy.names == {"127.0.0.1", "localhost", "[::1]"}
    assert policy.url() == "http://[::1]:8080/"
    policy.configure("10.1.2.3", 9000, allow_remote=True, token="t", host_names=["Robot.LAN"])
    assert {"10.1.2.3", "robot.lan", "127.0.0.1", "localhost"} <= policy.names
    assert policy.url() == "http://10.1.2.3:9000/?token=t"


def test_host_values_split_into_name_and_port():
    assert split_host("LocalHost:8080") == ("localhost", 8080)
    assert split_host("[::1]:81") == ("[::1]", 81)
    assert split_host("example") == ("example", 80)
    for bad in ("", ":80", "a:b", "a:99999", "[::1", "[::1]x", "::1:80", "a:80:80", "[]:80"):
        assert split_host(bad) is None, bad


def test_replay_serve_gets_the_same_checks(tmp_path, capsys):
    from mcap.writer import Writer

    from taig_ros.tools.inspector.replay_server import serve

    path = tmp_path / "empty.mcap"
    with open(path, "wb") as stream:
        writer = Writer(stream)
        writer.start()
        writer.finish()

    async def scenario():
        task = asyncio.create_task(serve(path, tmp_path, "127.0.0.1", 0))
        try:
            for _ in range(200):
                out = capsys.readouterr().out
                if "serving" in out:
                    break
                await asyncio.sleep(0.05)
            url = out.split("serving ")[1].split()[0]
            host = url.removeprefix("http://").rstrip("/")
            async with aiohttp.ClientSession() as session:
                async with session.get(url) as response:
                    assert response.status == 200
                async with session.get(url, headers={"Host": f"{REBIND}:8080"}) as response:
                    assert response.status == 403
                for origin in (EVIL, "null", None):
                    headers = {"Origin": origin} if origin else {}
                    with pytest.raises(aiohttp.WSServerHandshakeError) as refused:
                        await session.ws_connect(url + "ws", headers=headers)
                    assert refused.value.status == 403
                async with session.ws_connect(url + "ws",
                                              headers={"Origin": f"http://{host}"}) as ws:
                    assert "replay" in await ws.receive_json()
        finally:
            task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await task
    run(scenario())


@pytest.mark.ros
def test_the_node_with_allow_remote_prints_a_token_url_and_asks_for_it(tmp_path):
    import os
    import re
    import subprocess
    import sys
    import urllib.error
    import urllib.request

    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    proc = subprocess.Popen(
        [sys.executable, "-c", "import sys; from taig_ros.tools.inspector.node import main; "
         "sys.exit(main())", "--ros-args", "-p", "allow_remote:=true", "-p", "port:=0",
         "-p", "host_names:=robot.example, other.example", "-p", "executor_ns:=/access_nobody",
         "-p", f"graph_dir:={tmp_path}"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    try:
        lines = []
        for line in proc.stdout:
            lines.append(line)
            found = re.search(r"inspector: serving (http://127\.0\.0\.1:(\d+)/)\?token=(\S+)$",
                              line.strip())
            if found or "serving" in line:
                break
        assert found, "".join(lines)
        base, port, token = found.group(1), found.group(2), found.group(3)
        assert len(token) >= 40

        def status(path: str, **headers) -> int:
            request = urllib.request.Request(base + path, headers=headers)
            try:
                with urllib.request.urlopen(request, timeout=10) as response:
                    return response.status
            except urllib.error.HTTPError as exc:
                return exc.code

        assert status("api/state") == 403
        assert status("api/state", Authorization=f"token {token}") == 200
        assert status("api/state", Authorization=f"token {token}x") == 403
        assert status("api/state", Authorization=f"token {token}",
                      Host=f"other.example:{port}") == 200
        assert status("api/state", Authorization=f"token {token}",
                      Host=f"{REBIND}:{port}") == 403
        assert status(f"?token={token}", Origin=EVIL) == 403
    finally:
        proc.terminate()
        out, _ = proc.communicate(timeout=30)
    assert proc.returncode == 0, out
    assert f"refused GET /?token={token}" not in out  # the log names the path, not the query
    assert f"Origin '{EVIL}' is not this page's origin" in out
