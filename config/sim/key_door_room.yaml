# The three-stage navigation task on the Pepper-like robot's base (issue 21 item 6): the field of
# cqi_learning's RobotNavigationKeyDoor-v0 (cqi_learning/envs/key_door.py) laid on the room's
# floor. The field's numbers must be the environment's (tests/sim/test_key_door_robot.py checks).
field:
  side: 10.0
  goal: [9.0, 9.0]
  goal_radius: 1.0
  key: [8.0, 1.5]
  wall_y: 6.0
  door_x: 2.0
  door_half_width: 1.0
  reach: 0.5
  step: 1.0
  max_steps: 100
room:
  metres_per_unit: 0.3     # one field unit on the floor: the field is a 3 m square
  start: [1.0, 1.0]        # the field position of the robot's base when an episode starts
  speed: 1.5               # m/s, the base's top speed while moving
  tolerance: 0.01          # m: a move ends this close to its end point
  move_timeout: 10.0       # s: a move that has not arrived by then fails
