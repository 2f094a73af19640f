"""sim_robots — the simulated Pepper-like, Baxter-like and TIAGo-like robots and their tasks.

Layers, each importing only the ones below it (docs/architecture.md):

* :mod:`sim_robots.tasks` — what the robots do: the matching game (its shared primitives,
  each robot's game memory and library, the simulated partner), search-and-deliver and GPSR;
* :mod:`sim_robots.world` — the headless PyBullet world, ``robot_sim`` (one robot on its ROS
  topics), vision, speech and screens;
* :mod:`sim_robots.robots` — what a robot is: one folder per robot (its body,
  ``<name>/model.py``, and its profile, ``<name>/profile.py``), the profile registry
  (:mod:`sim_robots.robots.profiles`), kinematics and gestures.

Importing this package imports nothing heavy; pybullet and rclpy load with the modules that
need them.
"""
