"""cqi_learning: environments, decision-tree reinforcement learning, and export of learned policies.

Importing the package only registers the environments with gymnasium (when gymnasium is
installed); nothing is compiled or loaded until an environment is made:

- ``RobotNavigationA-v0`` / ``RobotNavigationB-v0`` —
  :class:`cqi_learning.envs.robot_navigation.RobotNavigationEnv` (``state="A"`` / ``"B"``);
  keyword arguments ``random_hole``, ``max_steps``, ``render_mode``.
- ``VehicleIntersection-v0`` —
  :class:`cqi_learning.envs.vehicle_intersection.VehicleIntersectionEnv`; keyword arguments are
  the settings of the thesis's Appendix C.8 (``action_set``, ``road_length``, ...).
- ``RobotNavigationKeyDoor-v0`` — :class:`cqi_learning.envs.key_door.KeyDoorNavigationEnv`, the
  three-stage variant (fetch a key, open a door, reach the goal); keyword arguments
  ``max_steps``, ``render_mode``. It trains on the generic gymnasium path (no numba kernel).
"""

__all__ = ["ENV_IDS", "register_envs"]

ENV_IDS = ("RobotNavigationA-v0", "RobotNavigationB-v0", "VehicleIntersection-v0",
           "RobotNavigationKeyDoor-v0")


def register_envs() -> bool:
    """Register the environments with gymnasium (idempotent). False when gymnasium is missing."""
    try:
        from gymnasium.envs.registration import register, registry
    except ImportError:
        return False
    entries = (
        ("RobotNavigationA-v0", "cqi_learning.envs.robot_navigation:RobotNavigationEnv", {"state": "A"}),
        ("RobotNavigationB-v0", "cqi_learning.envs.robot_navigation:RobotNavigationEnv", {"state": "B"}),
        ("VehicleIntersection-v0", "cqi_learning.envs.vehicle_intersection:VehicleIntersectionEnv", {}),
        ("RobotNavigationKeyDoor-v0", "cqi_learning.envs.key_door:KeyDoorNavigationEnv", {}),
    )
    for env_id, entry_point, kwargs in entries:
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point, kwargs=kwargs)
    return True


register_envs()
