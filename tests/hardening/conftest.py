"""Regression tests of issue 19 (hostile input and faults): one file per numbered item."""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "gpsr"))  # arenas.py
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "ros"))  # the ROS test helpers
