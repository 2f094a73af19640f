"""Memory objects of the simulated robots: ROS subscriptions behind the shared game fields.

A :class:`RobotMemory` subscribes to its robot's camera image and camera info (on first use,
i.e. when ``initialize`` asks for the camera) and joint states — the topics its profile
(:mod:`sim_robots.robots.profiles`) names — and keeps the newest image in the common format
of :mod:`sim_robots.world.vision` — RGB, whatever the camera's encoding — together with the camera's
calibration. The shared game primitives only ever see that. Subclasses add what differs per
robot (Pepper's speech and base, Baxter's screen and arms).

Lifecycle (:mod:`taig_core.lifecycle`): construction holds only the settings; ``setup(context)``
takes the hosting node (the primitive server's, ``context.node``), declares the memory's
parameters on it, loads the game config and creates the subscriptions and publishers — the
subscriptions in a callback group of their own, so they keep flowing on the host's
multi-threaded executor while a primitive (in the server's call group) waits for a camera
frame. ``shutdown()`` removes every subscription and publisher the memory (and its subclass's
``_setup``) created on the node, so the host can go on without it. The memory has no node or
thread of its own: its host sees and stops everything it uses.
"""
from __future__ import annotations

import json
import threading
import time
from typing import Any

from sim_robots.robots.profiles import RobotProfile, profile
from sim_robots.tasks.matching_game.primitives import GameState
from sim_robots.world.config import GameConfig
from sim_robots.world.vision import CameraCalibration, CameraFrame, to_rgb
from taig_core import BaseMemory, SetupContext, TaigError

CAMERA_IDLE_S = 2.0
"""A camera no primitive asked an image of for this long is unsubscribed, so its simulator
stops rendering for nobody (host parameter ``camera_idle_s``); the next request subscribes
again and waits for an image taken after it."""


class RobotMemory(BaseMemory):
    """Common part of the robots' memories.

    ``game`` names the game config (``config/sim/<game>.yaml``); ``seed`` overrides its seed;
    ``abandon_after_s`` overrides how long an unchanged board means an abandoned game. At
    setup, the host node's parameters ``game_config`` and ``frame_timeout`` (when set, e.g.
    ``--ros-args -p game_config:=...``) replace the constructor's values, ``camera_idle_s``
    sets :data:`CAMERA_IDLE_S`, and ``seed`` and
    ``abandon_after_s`` apply where the constructor left them unset. Nothing touches ROS before
    :meth:`setup`.
    """

    ROBOT = "robot"

    def __init__(self, *, game: str = "matching_game", seed: int | None = None,
                 abandon_after_s: float | None = None, frame_timeout: float = 10.0) -> None:
        super().__init__()
        if frame_timeout <= 0:
            raise ValueError(f"frame_timeout must be positive, got {frame_timeout}")
        self._settings = (game, seed, abandon_after_s, float(frame_timeout))
        self.namespace = "/" + self.ROBOT
        self.frame_timeout = float(frame_timeout)
        self.game: GameState | None = None
        self._node: Any = None
        self._subscriptions: list[Any] = []
        self._publishers: list[Any] = []
        self._lock = threading.Lock()
        self._image_msg = None
        self._camera_info: CameraCalibration | None = None
        self._frame: CameraFrame | None = None
        self._frame_event = threading.Condition(self._lock)
        self.calibration: CameraCalibration | None = None
        self.joint_positions: dict[str, float] = {}
        self._camera_subscribed = False
        self._camera_subscriptions: list[Any] = []
        self._camera_used = 0.0
        self._camera_idle_s = CAMERA_IDLE_S
        self._idle_timer: Any = None

    @property
    def profile(self) -> RobotProfile:
        """This robot's profile (by :attr:`ROBOT`): the topics the memory and its parts use."""
        return profile(self.ROBOT)

    # ---- lifecycle ---------------------------------------------------------------------------
    def setup(self, context: SetupContext) -> None:
        """Subscribe and publish on the host's node (``context.node``); load the game config."""
        node = context.node
        if node is None:
            raise TaigError(f"{type(self).__name__} needs a ROS node: host it in a primitive "
                            "server (-p memory:=module:Class)")
        from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
        from rclpy.qos import QoSProfile
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String

        game, seed, abandon_after_s, frame_timeout = self._settings
        game = self._parameter(node, "game_config", game)
        if seed is None and int(self._parameter(node, "seed", -1)) >= 0:
            seed = int(self._parameter(node, "seed", -1))
        if abandon_after_s is None and float(self._parameter(node, "abandon_after_s", 0.0)) > 0:
            abandon_after_s = float(self._parameter(node, "abandon_after_s", 0.0))
        frame_timeout = float(self._parameter(node, "frame_timeout", frame_timeout))
        if frame_timeout <= 0:
            raise ValueError(f"frame_timeout must be positive, got {frame_timeout}")
        camera_idle_s = float(self._parameter(node, "camera_idle_s", CAMERA_IDLE_S))
        if camera_idle_s <= 0:
            raise ValueError(f"camera_idle_s must be positive, got {camera_idle_s}")
        self._camera_idle_s = camera_idle_s
        cfg = GameConfig.load(game)
        self.game = GameState(palette=dict(cfg.deck.palette),
                              partner_name=str(cfg.human.get("name", "partner")),
                              seed=cfg.seed if seed is None else int(seed),
                              abandon_after_s=(cfg.abandon_after_s if abandon_after_s is None
                                               else float(abandon_after_s)))
        self.frame_timeout = frame_timeout
        self.namespace = node.get_namespace()
        self._node = node
        subscriptions, publishers = list(node.subscriptions), list(node.publishers)
        self._group = MutuallyExclusiveCallbackGroup()
        # Reliable, newest only: best-effort loses fragments of 900 kB images.
        self._camera_types = (Image, CameraInfo, QoSProfile(depth=1))
        node.create_subscription(JointState, self.profile.joint_states_topic, self._on_joints,
                                 10, callback_group=self._group)
        self._report_pub = node.create_publisher(String, "game/report", QoSProfile(depth=50))
        self._string = String
        self._setup(node)
        # what this memory created (its subclass's _setup included), for shutdown to remove
        self._subscriptions = [s for s in node.subscriptions if s not in subscriptions]
        self._publishers = [p for p in node.publishers if p not in publishers]
        self._idle_timer = node.create_timer(min(1.0, camera_idle_s / 2),
                                             self.release_idle_camera, callback_group=self._group)

    def shutdown(self) -> None:
        """Remove this memory's subscriptions and publishers from the host node; nothing to do
        when setup never got that far."""
        node, self._node = self._node, None
        subscriptions, self._subscriptions = self._subscriptions, []
        publishers, self._publishers = self._publishers, []
        timer, self._idle_timer = self._idle_timer, None
        with self._lock:
            self._camera_subscribed = False
            self._camera_subscriptions = []
        if node is None:
            return
        if timer is not None:
            node.destroy_timer(timer)
        for subscription in subscriptions:
            node.destroy_subscription(subscription)
        for publisher in publishers:
            node.destroy_publisher(publisher)

    @staticmethod
    def _parameter(node: Any, name: str, default: Any) -> Any:
        """Parameter ``name`` of the host node, declared with ``default`` when it is new.

        Process-wide ``--ros-args -p`` overrides reach the host node, so the primitive server's
        command line sets them.
        """
        if node.has_parameter(name):
            return node.get_parameter(name).value
        return node.declare_parameter(name, default).value

    def _setup(self, node: Any) -> None:
        """Subclasses create their robot-specific publishers and subscriptions here."""

    # ---- callbacks ---------------------------------------------------------------------------
    def _on_image(self, msg: Any) -> None:
        with self._lock:
            self._image_msg = msg
            self._frame = None
            self._frame_event.notify_all()

    def _on_info(self, msg: Any) -> None:
        calibration = CameraCalibration.from_k(msg.width, msg.height, list(msg.k),
                                               msg.header.frame_id)
        with self._lock:
            self._camera_info = calibration

    def _on_joints(self, msg: Any) -> None:
        with self._lock:
            self.joint_positions = dict(zip(msg.name, msg.position))

    def _ensure_camera(self) -> None:
        # The camera is subscribed on first use (initialise), so an idle robot's simulator
        # does not render for nobody.
        node = self._node
        if node is None:
            raise TaigError(f"{type(self).__name__} is not set up: its host calls setup(context) "
                            "with a ROS node before any primitive runs")
        with self._lock:
            self._camera_used = time.monotonic()
            if self._camera_subscribed:
                return
            self._camera_subscribed = True
        image, info, qos = self._camera_types
        image_topic, info_topic = self.profile.camera_topics
        for msg_type, topic, callback in ((image, image_topic, self._on_image),
                                          (info, info_topic, self._on_info)):
            subscription = node.create_subscription(msg_type, topic, callback, qos,
                                                    callback_group=self._group)
            self._subscriptions.append(subscription)
            self._camera_subscriptions.append(subscription)

    def release_idle_camera(self, now: float | None = None) -> bool:
        """Unsubscribe the camera when no image was asked for in ``camera_idle_s`` (checked by
        a timer of the memory); True when it did. The last image is dropped with it, so a
        later request never gets an image older than itself."""
        node = self._node
        now = time.monotonic() if now is None else now
        with self._lock:
            if node is None or not self._camera_subscribed or \
                    now - self._camera_used < self._camera_idle_s:
                return False
            self._camera_subscribed = False
            released, self._camera_subscriptions = self._camera_subscriptions, []
            self._image_msg = None
            self._frame = None
        for subscription in released:
            self._subscriptions.remove(subscription)
            node.destroy_subscription(subscription)
        return True

    # ---- what the primitives use -----------------------------------------------------------
    def wait_for_camera(self, timeout: float | None = None) -> CameraCalibration:
        """Block until an image and the camera's calibration have arrived; store and return the
        calibration. Raises :class:`TimeoutError` after ``timeout`` (default frame_timeout)."""
        self._ensure_camera()
        deadline = time.monotonic() + (timeout or self.frame_timeout)
        with self._lock:
            while self._image_msg is None or self._camera_info is None:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"no camera image and camera info on "
                                       f"{self._camera_where()} within "
                                       f"{timeout or self.frame_timeout:.1f} s")
                self._frame_event.wait(min(left, 0.1))
                self._camera_used = time.monotonic()
            self.calibration = self._camera_info
        return self.calibration

    def latest_frame(self, newer_than: float | None = None) -> CameraFrame:
        """The newest camera image in the common format (RGB uint8 + calibration).

        With ``newer_than`` (a ROS time in seconds), waits for an image stamped later. Raises
        :class:`TimeoutError` when none comes within ``frame_timeout``."""
        self._ensure_camera()
        deadline = time.monotonic() + self.frame_timeout
        with self._lock:
            while True:
                msg = self._image_msg
                if msg is not None:
                    stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
                    if newer_than is None or stamp > newer_than:
                        break
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"no camera image on {self._camera_where(info=False)}"
                                       f" within {self.frame_timeout:.1f} s")
                self._frame_event.wait(min(left, 0.1))
                self._camera_used = time.monotonic()
            if self._frame is None:
                self._frame = CameraFrame(
                    to_rgb(msg.data, msg.width, msg.height, msg.encoding, msg.step), stamp,
                    self.calibration)
            return self._frame

    def _camera_where(self, info: bool = True) -> str:
        topics = self.profile.camera_topics if info else self.profile.camera_topics[:1]
        return " and ".join(f"{self.namespace.rstrip('/')}/{topic}" for topic in topics)

    def now(self) -> float:
        """The ROS clock, in seconds."""
        return self._node.get_clock().now().nanoseconds * 1e-9

    def report(self, event: str, state: dict[str, Any]) -> None:
        """Publish what the robot believes on ``game/report`` (JSON)."""
        self._report_pub.publish(self._string(data=json.dumps({"event": event, **state})))

    def publish_text(self, publisher: Any, text: str) -> None:
        """Publish a std_msgs/String."""
        publisher.publish(self._string(data=text))

    def memory_name(self) -> str:
        return f"{self.ROBOT.capitalize()}_Memory"
