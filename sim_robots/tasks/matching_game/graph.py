"""The matching game's TAIG (thesis Figure 4.1b), rebuilt from §4.1.2's description.

``config/graphs/matching_game.yaml`` holds this graph; :func:`build_matching_game_graph` is
the code that wrote it, and :func:`reuse_count` is how its "27 of 33 nodes use a primitive
that appears more than once" is counted: an ELSE, END_IF or END_WHILE node belongs to the
condition of the IF or WHILE it closes (an END_WHILE re-evaluates it), so it counts under that
condition's pid.
"""
from __future__ import annotations

from collections import Counter

from taig_core import Graph, NodeType, compile_graph

GRAPH_NAME = "matching_game"


def build_matching_game_graph() -> Graph:
    """The 33-node matching-game graph, with the abandoned-game halt condition."""
    g = Graph(GRAPH_NAME)
    g.add_action("initialize")
    g.add_action("start_board")
    g.add_action("determine_first_player")
    g.add_loop("is_game_over", negation=True)
    g.add_if("is_robots_turn")
    g.add_action("choose_next_card_to_pick")
    g.add_action("say_with_args", ["Please turn over card {}.", "next_card"])
    g.add_loop("are_num_cards_face_up", [1], negation=True)
    g.add_end_loop()
    g.add_action("update_game_logic")
    g.add_action("choose_next_card_to_pick")
    g.add_action("say_with_args", ["Please turn over card {}.", "next_card"])
    g.add_else()
    g.add_action("say_with_args", ["Your turn, {}. Please turn over two cards.", "partner_name"])
    g.add_end_if()
    g.add_loop("are_num_cards_face_up", [2], negation=True)
    g.add_end_loop()
    g.add_action("update_game_logic")
    g.add_if("are_face_up_cards_pair")
    g.add_action("say_with_args", ["{} found a pair! Please remove the two cards.",
                                   "current_player_name"])
    g.add_action("check_game_change_state_if_won")
    g.add_else()
    g.add_action("say", ["Not a pair. Please turn the two cards face down again."])
    g.add_action("switch_player")
    g.add_end_if()
    g.add_loop("are_num_cards_face_up", [0], negation=True)
    g.add_end_loop()
    g.add_end_loop()
    g.add_if("did_robot_win")
    g.add_action("say_with_args", ["I won the game! I found {} pairs.", "robot_pairs"])
    g.add_else()
    g.add_action("say_with_args", ["You won the game with {} pairs. Well played!",
                                   "human_pairs"])
    g.add_end_if()
    g.set_halt_condition("is_game_abandoned")
    return g


def node_primitives(graph: Graph) -> list[str]:
    """The pid each node uses; closing and ELSE nodes use the condition of their block."""
    openers: list[str] = []
    out: list[str] = []
    for node in graph.nodes:
        if node.type in (NodeType.IF, NodeType.WHILE):
            openers.append(node.pid)
            out.append(node.pid)
        elif node.type == NodeType.ELSE:
            out.append(openers[-1])
        elif node.type in (NodeType.END_IF, NodeType.END_WHILE):
            out.append(openers.pop())
        else:
            out.append(node.pid)
    return out


def reuse_count(graph: Graph) -> tuple[int, int]:
    """(nodes using a primitive that appears on more than one node, all nodes)."""
    compile_graph(graph)  # a malformed graph has no meaningful count
    used = node_primitives(graph)
    counts = Counter(used)
    return sum(1 for pid in used if counts[pid] > 1), len(used)
