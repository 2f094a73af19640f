"""The ``location`` frameset is the frame parser's (:mod:`sim_robots.tasks.gpsr.language.location`): the
robot over ROS hears it on ``speech/frame`` like the other framesets, and the frame_parser node
switches to it without a warning."""
from __future__ import annotations

from sim_robots.tasks.gpsr.language.frame_parser_node import frameset_problem
from taig_interfaces_py import Frame


def test_the_parser_reads_a_location_or_a_room_from_an_answer(parser):
    assert "location" in parser.framesets
    assert parser.parse("she is at the bed", "location") == Frame(
        frame="location", raw="she is at the bed", parameters={"beacon": "bed"})
    assert parser.parse("somewhere in the living room", "location").parameters == {
        "room": "living room"}
    assert parser.parse("I have no idea", "location").frame is None


def test_the_frame_parser_node_serves_the_location_frameset():
    assert frameset_problem("location") is None
    assert "unknown frameset 'gossip'" in frameset_problem("gossip")
