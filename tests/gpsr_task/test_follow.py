"""Follow a person: our follow graph (config/gpsr/graphs/follow.listing, the thesis prints no
listing) served in process — on the fake house, and in the PyBullet house judged by the
referee — and over ROS against the house simulator, whose person walks ahead when asked and
whom the robot tracks with its camera."""
from __future__ import annotations

import contextlib
import io
import json
import math
import threading

import pytest
import yaml

from sim_robots.tasks.gpsr.fake_world import FakePerson, FakeWorld
from sim_robots.tasks.gpsr.library import GpsrLibrary, gpsr_memory, gpsr_titles
from sim_robots.tasks.gpsr.primitives import FOLLOW_DISTANCE, follow_person, person_followed
from sim_robots.tasks.gpsr.store import gpsr_store, task_graphs_dir, thesis_graphs_dir
from sim_robots.tasks.gpsr.world_api import SeenPerson
from taig_core import Executor, Outcome

COMMAND = "follow James from the counter to the bedroom"
"""James stands at the counter in episode_1; the bedroom is two rooms away."""


def _serve(arena, parser, world, command):
    store = gpsr_store()
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = parser.parse(command)
    result = Executor(GpsrLibrary(), memory, store, poll_period=0.005).run(store.load("follow"))
    assert result.outcome is Outcome.COMPLETED, result.error
    return memory


def test_the_follow_graph_is_ours_beside_the_listings(store):
    assert store.exists("follow")
    assert not (thesis_graphs_dir() / "follow.listing").exists()
    manifest = yaml.safe_load((task_graphs_dir() / "MANIFEST.yaml").read_text(encoding="utf-8"))
    (entry,) = [e for e in manifest["listings"] if e["file"] == "follow.listing"]
    assert entry["origin"] == "ours"
    assert set(entry["ours"]) == {"follow_person", "look_for_companion", "person_followed"}
    graph = store.load("follow")
    assert {n.pid for n in graph.nodes if n.pid} == set(entry["primitives"])
    assert graph.halt_condition is not None  # Stop Subtask, as every subtask graph
    assert gpsr_titles()["follow"].startswith("to follow a Person")


def test_follow_in_process_the_person_leads_and_the_robot_reports(arena, parser):
    world = FakeWorld(arena, parser, people=[FakePerson("Robert", "male", "bed")])
    memory = _serve(arena, parser, world, "follow robert from the bed to the corridor")
    assert memory.followed is True
    assert world.people[0].location == "corridor"
    assert world.path == ["bed", "corridor", "designated_start"]
    assert "Would you please walk ahead of me, Robert, from the bed to the corridor? I will " \
        "follow you. Please answer yes or no." in world.said
    assert world.said[-1] == "I have followed Robert from the bed to the corridor. The task " \
        "is done."


def test_a_person_who_says_no_is_not_followed(arena, parser):
    world = FakeWorld(arena, parser, people=[FakePerson("Robert", "male", "bed",
                                                        helpful=False)])
    _serve(arena, parser, world, "follow robert from the bed to the corridor")
    assert world.people[0].location == "bed"
    assert world.said[-1] == "I have found Robert at the bed who did not want me to follow " \
        "them to the corridor. The task is done."


def test_nobody_at_the_beacon_is_said(arena, parser):
    world = FakeWorld(arena, parser, people=[FakePerson("Robert", "male", "couch")])
    _serve(arena, parser, world, "follow robert from the bed to the corridor")
    assert world.said[-1] == "I did not find the person you told me to follow. The task is done."


def test_follow_person_notes_a_person_who_stopped_short_of_the_destination(arena, parser):
    world = FakeWorld(arena, parser, place="bed", people=[FakePerson("Robert", "male", "bed")])
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse("follow robert from the bed to the corridor")
    from sim_robots.tasks.gpsr.primitives import find_any_person, queue_subtask_statement
    queue_subtask_statement(memory)
    memory.subtask.next_destination, memory.place = 1, "bed"  # at the beacon already
    find_any_person(memory)
    follow_person(memory)  # he never agreed to lead: he stands where he is
    assert not person_followed(memory)
    assert memory.say_args == ["Robert", "bed", "bed"]


def test_the_fake_world_tracks_only_a_person_in_sight():
    from sim_robots.tasks.gpsr.language.arena import load_arena
    arena = load_arena(None)
    world = FakeWorld(arena, place="bed", people=[FakePerson("Robert", "male", "couch")])
    seen = SeenPerson("male", "standing", None, "blue", (0, 0, 0), "couch", key="Robert")
    assert world.track_person(seen, FOLLOW_DISTANCE, token=None) is None  # another room


def test_follow_in_the_pybullet_house_is_judged_a_success(arena):
    from sim_robots.tasks.gpsr.episode import run_commands
    from sim_robots.tasks.gpsr.house_map import load_house_map
    from sim_robots.tasks.gpsr.scenario import load_scenario
    result = run_commands(arena, load_house_map(arena, None),
                          load_scenario(arena, "episode_1"), [COMMAND])
    (served,) = result.commands
    assert (served.subtask_graph, served.outcome) == ("follow", "done")
    assert served.verdict.scored and served.verdict.success, served.verdict.why
    assert "in the bedroom (goal: the bedroom)" in served.verdict.why


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(280)
def test_follow_over_ros_tracks_the_walking_person_to_the_destination(tmp_path):
    from sim_robots.tasks.gpsr import cli
    commands = tmp_path / "commands.txt"
    commands.write_text(COMMAND + "\n", encoding="utf-8")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = cli.main(["run", "--ros", "--scenario", "episode_1", "--commands",
                           str(commands), "--stuck-after", "8", "--time-scale", "6",
                           "--out", str(tmp_path)])
    assert status == 0
    (result,) = [json.loads(line) for line in printed.getvalue().splitlines()]
    assert (result["subtask_graph"], result["outcome"]) == ("follow", "done"), result
    assert result["score"]["scored"] and result["score"]["success"], result["score"]
    assert result["said"][-1] == "I have followed James from the counter to the bedroom. " \
        "The task is done."
    logs = "".join(p.read_text(encoding="utf-8") for p in (tmp_path / "logs").glob("*.log"))
    assert "James walks to bedroom" in logs and "followed a person" in logs


# --- the person-following primitive over ROS, against a tiny in-test house --------------------
class WalkingHouse:
    """Odometry from ``cmd_vel`` (a kinematic base, 20 Hz of sim time at five times real time)
    and a camera that sees, within 30 degrees of the heading, a man in blue who walks up the
    corridor after ``delay`` s and a woman in red standing near his path's end."""

    STEP, WALL = 0.05, 0.01

    def __init__(self, node, start=(1.0, 1.0, math.pi / 2), path=((1.0, 2.0), (1.0, 6.0)),
                 delay=1.0, speed=0.4):
        from geometry_msgs.msg import Twist
        from nav_msgs.msg import Odometry
        from std_msgs.msg import String

        from sim_robots.tasks.gpsr import topics
        self.pose, self.t, self.twist, self.twist_at = list(start), 0.0, (0.0, 0.0), -1.0
        self.path, self.delay, self.speed = path, delay, speed
        self.lock = threading.Lock()
        self._odom, self._string = Odometry, String
        qos = lambda ep: ep.qos.to_profile()  # noqa: E731
        node.create_subscription(Twist, topics.CMD_VEL.name, self._on_twist, qos(topics.CMD_VEL))
        self.odom = node.create_publisher(Odometry, topics.ODOM.name, qos(topics.ODOM))
        self.detections = node.create_publisher(String, topics.DETECTIONS.name,
                                                qos(topics.DETECTIONS))
        self.ticks = 0
        node.create_timer(self.WALL, self._tick)

    def _on_twist(self, msg):
        with self.lock:
            self.twist, self.twist_at = (msg.linear.x, msg.angular.z), self.t

    def walker(self, t):
        """Where the man is at sim time ``t``."""
        (x0, y0), (x1, y1) = self.path
        length = math.dist((x0, y0), (x1, y1))
        d = min(length, max(0.0, (t - self.delay) * self.speed))
        return (x0 + (x1 - x0) * d / length, y0 + (y1 - y0) * d / length, 0.9)

    def _tick(self):
        from taig_interfaces_py import DetectedPerson, Detections, encode
        with self.lock:
            self.t += self.STEP
            v, w = self.twist if self.t - self.twist_at <= 0.5 else (0.0, 0.0)
            x, y, yaw = self.pose
            self.pose = [x + v * math.cos(yaw) * self.STEP, y + v * math.sin(yaw) * self.STEP,
                         yaw + w * self.STEP]
            (x, y, yaw), t = self.pose, self.t
        msg = self._odom()
        msg.header.stamp.sec, msg.header.stamp.nanosec = int(t), int((t % 1) * 1e9)
        msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
        msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(yaw / 2), \
            math.cos(yaw / 2)
        self.odom.publish(msg)
        self.ticks += 1
        if self.ticks % 4:
            return
        people = (DetectedPerson("man", "male", "standing", None, "blue", self.walker(t)),
                  DetectedPerson("woman", "female", "standing", None, "red", (1.5, 6.6, 0.9)))

        def in_view(q):
            bearing = math.atan2(q.position[1] - y, q.position[0] - x) - yaw
            return abs(math.atan2(math.sin(bearing), math.cos(bearing))) < math.radians(30)
        self.detections.publish(self._string(data=encode(Detections(
            stamp=t, pose=(x, y, yaw), people=tuple(q for q in people if in_view(q))))))


@pytest.mark.ros
@pytest.mark.timeout(120)
def test_track_person_follows_the_walking_man_at_a_distance_not_the_woman(arena, house_map,
                                                                          planner):
    import rclpy
    from rclpy.context import Context

    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld
    from taig_ros.runtime import SpinThread, configure_environment

    configure_environment()
    context = Context()
    rclpy.init(context=context)
    ns = "/follow_test/pepper"
    house_node = rclpy.create_node("house", namespace=ns, context=context)
    robot_node = rclpy.create_node("robot", namespace=ns, context=context)
    spin = SpinThread([house_node, robot_node], context=context)
    try:
        house = WalkingHouse(house_node)
        world = RosGpsrWorld(robot_node, arena, house_map, planner=planner)
        assert world.wait_for_odometry(20.0)
        start = SeenPerson("male", "standing", None, "blue", (1.0, 2.0, 0.9), None, key="")
        ended = world.track_person(start, FOLLOW_DISTANCE, token=None)
        assert ended is not None
        assert (ended.gender, ended.shirt_colour) == ("male", "blue")
        assert math.dist(ended.position[:2], (1.0, 6.0)) < 0.2  # where he stopped
        x, y, _ = world.pose
        gap = math.dist((x, y), (1.0, 6.0))
        assert FOLLOW_DISTANCE - 0.4 < gap < FOLLOW_DISTANCE + 0.6, (x, y)  # kept its distance
        assert y > 4.0  # it went along, up the corridor
        world.close()
        del house
    finally:
        spin.stop()
        house_node.destroy_node()
        robot_node.destroy_node()
        context.try_shutdown()
