"""The TIAGo-like robot's profile: a differential base, a speaker, and a seven-joint arm whose
first two joints point it (pan and tilt)."""
from __future__ import annotations

from sim_robots.robots.pointing import PanTiltPointer
from sim_robots.robots.profiles import Arm, Base, RobotProfile, Speaker, register
from sim_robots.robots.tiago import model


def _pointer() -> PanTiltPointer:
    joints, limits = model.TIAGO_ARM_JOINTS, model.TIAGO_ARM_LIMITS
    return PanTiltPointer(mount_link="torso_lift_link", shoulder_link="arm_1_link",
                          yaw_joint=joints[0], pitch_joint=joints[1],
                          straight_joints=joints[2:], yaw_limits=limits[0],
                          pitch_limits=limits[1])


TIAGO = register(RobotProfile(
    name="tiago", title="TIAGo-like", model=model.tiago_urdf,
    camera_link=model.TIAGO_CAMERA_LINK, base=Base("differential"),
    library="sim_robots.tasks.matching_game.tiago:TiagoGameLibrary",
    memory="sim_robots.tasks.matching_game.tiago:TiagoMemory",
    speaker=Speaker("tts", espeak_voice="en-us+f3"), arm=Arm(_pointer()),
    joint_command_topic="joint_command"))
