"""The rover's profile: a differential base and a speaker; it plays the recipes' library."""
from __future__ import annotations

from fourth_robot import model
from sim_robots.robots.profiles import Base, RobotProfile, Speaker, register

ROVER = RobotProfile(
    name="rover", title="Rover", model=model.rover_urdf, camera_link=model.ROVER_CAMERA_LINK,
    base=Base("differential"),
    library="recipe_library:CounterLibrary", memory="recipe_library:CounterMemory",
    speaker=Speaker("speech"))
register(ROVER)
