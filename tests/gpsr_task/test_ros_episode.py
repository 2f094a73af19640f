"""GPSR end to end over ROS: the fleet of config/launch/gpsr.launch.yaml (house simulator,
frame parser, the robot's primitive server, executor) under the supervisor, one episode of six
commands — one per frame family, and a stuck one in the middle — run by ``taig-gpsr run --ros``
and judged by the referee against the house's ground truth (sim/house_truth); and ``make
gpsr``'s script over ROS.

One fleet for the six commands: the episode runs once, the tests read its JSON lines. The
house runs six times faster than real time; nothing here measures time.
"""
from __future__ import annotations

import contextlib
import io
import json

import pytest

from sim_robots.tasks.gpsr import cli

pytestmark = [pytest.mark.ros, pytest.mark.slow, pytest.mark.timeout(280)]

FAMILIES = {
    "find object": "find a pear in the kitchen",
    "stuck (nobody says where Jennifer is)": "guide Jennifer to the bed",
    "count": "tell me how many fruits there are on the counter",
    "person attribute": "search for a person lying in the bedroom",
    "deliver": "bring the coke to robin at the couch",
    "guide": "guide Robin from the couch to the bed",
}
"""Two parent runs of three: the stuck command is the second of the first run."""


@pytest.fixture(scope="module")
def episode(tmp_path_factory):
    """``taig-gpsr run --ros`` on the commands: its exit status and its JSON lines."""
    out = tmp_path_factory.mktemp("gpsr_ros")
    commands = out / "commands.txt"
    commands.write_text("\n".join(FAMILIES.values()) + "\n", encoding="utf-8")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = cli.main(["run", "--ros", "--scenario", "episode_1", "--commands",
                           str(commands), "--stuck-after", "8", "--time-scale", "6",
                           "--out", str(out)])
    return status, [json.loads(line) for line in printed.getvalue().splitlines()]


def _result(episode, family):
    (result,) = [r for r in episode[1] if r["command"] == FAMILIES[family]]
    return result


@pytest.mark.parametrize("family", ["find object", "count", "person attribute", "deliver",
                                    "guide"])
def test_each_family_is_served_and_judged_right_against_the_ground_truth(episode, family):
    result = _result(episode, family)
    assert result["outcome"] == "done", result
    assert result["score"]["scored"] and result["score"]["success"], result["score"]


def test_one_json_line_per_command_as_in_process_and_exit_0(episode):
    status, results = episode
    assert status == 0
    assert [r["command"] for r in results] == list(FAMILIES.values())
    find = results[0]
    assert (find["frame"]["frame"], find["subtask_graph"]) == ("findobjcat", "findobjcat")
    assert find["frame"]["parameters"] == {"object": "pear", "room": "kitchen"}
    assert "I found the pear in the kitchen. The task is done." in find["said"]
    # two parent runs of three commands: the fourth is the first task of the second run
    assert results[3]["said"][0].startswith("The task (task 1)")


def test_stop_subtask_stops_the_stuck_command_and_the_parent_takes_the_next(episode):
    results = episode[1]
    stuck = _result(episode, "stuck (nobody says where Jennifer is)")
    assert (stuck["subtask_graph"], stuck["outcome"]) == ("guidenostart", "stopped")
    assert stuck["said"][-1] == "Would you tell me the location of the person? For " \
                                "example, the sofa."  # it waited for an answer never given
    after = results[results.index(stuck) + 1]
    assert after["outcome"] == "done"
    assert after["said"][0].startswith("The task (task 3)")  # the same parent run went on


def test_the_make_gpsr_script_runs_its_episode_over_ros(tmp_path, capsys, monkeypatch):
    import runpy
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    monkeypatch.setattr(sys, "argv", ["gpsr_demo.py", "--out", str(tmp_path), "--generated",
                                      "1", "--time-scale", "6"])
    with pytest.raises(SystemExit) as exit_:
        runpy.run_path(str(root / "examples" / "gpsr_demo.py"), run_name="__main__")
    out = capsys.readouterr().out
    assert exit_.value.code == 0, out
    assert "over ROS" in out and "all commands finished" in out
    assert out.count("--- command") == 2 and "outcome: stopped" in out
    assert "subtask graph: guidenostart" in out
    for picture in ("gpsr_map.png", "gpsr_camera.png"):
        assert (tmp_path / picture).stat().st_size > 1000


def test_stop_subtask_pressed_while_driving_stops_the_base_and_the_parent_goes_on(
        arena, parser, house_map, tmp_path):
    """A touch of Stop Subtask on the tablet while the robot drives to the bathroom: the
    subtask halts on the way (a zero twist comes after the touch, the robot never gets
    there) and the parent goes back to the start and asks for the next command."""
    import threading

    from geometry_msgs.msg import Twist

    from sim_robots.tasks.gpsr import topics
    from sim_robots.tasks.gpsr.episode import MARK, NEXT
    from sim_robots.tasks.gpsr.primitives import STOP_SUBTASK
    from sim_robots.tasks.gpsr.ros_episode import RosSettings, gpsr_fleet, serve_batch
    from sim_robots.tasks.gpsr.scenario import load_scenario

    twists = []
    pressed = threading.Event()
    with gpsr_fleet(arena, house_map.path, load_scenario(arena, "episode_1").path,
                    RosSettings(time_scale=4.0, out_dir=tmp_path)) as fleet:
        robot = fleet.robot
        fleet.probe.node.create_subscription(
            Twist, topics.CMD_VEL.resolve(robot.ns),
            lambda m: twists.append((pressed.is_set(), m.linear.x, m.angular.z)),
            topics.CMD_VEL.qos.to_profile())

        def press_while_driving():
            marked = fleet.probe.wait_for(
                lambda: next((i for i, t in enumerate(robot.said) if t.startswith(MARK)),
                             None) is not None and STOP_SUBTASK in robot.shown, 120.0)
            if not marked:
                return
            moving_from = len(robot.trace)
            if fleet.probe.wait_for(lambda: len(robot.trace) > moving_from + 20, 60.0):
                pressed.set()
                robot.press(STOP_SUBTASK)
        presser = threading.Thread(target=press_while_driving, daemon=True)
        presser.start()
        results = []
        run = serve_batch(fleet, ["find the soap in the bathroom"], arena, parser,
                          stuck_after=10.0, results=results)
        presser.join(5.0)
    assert pressed.is_set(), robot.said
    (result,) = results
    assert result.subtask_graph == "findobjcat" and result.outcome != "not reached"
    assert not any("I am looking for the soap" in line for line in result.said), result.said
    assert not any(house_map.room_at(x, y) == "bathroom" for x, y in robot.trace)
    assert (True, 0.0, 0.0) in twists  # the base was stopped after the touch
    assert robot.said[-1].startswith(NEXT[0])  # back at the start, asking for a command
    assert run == "ended"  # the operator, with no command left, ended the parent run
