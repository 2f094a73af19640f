"""The robot camera's EGL path without the shadow-map pass (``textures_in_view=False``) draws
what the full path draws: the same board readings, and no textured surface it would misdraw."""
from __future__ import annotations

import numpy as np
import pytest

from sim_robots.robots.profiles import profile, robot_names
from sim_robots.world.config import RobotConfig
from sim_robots.world.vision import BoardReader, CameraFrame, calibrate_board
from sim_robots.world.world import World, WorldError


def _egl_world(robot: str) -> World:
    try:
        return World(RobotConfig.load(robot), renderer="egl")
    except WorldError as exc:
        pytest.skip(f"the EGL renderer does not load here: {exc}")


def _full_path(world: World) -> np.ndarray:
    camera = world.robot.config.camera
    return world.renderer.render(camera, world.robot.camera_view(), world.light)


@pytest.mark.parametrize("robot", ["pepper", "baxter"])
def test_the_camera_path_reads_the_board_as_the_full_path_does(robot):
    with _egl_world(robot) as world:
        calibration = calibrate_board(CameraFrame(_full_path(world), 0.0))
        fast_calibration = calibrate_board(CameraFrame(world.render_robot_camera(), 0.0))
        assert fast_calibration.n_slots == calibration.n_slots == world.table.n_slots
        world.table.flip(1)
        world.table.flip(world.table.n_slots)
        world.table.remove(2)
        palette = dict(world.table.deck.palette)
        full, fast = _full_path(world), world.render_robot_camera()
        assert float(np.abs(full.astype(int) - fast).mean()) < 4.0  # shading, not content
        readings = BoardReader(calibration, palette).read(CameraFrame(full, 0.0))
        fast_readings = BoardReader(fast_calibration, palette).read(CameraFrame(fast, 0.0))
        assert [(r.state, r.colour) for r in fast_readings] == \
            [(r.state, r.colour) for r in readings]
        truth = world.table.view()
        assert [r.colour for r in fast_readings if r.state == "face_up"] == \
            [e["colour"] for e in truth if e["state"] == "face_up"]


@pytest.mark.parametrize("robot", [r for r in robot_names() if profile(r).screen is not None])
def test_the_head_screen_is_not_in_its_robots_camera_view(robot):
    # the premise of the robot camera's textures_in_view=False and scene_state(screen=False)
    picture = np.zeros((60, 100, 3), np.uint8)
    picture[:, :50] = (250, 20, 20)
    with _egl_world(robot) as world:
        before_fast, before_full = world.render_robot_camera(reuse=False), _full_path(world)
        assert world.screen.show(picture)
        world.step()
        assert np.array_equal(world.render_robot_camera(reuse=False), before_fast)
        assert np.array_equal(_full_path(world), before_full)
        renders = world.renders
        world.render_robot_camera()
        assert world.renders == renders  # nothing the camera sees changed: reused
