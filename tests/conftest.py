"""Suite-wide settings (DDS traffic stays on this machine, one ROS domain per test process) and
the fixtures shared by several folders."""
import os

import pytest

from taig_ros.runtime import choose_domain

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.pop("ROS_LOCALHOST_ONLY", None)
choose_domain()  # one per test process (the given ROS_DOMAIN_ID wins)
os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture
def ros_context():
    """An rclpy context of the test's own, in this process's ROS domain (see
    :mod:`taig_ros.testing.context`), shut down after the test."""
    pytest.importorskip("rclpy")
    from taig_ros.testing.context import ros_context as make_context

    with make_context() as context:
        yield context


@pytest.fixture(scope="session")
def arena():
    """The default GPSR arena (loaded once)."""
    from sim_robots.tasks.gpsr.language import load_arena

    return load_arena()


@pytest.fixture(scope="session")
def parser(arena):
    """A frame parser of the default arena (built once)."""
    from sim_robots.tasks.gpsr.language import FrameParser

    return FrameParser(arena)
