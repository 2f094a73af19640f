"""The card matching game's task primitives, shared by every robot (thesis Figure 4.1a).

Six actions and five conditions of Figure 4.1a, plus the halt condition ``is_game_abandoned``,
are implemented once here and used unchanged by every robot's library (the Pepper-like,
Baxter-like and TIAGo-like ones). They read the board only from camera frames, through the memory's common interface:

* ``memory.game`` — a :class:`GameState` (the same fields on every robot);
* ``memory.latest_frame()`` — the newest :class:`~sim_robots.world.vision.CameraFrame` (RGB, with the
  camera's calibration), raising :class:`TimeoutError` when the camera is silent;
* ``memory.report(event, state)`` — called after every board update, so a robot can publish what
  it believes (the demo scores recognition against the simulator from these reports).

Rules (thesis §4.1.2): players take turns turning over two cards; a pair is removed from the
board and its finder plays again; otherwise the cards are turned back and the turn passes. The
last player to remove a pair wins.
"""
from __future__ import annotations

import random
import time
from dataclasses import dataclass, field
from typing import Any, Protocol

from sim_robots.world.vision import (
    EMPTY,
    FACE_DOWN,
    FACE_UP,
    BoardReader,
    CameraFrame,
    calibrate_board,
)
from taig_core import ActionPrimitive as Action
from taig_core import ConditionalPrimitive as Cond

ROBOT, HUMAN = "robot", "human"


class GameError(RuntimeError):
    """A game primitive cannot go on (no board seen yet, nothing left to pick, ...)."""


@dataclass
class GameState:
    """What a robot knows about the game; the same fields on every robot."""

    palette: dict[str, tuple[float, float, float]]
    partner_name: str = "partner"
    seed: int | None = None
    abandon_after_s: float = 20.0
    reader: BoardReader | None = None
    n_slots: int = 0
    known: dict[int, str] = field(default_factory=dict)
    removed: set[int] = field(default_factory=set)
    face_up: list[tuple[int, str | None]] = field(default_factory=list)
    last_revealed: list[tuple[int, str | None]] = field(default_factory=list)
    last_was_pair: bool = False
    current_player: str = ROBOT
    pairs: dict[str, int] = field(default_factory=lambda: {ROBOT: 0, HUMAN: 0})
    turns: int = 0
    next_card: int | None = None
    last_pair_by: str | None = None
    over: bool = False
    winner: str | None = None
    last_change: float = field(default_factory=time.monotonic)
    last_signature: tuple = ()
    readings: int = 0
    rng: random.Random = field(default_factory=random.Random)

    def __post_init__(self) -> None:
        self.rng = random.Random(self.seed)

    def active_slots(self) -> list[int]:
        """Slots still in play."""
        return [s for s in range(1, self.n_slots + 1) if s not in self.removed]

    def fields(self) -> dict[str, Any]:
        """Values that ``say_with_args`` can name."""
        you = self.current_player == HUMAN
        return {
            "next_card": self.next_card,
            "current_player_name": "You" if you else "I",
            "current_player": self.current_player,
            "partner_name": self.partner_name,
            "robot_pairs": self.pairs[ROBOT],
            "human_pairs": self.pairs[HUMAN],
            "pair_colour": (self.last_revealed[0][1]
                            if self.last_was_pair and self.last_revealed else None),
            "winner": self.winner,
            "turns": self.turns,
            "cards_left": len(self.active_slots()),
        }

    def summary(self) -> dict[str, Any]:
        """A JSON-able snapshot (published by the memories after each update)."""
        return {
            "turns": self.turns, "pairs": dict(self.pairs), "current_player": self.current_player,
            "over": self.over, "winner": self.winner, "removed": sorted(self.removed),
            "known": {str(k): v for k, v in sorted(self.known.items())},
            "face_up": [[s, c] for s, c in self.face_up], "n_slots": self.n_slots,
            "readings": self.readings,
        }


class GameMemory(Protocol):
    """What the shared primitives need of a memory."""

    game: GameState

    def latest_frame(self) -> CameraFrame: ...

    def report(self, event: str, state: dict[str, Any]) -> None: ...


def _reader(memory: GameMemory) -> BoardReader:
    reader = memory.game.reader
    if reader is None:
        raise GameError("the board has not been seen yet: run start_board first")
    return reader


def _read(memory: GameMemory, event: str) -> list:
    frame = memory.latest_frame()
    readings = _reader(memory).read(frame)
    game = memory.game
    game.readings += 1
    signature = tuple((r.state, r.colour) for r in readings)
    if signature != game.last_signature:
        game.last_signature = signature
        game.last_change = time.monotonic()
    memory.report(event, {"stamp": frame.stamp,
                          "slots": [[r.number, r.state, r.colour] for r in readings]})
    return readings


# ---- actions ---------------------------------------------------------------------------------

def start_board(memory: GameMemory) -> None:
    """Find the face-down cards in the camera image and start a new game on them."""
    game = memory.game
    calibration = calibrate_board(memory.latest_frame())
    if calibration.n_slots < 2 or calibration.n_slots % 2:
        raise GameError(f"saw {calibration.n_slots} face-down cards; a game needs an even "
                        "number, at least 2")
    game.reader = BoardReader(calibration, game.palette)
    game.n_slots = calibration.n_slots
    game.known.clear()
    game.removed.clear()
    game.face_up, game.last_revealed, game.last_was_pair = [], [], False
    game.next_card = None
    game.pairs = {ROBOT: 0, HUMAN: 0}
    game.turns, game.over, game.winner, game.last_pair_by = 0, False, None, None
    game.last_change = time.monotonic()
    memory.report("start_board", {"n_slots": game.n_slots})


def determine_first_player(memory: GameMemory) -> None:
    """Toss a coin (seeded by the memory's seed) for who plays first."""
    game = memory.game
    game.current_player = game.rng.choice([ROBOT, HUMAN])
    game.turns = 1


def choose_next_card_to_pick(memory: GameMemory) -> None:
    """Pick the robot's next card: the match of a face-up card when it is known, else a known
    pair, else a card never seen, else any card in play. Stores it as ``game.next_card``."""
    game = memory.game
    up = {slot for slot, _ in game.face_up}
    candidates = [s for s in game.active_slots() if s not in up]
    if not candidates:
        raise GameError("no card is left to pick")
    unknown = [s for s in candidates if s not in game.known]
    choice = None
    if len(game.face_up) == 1:
        colour = game.face_up[0][1]
        matches = [s for s in candidates if game.known.get(s) == colour]
        choice = matches[0] if matches else None
    else:
        seen: dict[str, int] = {}
        for slot in candidates:
            colour = game.known.get(slot)
            if colour is None:
                continue
            if colour in seen:
                choice = seen[colour]
                break
            seen[colour] = slot
    if choice is None:
        choice = game.rng.choice(unknown or candidates)
    game.next_card = choice


def update_game_logic(memory: GameMemory) -> None:
    """Look at the board: remember the colours of face-up cards, note removed ones, and when
    two cards are up, judge the pair (crediting its finder and taking it out of play)."""
    game = memory.game
    readings = _read(memory, "update_game_logic")
    game.face_up = [(r.number, r.colour) for r in readings
                    if r.state == FACE_UP and r.number not in game.removed]
    for reading in readings:
        if reading.state == FACE_UP:
            game.known[reading.number] = reading.colour
        elif reading.state == EMPTY:
            game.removed.add(reading.number)
            game.known.pop(reading.number, None)
    if len(game.face_up) == 2:
        game.last_revealed = list(game.face_up)
        (a, ca), (b, cb) = game.face_up
        game.last_was_pair = ca is not None and ca == cb
        if game.last_was_pair:
            game.pairs[game.current_player] += 1
            game.last_pair_by = game.current_player
            game.removed.update((a, b))
            game.known.pop(a, None)
            game.known.pop(b, None)
    memory.report("state", game.summary())


def check_game_change_state_if_won(memory: GameMemory) -> None:
    """End the game when every pair has been found; the last finder wins."""
    game = memory.game
    if sum(game.pairs.values()) * 2 >= game.n_slots:
        game.over = True
        game.winner = game.last_pair_by
        memory.report("state", game.summary())


def switch_player(memory: GameMemory) -> None:
    """Pass the turn to the other player."""
    game = memory.game
    game.current_player = HUMAN if game.current_player == ROBOT else ROBOT
    game.turns += 1


# ---- conditions ------------------------------------------------------------------------------

def is_game_over(memory: GameMemory) -> bool:
    """True once the game has been won."""
    return memory.game.over


def is_robots_turn(memory: GameMemory) -> bool:
    """True when it is the robot's turn."""
    return memory.game.current_player == ROBOT


def are_num_cards_face_up(memory: GameMemory, n: Any) -> bool:
    """True when exactly ``n`` cards are face up in the current camera image."""
    try:
        count = int(n)
    except (TypeError, ValueError):
        raise GameError(f"are_num_cards_face_up needs a whole number, got {n!r}") from None
    readings = _read(memory, "count")
    return sum(1 for r in readings if r.state == FACE_UP) == count


def are_face_up_cards_pair(memory: GameMemory) -> bool:
    """True when the last two cards turned over were a pair."""
    return memory.game.last_was_pair


def did_robot_win(memory: GameMemory) -> bool:
    """True when the robot removed the last pair."""
    return memory.game.winner == ROBOT


def is_game_abandoned(memory: GameMemory) -> bool:
    """Halt condition: the board has not changed for ``abandon_after_s`` seconds (the partner
    has walked away). Only counts once the board has been seen."""
    game = memory.game
    if game.reader is None or game.over:
        return False
    return time.monotonic() - game.last_change > game.abandon_after_s


# ---- the shared primitive list ----------------------------------------------------------------

def task_action_primitives() -> list[Action]:
    """Figure 4.1a's task-specific actions (A4-A9)."""
    return [
        Action("start_board", start_board, "Start Board",
               "Find the face-down cards in view and start a new game."),
        Action("determine_first_player", determine_first_player, "Determine First Player",
               "Decide who plays first."),
        Action("choose_next_card_to_pick", choose_next_card_to_pick, "Choose Next Card",
               "Choose the next card the robot wants turned over."),
        Action("update_game_logic", update_game_logic, "Update Game Logic",
               "Look at the board and update what the robot knows."),
        Action("check_game_change_state_if_won", check_game_change_state_if_won,
               "Check If Won", "End the game when every pair has been found."),
        Action("switch_player", switch_player, "Switch Player", "Pass the turn."),
    ]


def task_conditional_primitives() -> list[Cond]:
    """Figure 4.1a's task-specific conditions (C1-C5) and the halt condition."""
    return [
        Cond("is_game_over", is_game_over, "Is the Game Over", "True once the game is won."),
        Cond("is_robots_turn", is_robots_turn, "Is It Robot's Turn",
             "True when it is the robot's turn."),
        Cond("are_num_cards_face_up", are_num_cards_face_up, "Are Num Cards Face Up",
             "True when exactly N cards are face up."),
        Cond("are_face_up_cards_pair", are_face_up_cards_pair, "Are Face Up Cards Pair",
             "True when the last two cards turned over match."),
        Cond("did_robot_win", did_robot_win, "Did Robot Win",
             "True when the robot removed the last pair."),
        Cond("is_game_abandoned", is_game_abandoned, "Is the Game Abandoned",
             "True when the board has not changed for a long time."),
    ]


def format_with_fields(game: GameState, template: str, keys: tuple[str, ...]) -> str:
    """Fill ``template``'s ``{}`` slots with the named game fields (for ``say_with_args``)."""
    values = game.fields()
    missing = [k for k in keys if k not in values]
    if missing:
        raise GameError(f"say_with_args: unknown field(s) {', '.join(missing)}; known: "
                        f"{', '.join(sorted(values))}")
    slots = template.count("{}")
    if slots != len(keys):
        raise GameError(f"say_with_args: template {template!r} has {slots} slot(s) but "
                        f"{len(keys)} field(s) were given")
    return template.format(*(values[k] for k in keys))


__all__ = ["FACE_DOWN", "GameError", "GameMemory", "GameState", "HUMAN", "ROBOT",
           "format_with_fields", "task_action_primitives", "task_conditional_primitives"]
