"""RosGpsrWorld against a tiny in-test house on rclpy: a kinematic base driven by ``cmd_vel``
that publishes ``odom`` (five times faster than real time), a detector that sees what lies
within 30 degrees of the robot's heading, and recorders of what the robot says, shows and
gestures. No simulator process, no PyBullet."""
from __future__ import annotations

import json
import math
import threading

import pytest

from sim_robots.tasks.gpsr import topics
from taig_core import CancelToken
from taig_interfaces_py import DetectedObject, DetectedPerson, Detections, Frame, encode, names

pytestmark = pytest.mark.ros

STEP = 0.05
"""Sim seconds per odometry message (20 Hz of sim time)."""
WALL_PERIOD = 0.01
"""Wall seconds between them (five times real time)."""
KITCHEN_COKE = ("coke", "drinks", (3.8, 0.35, 0.95))
LIVING_APPLE = ("apple", "fruits", (4.0, 7.5, 0.5))
LOW = 0.4
"""Objects lower than this (m) are seen only with the head pitched down..."""
LOOKING_DOWN = -0.5
"""... to this pitch (rad) or lower."""


class FakeHouse:
    """The house side of the contract, just enough for the world's tests."""

    def __init__(self, node, start=(1.0, 1.0, 0.0), objects=(), people=()):
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String

        self.node = node
        self.pose = list(start)
        self.t = 0.0
        self.twist = (0.0, 0.0)
        self.twist_at = -1.0
        self.twists: list[tuple[float, float]] = []
        self.objects, self.people = list(objects), list(people)
        self.heard: dict[str, list[str]] = {"speech": [], "frameset": [], "gesture": [],
                                            "tablet": []}
        self.lock = threading.Lock()
        self.moved = threading.Event()
        self._odom_type = Odometry
        self.string = String
        qos = lambda ep: ep.qos.to_profile()  # noqa: E731
        node.create_subscription(Twist, topics.CMD_VEL.name, self._on_twist, qos(topics.CMD_VEL))
        for key, ep in (("speech", topics.SPEECH), ("frameset", names.SPEECH_FRAMESET),
                        ("gesture", topics.GESTURE), ("tablet", topics.TABLET_SHOW)):
            node.create_subscription(String, ep.name,
                                     lambda m, k=key: self.heard[k].append(m.data), qos(ep))
        self.odom = node.create_publisher(Odometry, topics.ODOM.name, qos(topics.ODOM))
        self.detections = node.create_publisher(String, topics.DETECTIONS.name,
                                                qos(topics.DETECTIONS))
        self.buttons = node.create_publisher(String, topics.TABLET_BUTTONS.name,
                                             qos(topics.TABLET_BUTTONS))
        self.frames = node.create_publisher(String, names.SPEECH_FRAME.name,
                                            qos(names.SPEECH_FRAME))
        self.text = node.create_publisher(String, topics.SPEECH_TEXT.name,
                                          qos(topics.SPEECH_TEXT))
        self.ticks = 0
        node.create_timer(WALL_PERIOD, self._tick)

    def _on_twist(self, msg):
        with self.lock:
            self.twist, self.twist_at = (msg.linear.x, msg.angular.z), self.t
            self.twists.append(self.twist)
            if msg.linear.x or msg.angular.z:
                self.moved.set()

    def wait_stopped(self):
        """Until the last twist that came is a zero one (the robot's stop)."""
        def stopped():
            with self.lock:
                return self.twists and self.twists[-1] == (0.0, 0.0)
        _wait(stopped)

    def _tick(self):
        with self.lock:
            self.t += STEP
            v, w = self.twist if self.t - self.twist_at <= 0.5 else (0.0, 0.0)
            x, y, yaw = self.pose
            self.pose = [x + v * math.cos(yaw) * STEP, y + v * math.sin(yaw) * STEP,
                         yaw + w * STEP]
            x, y, yaw = self.pose
            t = self.t
        msg = self._odom_type()
        msg.header.stamp.sec, msg.header.stamp.nanosec = int(t), int((t % 1) * 1e9)
        msg.header.frame_id = topics.MAP_FRAME
        msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
        msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(yaw / 2), \
            math.cos(yaw / 2)
        self.odom.publish(msg)
        self.ticks += 1
        if self.ticks % 4 == 0:
            self.detections.publish(self.string(data=encode(self._seen(x, y, yaw, t))))

    def head_pitch(self):
        """The pitch of the last ``head`` gesture heard (0 before any)."""
        heads = [g for g in map(json.loads, list(self.heard["gesture"]))
                 if g.get("gesture") == "head"]
        return heads[-1]["pitch"] if heads else 0.0

    def _seen(self, x, y, yaw, t):
        low = self.head_pitch() <= LOOKING_DOWN

        def in_view(position):
            bearing = math.atan2(position[1] - y, position[0] - x) - yaw
            return (abs(math.atan2(math.sin(bearing), math.cos(bearing))) < math.radians(30)
                    and (position[2] >= LOW or low))
        return Detections(stamp=t, pose=(x, y, yaw),
                          objects=tuple(DetectedObject(n, c, p, (0.07, 0.07, 0.12), 0.35)
                                        for n, c, p in self.objects if in_view(p)),
                          people=tuple(q for q in self.people if in_view(q.position)))


@pytest.fixture(scope="module")
def ros():
    """An rclpy context of the test's own, its nodes spun on two threads."""
    import rclpy
    from rclpy.context import Context

    from taig_ros.runtime import SpinThread, configure_environment

    configure_environment()
    context = Context()
    rclpy.init(context=context)
    nodes = []

    def make(name, namespace="/pepper"):
        node = rclpy.create_node(name, namespace=namespace, context=context)
        nodes.append(node)
        spin.executor.add_node(node)
        return node

    spin = SpinThread([], context=context)
    yield make
    spin.stop()
    for node in nodes:
        node.destroy_node()
    context.try_shutdown()


@pytest.fixture()
def rig(ros, arena, house_map, planner, request):
    """A fake house and a world on a robot node, in a namespace of the test's own."""
    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld

    ns = f"/t{abs(hash(request.node.name)) % 10**8}/pepper"
    kwargs = getattr(request, "param", {})
    house = FakeHouse(ros("house", ns), **kwargs)
    world = RosGpsrWorld(ros("robot", ns), arena, house_map, planner=planner)
    assert world.wait_for_odometry(20.0)
    yield house, world
    world.close()


def _publisher_matched(publisher, subscribers=1, timeout=10.0):
    import time

    from taig_ros.transport.endpoints import wait_for_reader
    assert wait_for_reader(publisher, time.time() + timeout)


def test_go_to_drives_the_planned_path_into_the_room_and_stops(rig):
    house, world = rig
    assert world.current_room() == "corridor"
    assert world.go_to("kitchen", token=CancelToken())
    assert world.current_room() == "kitchen"
    house.wait_stopped()
    with house.lock:
        x, y, _ = house.pose
    assert 2.0 < x < 6.0 and 0.0 < y < 4.0
    assert len(world.trace) > 10


def test_go_to_a_place_the_map_does_not_know_is_refused_without_moving(rig):
    house, world = rig
    assert not world.knows("moon base")
    assert world.knows("Bed") and world.knows("living room") and world.knows("designated_start")
    assert not world.go_to("moon base", token=None)
    assert not house.moved.is_set()


def test_a_cancel_during_a_long_go_to_stops_the_base_with_a_zero_twist(rig):
    house, world = rig
    token = CancelToken()
    threading.Thread(target=lambda: house.moved.wait(20.0) and token.cancel(),
                     daemon=True).start()
    assert not world.go_to("bathroom", token=token)
    house.wait_stopped()
    with house.lock:
        x, _, _ = house.pose
    assert x < 10.0  # nowhere near the bathroom
    assert world.current_room() != "bathroom"


def test_without_odometry_a_move_gives_up_after_the_timeout(ros, arena, house_map, planner):
    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld

    world = RosGpsrWorld(ros("lonely", "/nohouse/pepper"), arena, house_map, planner=planner,
                         odom_timeout=0.2)
    try:
        assert not world.go_to("kitchen", token=CancelToken())
        assert world.scan(token=None).objects == ()
    finally:
        world.close()


@pytest.mark.parametrize("rig", [{
    "start": (4.0, 2.0, 0.0),
    "objects": (KITCHEN_COKE, LIVING_APPLE, ("pear", "fruits", (4.0, 3.6, 0.9)),
                ("sponge", "cleaning supplies", (3.0, 2.5, 0.2))),
    "people": (DetectedPerson("p1", "female", "sitting", None, "white", (5.2, 1.4, 1.0)),)}],
    indirect=True)
def test_scan_turns_once_per_head_pitch_and_unions_what_it_saw_in_its_room(rig):
    from sim_robots.tasks.gpsr.detector import HEAD_PITCHES

    house, world = rig
    with house.lock:
        yaw0 = house.pose[2]
    scan = world.scan(token=CancelToken())
    house.wait_stopped()
    with house.lock:
        turned = house.pose[2] - yaw0
    assert turned >= len(HEAD_PITCHES) * 2 * math.pi - 0.5
    _wait(lambda: len(house.heard["gesture"]) == len(HEAD_PITCHES) + 1)
    assert [json.loads(g) for g in house.heard["gesture"]] == [
        {"gesture": "head", "pitch": pitch} for pitch in (*HEAD_PITCHES, HEAD_PITCHES[0])]
    assert scan.room == "kitchen"
    # behind, ahead and to the side of the start heading: only a full turn sees all three; the
    # sponge on the floor only with the head down
    assert [o.name for o in scan.objects] == ["coke", "pear", "sponge"]  # apple: living room
    coke = scan.objects[0]
    assert coke.location == "counter" and coke.category == "drinks"
    assert scan.objects[1].location == "kitchen"  # on no furniture: the room
    (person,) = scan.people
    assert (person.gender, person.pose, person.key, person.location) == \
        ("female", "sitting", "p1", "sink")


def test_listen_sets_the_frameset_and_delivers_frames_from_then_on(rig):
    house, world = rig
    heard = []
    gpsr = Frame(frame="findobjcat", raw="find a coke", parameters={"object": "coke"})
    world.listen("gpsr", heard.append)
    _publisher_matched(house.frames)
    house.frames.publish(house.string(data=encode(gpsr)))
    _wait(lambda: heard and house.heard["frameset"])
    assert heard == [gpsr] and house.heard["frameset"] == ["gpsr"]

    world.listen("location", heard.append)  # the parser serves it too: its frame comes
    where = Frame(frame="location", raw="she is at the bed", parameters={"beacon": "bed"})
    house.frames.publish(house.string(data=encode(where)))
    _wait(lambda: len(heard) > 1)
    assert heard[1] == where
    assert house.heard["frameset"] == ["gpsr", "location"]


def test_say_buttons_and_gestures_go_out_on_their_topics(rig):
    house, world = rig
    for publisher in (world._speech, world._tablet, world._gesture):
        _publisher_matched(publisher)
    world.say("Hello")
    world.show_buttons(["Stop Subtask"])
    world.point_at((1.0, 2.0, 0.5))
    world.lower_arms()
    world.init_head()
    _publisher_matched(house.buttons)
    house.buttons.publish(house.string(data="Something else"))
    house.buttons.publish(house.string(data="Stop Subtask"))
    _wait(lambda: world.pressed_buttons())
    assert world.pressed_buttons() == {"Stop Subtask"}
    world.show_buttons([])
    assert world.pressed_buttons() == frozenset()
    _wait(lambda: len(house.heard["gesture"]) == 3 and len(house.heard["tablet"]) == 2)
    assert house.heard["speech"] == ["Hello"] and world.said == ["Hello"]
    assert [json.loads(t) for t in house.heard["tablet"]] == [["Stop Subtask"], []]
    assert [json.loads(g) for g in house.heard["gesture"]] == [
        {"gesture": "point", "target": [1.0, 2.0, 0.5]}, {"gesture": "rest"},
        {"gesture": "head_init"}]


def _wait(predicate, timeout=20.0):
    done = threading.Event()
    for _ in range(int(timeout / 0.02)):
        if predicate():
            return
        done.wait(0.02)
    raise AssertionError("condition not reached")


def test_the_memory_builds_its_world_on_the_host_node_and_hears_frames(ros):
    from sim_robots.tasks.gpsr.primitives import begin_frame_listen, frame_heard
    from sim_robots.tasks.gpsr.ros_memory import GpsrRosMemory
    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld
    from taig_core import SetupContext, TaigError

    memory = GpsrRosMemory()
    with pytest.raises(TaigError, match="needs a ROS node"):
        memory.setup(SetupContext())
    host, house = ros("server", "/mem/pepper"), FakeHouse(ros("house", "/mem/pepper"))
    before = len(list(host.subscriptions))
    memory = GpsrRosMemory()
    memory.setup(SetupContext(node=host))
    try:
        assert isinstance(memory.world, RosGpsrWorld) and memory.store.exists("findobjcat")
        assert host.get_parameter("arena").value == ""  # declared, the default arena used
        begin_frame_listen(memory, "yesno")
        assert not frame_heard(memory)
        _publisher_matched(house.frames)
        yes = Frame(frame="yes", raw="yes")
        house.frames.publish(house.string(data=encode(yes)))
        _wait(lambda: frame_heard(memory) and house.heard["frameset"])
        assert memory.frame == yes and house.heard["frameset"] == ["yesno"]
    finally:
        memory.shutdown()
    assert len(list(host.subscriptions)) == before and memory.world is None
