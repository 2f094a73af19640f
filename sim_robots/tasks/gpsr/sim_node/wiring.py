"""How the parts meet ROS: publishers and subscriptions on the :mod:`~sim_robots.tasks.gpsr.topics`
table with each endpoint's QoS, text callbacks that refuse bad input, and sim-time stamps.

ROS modules are imported where these run, not at import time: ``gpsr_sim``'s ``main`` sets the
environment rclpy needs before rclpy loads (:func:`taig_ros.runtime.configure_environment`).
"""
from __future__ import annotations

from collections.abc import Callable
from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.world.world import WorldError


def publisher(node: Any, endpoint: topics.Endpoint, cls: Any = None) -> Any:
    """A publisher of ``cls`` (std_msgs/String when None) on ``endpoint``, its QoS."""
    if cls is None:
        from std_msgs.msg import String as cls  # deferred: module doc
    return node.create_publisher(cls, endpoint.name, endpoint.qos.to_profile())


def subscription(node: Any, endpoint: topics.Endpoint, callback: Callable[[Any], None],
                 cls: Any = None) -> Any:
    """A subscription of ``cls`` (std_msgs/String when None) on ``endpoint``, its QoS."""
    if cls is None:
        from std_msgs.msg import String as cls  # deferred: module doc
    return node.create_subscription(cls, endpoint.name, callback, endpoint.qos.to_profile())


def guarded(node: Any, rejections: Any, endpoint: topics.Endpoint,
            handle: Callable[[str], None]) -> Callable[[Any], None]:
    """A String callback passing the text to ``handle``; what ``handle`` refuses (ValueError,
    TypeError, KeyError, WorldError) is logged and counted in ``rejections``, and the node
    carries on."""
    from taig_ros.transport.endpoints import reject  # deferred: module doc

    def on_message(msg: Any) -> None:
        try:
            handle(msg.data)
        except (ValueError, TypeError, KeyError, WorldError) as exc:
            reject(node, rejections, endpoint.name, str(exc), msg.data)
    return on_message


def stamp(sim_time: float) -> Any:
    """The builtin_interfaces/Time of ``sim_time`` seconds."""
    from builtin_interfaces.msg import Time  # deferred: module doc

    sec = int(sim_time)
    return Time(sec=sec, nanosec=min(999_999_999, int(round((sim_time - sec) * 1e9))))
