"""The ``gesture`` topic: point the arm at a house-frame point, rest the arms, face the head
forward or pitch it (the head camera pitches with it, from the next frame on).

The joints are the robot's profile's: its head's pitch and yaw joints (the pitch joint's angle
for a camera pitch by :meth:`~sim_robots.robots.profiles.Head.pitch_joint_angle`, within the
head's ``pitch_range``), its arms' ``rest_joints``. A gesture moves the joints to targets it
then holds, over
:data:`~sim_robots.robots.gestures.POINT_REACH_S`; PyBullet steps while they move and
:data:`SETTLE_S` after, and at no other time (the rest of the house is kinematic).
"""
from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from sim_robots.robots.gestures import POINT_REACH_S, Gesture, GesturePlayer
from sim_robots.tasks.gpsr.detector import DEFAULT_CAMERA, Detector
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import guarded, subscription

SETTLE_S = 1.0
"""Sim seconds physics keeps stepping after a gesture, so the arm reaches its last pose."""


class Gestures:
    """The robot's gestures in ``state.house``; ``detector``'s camera is the head's
    (module doc)."""

    def __init__(self, state: HouseState, detector: Detector) -> None:
        self.state = state
        self.detector = detector
        self.player = GesturePlayer()
        """The gestures being played, and their joint targets over time."""
        self._settle_until = 0.0
        self.head = state.config.profile.head
        """The robot's head (its pitch joint, sign and range)."""
        arm = state.config.profile.arm
        self.rest_joints = arm.rest_joints if arm is not None else ()
        """The arm joints ``rest`` returns to the robot's rest pose."""

    def setup(self, node: Any, rejections: Any) -> None:
        """Subscribe to ``gesture`` (refusals counted in ``rejections``)."""
        gesture = self.state.topics.gesture
        subscription(node, gesture, guarded(node, rejections, gesture, self.on_gesture))

    def on_gesture(self, text: str) -> None:
        """A ``gesture`` command arrived: play it; ValueError for one that does not fit."""
        command = json.loads(text)
        if not isinstance(command, dict) or command.get("gesture") not in GESTURES:
            raise ValueError(f"expected {{\"gesture\": one of {', '.join(GESTURES)}, ...}}")
        name = command["gesture"]
        extra = set(command) - {"gesture"} - GESTURE_FIELDS.get(name, set())
        if extra:
            raise ValueError(f"unknown field(s) {sorted(extra)} for gesture {name!r}")
        robot = self.state.robot
        with self.state.lock:
            target = GESTURES[name](self, command)
            start = {j: robot.targets[j] for j in target}
            self.player.play(Gesture(name, ((0.0, start), (POINT_REACH_S, target))),
                             self.state.sim_time)

    def on_tick(self) -> bool:
        """Set the joints' targets of the gestures playing now (lock held, clock advanced);
        True while physics must step for the arms to move."""
        now = self.state.sim_time
        pose = self.player.targets(now)
        if pose is not None:
            self.state.robot.set_joint_targets(pose)
            self._settle_until = now + SETTLE_S
        return now <= self._settle_until

    @property
    def head_pitch(self) -> float:
        """The head camera's pitch now (rad, up positive)."""
        with self.state.lock:
            return self.detector.camera.pitch_rad

    def _joints(self, pose: dict[str, float]) -> dict[str, float]:
        return {j: v for j, v in pose.items() if j in self.state.robot.joint_index}

    def _point_pose(self, command: dict) -> dict[str, float]:
        target = command.get("target")
        if not (isinstance(target, list) and len(target) == 3 and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                for v in target)):
            raise ValueError(f"point needs a target [x, y, z] of finite numbers, got {target!r}")
        return self.state.robot.point_pose([float(v) for v in target])

    def _rest_pose(self, command: dict) -> dict[str, float]:
        rest = self.state.config.joints
        return self._joints({j: float(rest.get(j, 0.0)) for j in self.rest_joints})

    def _head_joints(self, pitch: float) -> dict[str, float]:
        """The head's joints facing forward with the camera at ``pitch``."""
        head = self.head
        joints = {head.yaw_joint: 0.0} if head.yaw_joint is not None else {}
        joints[head.pitch_joint] = head.pitch_joint_angle(pitch)
        return self._joints(joints)

    def _head_pose(self, command: dict) -> dict[str, float]:
        self.detector.camera = replace(self.detector.camera, pitch_rad=DEFAULT_CAMERA.pitch_rad)
        return self._head_joints(DEFAULT_CAMERA.pitch_rad)

    def _head_pitch_pose(self, command: dict) -> dict[str, float]:
        pitch = command.get("pitch")
        low, high = self.head.pitch_range
        if not (isinstance(pitch, (int, float)) and not isinstance(pitch, bool)
                and math.isfinite(pitch) and low <= pitch <= high):
            raise ValueError(f"head needs a pitch (rad) in [{low}, {high}], got {pitch!r}")
        self.detector.camera = replace(self.detector.camera, pitch_rad=float(pitch))
        return self._joints({self.head.pitch_joint: self.head.pitch_joint_angle(float(pitch))})


GESTURES: dict[str, Callable[[Gestures, dict], dict[str, float]]] = {
    "point": Gestures._point_pose,
    "rest": Gestures._rest_pose,
    "head_init": Gestures._head_pose,
    "head": Gestures._head_pitch_pose,
}
"""The gestures of the ``gesture`` topic, and the joint targets each moves to (held)."""
GESTURE_FIELDS: dict[str, set[str]] = {"point": {"target"}, "head": {"pitch"}}
"""The fields a gesture takes besides ``gesture`` (none where not named)."""
