"""Robots as data: the profile registry, the image encodings, and the TIAGo-like third robot."""
from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

from sim_robots.robots import profiles
from sim_robots.robots.profiles import Base, RobotProfile, Speaker, UnknownRobotError, profile
from sim_robots.tasks.matching_game.library import shared_primitives
from sim_robots.world.config import RobotConfig, SimConfigError
from sim_robots.world.image_encoding import ENCODINGS, EncodingError, from_rgb, to_rgb
from sim_robots.world.vision import BoardReader, CameraFrame, calibrate_board
from sim_robots.world.world import World, WorldError
from taig_core import import_object

ROBOTS = ("pepper", "baxter", "tiago")


def test_every_registered_robot_has_a_config_a_library_and_a_memory():
    assert profiles.robot_names() == ROBOTS
    for name in ROBOTS:
        robot = profile(name)
        config = RobotConfig.load(name)
        assert config.robot == name and config.profile is robot
        library = robot.make_library()
        assert library.library_name().lower().startswith(name)
        memory_class = import_object(robot.memory)
        assert name == memory_class.ROBOT
        assert robot.talk_topic in robot.topics().values()


def test_each_profile_serves_the_topics_of_what_the_robot_has():
    topics = {name: profile(name).topics() for name in ROBOTS}
    common = {"camera_image": "camera/image_raw", "camera_info": "camera/camera_info",
              "joint_states": "joint_states"}
    assert topics["pepper"] == {**common, "cmd_vel": "cmd_vel", "odom": "odom",
                                "speaker": "speech", "tablet_touch": "tablet/touch", "tablet_buttons": "tablet/buttons",
                                "gesture": "gesture"}
    assert topics["baxter"] == {**common, "display_text": "display/text",
                                "display_image": "display/image",
                                "joint_command": "joint_command"}
    assert topics["tiago"] == {**common, "cmd_vel": "cmd_vel", "odom": "odom", "speaker": "tts",
                               "gesture": "gesture", "joint_command": "joint_command"}
    assert [profile(n).talk_topic for n in ROBOTS] == ["speech", "display/text", "tts"]


def test_an_unknown_robot_is_a_clear_error_everywhere(tmp_path):
    from sim_robots.tasks.matching_game.runner import game_node_specs

    with pytest.raises(UnknownRobotError, match=r"unknown robot 'r2d2'; known robots: "
                                                r"pepper, baxter, tiago"):
        profile("r2d2")
    with pytest.raises(UnknownRobotError, match="unknown robot 'r2d2'"):
        game_node_specs("r2d2")
    config = tmp_path / "r2d2.yaml"
    config.write_text("robot: r2d2\nbase_pose: [0, 0, 0]\n"
                      "camera: {width: 64, height: 48, vfov_deg: 40}\n")
    with pytest.raises(SimConfigError, match=r"r2d2.yaml: unknown robot 'r2d2'; known robots"):
        RobotConfig.load(str(config))


def test_a_profile_is_checked_when_it_is_made_and_registered():
    with pytest.raises(ValueError, match="needs a speaker or a screen"):
        RobotProfile("mute", "Mute", lambda: "", "camera", Base("fixed", None, None), "m:L",
                     "m:M")
    with pytest.raises(ValueError, match="base kind must be one of fixed, holonomic"):
        Base("legged")
    with pytest.raises(ValueError, match="fixed base has no cmd_vel or odom topic"):
        Base("fixed")
    with pytest.raises(ValueError, match="moving base needs both"):
        Base("holonomic", odom_topic=None)
    with pytest.raises(ValueError, match="'pepper' is already registered"):
        profiles.register(RobotProfile("pepper", "Again", lambda: "", "camera",
                                       Base("holonomic"), "m:L", "m:M", speaker=Speaker("speech")))


@pytest.mark.parametrize("encoding", sorted(ENCODINGS))
def test_every_encoding_round_trips_rgb(encoding):
    rng = np.random.default_rng(3)
    rgb = rng.integers(0, 256, (5, 7, 3), dtype=np.uint8)
    data, step = from_rgb(rgb, encoding)
    assert step == 7 * ENCODINGS[encoding][0] and len(data) == 5 * step
    assert np.array_equal(to_rgb(data, 7, 5, encoding, step), rgb)
    padded = b"".join(data[r * step:(r + 1) * step] + b"\0\0" for r in range(5))
    assert np.array_equal(to_rgb(padded, 7, 5, encoding, step + 2), rgb)


def test_encodings_put_the_channels_where_ros_says():
    red = np.zeros((1, 1, 3), np.uint8)
    red[0, 0] = (200, 10, 20)
    assert from_rgb(red, "bgr8")[0] == bytes([20, 10, 200])
    assert from_rgb(red, "rgba8")[0] == bytes([200, 10, 20, 255])
    assert from_rgb(red, "bgra8")[0] == bytes([20, 10, 200, 255])
    with pytest.raises(EncodingError, match="unsupported image encoding 'mono8'"):
        to_rgb(b"\0" * 4, 2, 2, "mono8")
    with pytest.raises(EncodingError, match="too short for 2x2 rgba8"):
        to_rgb(b"\0" * 15, 2, 2, "rgba8")
    with pytest.raises(SimConfigError, match="camera encoding must be one of rgb8, bgr8"):
        from sim_robots.world.config import CameraSpec

        CameraSpec(64, 48, 40.0, encoding="yuv422")


def test_the_third_robot_sees_the_whole_board_through_its_own_camera():
    from sim_robots.tasks.matching_game.tiago import LOOK_AT_TABLE

    config = RobotConfig.load("tiago")
    camera = config.camera
    sizes = {(c.width, c.height, c.encoding) for c in
             (RobotConfig.load(n).camera for n in ROBOTS)}
    assert (camera.width, camera.height, camera.encoding) == (400, 300, "rgba8")
    assert len(sizes) == 3  # three cameras, three resolutions and encodings
    with World(config, renderer="tiny") as world:
        world.robot.set_joint_targets(LOOK_AT_TABLE, snap=True)
        rendered = world.render_robot_camera()
        data, step = from_rgb(rendered, camera.encoding)  # on the wire, as the bridge sends it
        assert step == 400 * 4
        frame = CameraFrame(to_rgb(data, 400, 300, camera.encoding, step), 0.0)
        board = calibrate_board(frame, expected=world.table.n_slots)
        world.table.flip(board.n_slots)
        seen = BoardReader(board, world.table.deck.palette).read(
            CameraFrame(world.render_robot_camera(), 0.0))
        assert [r.state for r in seen] == ["face_down"] * (board.n_slots - 1) + ["face_up"]


def test_the_base_moves_as_its_profile_says():
    with World(RobotConfig.load("tiago"), renderer="tiny") as world:
        robot = world.robot
        start = list(robot.pose)
        robot.set_twist(0.5, 0.5, 0.0)  # a differential base drops the sideways part
        world.step(10)
        assert robot.twist == (0.5, 0.0, 0.0)
        assert robot.pose[0] - start[0] == pytest.approx(0.05) and robot.pose[1] == start[1]
    with World(RobotConfig.load("pepper"), renderer="tiny") as world:
        world.robot.set_twist(0.0, 0.5, 0.0)  # holonomic
        world.step(10)
        assert world.robot.pose[1] == pytest.approx(0.05)
        for bad in ((math.nan, 0.0, 0.0), (0.0, 0.0, math.inf)):  # would end the physics
            with pytest.raises(WorldError, match="twist must be finite"):
                world.robot.set_twist(*bad)
        assert world.robot.twist == (0.0, 0.5, 0.0)  # the refused twist changed nothing
        world.step(1)
    with World(RobotConfig.load("baxter"), renderer="tiny") as world, \
            pytest.raises(WorldError, match="Baxter-like robot's base is fixed"):
        world.robot.set_twist(0.1, 0.0, 0.0)


def test_the_third_robots_arm_points_at_each_card_seen_in_its_camera_image():
    from sim_robots.tasks.matching_game.tiago import LOOK_AT_TABLE

    with World(RobotConfig.load("tiago"), renderer="tiny") as world:
        robot = world.robot
        robot.set_joint_targets(LOOK_AT_TABLE, snap=True)
        board = calibrate_board(CameraFrame(world.render_robot_camera(), 0.0))
        assert board.n_slots == world.table.n_slots
        for slot in board.slots:
            robot.set_joint_targets(robot.point_at_pixel(*slot.centre), snap=True)
            shoulder, _ = robot.link_pose("arm_1_link")
            gripper, _ = robot.link_pose("gripper_link")
            arm = gripper - shoulder
            to_card = np.array(world.table.slot_position(slot.number)) - shoulder
            cos = arm @ to_card / np.linalg.norm(arm) / np.linalg.norm(to_card)
            assert math.degrees(math.acos(min(1.0, cos))) < 2.0, slot.number


def test_the_three_robots_share_every_task_primitive_and_differ_in_three():
    libraries = [profile(name).make_library() for name in ROBOTS]
    shared, specific = shared_primitives(*libraries)
    assert sorted(specific) == ["initialize", "say", "say_with_args"]
    assert len(shared) == 12  # Figure 4.1a's 11 and the halt condition
    with pytest.raises(ValueError, match="two libraries at least"):
        shared_primitives(libraries[0])


@pytest.mark.ros
@pytest.mark.parametrize("module", ["sim_robots.world.bridge", "sim_robots.tasks.matching_game.human_partner"])
@pytest.mark.parametrize("args,said", [(["-p", "robot:=r2d2"], "unknown robot 'r2d2'"),
                                       ([], "no robot given")])
def test_a_node_for_an_unknown_robot_stops_at_start_up_and_says_why(module, args, said):
    pytest.importorskip("rclpy")
    done = subprocess.run([sys.executable, "-m", module, "--ros-args", *args],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stderr
    assert f"UnknownRobotError: {said}; known robots: pepper, baxter, tiago" in done.stderr


def test_no_robot_given_is_said_as_such():
    with pytest.raises(UnknownRobotError, match="no robot given; known robots: pepper"):
        profile("")
