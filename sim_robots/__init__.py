"""sim_robots — the simulated Pepper-like, Baxter-like and TIAGo-like robots and their tasks.

* :mod:`sim_robots.profiles` — one profile per robot: what the world, bridge, partner and game
  runner look up instead of branching on a robot's name;
* :mod:`sim_robots.world` — the headless PyBullet world (procedural robots from
  :mod:`sim_robots.models`, the card table; pointing from :mod:`sim_robots.pointing`);
* :mod:`sim_robots.vision` — the common image format and card recognition from camera images;
* :mod:`sim_robots.bridge` — ``robot_sim``, one robot on its ROS topics;
* :mod:`sim_robots.human_partner` — ``human_partner``, the simulated person at the table;
* :mod:`sim_robots.matching_game` — the matching game's task primitives, shared by every robot;
* :mod:`sim_robots.pepper`, :mod:`sim_robots.baxter`, :mod:`sim_robots.tiago` — each robot's
  memory and library (parts more than one has: :mod:`sim_robots.memory_parts`);
* :mod:`sim_robots.search_and_deliver`, :mod:`sim_robots.teach` — the §5.2 teaching task.

Importing this package imports nothing heavy; pybullet and rclpy load with the modules that
need them.
"""
