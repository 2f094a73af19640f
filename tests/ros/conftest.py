"""Fixtures for the multi-process ROS tests (helpers in tests.fleet)."""
from __future__ import annotations

import pytest

from tests.fleet import BAXTER, MEMORY, PEPPER, make_fleet


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    """Two fake robots (``<ns>/pepper``, ``<ns>/baxter``), an executor and an interactive
    manager in ``<ns>``, all pointed at pepper."""
    f = make_fleet(tmp_path_factory.mktemp("fleet"))
    pepper, baxter = f"{f.ns}/pepper", f"{f.ns}/baxter"
    f.probe.watch_said(pepper)
    f.probe.watch_said(baxter)
    f.server("pepper", pepper, PEPPER)
    f.server("baxter", baxter, BAXTER)
    common = {"library": pepper, "graph_dir": str(f.graph_dir)}
    f.start("executor", "executor", namespace=f.ns,
            params={**common, "call_timeout": 3.0, "memory": MEMORY})
    f.start("im", "interactive_manager", namespace=f.ns, params=common)
    f.ready_or_stopped(dialogue=True)
    yield f
    codes = f.stop_all()
    assert all(code == 0 for code in codes.values()), f"unclean exits {codes}\n{f.logs()}"
