"""Suite-wide settings (DDS traffic stays on this machine, one ROS domain per test process) and
the fixtures shared by several folders. The fixtures import what they need when used: most
tests need neither rclpy nor the GPSR language front end."""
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


@pytest.fixture(scope="module")
def frame_parser(tmp_path_factory):
    """``(supervisor, client)``: one ``frame_parser`` node under the supervisor, in a namespace
    of its own, and a :class:`~taig_ros.testing.frame_client.FrameClient` it listens to."""
    pytest.importorskip("rclpy")
    import uuid

    from taig_ros.testing.context import process_domain
    from taig_ros.testing.frame_client import FrameClient
    from taig_ros.tools.supervisor import NodeSpec, Supervisor

    ns = f"/g{uuid.uuid4().hex[:8]}"
    supervisor = Supervisor(tmp_path_factory.mktemp("frame_parser_logs"),
                            domain_id=process_domain(), handle_signals=False)
    supervisor.start(NodeSpec("frame_parser", "frame_parser", ns, ready_topic="speech/frame",
                              ready_timeout=90.0))
    client = FrameClient(ns)
    client.wait_reader()
    yield supervisor, client
    client.close()
    codes = {name: supervisor.stop(name) for name in list(supervisor.processes)}
    supervisor.shutdown()
    assert all(code == 0 for code in codes.values()), codes
