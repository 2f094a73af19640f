"""A search of a room looks from more than one spot: where the robot stands, then from each of
the room's locations in turn — a find until it sees what it looks for, a count or an extreme
all of them; a search at a location is one look around."""
from __future__ import annotations

from dataclasses import dataclass

from sim_robots.tasks.gpsr import primitives as p
from sim_robots.tasks.gpsr.fake_world import FakeWorld
from sim_robots.tasks.gpsr.library import gpsr_memory
from sim_robots.tasks.gpsr.world_api import Scan


@dataclass
class NearSighted(FakeWorld):
    """A fake whose camera sees only what is at the robot's own spot."""

    def scan(self, *, token=None) -> Scan:
        seen = super().scan(token=token)
        return Scan(seen.room, tuple(o for o in seen.objects if o.location == self.place),
                    tuple(q for q in seen.people if q.location == self.place))


def _sent_to(make_house, arena, parser, place, command):
    base = make_house()
    world = NearSighted(arena, parser, objects=base.objects, people=base.people)
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse(command)
    p.queue_subtask_statement(memory)
    p.go_to_location(memory, place)
    return world, memory


def test_a_find_in_a_room_looks_from_its_locations_until_found(make_house, arena, parser):
    world, memory = _sent_to(make_house, arena, parser, "kitchen", "find the coke in the kitchen")
    p.search_for_catobj(memory)
    assert p.catobj_found(memory) and memory.found_objects[0].name == "coke"
    assert world.path == ["kitchen", "counter", "sink"]  # not on to the fridge


def test_a_count_in_a_room_visits_every_location(make_house, arena, parser):
    world, memory = _sent_to(make_house, arena, parser, "kitchen", "find three fruits in the kitchen")
    p.count_objcats(memory, "fruit")
    assert memory.count == 2
    assert world.path == ["kitchen", "counter", "sink", "fridge"]


def test_people_are_looked_for_across_the_room(make_house, arena, parser):
    world, memory = _sent_to(make_house, arena, parser, "living room",
                             "find a waving person in the living room")
    p.find_any_person(memory)
    assert p.person_of_interest_found(memory)
    assert world.path == ["living room", "couch"]
    world, memory = _sent_to(make_house, arena, parser, "bedroom", "how many people in the bedroom are men")
    p.count_ppl_with_attr(memory)
    assert memory.count == 1 and world.path == ["bedroom", "bed", "desk", "nightstand"]


def test_a_search_at_a_location_is_one_look(make_house, arena, parser):
    world, memory = _sent_to(make_house, arena, parser, "sink", "bring me the coke from the sink")
    p.search_for_catobj(memory)
    assert p.catobj_found(memory) and world.path == ["sink"]
    world, memory = _sent_to(make_house, arena, parser, "counter", "bring me the coke from the counter")
    p.search_for_catobj(memory)
    assert not p.catobj_found(memory) and world.path == ["counter"]


def test_a_room_search_stops_when_cancelled(make_house, arena, parser):
    from taig_core import CancelToken
    world, memory = _sent_to(make_house, arena, parser, "kitchen", "find the coke in the kitchen")
    token = CancelToken()
    token.cancel()
    p.search_for_catobj(memory, token=token)
    assert world.path == ["kitchen"] and not p.catobj_found(memory)


def test_at_the_commands_beacon_only_the_people_there_count(make_house, arena, parser):
    world = make_house()
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse("tell me the pose of the person at the bookcase")
    p.queue_subtask_statement(memory)
    p.go_to_location(memory)
    p.find_person_in_place(memory)
    assert not p.person_found(memory)  # Robin sits on the couch, not at the bookcase
    memory.last_question_frame = parser.parse("tell me the pose of the person at the couch")
    p.queue_subtask_statement(memory)
    p.go_to_location(memory)
    p.find_person_in_place(memory)
    assert [q.key for q in memory.found_people] == ["Robin"]


def test_a_helper_is_anyone_in_the_room(make_house, arena, parser):
    world = make_house(location="sink")
    memory = gpsr_memory(world, arena)
    memory.last_question_frame = parser.parse("bring me the apple from the counter")
    p.queue_subtask_statement(memory)
    p.go_to_location(memory)
    p.find_person_in_place(memory)
    assert [q.key for q in memory.found_people] == ["Robin"]  # at the sink, still a helper
