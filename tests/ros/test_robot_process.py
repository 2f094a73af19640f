"""The composed robot process: ``primitive_server --ros-args -p dialogue:=true``.

One process holds the robot's primitive server and its interactive manager (one spinning
thread); the manager uses the server's library and memory objects directly. An executor runs
in its own process against the same server over DDS, and a second robot's server (baxter) in
another. Every wait is an event wait with a timeout; no test measures time.
"""
from __future__ import annotations

import pytest
from ros_fleet import BAXTER, MEMORY, PEPPER, START_TIMEOUT, make_fleet

from taig_interfaces_py import names

pytestmark = pytest.mark.ros


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    """The robot process in ``<ns>`` (fake pepper with its dialogue), an executor in ``<ns>``
    over it, and a fake baxter server in ``<ns>/baxter``."""
    f = make_fleet(tmp_path_factory.mktemp("robot"))
    f.probe.watch_said(f.ns)
    f.probe.watch_said(f"{f.ns}/baxter")
    f.start("robot", "primitive_server", namespace=f.ns, params={
        "library": PEPPER, "memory": MEMORY, "dialogue": True,
        "dialogue.graph_dir": str(f.graph_dir), "dialogue.call_timeout": 120})
    f.server("baxter", f"{f.ns}/baxter", BAXTER)
    f.start("executor", "executor", namespace=f.ns, params={
        "library": f.ns, "graph_dir": str(f.graph_dir), "call_timeout": 3.0})
    f.ready_or_stopped(dialogue=True)
    yield f
    codes = f.stop_all()
    assert all(code == 0 for code in codes.values()), f"unclean exits {codes}\n{f.logs()}"


def _said(fleet, ns: str = "") -> list[str]:
    return fleet.probe.said[fleet.ns + ns]


def _node_names(fleet, topic: str, publishers: bool = True) -> set[str]:
    node = fleet.probe.node
    infos = (node.get_publishers_info_by_topic(topic) if publishers
             else node.get_subscriptions_info_by_topic(topic))
    return {info.node_name for info in infos}


def test_an_utterance_runs_the_primitive_on_the_servers_own_memory(robot):
    said = _said(robot)
    assert robot.probe.say("say hello there") == ["Executed 'say 'hello there''."]
    assert robot.probe.wait_for(lambda: "pepper: hello there" in said, 30.0)
    # greet is matched by functions: remotely that takes round trips on library/match
    assert robot.probe.say("greet Zoe") == ["Executed 'greet Zoe'."]
    assert robot.probe.wait_for(lambda: "pepper: Hello Zoe, nice to meet you!" in said, 30.0)
    # the dialogue's state is the memory the executor's graphs see: one memory per robot
    assert robot.probe.say("set the counter to 2") == ["Executed 'set the counter to 2'."]
    status = robot.run_until_done("count")  # counts from 0 to 5 on the server's memory
    assert status.last_outcome == "completed", status
    assert robot.probe.say("is the counter less than 6") == [
        "the counter is less than 6: yes."]
    assert robot.probe.say("is the counter less than 5") == [
        "the counter is less than 5: no."]
    # and none of it went over DDS: the manager neither calls nor matches on the server's topics
    for endpoint in (names.LIBRARY_CALL, names.LIBRARY_MATCH):
        topic = endpoint.resolve(robot.ns)
        assert "interactive_manager" not in _node_names(robot, topic), topic
    assert "executor" in _node_names(robot, names.LIBRARY_CALL.resolve(robot.ns))


def test_stop_cancels_a_long_local_primitive_while_remote_calls_are_served(robot):
    said = _said(robot)
    probe = robot.probe
    with probe._cond:
        start = len(probe.replies)
    probe.publish_text(f"{robot.ns}/dialogue/utterance", "sleep 60")
    # the manager's primitive sleeps in the robot process; the executor's calls are served
    status = robot.run_until_done("count")
    assert status.last_outcome == "completed", status
    assert probe.wait_for(lambda: "pepper: counted" in said, 10.0)
    with probe._cond:
        assert len(probe.replies) == start, probe.replies[start:]  # still sleeping
    replies = probe.say("stop", replies=2, timeout=20.0)
    assert replies is not None, robot.logs()
    assert replies[0].startswith("I tried to sleep 60 seconds, but it failed"), replies
    assert "stopped from dialogue" in replies[0] and "stopped early" in replies[0], replies
    assert replies[1] == "Stopping sleep 60 seconds.", replies
    assert probe.say("say awake") == ["Executed 'say 'awake''."]
    assert probe.say("stop") == ["Nothing is running."]


def test_a_failing_local_primitive_is_answered_with_its_reason(robot):
    reply = robot.probe.say("fail badly")
    # Table B.1's exec_prim_fail first, then the reason
    assert reply and reply[0].startswith(
        "Could not find or run primitive fail. I tried to Raise an error"), reply
    assert "RuntimeError: badly" in reply[0] and "in this process" in reply[0], reply


def test_a_library_switch_away_from_the_local_namespace_goes_remote(robot):
    im = f"{robot.ns}/interactive_manager"
    baxter_said = _said(robot, "/baxter")
    assert robot.probe.set_parameter(im, "library", f"{robot.ns}/baxter").successful
    try:
        assert robot.probe.say("greet Max") == ["Executed 'greet Max'."]
        assert robot.probe.wait_for(lambda: "baxter: Greetings, Max." in baxter_said, 30.0)
        # remote now: the manager calls baxter's server over DDS
        call_topic = names.LIBRARY_CALL.resolve(f"{robot.ns}/baxter")
        assert "interactive_manager" in _node_names(robot, call_topic)
    finally:
        assert robot.probe.set_parameter(im, "library", robot.ns).successful
    said = _said(robot)
    assert robot.probe.say("greet Ann") == ["Executed 'greet Ann'."]
    assert robot.probe.wait_for(lambda: "pepper: Hello Ann, nice to meet you!" in said, 30.0)


def test_teaching_by_dialogue_in_the_robot_process(robot):
    said = _said(robot)
    robot.teach_and_run("welcome", "welcome", [("greet Bob", "I should greet Bob?"),
                                                ("say bye", "I should say 'bye'?")])
    assert robot.probe.wait_for(lambda: "pepper: bye" in said, 30.0)


def test_bad_dialogue_parameters_stop_the_robot_process_with_the_reason(tmp_path):
    fleet = make_fleet(tmp_path)
    try:
        process = fleet.start("robot", "primitive_server", namespace=fleet.ns, params={
            "library": PEPPER, "memory": MEMORY, "dialogue": True,
            "dialogue.graph_dir": str(fleet.graph_dir), "dialogue.call_timeout": "soon"})
        assert process.process.wait(START_TIMEOUT) == 2
        assert "parameter 'dialogue.call_timeout' must be a float, got 'soon'" in \
            process.output(), process.log()
    finally:
        fleet.stop_all()
