"""No camera work for nobody: a still scene is rendered once (the image is reused exactly when
nothing it shows changed), the board reader reuses the readings of identical pixels, and a
memory that stopped asking for images unsubscribes its camera."""
from __future__ import annotations

import time

import numpy as np
import pytest

from sim_robots.world.config import GameConfig, RobotConfig
from sim_robots.world.vision import BoardReader, CameraFrame, calibrate_board
from sim_robots.world.world import Light, World


@pytest.fixture(params=["pepper", "baxter"])
def world(request):
    with World(RobotConfig.load(request.param), renderer="tiny") as w:
        w.step(60)  # the joints settle at their rest pose
        yield w


def test_a_still_scene_is_rendered_once_and_the_image_is_what_a_render_draws(world):
    first = world.render_robot_camera()
    world.step(30)
    again = world.render_robot_camera()
    assert again is first and world.renders == 1
    assert not again.flags.writeable  # nobody can change the image others are given
    fresh = world.render_robot_camera(reuse=False)
    assert world.renders == 2 and np.array_equal(fresh, first)  # the renderer is deterministic


def test_whatever_the_camera_would_see_differently_renders_anew(world):
    world.render_robot_camera()
    world.table.flip(1)
    flipped = world.render_robot_camera()
    assert world.renders == 2
    world.render_robot_camera(Light(ambient=0.3))
    assert world.renders == 3
    world.render_robot_camera()
    assert world.renders == 4
    joint = world.robot.joint_names[0]
    world.robot.set_joint_targets({joint: world.robot.targets[joint] + 0.3}, snap=True)
    moved = world.render_robot_camera()
    assert world.renders == 5 and moved is not flipped


def test_a_new_picture_on_the_head_screen_counts_as_a_change():
    with World(RobotConfig.load("baxter"), renderer="tiny") as world:
        picture = np.full((60, 100, 3), 200, np.uint8)
        world.screen.show(picture)
        before = world.scene_state()
        world.screen.show(picture)  # the same picture again: nothing to draw
        assert np.array_equal(world.scene_state(), before)
        picture[:, :50] = (250, 20, 20)
        world.screen.show(picture)
        assert not np.array_equal(world.scene_state(), before)


def test_the_board_reader_classifies_identical_pixels_once(monkeypatch):
    with World(RobotConfig.load("pepper"), renderer="tiny") as world:
        world.step(60)
        image = world.render_robot_camera()
        reader = BoardReader(calibrate_board(CameraFrame(image, 0.0)),
                             dict(GameConfig.load().deck.palette))
        calls = []
        original = reader._read_slot
        monkeypatch.setattr(reader, "_read_slot", lambda *a: calls.append(1) or original(*a))
        first = reader.read(CameraFrame(image, 1.0))
        n = len(calls)
        assert n == reader.calibration.n_slots
        again = reader.read(CameraFrame(image.copy(), 2.0))  # another frame, same pixels
        assert again == first and len(calls) == n
        world.table.flip(1)
        changed = reader.read(CameraFrame(world.render_robot_camera(), 3.0))
        assert len(calls) == 2 * n
        assert changed[0].state == "face_up" and first[0].state == "face_down"


@pytest.mark.ros
def test_a_memory_unsubscribes_the_camera_it_stopped_using_and_subscribes_again(ros_context):
    import rclpy

    from sim_robots.tasks.matching_game.pepper import PepperMemory
    from taig_core import SetupContext

    host = rclpy.create_node("primitive_server", namespace="/pepper", context=ros_context)
    camera = {"/pepper/camera/image_raw", "/pepper/camera/camera_info"}
    try:
        memory = PepperMemory()
        memory.setup(SetupContext(node=host))
        topics = lambda: {s.topic_name for s in host.subscriptions}  # noqa: E731
        memory._ensure_camera()
        assert camera <= topics()
        assert not memory.release_idle_camera()  # just used
        assert memory.release_idle_camera(now=time.monotonic() + 60.0)
        assert not camera & topics()
        memory._ensure_camera()  # the next request subscribes again
        assert camera <= topics()
        memory.shutdown()
        assert not camera & topics() and not list(host.timers)
    finally:
        host.destroy_node()
