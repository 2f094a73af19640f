"""Fixtures of the recipe tests: node processes under the supervisor, in this test process's
ROS domain, able to import this directory's modules; and a client node of this process."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="module")
def supervisor(tmp_path_factory):
    """A supervisor whose nodes run in this process's ROS domain with this directory on their
    module path, so ``library:=recipe_library:CounterLibrary`` imports there as it does here
    (a product module is importable already)."""
    from taig_ros.testing.context import process_domain
    from taig_ros.tools.supervisor import Supervisor

    path = os.pathsep.join(p for p in (str(HERE), os.environ.get("PYTHONPATH", "")) if p)
    with Supervisor(tmp_path_factory.mktemp("logs"), domain_id=process_domain(),
                    env={"PYTHONPATH": path}, stop_timeout=10.0,
                    handle_signals=False) as running:
        yield running


@pytest.fixture(scope="module")
def client_node():
    """An rclpy node of this process in the same domain, spun on its own thread."""
    pytest.importorskip("rclpy")
    import rclpy

    from taig_ros.runtime import SpinThread
    from taig_ros.testing.context import ros_context

    with ros_context() as context:
        node = rclpy.create_node("recipe_client", context=context)
        spin = SpinThread([node], context=context)
        try:
            yield node
        finally:
            spin.stop()
            node.destroy_node()
