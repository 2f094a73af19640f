# The rover at the matching-game table (config/sim/<name>.yaml in the product).
robot: rover
namespace: /rover
base_pose: [-0.80, 0.0, 0.0]     # x, y, yaw (rad); a differential base, driven by cmd_vel
joints:
  head_pan: 0.0
camera:
  width: 240
  height: 180
  vfov_deg: 50.0
  pitch_rad: 0.75                # looks down at the table
  frame_id: rover/camera_link
