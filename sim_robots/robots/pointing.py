"""Pointing kinematics: the arm joint targets that aim a robot's arm at a point in the world.

Each robot with a pointing arm names one solver in its profile (:mod:`sim_robots.robots.profiles`);
the generic :class:`~sim_robots.world.world.SimRobot` only supplies link poses. A solver sees the
robot through ``link_pose(name) -> (position, rotation)`` (world frame, numpy), so it needs no
physics engine and can be checked on its own.

Design: two small closed solvers, one per arm layout, rather than a general inverse-kinematics
routine. Pointing needs a direction, not a pose, and both arms reach any direction in front of
them with two joints; a general solver would add iterations, tolerances and failure modes for
nothing the robots use.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

Vec3 = tuple[float, float, float]
LinkPose = Callable[[str], tuple[np.ndarray, np.ndarray]]
"""``link_pose(link_name) -> (position (3,), rotation (3, 3))`` in the world frame."""


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


@dataclass(frozen=True)
class ShoulderElbowPointer:
    """The Pepper-like arm: it points its forearm with ShoulderPitch (about the torso's y axis)
    and ElbowRoll (about the upper arm's z axis), the other joints straight.

    The forearm's direction in the torso frame is ``R_y(θ)·R_z(φ)·x``. The elbow moves with θ,
    so the solve starts from the elbow at θ = 0 and takes a few fixed-point rounds.
    ``elbow_offset`` is where the elbow sits in the upper arm's frame at ShoulderPitch = 0.
    """

    torso_link: str
    shoulder_link: str
    shoulder_joint: str
    elbow_joint: str
    straight_joints: tuple[str, ...]
    elbow_offset: Vec3
    limit: float
    rounds: int = 6

    def solve(self, link_pose: LinkPose, target: Sequence[float]) -> dict[str, float]:
        """Joint targets that point the forearm at the world point ``target``."""
        _, r_torso = link_pose(self.torso_link)
        shoulder, _ = link_pose(self.shoulder_link)
        goal = r_torso.T @ (np.asarray(target, dtype=float) - shoulder)
        offset = np.asarray(self.elbow_offset, dtype=float)
        theta = phi = 0.0
        for _ in range(self.rounds):
            c, s = math.cos(theta), math.sin(theta)
            elbow = np.array([c * offset[0], offset[1], -s * offset[0]])
            d = goal - elbow
            d /= np.linalg.norm(d)
            phi = math.asin(_clamp(float(d[1]), 1.0))
            theta = math.atan2(-float(d[2]), float(d[0]))
        return {self.shoulder_joint: _clamp(theta, self.limit),
                self.elbow_joint: _clamp(phi, self.limit),
                **{name: 0.0 for name in self.straight_joints}}


@dataclass(frozen=True)
class PanTiltPointer:
    """An arm whose first two joints share one origin — yaw about the mount's z axis, then
    pitch about the new y axis — with every later link straight along x (the TIAGo-like arm).

    The whole arm then lies along ``R_z(ψ)·R_y(θ)·x`` from the shoulder, so the solve is exact:
    ψ is the target's bearing and θ its depression, both seen from the shoulder in the mount's
    frame. Each angle is clamped to its joint's limits.
    """

    mount_link: str
    shoulder_link: str
    yaw_joint: str
    pitch_joint: str
    straight_joints: tuple[str, ...]
    yaw_limits: tuple[float, float]
    pitch_limits: tuple[float, float]

    def solve(self, link_pose: LinkPose, target: Sequence[float]) -> dict[str, float]:
        """Joint targets that point the whole arm at the world point ``target``."""
        _, r_mount = link_pose(self.mount_link)
        shoulder, _ = link_pose(self.shoulder_link)
        d = r_mount.T @ (np.asarray(target, dtype=float) - shoulder)
        yaw = math.atan2(float(d[1]), float(d[0]))
        pitch = math.atan2(-float(d[2]), math.hypot(float(d[0]), float(d[1])))
        return {self.yaw_joint: min(max(yaw, self.yaw_limits[0]), self.yaw_limits[1]),
                self.pitch_joint: min(max(pitch, self.pitch_limits[0]), self.pitch_limits[1]),
                **{name: 0.0 for name in self.straight_joints}}
