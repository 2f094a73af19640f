"""Make the inspector's screenshots in docs/ from a live matching game (issue 20).

    .venv/bin/python docs/make_screenshots.py [--out docs] [--seed 3] [--pairs 4]

Starts the matching game on the simulated Pepper (PyBullet, the nodes of ``make demo``) with an
inspector that records, opens the inspector's page in headless Chromium (Debian's, driven by
Playwright, as the browser tests do), runs ``matching_game`` and, mid-game, once a node is
outlined, the camera shows the table and the memory has come, saves:

* ``inspector-live.png``: the whole page of the live game, the running node outlined in red;
* ``inspector-live-graph.png``: the graph pane alone, at its real size, following the node;
* ``inspector-replay.png``: after the game, ``taig replay --serve`` on its recording, stepped
  to the node the live picture shows (or about): the replay controls, the recorded camera
  image and the graph from the recording.

Nothing is drawn by hand: rerun this after a change to the page. Every process runs on
loopback in its own ROS domain (``ROS_DOMAIN_ID`` when set).
"""
from __future__ import annotations

import argparse
import asyncio
import sys
import tempfile
import threading
import time
from pathlib import Path

from taig_ros.runtime import choose_domain, configure_environment  # noqa: E402 - before rclpy

configure_environment()
DOMAIN = choose_domain()

from taig_core import Outcome  # noqa: E402
from taig_ros.testing.probe import Probe  # noqa: E402
from taig_ros.tools.supervisor import Supervisor  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CHROMIUM = "/usr/bin/chromium"
LAUNCH_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--no-first-run"]
REACTION_S = 1.5
"""Seconds the simulated partner waits before each move (0.25 in the demo)."""
MID_GAME_NODE = 8
"""How many nodes the game must have started before the live screenshot (past the set-up)."""


def _page(playwright, url: str):
    browser = playwright.chromium.launch(executable_path=CHROMIUM, args=LAUNCH_ARGS,
                                         headless=True)
    context = browser.new_context(viewport={"width": 1500, "height": 1100}, bypass_csp=True)
    page = context.new_page()
    page.set_default_timeout(120_000)
    page.goto(url)
    return browser, page


def live(out: Path, seed: int, pairs: int, workdir: Path) -> tuple[Path, str]:
    """The live screenshots; (the game's recording, the node shown)."""
    from playwright.sync_api import TimeoutError as PageTimeout
    from playwright.sync_api import sync_playwright
    from std_msgs.msg import String

    from sim_robots.tasks.matching_game.runner import executor_spec, game_node_specs
    from taig_ros.tools.inspector.demo import inspector_spec, inspector_url

    graphs = ROOT / "config" / "graphs"
    # the partner takes its time (REACTION_S), so the page is caught mid-game, not at its end
    specs = game_node_specs("pepper", seed=seed, n_pairs=pairs, out_dir=str(workdir / "out"),
                            reaction_s=REACTION_S)
    specs.append(executor_spec("/pepper", str(graphs)))
    with Supervisor(workdir / "logs", domain_id=DOMAIN, stop_timeout=10.0) as sup:
        sup.start_all(specs)
        inspector = sup.start(inspector_spec("/", graphs, workdir / "rec", port=0))
        url = inspector_url(inspector)
        probe = Probe(DOMAIN, "")
        playwright = sync_playwright().start()
        browser = None
        try:
            browser, page = _page(playwright, url)
            page.wait_for_selector("#connection.up")
            for _attempt in range(3):  # the executor may not have seen the server yet
                hand = probe.publisher("/pepper/table/hand", 20)
                hand.publish(String(data='{"action": "deal", "seed": %d}' % seed))
                after = probe.run("matching_game")
                node = None
                try:  # mid-game: running, past the set-up, the camera and memory shown
                    page.wait_for_function(
                        "() => { const n = document.body.dataset.currentNode || '';"
                        " return document.body.dataset.state === 'running'"
                        f" && n.startsWith('matching_game#') && Number(n.split('#')[1]) >= "
                        f"{MID_GAME_NODE} && !document.querySelector('#camera').hidden"
                        " && document.querySelectorAll('#memory tbody tr').length > 0; }",
                        timeout=60_000)
                    page.screenshot(path=str(out / "inspector-live.png"), full_page=True)
                    node = page.evaluate("document.body.dataset.currentNode")  # as pictured
                    page.locator("#graph-section").screenshot(
                        path=str(out / "inspector-live-graph.png"))
                    if page.evaluate("document.body.dataset.state") != "running":
                        node = None  # the game ended while the picture was taken
                        print("the game ended during the screenshot; again", flush=True)
                except PageTimeout as exc:  # the game ended first
                    print(f"no mid-game moment seen ({exc}); again", flush=True)
                status = probe.wait_outcome(graph="matching_game", after=after, timeout=240)
                if node and status is not None and status.last_outcome == Outcome.COMPLETED:
                    break
                print(f"the game did not complete ({status and status.last_error}); again",
                      flush=True)
            else:
                raise SystemExit("no game completed")
            recording = workdir / "rec" / f"{status.last_run_id}.mcap"
            deadline = time.monotonic() + 60
            while not recording.is_file() and time.monotonic() < deadline:
                time.sleep(0.2)  # the file is finished a linger after the run
            if not recording.is_file():
                raise SystemExit(f"the inspector recorded no file {recording}")
            return recording, node
        finally:
            if browser is not None:
                browser.close()
            playwright.stop()
            probe.close()


def replay(out: Path, recording: Path, node: str) -> None:
    """The replay screenshot: the recording stepped to ``node``."""
    from playwright.sync_api import sync_playwright

    from taig_ros.tools.inspector.replay_server import ReplayServer

    server = ReplayServer(recording)
    loop = asyncio.new_event_loop()
    thread = threading.Thread(target=loop.run_forever, daemon=True)
    thread.start()

    async def start():
        from aiohttp import web

        runner = web.AppRunner(server.app, access_log=None)
        await runner.setup()
        site = web.TCPSite(runner, "127.0.0.1", 0)
        await site.start()
        port = site._server.sockets[0].getsockname()[1]  # noqa: SLF001
        server.access.configure("127.0.0.1", port)
        return runner, port
    runner, port = asyncio.run_coroutine_threadsafe(start(), loop).result(30)
    playwright = sync_playwright().start()
    browser = None
    try:
        browser, page = _page(playwright, f"http://127.0.0.1:{port}/")
        page.wait_for_selector("#connection.replay")
        for _ in range(400):
            if page.evaluate("document.body.dataset.currentNode") == node:
                break
            before = page.evaluate("document.body.dataset.replayT")
            page.click("#replay-step")
            page.wait_for_function(f"document.body.dataset.replayT !== {before!r}")
        page.wait_for_selector("#camera:not([hidden])")
        page.wait_for_timeout(300)  # the follow animation settles
        page.screenshot(path=str(out / "inspector-replay.png"), full_page=True)
    finally:
        if browser is not None:
            browser.close()
        playwright.stop()
        asyncio.run_coroutine_threadsafe(runner.cleanup(), loop).result(30)
        loop.call_soon_threadsafe(loop.stop)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs")
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--pairs", type=int, default=4)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    with tempfile.TemporaryDirectory(prefix="taig-screenshots-") as tmp:
        recording, node = live(args.out, args.seed, args.pairs, Path(tmp))
        replay(args.out, recording, node)
    for name in ("inspector-live.png", "inspector-live-graph.png", "inspector-replay.png"):
        print(f"wrote {args.out / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
