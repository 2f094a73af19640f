"""The GPSR house's ROS endpoints: the one table the house simulator (``gpsr_sim``) serves and
the robot side (``RosGpsrWorld``) uses.

Every name is relative to the robot's namespace (``/pepper``): ``odom`` is ``/pepper/odom``;
only ``/clock`` is absolute, as ROS time sources read it.
JSON topics carry one typed message of :mod:`taig_interfaces_py.messages` in a wire envelope
(``payload``; read with :func:`taig_interfaces_py.wire.decode`); ``payload`` None is plain text
(or, for the ROS message types, the message itself).

QoS choices (presets of :mod:`taig_interfaces_py.names`, plus two for sensor streams here):

* ``cmd_vel`` and ``odom`` are a keep-last-10 reliable stream (:data:`STREAM`): a reader that is
  slow for a moment gets the newest, a twist is never silently lost on loopback;
* the camera image and its info keep only 2 (:data:`FRAMES`): an old picture is worth nothing;
* ``/clock`` is best effort, keep-last 1 (:data:`CLOCK_QOS`), as ROS simulators publish it;
* detections, speech, the tablet and gestures are reliable and volatile
  (:data:`~taig_interfaces_py.names.RELIABLE`): every utterance, touch and gesture counts;
* ``sim/house_truth`` is latched (:data:`~taig_interfaces_py.names.LATCHED_HISTORY`, keep-last
  20): a late referee gets the current truth at once, and one that is slow for a moment does not
  lose a change under the ones that follow it.

Design: one table module beside the task, after ``taig_interfaces_py.names`` (the model), and
not in ``names.ENDPOINTS``: these are the GPSR house's topics, not the TAIG nodes'.
"""
from __future__ import annotations

from taig_interfaces_py import names
from taig_interfaces_py.messages import Detections, HouseTruth
from taig_interfaces_py.names import (
    LATCHED_HISTORY,
    RELIABLE,
    STRING,
    Endpoint,
    QosPreset,
)

STREAM = QosPreset("stream", "reliable", "volatile", 10)
"""Velocity commands and odometry: the newest counts, keep the last 10."""
FRAMES = QosPreset("frames", "reliable", "volatile", 2)
"""Camera images and their info: keep the last 2."""
CLOCK_QOS = QosPreset("clock", "best_effort", "volatile", 1)
"""The sim clock: only the newest counts (rclpy's time source reads ``/clock`` this way)."""

NAMESPACE = "/pepper"
"""The robot namespace the house serves by default (the sim's ``-r __ns:=``)."""
MAP_FRAME = "map"
"""The house frame: odometry poses and every position of the JSON messages are in it."""
BASE_FRAME = "base_link"
"""The robot base frame (odometry's child frame; ``cmd_vel`` is in it)."""

CMD_VEL = Endpoint(
    "cmd_vel", "topic", "geometry_msgs/msg/Twist", STREAM, None,
    "in: base velocity in the base frame (holonomic: linear.x, linear.y, angular.z); the base "
    "stops 0.5 s (sim time) after the last one")
ODOM = Endpoint(
    "odom", "topic", "nav_msgs/msg/Odometry", STREAM, None,
    "out, 20 Hz of sim time: the base pose in the house frame (map) and its twist in "
    "base_link; stamps are sim time")
CAMERA_IMAGE = Endpoint(
    "camera/image_raw", "topic", "sensor_msgs/msg/Image", FRAMES, None,
    "out: the head camera (rgb8), rendered only while someone subscribes")
CAMERA_INFO = Endpoint(
    "camera/camera_info", "topic", "sensor_msgs/msg/CameraInfo", FRAMES, None,
    "out: the head camera's intrinsics, same stamp as its image")
DETECTIONS = Endpoint(
    "camera/detections", "topic", STRING, RELIABLE, Detections,
    "out, every detector frame (camera_rate): objects and people in the head camera's "
    "segmentation mask at the current pose (stand-in for the thesis's YOLO); never a name")
SPEECH = Endpoint(
    "speech", "topic", STRING, RELIABLE, None,
    "in: what the robot says, as plain text (Pepper's voice topic)")
SPEECH_TEXT = names.SPEECH_TEXT
"""out: what the robot hears (people's answers; the episode runner's commands come on it too):
the frame parser's input, the one endpoint of :mod:`taig_interfaces_py.names`."""
TABLET_SHOW = Endpoint(
    "tablet/show", "topic", STRING, RELIABLE, None,
    "in: the buttons the robot shows, a JSON list of labels ([] hides them)")
TABLET_TOUCH = Endpoint(
    "tablet/touch", "topic", STRING, RELIABLE, None,
    "in: a touch by the operator, the label as plain text; a label not shown is refused with "
    "a warning")
TABLET_BUTTONS = Endpoint(
    "tablet/buttons", "topic", STRING, RELIABLE, None,
    "out: the label of a shown button that was pressed, as plain text")
GESTURE = Endpoint(
    "gesture", "topic", STRING, RELIABLE, None,
    'in: JSON {"gesture": "point", "target": [x, y, z]} (house frame), {"gesture": "rest"} '
    '(lower the arms), {"gesture": "head", "pitch": rad} (the head camera\'s pitch, up '
    'positive; detections follow it) or {"gesture": "head_init"}')
HOUSE_TRUTH = Endpoint(
    "sim/house_truth", "topic", STRING, LATCHED_HISTORY, HouseTruth,
    "out, latched, on every change: the house's ground truth FOR SCORING ONLY (no robot code "
    "reads it); referee.Truth via sim_robots.tasks.gpsr.truth_wire")
CLOCK = Endpoint(
    "/clock", "topic", "rosgraph_msgs/msg/Clock", CLOCK_QOS, None,
    "out, every physics tick (odom_rate per sim second): the sim time, for nodes run with "
    "use_sim_time:=true (parameter publish_clock; off when another simulator owns /clock)")
SNAPSHOT = Endpoint(
    "sim/snapshot", "service", "std_srvs/srv/Trigger", None, None,
    "write the top-down map with the robot's trail and the current camera view (PNGs) to the "
    "sim's snapshot_dir; the answer's message names the files")

HOUSE_ENDPOINTS: tuple[Endpoint, ...] = (
    CMD_VEL, ODOM, CAMERA_IMAGE, CAMERA_INFO, DETECTIONS, SPEECH, SPEECH_TEXT, TABLET_SHOW,
    TABLET_TOUCH, TABLET_BUTTONS, GESTURE, HOUSE_TRUTH, CLOCK, SNAPSHOT,
)
"""Every endpoint of the house simulator, for documentation and checks."""
