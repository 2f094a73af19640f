"""GPSR on the TIAGo-like robot: the same graph files as on the Pepper-like robot, the robot
taken from its profile — a differential base, its own head joint and camera, its own voice
topic, and Stop Subtask on its button panel instead of Pepper's tablet.

The house simulator's parts are checked on TIAGo's profile without ROS; then one small episode
(find, a stuck guide stopped by the button, count) is served by ``taig-gpsr run --robot tiago``
in process and over ROS, with the same SHA-256 per graph file (the same as Pepper's) and the
same outcome for each command.
"""
from __future__ import annotations

import contextlib
import io
import json
import logging
import math
from dataclasses import replace
from types import SimpleNamespace

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

pytest.importorskip("pybullet")

from sim_robots.robots.profiles import profile  # noqa: E402
from sim_robots.tasks.gpsr import cli, topics  # noqa: E402
from sim_robots.tasks.gpsr.detector import DEFAULT_CAMERA, HEAD_PITCHES  # noqa: E402
from sim_robots.tasks.gpsr.episode import graph_digests  # noqa: E402
from sim_robots.tasks.gpsr.house import HouseWorld  # noqa: E402
from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld  # noqa: E402
from sim_robots.tasks.gpsr.scenario import load_scenario  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.base import Base  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.camera import Camera  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.followers import Followers  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.gestures import Gestures  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.handovers import Handovers  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.parameters import DEFAULTS, HouseParameters  # noqa: E402
from sim_robots.tasks.gpsr.sim_node.state import HouseState  # noqa: E402
from sim_robots.world.world import SimRobot  # noqa: E402

TIAGO = profile("tiago")
COMMANDS = ("find a pear in the kitchen", "guide Jennifer to the bed",
            "tell me how many fruits there are on the counter")
"""One parent run: a find, a stuck guide (nobody says where Jennifer is: the operator presses
Stop Subtask on TIAGo's panel) and a count."""
OUTCOMES = ("done", "stopped", "done")


@pytest.fixture
def tiago_house(arena, house_map):
    """TIAGo's state and parts in the house, wired as the node wires them, without ROS."""
    params = HouseParameters(**dict(DEFAULTS, scenario="episode_1"))
    config = replace(topics.gpsr_robot("tiago"), base_pose=house_map.start_pose)
    with HouseWorld(arena, house_map, load_scenario(arena, "episode_1"),
                    renderer="tiny") as house:
        robot = SimRobot(house.client, config, house.urdf_dir)
        state = HouseState(params, config, house, robot, logging.getLogger("house"))
        handovers = Handovers(state, Followers(state))
        camera = Camera(state, handovers)
        yield SimpleNamespace(state=state, base=Base(state), camera=camera,
                              gesture=Gestures(state, camera.detector))


def _tick(parts, n: int) -> None:
    state = parts.state
    for _ in range(n):
        with state.lock:
            parts.base.on_tick()
            state.sim_time += state.dt
            parts.gesture.on_tick()


def test_the_robot_is_named_by_its_namespace_and_one_that_lacks_a_part_is_refused():
    assert topics.gpsr_robot("", "/tiago").robot == "tiago"
    assert topics.gpsr_robot("", "/t42/tiago").robot == "tiago"
    assert topics.gpsr_robot("", "/pepper").robot == "pepper"
    assert set(topics.gpsr_robots()) >= {"pepper", "tiago"}
    with pytest.raises(ValueError, match="no moving base.*no speaker.*robots that can: "):
        topics.gpsr_robot("baxter")


def test_tiagos_endpoints_are_its_profiles_and_peppers_are_the_table():
    ends = topics.topics_of(topics.gpsr_robot("tiago"))
    assert ends.namespace == "/tiago"
    assert ends.speech.name == TIAGO.speaker.topic
    assert (ends.buttons_show.name, ends.buttons_press.name, ends.buttons_pressed.name) == (
        TIAGO.buttons.show_topic, TIAGO.buttons.press_topic, TIAGO.buttons.pressed_topic)
    assert ends.resolve(ends.buttons_press) == f"/tiago/{TIAGO.buttons.press_topic}"
    pepper = topics.topics_of(topics.gpsr_robot("pepper"))
    assert pepper.namespace == "/pepper" and pepper.endpoints == topics.HOUSE_ENDPOINTS


def test_tiagos_base_is_differential_in_the_house(tiago_house):
    base, state = tiago_house.base, tiago_house.state
    base.place(1.0, 1.0, 0.0)
    base.on_cmd_vel(SimpleNamespace(linear=SimpleNamespace(x=0.2, y=0.3),
                                    angular=SimpleNamespace(z=0.0)))
    assert state.robot.twist == (0.2, 0.0, 0.0)  # a differential base drops linear.y
    _tick(tiago_house, 5)
    assert state.robot.pose[1] == pytest.approx(1.0)
    assert state.robot.pose[0] > 1.0


def test_tiagos_head_joint_pitches_its_own_camera(tiago_house):
    gesture, state, head = tiago_house.gesture, tiago_house.state, TIAGO.head
    detector = tiago_house.camera.detector
    assert detector.camera.frame_id == TIAGO.camera_link
    assert (detector.height, detector.ahead) == (head.camera_height, head.camera_ahead)
    gesture.on_gesture('{"gesture": "head", "pitch": -0.7}')
    _tick(tiago_house, 40)
    assert gesture.head_pitch == -0.7
    assert state.robot.targets[head.pitch_joint] == pytest.approx(0.7)  # positive looks down
    assert "HeadPitch" not in state.robot.targets
    gesture.on_gesture('{"gesture": "head_init"}')
    _tick(tiago_house, 40)
    assert gesture.head_pitch == DEFAULT_CAMERA.pitch_rad
    assert state.robot.targets[head.pitch_joint] == pytest.approx(-DEFAULT_CAMERA.pitch_rad)
    low, high = head.pitch_range
    assert low <= min(HEAD_PITCHES) and max(HEAD_PITCHES) <= high
    with pytest.raises(ValueError, match=r"pitch \(rad\) in \[-1.2, 0.98\]"):
        gesture.on_gesture('{"gesture": "head", "pitch": 1.1}')


def test_a_rest_puts_tiagos_arm_back(tiago_house):
    gesture, state = tiago_house.gesture, tiago_house.state
    gesture.on_gesture('{"gesture": "point", "target": [6.0, 1.0, 1.0]}')
    _tick(tiago_house, 40)
    moved = {j for j in TIAGO.arm.rest_joints
             if not math.isclose(state.robot.targets[j], state.config.joints.get(j, 0.0))}
    assert moved
    gesture.on_gesture('{"gesture": "rest"}')
    _tick(tiago_house, 40)
    for joint in TIAGO.arm.rest_joints:
        assert state.robot.targets[joint] == pytest.approx(state.config.joints.get(joint, 0.0))


def test_the_in_process_robot_is_tiagos_body_and_camera(arena, parser, house_map):
    with HouseWorld(arena, house_map, load_scenario(arena, "episode_1"),
                    renderer="tiny") as house:
        world = HouseRobotWorld(house, parser, robot="tiago")
        assert world.profile is TIAGO and world.robot.profile is TIAGO
        assert world.detector.height == TIAGO.head.camera_height
        assert [d.camera.pitch_rad for d in world.head_detectors] == list(HEAD_PITCHES[1:])


def _run(tmp_path, *flags):
    """``taig-gpsr run`` on :data:`COMMANDS`: exit status, JSON results, graph digests
    printed (file -> sha256) and the robot they were printed for."""
    commands = tmp_path / "commands.txt"
    commands.write_text("\n".join(COMMANDS) + "\n", encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = cli.main(["run", "--scenario", "episode_1", "--commands", str(commands),
                           "--stuck-after", "8", *flags])
    printed = [line.split() for line in err.getvalue().splitlines() if line.startswith("graph ")]
    digests = {path: digest for _, _, digest, path in printed}
    robots = {robot for _, robot, _, _ in printed}
    return status, [json.loads(line) for line in out.getvalue().splitlines()], digests, robots


@pytest.fixture(scope="module")
def in_process(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("tiago"), "--robot", "tiago")


def test_the_episode_in_process_on_tiago_and_pepper_has_the_same_graph_files(in_process,
                                                                              tmp_path):
    status, results, digests, robots = in_process
    assert status == 0 and robots == {"tiago"}
    assert [r["outcome"] for r in results] == list(OUTCOMES), results
    assert results[0]["score"]["success"] and results[2]["score"]["success"]
    assert digests == graph_digests() and len(digests) >= 20
    p_status, p_results, p_digests, p_robots = _run(tmp_path, "--robot", "pepper")
    assert p_status == 0 and p_robots == {"pepper"}
    assert p_digests == digests
    assert [r["outcome"] for r in p_results] == list(OUTCOMES)


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(280)
def test_the_episode_over_ros_on_tiago_matches_in_process(in_process, tmp_path):
    status, results, digests, robots = _run(tmp_path, "--robot", "tiago", "--ros",
                                            "--time-scale", "6", "--out", str(tmp_path))
    assert status == 0 and robots == {"tiago"}
    assert digests == in_process[2]
    assert [(r["command"], r["subtask_graph"], r["outcome"], r["score"]["success"])
            for r in results] == [
        (r["command"], r["subtask_graph"], r["outcome"], r["score"]["success"])
        for r in in_process[1]]
    logs = {p.name: p.read_text(encoding="utf-8") for p in (tmp_path / "logs").glob("*.log")}
    assert "the TIAGo-like robot (differential base)" in logs["tiago.gpsr_sim.log"]
    assert "buttons shown: Stop Subtask" in logs["tiago.gpsr_sim.log"]
    assert "GPSR memory: the TIAGo-like robot" in logs["tiago.primitive_server.log"]


def test_the_make_gpsr_script_plays_pepper_then_tiago_with_the_same_graph_files(
        tmp_path, capsys, monkeypatch):
    import runpy
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    monkeypatch.setattr(sys, "argv", ["gpsr_demo.py", "--out", str(tmp_path), "--generated",
                                      "1", "--stuck-after", "3", "--in-process",
                                      "--all-robots"])
    with pytest.raises(SystemExit) as exit_:
        runpy.run_path(str(root / "examples" / "gpsr_demo.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert exit_.value.code == 0, out
    robots = topics.gpsr_robots()
    assert out.index("the Pepper-like robot (holonomic base") < \
        out.index("the TIAGo-like robot (differential base")
    lines = [line.split() for line in out.splitlines()
             if line.startswith("graph ") and not line.startswith("graph files")]
    by_robot = {robot: {path: digest for name, digest, path in (line[1:] for line in lines)
                        if name == robot} for robot in robots}
    assert all(files == graph_digests() for files in by_robot.values())
    assert f"the same SHA-256 for {', '.join(robots)}" in out
    assert out.count("--- command") == 2 * len(robots)
    for robot in robots:
        assert f"{robot}: all commands finished" in out
        for picture in ("gpsr_map.png", "gpsr_camera.png"):
            assert (tmp_path / robot / picture).stat().st_size > 1000
