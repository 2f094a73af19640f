"""Regressions found by the GPSR task benchmark (``benchmarks/gpsr_task_bench.py``, issue 23's
proof): each test is one command the benchmark saw fail, in a house made for it by hand, in
process (the same primitives and house serve it over ROS).

- A person sitting or lying at a table or desk did so on its top, among the objects: no
  viewpoint could see past them, and the robot counted nothing there.
- "Guide Michael", the operator saying he is at the desk: the robot spoke to whoever was
  first in the room (Mary, lying on the bed beside it), who followed instead of him.
"""
from __future__ import annotations

from dataclasses import replace

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

from sim_robots.tasks.gpsr.scenario import Person, load_scenario

pytest.importorskip("pybullet")


def _with(arena, *people: Person, objects: dict[str, str] | None = None):
    """episode_1 with ``people`` added (one at each of their beacons: whoever stood there is
    dropped) and ``objects`` moved."""
    base = load_scenario(arena, "episode_1")
    taken = {q.location for q in people}
    kept = tuple(q for q in base.people if q.location not in taken)
    return replace(base, people=kept + people,
                   object_locations={**base.object_locations, **(objects or {})})


@pytest.mark.parametrize("pose", ["lying", "sitting"])
def test_a_person_at_a_desk_is_not_on_its_top_but_a_person_on_a_bed_is(arena, house_map,
                                                                        pose):
    from sim_robots.tasks.gpsr.house import SEAT_MAX, HouseWorld

    desk, bed = house_map.places["desk"], house_map.places["bed"]
    assert desk.size[2] > SEAT_MAX >= bed.size[2]
    scenario = _with(arena, Person("Jennifer", "female", "red", pose, None, "desk"),
                     Person("Mary", "female", "green", "lying", None, "bed"))
    with HouseWorld(arena, house_map, scenario, renderer="tiny") as house:
        jx, jy, jz = house.position(house.body_of("person", "Jennifer"))
        _, _, mz = house.position(house.body_of("person", "Mary"))
    assert jz < desk.size[2] / 2  # on the floor (or a chair's height), not on the desk top
    assert not desk.covers(jx, jy)
    assert mz > bed.size[2]  # lying on the bed, as before


@pytest.mark.parametrize("robot", ["pepper", "tiago"])
def test_a_person_lying_at_the_desk_does_not_hide_what_is_on_it(arena, parser, house_map,
                                                                planner, robot):
    from sim_robots.tasks.gpsr.episode import run_commands

    scenario = _with(arena, Person("Jennifer", "female", "red", "lying", None, "desk"),
                     objects={"paprika": "desk"})
    (result,) = run_commands(arena, house_map, scenario,
                             ["Tell me how many paprikas at the desk thank you"],
                             parser=parser, planner=planner, robot=robot).commands
    assert result.verdict.success, (result.verdict.why, result.said)
    assert any("found 1 paprika" in line for line in result.said)


def test_a_named_person_is_met_where_the_operator_said_not_whoever_is_first(
        arena, parser, house_map, planner):
    from sim_robots.tasks.gpsr.episode import run_commands

    scenario = _with(arena, Person("Michael", "male", "red", "standing", None, "desk"),
                     Person("Mary", "female", "green", "lying", None, "bed"))
    episode = run_commands(arena, house_map, scenario, ["please robot can you escort michael "
                                                        "please!"],
                           parser=parser, planner=planner)
    (result,) = episode.commands
    assert result.frame.frame == "guidenothing" and result.outcome == "done"
    assert result.verdict.success, (result.verdict.why, result.said)
    assert "Michael was at the desk" in result.verdict.why
