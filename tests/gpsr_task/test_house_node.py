"""The GPSR house simulator on ROS (``gpsr_sim``, sim side of issue 12): driven and read over
its topics by a probe node in the same process, in a context of its own.

Every wait is on a message (a condition with a generous timeout), never on a stopwatch.
"""
from __future__ import annotations

import contextlib
import json
import math
import threading

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

from taig_ros.testing.context import ros_context

pytest.importorskip("pybullet")
pytest.importorskip("rclpy")

from sim_robots.tasks.gpsr import topics  # noqa: E402
from sim_robots.tasks.gpsr.scenario import scenarios_dir  # noqa: E402
from taig_interfaces_py import Detections, HouseTruth, decode, names  # noqa: E402

WAIT = 30.0
"""Seconds any one wait may take on a busy machine."""


class Probe:
    """A probe node beside the house: publishers and lists of what arrived, and ``wait``."""

    def __init__(self, node) -> None:
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String

        self.node = node
        self.changed = threading.Condition()
        self.odom: list = []
        self.detections: list[Detections] = []
        self.truths: list[HouseTruth] = []
        self.heard: list[str] = []
        self.buttons: list[str] = []
        self.String, self.Twist = String, Twist
        qos = lambda e: e.qos.to_profile()  # noqa: E731
        self._pubs = {e.name: node.create_publisher(Twist if e is topics.CMD_VEL else String,
                                                    e.name, qos(e))
                      for e in (topics.CMD_VEL, topics.SPEECH, topics.TABLET_SHOW,
                                topics.TABLET_TOUCH, topics.GESTURE, names.SPEECH_FRAMESET,
                                topics.SPEECH_TEXT)}
        node.create_subscription(Odometry, topics.ODOM.name, lambda m: self._keep(self.odom, m),
                                 qos(topics.ODOM))
        node.create_subscription(String, topics.DETECTIONS.name, lambda m: self._keep(
            self.detections, decode(m.data, Detections)), qos(topics.DETECTIONS))
        node.create_subscription(String, topics.SPEECH_TEXT.name,
                                 lambda m: self._keep(self.heard, m.data), qos(topics.SPEECH_TEXT))
        node.create_subscription(String, topics.TABLET_BUTTONS.name,
                                 lambda m: self._keep(self.buttons, m.data),
                                 qos(topics.TABLET_BUTTONS))

    def watch_truth(self) -> None:
        """Subscribe to the latched truth (late, on purpose)."""
        self.node.create_subscription(self.String, topics.HOUSE_TRUTH.name, lambda m: self._keep(
            self.truths, decode(m.data, HouseTruth)), topics.HOUSE_TRUTH.qos.to_profile())

    def _keep(self, into: list, value) -> None:
        with self.changed:
            into.append(value)
            self.changed.notify_all()

    def wait(self, predicate, what: str, timeout: float = WAIT):
        """``predicate()``'s first truthy value. It is checked whenever a message arrives;
        odometry comes every tick, so a predicate over the house's own state is checked often
        too."""
        with self.changed:
            value = self.changed.wait_for(predicate, timeout)
        assert value, f"timed out waiting for {what}"
        return value

    def send(self, endpoint, data) -> None:
        self._pubs[endpoint.name].publish(self.String(data=data))

    def twist(self, vx: float = 0.0, vy: float = 0.0, wz: float = 0.0) -> None:
        msg = self.Twist()
        msg.linear.x, msg.linear.y, msg.angular.z = vx, vy, wz
        self._pubs[topics.CMD_VEL.name].publish(msg)

    def wait_matched(self, endpoint) -> None:
        """Until the house's subscription to ``endpoint`` matched our publisher."""
        pub = self._pubs[endpoint.name]
        with self.changed:
            assert self.changed.wait_for(lambda: pub.get_subscription_count() > 0, WAIT), \
                f"the house never subscribed to {endpoint.name}"


@pytest.fixture(scope="module")
def house(tmp_path_factory):
    """The house of episode_1 (Mary scripted never to answer) at 4x real time, its people
    node, and a probe, all in /pepper."""
    import rclpy
    from rclpy.parameter import Parameter

    from sim_robots.tasks.gpsr.sim_node.node import HouseSimNode
    from taig_ros.runtime import SpinThread

    stack = contextlib.ExitStack()  # the tests' one context rule (taig_ros.testing.context)
    context = stack.enter_context(ros_context())
    scenario = tmp_path_factory.mktemp("scenario") / "silent_mary.yaml"
    scenario.write_text((scenarios_dir() / "episode_1.yaml").read_text(encoding="utf-8").replace(
        "location: bed}", "location: bed, answers: false}"), encoding="utf-8")
    node = rclpy.create_node("gpsr_sim", namespace="/pepper", context=context,
                             parameter_overrides=[
                                 Parameter("scenario", value=str(scenario)),
                                 Parameter("time_scale", value=4.0),
                                 Parameter("snapshot_dir",
                                           value=str(tmp_path_factory.mktemp("snap")))])
    sim = HouseSimNode(node)
    probe_node = rclpy.create_node("probe", namespace="/pepper", context=context)
    probe = Probe(probe_node)
    spin = SpinThread([node, probe_node], context=context)
    try:
        yield sim, probe
    finally:
        spin.stop()
        sim.close()
        probe_node.destroy_node()
        node.destroy_node()
        stack.close()


def _x(odom) -> float:
    return odom.pose.pose.position.x


def test_cmd_vel_drives_the_base_and_odometry_follows_in_sim_time(house):
    sim, probe = house
    probe.wait_matched(topics.CMD_VEL)
    n = len(probe.odom)
    sim.place_robot(1.0, 1.0, 0.0)
    first = probe.wait(lambda: next((m for m in probe.odom[n:] if abs(_x(m) - 1.0) < 0.01),
                                    None), "odometry at the new pose")
    start = _x(first)
    # keep sending (the base stops 0.5 sim-s after the last twist) until it moved 0.3 m
    moved = None
    while moved is None:
        probe.twist(vx=0.3)
        with probe.changed:
            probe.changed.wait_for(lambda: _x(probe.odom[-1]) > start + 0.3, 0.05)
            moved = probe.odom[-1] if _x(probe.odom[-1]) > start + 0.3 else None
        assert len(probe.odom) < 20000, "the base never moved 0.3 m"
    assert moved.header.frame_id == topics.MAP_FRAME
    assert any(m.twist.twist.linear.x == pytest.approx(0.3) for m in probe.odom[n:])
    stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in probe.odom[-20:]]
    assert stamps == sorted(stamps) and stamps[-1] <= sim.sim_time + 1e-6
    # quiet: the base stops on its own, and a stopped base reports no twist
    n = len(probe.odom)
    stopped = probe.wait(lambda: next((m for m in probe.odom[n:]
                                       if m.twist.twist.linear.x == 0.0), None), "the base to stop")
    assert _x(stopped) > start + 0.3


def test_the_sim_time_is_on_clock_for_a_node_that_uses_sim_time(house):
    """``/clock`` carries the sim time: a node run with ``use_sim_time`` reads it, not the wall
    clock, and it moves on with the simulation."""
    import time

    import rclpy
    from rclpy.clock import ClockType
    from rclpy.parameter import Parameter

    from taig_ros.runtime import SpinThread

    sim, probe = house
    context = probe.node.context
    reader = rclpy.create_node("sim_time_reader", namespace="/pepper", context=context,
                               parameter_overrides=[Parameter("use_sim_time", value=True)])
    spin = SpinThread([reader], context=context)
    try:
        clock = reader.get_clock()
        assert clock.clock_type == ClockType.ROS_TIME

        def now_after(earlier: float) -> float:
            deadline = time.monotonic() + WAIT
            while time.monotonic() < deadline:
                now = clock.now().nanoseconds * 1e-9
                if now > earlier:
                    return now
                time.sleep(0.01)
            raise AssertionError(f"the ROS clock never passed {earlier} s")

        first = now_after(0.0)
        with sim.lock:
            assert first <= sim.sim_time + 1e-6  # the sim's time, never ahead of it
        assert first < time.time() - 1e6  # not the wall clock (seconds since 1970)
        assert now_after(first) > first
    finally:
        spin.stop()
        reader.destroy_node()


def _facing(sim, x: float, y: float, target) -> float:
    return math.atan2(target[1] - y, target[0] - x)


def _seen(probe, after: int, pose, obj: str, since: float = -math.inf):
    """The first detection frame taken at ``pose`` after frame ``after`` and stamped later than
    ``since`` (sim time), and whether ``obj`` is in it."""
    def frame():
        return next((d for d in probe.detections[after:] if d.stamp > since
                     and all(abs(a - b) < 1e-6 for a, b in zip(d.pose, pose))), None)
    found = probe.wait(frame, f"a detection frame at {pose}")
    return obj in {o.name for o in found.objects}, found


def test_detections_see_a_faced_object_and_not_through_a_wall(house):
    sim, probe = house
    apple = sim.house.position(sim.house.body_of("object", "apple"))  # on the dining table
    # as far from it in the dining room as behind the wall it shares with the bedroom
    views = {"facing": (6.1, 2.0), "behind the bedroom wall": (8.0, 4.4)}
    assert abs(math.dist(views["facing"], apple[:2])
               - math.dist(views["behind the bedroom wall"], apple[:2])) < 0.1
    results = {}
    for what, (x, y) in views.items():
        pose = (x, y, _facing(sim, x, y, apple))
        n = len(probe.detections)
        sim.place_robot(*pose)
        results[what] = _seen(probe, n, pose, "apple")
    seen, frame = results["facing"]
    assert seen, f"the apple was not detected facing it: {frame}"
    apple_seen = next(o for o in frame.objects if o.name == "apple")
    assert apple_seen.category and math.dist(apple_seen.position, apple) < 0.15
    assert apple_seen.size == sim.house.map.objects["apple"].size
    seen, frame = results["behind the bedroom wall"]
    assert not seen, f"the apple was detected through a wall: {frame}"


def test_a_shown_button_is_pressed_and_another_refused(house):
    sim, probe = house
    probe.wait_matched(topics.TABLET_SHOW)
    probe.wait_matched(topics.TABLET_TOUCH)
    refused = sim.rejections.count(topics.TABLET_TOUCH.name)
    probe.send(topics.TABLET_SHOW, json.dumps(["Stop Subtask"]))
    with probe.changed:
        assert probe.changed.wait_for(lambda: sim.shown == ("Stop Subtask",), WAIT)
    probe.send(topics.TABLET_TOUCH, "Continue")
    probe.send(topics.TABLET_TOUCH, "Stop Subtask")
    probe.wait(lambda: "Stop Subtask" in probe.buttons, "the pressed button")
    assert "Continue" not in probe.buttons
    with probe.changed:
        assert probe.changed.wait_for(
            lambda: sim.rejections.count(topics.TABLET_TOUCH.name) > refused, WAIT)


def test_the_addressed_person_answers_their_name_and_follows_after_yes(house):
    sim, probe = house
    people = sim.people
    probe.wait_matched(topics.SPEECH)
    probe.wait_matched(names.SPEECH_FRAMESET)
    sim.place_robot(4.0, 5.6, math.pi / 2)  # living room, facing Robin on the couch
    couch = sim.house.position(sim.house.body_of("person", "Robin"))[:2]
    n = len(probe.heard)
    probe.send(names.SPEECH_FRAMESET, "names")
    probe.send(topics.SPEECH, "Hello human, what is your name?")
    probe.wait(lambda: probe.heard[n:], "an answer")
    assert probe.heard[n:] == ["my name is Robin"]
    # "would you follow me?" said before listening: still one answer
    probe.send(topics.SPEECH, "Would you follow me? Please answer yes or no.")
    probe.send(names.SPEECH_FRAMESET, "yesno")
    probe.wait(lambda: probe.heard[n + 1:], "a yes")
    assert probe.heard[n + 1:] == ["yes"]
    with probe.changed:
        assert probe.changed.wait_for(lambda: "Robin" in sim.followers, WAIT)
    probe.watch_truth()
    probe.wait(lambda: any(p.name == "Robin" and p.following for t in probe.truths
                           for p in t.people), "the truth to show Robin following")
    # led to the bedroom, she stays there once the robot speaks again
    sim.place_robot(8.0, 6.0, 0.0)
    led = probe.wait(lambda: next((t for t in probe.truths if any(
        p.name == "Robin" and p.room == "bedroom" and p.following for p in t.people)), None),
        "Robin following into the bedroom")
    probe.send(topics.SPEECH, "We have reached our destination.")
    last = probe.wait(lambda: next((t for t in probe.truths if t.seq > led.seq and any(
        p.name == "Robin" and not p.following for p in t.people)), None), "Robin released")
    robin = next(p for p in last.people if p.name == "Robin")
    assert robin.room == "bedroom" and "Robin" not in sim.followers
    assert people.answered[-2:] == [("Robin", "my name is Robin"), ("Robin", "yes")]
    with sim.lock:  # back to the couch for the other tests
        sim.house.move_body(sim.house.body_of("person", "Robin"), couch)


def _ask(probe, frameset: str, question: str) -> None:
    probe.send(names.SPEECH_FRAMESET, frameset)
    probe.send(topics.SPEECH, question)


def test_an_unhelpful_person_says_no_and_a_silent_one_nothing(house):
    sim, probe = house
    people = sim.people
    probe.wait_matched(topics.SPEECH)
    probe.wait_matched(names.SPEECH_FRAMESET)
    sim.place_robot(9.0, 3.6, -math.pi / 2)  # dining room, facing John at the table
    n = len(probe.heard)
    _ask(probe, "yesno", "Would you follow me? Please answer yes or no.")
    probe.wait(lambda: probe.heard[n:], "John's answer")
    assert probe.heard[n:] == ["no"] and "John" not in sim.followers
    sim.place_robot(9.6, 5.9, math.pi / 2)  # bedroom, at Mary's bed
    silent = len(people.unanswered)
    _ask(probe, "names", "Hello human, what is your name?")
    probe.wait(lambda: people.unanswered[silent:], "Mary's silence")
    assert people.unanswered[silent:] == [("Mary", "names")]
    sim.place_robot(1.0, 1.0, 0.0)  # the start: nobody near
    _ask(probe, "names", "Hello human, what is your name?")
    probe.wait(lambda: people.unanswered[silent + 1:], "nobody's answer")
    assert people.unanswered[silent + 1:] == [(None, "names")]
    assert probe.heard[n:] == ["no"]


def test_malformed_messages_are_refused_and_the_house_goes_on(house):
    sim, probe = house
    bad = {
        topics.TABLET_SHOW: ["not json", json.dumps({"labels": ["a"]}), json.dumps([1, 2]),
                             json.dumps([""])],
        topics.GESTURE: ["{", json.dumps({"gesture": "dance"}), json.dumps({"gesture": "point"}),
                         json.dumps({"gesture": "point", "target": [1, "x", 2]}),
                         json.dumps({"gesture": "rest", "target": [1, 2, 3]}), json.dumps([])],
        topics.TABLET_TOUCH: ["no such button"],
    }
    for endpoint, messages in bad.items():
        probe.wait_matched(endpoint)
        topic, goal = endpoint.name, sim.rejections.count(endpoint.name) + len(messages)
        for text in messages:
            probe.send(endpoint, text)
        with probe.changed:
            assert probe.changed.wait_for(
                lambda t=topic, g=goal: sim.rejections.count(t) == g, WAIT), \
                f"{topic}: {sim.rejections.count(topic)} refused, {goal} expected"
    probe.twist(vx=float("nan"))
    with probe.changed:
        assert probe.changed.wait_for(lambda: sim.rejections.count(topics.CMD_VEL.name), WAIT)
    # still alive: a good gesture is played, odometry goes on
    probe.send(topics.GESTURE, json.dumps({"gesture": "point", "target": [3.0, 1.0, 0.9]}))
    with probe.changed:
        assert probe.changed.wait_for(lambda: sim.gestures.playing, WAIT)
    n = len(probe.odom)
    probe.wait(lambda: len(probe.odom) > n + 5, "more odometry")


def test_snapshot_writes_the_map_and_camera_pictures(house):
    from PIL import Image
    from std_srvs.srv import Trigger

    sim, probe = house
    client = probe.node.create_client(Trigger, topics.SNAPSHOT.name)
    assert client.wait_for_service(timeout_sec=WAIT)
    done = threading.Event()
    future = client.call_async(Trigger.Request())
    future.add_done_callback(lambda _: done.set())
    assert done.wait(WAIT)
    answer = future.result()
    assert answer.success, answer.message
    paths = answer.message.split()
    assert [p.rsplit("/", 1)[-1] for p in paths] == ["gpsr_map.png", "gpsr_camera.png"]
    camera = Image.open(paths[1])
    assert camera.size == (4 * sim.detector.camera.width, sim.detector.camera.height)
    assert Image.open(paths[0]).size[0] > 300


def test_the_camera_is_rendered_only_while_someone_watches(house):
    from sensor_msgs.msg import CameraInfo, Image

    sim, probe = house
    images: list = []
    infos: list = []
    qos = topics.CAMERA_IMAGE.qos.to_profile()
    image_sub = probe.node.create_subscription(Image, topics.CAMERA_IMAGE.name,
                                               lambda m: probe._keep(images, m), qos)
    info_sub = probe.node.create_subscription(CameraInfo, topics.CAMERA_INFO.name,
                                              lambda m: probe._keep(infos, m), qos)
    image = probe.wait(lambda: images[-1] if images else None, "a camera image")
    info = probe.wait(lambda: infos[-1] if infos else None, "its camera info")
    camera = sim.detector.camera
    assert (image.width, image.height, image.encoding) == (camera.width, camera.height, "rgb8")
    assert len(image.data) == image.step * image.height == camera.width * camera.height * 3
    assert info.k[0] == pytest.approx(camera.fy) and info.width == camera.width
    probe.node.destroy_subscription(image_sub)
    probe.node.destroy_subscription(info_sub)
    with probe.changed:
        assert probe.changed.wait_for(lambda: sim.image_pub.get_subscription_count() == 0
                                      and sim.info_pub.get_subscription_count() == 0, WAIT)
    # Frames are rendered on the physics thread after its tick: once the sim clock has moved
    # on two ticks, a frame that was under way when the last reader left has been counted.
    def sim_time() -> float:
        with sim.lock:
            return sim.sim_time

    left = sim_time()
    probe.wait(lambda: sim_time() >= left + 2 * sim.dt - 1e-9, "two ticks after the last reader")
    renders, since = sim.frames, sim_time()
    period = 1.0 / sim.params.camera_rate
    probe.wait(lambda: sim_time() >= since + 3 * period, "three camera periods of sim time")
    assert sim.frames == renders, "the camera was rendered with nobody watching"


def test_point_raises_the_arm_towards_the_target_and_rest_lowers_it(house):
    sim, probe = house
    probe.wait_matched(topics.GESTURE)
    sim.place_robot(1.0, 1.0, 0.0)
    rest = sim.config.joints["RShoulderPitch"]
    target = [3.0, 1.0, 1.2]  # ahead, at shoulder height
    probe.send(topics.GESTURE, json.dumps({"gesture": "point", "target": target}))
    with probe.changed:
        assert probe.changed.wait_for(
            lambda: sim.robot.targets["RShoulderPitch"] < rest - 0.5 and not sim.gestures.playing,
            WAIT), "the arm was not raised"
    with sim.lock:  # near horizontal: the target is at about shoulder height
        assert abs(sim.robot.targets["RShoulderPitch"]) < 0.3
    probe.send(topics.GESTURE, json.dumps({"gesture": "rest"}))
    with probe.changed:
        assert probe.changed.wait_for(
            lambda: sim.robot.targets["RShoulderPitch"] == pytest.approx(rest)
            and not sim.gestures.playing, WAIT), "the arm was not lowered"


def test_a_helper_carries_the_named_object_and_hands_it_over_when_asked(house):
    """James, at the kitchen counter, agrees to take the bowl from the sink; he follows the
    robot with it to Robin at the couch and gives it to her when the robot asks her to take it
    from him."""
    from sim_robots.tasks.gpsr.truth_wire import referee_truth

    sim, probe = house
    probe.wait_matched(topics.SPEECH)
    probe.wait_matched(names.SPEECH_FRAMESET)
    probe.watch_truth()
    sim.place_robot(4.6, 1.6, -math.pi / 2)  # kitchen, between the counter and the sink
    n = len(probe.heard)
    probe.send(topics.SPEECH, "I need the bowl at the couch.")
    _ask(probe, "yesno", "Could you carry it for me? Please answer yes or no.")
    probe.wait(lambda: probe.heard[n:], "James's answer")
    assert probe.heard[n:] == ["yes"] and sim.held == {"bowl": "James"}
    held = probe.wait(lambda: next((t for t in probe.truths if t.held == {"bowl": "James"}),
                                   None), "the truth to show James holding the bowl")
    bowl = next(o for o in held.objects if o.name == "bowl")
    assert bowl.placement is None and bowl.room is None
    assert referee_truth(held, sim.house.arena).held == {"bowl": ("James", "kitchen")}
    with sim.lock:  # frames taken from now on: the bowl is in James's hands, not detected
        taken = sim.sim_time

    def three_later():
        later = [d for d in probe.detections if d.stamp > taken]
        return later if len(later) >= 3 else None

    frames = probe.wait(three_later, "three detection frames after that")
    assert not any(o.name == "bowl" for d in frames for o in d.objects)
    sim.place_robot(4.0, 5.6, math.pi / 2)  # living room, facing Robin on the couch
    probe.send(topics.SPEECH, "Hello Robin, I have brought you the bowl.")
    with probe.changed:
        assert probe.changed.wait_for(lambda: "James" not in sim.followers, WAIT)
    assert sim.held == {"bowl": "James"}  # not given before the robot asks
    probe.send(topics.SPEECH, "Please take it from my helper.")
    given = probe.wait(lambda: next((t for t in probe.truths if t.held == {"bowl": "Robin"}),
                                    None), "Robin holding the bowl")
    assert referee_truth(given, sim.house.arena).held == {"bowl": ("Robin", "living room")}


def test_the_operator_at_the_start_hands_over_their_object_and_goes_back(house):
    from sim_robots.tasks.gpsr.fake_world import OPERATOR, OPERATOR_OBJECT

    sim, probe = house
    for endpoint in (topics.SPEECH, names.SPEECH_FRAMESET, topics.SPEECH_TEXT):
        probe.wait_matched(endpoint)
    probe.watch_truth()
    sim.place_robot(*sim.house.map.start_pose)
    answered = len(sim.people.answered)
    _ask(probe, "yesno", "Would you give me your object? Please answer yes or no.")
    probe.send(topics.SPEECH_TEXT, "yes")  # the operator (the episode runner) answers
    with probe.changed:
        assert probe.changed.wait_for(lambda: sim.held.get(OPERATOR_OBJECT) == OPERATOR, WAIT)
    assert OPERATOR in sim.followers and len(sim.people.answered) == answered
    sim.place_robot(9.3, 5.3, -math.pi / 2)  # bedroom, at the desk
    probe.wait(lambda: any(t.operator_room == "bedroom" for t in probe.truths),
               "the operator following into the bedroom")
    probe.send(topics.SPEECH, "Here is the desk.")
    with probe.changed:
        assert probe.changed.wait_for(lambda: OPERATOR not in sim.followers, WAIT)
    sim.place_robot(9.3, 6.2, math.pi / 2)  # the robot moves on: the object stays on the desk
    put = probe.wait(lambda: next((t for t in probe.truths if t.operator_object == "desk"),
                                  None), "the operator's object on the desk")
    assert OPERATOR_OBJECT not in put.held and put.operator_room == "bedroom"
    sim.place_robot(*sim.house.map.start_pose)
    probe.send(names.SPEECH_FRAMESET, "gpsr")  # "please give me a task": the operator is back
    back = probe.wait(lambda: next((t for t in probe.truths if t.seq > put.seq
                                    and t.operator_room is None), None), "the operator back")
    assert back.operator_object == "desk"


def test_the_base_stops_at_a_wall_and_can_drive_away(house):
    from sim_robots.tasks.gpsr.sim_node.base import BASE_RADIUS

    sim, probe = house
    probe.wait_matched(topics.CMD_VEL)
    n = len(probe.odom)
    sim.place_robot(1.5, 3.0, 0.0)  # corridor, facing the kitchen wall (x = 2) between doors
    probe.wait(lambda: any(abs(_x(m) - 1.5) < 0.05 for m in probe.odom[n:]), "the new pose")
    blocked = None
    while blocked is None:  # keep driving at the wall until the base refuses
        probe.twist(vx=0.4)
        n = len(probe.odom)
        probe.wait(lambda n=n: len(probe.odom) > n, "odometry")
        last = probe.odom[-1]
        if _x(last) > 1.6 and last.twist.twist.linear.x == 0.0:
            blocked = last
        assert len(probe.odom) < 20000, "the base never stopped at the wall"
    assert 2.0 - _x(blocked) >= BASE_RADIUS - 1e-6
    start = _x(blocked)
    while _x(probe.odom[-1]) > start - 0.2:  # backing off is allowed
        probe.twist(vx=-0.4)
        n = len(probe.odom)
        probe.wait(lambda n=n: len(probe.odom) > n, "odometry")
        assert len(probe.odom) < 40000, "the base could not drive away from the wall"


def test_head_pitch_command_moves_the_camera_and_the_detections_follow_it(house):
    """A teddy bear on the nightstand beside the robot is under the camera's default view; after
    ``{"gesture": "head", "pitch": -0.7}`` the detector sees it, and ``head_init`` looks ahead
    again. A pitch out of range is refused."""
    from sim_robots.tasks.gpsr.detector import DEFAULT_CAMERA, HEAD_PITCHES
    from sim_robots.tasks.gpsr.navigation import Planner

    sim, probe = house
    probe.wait_matched(topics.GESTURE)
    with sim.lock:
        before = sim.house.where_is("teddy bear")
        sim.house.put_on("teddy bear", "nightstand")
        planner = Planner(sim.house.map)
        x, y = planner.stand_off(planner.path_to(sim.house.map.start_pose[:2], "nightstand"),
                                 "nightstand")[-1]
        target = sim.house.position(sim.house.body_of("object", "teddy bear"))
    try:
        pose = (x, y, _facing(sim, x, y, target))
        n = len(probe.detections)
        sim.place_robot(*pose)
        seen, frame = _seen(probe, n, pose, "teddy bear")
        assert not seen, f"the bear was seen at the default pitch: {frame}"
        down = min(HEAD_PITCHES)
        probe.send(topics.GESTURE, json.dumps({"gesture": "head", "pitch": down}))
        probe.wait(lambda: sim.head_pitch == down, "the head to pitch down")
        probe.wait(lambda: sim.robot.targets.get("HeadPitch", 0.0) > 0.0,
                   "the HeadPitch joint to look down")
        # a frame computed at the old pitch may still be on its way: only a later sim time is
        # surely taken looking down
        with sim.lock:
            pitched_at = sim.sim_time
        seen, frame = _seen(probe, len(probe.detections), pose, "teddy bear", pitched_at)
        assert seen, f"the bear was not seen looking down: {frame}"
        refused = sim.rejections.count(topics.GESTURE.name)
        for bad in ({"gesture": "head"}, {"gesture": "head", "pitch": 3.0},
                    {"gesture": "head", "pitch": True}, {"gesture": "head", "pitch": -0.2,
                                                         "target": [1, 2, 3]}):
            probe.send(topics.GESTURE, json.dumps(bad))
        probe.wait(lambda: sim.rejections.count(topics.GESTURE.name) == refused + 4,
                   "four bad head commands refused")
        assert sim.head_pitch == down
        probe.send(topics.GESTURE, json.dumps({"gesture": "head_init"}))
        probe.wait(lambda: sim.head_pitch == DEFAULT_CAMERA.pitch_rad, "the head to look ahead")
    finally:
        with sim.lock:
            if before is not None:
                sim.house.put_on("teddy bear", before)


@pytest.mark.parametrize("place", ["bookcase", "tv stand", "nightstand", "cabinet", "side table",
                                   "couch"])
def test_the_placement_at_hand_is_the_one_the_robot_went_to(house, place):
    """Where ``go_to`` stops the robot (short of a beacon's spot, facing it), what carriers
    leave goes on that placement — at the bookcase, not on the nearer tv stand's edge."""
    from sim_robots.tasks.gpsr.navigation import Planner

    sim, _ = house
    planner = Planner(sim.house.map)
    path = planner.stand_off(planner.path_to(sim.house.map.start_pose[:2], place), place)
    (ax, ay), (bx, by) = path[-2], path[-1]
    sim.place_robot(bx, by, math.atan2(by - ay, bx - ax))
    with sim.lock:
        assert sim.placement_here() == place
