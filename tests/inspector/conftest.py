"""The inspector and recording tests need rclpy and mcap_ros2 (the fleet helpers are
tests.fleet)."""
from __future__ import annotations

import pytest

pytest.importorskip("rclpy")
pytest.importorskip("mcap_ros2")
