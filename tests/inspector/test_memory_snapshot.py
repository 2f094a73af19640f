"""Memory snapshots: public attributes only, large values summarised, the whole kept small."""
from __future__ import annotations

import json

import numpy as np

from taig_core import DefaultMemory
from taig_interfaces_py import MemorySnapshot, decode, encode
from taig_ros.nodes.memory_snapshot import MAX_CHARS, snapshot_values, summarise


class _Robot(DefaultMemory):
    def __init__(self):
        super().__init__()
        self.image = np.zeros((480, 640, 3), dtype=np.uint8)
        self.pose = np.array([1.0, 2.0, 0.5])
        self.log = [f"line {i}" for i in range(500)]
        self.note = "x" * 5000
        self.person = {"name": "<b>Ann</b>", "age": np.int64(31)}
        self._secret = "hidden"
        self.callback = print


def test_snapshot_shows_public_attributes_summarised():
    memory = _Robot()
    memory.set("counter", 3)
    values, truncated = snapshot_values(memory)
    assert not truncated
    assert set(values) == {"image", "pose", "log", "note", "person", "info"}
    assert values["image"] == {"array": "uint8", "shape": [480, 640, 3], "min": 0.0, "max": 0.0,
                               "mean": 0.0}
    assert values["pose"] == [1.0, 2.0, 0.5]
    assert len(values["log"]) == 21 and values["log"][-1] == "... 480 more items"
    assert values["note"].endswith("... (5000 chars)") and len(values["note"]) < 4100
    assert values["person"] == {"name": "<b>Ann</b>", "age": 31}
    assert values["info"] == {"counter": 3}
    message = MemorySnapshot(server="/p/primitive_server", memory="Robot", seq=1, values=values)
    assert decode(encode(message)) == message


def test_a_huge_memory_is_cut_and_says_so():
    memory = DefaultMemory()
    for i in range(400):
        setattr(memory, f"attr{i:03d}", "y" * 190)
    values, truncated = snapshot_values(memory)
    assert truncated and 0 < len(values) < 400
    assert len(json.dumps(values)) <= MAX_CHARS + 400 * 10


def test_summarise_handles_odd_values():
    assert summarise(float("nan")) == "nan"
    assert summarise(b"\x00" * 10) == "<10 bytes>"
    assert summarise(np.float32(1.5)) == 1.5
    deep = [[[[["bottom"]]]]]
    assert summarise(deep) == [[[["<list>"]]]]
    assert summarise(object()).startswith("<object object")


class _Card:
    def __init__(self, rank):
        self.rank = rank
        self.face_up = False
        self._seen_by = "nobody"


class _Game:
    __slots__ = ("cards", "turn")

    def __init__(self):
        self.cards = [_Card(i) for i in range(3)]
        self.turn = "robot"


def test_objects_show_their_public_attributes_and_long_text_is_kept():
    memory = DefaultMemory()
    memory.game = _Game()
    memory.card = _Card(7)
    memory.report = "r" * 977
    memory.nested = ["n" * 977]
    values, truncated = snapshot_values(memory)
    assert not truncated
    assert values["card"] == {"__object__": "_Card", "rank": 7, "face_up": False}
    assert values["game"] == {"__object__": "_Game", "turn": "robot", "cards": [
        {"__object__": "_Card", "rank": i, "face_up": False} for i in range(3)]}
    assert values["report"] == "r" * 977  # whole: not cut at 200 with "(977 chars)"
    assert values["nested"] == ["n" * 200 + "... (977 chars)"]  # inside a list: cut
    assert summarise(object()).startswith("<object object")
