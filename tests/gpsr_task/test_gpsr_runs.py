"""The thesis's GPSR parent graph and its subtask graphs run against the fake house: commands
are served, a command that cannot be served is explained, and Stop Subtask returns control to
the parent."""
from __future__ import annotations

import threading

import pytest

from sim_robots.tasks.gpsr.language.frames import CONTRACT
from sim_robots.tasks.gpsr.library import gpsr_memory
from sim_robots.tasks.gpsr.primitives import STOP_SUBTASK
from taig_core import Executor, Outcome
from taig_interfaces_py import Frame

NEXT = "Please give me a task to perform"
VALUES = {"object": "apple", "category": "fruit", "room": "kitchen", "placement": "counter",
          "beacon": "couch", "destination": "bed", "name": "robin", "gesture": "waving",
          "pose": "sitting", "gender": "female", "obj_property": "biggest",
          "person_attr": "pose", "talk": "a joke"}


def _run(world, arena, library, store, graph="gpsr"):
    memory = gpsr_memory(world, arena, store)
    result = Executor(library, memory, store, poll_period=0.005).run(store.load(graph))
    return result, memory


def test_parent_serves_three_spoken_commands(arena, make_house, library, store):
    world = make_house(operator=[
        "find the apple in the kitchen", "guide Robin from the couch to the bed",
        "tell me how many fruits there are on the counter"])
    result, memory = _run(world, arena, library, store)
    assert result.outcome is Outcome.COMPLETED, result.error
    said = world.said
    assert said.count(NEXT + ", and when you tell it to me, please do not pause in the middle "
                      "of your sentence") == 3
    assert "I found the apple in the kitchen. The task is done." in said
    assert "I have guided Robin from couch to bed. The task is done." in said
    assert "I found 2 fruits at the counter in total. The task is done." in said
    assert said[-1] == "GPSR has been completed"
    assert world.path == ["designated_start", "kitchen", "designated_start", "designated_start",
                          "couch", "bed", "designated_start", "designated_start", "counter",
                          "designated_start", "designated_start"]
    robin = next(p for p in world.people if p.name == "Robin")
    assert robin.location == "bed"  # she followed the robot
    assert memory.counter == 3 and memory.subtask is None


@pytest.mark.parametrize("heard, explained", [
    (Frame(frame=None, raw="sing me a song"),
     "You asked me 'sing me a song'. But I could not match it to any task I know."),
    (Frame(frame="findobjcat", raw="find the apple", parameters={"object": "apple"},
           incomplete=True, missing=("room",)),
     "You asked me to find an object in a room (object apple). But I am missing the room."),
    (Frame(frame="dance", raw="dance with Robin at the couch",  # follow has its graph now
           parameters={"name": "robin", "beacon": "couch"}),
     "You asked me to do the task 'dance' (name robin, beacon couch). But I have no plan for "
     "the task 'dance'."),
])
def test_a_command_that_cannot_be_served_is_explained_and_the_next_is_taken(
        heard, explained, arena, make_house, library, store):
    world = make_house(operator=[heard, "find the apple in the kitchen",
                                                 "find the orange in the kitchen"])
    result, _ = _run(world, arena, library, store)
    assert result.outcome is Outcome.COMPLETED, result.error
    line = world.said.index(explained + " I will wait for the next command.")
    assert world.said[line + 1].startswith(NEXT)
    assert "I found the orange in the kitchen. The task is done." in world.said


def test_stop_subtask_halts_a_stuck_subtask_and_the_parent_goes_on(
        arena, make_house, library, store):
    """Deliver Object From (Listing 4.3, halted by the tablet's Stop Subtask): the helper never
    answers, so the robot waits; the operator presses Stop Subtask; the next command runs."""
    world = make_house(answers=False, location="counter", operator=[
        Frame(frame="deliverobjfrom", raw="", parameters={
            "placement": "counter", "object": "apple", "name": "james", "beacon": "bed"}),
        "find the orange in the kitchen", "find the coke in the kitchen"])
    waiting = threading.Event()

    def operator_sees(text: str) -> None:
        if text.startswith("Excuse me person wearing a red shirt"):
            assert world.shown == (STOP_SUBTASK,)
            waiting.set()
    world.on_say = operator_sees
    memory = gpsr_memory(world, arena, store)
    executor = Executor(library, memory, store, poll_period=0.005)
    done = []
    runner = threading.Thread(target=lambda: done.append(executor.run(store.load("gpsr"))))
    runner.start()
    assert waiting.wait(10)
    world.press(STOP_SUBTASK)
    runner.join(10)
    assert not runner.is_alive()
    assert done[0].outcome is Outcome.COMPLETED, done[0].error
    stuck = next(i for i, s in enumerate(world.said) if s.startswith("Excuse me person"))
    assert world.said[stuck + 1].startswith(NEXT)  # nothing more of the halted subtask
    assert "I found the orange in the kitchen. The task is done." in world.said
    assert world.shown == ()


@pytest.mark.parametrize("frame", sorted(f for f in CONTRACT if f not in (
    "yes", "no", "name", "question")))
@pytest.mark.parametrize("helpful", [True, False])
def test_every_subtask_graph_runs_to_its_end(frame, helpful, arena, make_house, library, store):
    world = make_house(replies=["she is at the couch", "the bed"],
                        helpful=helpful)
    memory = gpsr_memory(world, arena, store)
    parameters = {g.keys[0]: VALUES[g.keys[0]] for g in CONTRACT[frame]}
    memory.last_question_frame = Frame(frame=frame, raw="", parameters=parameters)
    result = Executor(library, memory, store, poll_period=0.005).run(store.load(frame))
    assert result.outcome is Outcome.COMPLETED, result.error
    assert world.place == "designated_start"  # back where the next command is given
    assert len(world.said) >= 3
