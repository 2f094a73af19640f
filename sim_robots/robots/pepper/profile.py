"""The Pepper-like robot's profile: a holonomic base, a voice with gestures, a chest tablet (its
buttons), a right arm that points (shoulder and elbow) and a head that pitches its camera."""
from __future__ import annotations

from sim_robots.robots.gestures import speech_gesture
from sim_robots.robots.pepper import model
from sim_robots.robots.pointing import ShoulderElbowPointer
from sim_robots.robots.profiles import (
    Arm,
    Base,
    Buttons,
    Head,
    RobotProfile,
    Speaker,
    Tablet,
    register,
)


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
    tablet=Tablet(),
    arm=Arm(_pointer(), rest_joints=tuple(f"{side}{joint}" for side in "LR"
                                          for joint in model.PEPPER_ARM_JOINTS)),
    # HeadPitch is positive looking down, and at zero the camera looks 0.25 rad down.
    head=Head(pitch_joint="HeadPitch", yaw_joint="HeadYaw", camera_height=1.15,
              camera_ahead=0.3, pitch_sign=-1.0, pitch_at_zero=-0.25, pitch_range=(-0.75, 0.5)),
    buttons=Buttons("tablet/show", "tablet/touch", "tablet/buttons")))
