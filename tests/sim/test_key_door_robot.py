"""A learned TAIG on a simulated robot (issue 21 item 6): the three-stage key-door policy's TAIG,
exported by ``taig-learn export-taig``, runs with the executor over ROS on the Pepper-like
robot's base in the PyBullet room, its primitives mapped onto the base's moves
(:mod:`sim_robots.tasks.key_door`), and reaches the goal. The policy is the committed one of
``results/key_door_robot/`` (CQI, seed 3), so no training happens here.
"""
from __future__ import annotations

import json
import math
import threading
from pathlib import Path

import gymnasium as gym
import pytest

import cqi_learning  # noqa: F401  (registers the environments)
from cqi_learning.cli import main
from cqi_learning.envs import key_door as env_rules
from sim_robots.tasks.key_door.field import KeyDoorLayout
from sim_robots.tasks.key_door.library import KeyDoorLibrary, KeyDoorMemory, PointBase
from taig_core import Executor, load_graph, validate

POLICY = Path(__file__).resolve().parents[2] / "results" / "key_door_robot" / "policy.json"


@pytest.fixture(scope="module")
def graph_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("key_door_taig")
    assert main(["export-taig", str(POLICY), "--out-dir", str(out), "--episodes", "30",
                 "--max-steps", "100", "--validation-episodes", "10",
                 "--require-stages"]) == 0
    return out


def test_the_room_layout_is_the_environments():
    lay = KeyDoorLayout.load()
    assert (lay.side, lay.goal, lay.goal_radius, lay.key, lay.wall_y, lay.door_x,
            lay.door_half_width, lay.reach, lay.step) == (
        env_rules.SIDE, env_rules.GOAL, env_rules.GOAL_RADIUS, env_rules.KEY, env_rules.WALL_Y,
        env_rules.DOOR_X, env_rules.DOOR_HALF_WIDTH, env_rules.REACH, env_rules.STEP)
    assert lay.max_steps == env_rules.KeyDoorNavigationEnv().max_steps


def test_the_library_runs_the_learned_taig_as_the_environment_does(graph_dir):
    graph = load_graph(str(graph_dir / "learned_taig.yaml"))
    library = KeyDoorLibrary()
    assert validate(graph, library) == []
    memory = KeyDoorMemory(PointBase(-0.4, 0.7))
    Executor(library, memory).run(graph)
    assert memory.task.reached_goal and not memory.task.collided
    # the same moves in the environment from the same start take the same path
    env = gym.make("RobotNavigationKeyDoor-v0").unwrapped
    env.reset(seed=0)
    env._x, env._y = memory.layout.start
    field_path = [memory.to_field(x, y) for x, y in memory.path]
    for (x0, y0), (x1, y1) in zip(field_path, field_path[1:]):
        assert math.hypot(env._x - x0, env._y - y0) < 1e-9
        targets = {name: env.targets[name] for name in ("key", "door", "goal")}
        action = next(i for i, name in enumerate(("key", "door", "goal"))
                      if _toward(x0, y0, x1, y1, targets[name]))
        env.step(action)
    assert math.hypot(env._x - 9.0, env._y - 9.0) < 1.0


def _toward(x0, y0, x1, y1, target) -> bool:
    """Did the move (x0, y0) -> (x1, y1) head for ``target``?"""
    dx, dy, tx, ty = x1 - x0, y1 - y0, target[0] - x0, target[1] - y0
    return math.hypot(dx, dy) > 0 and abs(dx * ty - dy * tx) < 1e-6 and dx * tx + dy * ty > 0


@pytest.mark.ros
def test_the_learned_taig_drives_the_simulated_pepper_to_the_goal(graph_dir, tmp_path):
    from rclpy.qos import QoSDurabilityPolicy, QoSProfile
    from std_msgs.msg import String

    from sim_robots.tasks.key_door.runner import NAMESPACE, key_door_node_specs
    from taig_ros.testing.context import process_domain
    from taig_ros.testing.probe import Probe
    from taig_ros.testing.waiting import wait_for
    from taig_ros.tools.supervisor import Supervisor

    out = tmp_path / "out"
    out.mkdir()
    reports: list[dict] = []
    changed = threading.Condition()

    def on_report(msg) -> None:
        with changed:
            reports.append(json.loads(msg.data))
            changed.notify_all()

    with Supervisor(out / "logs", handle_signals=False) as supervisor:
        supervisor.start_all(key_door_node_specs(str(graph_dir), str(out)))
        probe = Probe(process_domain(), NAMESPACE)
        probe.node.create_subscription(
            String, f"{NAMESPACE}/key_door/episode", on_report,
            QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL),
            callback_group=probe.group)
        try:
            running = probe.start("learned_taig", 60.0)  # the server's description may come late
            assert running is not None, probe.latest_status()
            status = probe.wait_outcome(run_id=running.run_id, timeout=60.0)
            assert status is not None and status.last_outcome == "halted", status
            final = wait_for(lambda: next((r for r in reversed(reports) if r["done"]), None),
                             10.0, lambda: reports[-1:], changed=changed)
        finally:
            probe.close()
    assert final["reached_goal"] and not final["collided"], final
    assert final["has_key"] and final["door_open"]
    # the base really stands at the goal: 0.3 m a unit, the episode started at the base's pose
    lay = KeyDoorLayout.load()
    (x0, y0), (x1, y1) = final["path"][0], final["path"][-1]
    m = lay.metres_per_unit
    gx, gy = x0 + m * (lay.goal[0] - lay.start[0]), y0 + m * (lay.goal[1] - lay.start[1])
    assert math.hypot(x1 - gx, y1 - gy) < m * lay.goal_radius
    assert 15 <= final["steps"] <= 40
