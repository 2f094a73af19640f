"""The matching game through the ROS nodes, as ``make demo`` runs it (smaller deck).

One stack for the module (both simulators, both partners, both primitive servers, the
executor — all under the project's supervisor): the bridges' topics, a seeded full game on each
robot from the unchanged graph file (switching the executor's ``library`` parameter between
them), and an abandoned game ended by the halt condition.
"""
from __future__ import annotations

import json
import math
import shutil
import threading
import time

import pytest

from tests.sim.game_stack import GAME_GRAPH, game_stack, sha256

pytestmark = [pytest.mark.ros, pytest.mark.slow]
rclpy = pytest.importorskip("rclpy")

from taig_ros.testing.waiting import poll, wait_for  # noqa: E402
from taig_ros.transport.endpoints import wait_for_reader  # noqa: E402 - needs rclpy, checked above

PAIRS = 3
SEED = 5


@pytest.fixture(scope="module")
def stack(tmp_path_factory):
    out = tmp_path_factory.mktemp("game")
    with game_stack(out, ("pepper", "baxter"), seed=SEED, n_pairs=PAIRS,
                    abandon_after_s=6.0) as (supervisor, observer):
        yield supervisor, observer, out


class Collector:
    """Subscribes to a topic and keeps the first ``keep`` messages; ``wait`` returns once one
    has arrived."""

    def __init__(self, node, msg_type, topic, qos=5, keep=3):
        self.messages = []
        self.event = threading.Event()
        self._keep = keep
        self.sub = node.create_subscription(msg_type, topic, self._on, qos)

    def _on(self, msg):
        if len(self.messages) < self._keep:
            self.messages.append(msg)
        self.event.set()

    def wait(self, timeout=20.0):
        assert self.event.wait(timeout), "no message within the timeout"
        return self.messages


def test_bridge_topics_carry_their_declared_types_and_encodings(stack):
    from geometry_msgs.msg import Twist  # noqa: F401 - the type is part of the contract
    from sensor_msgs.msg import CameraInfo, Image, JointState
    from std_msgs.msg import String

    _, observer, out = stack
    node = observer.node
    pep_img = Collector(node, Image, "/pepper/camera/image_raw")
    pep_info = Collector(node, CameraInfo, "/pepper/camera/camera_info")
    bax_img = Collector(node, Image, "/baxter/camera/image_raw")
    bax_info = Collector(node, CameraInfo, "/baxter/camera/camera_info")
    pep_joints = Collector(node, JointState, "/pepper/joint_states")
    bax_joints = Collector(node, JointState, "/baxter/joint_states")
    buttons = Collector(node, String, "/pepper/tablet/buttons", keep=1)
    touch = node.create_publisher(String, "/pepper/tablet/touch", 5)
    for image, info, size, encoding in ((pep_img, pep_info, (320, 240), "rgb8"),
                                        (bax_img, bax_info, (640, 480), "bgr8")):
        msg = image.wait()[0]
        assert (msg.width, msg.height, msg.encoding) == (*size, encoding)
        assert msg.step == size[0] * 3 and len(msg.data) == size[0] * size[1] * 3
        cam = info.wait()[0]
        assert (cam.width, cam.height) == size
        assert cam.k[0] > 0 and cam.k[2] == size[0] / 2 and cam.k[5] == size[1] / 2
    names = set(pep_joints.wait()[0].name)
    assert {"HeadYaw", "HeadPitch", "HipPitch", "LShoulderPitch", "RWristYaw"} <= names
    bax = set(bax_joints.wait()[0].name)
    assert {"head_pan", "left_gripper_l_finger_joint"} <= bax
    assert {f"{side}_{j}" for side in ("left", "right")
            for j in ("s0", "s1", "e0", "e1", "w0", "w1", "w2")} <= bax

    def touched() -> bool:
        touch.publish(String(data="yes"))
        return buttons.event.wait(0.3)

    poll(touched, 10, interval=0.01)
    assert buttons.wait()[0].data == "yes"
    for c in (pep_img, pep_info, bax_img, bax_info, pep_joints, bax_joints, buttons):
        node.destroy_subscription(c.sub)


def test_speech_becomes_a_wav_and_baxter_obeys_joint_commands(stack):
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String

    _, observer, out = stack
    node = observer.node
    speech = node.create_publisher(String, "/pepper/speech", 5)
    command = node.create_publisher(JointState, "/baxter/joint_command", 5)
    joints = Collector(node, JointState, "/baxter/joint_states", keep=100_000)
    pepper_joints = Collector(node, JointState, "/pepper/joint_states", keep=100_000)
    # what is sent before the simulator's subscription matched is lost; and the talking
    # gesture shows only in joint states that reach us
    assert wait_for_reader(speech, time.time() + 30), "nobody subscribes to /pepper/speech"
    pepper_joints.wait(30)
    speech.publish(String(data="Hello there, shall we play a game of cards?"))
    target = JointState(name=["left_w1"], position=[0.5])

    def reached() -> bool:
        command.publish(target)  # again every 0.3 s until the joint is there
        return any(abs(dict(zip(msg.name, msg.position))["left_w1"] - 0.5) < 0.05
                   for msg in list(joints.messages[-3:]))

    wait_for(reached, 15, "left_w1 to reach its commanded position", interval=0.3)
    # Pepper gestured while it talked: the right arm came up from rest (1.3 rad) and went back
    def shoulder(msg):
        return dict(zip(msg.name, msg.position))["RShoulderPitch"]

    wait_for(lambda: min(map(shoulder, pepper_joints.messages), default=9) < 0.8, 10,
             "Pepper's right arm to come up while it talks")
    wait_for(lambda: abs(shoulder(pepper_joints.messages[-1]) - 1.3) < 0.05, 10,
             "Pepper's right arm to go back to rest")
    # a pointing command (malformed ones are refused and the bridge carries on)
    gesture = node.create_publisher(String, "/pepper/gesture", 5)
    assert wait_for_reader(gesture, time.time() + 30), "nobody subscribes to /pepper/gesture"
    gesture.publish(String(data="not json"))
    gesture.publish(String(data=json.dumps({"gesture": "wave"})))
    count = len(pepper_joints.messages)
    gesture.publish(String(data=json.dumps({"gesture": "point", "pixel": [160, 170]})))
    poll(lambda: min(map(shoulder, pepper_joints.messages[count:]), default=9) < 0.8, 10)
    window = pepper_joints.messages[count:]
    assert min(map(shoulder, window)) < 0.8  # the arm came up to point at the table...
    wrist = [abs(dict(zip(m.name, m.position))["RWristYaw"]) for m in window]
    assert max(wrist) < 0.3  # ...without the talking gesture's ±0.45 rad wrist beats
    wavs = out / "speech" / "pepper"
    if shutil.which("espeak-ng"):
        wav = wait_for(lambda: next(wavs.glob("*.wav"), None), 10, f"a wav file in {wavs}")
        assert wav.read_bytes()[:4] == b"RIFF"
    node.destroy_subscription(joints.sub)
    node.destroy_subscription(pepper_joints.sub)
    node.destroy_publisher(gesture)


def _play(observer, robot):
    score = observer.scores[robot]
    score.__init__()
    status = observer.run_graph("matching_game", timeout=150.0)
    if status.last_outcome == "completed":
        observer.wait_game_over(robot)
    return status, score


def test_one_graph_file_plays_a_full_seeded_game_on_each_robot(stack):
    from sensor_msgs.msg import Image

    supervisor, observer, _ = stack
    before = sha256(GAME_GRAPH)
    screen = Collector(observer.node, Image, "/baxter/display/image", keep=1)
    results = {}
    for robot in ("pepper", "baxter"):
        if robot == "baxter":
            observer.set_library("/baxter")
        observer.wait_status(lambda s, r=robot: s.robot == "/" + r and s.state == "idle", 30)
        status, score = _play(observer, robot)
        supervisor.check()
        results[robot] = (status, score)
    assert sha256(GAME_GRAPH) == before
    for robot, (status, score) in results.items():
        assert status.last_outcome == "completed", f"{robot}: {status.last_error}"
        final = score.final
        assert final["over"] is True
        assert sum(final["pairs"].values()) == PAIRS
        assert final["winner"] in ("robot", "human")
        assert sorted(final["removed"]) == list(range(1, 2 * PAIRS + 1))
        assert score.slots > 0 and score.accuracy >= 0.99, f"{robot}: {score.accuracy}"
    image = screen.wait(5)[0]
    assert (image.width, image.height, image.encoding) == (1024, 600, "bgr8")


def test_a_partner_walking_away_ends_the_game_through_the_halt_condition(stack):
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from sensor_msgs.msg import Image
    from std_msgs.msg import String

    supervisor, observer, _ = stack
    observer.set_library("/pepper")
    node = observer.node
    hand = node.create_publisher(String, "/pepper/table/hand", 5)
    latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
    view = Collector(node, String, "/pepper/table/view", qos=latched, keep=100_000)
    truth = Collector(node, String, "/pepper/sim/table_truth", qos=20, keep=100_000)
    camera = Collector(node, Image, "/pepper/camera/image_raw", qos=2, keep=1)
    try:
        assert wait_for_reader(hand, time.time() + 30), "nobody subscribes to /pepper/table/hand"
        view.wait(30)  # the latched view of the table as it is, before the deal
        seen = len(view.messages)
        hand.publish(String(data=json.dumps({"action": "deal", "seed": 99})))

        def fresh(data):
            slots = json.loads(data)
            slots = slots["slots"] if isinstance(slots, dict) else slots
            return bool(slots) and all(entry["state"] == "face_down" for entry in slots)

        # the simulator publishes its view once it has dealt ...
        wait_for(lambda: len(view.messages) > seen and fresh(view.messages[-1].data), 30,
                 "a fresh deal in the simulator's view")
        dealt = time.time()
        # ... and its camera (kept rendering by our subscription) shows the fresh cards in an
        # image taken after that: no stale picture of the old table is the newest any more
        wait_for(lambda: any(json.loads(m.data)["stamp"] > dealt and fresh(m.data)
                             for m in truth.messages[-20:]), 30,
                 "the camera to show the fresh deal")
    finally:
        for collector in (view, truth, camera):
            node.destroy_subscription(collector.sub)
        node.destroy_publisher(hand)
    observer.scores["pepper"].__init__()
    box = {}
    runner = threading.Thread(
        target=lambda: box.update(status=observer.run_graph("matching_game", timeout=90.0)),
        daemon=True)
    runner.start()
    wait_for(lambda: observer.scores["pepper"].readings >= 3, 60,
             "the game to start (three readings of the table)")
    supervisor.stop("pepper_human", forget=True)
    runner.join(90.0)
    assert not runner.is_alive(), "the run did not end"
    status = box["status"]
    assert status.last_outcome == "halted", status
    assert observer.scores["pepper"].final.get("over") is not True


def test_pepper_base_follows_cmd_vel(stack):
    from geometry_msgs.msg import Twist
    from std_msgs.msg import String

    _, observer, _ = stack
    node = observer.node
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile

    latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
    status = Collector(node, String, "/pepper/sim/status", qos=latched, keep=100_000)
    cmd = node.create_publisher(Twist, "/pepper/cmd_vel", 5)
    try:
        start = json.loads(status.wait(30)[-1].data)["base_pose"]
        # a command sent before the simulator's subscription matched would be lost
        assert wait_for_reader(cmd, time.time() + 30), "nobody subscribes to /pepper/cmd_vel"
        twist = Twist()
        twist.angular.z = 0.5

        def turned(pose):  # yaw is reported in (-pi, pi]
            return math.atan2(math.sin(pose[2] - start[2]), math.cos(pose[2] - start[2]))

        # keep commanding until the reported pose has turned: the base stops 0.5 s (wall time)
        # after the last command, and on a loaded machine physics may run behind the wall clock
        pose = start

        def has_turned() -> bool:
            nonlocal pose
            cmd.publish(twist)  # again every 0.05 s until the reported pose has turned
            pose = json.loads(status.messages[-1].data)["base_pose"]
            return turned(pose) > 0.3

        poll(has_turned, 30, interval=0.05)
        cmd.publish(Twist())
    finally:
        node.destroy_subscription(status.sub)
        node.destroy_publisher(cmd)
    assert turned(pose) > 0.3, (start, pose)
    # turning in place: the base does not drift
    assert abs(pose[0] - start[0]) < 1e-6 and abs(pose[1] - start[1]) < 1e-6
