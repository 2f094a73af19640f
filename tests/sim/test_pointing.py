"""Pepper points at a card from where its camera sees it."""
from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from sim_robots.world.config import RobotConfig
from sim_robots.world.vision import CameraFrame, calibrate_board
from sim_robots.world.world import World, WorldError


def _link(robot, name):
    return np.array(p.getLinkState(robot.body, robot.link_index[name],
                                   computeForwardKinematics=True,
                                   physicsClientId=robot._client)[4])


def test_the_forearm_points_at_each_card_seen_in_the_camera_image():
    with World(RobotConfig.load("pepper"), renderer="tiny") as world:
        robot = world.robot
        board = calibrate_board(CameraFrame(world.render_robot_camera(), 0.0))
        assert board.n_slots == world.table.n_slots
        for slot in board.slots:
            pose = robot.point_at_pixel(*slot.centre)
            robot.set_joint_targets(pose, snap=True)
            elbow = _link(robot, "RElbowRoll_link")
            forearm = _link(robot, "RWristYaw_link") - elbow
            to_card = np.array(world.table.slot_position(slot.number)) - elbow
            cos = forearm @ to_card / np.linalg.norm(forearm) / np.linalg.norm(to_card)
            assert math.degrees(math.acos(min(1.0, cos))) < 3.0, slot.number


def test_pointing_into_the_sky_finds_nothing_and_baxter_does_not_point():
    with World(RobotConfig.load("pepper"), renderer="tiny") as world:
        # above the top edge of the image the ray goes over the table into empty space
        robot = world.robot
        robot.set_joint_targets({"HeadPitch": -0.6}, snap=True)
        assert robot.point_at_pixel(160, 0) is None
    with World(RobotConfig.load("baxter"), renderer="tiny") as world, \
            pytest.raises(WorldError, match="Baxter-like robot has no pointing arm"):
        world.robot.point_pose((1.0, 0.0, 0.8))
