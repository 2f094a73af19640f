"""The PyBullet world: a table with face-down cards, one robot, optionally a person.

The world runs headless (``p.DIRECT``) with its own physics client, so several worlds can live
in one process. Cameras render with the EGL plugin when it loads and with TinyRenderer
otherwise. Only the simulation (and the simulated human's hands) use :class:`CardTable`'s
ground truth; the robots see the cards through their camera images.
"""
from __future__ import annotations

import importlib.util
import math
import os
import random
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from sim_robots.world import models
from sim_robots.world.config import CameraSpec, DeckConfig, GameConfig, RobotConfig
from sim_robots.world.screen import HeadScreen

FACE_DOWN, FACE_UP, REMOVED = "face_down", "face_up", "removed"
SCENE_TOLERANCE = 1e-5
"""Largest change of a body or link pose (m, or quaternion component) that still counts as the
same scene for the camera: far below a pixel at any distance the cameras see."""


class WorldError(RuntimeError):
    """An impossible request to the simulated world (unknown card, bad joint, ...)."""


@dataclass(frozen=True)
class Light:
    """Scene lighting passed to the renderer (TinyRenderer honours all of it)."""

    direction: tuple[float, float, float] = (0.4, -0.3, 1.0)
    colour: tuple[float, float, float] = (1.0, 1.0, 1.0)
    ambient: float = 0.6
    diffuse: float = 0.5
    specular: float = 0.05
    shadow: bool = False


def _write_urdf(text: str, directory: Path, name: str) -> str:
    path = directory / f"{name}.urdf"
    path.write_text(text, encoding="utf-8")
    return str(path)


def _matte(client: int, body: int) -> None:
    """Remove specular highlights from every link of ``body`` (plain, matte surfaces)."""
    for link in range(-1, p.getNumJoints(body, physicsClientId=client)):
        p.changeVisualShape(body, link, specularColor=[0, 0, 0], physicsClientId=client)


class Renderer:
    """Chooses and runs the renderer of one physics client.

    ``kind`` is ``"auto"`` (EGL when the plugin loads, else TinyRenderer), ``"egl"`` or
    ``"tiny"``. ``TAIG_SIM_RENDERER`` overrides ``auto``.
    """

    def __init__(self, client: int, kind: str = "auto") -> None:
        if kind == "auto":
            kind = os.environ.get("TAIG_SIM_RENDERER", "auto")
        if kind not in ("auto", "egl", "tiny"):
            raise WorldError(f"renderer must be auto, egl or tiny, got {kind!r}")
        self._client = client
        self._plugin = -1
        self.name = "tiny"
        if kind in ("auto", "egl"):
            spec = importlib.util.find_spec("eglRenderer")
            if spec is not None and spec.origin:
                self._plugin = p.loadPlugin(spec.origin, "_eglRendererPlugin",
                                            physicsClientId=client)
            if self._plugin >= 0:
                self.name = "egl"
            elif kind == "egl":
                raise WorldError("the EGL renderer plugin did not load")

    def render(self, spec: CameraSpec, view: list[float], light: Light, *,
               textures_in_view: bool = True) -> np.ndarray:
        """An RGB ``uint8`` image of shape (height, width, 3).

        ``textures_in_view=False`` (the caller knows no textured surface can be in the image)
        lets EGL skip its shadow-map pass when ``light`` casts no shadow: EGL draws a shadow
        map for every image, ``shadow=0`` or not (on llvmpipe a fixed ~20 ms, most of a
        320x240 image's cost, and its acne stripes show on the unshadowed surfaces). Its
        projective-texture mode, given the camera's own view and projection, draws the same
        geometry, colours and lights without that pass; a textured surface would get its
        texture projected from the camera instead of its own mapping, hence the flag.
        TinyRenderer ignores it.
        """
        proj = p.computeProjectionMatrixFOV(spec.vfov_deg, spec.width / spec.height,
                                            spec.near, spec.far)
        renderer = p.ER_BULLET_HARDWARE_OPENGL if self.name == "egl" else p.ER_TINY_RENDERER
        flags, extra = p.ER_NO_SEGMENTATION_MASK, {}
        if self.name == "egl" and not light.shadow and not textures_in_view:
            flags |= p.ER_USE_PROJECTIVE_TEXTURE
            extra = {"projectiveTextureView": view, "projectiveTextureProj": proj}
        _, _, rgba, _, _ = p.getCameraImage(
            spec.width, spec.height, view, proj, renderer=renderer,
            lightDirection=list(light.direction), lightColor=list(light.colour),
            lightAmbientCoeff=light.ambient, lightDiffuseCoeff=light.diffuse,
            lightSpecularCoeff=light.specular, shadow=int(light.shadow),
            flags=flags, physicsClientId=self._client, **extra)
        image = np.asarray(rgba, dtype=np.uint8).reshape(spec.height, spec.width, 4)
        return np.ascontiguousarray(image[:, :, :3])

    def close(self) -> None:
        """Unload the plugin (if one was loaded)."""
        if self._plugin >= 0:
            p.unloadPlugin(self._plugin, physicsClientId=self._client)
            self._plugin = -1


@dataclass
class Card:
    """One card's simulated state."""

    slot: int
    colour: str
    body: int
    state: str = FACE_DOWN


class CardTable:
    """The table and its deck: deal, flip and remove cards (the simulation's ground truth)."""

    def __init__(self, client: int, game: GameConfig, urdf_dir: Path, centre=(0.0, 0.0)) -> None:
        self._client = client
        self.game = game
        self.deck: DeckConfig = game.deck
        self.centre = centre
        length, width, height = game.table_size
        self.top_z = height
        self.body = p.loadURDF(
            _write_urdf(models.table_urdf(length, width, height, game.table_rgba), urdf_dir,
                        "table"),
            [centre[0], centre[1], 0], useFixedBase=True, physicsClientId=client)
        self._slot_xy = self._layout()
        self.cards: list[Card] = []
        deck = self.deck
        for _i, colour in enumerate(deck.colours()):
            rgba = (*deck.palette[colour], 1.0)
            path = _write_urdf(models.card_urdf(deck.card_size, deck.thickness, rgba), urdf_dir,
                               f"card_{colour}")
            for _k in range(2):
                body = p.loadURDF(path, [0, 0, -1], useFixedBase=True, physicsClientId=client)
                self.cards.append(Card(slot=0, colour=colour, body=body))
        self._removed_count = {"left": 0, "right": 0}
        self.deal(game.seed)

    @property
    def n_slots(self) -> int:
        """Number of card slots (2 per pair)."""
        return len(self._slot_xy)

    def _layout(self) -> list[tuple[float, float]]:
        deck = self.deck
        pitch_x = deck.card_size[0] + deck.gap
        pitch_y = deck.card_size[1] + deck.gap
        slots = []
        for index in range(deck.n_cards):
            row, col = divmod(index, deck.columns)
            in_row = min(deck.columns, deck.n_cards - row * deck.columns)
            x = ((deck.rows - 1) / 2.0 - row) * pitch_x
            y = ((in_row - 1) / 2.0 - col) * pitch_y
            slots.append((self.centre[0] + x, self.centre[1] + y))
        return slots

    def slot_position(self, slot: int) -> tuple[float, float, float]:
        """World position of a slot's centre on the table top (slots count from 1)."""
        self._check_slot(slot)
        x, y = self._slot_xy[slot - 1]
        return (x, y, self.top_z)

    def _check_slot(self, slot: int) -> None:
        if not isinstance(slot, int) or not 1 <= slot <= self.n_slots:
            raise WorldError(f"no card slot {slot!r}: slots are 1..{self.n_slots}")

    def card_at(self, slot: int) -> Card:
        """The card dealt to ``slot``."""
        self._check_slot(slot)
        for card in self.cards:
            if card.slot == slot:
                return card
        raise WorldError(f"no card was dealt to slot {slot}")

    def deal(self, seed: int | None) -> None:
        """Shuffle with ``seed`` and lay every card face down in its slot."""
        order = list(range(len(self.cards)))
        random.Random(seed).shuffle(order)
        for slot, index in enumerate(order, start=1):
            card = self.cards[index]
            card.slot = slot
            card.state = FACE_DOWN
            self._place(card)
        self._removed_count = {"left": 0, "right": 0}

    def _place(self, card: Card, pile: str | None = None) -> None:
        half = self.deck.thickness / 2.0
        if card.state == REMOVED:
            side = 1.0 if pile == "left" else -1.0
            count = self._removed_count[pile or "right"]
            length, width, _ = self.game.table_size
            x = self.centre[0] + length / 2 - 0.08
            y = self.centre[1] + side * (width / 2 - 0.07)
            pos = [x, y, self.top_z + half + count * self.deck.thickness]
            orn = p.getQuaternionFromEuler([0, 0, 0])
        else:
            x, y, z = self.slot_position(card.slot)
            pos = [x, y, z + half]
            roll = 0.0 if card.state == FACE_UP else math.pi
            orn = p.getQuaternionFromEuler([roll, 0, 0])
        p.resetBasePositionAndOrientation(card.body, pos, orn, physicsClientId=self._client)

    def flip(self, slot: int) -> str:
        """Turn the card in ``slot`` over; returns its new state."""
        card = self.card_at(slot)
        if card.state == REMOVED:
            raise WorldError(f"card {slot} has been removed from the table")
        card.state = FACE_UP if card.state == FACE_DOWN else FACE_DOWN
        self._place(card)
        return card.state

    def remove(self, slot: int, pile: str = "right") -> None:
        """Take the card in ``slot`` off the board onto a pile (``left``/``right`` of the
        robot)."""
        card = self.card_at(slot)
        if card.state == REMOVED:
            raise WorldError(f"card {slot} has already been removed")
        if pile not in self._removed_count:
            raise WorldError(f"pile must be 'left' or 'right', got {pile!r}")
        card.state = REMOVED
        self._place(card, pile)
        self._removed_count[pile] += 1

    def view(self) -> list[dict]:
        """What a person at the table sees: each slot's state and, face up, its colour."""
        out = []
        for slot in range(1, self.n_slots + 1):
            card = self.card_at(slot)
            entry = {"slot": slot, "state": card.state}
            if card.state == FACE_UP:
                entry["colour"] = card.colour
            out.append(entry)
        return out


class SimRobot:
    """A robot body in the world: joints by name, a camera link, a kinematic base.

    What the body is (model, camera link, base, pointing arm) comes from the robot's profile
    (:mod:`sim_robots.robots.profiles`); nothing here depends on which robot it is.
    """

    def __init__(self, client: int, config: RobotConfig, urdf_dir: Path) -> None:
        self._client = client
        self.config = config
        self.profile = config.profile
        self.kind = config.robot
        x, y, yaw = config.base_pose
        self.body = p.loadURDF(_write_urdf(self.profile.model(), urdf_dir, self.kind), [x, y, 0],
                               p.getQuaternionFromEuler([0, 0, yaw]), useFixedBase=True,
                               flags=p.URDF_USE_SELF_COLLISION * 0, physicsClientId=client)
        self.pose = [x, y, yaw]
        self.twist = (0.0, 0.0, 0.0)
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {}
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, j, physicsClientId=client)
            self.link_index[info[12].decode()] = j
            if info[2] != p.JOINT_FIXED:
                self.joint_index[info[1].decode()] = j
        self.joint_names = list(self.joint_index)
        self.camera_link = self.link_index[self.profile.camera_link]
        self.targets = {name: 0.0 for name in self.joint_names}
        self.set_joint_targets(config.joints, snap=True)

    def set_joint_targets(self, targets: dict[str, float], snap: bool = False) -> None:
        """Command joint positions (rad or m); ``snap`` places the joints there at once.

        Unknown joint names raise :class:`WorldError`.
        """
        for name, value in targets.items():
            if name not in self.joint_index:
                raise WorldError(f"{self.kind} has no joint {name!r}; joints are "
                                 f"{', '.join(self.joint_names)}")
            if not math.isfinite(value):
                raise WorldError(f"joint {name!r} target must be finite, got {value}")
            self.targets[name] = float(value)
            if snap:
                p.resetJointState(self.body, self.joint_index[name], float(value),
                                  physicsClientId=self._client)
        indices = [self.joint_index[n] for n in self.joint_names]
        p.setJointMotorControlArray(self.body, indices, p.POSITION_CONTROL,
                                    targetPositions=[self.targets[n] for n in self.joint_names],
                                    forces=[200.0] * len(indices), physicsClientId=self._client)

    def joint_states(self) -> tuple[list[str], list[float], list[float]]:
        """Names, positions and velocities of the movable joints."""
        indices = [self.joint_index[n] for n in self.joint_names]
        states = p.getJointStates(self.body, indices, physicsClientId=self._client)
        return (list(self.joint_names), [s[0] for s in states], [s[1] for s in states])

    def set_twist(self, vx: float, vy: float, wz: float) -> None:
        """Base velocity in the robot frame, as the profile's base takes it (a differential
        base drops ``vy``); a fixed base or a value that is not finite raises
        :class:`WorldError`."""
        base = self.profile.base
        if not base.moves:
            raise WorldError(f"the {self.profile.title} robot's base is fixed; it has no cmd_vel")
        if not all(math.isfinite(v) for v in (vx, vy, wz)):
            raise WorldError(f"a twist must be finite, got ({vx}, {vy}, {wz})")
        self.twist = (float(vx), float(vy) if base.kind == "holonomic" else 0.0, float(wz))

    def integrate(self, dt: float) -> None:
        """Move the base by its twist for ``dt`` seconds."""
        vx, vy, wz = self.twist
        if vx == vy == wz == 0.0:
            return
        x, y, yaw = self.pose
        x += (vx * math.cos(yaw) - vy * math.sin(yaw)) * dt
        y += (vx * math.sin(yaw) + vy * math.cos(yaw)) * dt
        yaw = math.atan2(math.sin(yaw + wz * dt), math.cos(yaw + wz * dt))
        self.pose = [x, y, yaw]
        p.resetBasePositionAndOrientation(self.body, [x, y, 0],
                                          p.getQuaternionFromEuler([0, 0, yaw]),
                                          physicsClientId=self._client)

    def _camera_frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The camera's position, forward and up directions (world frame), its pitch applied."""
        state = p.getLinkState(self.body, self.camera_link, computeForwardKinematics=True,
                               physicsClientId=self._client)
        pos, rot = np.asarray(state[4]), np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        pitch = self.config.camera.pitch_rad
        forward = rot @ np.array([math.cos(pitch), 0.0, -math.sin(pitch)])
        up = rot @ np.array([math.sin(pitch), 0.0, math.cos(pitch)])
        return pos, forward, up

    def camera_ray(self, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
        """The camera's position and the unit direction through pixel ``(u, v)`` (world frame)."""
        pos, forward, up = self._camera_frame()
        camera = self.config.camera
        right = np.cross(forward, up)
        f = camera.fy
        ray = forward + (u - camera.width / 2.0) / f * right - (v - camera.height / 2.0) / f * up
        return pos, ray / np.linalg.norm(ray)

    def link_pose(self, link: str) -> tuple[np.ndarray, np.ndarray]:
        """Position and rotation matrix of ``link`` in the world frame."""
        if link not in self.link_index:
            raise WorldError(f"{self.kind} has no link {link!r}")
        state = p.getLinkState(self.body, self.link_index[link], computeForwardKinematics=True,
                               physicsClientId=self._client)
        return np.asarray(state[4]), np.array(p.getMatrixFromQuaternion(state[5])).reshape(3, 3)

    def point_pose(self, target) -> dict[str, float]:
        """Arm joint targets that point the profile's pointing arm at the world point
        ``target`` (:mod:`sim_robots.robots.pointing`); :class:`WorldError` for a robot without one."""
        arm = self.profile.arm
        if arm is None:
            raise WorldError(f"the {self.profile.title} robot has no pointing arm")
        return arm.pointer.solve(self.link_pose, target)

    def point_at_pixel(self, u: float, v: float) -> dict[str, float] | None:
        """:meth:`point_pose` at what the camera sees at pixel ``(u, v)`` (None when the ray
        hits nothing within 5 m) — the simulator resolves the image point as a robot's
        controller would with its own kinematics."""
        origin, ray = self.camera_ray(u, v)
        hit = p.rayTest(origin.tolist(), (origin + 5.0 * ray).tolist(),
                        physicsClientId=self._client)[0]
        if hit[0] < 0:
            return None
        return self.point_pose(hit[3])

    def camera_view(self) -> list[float]:
        """The view matrix of the robot's camera from its link pose."""
        pos, forward, up = self._camera_frame()
        return p.computeViewMatrix(pos.tolist(), (pos + forward).tolist(), up.tolist())


class World:
    """A headless PyBullet world holding a robot and either the card table or a person.

    ``scene`` is ``"game"`` (a :class:`GameConfig` is loaded unless given) or ``"room"`` (the
    teaching room with a person; ``person_xy`` places them).
    """

    def __init__(self, robot: RobotConfig | None, game: GameConfig | None = None, *,
                 scene: str = "game", renderer: str = "auto", time_step: float = 0.01,
                 person_xy: tuple[float, float] | None = None,
                 person_rgba: tuple[float, float, float, float] = (0.85, 0.1, 0.1, 1.0),
                 floor_rgba: tuple[float, float, float, float] | None = None) -> None:
        if scene not in ("game", "room"):
            raise WorldError(f"scene must be 'game' or 'room', got {scene!r}")
        if time_step <= 0:
            raise WorldError(f"time_step must be positive, got {time_step}")
        self.client = p.connect(p.DIRECT)
        self.time_step = time_step
        self.sim_time = 0.0
        self.steps = 0
        self._tmp = tempfile.TemporaryDirectory(prefix="taig_sim_")
        urdf_dir = Path(self._tmp.name)
        p.setGravity(0, 0, -9.81, physicsClientId=self.client)
        p.setTimeStep(time_step, physicsClientId=self.client)
        self.renderer = Renderer(self.client, renderer)
        self.renders = 0
        """Camera images actually rendered (an unchanged scene reuses the last one)."""
        self._camera_cache: tuple[Light, np.ndarray, np.ndarray] | None = None
        if scene == "game" and game is None:
            game = GameConfig.load()
        floor = floor_rgba or (game.floor_rgba if game else (0.3, 0.28, 0.26, 1.0))
        floor_shape = p.createVisualShape(p.GEOM_BOX, halfExtents=[6, 6, 0.01], rgbaColor=floor,
                                          physicsClientId=self.client)
        floor_col = p.createCollisionShape(p.GEOM_BOX, halfExtents=[6, 6, 0.01],
                                           physicsClientId=self.client)
        p.createMultiBody(0, floor_col, floor_shape, [0, 0, -0.01], physicsClientId=self.client)
        self.table = CardTable(self.client, game, urdf_dir) if scene == "game" else None
        self.person = None
        if scene == "room" and person_xy is not None:
            self.person = p.loadURDF(
                _write_urdf(models.person_urdf(person_rgba), urdf_dir, "person"),
                [person_xy[0], person_xy[1], 0], useFixedBase=True, physicsClientId=self.client)
        self.robot = SimRobot(self.client, robot, urdf_dir) if robot is not None else None
        self.light = Light()
        for body in range(p.getNumBodies(physicsClientId=self.client)):
            _matte(self.client, p.getBodyUniqueId(body, physicsClientId=self.client))
        self.screen: HeadScreen | None = None
        screen = self.robot.profile.screen if self.robot is not None else None
        if screen is not None:
            self.screen = HeadScreen(self.client, self.robot.body,
                                     self.robot.link_index[screen.link], screen.offset,
                                     *screen.half_size, urdf_dir)

    def step(self, n: int = 1) -> None:
        """Advance the physics ``n`` steps (moving the robot base by its twist)."""
        for _ in range(n):
            if self.robot is not None:
                self.robot.integrate(self.time_step)
            p.stepSimulation(physicsClientId=self.client)
            self.sim_time += self.time_step
            self.steps += 1
        if self.screen is not None:
            self.screen.follow()

    def scene_state(self, *, screen: bool = True) -> np.ndarray:
        """Everything a camera image of this world depends on besides the camera and the light,
        as one flat array: each body's pose, each link's pose, and the head screen's picture.

        Whatever changes how a body looks without moving it must show up here (the head
        screen's :attr:`~sim_robots.world.screen.HeadScreen.version` does; ``screen=False`` leaves
        the picture out, for a camera that cannot see the screen's face)."""
        client = self.client
        values: list[float] = []
        for index in range(p.getNumBodies(physicsClientId=client)):
            body = p.getBodyUniqueId(index, physicsClientId=client)
            position, orientation = p.getBasePositionAndOrientation(body,
                                                                    physicsClientId=client)
            values += position
            values += orientation
            links = p.getNumJoints(body, physicsClientId=client)
            if links:
                for state in p.getLinkStates(body, list(range(links)),
                                             computeForwardKinematics=True,
                                             physicsClientId=client):
                    values += state[4]
                    values += state[5]
        if screen and self.screen is not None:
            values.append(float(self.screen.version))
        return np.asarray(values)

    def render_robot_camera(self, light: Light | None = None, *,
                            reuse: bool = True) -> np.ndarray:
        """The robot camera's RGB image (height x width x 3, uint8, read-only).

        When nothing in the scene moved by more than :data:`SCENE_TOLERANCE` since the last
        image (and the light is the same), that image is returned again: the renderer is
        deterministic, so it would draw the same pixels (EGL on llvmpipe: within one
        intensity level). ``reuse=False`` always renders.

        A robot's head screen faces away from its own camera, so a new picture on it is not
        a change for this camera, and the image is drawn as one without textured surfaces
        (:meth:`Renderer.render`); the screen is the only textured surface in these worlds.
        """
        if self.robot is None:
            raise WorldError("this world has no robot")
        light = light or self.light
        state = self.scene_state(screen=False)
        cached = self._camera_cache
        if reuse and cached is not None and cached[0] == light \
                and cached[1].shape == state.shape \
                and float(np.max(np.abs(cached[1] - state))) <= SCENE_TOLERANCE:
            return cached[2]
        image = self.renderer.render(self.robot.config.camera, self.robot.camera_view(), light,
                                     textures_in_view=False)
        image.setflags(write=False)
        self.renders += 1
        self._camera_cache = (light, state, image)
        return image

    def render_view(self, spec: CameraSpec, eye, target, up=(0, 0, 1),
                    light: Light | None = None) -> np.ndarray:
        """An RGB image from an arbitrary viewpoint (for pictures and tests)."""
        view = p.computeViewMatrix(list(eye), list(target), list(up))
        return self.renderer.render(spec, view, light or self.light)

    def close(self) -> None:
        """Disconnect the physics client and delete the generated model files."""
        if self.client >= 0:
            self.renderer.close()
            p.disconnect(physicsClientId=self.client)
            self.client = -1
        self._tmp.cleanup()

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
