# The TIAGo-like mobile manipulator at the matching-game table.
robot: tiago
namespace: /tiago
base_pose: [-0.80, 0.0, 0.0]     # x, y, yaw (rad); a differential base, driven by cmd_vel
joints:                           # the rest pose: torso down, head level, arm tucked down
  torso_lift_joint: 0.05
  head_2_joint: 0.0
  arm_1_joint: 0.2
  arm_2_joint: 1.45
camera:
  width: 400
  height: 300
  encoding: rgba8
  vfov_deg: 45.0
  near: 0.05
  far: 8.0
  rate_hz: 8.0
  frame_id: tiago/head_camera_link
joint_state_rate_hz: 20.0
sim_rate_hz: 100.0
speech:
  wav_dir: out/speech            # where espeak-ng writes what TIAGo says (when installed)
