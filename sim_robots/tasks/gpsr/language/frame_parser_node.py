"""``frame_parser``: the GPSR speech-understanding node (thesis section 4.2.2).

Topics, relative to the node's namespace (:mod:`taig_interfaces_py.names`):

``speech/text`` (std_msgs/String, in)
    a heard sentence; each one is answered with one frame, a chained command with one frame
    per step, in order (all with the sentence as ``raw``; pronouns already bound).
``speech/frame`` (std_msgs/String, out)
    the :class:`taig_interfaces_py.Frame` envelope of that sentence in the current frameset.
    Text that matches nothing, or any input that cannot be parsed, gives a frame whose ``frame``
    is null; the node stays up.
``speech/frameset`` (std_msgs/String, in, latched)
    switches the frameset (``gpsr``, ``robocup``, ``yesno``, ``names``, ``questions``,
    ``location``), as
    the thesis's ``begin_frame_listen "yesno"`` primitive does. An unknown name is logged and
    ignored.

Parameters: ``frameset`` (the current frameset; settable at run time, and set by the topic),
``arena`` (the arena directory; empty: the project's ``config/gpsr/arena``; a change reloads
the arena, and a bad arena is refused with the loader's reason, keeping the old one).
A bad arena at start-up ends the process with status 2 and the reason.
"""
from __future__ import annotations

import sys
from typing import Any

from sim_robots.world.ros_main import run
from taig_interfaces_py import names
from taig_ros.nodes.parameters import string_param
from taig_ros.transport.endpoints import envelope_publisher, publish, short
from taig_ros.transport.plain_text import text_problem, text_subscription

from .arena import ArenaError, default_arena_dir, load_arena
from .frames import FRAMESETS, null_frame
from .parser import SERVED_FRAMESETS as SERVED
from .parser import FrameParser


def frameset_problem(name: object) -> str | None:
    """Why the node cannot answer in ``name``, or None when it can."""
    if name in SERVED:
        return None
    return f"unknown frameset {name!r} (known: {', '.join(SERVED)})"


def _build_parser(arena: str) -> FrameParser:
    """A parser of the arena in ``arena`` (empty: the default), every frameset built."""
    parser = FrameParser(load_arena(arena or None))
    for frameset in FRAMESETS:
        parser.grammar.parser(frameset)
    return parser


class FrameParserNode:
    """The node's behaviour around an rclpy node (see the module doc)."""

    def __init__(self, node: Any) -> None:
        from rcl_interfaces.msg import SetParametersResult
        from std_msgs.msg import String

        self.node = node
        self._result = SetParametersResult
        arena = node.declare_parameter("arena", "", string_param(
            f"arena directory (empty: {default_arena_dir()})")).value
        frameset = node.declare_parameter("frameset", "gpsr", string_param(
            f"the frameset matched: {', '.join(SERVED)}")).value
        if frameset_problem(frameset):
            raise ValueError(f"parameter 'frameset': {frameset_problem(frameset)}")
        self.parser = _build_parser(arena)
        self.frameset = frameset
        node.add_on_set_parameters_callback(self._on_set_parameters)
        self._frames = envelope_publisher(node, names.SPEECH_FRAME)
        # whole texts (a NUL is seen, not cut at), held in a burst-deep queue (names.BURST)
        self._text_sub = text_subscription(node, names.SPEECH_TEXT.name, self._on_text,
                                           names.SPEECH_TEXT.qos.to_profile())
        self._frameset_sub = node.create_subscription(
            String, names.SPEECH_FRAMESET.name, self._on_frameset,
            names.SPEECH_FRAMESET.qos.to_profile())
        node.get_logger().info(
            f"frame_parser ready: arena {self.parser.arena.directory}, frameset {frameset}")

    def _on_set_parameters(self, params: list[Any]) -> Any:
        changes: dict[str, Any] = {}
        for param in params:
            if param.name == "frameset":
                problem = frameset_problem(param.value)
                if problem:
                    return self._result(successful=False, reason=problem)
                changes["frameset"] = param.value
            elif param.name == "arena":
                try:
                    changes["parser"] = _build_parser(str(param.value))
                except ArenaError as exc:
                    return self._result(successful=False, reason=f"bad arena: {exc}")
        if "parser" in changes:
            self.parser = changes["parser"]
            self.node.get_logger().info(f"arena now {self.parser.arena.directory}")
        if "frameset" in changes and changes["frameset"] != self.frameset:
            self.frameset = changes["frameset"]
            self.node.get_logger().info(f"frameset now {self.frameset}")
        return self._result(successful=True)

    def _on_frameset(self, msg: Any) -> None:
        from rclpy.parameter import Parameter

        name = msg.data.strip()
        result = self.node.set_parameters([Parameter("frameset", value=name)])[0]
        if not result.successful:
            self.node.get_logger().warning(f"ignored speech/frameset {short(name)}: "
                                           f"{result.reason}")

    def _on_text(self, text: str) -> None:
        problem = text_problem(text)
        if problem:  # refused visibly: a null frame, and the reason in the log
            self.node.get_logger().warning(  # repr: the log is a C string too
                f"refused speech/text {short(repr(text))}: {problem}")
            publish(self._frames, null_frame(text))
            return
        try:
            steps = self.parser.steps(text, self.frameset)
        except Exception as exc:  # noqa: BLE001 - any input is answered, the node stays up
            self.node.get_logger().error(
                f"parsing {short(text)} failed: {type(exc).__name__}: {exc}")
            steps = (null_frame(text if isinstance(text, str) else ""),)
        for frame in steps:
            publish(self._frames, frame)

    def close(self) -> None:
        """Nothing to release beyond the node's own entities."""


def main(argv: list[str] | None = None) -> int:
    """Console script ``frame_parser``."""
    return run("frame_parser", FrameParserNode, argv)


if __name__ == "__main__":
    sys.exit(main())
