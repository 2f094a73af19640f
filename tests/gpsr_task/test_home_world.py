"""The home world: the default arena's map and scenarios load, a map or scenario entry that
does not fit is named, and the PyBullet house holds what they say (headless, DIRECT)."""
from __future__ import annotations

import math
from collections import Counter

import pybullet as p
import pytest
import yaml

from sim_robots.tasks.gpsr.house import HouseWorld, wall_segments
from sim_robots.tasks.gpsr.house_map import MapError, default_map_path, load_house_map
from sim_robots.tasks.gpsr.scenario import ScenarioError, load_scenario, scenarios_dir


def _edited_map(tmp_path, edit):
    data = yaml.safe_load(default_map_path().read_text(encoding="utf-8"))
    edit(data)
    path = tmp_path / "map.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def test_the_default_map_places_every_room_location_and_object(arena, house_map):
    assert set(house_map.rooms) == set(arena.rooms)
    assert set(house_map.places) == {loc.name for loc in arena.locations}
    assert set(house_map.objects) == {o.name for o in arena.objects}
    for place in house_map.places.values():
        assert house_map.room_at(*place.pose[:2]) == place.room
    assert house_map.room_at(*house_map.start_pose[:2]) == house_map.start_room


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["locations"]["couch"].update(pose=[5.5, 7.5, 0.0]),
     r"location 'couch': its footprint reaches \(6\.50, 7\.05\), outside its room 'living room'"),
    (lambda d: d["rooms"].pop("bathroom"), r"rooms: the arena's room 'bathroom' is not placed"),
    (lambda d: d["rooms"].update(attic=[0, 8, 2, 10]), r"room 'attic': not a room of the arena"),
    (lambda d: d["rooms"].update(bathroom=[9.0, 4.0, 12.0, 8.0]),
     r"room 'bathroom': overlaps room 'bedroom'"),
    (lambda d: d["doors"][0].update(at=[3.0, 2.0]),
     r"door 0: a 1 m door at \(3, 2\) is not in a wall that 'corridor' and 'kitchen' share"),
    (lambda d: d["locations"].pop("sink"), r"locations: the arena's location 'sink' is not placed"),
    (lambda d: d["locations"]["bed"].pop("spot"),
     r"location 'bed': a beacon needs a spot \[x, y\] where a person waits"),
    (lambda d: d["locations"]["couch"].update(spot=[2.5, 7.5]),
     r"location 'couch': spot \[2\.5, 7\.5\] is on the 'side table'"),
    (lambda d: d["objects"].pop("apple"), r"objects: the arena's object 'apple' is not placed"),
    (lambda d: d["objects"]["apple"].update(mass=0), r"object 'apple' mass: every value must"),
    (lambda d: d["start"].update(pose=[5.0, 1.0, 0.0]), r"start: pose .* outside room 'corridor'"),
    (lambda d: d["doors"].pop(5),  # the only door of the bathroom
     r"room 'bathroom': has no door, so the robot could not enter it"),
    (lambda d: d.update(doors=[x for x in d["doors"] if "bedroom" not in x["rooms"]]),
     r"room 'bedroom': has no door"),
    (lambda d: d["doors"].__setitem__(4, {"rooms": ["bedroom", "bathroom"], "at": [10.0, 6.0],
                                         "width": 1.0}),
     r"room 'bedroom': has no way in from the start room 'corridor' through the doors"),
])
def test_a_map_entry_that_does_not_fit_is_named(edit, message, arena, tmp_path):
    with pytest.raises(MapError, match=message):
        load_house_map(arena, _edited_map(tmp_path, edit))


def test_two_people_at_one_beacon_are_refused_with_both_names(arena, tmp_path):
    people = [{"name": "Robin", "gender": "female", "shirt": "red", "pose": "sitting",
               "gesture": "waving", "location": "couch"},
              {"name": "James", "gender": "male", "shirt": "blue", "pose": "standing",
               "gesture": "none", "location": "couch"}]
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"taig_gpsr_scenario": 1, "people": people, "objects": {},
                                    "absent": []}), encoding="utf-8")
    with pytest.raises(ScenarioError, match=r"person 'James': James and Robin both stand at "
                                            r"the couch, and a beacon has room for one person"):
        load_scenario(arena, path)


def test_scenarios_place_people_and_move_objects(arena):
    one = load_scenario(arena, "episode_1")
    two = load_scenario(arena, scenarios_dir() / "episode_2.yaml")
    assert [(q.name, q.pose, q.location) for q in one.people][:2] == [
        ("Robin", "sitting", "couch"), ("James", "standing", "counter")]
    assert one.object_locations["apple"] == "dining table"  # moved
    assert one.object_locations["pear"] == "counter"  # at its default location
    assert "tray" not in one.object_locations
    assert {q.name for q in one.people}.isdisjoint({q.name for q in two.people})
    assert next(q for q in two.people if q.name == "Robert").answers is False


@pytest.mark.parametrize("person, message", [
    ({"name": "Zed"}, r"person 0: name 'Zed' is not one of"),
    ({"gender": "male"}, r"person 'Robin': gender 'male' is not Robin's: the arena lists "
                         r"Robin as female"),
    ({"location": "fridge"}, r"person 'Robin': location \(a beacon\) 'fridge' is not one of"),
    ({"pose": "dancing"}, r"pose 'dancing' is not one of sitting, standing, lying"),
    ({"shirt": "plaid"}, r"person 'Robin': clothes colour 'plaid' is not one of blue, yellow"),
    ({"shirt": None, "clothes": "red kilt"}, r"type of clothes 'kilt' is not one of t shirt"),
    ({"shirt": None, "clothes": "plaid shirt"}, r"clothes 'plaid shirt' do not start with a "
                                                r"colour of the arena \(blue, yellow"),
    ({"shirt": None, "clothes": {"colour": "red"}}, r"clothes must be a colour and a type"),
    ({"clothes": "red shirt"}, r"give clothes or shirt, not both"),
    ({"helpful": "maybe"}, r"helpful must be true or false"),
])
def test_a_scenario_entry_that_does_not_fit_is_named(person, message, arena, tmp_path):
    entry = {"name": "Robin", "gender": "female", "shirt": "red", "pose": "sitting",
             "gesture": "waving", "location": "couch", **person}
    entry = {k: v for k, v in entry.items() if v is not None or k != "shirt"}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"taig_gpsr_scenario": 1, "people": [entry],
                                    "objects": {}, "absent": []}), encoding="utf-8")
    with pytest.raises(ScenarioError, match=message):
        load_scenario(arena, path)


def test_walls_are_merged_and_cut_at_the_doors(house_map):
    segments = wall_segments(house_map)
    on_x2 = sorted((a[1], b[1]) for a, b in segments if a[0] == b[0] == 2.0)
    assert on_x2 == [(0.0, 1.5), (2.5, 5.5), (6.5, 8.0)]  # one wall, two doors


def test_the_house_holds_walls_furniture_objects_and_people(arena, house_map):
    scenario = load_scenario(arena, "episode_1")
    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        kinds = Counter(b.kind for b in house.bodies.values())
        assert kinds == {"wall": len(wall_segments(house_map)), "furniture": 14,
                         "object": len(scenario.object_locations), "person": 4}
        for obj, where in scenario.object_locations.items():
            assert house.where_is(obj) == where, obj
            top = house_map.places[where].size[2]
            assert house.position(house.body_of("object", obj))[2] > top
        robin = house.position(house.body_of("person", "Robin"))
        assert house_map.room_at(*robin[:2]) == "living room"
        mary = house.body_of("person", "Mary")
        _, quat = p.getBasePositionAndOrientation(mary, physicsClientId=house.client)
        assert math.isclose(abs(p.getEulerFromQuaternion(quat)[1]), math.pi / 2, abs_tol=1e-3)
        with pytest.raises(KeyError, match="no object called 'tray'"):
            house.body_of("object", "tray")
        client = house.client
    assert not p.isConnected(client)


def test_another_scenario_is_another_episode(arena, house_map):
    with HouseWorld(arena, house_map, load_scenario(arena, "episode_2"),
                    renderer="tiny") as house:
        assert house.where_is("teddy bear") == "couch"
        assert {b.name for b in house.bodies.values() if b.kind == "person"} == {
            "Charlie", "Linda", "Robert"}
