"""The GPSR house simulator's start-up: parameters and files that do not fit end it with a
clear error (and the ``gpsr_sim`` process with status 2); the truth it starts from is the
referee's."""
from __future__ import annotations

import contextlib
import os
import subprocess
import sys
from datetime import datetime
from pathlib import Path

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

from taig_ros.testing.context import ros_context

pytest.importorskip("pybullet")
pytest.importorskip("rclpy")

from rclpy.exceptions import InvalidParameterTypeException  # noqa: E402

from sim_robots.tasks.gpsr.house import HouseWorld  # noqa: E402
from sim_robots.tasks.gpsr.referee import take_truth  # noqa: E402
from sim_robots.tasks.gpsr.scenario import ScenarioError, load_scenario, scenarios_dir  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.node import HouseSimNode  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.parameters import ParameterError  # noqa: E402
from sim_robots.tasks.gpsr.truth_wire import house_truth, referee_truth  # noqa: E402
from taig_interfaces_py import HouseTruth, decode, encode  # noqa: E402


@pytest.fixture
def make_node():
    """``make_node(**parameters)``: an rclpy node with those parameter overrides, in a context
    of its own (shut down after the test)."""
    import rclpy
    from rclpy.parameter import Parameter

    stack = contextlib.ExitStack()  # the tests' one context rule (taig_ros.testing.context)
    context = stack.enter_context(ros_context())
    made = []

    def make(**parameters):
        node = rclpy.create_node("gpsr_sim", namespace="/pepper", context=context,
                                 parameter_overrides=[Parameter(k, value=v)
                                                      for k, v in parameters.items()])
        made.append(node)
        return node
    yield make
    for node in made:
        node.destroy_node()
    stack.close()


def _bad_scenario(tmp_path: Path) -> Path:
    text = (scenarios_dir() / "episode_1.yaml").read_text(encoding="utf-8")
    path = tmp_path / "bad.yaml"
    path.write_text(text.replace("location: couch}", "location: garage}"), encoding="utf-8")
    return path


@pytest.mark.parametrize("parameters, error, words", [
    ({}, ParameterError, "parameter 'scenario' is required"),
    ({"scenario": "no_such_episode"}, ScenarioError, "no_such_episode.yaml: cannot read"),
    ({"scenario": "episode_1", "time_scale": 0.0}, ParameterError,
     "'time_scale' must be a positive number"),
    ({"scenario": "episode_1", "renderer": "opengl"}, ParameterError, "'renderer' must be"),
    ({"scenario": "episode_1", "robot": "baxter"}, ParameterError, "holonomic base"),
    ({"scenario": "episode_1", "map": "/nonexistent/map.yaml"}, ValueError,
     "/nonexistent/map.yaml"),
    ({"scenario": "episode_1", "publish_clock": "yes"}, InvalidParameterTypeException,
     "'publish_clock' to 'yes' of type 'STRING', expecting type 'BOOL'"),
])
def test_bad_parameters_are_named(make_node, parameters, error, words):
    with pytest.raises(error, match=words):
        HouseSimNode(make_node(**parameters))


def test_a_scenario_entry_not_in_the_arena_is_named(make_node, tmp_path):
    with pytest.raises(ScenarioError, match=r"person 'Robin'.*'garage' is not one of"):
        HouseSimNode(make_node(scenario=str(_bad_scenario(tmp_path))))


def test_gpsr_sim_exits_2_with_the_reason(tmp_path):
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    result = subprocess.run(
        [sys.executable, "-m", "sim_robots.tasks.gpsr.sim_node.node", "--ros-args", "-p",
         f"scenario:={_bad_scenario(tmp_path)}"],
        capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == 2, result.stderr
    assert "error: ScenarioError:" in result.stderr and "garage" in result.stderr


@pytest.mark.parametrize("scenario", ["episode_1", "episode_2"])
def test_the_wire_truth_is_the_referees_truth(arena, house_map, scenario):
    """At the start, the truth sent on sim/house_truth scores as the referee's own."""
    loaded = load_scenario(arena, scenario)
    with HouseWorld(arena, house_map, loaded, renderer="tiny") as house:
        sent = house_truth(house, seq=1, stamp=0.0, robot_pose=house_map.start_pose)
        received = decode(encode(sent), HouseTruth)
        now = datetime(2026, 12, 15, 9, 30)
        ours = referee_truth(received, arena, now)
        theirs = take_truth(house, {q.name: q.location for q in loaded.people}, now=now)
    assert ours.objects == theirs.objects
    assert ours.people == theirs.people
    assert ours.rooms == theirs.rooms
    assert ours.talk == theirs.talk and ours.talk  # the talk answers of the arena, at now
    assert all(theirs.categories[o] == c for o, c in ours.categories.items())
    assert set(ours.objects) <= set(ours.shapes)
    assert received.robot_room == house_map.start_room
