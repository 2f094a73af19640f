"""The Baxter-like robot's memory and matching-game library.

Baxter has no voice: ``say`` shows the text on its head screen — ``display/text`` carries the
text and ``display/image`` the rendered screen. Its memory also holds the joint command
publisher for the arms and the head pan.
"""
from __future__ import annotations

import textwrap
from typing import Any

import numpy as np

from sim_robots.robots.memory_parts import JointCommanding
from sim_robots.tasks.matching_game.library import MatchingGameLibrary
from sim_robots.tasks.matching_game.memory import RobotMemory
from sim_robots.tasks.matching_game.primitives import format_with_fields
from sim_robots.world.image_encoding import from_rgb
from taig_core import ActionPrimitive as Action

_READY_ARM = {"s0": 0.7, "s1": 0.5, "e0": 0.0, "e1": 1.4, "w0": 0.0, "w1": 0.0, "w2": 0.0}
READY_POSE = {"head_pan": 0.0,
              **{f"left_{j}": v for j, v in _READY_ARM.items()},
              **{f"right_{j}": (-v if j == "s0" else v) for j, v in _READY_ARM.items()}}
"""Arms out of the head camera's view of the table, screen facing forward."""


def render_screen(text: str, width: int = 1024, height: int = 600) -> np.ndarray:
    """The head screen showing ``text`` (RGB uint8): large light letters on dark blue."""
    from PIL import Image, ImageDraw, ImageFont

    image = Image.new("RGB", (width, height), (20, 40, 80))
    draw = ImageDraw.Draw(image)
    try:
        font = ImageFont.load_default(size=max(12, height // 12))
    except TypeError:  # Pillow < 10.1 has no sized default font
        font = ImageFont.load_default()
    lines = textwrap.wrap(text, width=28) or [""]
    step = max(14, height // 9)
    top = max(0, (height - step * len(lines)) // 2)
    for i, line in enumerate(lines):
        draw.text((width // 16, top + i * step), line, fill=(235, 235, 235), font=font)
    return np.asarray(image, dtype=np.uint8)


class BaxterMemory(RobotMemory, JointCommanding):
    """Memory of the Baxter-like robot (namespace ``/baxter`` unless the node says otherwise).

    Besides the camera, it publishes ``display/text``, ``display/image`` (bgr8) and
    ``joint_command`` (sensor_msgs/JointState position targets for arms, grippers, head pan) —
    the topics of its profile.
    """

    ROBOT = "baxter"

    def _setup(self, node: Any) -> None:
        from sensor_msgs.msg import Image
        from std_msgs.msg import String

        screen = self.profile.screen
        self._image_type = Image
        self.text_pub = node.create_publisher(String, screen.text_topic, 10)
        self.image_pub = node.create_publisher(Image, screen.image_topic, 2)
        self._setup_joint_command(node)
        self.shown: list[str] = []

    def show(self, text: str) -> None:
        """Put ``text`` on the head screen."""
        self.shown.append(text)
        self.publish_text(self.text_pub, text)
        screen = render_screen(text)
        msg = self._image_type()
        msg.header.stamp = self._node.get_clock().now().to_msg()
        msg.header.frame_id = f"{self.namespace.strip('/')}/head_screen"
        msg.height, msg.width = screen.shape[:2]
        msg.encoding = "bgr8"
        msg.data, msg.step = from_rgb(screen, msg.encoding)
        self.image_pub.publish(msg)


def initialize(memory: BaxterMemory) -> None:
    """Baxter: wait for the head camera, keep its calibration, arms to the ready pose."""
    memory.wait_for_camera()
    memory.command_joints(READY_POSE)
    memory.show("Let's play the matching game!")


def say(memory: BaxterMemory, text: Any) -> None:
    """Baxter: show ``text`` on the head screen."""
    memory.show(str(text))


def say_with_args(memory: BaxterMemory, template: Any, *keys: Any) -> None:
    """Baxter: show ``template`` with its ``{}`` slots filled from the named game fields."""
    memory.show(format_with_fields(memory.game, str(template), tuple(str(k) for k in keys)))


class BaxterGameLibrary(MatchingGameLibrary):
    """The Baxter-like robot's matching-game library."""

    def library_name(self) -> str:
        return "Baxter_Matching_Game_Library"

    def robot_action_primitives(self) -> list[Action]:
        return [
            Action("initialize", initialize, "Initialize Baxter",
                   "Connect to the head camera, keep its calibration, ready the arms."),
            Action("say", say, "Say", "Show the text on the head screen."),
            Action("say_with_args", say_with_args, "Say With Args",
                   "Show a template filled in with game fields on the head screen."),
        ]
