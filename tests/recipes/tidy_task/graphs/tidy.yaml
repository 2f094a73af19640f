# The tidy-up task: put every item on the floor away, then say so.
taig_graph: 1
name: tidy
nodes:
  - {type: WHILE, pid: floor_clear, args: [], negate: true}
  - {type: ACTION, pid: put_away_next, args: []}
  - {type: END_WHILE}
  - {type: ACTION, pid: say, args: [The floor is clear.]}
