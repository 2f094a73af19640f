"""Fixtures for the multi-process ROS tests (helpers in tests.fleet)."""
from __future__ import annotations

import pytest

from tests.fleet import dialogue_fleet


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    """Two fake robots (``<ns>/pepper``, ``<ns>/baxter``), an executor and an interactive
    manager in ``<ns>``, all pointed at pepper."""
    f = dialogue_fleet(tmp_path_factory.mktemp("fleet"), baxter=True)
    yield f
    f.stop_all_cleanly()
