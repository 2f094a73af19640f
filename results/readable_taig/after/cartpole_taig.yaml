taig_graph: 1
name: cartpole_taig
halt_condition:
  pid: task_is_done
  args: []
  negate: false
nodes:
  - {type: WHILE, pid: task_is_done, args: [], negate: true}
  - {type: IF, pid: pole_angular_velocity_less_than, args: [-0.124474], negate: false}
  - {type: IF, pid: cart_position_less_than, args: [1.652], negate: false}
  - {type: ACTION, pid: push_left, args: []}
  - {type: ELSE}
  - {type: ACTION, pid: push_right, args: []}
  - {type: END_IF}
  - {type: ELSE}
  - {type: IF, pid: pole_angle_less_than, args: [-0.0254], negate: false}
  - {type: IF, pid: pole_angular_velocity_less_than, args: [0.20764], negate: false}
  - {type: ACTION, pid: push_left, args: []}
  - {type: ELSE}
  - {type: ACTION, pid: push_right, args: []}
  - {type: END_IF}
  - {type: ELSE}
  - {type: IF, pid: pole_angular_velocity_less_than, args: [0.103726], negate: false}
  - {type: IF, pid: cart_velocity_less_than, args: [0.09], negate: false}
  - {type: ACTION, pid: push_left, args: []}
  - {type: ELSE}
  - {type: ACTION, pid: push_right, args: []}
  - {type: END_IF}
  - {type: ELSE}
  - {type: ACTION, pid: push_right, args: []}
  - {type: END_IF}
  - {type: END_IF}
  - {type: END_IF}
  - {type: END_WHILE}
