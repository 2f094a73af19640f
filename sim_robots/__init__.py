"""sim_robots — the simulated Pepper-like, Baxter-like and TIAGo-like robots and their tasks.

* :mod:`sim_robots.robots.profiles` — one profile per robot: what the world, bridge, partner and game
  runner look up instead of branching on a robot's name;
* :mod:`sim_robots.world.world` — the headless PyBullet world (procedural robots from
  :mod:`sim_robots.world.models`, the card table; pointing from :mod:`sim_robots.robots.pointing`);
* :mod:`sim_robots.world.vision` — the common image format and card recognition from camera images;
* :mod:`sim_robots.world.bridge` — ``robot_sim``, one robot on its ROS topics;
* :mod:`sim_robots.tasks.matching_game.human_partner` — ``human_partner``, the simulated person at the table;
* :mod:`sim_robots.tasks.matching_game.primitives` — the matching game's task primitives, shared by every robot;
* :mod:`sim_robots.tasks.matching_game.pepper`, :mod:`sim_robots.tasks.matching_game.baxter`, :mod:`sim_robots.tasks.matching_game.tiago` — each robot's
  memory and library (parts more than one has: :mod:`sim_robots.robots.memory_parts`);
* :mod:`sim_robots.tasks.search_and_deliver.library`, :mod:`sim_robots.tasks.search_and_deliver.pepper` — the §5.2 teaching task.

Importing this package imports nothing heavy; pybullet and rclpy load with the modules that
need them.
"""
