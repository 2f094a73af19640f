"""The Baxter-like robot's head screen shows the display picture, readable from the front."""
from __future__ import annotations

import numpy as np
import pytest

from sim_robots.world.config import CameraSpec, RobotConfig
from sim_robots.world.world import World

VIEW = CameraSpec(width=96, height=72, encoding="rgb8", vfov_deg=40.0, near=0.02, far=3.0,
                  rate_hz=1.0, frame_id="test")


def _look_at_screen(world):
    centre, normal = world.screen.pose()
    image = world.render_view(VIEW, centre + 0.45 * normal, centre)
    mid_x, mid_y = VIEW.width // 2, VIEW.height // 2
    return {(v, h): image[mid_y + dy, mid_x + dx].astype(int)
            for v, dy in (("top", -6), ("bottom", 6)) for h, dx in (("left", -12), ("right", 12))}


def _upright(seen):
    """Red on the left, blue on the right, green only in the top half."""
    for (v, h), (r, g, b) in seen.items():
        if (h == "left" and not r > 2 * b) or (h == "right" and not b > 2 * r):
            return False
        if (v == "top") != (g > 100):
            return False
    return True


def _picture():
    rgb = np.zeros((60, 100, 3), np.uint8)
    rgb[:, :50] = (250, 20, 20)   # left half red
    rgb[:, 50:] = (20, 20, 250)   # right half blue
    rgb[:30, :, 1] = 250          # top half with green
    return rgb


def test_the_picture_is_on_the_screen_the_right_way_round_and_follows_the_head():
    with World(RobotConfig.load("baxter"), renderer="tiny") as world:
        assert world.screen is not None
        assert world.screen.show(_picture())
        seen = _look_at_screen(world)
        assert _upright(seen), seen
        before, _ = world.screen.pose()
        world.robot.set_joint_targets({"head_pan": 0.8}, snap=True)
        world.step()
        after, normal = world.screen.pose()
        assert np.linalg.norm(after - before) > 0.01
        seen = _look_at_screen(world)  # from in front of the panned screen
        assert _upright(seen), seen


def test_a_picture_shown_again_reuses_its_texture():
    with World(RobotConfig.load("baxter"), renderer="tiny") as world:
        screen = world.screen
        assert screen.show(_picture()) and screen.show(_picture()[:, ::-1])
        assert screen.show(_picture())
        assert len(screen._textures) == 2


@pytest.mark.parametrize("robot", ["pepper", "tiago"])
def test_robots_without_a_screen_in_their_profile_have_no_head_screen(robot):
    with World(RobotConfig.load(robot), renderer="tiny") as world:
        assert world.screen is None
