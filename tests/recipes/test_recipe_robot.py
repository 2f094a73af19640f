"""docs/recipes.md, *A new robot*, followed once: the rover of ``fourth_robot/`` (a body built
with :mod:`sim_robots.robots.urdf`, a profile registered with ``register()``, a YAML file) is
loaded by the PyBullet world, renders camera frames and drives its base.

The profile registry has no ``unregister``, so the fixture restores the registry's dict: the
other tests see the three built-in robots only.
"""
from __future__ import annotations

import importlib
import math
from pathlib import Path

import numpy as np  # the pybullet wheel needs numpy imported first
import pytest

from sim_robots.robots import profiles

pytest.importorskip("pybullet")

ROVER_YAML = Path(__file__).resolve().parent / "fourth_robot" / "rover.yaml"


@pytest.fixture
def rover():
    """The rover registered (its ``profile.py`` imported, as ``sim_robots/robots/__init__.py``
    imports a product robot's), and the registry as it was afterwards."""
    saved = dict(profiles._PROFILES)
    module = importlib.import_module("fourth_robot.profile")  # the first import registers it
    if "rover" not in profiles.robot_names():  # imported by an earlier test, then restored
        profiles.register(module.ROVER)
    try:
        yield module.ROVER
    finally:
        profiles._PROFILES.clear()
        profiles._PROFILES.update(saved)


def rover_world():
    from sim_robots.world.config import RobotConfig
    from sim_robots.world.world import World

    return World(RobotConfig.load(str(ROVER_YAML)), renderer="tiny")


def changed(a: np.ndarray, b: np.ndarray) -> float:
    """Fraction of pixels that differ between two frames."""
    return float(np.mean(np.any(a != b, axis=2)))


def test_the_registered_rover_is_a_robot_like_the_others(rover):
    assert profiles.robot_names()[-1] == "rover" and profiles.profile("rover") is rover
    assert rover.topics() == {"camera_image": "camera/image_raw",
                              "camera_info": "camera/camera_info",
                              "joint_states": "joint_states", "cmd_vel": "cmd_vel",
                              "odom": "odom", "speaker": "speech"}
    assert rover.make_library().library_name() == "Counter_Library"
    with pytest.raises(ValueError, match="'rover' is already registered"):
        profiles.register(rover)


def test_the_rovers_yaml_configures_its_profile(rover):
    from sim_robots.world.config import RobotConfig

    config = RobotConfig.load(str(ROVER_YAML))
    assert config.profile is rover and config.namespace == "/rover"
    assert (config.camera.width, config.camera.height, config.camera.pitch_rad) == \
        (240, 180, 0.75)


def test_the_world_renders_the_rovers_camera_and_the_frame_turns_with_it(rover):
    from sim_robots.world.vision import CameraFrame, calibrate_board

    with rover_world() as world:
        robot = world.robot
        assert robot.profile is rover and robot.joint_names == ["head_pan"]
        first = world.render_robot_camera()
        assert first.shape == (180, 240, 3)
        _, counts = np.unique(first.reshape(-1, 3), axis=0, return_counts=True)
        assert len(counts) > 10 and counts.max() < 0.6 * counts.sum()  # not blank
        board = calibrate_board(CameraFrame(first, 0.0), expected=world.table.n_slots)
        assert board.n_slots == 12  # it sees the whole table
        robot.set_twist(0.0, 0.0, 0.5)
        world.step(100)  # 1 s at 0.5 rad/s
        assert robot.pose[2] == pytest.approx(0.5)
        turned = world.render_robot_camera()
        assert changed(first, turned) > 0.2
        robot.set_twist(0.0, 0.0, -0.5)
        world.step(100)
        back = world.render_robot_camera(reuse=False)
        assert robot.pose[2] == pytest.approx(0.0, abs=1e-9)
        assert changed(first, back) < 0.01  # the same view again


def test_the_rovers_base_drives_by_the_commanded_amount(rover):
    with rover_world() as world:
        robot = world.robot
        x0, y0, _ = robot.pose
        robot.set_twist(0.2, 0.3, 0.0)  # a differential base drops the sideways part
        assert robot.twist == (0.2, 0.0, 0.0)
        world.step(50)  # 0.5 s
        assert robot.pose[0] - x0 == pytest.approx(0.1) and robot.pose[1] == y0
        robot.set_twist(0.0, 0.0, math.pi / 2)
        world.step(100)  # a quarter turn to the left
        robot.set_twist(0.2, 0.0, 0.0)
        world.step(50)  # 0.1 m along +y now
        x, y, yaw = robot.pose
        assert (x - x0, y - y0, yaw) == pytest.approx((0.1, 0.1, math.pi / 2))
        import pybullet as p

        position, _ = p.getBasePositionAndOrientation(robot.body, physicsClientId=world.client)
        assert position[:2] == pytest.approx((x, y))  # the body moved, not only the pose


def test_the_other_tests_see_the_built_in_robots_only():
    """After the tests above (pytest runs a file's tests in order), the registry is back."""
    from sim_robots.world.config import RobotConfig, SimConfigError

    assert profiles.robot_names() == ("pepper", "baxter", "tiago")
    with pytest.raises(SimConfigError, match="unknown robot 'rover'; known robots: pepper, "
                                             "baxter, tiago$"):
        RobotConfig.load(str(ROVER_YAML))
