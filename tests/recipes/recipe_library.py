"""A new primitive library, written by following docs/recipes.md, *A new primitive library*.

Counters in a memory: two actions, one condition. The memory is set up with the host node
(the primitive server's), so ``served_by`` can say which node serves it.
"""
from __future__ import annotations

from typing import Any

from taig_core import ActionPrimitive as Action
from taig_core import BasePrimitiveLibrary, DefaultMemory, SetupContext
from taig_core import ConditionalPrimitive as Cond


class CounterMemory(DefaultMemory):
    """A DefaultMemory that remembers the name of the node it was set up with."""

    def __init__(self) -> None:
        super().__init__()
        self.host = ""

    def setup(self, context: SetupContext) -> None:
        if context.node is not None:
            self.host = context.node.get_fully_qualified_name()

    def memory_name(self) -> str:
        return "Counter_Memory"


class CounterLibrary(BasePrimitiveLibrary):
    """``add key amount`` (returns the new count), ``served_by``, and ``at_least key n``."""

    def library_name(self) -> str:
        return "Counter_Library"

    def list_action_primitives(self) -> list[Action]:
        return [
            Action("add", self.add, "Add", "Add an amount to a counter; returns the new count."),
            Action("served_by", self.served_by, "Served by", "The node that hosts the memory."),
        ]

    def list_conditional_primitives(self) -> list[Cond]:
        return [Cond("at_least", self.at_least, "At least",
                     "True when a counter has reached a number.")]

    @staticmethod
    def add(memory: CounterMemory, key: str, amount: Any) -> int:
        value = int(memory.get(key, 0)) + int(amount)
        memory.set(key, value)
        return value

    @staticmethod
    def served_by(memory: CounterMemory) -> str:
        return memory.host

    @staticmethod
    def at_least(memory: CounterMemory, key: str, n: Any) -> bool:
        return int(memory.get(key, 0)) >= int(n)
