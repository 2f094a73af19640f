"""Fixtures of the simulation tests: worlds, and node processes under the supervisor."""
from __future__ import annotations

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

pytest.importorskip("pybullet")


@pytest.fixture
def out_dir(tmp_path):
    """Where a test's nodes write logs and pictures."""
    path = tmp_path / "out"
    path.mkdir()
    return path
