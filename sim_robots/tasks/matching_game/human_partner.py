"""``human_partner``: the simulated person playing the matching game with a robot.

It touches the game only through ROS, as a person would: it *hears* a robot with a voice
(the Pepper-like ``speech``, the TIAGo-like ``tts``) or *reads* a robot's screen (the
Baxter-like ``display/text``) — the robot's profile says which —, *looks* at the table
(``table/view``) and moves cards with its *hands* (``table/hand``). On the robot's turn it turns
over the cards the robot asks for; on its own turn it picks two cards, helped by a limited
memory of cards it has seen; it removes found pairs and turns non-pairs back face down.

Parameters: ``robot`` (required, a registered robot: whose words to listen to), ``game_config``,
``reaction_s``, ``memory_size``, ``recall``, ``seed`` and ``name`` (defaults from the game
config's ``human_partner`` section).
"""
from __future__ import annotations

import json
import queue
import random
import re
import sys
import threading
import time
from collections import OrderedDict
from typing import Any

from sim_robots.robots.profiles import profile
from sim_robots.world.config import GameConfig
from sim_robots.world.ros_main import run

TURN_OVER = re.compile(r"turn over card (\d+)", re.I)
YOUR_TURN = re.compile(r"\byour turn\b", re.I)
FOUND_PAIR = re.compile(r"\b(I|you) found a pair\b", re.I)
NOT_PAIR = re.compile(r"\bnot a pair\b", re.I)
GAME_WON = re.compile(r"\bwon the game\b", re.I)


class PartnerMind:
    """The partner's decisions, independent of ROS (unit-testable).

    ``memory_size`` is how many seen cards it can hold (oldest forgotten first); ``recall`` is
    the chance a remembered card comes to mind when it would help.
    """

    def __init__(self, memory_size: int = 4, recall: float = 0.8, seed: int | None = None) -> None:
        if memory_size < 0:
            raise ValueError(f"memory_size must be >= 0, got {memory_size}")
        if not 0.0 <= recall <= 1.0:
            raise ValueError(f"recall must be within 0..1, got {recall}")
        self.memory_size = memory_size
        self.recall = recall
        self.rng = random.Random(seed)
        self.seen: OrderedDict[int, str] = OrderedDict()

    def observe(self, view: list[dict]) -> None:
        """Remember face-up cards; forget removed ones."""
        for entry in view:
            slot, state = entry["slot"], entry["state"]
            if state == "removed":
                self.seen.pop(slot, None)
            elif state == "face_up" and self.memory_size:
                self.seen.pop(slot, None)
                self.seen[slot] = entry["colour"]
                while len(self.seen) > self.memory_size:
                    self.seen.popitem(last=False)

    def _recalls(self) -> bool:
        return self.rng.random() < self.recall

    def first_pick(self, view: list[dict]) -> int:
        """The first card of its own turn: a remembered pair if one comes to mind, else a card
        it has not seen, else any face-down card."""
        down = [e["slot"] for e in view if e["state"] == "face_down"]
        if not down:
            raise RuntimeError("no face-down card to pick")
        by_colour: dict[str, list[int]] = {}
        for slot, colour in self.seen.items():
            if slot in down:
                by_colour.setdefault(colour, []).append(slot)
        for slots in by_colour.values():
            if len(slots) >= 2 and self._recalls():
                return slots[0]
        unseen = [s for s in down if s not in self.seen]
        return self.rng.choice(unseen or down)

    def second_pick(self, view: list[dict], first: int, colour: str) -> int:
        """The second card: the remembered match of ``colour`` if recalled, else an unseen
        card, else any face-down card."""
        down = [e["slot"] for e in view if e["state"] == "face_down" and e["slot"] != first]
        if not down:
            raise RuntimeError("no second card to pick")
        for slot, seen_colour in self.seen.items():
            if slot in down and seen_colour == colour and self._recalls():
                return slot
        unseen = [s for s in down if s not in self.seen]
        return self.rng.choice(unseen or down)


class HumanPartnerNode:
    """ROS side of the partner: listens, looks, and acts on a worker thread."""

    def __init__(self, node: Any) -> None:
        from rclpy.qos import QoSDurabilityPolicy, QoSProfile
        from std_msgs.msg import String

        self.node = node
        self._string = String
        declare = node.declare_parameter
        robot = declare("robot", "").value  # required: a registered robot
        channel = profile(robot).talk_topic
        game = GameConfig.load(declare("game_config", "matching_game").value)
        cfg = game.human
        self.reaction_s = float(declare("reaction_s", float(cfg.get("reaction_s", 0.25))).value)
        memory_size = int(declare("memory_size", int(cfg.get("memory_size", 4))).value)
        recall = float(declare("recall", float(cfg.get("recall", 0.8))).value)
        seed = int(declare("seed", int(cfg.get("seed", 0))).value)
        self.name = declare("name", str(cfg.get("name", "partner"))).value
        if self.reaction_s < 0:
            raise ValueError(f"reaction_s must be >= 0, got {self.reaction_s}")
        self.mind = PartnerMind(memory_size, recall, seed)
        self._view: list[dict] | None = None
        self._view_cond = threading.Condition()
        self._heard: queue.Queue[str] = queue.Queue()
        self.hand_pub = node.create_publisher(String, "table/hand", 20)
        latched = QoSProfile(depth=1, durability=QoSDurabilityPolicy.TRANSIENT_LOCAL)
        node.create_subscription(String, "table/view", self._on_view, latched)
        node.create_subscription(String, channel, self._on_heard, 20)
        self.status_pub = node.create_publisher(String, "human_partner/status", latched)
        self.actions = 0
        self._running = True
        self._worker = threading.Thread(target=self._work, name="human_partner", daemon=True)
        self._worker.start()
        self._status("waiting")
        node.get_logger().info(f"{self.name} sits down at the {robot}'s table "
                               f"(listening on {channel})")

    # ---- senses --------------------------------------------------------------------------------
    def _on_view(self, msg: Any) -> None:
        view = json.loads(msg.data)
        with self._view_cond:
            self._view = view
            self.mind.observe(view)
            self._view_cond.notify_all()

    def _on_heard(self, msg: Any) -> None:
        self._heard.put(msg.data)

    def _wait_view(self, predicate, timeout: float = 10.0) -> list[dict]:
        deadline = time.monotonic() + timeout
        with self._view_cond:
            while self._view is None or not predicate(self._view):
                left = deadline - time.monotonic()
                if left <= 0 or not self._running:
                    raise TimeoutError("the table did not change as expected")
                self._view_cond.wait(min(left, 0.2))
            return self._view

    # ---- hands ---------------------------------------------------------------------------------
    def _hand(self, action: str, slot: int, **extra: Any) -> None:
        time.sleep(self.reaction_s)
        self.node.get_logger().info(f"{action} card {slot}")
        self.hand_pub.publish(self._string(data=json.dumps({"action": action, "slot": slot,
                                                             **extra})))
        self.actions += 1

    def _status(self, text: str) -> None:
        self.status_pub.publish(self._string(data=json.dumps(
            {"name": self.name, "status": text, "actions": self.actions})))

    def _state(self, slot: int) -> str:
        return next(e["state"] for e in self._view if e["slot"] == slot)

    def _flip_and_see(self, slot: int, to: str) -> list[dict]:
        self._hand("flip", slot)
        return self._wait_view(lambda v: any(e["slot"] == slot and e["state"] == to for e in v))

    def _work(self) -> None:
        while self._running:
            try:
                text = self._heard.get(timeout=0.2)
            except queue.Empty:
                continue
            try:
                self._respond(text)
            except (TimeoutError, RuntimeError, StopIteration) as exc:
                self.node.get_logger().warning(f"could not respond to {text!r}: {exc}")

    def _respond(self, text: str) -> None:
        self.node.get_logger().info(f"heard: {text}")
        view = self._wait_view(lambda v: True)
        if match := TURN_OVER.search(text):
            slot = int(match.group(1))
            if self._state(slot) == "face_down":
                self._flip_and_see(slot, "face_up")
        elif YOUR_TURN.search(text):
            self._status("playing")
            first = self.mind.first_pick(view)
            view = self._flip_and_see(first, "face_up")
            colour = next(e["colour"] for e in view if e["slot"] == first)
            second = self.mind.second_pick(view, first, colour)
            self._flip_and_see(second, "face_up")
        elif match := FOUND_PAIR.search(text):
            pile = "left" if match.group(1).lower() == "i" else "right"
            for entry in view:
                if entry["state"] == "face_up":
                    self._hand("remove", entry["slot"], pile=pile)
            self._wait_view(lambda v: all(e["state"] != "face_up" for e in v))
        elif NOT_PAIR.search(text):
            for entry in view:
                if entry["state"] == "face_up":
                    self._hand("flip", entry["slot"])
            self._wait_view(lambda v: all(e["state"] != "face_up" for e in v))
        elif GAME_WON.search(text):
            self._status("finished")
            return
        self._status("waiting")

    def close(self) -> None:
        """Stop the worker thread."""
        self._running = False
        self._worker.join(timeout=2.0)


def main(argv: list[str] | None = None) -> int:
    """Console script ``human_partner``."""
    return run("human_partner", HumanPartnerNode, argv)


if __name__ == "__main__":
    sys.exit(main())
