"""The exceptions taig_core raises. Every one derives from :class:`TaigError`."""
from __future__ import annotations


class TaigError(Exception):
    """Base class of every error raised by taig_core."""


class GraphStructureError(TaigError):
    """A node list whose IF/ELSE/END_IF/WHILE/END_WHILE blocks do not nest properly.

    ``index`` is the position of the offending node in the node list (``None`` when the problem
    is the end of the list) and ``expected`` says what the compiler expected there.
    """

    def __init__(self, index: int | None, expected: str, detail: str = "") -> None:
        self.index = index
        self.expected = expected
        where = "at end of graph" if index is None else f"at node {index}"
        message = f"unbalanced graph {where}: expected {expected}"
        if detail:
            message += f" ({detail})"
        super().__init__(message)


class GraphFormatError(TaigError):
    """A graph file or text that cannot be read: names the source, the line and the problem."""

    def __init__(self, problem: str, source: str | None = None, line: int | None = None) -> None:
        self.problem = problem
        self.source = source
        self.line = line
        prefix = source or "<text>"
        if line is not None:
            prefix += f":{line}"
        super().__init__(f"{prefix}: {problem}")


class GraphNameError(TaigError):
    """A graph name that is empty or would escape the graph directory."""


class GraphNotFoundError(TaigError):
    """No graph of that name in the graph store."""


class ValidationError(TaigError):
    """A graph that does not fit the library it is to run against; ``problems`` lists every one."""

    def __init__(self, problems: list) -> None:
        self.problems = list(problems)
        lines = "; ".join(p.message for p in self.problems)
        super().__init__(f"graph is not valid for this library: {lines}")


class PrimitiveError(TaigError):
    """A primitive that raised, or returned a non-bool from a condition, while a graph ran."""


class LibraryError(TaigError):
    """A primitive library that is inconsistent (duplicate pids, bad primitive definitions)."""
