# The Baxter-like robot at the matching-game table.
robot: baxter
namespace: /baxter
base_pose: [-0.78, 0.0, 0.0]     # the pedestal is fixed
joints:
  head_pan: 0.0
  left_s0: 0.6
  left_s1: 0.6
  left_e1: 1.2
  right_s0: -0.6
  right_s1: 0.6
  right_e1: 1.2
camera:
  width: 640
  height: 480
  encoding: bgr8
  vfov_deg: 48.0
  near: 0.05
  far: 8.0
  rate_hz: 10.0
  frame_id: baxter/head_camera
  pitch_rad: 0.80                # the head camera is tilted down towards the table
joint_state_rate_hz: 20.0
sim_rate_hz: 100.0
display:
  width: 1024
  height: 600
