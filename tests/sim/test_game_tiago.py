"""The third robot through the ROS nodes: the TIAGo-like robot plays the unchanged graph file.

One small stack (its simulator, partner and primitive server, and the executor, under the
project's supervisor): its own camera (400x300 rgba8) on the wire, its own voice (``tts``,
which its partner listens to), and a seeded full game scored against the simulator.
"""
from __future__ import annotations

import shutil
import threading
import time

import pytest

from tests.sim.game_stack import GAME_GRAPH, game_stack, sha256

pytestmark = [pytest.mark.ros, pytest.mark.slow]
rclpy = pytest.importorskip("rclpy")

from taig_ros.testing.waiting import poll, wait_for  # noqa: E402

PAIRS = 3
SEED = 8


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiago")
    with game_stack(out, ("tiago",), seed=SEED, n_pairs=PAIRS) as (supervisor, observer):
        yield supervisor, observer, out


def _first(node, msg_type, topic, timeout=20.0):
    got, event = [], threading.Event()

    def keep(msg):
        if not got:
            got.append(msg)
        event.set()

    sub = node.create_subscription(msg_type, topic, keep, 2)
    try:
        assert event.wait(timeout), f"nothing on {topic} within {timeout} s"
        return got[0]
    finally:
        node.destroy_subscription(sub)


def test_its_camera_publishes_rgba8_at_its_own_size(stack):
    from sensor_msgs.msg import CameraInfo, Image

    _, observer, _ = stack
    image = _first(observer.node, Image, "/tiago/camera/image_raw")
    assert (image.width, image.height, image.encoding) == (400, 300, "rgba8")
    assert image.step == 400 * 4 and len(image.data) == 400 * 300 * 4
    assert set(bytes(image.data)[3::4]) == {255}  # opaque alpha
    info = _first(observer.node, CameraInfo, "/tiago/camera/camera_info")
    assert (info.width, info.height, info.k[2], info.k[5]) == (400, 300, 200.0, 150.0)
    assert info.header.frame_id == "tiago/head_camera_link"


def test_the_graph_file_plays_a_full_seeded_game_on_the_third_robot(stack):
    from std_msgs.msg import String

    supervisor, observer, out = stack
    heard: list[str] = []
    sub = observer.node.create_subscription(String, "/tiago/tts", lambda m: heard.append(m.data),
                                            50)
    before = sha256(GAME_GRAPH)
    observer.wait_status(lambda s: s.robot == "/tiago" and s.state == "idle", 30)
    status = observer.run_graph("matching_game", timeout=150.0)
    supervisor.check()
    assert status.last_outcome == "completed", status.last_error
    score = observer.scores["tiago"]
    final = observer.wait_game_over("tiago")
    assert final["over"] is True and sum(final["pairs"].values()) == PAIRS
    assert sorted(final["removed"]) == list(range(1, 2 * PAIRS + 1))
    assert score.slots > 0 and score.accuracy >= 0.99, score.accuracy
    assert sha256(GAME_GRAPH) == before
    # it talked on its own topic, and its partner (who listens there) played along
    assert any("turn over card" in text for text in heard)
    assert any("won the game" in text for text in heard)
    observer.node.destroy_subscription(sub)
    # initialize raised the torso and tilted the head at the table over joint_command
    from sensor_msgs.msg import JointState

    from sim_robots.tasks.matching_game.tiago import LOOK_AT_TABLE

    joints = _first(observer.node, JointState, "/tiago/joint_states")
    positions = dict(zip(joints.name, joints.position))
    for name in ("torso_lift_joint", "head_2_joint"):
        assert abs(positions[name] - LOOK_AT_TABLE[name]) < 0.02, (name, positions[name])
    if shutil.which("espeak-ng"):
        wavs = out / "speech" / "tiago"
        wav = wait_for(lambda: next(wavs.glob("*.wav"), None), 10, f"a wav file in {wavs}")
        assert wav.read_bytes()[:4] == b"RIFF"


def test_its_differential_base_drives_forward_and_turns_but_not_sideways(stack):
    import json

    from geometry_msgs.msg import Twist
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from taig_ros.transport.endpoints import wait_for_reader

    _, observer, _ = stack
    node = observer.node
    statuses: list[dict] = []
    arrived = threading.Condition()

    def keep(msg):
        with arrived:
            statuses.append(json.loads(msg.data))
            arrived.notify_all()

    latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
    sub = node.create_subscription(String, "/tiago/sim/status", keep, latched)
    cmd = node.create_publisher(Twist, "/tiago/cmd_vel", 5)
    try:
        wait_for(lambda: statuses, 30, "a /tiago/sim/status", changed=arrived)
        with arrived:
            start = statuses[-1]["base_pose"]
        # a command sent before the simulator's subscription matched would be lost
        assert wait_for_reader(cmd, time.time() + 30), "nobody subscribes to /tiago/cmd_vel"
        twist = Twist()
        twist.linear.x, twist.linear.y = 0.1, 0.3
        # keep commanding until the reported pose has moved: the base stops 0.5 s (wall time)
        # after the last command, and on a loaded machine physics may run behind the wall clock
        def moved() -> bool:
            cmd.publish(twist)  # again on each status, or every 0.05 s, until it has moved
            return statuses[-1]["base_pose"][0] - start[0] > 0.05

        poll(moved, 30, interval=0.05, changed=arrived)
        with arrived:
            pose = statuses[-1]["base_pose"]
        cmd.publish(Twist())
    finally:
        node.destroy_subscription(sub)
        node.destroy_publisher(cmd)
    assert pose[0] - start[0] > 0.05, (start, pose)
    # a differential base drops the sideways command, and a straight drive does not turn
    assert abs(pose[1] - start[1]) < 1e-6 and abs(pose[2] - start[2]) < 1e-6
