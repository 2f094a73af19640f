"""sim_robots — the simulated Pepper-like and Baxter-like robots and their tasks.

* :mod:`sim_robots.world` — the headless PyBullet world (procedural robots from
  :mod:`sim_robots.models`, the card table);
* :mod:`sim_robots.vision` — the common image format and card recognition from camera images;
* :mod:`sim_robots.bridge` — ``robot_sim``, one robot on its ROS topics;
* :mod:`sim_robots.human_partner` — ``human_partner``, the simulated person at the table;
* :mod:`sim_robots.matching_game` — the matching game's task primitives, shared by both robots;
* :mod:`sim_robots.pepper`, :mod:`sim_robots.baxter` — each robot's memory and library;
* :mod:`sim_robots.search_and_deliver`, :mod:`sim_robots.teach` — the §5.2 teaching task.

Importing this package imports nothing heavy; pybullet and rclpy load with the modules that
need them.
"""
