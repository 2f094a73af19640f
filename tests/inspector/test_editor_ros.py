"""The live inspector's editor takes its palette from the robot's ``library/description``
(issue 20, item 1). An InspectorNode in this process, on a domain of its own, beside a
publisher that stands in for the robot's primitive server."""
from __future__ import annotations

import uuid

import pytest

from taig_ros.testing.waiting import wait_for

pytestmark = pytest.mark.ros

PEPPER = "taig_ros.testing.fake_robots:FakePepperLibrary"


def test_the_palette_is_the_live_library_description(ros_context, tmp_path):
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from std_msgs.msg import String

    from taig_interfaces_py import encode, names
    from taig_ros.runtime import SpinThread  # deferred: rclpy only when the test runs
    from taig_ros.tools.inspector.edit import describe
    from taig_ros.tools.inspector.ros_side import InspectorNode  # deferred: as above
    from taig_ros.tools.inspector.server import InspectorServer

    ns = f"/ed{uuid.uuid4().hex[:8]}"
    inspector = stand_in = spin = None
    try:
        inspector = InspectorNode(context=ros_context, parameter_overrides=[
            Parameter("executor_ns", value=ns), Parameter("robot_ns", value=f"{ns}/pepper"),
            Parameter("graph_dir", value=str(tmp_path)), Parameter("camera_rate", value=0.0)])
        server = InspectorServer(inspector)
        assert server.editor.palette()["library"] is None
        assert f"{ns}/pepper/library/description" in server.editor.palette()["source"]
        stand_in = Node("stand_in", context=ros_context)
        spin = SpinThread([inspector, stand_in], context=ros_context)
        publisher = stand_in.create_publisher(  # latched, as the primitive server publishes
            String, f"{ns}/pepper/{names.LIBRARY_DESCRIPTION.name}",
            names.LIBRARY_DESCRIPTION.qos.to_profile())
        publisher.publish(String(data=encode(describe(PEPPER))))
        wait_for(lambda: inspector.library_description is not None, 20,
                 "the inspector to hear the library description")
        palette = server.editor.palette()
        assert palette["library"]["name"] == "Fake_Pepper_Library"
        assert "counter_less" in {p["pid"] for p in palette["library"]["primitives"]}
        status, body = server.editor.save({"name": "hello", "hash": None, "graph": {
            "nodes": [{"type": "ACTION", "pid": "say", "args": ["hi"]}]}})
        assert status == 200 and (tmp_path / "hello.yaml").is_file(), body
    finally:
        if spin is not None:
            spin.stop()
        for node in (inspector, stand_in):
            if node is not None:
                node.destroy_node()
