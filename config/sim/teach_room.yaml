# The teaching scene (thesis section 5.2): an empty room, the Pepper-like robot in the middle,
# a person standing somewhere it does not face at first.
person:
  position: [0.4, 2.2]           # x, y (m); the robot starts at the origin facing +x
  shirt_rgba: [0.85, 0.1, 0.1, 1.0]
floor_rgba: [0.30, 0.28, 0.26, 1.0]
robot_joints:
  HeadPitch: 0.0
meeting_time: "3 pm"             # what "when is my meeting" answers
