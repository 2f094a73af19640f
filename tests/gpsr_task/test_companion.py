"""Who came along (issue 23, item 3): after a guide or a follow the robot looks with its camera
for the person it was asked about (``look_for_companion``, in the guide listings and our follow
graph, marked ours in the MANIFESTs) and says what it saw: the person came along, or they stayed
behind and the step fails."""
from __future__ import annotations

import yaml

from sim_robots.tasks.gpsr.fake_world import FakePerson, FakeWorld
from sim_robots.tasks.gpsr.library import NOT_IN_APPENDIX_F, GpsrLibrary, gpsr_memory
from sim_robots.tasks.gpsr.primitives import load_gpsr_by_frame
from sim_robots.tasks.gpsr.store import thesis_graphs_dir
from taig_core import Executor, Outcome

GUIDE = "guide robin from the couch to the bed"
CHAIN = "go to the living room then find a waving person and guide them to the bed"


class _StaysBehind(FakeWorld):
    """A house whose people say yes to be guided and then do not come."""

    def go_to(self, place, *, token):
        self.followers = []
        return super().go_to(place, token=token)


class _FollowsSomeoneElse(FakeWorld):
    """A house where the robot's tracker walks to the goal behind someone else: the person
    asked stays where they were."""

    def track_person(self, person, keep, *, token):
        goal = self.leaders.pop(person.key, None)
        who = next(q for q in self.people if q.name == person.key)
        if goal is None or not self.go_to(goal, token=token):
            return None
        return type(person)(who.gender, who.pose, who.gesture, who.shirt_colour, who.position,
                            goal, key="someone else")


def _run(world, arena, parser, store, graph, command):
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = parser.parse(command)
    result = Executor(GpsrLibrary(), memory, store, poll_period=0.005).run(store.load(graph))
    assert result.outcome is Outcome.COMPLETED, result.error
    return memory


def test_look_for_companion_ends_every_guide_listing_and_is_marked_ours(library, store):
    manifest = yaml.safe_load((thesis_graphs_dir() / "MANIFEST.yaml").read_text("utf-8"))
    for name in ("guide", "guidenostart", "guidenoend", "guidenothing"):
        pids = [n.pid for n in store.load(name).nodes]
        assert pids.index("look_for_companion") == pids.index("person_followed") - 1, name
        (entry,) = [e for e in manifest["listings"] if e["file"] == f"{name}.listing"]
        assert "look_for_companion" in entry["ours"]["nodes"], name
        assert "OURS" in (thesis_graphs_dir() / f"{name}.listing").read_text("utf-8")
    assert "look_for_companion" in {p.fn_name for p in library.list_action_primitives()}
    assert "look_for_companion" in NOT_IN_APPENDIX_F


def test_a_guided_person_who_came_along_is_said_to_have_come(arena, parser, make_house,
                                                              store):
    world = make_house()
    memory = _run(world, arena, parser, store, "guide", GUIDE)
    assert memory.followed is True
    assert "We have reached our destination. I will go back to my operator." in world.said
    assert world.said[-1] == "I have guided Robin from couch to bed. The task is done."


def test_a_guided_person_who_stayed_behind_is_said_to_have_stayed(arena, parser, store):
    world = _StaysBehind(arena, parser, people=[FakePerson("Robin", "female", "couch",
                                                           shirt_colour="red")])
    memory = _run(world, arena, parser, store, "guide", GUIDE)
    assert memory.followed is False
    assert world.people[0].location == "couch"
    assert "We have reached our destination. I will go back to my operator." not in world.said
    assert "I do not see Robin here. They did not come along from couch to bed. I will go " \
        "back to my operator." in world.said
    assert world.said[-1] == "I could not guide Robin from couch to bed: they did not come " \
        "along. The task is done."


def test_in_a_chain_the_guide_step_whose_person_stayed_behind_fails(arena, parser, store):
    world = _StaysBehind(arena, parser, people=[FakePerson("Robin", "female", "couch",
                                                           gesture="waving")])
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = parser.parse(CHAIN)
    load_gpsr_by_frame(memory)
    result = Executor(GpsrLibrary(), memory, store, poll_period=0.005).run(
        store.load("gpsr_sequence"))
    assert result.outcome is Outcome.COMPLETED, result.error
    assert memory.chain.index == 3 and memory.chain.stopped == \
        "the person waving did not come along"
    assert "I have guided the person waving from couch to bed. The task is done." \
        not in world.said
    # the same chain with Robin coming along succeeds
    world = FakeWorld(arena, parser, people=[FakePerson("Robin", "female", "couch",
                                                        gesture="waving")])
    memory = gpsr_memory(world, arena, store)
    memory.last_question_frame = parser.parse(CHAIN)
    load_gpsr_by_frame(memory)
    Executor(GpsrLibrary(), memory, store, poll_period=0.005).run(store.load("gpsr_sequence"))
    assert memory.chain.stopped is None and memory.followed is True


def test_a_follow_behind_someone_else_is_said_and_fails(arena, parser, store):
    world = _FollowsSomeoneElse(arena, parser, people=[FakePerson("Robert", "male", "bed")])
    memory = _run(world, arena, parser, store, "follow",
                  "follow robert from the bed to the corridor")
    assert memory.followed is False
    assert "I do not see Robert here. I followed someone else from the bed to the corridor. " \
        "I will go back to my operator." in world.said
    assert world.said[-1] == "I could not follow Robert: the person I followed from the bed " \
        "to the corridor was someone else. The task is done."


def test_a_follow_of_the_person_asked_is_checked_and_said(arena, parser, store):
    world = FakeWorld(arena, parser, people=[FakePerson("Robert", "male", "bed")])
    memory = _run(world, arena, parser, store, "follow",
                  "follow robert from the bed to the corridor")
    assert memory.followed is True
    assert world.said[-1] == "I have followed Robert from the bed to the corridor. The task " \
        "is done."
