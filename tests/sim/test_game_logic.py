"""The matching game without ROS: the graph file, the shared primitives, the partner's mind.

The in-process game runs taig_core's Executor with the real Pepper-like, Baxter-like and
TIAGo-like libraries on a memory whose camera renders the simulated table and whose "voice" reaches a
scripted partner acting on that table — everything but the ROS transport.
"""
from __future__ import annotations

import random
import re
import time
from pathlib import Path

import pytest

from sim_robots.tasks.matching_game.baxter import BaxterGameLibrary
from sim_robots.tasks.matching_game.graph import (
    build_matching_game_graph,
    node_primitives,
    reuse_count,
)
from sim_robots.tasks.matching_game.human_partner import PartnerMind
from sim_robots.tasks.matching_game.library import shared_primitives
from sim_robots.tasks.matching_game.pepper import PepperGameLibrary
from sim_robots.tasks.matching_game.primitives import (
    GameError,
    GameState,
    choose_next_card_to_pick,
    format_with_fields,
)
from sim_robots.tasks.matching_game.tiago import TiagoGameLibrary
from sim_robots.world.config import GameConfig, RobotConfig
from sim_robots.world.vision import CameraFrame
from sim_robots.world.world import World
from taig_core import Executor, Outcome, load_graph, validate

GRAPH_FILE = Path(__file__).resolve().parents[2] / "config" / "graphs" / "matching_game.yaml"


def test_graph_file_is_figure_4_1b_as_rebuilt():
    graph = load_graph(GRAPH_FILE)
    built = build_matching_game_graph()
    assert [(n.type, n.pid, tuple(n.args), n.negate) for n in graph.nodes] == \
        [(n.type, n.pid, tuple(n.args), n.negate) for n in built.nodes]
    assert reuse_count(graph) == (27, 33)
    assert graph.halt_condition.pid == "is_game_abandoned"
    waits = [n for n in graph.nodes if n.pid == "are_num_cards_face_up"]
    assert [n.args for n in waits] == [(1,), (2,), (0,)] and all(n.negate for n in waits)
    for library in (PepperGameLibrary(), BaxterGameLibrary(), TiagoGameLibrary()):
        assert validate(graph, library) == []


def test_reuse_count_follows_blocks():
    used = node_primitives(build_matching_game_graph())
    assert used.count("are_num_cards_face_up") == 6  # three WHILEs and their END_WHILEs
    assert used.count("is_game_over") == 2


def test_eleven_of_fourteen_primitives_are_shared():
    shared, specific = shared_primitives(PepperGameLibrary(), BaxterGameLibrary(),
                                         TiagoGameLibrary())
    assert sorted(specific) == ["initialize", "say", "say_with_args"]
    figure = [p for p in shared if p != "is_game_abandoned"]
    assert (len(figure), len(figure) + len(specific)) == (11, 14)
    assert len(shared) == 12


def _game(**kw) -> GameState:
    return GameState(palette=dict(GameConfig.load().deck.palette), seed=1, **kw)


def test_choose_next_card_prefers_the_known_match_then_a_known_pair_then_unseen():
    class Memory:
        game = _game()

    memory = Memory()
    game = memory.game
    game.n_slots = 8
    game.known = {2: "red", 5: "blue", 7: "red"}
    game.face_up = [(5, "blue")]
    choose_next_card_to_pick(memory)
    assert game.next_card not in (5, 2, 7)  # blue's match is unknown: an unseen card
    game.known[4] = "blue"
    choose_next_card_to_pick(memory)
    assert game.next_card == 4
    game.face_up = []
    choose_next_card_to_pick(memory)
    assert game.next_card == 4  # first card of a known pair (blue 4 and 5, before red 2 and 7)
    game.removed = {4, 5}
    choose_next_card_to_pick(memory)
    assert game.next_card == 2
    game.removed = set(range(1, 9))
    with pytest.raises(GameError, match="no card is left"):
        choose_next_card_to_pick(memory)


def test_say_with_args_names_the_bad_field():
    game = _game()
    assert format_with_fields(game, "{} pairs", ("robot_pairs",)) == "0 pairs"
    with pytest.raises(GameError, match="unknown field.*nope"):
        format_with_fields(game, "{}", ("nope",))
    with pytest.raises(GameError, match="2 slot"):
        format_with_fields(game, "{} {}", ("turns",))


def test_partner_memory_is_limited_and_recalled():
    mind = PartnerMind(memory_size=2, recall=1.0, seed=0)
    view = [{"slot": s, "state": "face_down"} for s in range(1, 7)]
    mind.observe([{"slot": 1, "state": "face_up", "colour": "red"},
                  {"slot": 2, "state": "face_up", "colour": "blue"}])
    mind.observe([{"slot": 3, "state": "face_up", "colour": "red"}])
    assert list(mind.seen) == [2, 3]  # slot 1 forgotten
    assert mind.second_pick(view, 5, "blue") == 2
    mind.observe([{"slot": 6, "state": "face_up", "colour": "red"}])
    assert mind.first_pick(view) == 3  # remembers the red pair 3 and 6
    with pytest.raises(ValueError, match="recall"):
        PartnerMind(recall=1.5)


class TableMemory:
    """A memory whose camera is the simulated robot's and whose words a scripted partner
    follows on the same table (no ROS)."""

    def __init__(self, world: World, seed: int) -> None:
        self.world = world
        cfg = GameConfig.load(n_pairs=world.table.deck.n_pairs)
        self.game = GameState(palette=dict(cfg.deck.palette), partner_name="Alex", seed=seed,
                              abandon_after_s=30.0)
        self.mind = PartnerMind(memory_size=2, recall=0.7, seed=seed)
        self.rng = random.Random(seed)
        self.heard: list[str] = []
        self.pointed: list[int] = []
        self.partner_present = True
        self.frames = 0

    def latest_frame(self, newer_than: float | None = None) -> CameraFrame:
        self.frames += 1
        return CameraFrame(self.world.render_robot_camera(), time.monotonic())

    def now(self) -> float:
        return time.monotonic()

    def report(self, event, state) -> None:
        pass

    def wait_for_camera(self, timeout=None):
        return None

    # the robots' "voices" (Baxter's is its screen)
    def speak(self, text: str) -> None:
        self.heard.append(text)
        if self.partner_present:
            self._act(text)

    show = speak

    def drive(self, *a) -> None:
        pass

    def command_joints(self, targets) -> None:
        self.world.robot.set_joint_targets(targets, snap=True)

    move_joints = command_joints

    def point_at_slot(self, slot: int) -> bool:
        self.pointed.append(slot)
        return True

    def _act(self, text: str) -> None:
        table = self.world.table
        view = table.view()
        if match := re.search(r"turn over card (\d+)", text):
            table.flip(int(match.group(1)))
        elif "your turn" in text.lower():
            first = self.mind.first_pick(view)
            table.flip(first)
            self.mind.observe(table.view())
            table.flip(self.mind.second_pick(table.view(), first, table.card_at(first).colour))
        elif "found a pair" in text:
            for entry in view:
                if entry["state"] == "face_up":
                    table.remove(entry["slot"])
        elif "not a pair" in text.lower():
            for entry in view:
                if entry["state"] == "face_up":
                    table.flip(entry["slot"])
        self.mind.observe(table.view())


@pytest.mark.parametrize("robot,library", [("pepper", PepperGameLibrary),
                                           ("baxter", BaxterGameLibrary),
                                           ("tiago", TiagoGameLibrary)])
def test_in_process_game_finishes_on_each_library(robot, library):
    game_cfg = GameConfig.load(n_pairs=3)
    with World(RobotConfig.load(robot), game_cfg, renderer="tiny") as world:
        memory = TableMemory(world, seed=4)
        result = Executor(library(), memory, poll_period=0.001).run(load_graph(GRAPH_FILE))
        assert result.outcome == Outcome.COMPLETED, result.error
        game = memory.game
        assert game.over and sum(game.pairs.values()) == 3
        assert game.winner == game.last_pair_by
        assert all(card.state == "removed" for card in world.table.cards)
        assert re.search(r"won the game", memory.heard[-1])
        # Pepper points at every card it asks for; Baxter and TIAGo do not point in the game
        asked = [int(m.group(1)) for t in memory.heard if (m := re.search(r"card (\d+)", t))]
        assert memory.pointed == (asked if robot == "pepper" else [])


def test_in_process_game_without_partner_halts():
    with World(RobotConfig.load("pepper"), GameConfig.load(n_pairs=2), renderer="tiny") as world:
        memory = TableMemory(world, seed=1)
        memory.partner_present = False
        memory.game.abandon_after_s = 0.5
        result = Executor(PepperGameLibrary(), memory, poll_period=0.01).run(
            load_graph(GRAPH_FILE))
        assert result.outcome == Outcome.HALTED
        assert "is_game_abandoned" in result.error
        assert not memory.game.over  # halted by the abandonment, not played to its end
