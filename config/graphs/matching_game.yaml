# The card matching game (thesis Figure 4.1b, rebuilt from the primitive list of Figure 4.1a and
# the flow of section 4.1.2). 33 nodes; 27 of them use a primitive that appears on more than one
# node (an ELSE / END_IF / END_WHILE counts under the condition of the block it closes; see
# sim_robots/tasks/matching_game/graph.py). It waits for the human with negated WHILEs on
# are_num_cards_face_up, and the halt condition ends a game whose board stopped changing.
# The same file is played, unchanged, by the Pepper-like and the Baxter-like robot.
taig_graph: 1
name: matching_game
halt_condition:
  pid: is_game_abandoned
  args: []
  negate: false
nodes:
  - {type: ACTION, pid: initialize, args: []}
  - {type: ACTION, pid: start_board, args: []}
  - {type: ACTION, pid: determine_first_player, args: []}
  - {type: WHILE, pid: is_game_over, args: [], negate: true}
  - {type: IF, pid: is_robots_turn, args: [], negate: false}
  - {type: ACTION, pid: choose_next_card_to_pick, args: []}
  - {type: ACTION, pid: say_with_args, args: ['Please turn over card {}.', next_card]}
  - {type: WHILE, pid: are_num_cards_face_up, args: [1], negate: true}
  - {type: END_WHILE}
  - {type: ACTION, pid: update_game_logic, args: []}
  - {type: ACTION, pid: choose_next_card_to_pick, args: []}
  - {type: ACTION, pid: say_with_args, args: ['Please turn over card {}.', next_card]}
  - {type: ELSE}
  - {type: ACTION, pid: say_with_args, args: ['Your turn, {}. Please turn over two cards.', partner_name]}
  - {type: END_IF}
  - {type: WHILE, pid: are_num_cards_face_up, args: [2], negate: true}
  - {type: END_WHILE}
  - {type: ACTION, pid: update_game_logic, args: []}
  - {type: IF, pid: are_face_up_cards_pair, args: [], negate: false}
  - {type: ACTION, pid: say_with_args, args: ['{} found a pair! Please remove the two cards.', current_player_name]}
  - {type: ACTION, pid: check_game_change_state_if_won, args: []}
  - {type: ELSE}
  - {type: ACTION, pid: say, args: [Not a pair. Please turn the two cards face down again.]}
  - {type: ACTION, pid: switch_player, args: []}
  - {type: END_IF}
  - {type: WHILE, pid: are_num_cards_face_up, args: [0], negate: true}
  - {type: END_WHILE}
  - {type: END_WHILE}
  - {type: IF, pid: did_robot_win, args: [], negate: false}
  - {type: ACTION, pid: say_with_args, args: ['I won the game! I found {} pairs.', robot_pairs]}
  - {type: ELSE}
  - {type: ACTION, pid: say_with_args, args: ['You won the game with {} pairs. Well played!', human_pairs]}
  - {type: END_IF}
