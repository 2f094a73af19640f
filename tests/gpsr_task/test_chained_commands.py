"""Chained commands of the current RoboCup@Home set: the parent graph serves a sequence of
frames one subtask graph per step (``gpsr_sequence``), a failed step stops the rest with the
robot saying why, every current frame kind is mapped onto a graph by the table of
:mod:`sim_robots.tasks.gpsr.frame_plans` or declared unserved, and over ROS the frame parser's
frames of one sentence reach the robot as one sequence."""
from __future__ import annotations

import threading
import uuid

import pytest

from sim_robots.tasks.gpsr.episode import subtask_graph_of
from sim_robots.tasks.gpsr.frame_plans import (
    PLANS,
    UNSERVED,
    place_of,
    plan_of,
    table_problems,
)
from sim_robots.tasks.gpsr.language.frames import CONTRACT, CURRENT_CONTRACT, Sequence
from sim_robots.tasks.gpsr.library import gpsr_memory
from sim_robots.tasks.gpsr.primitives import NOT_SERVED_GRAPH
from sim_robots.tasks.gpsr.referee import unserved
from taig_core import Executor, Outcome
from taig_interfaces_py import Frame

NEXT = "Please give me a task to perform"
GUIDE = "go to the living room then find a waving person and guide them to the bed"
NO_BANANA = "take the banana from the counter and deliver it to Robin in the living room"
MORE = ["find the apple in the kitchen", "find the orange in the kitchen"]
"""Commands after the one a test is about (the parent takes three per run)."""


def _serve(world, arena, library, store):
    memory = gpsr_memory(world, arena, store)
    result = Executor(library, memory, store, poll_period=0.005).run(store.load("gpsr"))
    assert result.outcome is Outcome.COMPLETED, result.error
    return memory


def _between(said, first, last):
    """The lines from the one starting with ``first`` up to the next starting with ``last``."""
    start = next(i for i, s in enumerate(said) if s.startswith(first))
    end = next(i for i in range(start + 1, len(said)) if said[i].startswith(last))
    return said[start:end]


def test_a_chained_command_is_served_step_by_step_in_process(
        arena, parser, make_house, library, store):
    world = make_house(operator=[GUIDE, *MORE], replies=["yes"])
    command = parser.parse(GUIDE)
    assert isinstance(command, Sequence)
    assert subtask_graph_of(command, store) == "go+find_person_attr+guide"
    _serve(world, arena, library, store)
    task = _between(world.said, "The task (task 1)", NEXT)
    # one graph per step, in order, "them" the person the find step found (at the couch)
    assert task.index("I am going to the living room.") \
        < task.index("I found a person waving in the living room. The task is done.") \
        < task.index("I have guided the person waving from couch to bed. The task is done.")
    assert not any(line.startswith("I could not complete step") for line in task)
    assert world.path[:6] == ["designated_start", "living room", "living room",
                              "designated_start", "couch", "bed"]
    robin = next(p for p in world.people if p.name == "Robin")
    assert robin.location == "bed"  # she followed the robot


def test_a_failed_first_step_stops_the_second_and_the_robot_says_why(
        arena, make_house, library, store):
    world = make_house(operator=[NO_BANANA, *MORE], replies=["yes"])
    _serve(world, arena, library, store)
    task = _between(world.said, "The task (task 1)", NEXT)
    why = next(line for line in task if line.startswith("I could not complete step 1"))
    assert "I did not find the banana" in why
    assert "So I will not go on to take the object and deliver it to a person" in why.replace(
        "Object", "object").replace("Deliver It", "deliver it").replace("Person", "person")
    assert task[-1] == why  # nothing of step 2 was done
    assert not any("deliver the banana" in line for line in task)
    assert "living room" not in world.path  # the robot never went to deliver
    assert "I found the apple in the kitchen. The task is done." in world.said  # next command


def test_a_chain_with_a_step_nothing_serves_is_refused_plainly_and_scored_failed(
        arena, parser, make_house, library, store):
    text = "take the apple from the counter and throw it in the trash"
    world = make_house(operator=[text, *MORE])
    command = parser.parse(text)
    assert subtask_graph_of(command, store) == NOT_SERVED_GRAPH
    _serve(world, arena, library, store)
    task = _between(world.said, "The task (task 1)", NEXT)
    refusal = task[-1]
    assert "for step 2 (" in refusal and "), no plan of mine throws things away" in refusal
    assert refusal.endswith("I will wait for the next command.")
    assert world.path[:3] == ["designated_start", "designated_start", "kitchen"]
    assert unserved(command, task).startswith("not served: the robot said")


def test_a_single_command_of_the_current_set_is_served_by_the_mapped_graph(
        arena, parser, make_house, library, store):
    frame = parser.parse("go to the kitchen")
    assert frame.frame == "go" and subtask_graph_of(frame, store) == "go"
    world = make_house(operator=["go to the kitchen", *MORE])
    _serve(world, arena, library, store)
    assert "I am at the kitchen now." in world.said
    assert "kitchen" in world.path


def test_every_current_frame_kind_maps_onto_a_graph_or_is_declared_unserved(store):
    assert table_problems() == []
    assert set(PLANS) | set(UNSERVED) == set(CURRENT_CONTRACT)
    for kind, reason in UNSERVED.items():
        assert reason and plan_of(Frame(frame=kind, raw="x")).problem == reason
    values = {"object": "apple", "category": "fruit", "room": "kitchen",
              "placement": "counter", "beacon": "couch", "destination": "bed",
              "name": "robin", "gesture": "waving", "pose": "sitting", "gender": "female",
              "clothes": "red shirt", "obj_property": "biggest", "person_attr": "pose",
              "talk": "a joke"}
    for kind, alternatives in PLANS.items():
        for alt in alternatives:
            assert store.exists(alt.graph), (kind, alt.graph)
        # a frame with every group given (the first key of each) is served by an existing
        # graph with that graph's required parameters
        parameters = {g.keys[0]: values[g.keys[0]] for g in CURRENT_CONTRACT[kind]}
        plan = plan_of(Frame(frame=kind, raw="x", parameters=parameters), here="living room")
        assert plan.frame is not None, (kind, plan.problem)
        assert store.exists(plan.graph), kind
        for group in CONTRACT.get(plan.graph, ()):
            assert group.optional or any(plan.frame.parameters.get(k) for k in group.keys), (
                kind, plan.graph, group.keys)


def test_a_step_without_its_place_takes_the_place_of_the_step_before():
    find = Frame(frame="find_person", raw="x", parameters={"clothes": "red shirt"})
    assert plan_of(find).frame is None  # alone: no room to look in
    plan = plan_of(find, here="kitchen").frame
    assert plan == Frame(frame="find_person_attr", raw="x",
                         parameters={"room": "kitchen", "gesture": "wearing a red shirt"})
    assert place_of(plan) == "kitchen"


@pytest.mark.ros
def test_over_ros_the_frames_of_one_sentence_reach_the_robot_as_one_sequence(
        frame_parser, parser, arena, house_map, planner):
    import rclpy

    from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld
    from taig_ros.runtime import SpinThread
    from taig_ros.testing.context import ros_context
    from taig_ros.testing.waiting import wait_for

    _, client = frame_parser
    with ros_context() as context:
        node = rclpy.create_node(f"robot_{uuid.uuid4().hex[:6]}", namespace=client.ns,
                                 context=context)
        spin = SpinThread([node], context=context)
        world = RosGpsrWorld(node, arena, house_map, planner=planner)
        heard, came = [], threading.Event()

        def deliver(frame):
            heard.append(frame)
            came.set()
        try:
            world.listen("gpsr", deliver)
            frames = next(s for s in node.subscriptions if s.topic_name.endswith("speech/frame"))
            wait_for(lambda: frames.get_publisher_count() > 0, 30.0,
                     "the frame parser's speech/frame to reach the robot")
            for text in (GUIDE, "find the apple in the kitchen"):
                came.clear()
                assert client.ask(text) is not None  # the parser answered
                assert came.wait(10.0)
        finally:
            world.close()
            spin.stop()
            node.destroy_node()
    assert heard == [parser.parse(GUIDE), parser.parse("find the apple in the kitchen")]
    assert isinstance(heard[0], Sequence) and len(heard[0].steps) == 3


def test_our_graphs_validate_and_are_in_the_manifest(library, store):
    from sim_robots.tasks.gpsr.store import task_graphs_dir
    from taig_core.safe_yaml import read_yaml_file
    from taig_core.validation import validate

    manifest = read_yaml_file(task_graphs_dir() / "MANIFEST.yaml")
    listed = {e["file"].rsplit(".", 1)[0]: e for e in manifest["listings"]}
    for name in ("go", "meet", "tellinfo", "gpsr_sequence"):
        assert listed[name]["origin"] == "ours"
        assert [str(p) for p in validate(store.load(name), library, store)] == [], name
    assert store.load("gpsr_sequence").halt_condition is None  # Stop Subtask halts the step
    assert store.load("go").halt_condition is not None


def test_stop_subtask_in_a_step_stops_the_rest_of_the_chain(arena, make_house, library, store):
    from sim_robots.tasks.gpsr.primitives import STOP_SUBTASK

    text = "take the apple from the counter and deliver it to James in the bedroom"
    world = make_house(answers=False, location="counter", operator=[text, *MORE])
    asking = threading.Event()
    world.on_say = lambda said: asking.set() if said.startswith("Excuse me person") else None
    memory = gpsr_memory(world, arena, store)
    executor = Executor(library, memory, store, poll_period=0.005)
    done = []
    runner = threading.Thread(target=lambda: done.append(executor.run(store.load("gpsr"))))
    runner.start()
    assert asking.wait(10)  # the helper never answers: the robot waits in step 1
    world.press(STOP_SUBTASK)
    runner.join(10)
    assert not runner.is_alive() and done[0].outcome is Outcome.COMPLETED, done
    task = _between(world.said, "The task (task 1)", NEXT)
    assert task[-1].startswith("I could not complete step 1 (to bring an object from a "
                               "location (object apple, placement counter)): I was stopped. "
                               "So I will not go on to take the")
    assert not any("James" in line for line in task[1:-1])


@pytest.mark.ros
@pytest.mark.slow
@pytest.mark.timeout(280)
def test_a_chained_command_over_ros_is_served_as_in_process(tmp_path, arena, house_map):
    """The whole fleet (``taig-gpsr run --ros``) and the in-process runner on one chained
    command in episode_1: the same step graphs, the same words (step 2 finds nobody waving in
    the kitchen, so the guide is not done, and the robot says why)."""
    import contextlib
    import io
    import json

    from sim_robots.tasks.gpsr import cli
    from sim_robots.tasks.gpsr.episode import run_commands
    from sim_robots.tasks.gpsr.scenario import load_scenario

    text = "go to the kitchen then find a waving person and guide them to the bedroom"
    (tmp_path / "commands.txt").write_text(text + "\n", encoding="utf-8")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        status = cli.main(["run", "--ros", "--scenario", "episode_1", "--commands",
                           str(tmp_path / "commands.txt"), "--stuck-after", "8",
                           "--time-scale", "6", "--out", str(tmp_path)])
    assert status == 0
    (over_ros,) = [json.loads(line) for line in printed.getvalue().splitlines()]
    (in_process,) = run_commands(arena, house_map, load_scenario(arena, "episode_1"),
                                 [text]).commands
    assert over_ros["subtask_graph"] == in_process.subtask_graph == "go+find_person_attr+guide"
    assert over_ros["said"] == list(in_process.said)
    assert over_ros["said"][-1].startswith("I could not complete step 2")
