"""What more than one robot's memory can do: speak, point at a card, command joints.

Each part is a mixin for a :class:`~sim_robots.tasks.matching_game.memory.RobotMemory` subclass. The
subclass's ``_setup(node)`` calls the part's ``_setup_<part>(node)``, which creates the
publisher on the topic the robot's profile (:mod:`sim_robots.robots.profiles`) names, so a part works
the same on every robot that has it and no topic name is written twice.
"""
from __future__ import annotations

import json
from typing import Any

from sim_robots.robots.profiles import RobotProfile


class _Part:
    """Base of the parts; ``profile``, ``game``, ``_node`` and ``publish_text`` come from
    :class:`~sim_robots.tasks.matching_game.memory.RobotMemory`."""

    profile: RobotProfile
    game: Any
    _node: Any


class Speaking(_Part):
    """A voice: :meth:`speak` publishes the text on the profile's voice topic."""

    def _setup_voice(self, node: Any) -> None:
        from std_msgs.msg import String

        self.said: list[str] = []
        self._voice_pub = node.create_publisher(String, self.profile.speaker.topic, 10)

    def speak(self, text: str) -> None:
        """Say ``text``."""
        self.said.append(text)
        self.publish_text(self._voice_pub, text)


class Pointing(_Part):
    """A pointing arm: :meth:`point_at_slot` asks the robot to point at a card where its camera
    saw it (the profile's gesture topic; the robot solves the arm from the image point)."""

    def _setup_pointing(self, node: Any) -> None:
        from std_msgs.msg import String

        self.pointed: list[int] = []
        self._gesture_pub = node.create_publisher(String, self.profile.arm.gesture_topic, 10)

    def point_at_slot(self, slot: int) -> bool:
        """Point at card slot ``slot`` where the camera saw it at ``start_board``; False when
        the board has not been seen or has no such slot."""
        reader = self.game.reader
        if reader is None:
            return False
        for seen in reader.calibration.slots:
            if seen.number == slot:
                u, v = seen.centre
                self.publish_text(self._gesture_pub, json.dumps(
                    {"gesture": "point", "pixel": [round(u, 1), round(v, 1)]}))
                self.pointed.append(slot)
                return True
        return False


class JointCommanding(_Part):
    """Joint position targets by name on the profile's joint command topic
    (sensor_msgs/JointState)."""

    def _setup_joint_command(self, node: Any) -> None:
        from sensor_msgs.msg import JointState

        self._joint_type = JointState
        self._joint_pub = node.create_publisher(JointState, self.profile.joint_command_topic, 10)

    def command_joints(self, targets: dict[str, float]) -> None:
        """Send joint position targets (rad, or m for prismatic joints)."""
        msg = self._joint_type()
        msg.header.stamp = self._node.get_clock().now().to_msg()
        msg.name = list(targets)
        msg.position = [float(v) for v in targets.values()]
        self._joint_pub.publish(msg)
