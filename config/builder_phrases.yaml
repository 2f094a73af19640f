# Builder Phrases (thesis Table B.1 and the §9.2 additions) — the Interactive Manager's
# grammar and replies. Patterns are regexes matched against the whole utterance,
# case-insensitively, after trailing punctuation is stripped. Copy this file, change
# what you like and load it with BuilderPhrases.from_yaml(path) or the
# interactive_manager node's `phrases` parameter. Omitted keys keep their defaults.
# The words of a block added with register_block are its own (Block.words); override
# them by key under `blocks:` (e.g. `blocks: {h_repeat: 'do (?P<args>\d+) times'}`).
builder_phrases:
  teach_you: i will teach you (?:to|how to) (.+)
  confirm_pos: y(?:es|eah|ep)?
  confirm_neg: no(?:pe)?
  teaching_done: done (?:learning|teaching)
  h_if_cond: if (?P<neg>(?:not|don'?t) )?(?P<cmd>.+)
  h_while_cond: (?:while|loop) (?P<neg>(?:not|don'?t) )?(?P<cmd>.+)
  h_else: else
  h_end_if: end if
  h_end_loop: end (?:loop|while)
  run_ig: run (.+)
  agent_start: Beginning interactive graph runner and builder.
  exec_prim_success: Executed '<desc>'.
  exec_cond_result: '<desc>: <result>.'
  exec_prim_fail: Could not find or run primitive <prim_id>.
  exec_graph_success: Finished running <name> (<outcome>).
  exec_graph_fail: Could not find or run graph <prim_id>.
  build_new_graph: I will learn to <name>?
  yes_learn: Ok, I am ready to learn. What is first?
  no_learn: Ok.
  unclear_confirm: I don't understand. Please answer yes or no.
  unclear_learn: I don't understand. Please name a primitive to add or tell me I'm done.
  unclear_waiting: I don't understand '<text>'. Say 'what can you do' to hear what I know.
  confirm_new_primitive: I should <cond> <name>?
  new_primitive_confirmed_pos: Ok, what's next?
  new_primitive_confirmed_neg: Ok, what's next?
  confirm_add_run_graph_name: run the graph <name>
  new_run_graph_not_exist: The graph you are requesting I add does not seem to exist. I checked for it at <location>.
  done_building_graph: I have learned <name>.
  cond_if: start an IF condition with <not> condition
  cond_while: start a while loop with <not> condition
  cond_not: negated
  cond_else: add an ELSE clause to the IF condition
  cond_end_if: end the IF condition
  cond_end_loop: end the loop
  confirm_question: answer '<desc>'
  what_can_you_do: 'what (?:can you do|do you know(?: how to do)?)'
  what_learned: what (?:have you|did you) learn(?:ed|t)?
  show_graph: (?:show me|describe|read me) (.+)
  undo: undo|remove the last step|take that back
  never_mind: never ?mind|forget it|cancel learning
  edit_graph: i will change (.+)
  delete_step: delete step (\d+)
  insert_step: insert (?P<cmd>.+) before step (?P<n>\d+)
  stop: stop|halt|stop running
  change_steps: '(?:in (?P<graph>[^,]+?),? )?change (?:(?:every|each|all(?: the)?) )?(?P<target>.+?) to (?P<value>.+)'
  change_param: (?:have|has|use|with) (?:the |a |an )?(?P<param>[\w ]+?) (?P<value>.+)
  abandoned: Ok, I forgot <name> without saving it.
  undone: 'I removed step <n>: <desc>. What''s next?'
  undone_delete: 'I put back step <n>: <desc>. What''s next?'
  undone_change: I changed <steps> of <name> back.
  confirm_change: In <name>, I should change <changes>?
  change_done: Ok, I changed <steps> of <name>.
  nothing_to_change: <name> has no step that uses <target>.
  cannot_change: 'I cannot tell how to change <target> to ''<value>'': <problem>'
  change_which_graph: Which graph should I change? Say 'in <graph>, change ...'.
  change_other_graph: I am changing <name> now, not <other>. Say 'done' first.
  nothing_to_undo: There is nothing to undo yet.
  graph_invalid: 'I cannot save <name> yet: <problem>'
  editing: I am changing <name>. <steps> What should I change?
  step_deleted: 'I deleted step <n>: <desc>.'
  step_inserted: I inserted <desc> before step <n>.
  no_such_step: There is no step <n>; <name> has <count> steps.
  stopping: Stopping <name>.
  nothing_running: Nothing is running.
  busy_running: I am busy running <name>. Say 'stop' to stop it.
  bad_name: 'I cannot use ''<name>'' as a graph name: <problem>'
  primitive_raised: 'I tried to <desc>, but it failed: <error>'
  wrong_arguments: I heard <desc>, but '<prim_id>' takes <arity> argument(s), not <count>.
  internal_error: 'Sorry, something went wrong: <error>'
