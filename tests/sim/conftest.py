"""Fixtures of the simulation tests: worlds, and node processes under the supervisor."""
from __future__ import annotations

import numpy  # noqa: F401 - the pybullet wheel needs numpy imported first
import pytest

pytest.importorskip("pybullet")


@pytest.fixture
def out_dir(tmp_path):
    """Where a test's nodes write logs and pictures."""
    path = tmp_path / "out"
    path.mkdir()
    return path


class SimListener:
    """A spun rclpy node beside a simulator: ``keep`` appends a message to a list under one
    condition, ``wait`` blocks (with a timeout) until a predicate over the lists holds."""

    def __init__(self) -> None:
        import threading
        from contextlib import ExitStack

        import rclpy

        from taig_ros.runtime import SpinThread
        from taig_ros.testing.context import ros_context

        self._stack = ExitStack()
        self.context = self._stack.enter_context(ros_context())
        self.node = rclpy.create_node("sim_listener", context=self.context)
        self.changed = threading.Condition()
        self._spin = SpinThread([self.node], context=self.context)

    def keep(self, into: list, value) -> None:
        with self.changed:
            into.append(value)
            self.changed.notify_all()

    def wait(self, predicate, timeout: float = 30.0, what=None):
        """``predicate()``'s first truthy value; fails the test (naming ``what()``) when
        none comes within ``timeout``."""
        from taig_ros.testing.waiting import wait_for

        return wait_for(predicate, timeout, what, changed=self.changed)

    def close(self) -> None:
        self._spin.stop()
        self.node.destroy_node()
        self._stack.close()


@pytest.fixture
def pepper_sim(out_dir):
    """The simulated Pepper at its table (``robot_sim`` under the supervisor) and a
    :class:`SimListener` beside it."""
    from sim_robots.tasks.matching_game.runner import game_node_specs
    from taig_ros.tools.supervisor import Supervisor

    sim = game_node_specs("pepper", seed=3, out_dir=str(out_dir))[0]
    with Supervisor(out_dir / "logs", handle_signals=False) as supervisor:
        supervisor.start(sim)
        listener = SimListener()
        try:
            yield listener
        finally:
            listener.close()
