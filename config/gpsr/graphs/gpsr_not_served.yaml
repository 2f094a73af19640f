# What the robot does with a command it cannot serve (a frame that matched nothing, an
# incomplete frame, a frame without a subtask graph): load_gpsr_by_frame queues this graph with
# say_args (what it understood, what is missing); the GPSR parent then takes the next command.
taig_graph: 1
name: gpsr_not_served
nodes:
  - {type: ACTION, pid: say_with_args, args: ["You asked me %s. But %s. I will wait for the next command."]}
