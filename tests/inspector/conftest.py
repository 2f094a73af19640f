"""Fixtures for the inspector and recording tests: the ROS fleet helpers of tests/ros."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros"))

pytest.importorskip("rclpy")
pytest.importorskip("mcap_ros2")
