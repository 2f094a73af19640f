"""Issue 19 item 9: a NUL inside a ROS string is refused where text enters, never cut silently.

rclpy ends a string at its first NUL, so ``bring me\\0 an apple`` (sent by any publisher that
writes the whole string, here as raw CDR bytes) used to be parsed as "bring me" by the frame
parser and heard as "bring me" by the dialogue. Both now see the whole text and refuse it.
"""
from __future__ import annotations

import struct
import time

import pytest

from taig_ros.testing.waiting import wait_for

pytestmark = pytest.mark.ros


def _cdr(text: str) -> bytes:
    """A serialized std_msgs/String holding ``text`` whole (NULs included)."""
    data = text.encode("utf-8") + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(data)) + data


def test_the_frame_parser_refuses_a_sentence_holding_a_nul(frame_parser):
    supervisor, client = frame_parser
    with client.cond:
        start = len(client.frames)
    client.text.publish(_cdr("bring me\0 an apple"))
    client.text.publish(client.String(data="bring me an apple"))
    frames = client.wait_frames(start + 2, 60.0)[start:]
    assert len(frames) == 2, frames
    refused, parsed = frames
    assert refused.raw == "bring me\0 an apple" and refused.frame is None, refused
    assert parsed.raw == "bring me an apple" and parsed.frame is not None, parsed
    managed = supervisor.processes["frame_parser"]
    wait_for(lambda: "NUL character at position 8" in managed.output(), 20.0,
             lambda: f"the frame parser to log the NUL\n{managed.log_tail()}")


@pytest.fixture(scope="module")
def fleet(tmp_path_factory):
    """A fake pepper server, an executor and an interactive manager (as tests/ros)."""
    from tests.fleet import dialogue_fleet

    f = dialogue_fleet(tmp_path_factory.mktemp("fleet"))
    yield f
    f.stop_all_cleanly()


def test_the_dialogue_refuses_an_utterance_holding_a_nul(fleet):
    from taig_interfaces_py import BURST
    from taig_ros.transport.endpoints import wait_for_reader

    probe = fleet.probe
    publisher = probe.node.create_publisher(probe._String, f"{fleet.ns}/dialogue/utterance",
                                            BURST.to_profile())
    assert wait_for_reader(publisher, time.time() + 20)
    with probe._cond:
        start = len(probe.replies)
    publisher.publish(_cdr("say hello\0 world"))
    assert probe.wait_for(lambda: len(probe.replies) > start, 30.0), fleet.logs()
    with probe._cond:
        reply = probe.replies[start]
    assert reply.startswith("Sorry, I cannot read that: it holds a NUL character at position 9")
    assert probe.say("say hello world") == ["Executed 'say 'hello world''."]
    probe.node.destroy_publisher(publisher)
