"""The Baxter-like robot's profile: a fixed pedestal, no voice — it shows what it says on its
head screen — a head that pans (its camera does not tilt) and joint commands for its arms."""
from __future__ import annotations

from sim_robots.robots.baxter import model
from sim_robots.robots.profiles import Base, Head, RobotProfile, Screen, register

BAXTER = register(RobotProfile(
    name="baxter", title="Baxter-like", model=model.baxter_urdf,
    camera_link=model.BAXTER_CAMERA_LINK,
    base=Base("fixed", cmd_vel_topic=None, odom_topic=None),
    library="sim_robots.tasks.matching_game.baxter:BaxterGameLibrary",
    memory="sim_robots.tasks.matching_game.baxter:BaxterMemory",
    screen=Screen("head", model.BAXTER_SCREEN_OFFSET, model.BAXTER_SCREEN_HALF_SIZE),
    head=Head(pitch_joint=None, yaw_joint="head_pan", camera_height=1.65, camera_ahead=0.09),
    joint_command_topic="joint_command"))
