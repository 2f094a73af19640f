"""The GPSR house's wire messages (Detections, HouseTruth) and its endpoint table."""
from __future__ import annotations

import json

import pytest

from sim_robots.tasks.gpsr import topics
from taig_interfaces_py import (
    DetectedObject,
    DetectedPerson,
    Detections,
    HouseObject,
    HousePerson,
    HouseTruth,
    WireError,
    decode,
    encode,
)


def _detections() -> Detections:
    return Detections(
        stamp=12.5, pose=(1.0, 2.0, 0.5),
        objects=(DetectedObject("coke", "drinks", (1.5, 2.2, 0.8), (0.07, 0.07, 0.12), 0.35),),
        people=(DetectedPerson("alex", "male", "standing", "waving", "red", [3, 1, 0.9],
                               clothes="t shirt"),
                DetectedPerson("sam", "female", "sitting", None, None, [4, 1, 0.6])))


def _truth() -> HouseTruth:
    return HouseTruth(
        seq=3, stamp=40.0, robot_pose=(0.0, 0.0, 0.0), robot_room="corridor",
        start_room="corridor", rooms={"kitchen table": "kitchen"},
        objects=(HouseObject("coke", "drinks", "kitchen table", "kitchen", (1, 2, 0.8),
                             (0.07, 0.07, 0.12), 0.35),
                 HouseObject("apple", "fruits", None, None, (1, 2, 0.0), (0.08, 0.08, 0.08),
                             0.2)),
        people=(HousePerson("Alex", "kitchen table", "kitchen", (3, 1, 0), "male", "standing",
                            None, "red", following=True, clothes="jacket"),),
        held={"apple": "Alex", "the operator's object": "operator"}, operator_room="kitchen",
        spoken_to=("Alex", "Alex"))


def test_detections_and_truth_round_trip_through_the_wire():
    for message in (_detections(), _truth()):
        back = decode(encode(message), type(message))
        assert back == message
    body = json.loads(encode(_detections()))["body"]
    assert set(body["people"][0]) == {"key", "gender", "pose", "gesture", "shirt_colour",
                                      "position", "clothes"}  # never a name
    back = decode(encode(_detections()))
    assert back.people[0].position == (3.0, 1.0, 0.9)
    assert (back.people[0].shirt_colour, back.people[0].clothes) == ("red", "t shirt")
    assert (back.people[1].shirt_colour, back.people[1].clothes) == (None, None)  # none read


@pytest.mark.parametrize("build, problem", [
    (lambda: Detections(stamp=-1.0, pose=(0, 0, 0)), "stamp must be"),
    (lambda: Detections(stamp=0.0, pose=(0, 0)), "pose must be 3 finite numbers"),
    (lambda: Detections(stamp=0.0, pose=(0, float("nan"), 0)), "pose must be 3 finite"),
    (lambda: DetectedObject("coke", "drinks", (0, 0, 0), (0, 1, 1), 0.3), "size must be positive"),
    (lambda: DetectedObject("", "drinks", (0, 0, 0), (1, 1, 1), 0.3), "name must be"),
    (lambda: DetectedPerson("k", "male", "standing", "", "red", (0, 0, 0)), "gesture must be"),
    (lambda: DetectedPerson("k", "male", "standing", None, "red", (0, 0, 0), clothes=" "),
     "clothes must be a non-empty string or null"),
    (lambda: DetectedPerson("k", "male", "standing", None, "", (0, 0, 0)),
     "shirt_colour must be a non-empty string or null"),
    (lambda: DetectedPerson("k", "male", "standing", None, None, (0, 0, 0), clothes="shirt"),
     r"clothes \(a type\) needs a shirt_colour"),
    (lambda: HousePerson("A", "sofa", "lounge", (0, 0, 0), "male", "standing", None, None,
                         clothes="coat"), r"clothes \(a type\) needs a shirt_colour"),
    (lambda: HouseTruth(seq=0, stamp=0.0, robot_pose=(0, 0, 0), robot_room=None,
                        start_room="corridor", spoken_to=("",)), "spoken_to entry must be"),
    (lambda: HouseObject("coke", "drinks", "table", None, (0, 0, 0), (1, 1, 1), 1.0),
     "placement and room are given together"),
    (lambda: HouseTruth(seq=0, stamp=0.0, robot_pose=(0, 0, 0), robot_room=None,
                        start_room="corridor", people=(_truth().people[0],) * 2),
     "person names must be unique"),
    (lambda: HouseTruth(seq=0, stamp=0.0, robot_pose=(0, 0, 0), robot_room=None,
                        start_room="corridor", objects=_truth().objects, held={"coke": "Alex"}),
     "a held object lies on no placement"),
    (lambda: HouseTruth(seq=0, stamp=0.0, robot_pose=(0, 0, 0), robot_room=None,
                        start_room="corridor", held={"coke": ""}), "held must map objects"),
    (lambda: HouseTruth(seq=0, stamp=0.0, robot_pose=(0, 0, 0), robot_room=None,
                        start_room="corridor", operator_room=" "), "operator_room must be"),
])
def test_invariants_are_checked_however_the_message_is_made(build, problem):
    with pytest.raises(ValueError, match=problem):
        build()


def test_the_wire_refuses_a_broken_house_truth_with_the_field():
    body = json.loads(encode(_truth()))
    body["body"]["objects"][0]["mass"] = "heavy"
    with pytest.raises(WireError, match=r"invalid house_truth field objects\[0\]\.mass"):
        decode(json.dumps(body), HouseTruth)
    with pytest.raises(WireError, match="unexpected message type 'house_truth'"):
        decode(encode(_truth()), Detections)


def test_house_endpoints_are_unique_relative_and_typed():
    names = [e.name for e in topics.HOUSE_ENDPOINTS]
    assert len(set(names)) == len(names)
    assert [n for n in names if n.startswith("/")] == ["/clock"]  # what ROS time sources read
    assert topics.CLOCK.resolve("/pepper") == "/clock"
    assert topics.DETECTIONS.payload is Detections and topics.HOUSE_TRUTH.payload is HouseTruth
    assert topics.HOUSE_TRUTH.qos.durability == "transient_local"
    assert topics.ODOM.resolve("/pepper") == "/pepper/odom"
