"""What the simulated robots are: bodies, kinematics and one profile per robot.

:mod:`sim_robots.robots.profiles` holds the profile type and the registry; each robot is a
folder (``<name>/model.py``, its body; ``<name>/profile.py``, its one ``register`` call).
The built-in robots are registered here, in the order the demo plays them.
"""
# The import order is the registration order, the demo's: pepper, baxter, tiago.
from sim_robots.robots.pepper import profile as _pepper  # noqa: F401, I001
from sim_robots.robots.baxter import profile as _baxter  # noqa: F401
from sim_robots.robots.tiago import profile as _tiago  # noqa: F401
