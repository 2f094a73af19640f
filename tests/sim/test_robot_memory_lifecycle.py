"""A robot memory touches ROS only in setup(context), on the host's node, and leaves it at shutdown."""
from __future__ import annotations

import pytest

from sim_robots.tasks.matching_game.baxter import BaxterMemory
from sim_robots.tasks.matching_game.pepper import PepperMemory
from sim_robots.tasks.search_and_deliver.pepper import PepperSearchMemory
from taig_core import SetupContext, TaigError

pytestmark = pytest.mark.ros

@pytest.fixture
def host(ros_context):
    """An rclpy node standing in for the primitive server that hosts the memory."""
    import rclpy

    node = rclpy.create_node("primitive_server", namespace="/pepper", context=ros_context)
    try:
        yield node
    finally:
        node.destroy_node()


def test_construction_touches_no_ros():
    memory = PepperMemory(seed=3)
    assert memory.game is None and memory.namespace == "/pepper"
    with pytest.raises(TaigError, match="needs a ROS node"):
        memory.setup(SetupContext())
    with pytest.raises(TaigError, match="not set up"):
        memory.wait_for_camera(timeout=0.01)


@pytest.mark.parametrize("cls", [PepperMemory, BaxterMemory])
def test_setup_uses_the_host_node_and_shutdown_removes_its_subscriptions(host, cls):
    before = {s.topic_name for s in host.subscriptions}
    memory = cls(seed=5)
    memory.setup(SetupContext(node=host))
    assert memory.namespace == "/pepper"  # the host's, whatever the robot
    assert memory.game is not None and memory.game.seed == 5
    assert host.has_parameter("game_config") and host.has_parameter("frame_timeout")
    assert "/pepper/joint_states" in {s.topic_name for s in host.subscriptions} - before
    memory._ensure_camera()  # what initialise does on first use
    topics = {s.topic_name for s in host.subscriptions}
    assert {"/pepper/camera/image_raw", "/pepper/camera/camera_info"} <= topics
    assert any(p.topic_name == "/pepper/game/report" for p in host.publishers)
    memory.shutdown()
    assert {s.topic_name for s in host.subscriptions} == before  # the subclass's ones too
    assert not any(p.topic_name == "/pepper/game/report" for p in host.publishers)
    memory.shutdown()  # a second shutdown has nothing to do
    with pytest.raises(TaigError, match="not set up"):
        memory.latest_frame()


def test_host_parameters_override_the_constructor_where_the_old_memory_let_them(host):
    from rclpy.parameter import Parameter

    host.declare_parameter("frame_timeout", 2.5)
    host.declare_parameter("seed", 9)
    given = PepperMemory(seed=1)
    given.setup(SetupContext(node=host))
    assert given.frame_timeout == 2.5 and given.game.seed == 1  # a given seed wins
    given.shutdown()
    host.set_parameters([Parameter("seed", value=9)])
    unset = PepperMemory()
    unset.setup(SetupContext(node=host))  # the same node again: parameters are reused
    assert unset.game.seed == 9
    unset.shutdown()


def test_the_teaching_memory_passes_its_lifecycle_on(host):
    memory = PepperSearchMemory()
    memory.setup(SetupContext(node=host))
    assert memory.pepper.namespace == "/pepper" and memory.pepper.game is not None
    memory.shutdown()
    with pytest.raises(TaigError, match="not set up"):
        memory.pepper.latest_frame()


def test_the_memory_listens_on_the_topics_of_its_robots_profile(host):
    from dataclasses import replace

    from sim_robots.robots.profiles import profile

    moved = replace(profile("pepper"), camera_topics=("head/rgb/image", "head/rgb/info"),
                    joint_states_topic="state/joints")

    class Relabelled(PepperMemory):
        @property
        def profile(self):
            return moved

    memory = Relabelled()
    memory.setup(SetupContext(node=host))
    memory._ensure_camera()
    topics = {s.topic_name for s in host.subscriptions}
    assert {"/pepper/head/rgb/image", "/pepper/head/rgb/info", "/pepper/state/joints"} <= topics
    assert not topics & {"/pepper/camera/image_raw", "/pepper/joint_states"}
    with pytest.raises(TimeoutError, match="/pepper/head/rgb/image and /pepper/head/rgb/info"):
        memory.wait_for_camera(timeout=0.05)
    memory.shutdown()
