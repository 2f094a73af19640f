"""Card recognition from camera images only, on random viewpoints and lighting, every camera.

Each trial puts the robot's camera at a random pose around its seat at the table, calibrates
the board from an all-face-down image (as ``start_board`` does), deals a random board state
(some cards face up, some removed), lights it randomly (direction, colour, ambient/diffuse) and
changes the exposure, then reads every slot. The simulator's ground truth is used only to score.
Rendering uses TinyRenderer here, the renderer that honours the lighting parameters. Each image
goes through the camera's wire encoding (rgb8, bgr8 or rgba8) and back, as the memories receive it.
"""
from __future__ import annotations

import math
import random

import numpy as np
import pytest

from sim_robots.world.config import RobotConfig
from sim_robots.world.image_encoding import from_rgb
from sim_robots.world.vision import EMPTY, BoardReader, CameraFrame, calibrate_board, to_rgb
from sim_robots.world.world import FACE_UP, REMOVED, Light, World

TRUTH = {"face_down": "face_down", "face_up": "face_up", "removed": EMPTY}


def _random_light(rng: random.Random) -> Light:
    # Dim to bright and slightly tinted; not so bright that a saturated card clips in every
    # channel for good (an auto-exposed camera would not be there).
    return Light(direction=(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.5, 1.5)),
                 colour=tuple(rng.uniform(0.85, 1.0) for _ in range(3)),
                 ambient=rng.uniform(0.35, 0.65), diffuse=rng.uniform(0.3, 0.6),
                 specular=rng.uniform(0.0, 0.1))


def _project(spec, eye, target, points):
    import pybullet as p

    view = np.array(p.computeViewMatrix(list(eye), list(target), [0, 0, 1])).reshape(4, 4).T
    proj = np.array(p.computeProjectionMatrixFOV(spec.vfov_deg, spec.width / spec.height,
                                                 spec.near, spec.far)).reshape(4, 4).T
    out = []
    for x, y, z in points:
        clip = proj @ view @ np.array([x, y, z, 1.0])
        ndc = clip[:3] / clip[3]
        out.append(((ndc[0] + 1) / 2 * spec.width, (1 - ndc[1]) / 2 * spec.height))
    return out


def _camera_pose(world: World, spec, rng: random.Random):
    """Eye and target of a random viewpoint from the robot's side of the table that keeps the
    whole board in view (as a robot looking at the game would)."""
    table = world.table
    half = np.array(table.deck.card_size) / 2
    corners = [(x + sx * half[0], y + sy * half[1], z)
               for slot in range(1, table.n_slots + 1)
               for x, y, z in [table.slot_position(slot)] for sx in (-1, 1) for sy in (-1, 1)]
    centre = np.array(table.centre)
    while True:
        distance = rng.uniform(0.45, 0.85)
        bearing = math.pi + rng.uniform(-0.35, 0.35)
        height = table.top_z + rng.uniform(0.35, 0.8)
        eye = (centre[0] + distance * math.cos(bearing),
               centre[1] + distance * math.sin(bearing), height)
        target = (centre[0] + rng.uniform(-0.05, 0.05), centre[1] + rng.uniform(-0.05, 0.05),
                  table.top_z)
        pixels = _project(spec, eye, target, corners)
        if all(8 <= u <= spec.width - 8 and 8 <= v <= spec.height - 8 for u, v in pixels):
            return eye, target


@pytest.mark.parametrize("robot,trials,seed", [("pepper", 10, 2024), ("baxter", 6, 4048),
                                               ("tiago", 6, 6072)])
def test_recognition_on_random_viewpoints_and_lighting(robot, trials, seed):
    config = RobotConfig.load(robot)
    rng = random.Random(seed)
    correct = total = 0
    # The robot's camera model (resolution, field of view, encoding) at random poses; the robot
    # body is left out so that it cannot stand between a random viewpoint and the board.
    with World(None, renderer="tiny") as world:
        spec = config.camera
        table = world.table
        for _trial in range(trials):
            table.deal(rng.randrange(10_000))
            eye, target = _camera_pose(world, spec, rng)
            calibration_light = _random_light(rng)
            first = world.render_view(spec, eye, target, light=calibration_light)
            calibration = calibrate_board(CameraFrame(first, 0.0), expected=table.n_slots)
            reader = BoardReader(calibration, table.deck.palette)
            # Map the reader's slot numbers to the simulator's by position in the image.
            for _state in range(2):
                table.deal(rng.randrange(10_000))
                for slot in range(1, table.n_slots + 1):
                    r = rng.random()
                    if r < 0.35:
                        table.flip(slot)
                    elif r < 0.55:
                        table.remove(slot)
                image = world.render_view(spec, eye, target, light=_random_light(rng))
                gain = rng.uniform(0.55, 1.25)
                image = np.clip(image.astype(np.float32) * gain, 0, 255).astype(np.uint8)
                # Through the camera's wire encoding and back, as the memory receives it.
                wire, step = from_rgb(image, spec.encoding)
                image = to_rgb(wire, spec.width, spec.height, spec.encoding, step)
                readings = reader.read(CameraFrame(image, 0.0))
                truth = _truth_by_image_position(world, table, calibration, spec, eye, target)
                for reading in readings:
                    expected = truth[reading.number]
                    total += 1
                    correct += (reading.state == TRUTH[expected.state]
                                and reading.colour == (expected.colour
                                                       if expected.state == FACE_UP else None))
    accuracy = correct / total
    assert total >= trials * 2 * 12
    assert accuracy >= 0.99, f"{robot}: {correct}/{total} slots read correctly"


def _truth_by_image_position(world, table, calibration, spec, eye, target):
    """The simulator's card under each calibrated slot (projecting card centres into the
    image with the known test camera)."""
    slots = range(1, table.n_slots + 1)
    pixels = dict(zip(slots, _project(spec, eye, target, [table.slot_position(s) for s in slots])))
    out = {}
    for sl in calibration.slots:
        nearest = min(pixels, key=lambda s: math.dist(pixels[s], sl.centre))
        out[sl.number] = table.card_at(nearest)
    assert len({c.slot for c in out.values()}) == len(out), "two slots matched one card"
    return out


def test_removed_cards_are_not_on_the_board_and_flip_turns_cards_over():
    with World(RobotConfig.load("pepper"), renderer="tiny") as world:
        table = world.table
        assert table.n_slots == 12
        assert table.flip(3) == FACE_UP
        assert table.card_at(3).state == FACE_UP
        table.remove(4)
        assert table.card_at(4).state == REMOVED
        with pytest.raises(Exception, match="removed"):
            table.flip(4)
        with pytest.raises(Exception, match="no card slot"):
            table.flip(13)
        colours = [card.colour for card in table.cards]
        assert sorted(set(colours)) == sorted(table.deck.colours())
        assert all(colours.count(c) == 2 for c in set(colours))


def test_calibration_refuses_a_board_it_cannot_see():
    blank = np.full((240, 320, 3), 110, dtype=np.uint8)
    with pytest.raises(Exception, match="no face-down card"):
        calibrate_board(CameraFrame(blank, 0.0))
    with World(RobotConfig.load("pepper"), renderer="tiny") as world:
        image = world.render_robot_camera()
    with pytest.raises(Exception, match="expected 10"):
        calibrate_board(CameraFrame(image, 0.0), expected=10)


def test_a_person_is_seen_only_when_the_robot_faces_them():
    from sim_robots.world.config import load_yaml, resolve_config
    from sim_robots.world.vision import detect_colour_blob

    room = load_yaml(resolve_config("teach_room"))
    person = room["person"]
    config = RobotConfig.load("pepper")
    config = RobotConfig(config.robot, config.namespace, (0.0, 0.0, 0.0),
                         {**config.joints, **room["robot_joints"]}, config.camera)
    with World(config, None, scene="room", renderer="tiny", person_xy=tuple(person["position"]),
               person_rgba=tuple(person["shirt_rgba"])) as world:
        shirt = tuple(person["shirt_rgba"][:3])
        seen = []
        for _ in range(8):  # a full turn in eighths
            seen.append(detect_colour_blob(CameraFrame(world.render_robot_camera(), 0.0), shirt)
                        is not None)
            world.robot.set_twist(0.0, 0.0, math.pi / 4)
            world.step(100)  # one second
            world.robot.set_twist(0.0, 0.0, 0.0)
        bearing = math.atan2(person["position"][1], person["position"][0])
        spec = config.camera
        half_fov = math.atan(math.tan(math.radians(spec.vfov_deg) / 2) * spec.width / spec.height)
        for k, saw in enumerate(seen):
            off = abs((k * math.pi / 4 - bearing + math.pi) % (2 * math.pi) - math.pi)
            if off < half_fov - 0.1:
                assert saw, f"person {off:.2f} rad off the camera axis not seen"
            elif off > half_fov + 0.2:
                assert not saw, f"person {off:.2f} rad off the camera axis 'seen'"
        assert any(seen) and not all(seen)
