"""The example library and memory of the thesis's Appendix B QuickStart and IM examples.

Printed output (asserted in the tests) — ``fun_set``: ``<key> set to <value>``; ``fun_get``:
``<key>: <value>``; ``print_args``: the first argument %-interpolated with the second;
``inc``/``dec``: ``<key>: <value> (incremented|decremented)``.
"""
from __future__ import annotations

from typing import Any

from .library import BasePrimitiveLibrary
from .memory import DefaultMemory
from .primitives import ActionPrimitive as Action
from .primitives import ConditionalPrimitive as Cond

__all__ = ["DefaultMemory", "ExamplePrimitiveLibrary"]


def _number(value: Any) -> Any:
    """Dialogue gives strings: "5" -> 5, "2.5" -> 2.5, anything else unchanged."""
    if isinstance(value, str):
        text = value.strip()
        for convert in (int, float):
            try:
                return convert(text)
            except ValueError:
                pass
    return value


class ExamplePrimitiveLibrary(BasePrimitiveLibrary):
    """Primitives over a :class:`DefaultMemory`: set/get/print, counters and comparisons."""

    def library_name(self) -> str:
        return "Example_Primitive_Library"

    def list_action_primitives(self) -> list[Action]:
        return [
            Action("fun_set", self.fun_set, "Set Value", "Sets a value in the memory."),
            Action("fun_get", self.fun_get, "Get Value",
                   "Gets a value from the memory and prints it."),
            Action("print_args", self.print_args, "Print with Args",
                   "Print the first argument interpolated with the second."),
            Action("inc", self.increment, "Increment Key",
                   "Increment the value found at the specified key by 1."),
            Action("dec", self.decrement, "Decrement Key",
                   "Decrement the value found at the specified key by 1."),
            Action("queue_ig", self.queue_ig, "Queue Graph",
                   "Queue a graph to be run by a following run_ig without arguments."),
            Action("im_set", self.fun_set, "Set Function", "Sets a value in the memory.",
                   match_re_or_fn=r"set [a-z0-9_]+ to [a-z0-9_.-]+",
                   argparse_re_or_fn=r"set ([a-z0-9_]+) to ([a-z0-9_.-]+)",
                   parsed_description=lambda args: "Set the value of '%s' to '%s'" % (args[0], args[1])),
            Action("im_inc", self.increment, "Increment Key",
                   "Increment the value found at the specified key by 1.",
                   match_re_or_fn=r"inc(rement)? [a-z0-9_ ]+",
                   argparse_re_or_fn=r"inc(?:rement)? ([a-z0-9_ ]+)",
                   parsed_description=lambda args: "Increment %s by one" % args[0]),
            Action("im_dec", self.decrement, "Decrement Key",
                   "Decrement the value found at the specified key by 1.",
                   match_re_or_fn=r"dec(rement)? [a-z0-9_ ]+",
                   argparse_re_or_fn=r"dec(?:rement)? ([a-z0-9_ ]+)",
                   parsed_description=lambda args: "Decrement %s by one" % args[0]),
            Action("im_print", self.fun_get, "Print Value", "Print the value stored at a key.",
                   match_re_or_fn=r"(print|show|tell me) [a-z0-9_]+",
                   argparse_re_or_fn=r"(?:print|show|tell me) ([a-z0-9_]+)",
                   parsed_description=lambda args: "Print the value of '%s'" % args[0]),
        ]

    def list_conditional_primitives(self) -> list[Cond]:
        return [
            Cond("less", self.check_if_less, "is less",
                 "Checks if the value of a certain key is less than a given value. "
                 "(Returns true if so.)",
                 match_re_or_fn=r"[a-z0-9_]+ is less than -?[0-9.]+",
                 argparse_re_or_fn=r"([a-z0-9_]+) is less than (-?[0-9.]+)",
                 parsed_description=lambda args: "the value of '%s' is less than %s" % (args[0], args[1])),
            Cond("less_or_no_key", self.less_or_no_key, "is less or missing",
                 "True if the key is not set, or its value is less than the given value."),
        ]

    # --- actions ------------------------------------------------------------------------
    @staticmethod
    def fun_set(memory: DefaultMemory, key: str, value: Any) -> None:
        memory.set(key, _number(value))
        print("%s set to %s" % (key, value))

    @staticmethod
    def fun_get(memory: DefaultMemory, key: str) -> Any:
        value = memory.get(key)
        print("%s: %s" % (key, value))
        return value

    @staticmethod
    def print_args(memory: DefaultMemory, text: str, args: Any = ()) -> None:
        print(text % args)

    @staticmethod
    def increment(memory: DefaultMemory, key: str) -> None:
        value = int(memory.get(key, 0)) + 1
        memory.set(key, value)
        print("%s: %s (incremented)" % (key, value))

    @staticmethod
    def decrement(memory: DefaultMemory, key: str) -> None:
        value = int(memory.get(key, 0)) - 1
        memory.set(key, value)
        print("%s: %s (decremented)" % (key, value))

    @staticmethod
    def queue_ig(memory: DefaultMemory, name: str) -> None:
        memory.queue_ig_as_primitive(name)

    # --- conditions ---------------------------------------------------------------------
    @staticmethod
    def check_if_less(memory: DefaultMemory, key: str, maximum: Any) -> bool:
        return _number(memory.get(key)) < _number(maximum)

    @staticmethod
    def less_or_no_key(memory: DefaultMemory, key: str, maximum: Any) -> bool:
        if not memory.has(key):
            return True
        return _number(memory.get(key)) < _number(maximum)
