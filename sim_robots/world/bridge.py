"""``robot_sim``: one simulated robot at its table (or in the teaching room) on ROS topics.

The node owns a headless PyBullet :class:`~sim_robots.world.world.World` and steps it in real time,
on a physics thread of its own (an executor timer at the physics rate cost the node a ROS
wake-up per step and let every callback delay the physics); the executor renders the camera
at its rate, only while someone subscribes, and re-sends the last image while the scene is
still (:meth:`~sim_robots.world.world.World.render_robot_camera`). The camera's and the odometry's
timers run only while their topics have a subscriber (the publishers' matched events start
and stop them): a timer that woke to find nobody listening cost an idle Pepper 65 executor
wake-ups a second.
Which topics it serves follows from the robot's profile (:mod:`sim_robots.robots.profiles`); names are
relative to the node's namespace (``-r __ns:=/pepper``, ``/baxter`` or ``/tiago``):

Every robot
  ``camera/image_raw`` (sensor_msgs/Image, in the camera's encoding: Pepper 320x240 rgb8,
  Baxter 640x480 bgr8, TIAGo 400x300 rgba8), ``camera/camera_info`` (same stamp),
  ``joint_states`` (sensor_msgs/JointState).
A moving base (Pepper holonomic, TIAGo differential)
  ``cmd_vel`` (geometry_msgs/Twist, in; the base stops 0.5 s after the last one),
  ``odom`` (nav_msgs/Odometry, out at ``odom_rate_hz`` while someone subscribes: the base's
  pose in ``<robot>/odom`` and the twist it really moves with, in ``<robot>/base_link``).
A voice (Pepper ``speech``, TIAGo ``tts``)
  std_msgs/String, in: what it says; spoken to a WAV with espeak-ng in the profile's voice
  when installed; Pepper's arms gesture while it talks (:mod:`sim_robots.robots.gestures`).
A pointing arm (Pepper, TIAGo)
  ``gesture`` (std_msgs/String JSON ``{"gesture": "point", "pixel": [u, v]}``, in: point the
  arm at what the camera sees at that pixel).
A tablet (Pepper)
  ``tablet/buttons`` (std_msgs/String, out: pressed buttons; a touch arrives on
  ``tablet/touch``).
Joint commands (Baxter, TIAGo)
  ``joint_command`` (sensor_msgs/JointState, in: position targets by joint name).
A screen (Baxter)
  ``display/image`` (sensor_msgs/Image) and ``display/text`` (std_msgs/String), published by
  the robot's memory and shown on the head screen.
The table (the partner's hands and eyes)
  ``table/hand`` (std_msgs/String JSON ``{"action": "flip"|"remove", "slot": n}`` or
  ``{"action": "deal", "seed": n}`` to gather, shuffle and lay the cards out again; in),
  ``table/view`` (std_msgs/String JSON, what a person at the table sees),
  ``sim/table_truth`` (std_msgs/String JSON, the board at each camera image's stamp — for
  scoring recognition only; no robot code reads it).

Parameters: ``robot`` (required: a registered robot — pepper, baxter, tiago),
``robot_config`` (default: the robot's name), ``scene`` (game|room), ``game_config``,
``room_config``, ``n_pairs`` (0 = config), ``seed`` (-1 = config), ``renderer``
(auto|egl|tiny), ``camera_rate`` (0 = config), ``speech_dir``, ``snapshot_dir``. Service
``sim/snapshot`` (std_srvs/Trigger) saves a picture of the robot at its table and of its
camera's view to ``snapshot_dir``.
"""
from __future__ import annotations

import json
import math
import sys
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Any

from sim_robots.robots.gestures import GesturePlayer, point_gesture
from sim_robots.robots.profiles import profile
from sim_robots.world.config import CameraSpec, GameConfig, RobotConfig, load_yaml, resolve_config
from sim_robots.world.image_encoding import EncodingError, from_rgb, to_rgb
from sim_robots.world.ros_main import run
from sim_robots.world.speech import Voice
from sim_robots.world.world import World, WorldError

CMD_VEL_TIMEOUT_S = 0.5
"""A base whose last cmd_vel is older than this stops."""
MAX_STEPS_PER_TICK = 25
"""Physics steps taken at most under one hold of the world's lock when catching up."""


def camera_info(camera: CameraSpec) -> Any:
    """The sensor_msgs/CameraInfo of ``camera`` (pinhole, no distortion; the stamp unset)."""
    from sensor_msgs.msg import CameraInfo

    info = CameraInfo()
    info.header.frame_id = camera.frame_id
    info.width, info.height = camera.width, camera.height
    info.distortion_model = "plumb_bob"
    info.d = [0.0] * 5
    k = camera.k_matrix()
    info.k = k
    info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.p = [k[0], 0.0, k[2], 0.0, 0.0, k[4], k[5], 0.0, 0.0, 0.0, 1.0, 0.0]
    return info


def answer_snapshot(save: Callable[[], list[Path]], response: Any) -> Any:
    """The ``sim/snapshot`` answer (std_srvs/Trigger): ``save()``'s paths, space-separated, or
    why they could not be written."""
    try:
        paths = save()
    except OSError as exc:
        response.success, response.message = False, f"cannot save the snapshot: {exc}"
        return response
    response.success, response.message = True, " ".join(str(p) for p in paths)
    return response


class RobotSimNode:
    """The simulation node. Build it with an rclpy node; it creates all topics and timers."""

    def __init__(self, node: Any) -> None:
        from geometry_msgs.msg import Twist
        from rclpy.qos import QoSDurabilityPolicy, QoSProfile
        from sensor_msgs.msg import CameraInfo, Image, JointState
        from std_msgs.msg import String

        self.node = node
        self._msg = {"Image": Image, "CameraInfo": CameraInfo, "JointState": JointState,
                     "String": String}
        declare = node.declare_parameter
        robot = declare("robot", "").value  # required: a registered robot
        robot_config = declare("robot_config", "").value or robot
        scene = declare("scene", "game").value
        game_config = declare("game_config", "matching_game").value
        room_config = declare("room_config", "teach_room").value
        n_pairs = int(declare("n_pairs", 0).value)
        seed = int(declare("seed", -1).value)
        renderer = declare("renderer", "auto").value
        camera_rate = float(declare("camera_rate", 0.0).value)
        speech_dir = declare("speech_dir", "").value
        self.profile = profile(robot)
        self.config = RobotConfig.load(robot_config)
        if self.config.robot != robot:
            raise ValueError(f"robot_config {robot_config!r} is for {self.config.robot}, "
                             f"not {robot}")
        kwargs: dict[str, Any] = {}
        game = None
        if scene == "game":
            game = GameConfig.load(game_config, n_pairs=n_pairs or None)
            if seed >= 0:
                game = replace(game, seed=seed)
        else:
            room = load_yaml(resolve_config(room_config))
            person = room.get("person", {})
            kwargs["person_xy"] = tuple(person.get("position", (0.4, 2.2)))
            kwargs["person_rgba"] = tuple(person.get("shirt_rgba", (0.85, 0.1, 0.1, 1.0)))
            base = room.get("robot_base_pose", [0.0, 0.0, 0.0])
            joints = {**self.config.joints, **room.get("robot_joints", {})}
            self.config = replace(self.config, base_pose=tuple(base), joints=joints)
        self.world = World(self.config, game, scene=scene, renderer=renderer,
                           time_step=1.0 / self.config.sim_rate_hz, **kwargs)
        self.lock = threading.Lock()
        self.frames = 0
        self.camera_busy_s = 0.0
        """Wall time spent producing camera images (render, conversion, publishing)."""
        self.started = time.monotonic()
        self._lag_max = 0.0
        self._stop = threading.Event()
        self._stepper = threading.Thread(target=self._step_loop, name="physics", daemon=True)
        self._speaking = ThreadPoolExecutor(max_workers=1, thread_name_prefix="voice")
        self._camera_msgs: tuple[Any, Any, Any] | None = None
        self._screen_picture: tuple | None = None
        self._last_cmd_vel = 0.0
        camera = self.config.camera
        self.camera_rate = camera_rate or camera.rate_hz
        image_topic, info_topic = self.profile.camera_topics
        camera_timer = node.create_timer(1.0 / self.camera_rate, self._on_camera)
        self.image_pub, self.info_pub = self._publish_on_demand(
            camera_timer, (Image, image_topic, 2), (CameraInfo, info_topic, 2))
        self.joint_pub = node.create_publisher(JointState, self.profile.joint_states_topic, 10)
        latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
        self.view_pub = node.create_publisher(String, "table/view", latched)
        self.truth_pub = node.create_publisher(String, "sim/table_truth", 20)
        self.status_pub = node.create_publisher(String, "sim/status", latched)
        robot_profile = self.profile
        if robot_profile.base.moves:
            from nav_msgs.msg import Odometry

            node.create_subscription(Twist, robot_profile.base.cmd_vel_topic, self._on_cmd_vel, 10)
            self._msg["Odometry"] = Odometry
            odom_timer = node.create_timer(1.0 / self.config.odom_rate_hz, self._on_odom)
            self.odom_pub, = self._publish_on_demand(
                odom_timer, (Odometry, robot_profile.base.odom_topic, 10))
        self.voice: Voice | None = None
        if robot_profile.speaker is not None:
            node.create_subscription(String, robot_profile.speaker.topic, self._on_speech, 10)
            wav_dir = speech_dir or self.config.extra.get("speech", {}).get("wav_dir",
                                                                          "out/speech")
            self.voice = Voice(Path(wav_dir) / node.get_namespace().strip("/"),
                               voice=robot_profile.speaker.espeak_voice)
        if robot_profile.tablet is not None:
            tablet = robot_profile.tablet
            node.create_subscription(String, tablet.touch_topic, self._on_touch, 10)
            self.buttons_pub = node.create_publisher(String, tablet.buttons_topic, 10)
            buttons = self.config.extra.get("tablet_buttons", tablet.default_buttons)
            self.tablet_buttons = [str(b) for b in buttons]
        if robot_profile.arm is not None:
            node.create_subscription(String, robot_profile.arm.gesture_topic, self._on_gesture, 10)
        if robot_profile.joint_command_topic is not None:
            node.create_subscription(JointState, robot_profile.joint_command_topic,
                                     self._on_joint_command, 10)
        if robot_profile.screen is not None:
            screen = robot_profile.screen
            node.create_subscription(String, screen.text_topic, self._on_display_text, 10)
            node.create_subscription(Image, screen.image_topic, self._on_display_image, 2)
        self.display_text = ""
        self.spoken: list[str] = []
        self.gestures = GesturePlayer()
        self._screen_full_logged = False
        if self.world.table is not None:
            node.create_subscription(String, "table/hand", self._on_hand, 20)
        from std_srvs.srv import Trigger

        self.snapshot_dir = Path(declare("snapshot_dir", "out").value)
        node.create_service(Trigger, "sim/snapshot", self._on_snapshot)
        node.create_timer(1.0 / self.config.joint_state_rate_hz, self._on_joints)
        node.create_timer(0.5, self._publish_status)
        self._publish_view()
        self.started = time.monotonic()
        self._stepper.start()
        self._publish_status()
        node.get_logger().info(
            f"{robot} simulation up: scene {scene}, renderer {self.world.renderer.name}, "
            f"camera {camera.width}x{camera.height} {camera.encoding} at {self.camera_rate} Hz")

    def _publish_on_demand(self, timer: Any, *topics: tuple[Any, str, int]) -> list[Any]:
        """Publishers of ``topics`` ((type, name, depth) each) and ``timer``, which feeds
        them, running only while one of them has a subscriber."""
        from rclpy.event_handler import PublisherEventCallbacks

        publishers: list[Any] = []

        def follow(_info: Any = None) -> None:
            wanted = any(p.get_subscription_count() for p in publishers)
            if wanted and timer.is_canceled():
                timer.reset()
            elif not wanted and not timer.is_canceled():
                timer.cancel()

        events = PublisherEventCallbacks(matched=follow)
        publishers += [self.node.create_publisher(msg_type, name, depth, event_callbacks=events)
                       for msg_type, name, depth in topics]
        follow()
        return publishers

    # ---- timers -----------------------------------------------------------------------------
    def _stamp(self) -> Any:
        return self.node.get_clock().now().to_msg()

    def _step_loop(self) -> None:
        # Physics keeps time with the wall clock on a thread of its own, so neither the ROS
        # executor's wake-ups nor its callbacks set the pace: each step is taken when due, and
        # after a stall (a camera render holds the world) the missed steps are caught up, a
        # bounded number per hold of the lock. A base whose cmd_vel went quiet stops, as real
        # bases do.
        world = self.world
        while not self._stop.is_set():
            now = time.monotonic()
            due = int((now - self.started) / world.time_step) - world.steps
            if due > 0:
                self._lag_max = max(self._lag_max, due * world.time_step)
                with self.lock:
                    if world.robot.twist != (0.0, 0.0, 0.0) and \
                            now - self._last_cmd_vel > CMD_VEL_TIMEOUT_S:
                        world.robot.set_twist(0.0, 0.0, 0.0)
                    pose = self.gestures.targets(now)
                    if pose is not None:
                        world.robot.set_joint_targets(pose)
                    world.step(min(due, MAX_STEPS_PER_TICK))
            next_step = self.started + (world.steps + 1) * world.time_step
            self._stop.wait(max(0.0, next_step - time.monotonic()))

    def _camera_messages(self, rgb: Any) -> tuple[Any, Any]:
        """The Image and CameraInfo messages of ``rgb``; the same image (an unchanged scene)
        reuses its converted pixels, and the CameraInfo is built once."""
        cached = self._camera_msgs
        if cached is not None and cached[0] is rgb:
            return cached[1], cached[2]
        camera = self.config.camera
        image = self._msg["Image"]()
        image.header.frame_id = camera.frame_id
        image.height, image.width = rgb.shape[:2]
        image.encoding = camera.encoding
        image.is_bigendian = 0
        image.data, image.step = from_rgb(rgb, camera.encoding)
        info = cached[2] if cached is not None else self._camera_info()
        self._camera_msgs = (rgb, image, info)
        return image, info

    def _camera_info(self) -> Any:
        return camera_info(self.config.camera)

    def _on_camera(self) -> None:
        if (self.image_pub.get_subscription_count() == 0
                and self.info_pub.get_subscription_count() == 0):
            return
        began = time.perf_counter()
        with self.lock:
            rgb = self.world.render_robot_camera()
            truth = self.world.table.view() if self.world.table is not None else None
        stamp = self._stamp()
        image, info = self._camera_messages(rgb)
        image.header.stamp = stamp
        info.header.stamp = stamp
        self.image_pub.publish(image)
        self.info_pub.publish(info)
        self.frames += 1
        if truth is not None:
            secs = stamp.sec + stamp.nanosec * 1e-9
            self.truth_pub.publish(self._msg["String"](data=json.dumps(
                {"stamp": secs, "slots": truth})))
        self.camera_busy_s += time.perf_counter() - began

    def _on_joints(self) -> None:
        with self.lock:
            names, positions, velocities = self.world.robot.joint_states()
        msg = self._msg["JointState"]()
        msg.header.stamp = self._stamp()
        msg.name, msg.position, msg.velocity = names, positions, velocities
        self.joint_pub.publish(msg)

    def _on_odom(self) -> None:
        if self.odom_pub.get_subscription_count() == 0:
            return
        with self.lock:
            (x, y, yaw), (vx, vy, wz) = self.world.robot.pose, self.world.robot.twist
        msg = self._msg["Odometry"]()
        msg.header.stamp = self._stamp()
        msg.header.frame_id = f"{self.config.robot}/odom"
        msg.child_frame_id = f"{self.config.robot}/base_link"
        msg.pose.pose.position.x, msg.pose.pose.position.y = float(x), float(y)
        msg.pose.pose.orientation.z = math.sin(yaw / 2.0)
        msg.pose.pose.orientation.w = math.cos(yaw / 2.0)
        msg.twist.twist.linear.x, msg.twist.twist.linear.y = vx, vy
        msg.twist.twist.angular.z = wz
        self.odom_pub.publish(msg)

    def _publish_view(self) -> None:
        if self.world.table is None:
            return
        with self.lock:
            view = self.world.table.view()
        self.view_pub.publish(self._msg["String"](data=json.dumps(view)))

    def _publish_status(self) -> None:
        # "time" is this node's own clock (s since the physics started) and "sim_time" the
        # simulated time: their ratio over any interval is the real-time factor. "lag_max_s"
        # is the largest step debt since the last status (how late physics ran);
        # "camera_busy_s" over "time" is the camera's duty cycle (its headroom is the rest).
        elapsed = max(1e-6, time.monotonic() - self.started)
        lag, self._lag_max = self._lag_max, 0.0
        status = {"robot": self.config.robot, "renderer": self.world.renderer.name,
                  "time": elapsed, "sim_time": self.world.sim_time, "lag_max_s": lag,
                  "real_time_factor": self.world.sim_time / elapsed,
                  "sim_steps": self.world.steps, "images": self.frames,
                  "renders": self.world.renders, "camera_busy_s": self.camera_busy_s,
                  "steps_per_s": self.world.steps / elapsed, "images_per_s": self.frames / elapsed,
                  "spoken": len(self.spoken), "display_text": self.display_text,
                  "base_pose": list(self.world.robot.pose)}
        self.status_pub.publish(self._msg["String"](data=json.dumps(status)))

    # ---- subscriptions ---------------------------------------------------------------------
    def _on_cmd_vel(self, msg: Any) -> None:
        try:
            with self.lock:
                self.world.robot.set_twist(msg.linear.x, msg.linear.y, msg.angular.z)
        except WorldError as exc:
            self.node.get_logger().error(f"cmd_vel rejected: {exc}")
            return
        self._last_cmd_vel = time.monotonic()

    def _on_speech(self, msg: Any) -> None:
        self.spoken.append(msg.data)
        self.node.get_logger().info(f"says: {msg.data}")
        gesture = self.profile.speaker.gesture
        with self.lock:
            # a pointing arm keeps pointing while the robot talks
            if gesture is not None and not self.gestures.playing:
                self.gestures.play(gesture(msg.data, self.config.joints), time.monotonic())
        self._speaking.submit(self.voice.speak, msg.data)  # espeak-ng runs off the executor

    def _on_gesture(self, msg: Any) -> None:
        try:
            command = json.loads(msg.data)
            if command.get("gesture") != "point":
                raise ValueError(f"unknown gesture {command.get('gesture')!r}; known: point")
            u, v = (float(x) for x in command["pixel"])
        except (ValueError, KeyError, TypeError) as exc:
            self.node.get_logger().error(f"gesture rejected ({exc}): {msg.data[:200]!r}")
            return
        with self.lock:
            pose = self.world.robot.point_at_pixel(u, v)
            if pose is None:
                self.node.get_logger().warning(f"nothing to point at through pixel ({u}, {v})")
                return
            self.gestures.play(point_gesture(pose, self.config.joints), time.monotonic())

    def _on_touch(self, msg: Any) -> None:
        button = msg.data.strip()
        if button in self.tablet_buttons:
            self.buttons_pub.publish(self._msg["String"](data=button))
        else:
            self.node.get_logger().warning(f"no tablet button {button!r}; buttons are "
                                           f"{', '.join(self.tablet_buttons)}")

    def _on_joint_command(self, msg: Any) -> None:
        if len(msg.name) != len(msg.position):
            self.node.get_logger().error("joint_command: name and position lengths differ")
            return
        try:
            with self.lock:
                self.world.robot.set_joint_targets(dict(zip(msg.name, msg.position)))
        except WorldError as exc:
            self.node.get_logger().error(f"joint_command rejected: {exc}")

    def _on_display_text(self, msg: Any) -> None:
        self.display_text = msg.data
        self.node.get_logger().info(f"screen shows: {msg.data}")

    def _on_display_image(self, msg: Any) -> None:
        # A memory re-sends its screen with every utterance; a picture already shown costs a
        # comparison, not a conversion, a resize and a hash.
        picture = (msg.width, msg.height, msg.encoding, msg.step, bytes(msg.data))
        if picture == self._screen_picture:
            return
        try:
            rgb = to_rgb(picture[4], msg.width, msg.height, msg.encoding, msg.step)
        except EncodingError as exc:
            self.node.get_logger().error(f"display/image rejected: {exc}")
            return
        self._screen_picture = picture
        self.display_image_size = (msg.width, msg.height)
        with self.lock:
            shown = self.world.screen.show(rgb)
        if not shown and not self._screen_full_logged:
            self._screen_full_logged = True
            self.node.get_logger().warning("the head screen has shown too many distinct pictures "
                                           "and keeps its last one")

    def _on_hand(self, msg: Any) -> None:
        try:
            command = json.loads(msg.data)
            action = command["action"]
            slot = int(command["slot"]) if action != "deal" else 0
            with self.lock:
                if action == "deal":
                    self.world.table.deal(int(command.get("seed", 0)))
                elif action == "flip":
                    self.world.table.flip(slot)
                elif action == "remove":
                    self.world.table.remove(slot, command.get("pile", "right"))
                else:
                    raise WorldError(f"unknown hand action {action!r} (flip, remove or deal)")
        except (ValueError, KeyError, TypeError, WorldError) as exc:
            self.node.get_logger().error(f"table/hand {msg.data!r} rejected: {exc}")
            return
        self._publish_view()

    def snapshot(self) -> list[Path]:
        """Save a picture of the robot at its table (a third-person view) and what its camera
        sees, as ``<snapshot_dir>/<robot>_scene.png`` and ``<robot>_camera.png``."""
        from PIL import Image as PILImage

        robot = self.config.robot
        x, y, _ = self.world.robot.pose
        spec = CameraSpec(800, 600, 50.0)
        with self.lock:
            scene = self.world.render_view(spec, (x + 2.3, y - 1.7, 1.9), (x + 0.5, y, 0.8))
            camera = self.world.render_robot_camera()
        self.snapshot_dir.mkdir(parents=True, exist_ok=True)
        paths = [self.snapshot_dir / f"{robot}_scene.png", self.snapshot_dir / f"{robot}_camera.png"]
        PILImage.fromarray(scene).save(paths[0])
        PILImage.fromarray(camera).save(paths[1])
        return paths

    def _on_snapshot(self, request: Any, response: Any) -> Any:
        return answer_snapshot(self.snapshot, response)

    def close(self) -> None:
        """Stop the physics thread and the voice, and release the simulator."""
        self._stop.set()
        if self._stepper.is_alive():
            self._stepper.join(timeout=5.0)
        self._speaking.shutdown(wait=False, cancel_futures=True)
        with self.lock:
            self.world.close()


def main(argv: list[str] | None = None) -> int:
    """Console script ``robot_sim``."""
    return run("robot_sim", RobotSimNode, argv)


if __name__ == "__main__":
    sys.exit(main())
