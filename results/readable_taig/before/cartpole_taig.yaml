taig_graph: 1
name: cartpole_taig
halt_condition:
  pid: task_is_done
  args: []
  negate: false
nodes:
  - {type: WHILE, pid: task_is_done, args: [], negate: true}
  - {type: IF, pid: dimension_less_than, args: [3, -0.1244739033281803], negate: false}
  - {type: IF, pid: dimension_less_than, args: [0, 1.652400851249695], negate: false}
  - {type: IF, pid: dimension_less_than, args: [2, 0.024490328505635265], negate: false}
  - {type: ACTION, pid: push_left, args: []}
  - {type: ELSE}
  - {type: ACTION, pid: push_left, args: []}
  - {type: END_IF}
  - {type: ELSE}
  - {type: ACTION, pid: push_right, args: []}
  - {type: END_IF}
  - {type: ELSE}
  - {type: IF, pid: dimension_less_than, args: [2, -0.025399963371455666], negate: false}
  - {type: IF, pid: dimension_less_than, args: [3, 0.20764369517564776], negate: false}
  - {type: ACTION, pid: push_left, args: []}
  - {type: ELSE}
  - {type: ACTION, pid: push_right, args: []}
  - {type: END_IF}
  - {type: ELSE}
  - {type: IF, pid: dimension_less_than, args: [3, 0.103726364672184], negate: false}
  - {type: IF, pid: dimension_less_than, args: [1, 0.08938856050372125], negate: false}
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
