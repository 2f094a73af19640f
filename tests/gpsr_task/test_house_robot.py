"""The thesis's GPSR graphs on the robot in the PyBullet house (in process, headless): it
drives planned paths, finds things with the camera detector, guides a person, and a Stop
Subtask pressed while it drives halts that subtask promptly and the parent goes on."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.house_robot import HouseRobotWorld
from sim_robots.tasks.gpsr.library import GpsrLibrary, gpsr_memory
from sim_robots.tasks.gpsr.navigation import Planner
from sim_robots.tasks.gpsr.primitives import STOP_SUBTASK
from sim_robots.tasks.gpsr.store import gpsr_store
from taig_core import Executor, Outcome
from taig_interfaces_py import Frame

NEXT = "Please give me a task to perform"


@pytest.fixture
def house(open_episode_house):
    with open_episode_house() as world:
        yield world


def _frame(frame, **parameters):
    return Frame(frame=frame, raw="", parameters=parameters)


def _run(world, arena):
    store = gpsr_store()
    memory = gpsr_memory(world, arena, store)
    return Executor(GpsrLibrary(), memory, store, poll_period=0.005).run(store.load("gpsr"))


def test_three_commands_in_the_house(house, arena, parser, planner, house_map):
    world = HouseRobotWorld(house, parser, [
        _frame("findobjcat", object="pear", room="kitchen"),
        _frame("guide", name="robin", beacon="couch", destination="bed"),
        _frame("countgp", room="bedroom", pose="lying")], planner=planner)
    result = _run(world, arena)
    assert result.outcome is Outcome.COMPLETED, result.error
    assert "I found the pear in the kitchen. The task is done." in world.said
    assert "I have guided Robin from couch to bed. The task is done." in world.said
    assert "I have found 1 person who is lying in the bedroom." in world.said
    robin = house.position(house.body_of("person", "Robin"))
    assert house_map.room_at(*robin[:2]) == "bedroom"  # she was guided there
    touching = Planner(house_map, margin=0.0)
    assert all(touching.is_free(x, y) for x, y in world.trace)  # never into a wall or table
    rooms = {house_map.room_at(x, y) for x, y in world.trace}
    assert rooms == {"corridor", "kitchen", "living room", "bedroom"}
    assert world.xy == pytest.approx(house_map.start_pose[:2], abs=0.05)


def test_stop_subtask_while_driving_halts_the_subtask_and_the_parent_goes_on(
        house, arena, parser, planner, house_map):
    world = HouseRobotWorld(house, parser, [
        _frame("findobjcat", object="soap", room="bathroom"),
        _frame("findobjcat", object="pear", room="kitchen"),
        _frame("findobjcat", object="milk", room="dining room")], planner=planner, pace=0.001)
    steps = []

    def operator_presses_stop():
        steps.append(world.xy)
        if len(steps) == 40:
            assert world.shown == (STOP_SUBTASK,)
            world.press(STOP_SUBTASK)
    world.on_step = operator_presses_stop
    result = _run(world, arena)
    assert result.outcome is Outcome.COMPLETED, result.error
    assert all(house_map.room_at(x, y) != "bathroom" for x, y in world.trace)
    halted = world.said.index("I am going to find the soap in the bathroom.")
    assert world.said[halted + 1].startswith(NEXT)  # nothing more of the halted subtask
    assert "I found the pear in the kitchen. The task is done." in world.said
    assert "I found the milk in the dining room. The task is done." in world.said
