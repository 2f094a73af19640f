"""The ``frame_parser`` node over real topics: text in, frames out, framesets switched by topic
and by parameter, bad input answered with null frames, a bad arena refused at start-up. (The
node and its client: the ``frame_parser`` fixture of tests/conftest.py.)"""
from __future__ import annotations

import uuid

import pytest

pytest.importorskip("rclpy")

from taig_ros.testing.context import process_domain  # noqa: E402
from taig_ros.testing.frame_client import WAIT  # noqa: E402
from taig_ros.testing.waiting import wait_for  # noqa: E402
from taig_ros.tools.supervisor import NodeSpec, Supervisor, SupervisorError  # noqa: E402

pytestmark = pytest.mark.ros


def test_a_sentence_yields_its_frame(frame_parser):
    _supervisor, client = frame_parser
    frame = client.ask("Robot, bring me the orange from the counter!")
    assert frame is not None, "no frame on speech/frame"
    assert (frame.frame, frame.parameters, frame.incomplete) == (
        "retrieveobjfrom", {"object": "orange", "placement": "counter"}, False)
    frame = client.ask("find the largest apple in the bed")
    assert frame.unexpected == {"room": "bed"} and frame.incomplete


def test_a_chained_command_yields_its_steps_in_order(frame_parser):
    _supervisor, client = frame_parser
    client.frameset.publish(client.String(data="gpsr"))
    text = "take a cup from the counter and deliver it to Robin in the bedroom"
    first = client.ask_until(text, "take_obj")
    assert first is not None and first.parameters == {"object": "cup", "placement": "counter"}
    with client.cond:
        wait_for(lambda: sum(f.raw == text for f in client.frames) >= 2, WAIT,
                 changed=client.cond, what="the chained command's second frame")
        steps = [f for f in client.frames if f.raw == text][-2:]
    assert [(f.frame, f.parameters) for f in steps] == [
        ("take_obj", {"object": "cup", "placement": "counter"}),
        ("deliver_obj", {"object": "cup", "name": "robin", "room": "bedroom"})]


def test_frameset_switches_by_topic_and_by_parameter(frame_parser):
    supervisor, client = frame_parser
    client.frameset.publish(client.String(data="yesno"))
    assert client.ask_until("of course", "yes").frame == "yes"
    assert client.ask("bring me the orange").frame is None  # not a yes/no answer
    client.frameset.publish(client.String(data="gossip"))  # unknown: ignored, still yesno
    assert client.ask_until("nope", "no").frame == "no"
    managed = supervisor.processes["frame_parser"]
    wait_for(lambda: "ignored speech/frameset gossip" in managed.output(), WAIT,
             lambda: f"the node to log that it ignored 'gossip'\n{managed.log_tail()}")
    refused = client.set_parameter("frameset", "gossip")
    assert not refused.successful and "unknown frameset 'gossip'" in refused.reason
    assert client.set_parameter("frameset", "names").successful
    assert client.ask("my name is Robin").parameters == {"name": "robin"}
    client.frameset.publish(client.String(data="gpsr"))
    assert client.ask_until("bring me the", "retrieveobj").missing == ("object",)


def test_bad_input_gets_a_null_frame_and_the_node_stays_up(frame_parser):
    supervisor, client = frame_parser
    client.frameset.publish(client.String(data="gpsr"))
    # (a NUL cannot be sent: a ROS string ends at it)
    for text in ("", "\x01\x7f\ufffd\u202e!?", "zz " * 5000, "bring " * 100, "\U0001f916 " * 50):
        frame = client.ask(text)
        assert frame is not None and frame.frame is None and frame.raw == text, repr(text[:20])
    supervisor.check()
    assert client.ask_until("meet charlie and guide them", "guidenothing") is not None


def test_the_arena_parameter_reloads_the_vocabulary(frame_parser, tmp_path):
    from tests.gpsr.arenas import TINY, write_arena

    _supervisor, client = frame_parser
    client.frameset.publish(client.String(data="gpsr"))
    assert client.ask_until("bring me the orange", "retrieveobj").parameters == {"object": "orange"}
    refused = client.set_parameter("arena", str(tmp_path / "missing"))
    assert not refused.successful and "not an arena directory" in refused.reason
    assert client.ask("bring me the orange").parameters == {"object": "orange"}  # kept the old
    assert client.set_parameter("arena", str(write_arena(tmp_path / "tiny", TINY))).successful
    assert client.ask("bring me the spatula").parameters == {"object": "spatula"}
    assert client.ask("bring me the orange").unexpected == {"object": "orange"}
    assert client.set_parameter("arena", "").successful  # back to the default arena
    assert client.ask("bring me the orange").parameters == {"object": "orange"}


def test_a_bad_arena_stops_the_node_at_start_up(tmp_path):
    with Supervisor(tmp_path, domain_id=process_domain(),
                    handle_signals=False) as supervisor:
        spec = NodeSpec("bad_arena", "frame_parser", f"/g{uuid.uuid4().hex[:8]}",
                        {"arena": str(tmp_path / "no_such_arena")}, ready_topic="speech/frame",
                        ready_timeout=90.0)
        with pytest.raises(SupervisorError, match="exited with status 2") as info:
            supervisor.start(spec)
        assert "not an arena directory" in str(info.value)
