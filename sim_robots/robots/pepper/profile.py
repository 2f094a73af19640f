"""The Pepper-like robot's profile: a holonomic base, a voice with gestures, a chest tablet and
a right arm that points (shoulder and elbow)."""
from __future__ import annotations

from sim_robots.robots.gestures import speech_gesture
from sim_robots.robots.pepper import model
from sim_robots.robots.pointing import ShoulderElbowPointer
from sim_robots.robots.profiles import Arm, Base, RobotProfile, Speaker, Tablet, register


def _pointer() -> ShoulderElbowPointer:
    offsets = model.pepper_arm_offsets("R")
    return ShoulderElbowPointer(
        torso_link="torso", shoulder_link="RShoulderPitch_link", shoulder_joint="RShoulderPitch",
        elbow_joint="RElbowRoll", straight_joints=("RShoulderRoll", "RElbowYaw", "RWristYaw"),
        elbow_offset=tuple(float(sum(axis)) for axis in zip(*offsets[1:4])),
        limit=model.PEPPER_ARM_LIMIT)


PEPPER = register(RobotProfile(
    name="pepper", title="Pepper-like", model=model.pepper_urdf,
    camera_link=model.PEPPER_CAMERA_LINK, base=Base("holonomic"),
    library="sim_robots.tasks.matching_game.pepper:PepperGameLibrary",
    memory="sim_robots.tasks.matching_game.pepper:PepperMemory",
    speaker=Speaker("speech", espeak_voice="en", gesture=speech_gesture),
    tablet=Tablet(), arm=Arm(_pointer())))
