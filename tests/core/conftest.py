"""Shared fixtures for the taig_core tests."""
from __future__ import annotations

import pytest

from taig_core import (
    ActionPrimitive,
    BasePrimitiveLibrary,
    ConditionalPrimitive,
    DefaultMemory,
    GraphStore,
)


class CounterLibrary(BasePrimitiveLibrary):
    """Small library used across the executor tests; records every call in memory.calls."""

    def library_name(self) -> str:
        return "Counter_Library"

    def list_action_primitives(self):
        return [
            ActionPrimitive("set", self.set_value),
            ActionPrimitive("inc", self.inc),
            ActionPrimitive("log", self.log),
            ActionPrimitive("boom", self.boom),
            ActionPrimitive("queue", self.queue),
        ]

    def list_conditional_primitives(self):
        return [
            ConditionalPrimitive("less", self.less),
            ConditionalPrimitive("flag", self.flag),
            ConditionalPrimitive("not_bool", self.not_bool),
        ]

    @staticmethod
    def set_value(memory, key, value):
        memory.calls.append(("set", key, value))
        memory.info[key] = value

    @staticmethod
    def inc(memory, key):
        memory.calls.append(("inc", key))
        memory.info[key] = memory.info.get(key, 0) + 1

    @staticmethod
    def log(memory, text):
        memory.calls.append(("log", text))

    @staticmethod
    def boom(memory, text="kaboom"):
        raise RuntimeError(text)

    @staticmethod
    def queue(memory, name):
        memory.queue_ig_as_primitive(name)

    @staticmethod
    def less(memory, key, limit):
        memory.calls.append(("less", key, limit))
        return memory.info.get(key, 0) < limit

    @staticmethod
    def flag(memory, key):
        memory.calls.append(("flag", key))
        return bool(memory.info.get(key, False))

    @staticmethod
    def not_bool(memory):
        return "yes"


class RecordingMemory(DefaultMemory):
    def __init__(self) -> None:
        super().__init__()
        self.calls: list[tuple] = []


@pytest.fixture
def library() -> CounterLibrary:
    return CounterLibrary()


@pytest.fixture
def memory() -> RecordingMemory:
    return RecordingMemory()


@pytest.fixture
def store(tmp_path) -> GraphStore:
    return GraphStore(tmp_path / "graphs")
