"""Shared fixtures of the GPSR task tests: the library, store, house map and planner (built
once), a small house scenario for the fake world, and the PyBullet house of episode 1. The arena
and its parser come from tests/conftest.py."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr.fake_world import FakeObject, FakePerson, FakeWorld
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.library import GpsrLibrary, gpsr_memory
from sim_robots.tasks.gpsr.navigation import Planner
from sim_robots.tasks.gpsr.store import gpsr_store


@pytest.fixture(scope="session")
def library():
    return GpsrLibrary()


@pytest.fixture(scope="session")
def store():
    return gpsr_store()


@pytest.fixture(scope="session")
def house_map(arena):
    return load_house_map(arena)


@pytest.fixture(scope="session")
def planner(house_map):
    return Planner(house_map)


def small_house(arena, parser, operator=(), replies=(), **person):
    """Two fruits on the kitchen counter, a can on the sink, Robin sitting on the couch."""
    robin = dict(name="Robin", gender="female", location="couch", pose="sitting",
                 gesture="waving", shirt_colour="red")
    robin.update(person)
    return FakeWorld(
        arena, parser, operator=list(operator), operator_replies=list(replies),
        objects=[FakeObject("apple", "fruit", "counter", size=(0.08, 0.08, 0.08), mass=0.2),
                 FakeObject("orange", "fruit", "counter", size=(0.1, 0.1, 0.1), mass=0.25),
                 FakeObject("coke", "drink", "sink", size=(0.07, 0.07, 0.12), mass=0.35)],
        people=[FakePerson(**robin),
                FakePerson("James", "male", "bed", pose="lying", shirt_colour="green")])


@pytest.fixture(scope="session")
def open_episode_house(arena, house_map):
    """``with open_episode_house() as world``: the PyBullet house of episode_1 (tiny renderer);
    each module chooses how long its house lives."""
    from sim_robots.tasks.gpsr.house import HouseWorld
    from sim_robots.tasks.gpsr.scenario import load_scenario

    return lambda: HouseWorld(arena, house_map, load_scenario(arena, "episode_1"),
                              renderer="tiny")


@pytest.fixture
def make_house(arena, parser):
    """``make_house(operator=[...], replies=[...], **robin's settings)``: a fresh
    :func:`small_house`."""
    return lambda operator=(), replies=(), **person: small_house(arena, parser, operator,
                                                                 replies, **person)


@pytest.fixture
def house(make_house, arena):
    world = make_house()
    return world, gpsr_memory(world, arena)
