"""Shared fixtures of the GPSR language tests: the default arena's parser (built once)."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.language import FrameParser, load_arena


@pytest.fixture(scope="session")
def arena():
    return load_arena()


@pytest.fixture(scope="session")
def parser(arena):
    return FrameParser(arena)
