"""The robot's head camera (its profile's link, height and offset:
:func:`~sim_robots.tasks.gpsr.detector.robot_detector`): images with their camera info, and
what the detector finds in the same view, taken on the physics thread every ``1/camera_rate``
sim seconds while someone subscribes.

The detector is the stand-in for the thesis's YOLO (:class:`~sim_robots.tasks.gpsr.detector.Detector`);
it reports what lies about, not what people carry. Rendering only for a reader keeps an idle
house cheap.
"""
from __future__ import annotations

from typing import Any

from sim_robots.tasks.gpsr.detector import robot_detector
from sim_robots.tasks.gpsr.sim_node.handovers import Handovers
from sim_robots.tasks.gpsr.sim_node.state import HouseState
from sim_robots.tasks.gpsr.sim_node.wiring import publisher, stamp
from sim_robots.world.bridge import camera_info
from sim_robots.world.image_encoding import from_rgb
from taig_interfaces_py import DetectedObject, DetectedPerson, Detections


class Camera:
    """The robot's head camera and detector in ``state.house`` (module doc)."""

    def __init__(self, state: HouseState, handovers: Handovers) -> None:
        self.state = state
        self.handovers = handovers
        self.detector = robot_detector(state.house, state.config.profile)
        """The camera's view and what it sees; its ``camera`` is pitched by the gestures."""
        self.frames = 0
        """Camera images rendered and published."""
        self._next_frame = 0.0

    def setup(self, node: Any) -> None:
        """Create the image, camera info and detections publishers."""
        from sensor_msgs.msg import CameraInfo, Image  # deferred: see wiring

        from taig_ros.transport.endpoints import envelope_publisher  # deferred: see wiring

        self._image = Image
        names = self.state.topics
        self.image_pub = publisher(node, names.camera_image, Image)
        self.info_pub = publisher(node, names.camera_info, CameraInfo)
        self.detections_pub = envelope_publisher(node, names.detections)
        self._camera_info = camera_info(self.detector.camera)

    def on_tick(self) -> None:
        """Take a frame when one is due (physics thread, lock not held)."""
        state = self.state
        if state.sim_time + 1e-9 >= self._next_frame:
            self._next_frame = state.sim_time + 1.0 / state.params.camera_rate
            self.publish_frames()

    def publish_frames(self) -> None:
        """Render and publish what the readers want: the image and camera info, the
        detections, both or neither."""
        from taig_ros.transport.endpoints import publish  # deferred: see wiring

        want_image = (self.image_pub.get_subscription_count() > 0
                      or self.info_pub.get_subscription_count() > 0)
        want_detections = self.detections_pub.get_subscription_count() > 0
        if not (want_image or want_detections):
            return
        state = self.state
        with state.lock:
            taken, pose = state.sim_time, tuple(state.robot.pose)
            detections = self.detections(*pose) if want_detections else None
            rgb = self.detector.render(*pose) if want_image else None
        if detections is not None:
            publish(self.detections_pub, Detections(stamp=taken, pose=pose, **detections))
        if rgb is not None:
            image = self._image()
            image.header.stamp = self._camera_info.header.stamp = stamp(taken)
            image.header.frame_id = self.detector.camera.frame_id
            image.height, image.width = rgb.shape[:2]
            image.encoding, image.is_bigendian = "rgb8", 0
            image.data, image.step = from_rgb(rgb, "rgb8")
            self.image_pub.publish(image)
            self.info_pub.publish(self._camera_info)
            self.frames += 1

    def detections(self, x: float, y: float, yaw: float) -> dict[str, tuple]:
        """The objects and people the detector sees from (x, y, yaw), as the fields of a
        :class:`Detections` (a person's key is their body's handle, never their name)."""
        house, held = self.state.house, self.handovers.held
        categories = {o.name: o.category for o in house.arena.objects}
        people = {q.name: q for q in house.scenario.people}
        objects, seen = [], []
        for d in self.detector.detect(x, y, yaw):
            if d.kind == "object" and d.name in held:
                continue  # in someone's hands: the detector reports what lies about
            if d.kind == "object":
                shape = house.map.objects[d.name]
                objects.append(DetectedObject(d.name, categories[d.name], d.position,
                                              shape.size, shape.mass))
            else:
                q = people[d.name]
                worn = q.clothes
                seen.append(DetectedPerson(f"person-{d.body}", q.gender, q.pose, q.gesture,
                                           worn.colour if worn else None, d.position,
                                           clothes=worn.type if worn else None))
        return {"objects": tuple(objects), "people": tuple(seen)}
