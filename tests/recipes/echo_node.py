"""A new node, written by following docs/recipes.md, *A new node*: ``echo``.

::

    python echo_node.py --ros-args -r __ns:=/demo -p prefix:=heard-

Topics, relative to the namespace: ``ask`` (std_msgs/String, in) is answered on ``answer``
(std_msgs/String, out) with ``prefix`` + the text. A ``prefix`` that is not text, or is
longer than 40 characters, ends the process at start-up with status 2 and the reason.
"""
from __future__ import annotations

import sys
from typing import Any

from taig_interfaces_py import names
from taig_ros.transport.endpoints import LeanNode


class EchoNode(LeanNode):
    """The node: one parameter, one subscription, one publisher."""

    def __init__(self) -> None:
        from std_msgs.msg import String

        super().__init__("echo")
        self._String = String
        self.prefix = self.declare_parameter("prefix", "echo: ").value
        if not isinstance(self.prefix, str) or len(self.prefix) > 40:
            raise ValueError(f"parameter 'prefix' must be text of 40 characters at most, "
                             f"got {self.prefix!r}")
        qos = names.RELIABLE.to_profile()
        self._answers = self.create_publisher(String, "answer", qos)
        self._asks = self.create_subscription(String, "ask", self._on_ask, qos)
        self.get_logger().info("echo ready")

    def _on_ask(self, msg: Any) -> None:
        self._answers.publish(self._String(data=self.prefix + msg.data))

    def close(self) -> None:
        """Nothing to release beyond the node's own entities (run_node calls this)."""


def main(args: list[str] | None = None) -> int:
    """The console script's entry point (``setup.py``: ``echo = <module>:main``)."""
    from taig_ros.runtime import run_node

    return run_node(EchoNode, args)


if __name__ == "__main__":
    sys.exit(main())
