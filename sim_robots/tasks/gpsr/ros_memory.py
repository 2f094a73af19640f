"""The GPSR memory of the simulated robot over ROS: what ``primitive_server`` hosts in the robot's
namespace (``/pepper``, ``/tiago``).

::

    primitive_server --ros-args -r __ns:=/pepper \\
        -p library:=sim_robots.tasks.gpsr.library:GpsrLibrary \\
        -p memory:=sim_robots.tasks.gpsr.ros_memory:GpsrRosMemory [-p arena:=DIR] [-p map:=FILE]
        [-p robot:=NAME]

:class:`GpsrRosMemory` is a :class:`~sim_robots.tasks.gpsr.memory.GpsrMemory` whose world is a
:class:`~sim_robots.tasks.gpsr.ros_world.RosGpsrWorld` on the host node. Lifecycle
(:mod:`taig_core.lifecycle`): the constructor holds settings only; ``setup(context)`` reads the
host's ``robot`` parameter (empty: the robot whose namespace the host's ends with,
:func:`~sim_robots.tasks.gpsr.topics.gpsr_robot`; its profile names the world's topics — its
speaker, its buttons) and its ``arena`` and ``map`` parameters (empty: the project's
``config/gpsr/arena`` and ``config/gpsr/map.yaml``), loads the arena and the map — the robot's own knowledge of the
house — and the graph store ``load_gpsr_by_frame`` looks in (:func:`gpsr_store`), and builds the
world, whose subscriptions (``speech/frame`` among them: ``begin_frame_listen`` switches the
frameset on ``speech/frameset``) live in a callback group of their own, so they keep flowing
while a primitive waits. ``shutdown()`` stops the base and removes what the world created.
"""
from __future__ import annotations

from typing import Any

from sim_robots.tasks.gpsr import topics
from sim_robots.tasks.gpsr.house_map import load_house_map
from sim_robots.tasks.gpsr.language.arena import load_arena
from sim_robots.tasks.gpsr.library import gpsr_titles
from sim_robots.tasks.gpsr.memory import GpsrMemory
from sim_robots.tasks.gpsr.ros_world import RosGpsrWorld
from sim_robots.tasks.gpsr.store import gpsr_store
from taig_core import SetupContext, TaigError


class GpsrRosMemory(GpsrMemory):
    """GPSR memory over the house's topics (see the module doc). ``arena`` and ``map`` (paths)
    are used when the host node's parameters of those names are empty."""

    def __init__(self, *, arena: str = "", map: str = "") -> None:  # noqa: A002 - the parameter's name
        self._settings = (arena, map)
        super().__init__(world=None, arena=None, store=None)  # type: ignore[arg-type]

    def setup(self, context: SetupContext) -> None:
        """Load the arena, the map and the graph store; build the world on ``context.node``."""
        node = context.node
        if node is None:
            raise TaigError("GpsrRosMemory needs a ROS node: host it in a primitive server "
                            "(-p memory:=sim_robots.tasks.gpsr.ros_memory:GpsrRosMemory)")
        from rclpy.callback_groups import ReentrantCallbackGroup

        arena_dir = _parameter(node, "arena", self._settings[0])
        map_path = _parameter(node, "map", self._settings[1])
        try:
            robot = topics.gpsr_robot(_parameter(node, "robot", ""), node.get_namespace())
        except ValueError as exc:
            raise TaigError(f"GpsrRosMemory: parameter 'robot': {exc}") from None
        self.arena = load_arena(arena_dir or None)
        house_map = load_house_map(self.arena, map_path or None)
        self.store = gpsr_store()
        self.frame_titles = gpsr_titles()
        self.world = RosGpsrWorld(
            node, self.arena, house_map, callback_group=ReentrantCallbackGroup(),
            robot_topics=topics.robot_topics(robot.profile, node.get_namespace()))
        context.logger.info(f"GPSR memory: the {robot.profile.title} robot, arena "
                            f"{self.arena.directory}, map {house_map.path}")

    def shutdown(self) -> None:
        """Stop the base and remove the world's subscriptions and publishers (nothing to do
        when setup did not get that far)."""
        world, self.world = self.world, None
        if world is not None:
            world.close()


def _parameter(node: Any, name: str, default: str) -> str:
    """String parameter ``name`` of the host node (declared with ``default`` when new); an
    empty value falls back to ``default``."""
    value = node.get_parameter(name).value if node.has_parameter(name) \
        else node.declare_parameter(name, default).value
    return str(value or default)
