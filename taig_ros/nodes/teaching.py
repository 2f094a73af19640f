"""The graph an interactive manager is being taught, published as it grows.

After each utterance the interactive manager node calls :meth:`TeachingPublisher.update`; while
its dialogue state is building a graph (LEARN_WAITING, CONFIRM_ADD) the graph so far is
published as graph YAML on ``dialogue/teaching`` (latched), and an empty text when teaching
ends, only when it changed. The inspector draws it (closing blocks still open, so a half-taught
loop can be drawn). The graph travels in the graph file format, which every reader of graphs
reads, not as a message type of its own.
"""
from __future__ import annotations

from typing import Any

from std_msgs.msg import String

from taig_core.formats import graph_to_yaml
from taig_core.interactive import IMState
from taig_interfaces_py import names

TEACHING_STATES = frozenset({IMState.LEARN_WAITING, IMState.CONFIRM_ADD})


class TeachingPublisher:
    """Publishes an :class:`~taig_core.InteractiveManager`'s graph under construction."""

    def __init__(self, node: Any) -> None:
        self._pub = node.create_publisher(String, names.DIALOGUE_TEACHING.name,
                                          names.DIALOGUE_TEACHING.qos.to_profile())
        self._last: str | None = None

    def update(self, im: Any) -> None:
        """Publish ``im``'s graph when it is being taught and changed (empty text once not)."""
        graph = getattr(im, "ig", None)
        text = ""
        if getattr(im, "state", None) in TEACHING_STATES and graph is not None:
            if graph.name is None and getattr(im, "ig_name", None):
                graph = graph.copy()
                graph.name = im.ig_name
            text = graph_to_yaml(graph)
        if text != self._last:
            self._last = text
            self._pub.publish(String(data=text))
