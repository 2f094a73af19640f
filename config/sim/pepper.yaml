# The Pepper-like robot at the matching-game table (or in the teaching room).
robot: pepper
namespace: /pepper
base_pose: [-0.66, 0.0, 0.0]     # x, y, yaw (rad); the base is holonomic, driven by cmd_vel
joints:                           # initial joint positions (rad)
  HipPitch: -0.05
  HeadPitch: 0.55
  LShoulderPitch: 1.3
  RShoulderPitch: 1.3
camera:
  width: 320
  height: 240
  encoding: rgb8
  vfov_deg: 52.0
  near: 0.05
  far: 8.0
  rate_hz: 15.0
  frame_id: pepper/camera_link
joint_state_rate_hz: 20.0
sim_rate_hz: 100.0
speech:
  wav_dir: out/speech            # where espeak-ng writes what Pepper says (when installed)
tablet_buttons: ["yes", "no", "stop"]
