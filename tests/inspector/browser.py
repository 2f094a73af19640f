"""Headless Chromium for the inspector's browser tests: one launch setup, one page opener.

A test module calls :func:`playwright_or_skip` at import (it skips the module when Debian's
chromium or Playwright is missing), starts a browser with :func:`chromium`, and opens pages with
:func:`open_page`, which records the page's script errors. :class:`Loop` serves aiohttp apps
(the inspector, a hostile page) from a thread of this process.
"""
from __future__ import annotations

import asyncio
import contextlib
import os
import threading
from collections.abc import Iterator
from typing import Any

import pytest
from aiohttp import web

CHROMIUM = "/usr/bin/chromium"
REBIND = "rebind.attacker.test"
"""A host name Chromium maps to 127.0.0.1, as a DNS-rebinding attacker's resolver would."""
LAUNCH_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--no-first-run",
               f"--host-resolver-rules=MAP {REBIND} 127.0.0.1"]
VIEWPORT = {"width": 1400, "height": 1000}


def playwright_or_skip() -> Any:
    """``playwright.sync_api``; skips the calling module without Chromium or Playwright."""
    if not os.access(CHROMIUM, os.X_OK):
        pytest.skip(f"{CHROMIUM} is not installed (make system-deps installs Debian's chromium)",
                    allow_module_level=True)
    return pytest.importorskip("playwright.sync_api", reason="playwright is not installed")


@contextlib.contextmanager
def chromium() -> Iterator[Any]:
    """A headless Chromium browser, closed (and Playwright stopped) on leaving."""
    sync_api = playwright_or_skip()
    playwright = sync_api.sync_playwright().start()
    browser = None
    try:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=LAUNCH_ARGS,
                                             headless=True)
        yield browser
    finally:
        if browser is not None:
            browser.close()
        playwright.stop()


def open_page(browser: Any, url: str, ready: str, wait_ms: int,
              viewport: dict[str, int] | None = None) -> tuple[Any, Any, list[str]]:
    """A new context and page on ``url``, once ``ready`` (a selector) is there: (context, page,
    the page's script errors). ``bypass_csp``: Playwright's waits evaluate strings, which the
    inspector's CSP forbids."""
    context = browser.new_context(viewport=viewport or VIEWPORT, bypass_csp=True)
    page = context.new_page()
    page.set_default_timeout(wait_ms)
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    page.goto(url)
    page.wait_for_selector(ready)
    return context, page, errors


class Loop:
    """An asyncio loop in a thread, serving aiohttp apps on free ports of 127.0.0.1."""

    def __init__(self) -> None:
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self.thread.start()
        self.runners: list[web.AppRunner] = []

    def call(self, coro: Any) -> Any:
        return asyncio.run_coroutine_threadsafe(coro, self.loop).result(30)

    def serve(self, app: web.Application) -> int:
        async def start() -> int:
            runner = web.AppRunner(app, access_log=None)
            await runner.setup()
            site = web.TCPSite(runner, "127.0.0.1", 0)
            await site.start()
            self.runners.append(runner)
            return site._server.sockets[0].getsockname()[1]  # noqa: SLF001
        return self.call(start())

    def close(self) -> None:
        for runner in self.runners:
            self.call(runner.cleanup())
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(10)


@contextlib.contextmanager
def served() -> Iterator[tuple[Loop, Any]]:
    """A :class:`Loop` and a Chromium browser, both closed on leaving."""
    loop = Loop()
    try:
        with chromium() as browser:
            yield loop, browser
    finally:
        loop.close()
