"""The TIAGo-like robot's profile: a differential base, a speaker, a seven-joint arm whose
first two joints point it (pan and tilt), a pan/tilt head with its camera, and a panel of
buttons (no touch screen)."""
from __future__ import annotations

from sim_robots.robots.pointing import PanTiltPointer
from sim_robots.robots.profiles import Arm, Base, Buttons, Head, RobotProfile, Speaker, register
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
    speaker=Speaker("tts", espeak_voice="en-us+f3"),
    arm=Arm(_pointer(), rest_joints=model.TIAGO_ARM_JOINTS),
    # head_2_joint is positive looking down; the camera looks level at zero, 1.34 m up with the
    # torso at rest. A detector renders headings without turning the body, so its eye sits
    # 0.3 m ahead, clear of the head (which reaches 0.18 m from the base centre) at every one.
    head=Head(pitch_joint="head_2_joint", yaw_joint="head_1_joint", camera_height=1.34,
              camera_ahead=0.3, pitch_sign=-1.0, pitch_at_zero=0.0, pitch_range=(-1.2, 0.98)),
    buttons=Buttons("buttons/show", "buttons/press", "buttons/pressed"),
    joint_command_topic="joint_command"))
