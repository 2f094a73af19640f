"""The GPSR primitives on a small scenario: what they perceive, what they queue to say, and
the clear errors of a graph that asks them the impossible."""
from __future__ import annotations

import pytest

from sim_robots.tasks.gpsr import primitives as p
from sim_robots.tasks.gpsr.primitives import GpsrTaskError
from taig_core import CancelToken
from taig_interfaces_py import Frame


def _serve(memory, frame, **parameters):
    memory.last_question_frame = Frame(frame=frame, raw="", parameters=parameters)
    p.queue_subtask_statement(memory)


def test_queue_subtask_statement_reads_the_route_and_the_say_args(house):
    _, memory = house
    _serve(memory, "guide", name="robin", beacon="couch", destination="bed")
    assert memory.subtask.destinations == ["couch", "bed"]
    assert memory.say_args == ["Robin", "couch", "bed"]  # the name as the arena writes it


def test_go_to_location_none_visits_the_route_in_turn_and_start_by_name(house):
    world, memory = house
    _serve(memory, "guide", name="robin", beacon="couch", destination="bed")
    p.go_to_location(memory, None)
    p.go_to_location(memory, None)
    p.go_to_location(memory, "Designated_start")
    p.go_to_location(memory, None)
    assert world.path == ["couch", "bed", "designated_start"]
    assert world.said == ["I do not know where to go."]


def test_go_to_an_unknown_place_says_so_and_stays(house):
    world, memory = house
    p.go_to_location(memory, "The task is done.")
    assert world.path == [] and world.said == [
        "I do not know the place 'The task is done.'. I will stay here."]


def test_a_fired_token_stops_the_move(house):
    world, memory = house
    token = CancelToken()
    token.cancel("halted", "Stop Subtask")
    p.go_to_location(memory, "bed", token=token)
    assert world.path == [] and world.said == []


def test_search_and_count_objects(house):
    world, memory = house
    _serve(memory, "findobjcat", category="fruit", room="kitchen")
    p.go_to_location(memory, None)
    p.search_for_catobj(memory)
    assert p.catobj_found(memory) and p.is_cat(memory)
    assert memory.say_args == ["apple", "fruit", "kitchen"]
    p.count_objcats(memory)
    assert memory.count == 2 and memory.say_args == [2, "fruits", "kitchen"]
    p.search_for_catobj(memory, "banana")
    assert not p.catobj_found(memory) and memory.say_args == ["banana", "kitchen"]


@pytest.mark.parametrize("prop, expected", [("biggest", "orange"), ("lightest", "apple"),
                                            ("tallest", "coke")])
def test_search_extreme_objcat_compares_the_seen_sizes_and_masses(prop, expected, house):
    world, memory = house
    _serve(memory, "findobjcatextreme", obj_property=prop, room="kitchen")
    p.go_to_location(memory, None)
    p.search_extreme_objcat(memory)
    assert p.found_objcat_extreme(memory)
    assert memory.say_args == [prop, expected, "kitchen"]


def test_search_extreme_objcat_refuses_an_unknown_property(house):
    _, memory = house
    with pytest.raises(GpsrTaskError, match="unknown property 'shiniest'"):
        p.search_extreme_objcat(memory, "shiniest")


def test_people_count_attributes_and_names(house):
    world, memory = house
    _serve(memory, "countgp", room="living room", pose="sitting")
    p.go_to_location(memory, None)
    p.count_ppl_with_attr(memory)
    assert memory.say_args == ["1 person", "sitting", "living room"]
    p.find_any_person(memory, None, "lying")
    assert p.person_found(memory) and not p.person_of_interest_found(memory)
    p.report_human_attribute(memory, "shirt colour")
    assert p.human_attr_found(memory) and memory.say_args == ["living room", "red"]
    p.begin_frame_listen(memory, "names")
    assert p.frame_heard(memory)
    p.learn_name_from_frame(memory)
    assert memory.say_args == ["Robin"]


def test_listening_switches_the_frameset_and_forgets_the_last_frame(house):
    world, memory = house
    world.operator_replies.append("the bedroom please")
    p.begin_frame_listen(memory, "location")
    assert memory.frameset == "location"
    assert memory.frame.parameters == {"room": "bedroom"}
    p.begin_frame_listen(memory, "gpsr_category_2")  # the operator gives no command
    assert memory.frameset == "gpsr" and not p.frame_heard(memory)
    with pytest.raises(GpsrTaskError, match="unknown frameset 'gossip'"):
        p.begin_frame_listen(memory, "gossip")


def test_say_with_args_fills_in_order_and_names_a_shortfall(house):
    world, memory = house
    memory.say_args = [2, "apples"]
    p.say_with_args(memory, "I found %d %s. I am looking for %.")
    assert world.said == ["I found 2 apples. I am looking for %."]
    with pytest.raises(GpsrTaskError, match=r"needs 3 argument\(s\), memory has 2"):
        p.say_with_args(memory, "%s %s %s")


def test_button_is_pressed_only_for_a_shown_button(house):
    world, memory = house
    world.press(p.STOP_SUBTASK)
    assert not p.button_is_pressed(memory, p.STOP_SUBTASK)
    world.show_buttons((p.STOP_SUBTASK,))
    world.press(p.STOP_SUBTASK)
    assert p.button_is_pressed(memory, p.STOP_SUBTASK)
    assert not p.button_is_pressed(memory, "Other")


def test_an_optional_placement_left_out_is_the_objects_default_location(house):
    _, memory = house
    _serve(memory, "takeplaceobj", object="apple", destination="bed")
    assert memory.subtask.destinations == ["counter", "bed"]
    assert memory.say_args == ["apple", "counter", "bed"]


def test_not_finding_the_object_still_queues_the_rest_of_the_command(house):
    _, memory = house
    _serve(memory, "deliverobjfrom", placement="sink", object="apple", name="robin",
           beacon="couch")
    p.go_to_location(memory, None)
    p.search_for_catobj(memory)
    assert memory.say_args == ["apple", "sink", "Robin", "couch"]


def test_a_search_at_a_placement_looks_on_that_placement_only(house):
    world, memory = house
    _serve(memory, "count_objcat", category="fruit", placement="sink")
    p.go_to_location(memory, None)
    p.count_objcats(memory)
    assert memory.say_args == [0, "fruits", "sink"]  # the fruits lie on the counter
    p.search_for_catobj(memory, "coke")
    assert p.catobj_found(memory)
