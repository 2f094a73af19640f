"""docs/recipes.md, *A new node*, followed once: ``echo_node.py`` (an rclpy node whose ``main``
is :func:`taig_ros.runtime.run_node`) starts under the supervisor, answers on its topic,
stops cleanly when the supervisor stops it (SIGINT), and ends with status 2 and the reason on
a bad parameter."""
from __future__ import annotations

import sys
import threading
import time
import uuid
from pathlib import Path

import pytest

from taig_ros.testing.waiting import wait_for

pytestmark = pytest.mark.ros

ECHO = [sys.executable, str(Path(__file__).resolve().parent / "echo_node.py")]
NS = f"/recipes{uuid.uuid4().hex[:8]}"


def test_the_new_node_starts_answers_and_stops_cleanly(supervisor, client_node):
    from std_msgs.msg import String

    from taig_interfaces_py import names
    from taig_ros.tools.supervisor import NodeSpec
    from taig_ros.transport.endpoints import wait_for_reader

    echo = supervisor.start(NodeSpec("echo", ECHO, NS, {"prefix": "heard-"},
                                     ready_topic="answer", ready_timeout=90.0))
    answers: list[str] = []
    arrived = threading.Condition()

    def on_answer(msg: String) -> None:
        with arrived:
            answers.append(msg.data)
            arrived.notify_all()

    qos = names.RELIABLE.to_profile()
    sub = client_node.create_subscription(String, f"{NS}/answer", on_answer, qos)
    pub = client_node.create_publisher(String, f"{NS}/ask", qos)
    try:
        assert wait_for_reader(pub, time.time() + 30.0), echo.log()
        for text in ("one", "two"):
            pub.publish(String(data=text))
        wait_for(lambda: len(answers) >= 2, 30.0, lambda: f"two answers\n{echo.log()}",
                 changed=arrived)
        assert answers == ["heard-one", "heard-two"]
        assert "echo ready" in echo.log()
    finally:
        client_node.destroy_publisher(pub)
        client_node.destroy_subscription(sub)
    assert supervisor.stop("echo") == 0, echo.log()  # SIGINT: run_node cleans up, status 0


def test_a_bad_parameter_ends_the_new_node_with_the_reason(supervisor):
    from taig_ros.tools.supervisor import NodeSpec, SupervisorError

    with pytest.raises(SupervisorError, match=r"exited with status 2(.|\n)*parameter 'prefix' "
                                              r"must be text of 40 characters at most"):
        supervisor.start(NodeSpec("bad_echo", ECHO, NS + "_bad", {"prefix": "x" * 41},
                                  ready_topic="answer", ready_timeout=90.0))
