"""Memory objects of the simulated robots: ROS subscriptions behind the shared game fields.

A :class:`RobotMemory` subscribes to its robot's ``camera/image_raw`` and
``camera/camera_info`` (on first use, i.e. when ``initialize`` asks for the camera) and
``joint_states`` and keeps the newest image in the common format
of :mod:`sim_robots.vision` — RGB, whatever the camera's encoding — together with the camera's
calibration. The shared game primitives only ever see that. Subclasses add what differs per
robot (Pepper's speech and base, Baxter's screen and arms).

The memory spins its own small rclpy node on a background thread, in the namespace of the node
it is given (the primitive server's), so its subscriptions keep flowing while a primitive runs.
"""
from __future__ import annotations

import json
import threading
import time
from typing import Any

from sim_robots.config import GameConfig
from sim_robots.matching_game import GameState
from sim_robots.vision import CameraCalibration, CameraFrame, to_rgb
from taig_core import BaseMemory


class RobotMemory(BaseMemory):
    """Common part of the Pepper-like and Baxter-like memories.

    ``node`` is the hosting rclpy node (its namespace and context are used); without one the
    memory initialises rclpy itself and uses ``namespace``. ``game`` names the game config
    (``config/sim/<game>.yaml``); ``seed`` overrides its seed; ``abandon_after_s`` overrides how
    long an unchanged board means an abandoned game.
    """

    ROBOT = "robot"

    def __init__(self, node: Any = None, *, namespace: str | None = None,
                 game: str = "matching_game", seed: int | None = None,
                 abandon_after_s: float | None = None, frame_timeout: float = 10.0) -> None:
        super().__init__()
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import QoSProfile
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String

        if node is not None:
            context = node.context
            namespace = node.get_namespace()
        else:
            context = None
            if not rclpy.ok():
                rclpy.init()
            namespace = namespace or "/" + self.ROBOT
        self.namespace = namespace
        self._node = rclpy.create_node(f"{self.ROBOT}_memory", namespace=namespace,
                                       context=context)
        # Process-wide --ros-args -p overrides reach this node too, so the primitive server's
        # command line can set them; constructor arguments win.
        declare = self._node.declare_parameter
        game = declare("game_config", game).value
        if seed is None and int(declare("seed", -1).value) >= 0:
            seed = int(self._node.get_parameter("seed").value)
        if abandon_after_s is None and float(declare("abandon_after_s", 0.0).value) > 0:
            abandon_after_s = float(self._node.get_parameter("abandon_after_s").value)
        frame_timeout = float(declare("frame_timeout", float(frame_timeout)).value)
        cfg = GameConfig.load(game)
        self.game = GameState(palette=dict(cfg.deck.palette),
                              partner_name=str(cfg.human.get("name", "partner")),
                              seed=cfg.seed if seed is None else int(seed),
                              abandon_after_s=(cfg.abandon_after_s if abandon_after_s is None
                                               else float(abandon_after_s)))
        if frame_timeout <= 0:
            raise ValueError(f"frame_timeout must be positive, got {frame_timeout}")
        self.frame_timeout = float(frame_timeout)
        self._lock = threading.Lock()
        self._image_msg = None
        self._frame: CameraFrame | None = None
        self._frame_event = threading.Condition(self._lock)
        self.calibration: CameraCalibration | None = None
        self.joint_positions: dict[str, float] = {}
        node_ = self._node
        # Reliable, newest only: best-effort loses fragments of 900 kB images.
        self._camera_types = (Image, CameraInfo, QoSProfile(depth=1))
        self._camera_subscribed = False
        node_.create_subscription(JointState, "joint_states", self._on_joints, 10)
        self._report_pub = node_.create_publisher(String, "game/report", QoSProfile(depth=50))
        self._string = String
        self._setup(node_)
        self._executor = SingleThreadedExecutor(context=node_.context)
        self._executor.add_node(node_)
        self._spin = threading.Thread(target=self._spin_forever, name=f"{self.ROBOT}_memory",
                                      daemon=True)
        self._running = True
        self._spin.start()

    def _setup(self, node: Any) -> None:
        """Subclasses create their robot-specific publishers and subscriptions here."""

    def _spin_forever(self) -> None:
        while self._running:
            try:
                self._executor.spin_once(timeout_sec=0.1)
            except Exception:  # noqa: BLE001 - shutdown races end the loop
                if not self._running or not self._node.context.ok():
                    return
                raise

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
        with self._lock:
            if self._camera_subscribed:
                return
            self._camera_subscribed = True
        image, info, qos = self._camera_types
        self._node.create_subscription(image, "camera/image_raw", self._on_image, qos)
        self._node.create_subscription(info, "camera/camera_info", self._on_info, qos)

    # ---- what the primitives use -----------------------------------------------------------
    def wait_for_camera(self, timeout: float | None = None) -> CameraCalibration:
        """Block until an image and the camera's calibration have arrived; store and return the
        calibration. Raises :class:`TimeoutError` after ``timeout`` (default frame_timeout)."""
        self._ensure_camera()
        deadline = time.monotonic() + (timeout or self.frame_timeout)
        with self._lock:
            while self._image_msg is None or getattr(self, "_camera_info", None) is None:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"no camera image and camera_info on "
                                       f"{self.namespace}/camera within "
                                       f"{timeout or self.frame_timeout:.1f} s")
                self._frame_event.wait(min(left, 0.1))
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
                    raise TimeoutError(f"no camera image on {self.namespace}/camera/image_raw "
                                       f"within {self.frame_timeout:.1f} s")
                self._frame_event.wait(min(left, 0.1))
            if self._frame is None:
                self._frame = CameraFrame(
                    to_rgb(msg.data, msg.width, msg.height, msg.encoding, msg.step), stamp,
                    self.calibration)
            return self._frame

    def now(self) -> float:
        """The ROS clock, in seconds."""
        return self._node.get_clock().now().nanoseconds * 1e-9

    def report(self, event: str, state: dict[str, Any]) -> None:
        """Publish what the robot believes on ``game/report`` (JSON)."""
        self._report_pub.publish(self._string(data=json.dumps({"event": event, **state})))

    def publish_text(self, publisher: Any, text: str) -> None:
        """Publish a std_msgs/String."""
        publisher.publish(self._string(data=text))

    def close(self) -> None:
        """Stop the memory's node and thread."""
        if not self._running:
            return
        self._running = False
        self._spin.join(timeout=2.0)
        self._executor.shutdown(timeout_sec=1.0)
        self._node.destroy_node()

    def memory_name(self) -> str:
        return f"{self.ROBOT.capitalize()}_Memory"
